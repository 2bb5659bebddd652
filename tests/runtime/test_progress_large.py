"""Work far beyond the usual says how big it is before it starts and shows progress
(issue 19 point 5: a 10,000-turn TX ran ``wptskin link`` for hours without a word)."""

import warnings

import numpy as np
import pytest

from wptskin.cli import main
from wptskin.errors import InputError
from wptskin.link.workload import (
    FIELD_PAIRS_PER_SECOND,
    LINK_SECONDS,
    NEUMANN_PAIRS_PER_SECOND,
    workload,
)


def test_the_counts_are_the_computations(kanada):
    from wptskin.em import resistance

    size = workload(kanada)
    coils = kanada.coils()
    assert size.coils == tuple(f.name for f in coils)
    assert size.segments == tuple(len(f.segments) for f in coils)
    # the sample points ac_resistance itself takes, coil by coil
    assert size.samples == tuple(len(resistance._wire_samples(f)[0]) for f in coils)
    total = sum(size.segments)
    assert size.inductance_pairs == total**2 / 2
    assert size.field_pairs == sum(s * n for s, n in zip(size.samples, size.segments, strict=True))
    assert size.seconds == pytest.approx(LINK_SECONDS
                                         + size.inductance_pairs / NEUMANN_PAIRS_PER_SECOND
                                         + 2 * size.field_pairs / FIELD_PAIRS_PER_SECOND
                                         + size.cross_section_seconds, rel=1e-12)
    assert not size.large  # the paper's design: a fraction of a second


@pytest.fixture(scope="module")
def ten_thousand_turns(tmp_path_factory, kanada_path):
    text = kanada_path.read_text(encoding="utf-8")
    tx = text.index("[tx]")
    turns = text.index("turns = 2\n", tx)
    path = tmp_path_factory.mktemp("big") / "big.toml"
    path.write_text(text[:turns] + "turns = 10000\n" + text[turns + 10:], encoding="utf-8")
    return path


def test_ten_thousand_turns_are_announced(ten_thousand_turns):
    from wptskin.iotools import read_design

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the quasi-static model's validity: not here
        design = read_design(ten_thousand_turns)
    size = workload(design)
    assert design.tx.turns == 10000 and size.large
    # ~6 segments a turn (4 sides, the steps between stacked turns); ~470 samples a turn
    assert size.segments[0] == 59_999 and size.samples[0] == 4_759_996
    assert size.field_pairs > 2e11 and size.seconds > 3600
    assert size.summary().startswith("TX has 59,999 segments and 4,759,996 wire samples: "
                                     "1.8e+09 segment pairs for the inductances and "
                                     "2.9e+11 sample-segment pairs")
    assert size.summary().endswith("about 20 h and 2.4 GiB")


def test_the_command_says_so_before_it_starts(ten_thousand_turns, monkeypatch, capsys):
    import wptskin.link

    def stop(*args, **kwargs):
        raise InputError("stopped before the work")

    monkeypatch.setattr(wptskin.link.Link, "from_design", stop)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["link", str(ten_thousand_turns)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("wptskin: warning: a large computation: TX has 59,999 segments")
    assert "about 20 h" in err[0] and err[0].endswith("(Ctrl-C stops it)")
    assert err[1] == "wptskin: error: stopped before the work"


def test_the_long_loops_show_progress_on_a_terminal(monkeypatch, terminal):
    import wptskin.em.field as field
    import wptskin.em.resistance as resistance
    from wptskin.em import ac_resistance, magnetic_field
    from wptskin.geometry import square_spiral

    coil = square_spiral("2 cm", 3, "0.6 mm", "0.25 mm")
    points = np.zeros((5, 3))
    quiet_field = magnetic_field([coil], [1.0], points)
    quiet_r = ac_resistance(coil, 6.78e6)
    monkeypatch.setattr(field, "PROGRESS_PAIRS", 0)  # every wire counts as huge
    monkeypatch.setattr(resistance, "PROGRESS_PAIRS", 0)
    shown = terminal()
    again = square_spiral("2 cm", 3, "0.6 mm", "0.25 mm")  # not in the geometry memo
    assert np.array_equal(magnetic_field([again], [1.0], points), quiet_field)
    assert ac_resistance(again, 6.78e6) == quiet_r  # the same sums, bar or not
    assert "magnetic field" in shown.getvalue() and "cross-sections" in shown.getvalue()
