"""The estimate of a link evaluation counts the exact proximity solution's cross-section
solves (issue 19 point 5: a 100-turn TX was announced as 7 s and took 56 s) and comes
within a factor of 2 of the time the evaluation takes."""

import dataclasses
import json
import os
import subprocess
import sys
import warnings

import pytest

from wptskin.link.workload import (
    LINK_GRIDS,
    LINK_SECONDS,
    SECTION_SECONDS,
    SECTION_UNITS_PER_SECOND,
    workload,
)

#: Times a link evaluation in a fresh interpreter: the compiled kernels loaded first (a
#: small coil's inductances and AC resistance, whose cross-sections differ from the
#: designs'), the disk cache off, one BLAS thread (the rates' condition), CPU seconds.
_MEASURE = """
import json, sys, time, warnings
warnings.simplefilter("ignore")
from wptskin.em import ac_resistance, inductance_matrix
from wptskin.geometry import circular_loop, square_spiral
from wptskin.iotools import read_design
from wptskin.link import Link, link_summary
from wptskin.link.workload import workload
small = square_spiral("2 cm", 3, "0.9 mm", "0.25 mm")
inductance_matrix([small, circular_loop(0.01, 3e-4, center=(0, 0, 1.0)),
                   circular_loop(0.01, 3e-4, center=(0, 0, 0.002))])
ac_resistance(small, [6.78e6, 6.79e6])
out = []
for path in sys.argv[1:]:
    design = read_design(path)
    start = time.process_time()
    link_summary(design, Link.from_design(design))
    out.append([workload(design).seconds, time.process_time() - start])
print(json.dumps(out))
"""


def _variant(kanada_path, path, tx_turns, rx_pitch, loop_pitch):
    """The shipped design with other TX turns and other RX and drive-loop pitches."""
    text = kanada_path.read_text(encoding="utf-8")
    for section, old, new in (("[tx]", "turns = 2\n", f"turns = {tx_turns}\n"),
                              ("[rx]", 'pitch = "0.6 mm"', f'pitch = "{rx_pitch}"'),
                              ("[drive_loop]", 'pitch = "1 mm"', f'pitch = "{loop_pitch}"')):
        at = text.index(old, text.index(section))
        text = text[:at] + new + text[at + len(old):]
    path.write_text(text, encoding="utf-8")
    return path


def test_the_cross_sections_are_counted(kanada_path, tmp_path):
    from wptskin.iotools import read_design

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the quasi-static model's validity: not here
        design = read_design(_variant(kanada_path, tmp_path / "ten.toml", 10, "0.6 mm",
                                      "1 mm"))
    size = workload(design)
    # TX: 3 turns within ten wire radii (3 mm pitch, 1 mm wire) on each side: turns with
    # 0..3 neighbours on one side and 3 on the other; RX: 4 turns 0.6 mm apart, all
    # within 2.5 mm: {0, 3} and {1, 2} neighbours; the drive loop's 2 turns: one class
    assert sorted(w for w, _ in size.cross_sections) == [2, 4, 4, 4, 5, 6, 7]
    assert all(4 <= m <= 32 for _, m in size.cross_sections)
    expected = sum(SECTION_SECONDS + grid * (2 * w * m) ** 3 / SECTION_UNITS_PER_SECOND
                   for w, m in size.cross_sections for grid in LINK_GRIDS)
    assert size.cross_section_seconds == pytest.approx(expected, rel=1e-12)
    assert size.seconds > LINK_SECONDS + size.cross_section_seconds
    # the units' RX is one winding, solved once: three units count as one
    one_unit = workload(dataclasses.replace(design, units=design.units[:1], power=None))
    assert one_unit.cross_sections == size.cross_sections
    assert one_unit.cross_section_seconds == size.cross_section_seconds


def test_the_estimate_is_within_a_factor_2(kanada_path, tmp_path):
    small = _variant(kanada_path, tmp_path / "small.toml", 8, "0.6 mm", "1 mm")
    large = _variant(kanada_path, tmp_path / "large.toml", 30, "0.65 mm", "1.1 mm")
    env = {**os.environ, "WPTSKIN_CACHE": "0", "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1"}
    run = subprocess.run([sys.executable, "-c", _MEASURE, str(small), str(large)],
                         capture_output=True, text=True, env=env, timeout=300, check=False)
    assert run.returncode == 0, run.stderr
    (est_small, real_small), (est_large, real_large) = json.loads(run.stdout)
    assert est_large > 1.5 * est_small  # two sizes
    for estimate, real in ((est_small, real_small), (est_large, real_large)):
        assert 0.5 <= estimate / real <= 2.0, (estimate, real)
