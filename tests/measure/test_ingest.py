"""Batch ingest: tags, tidy rows, the paper's experiment groups, the CLI's files."""

import csv
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from wptskin.cli import main
from wptskin.errors import InputError
from wptskin.iotools.export import write_touchstone
from wptskin.measure.ingest import (
    DRIVE_NOTE,
    SPECTRUM_COLUMNS,
    SUMMARY_COLUMNS,
    capacitor_settings,
    experiment_groups,
    ingest,
    spectrum_rows,
    summary_rows,
)


@pytest.fixture(scope="module")
def synthetic(root):
    """The shipped synthetic measurements' Touchstone files, sorted."""
    return sorted((root / "measurements" / "synthetic").glob("*.s2p"))


@pytest.fixture(scope="module")
def real(root):
    """The shipped real measurement (the wpt-tools sample pair)."""
    return root / "measurements" / "wpt-tools_sample.s2p"


@pytest.fixture(scope="module")
def rows(synthetic):
    return summary_rows(ingest(synthetic))


def by_name(rows, name):
    return next(r for r in rows if Path(r["file"]).stem == name)


def test_rows_carry_tags_and_values(rows):
    assert len(rows) == 19 and all(set(r) == set(SUMMARY_COLUMNS) for r in rows)
    r = by_name(rows, "bending_C_6cm")
    assert (r["posture"], r["bend_radius"], r["object"], r["joint_units"]) == (
        "C", 0.06, "none", False)
    assert r["synthetic"] and r["ports"] == "drive / unit 1"
    assert r["frequency"] == 6.78e6 and r["points"] == 101 and r["masked_points"] == 0
    for r in rows:
        assert 0.3 < r["efficiency"] < 0.9
        # 2e-4 noise on S: the local fit's standard error is a fraction of a point
        assert 0 < r["efficiency_error"] < 0.005
        # both ports see the TX resonator through the drive loop: no coil L, C, Q or k
        assert all(math.isnan(r[key]) for key in ("l1", "l2", "c1", "c2", "q1", "q2", "k"))
        assert r["l1_note"] == r["l2_note"] == DRIVE_NOTE
        assert r["load_real"] > 0


def test_experiment_groups(rows):
    groups = experiment_groups(rows)
    assert set(groups) == {"distance", "bending", "objects"}
    distances = sorted({r["tx_rx_distance"] for r in groups["distance"]})
    assert distances == [0.005, 0.01, 0.015, 0.02]
    bending = groups["bending"]
    straight = [r for r in bending if r["posture"] == "straight"]
    # references: the straight body at 1 cm without units (three files share it)
    assert len(straight) == 3 and all(r["joint_units"] is False for r in straight)
    assert len(bending) == 3 + 6
    objects = groups["objects"]
    assert {r["object"] for r in objects} == {"none", "wood", "water bottle", "metal pipe"}
    pipe = by_name(rows, "object_metal_pipe")["efficiency"]
    none = np.mean([r["efficiency"] for r in objects if r["object"] == "none"])
    assert none - pipe > 0.05


def test_untagged_file_and_no_groups(real):
    (item,) = ingest([real])
    (row,) = summary_rows([item])
    assert item.sidecar.path is None and math.isnan(row["tx_rx_distance"])
    assert row["posture"] is None and not row["synthetic"]
    # the real pair (manifest: |k| ~ 0.022 at 6.78 MHz). Only its RX has a series
    # resonance anywhere in 1-15 MHz, so only port 2's capacitor is fitted out (as
    # extract.two_port with capacitance=(None, "fit") gives: L1 3.63 uH, L2 6.01 uH, see
    # tests/measure/test_extract.py; port 1: tests/measure/test_deembedding.py), and the
    # row says so
    assert 0.015 < abs(row["k"]) < 0.03
    assert row["l1"] == pytest.approx(3.63e-6, rel=5e-3, abs=0)
    assert row["l2"] == pytest.approx(6.01e-6, rel=5e-3, abs=0)
    assert math.isnan(row["c1"]) and row["c2"] == pytest.approx(91.45e-12, rel=1e-3, abs=0)
    assert row["l1_note"] == "effective L = Im Z / omega (no capacitor fitted)"
    assert row["l2_note"] == "coil L, series C of 91.45 pF fitted out"
    assert experiment_groups([row]) == {}
    spectra = spectrum_rows([item])
    assert len(spectra) == item.result.frequency.size
    assert all(set(s) == set(SPECTRUM_COLUMNS) for s in spectra)
    assert sum(s["masked"] for s in spectra) == int(np.count_nonzero(item.result.masked))


def test_bad_batches(tmp_path, synthetic):
    with pytest.raises(InputError, match="at least one Touchstone file"):
        ingest([])
    f = np.array([6e6, 7e6])
    z = np.repeat((np.eye(3) * (1 + 10j) + 0.1j)[None], 2, axis=0)
    three = write_touchstone(tmp_path / "three.s3p", f, z)
    with pytest.raises(InputError, match="one- or two-port measurement; got 3"):
        ingest([three])
    copy = tmp_path / "pair.s2p"
    shutil.copy(synthetic[0], copy)
    (tmp_path / "pair.toml").write_text('[measurement]\nports = ["tx"]\n')
    with pytest.raises(InputError, match="must name the file's 2 port") as info:
        ingest([copy])
    assert info.value.path == str(tmp_path / "pair.toml")


def test_cli_writes_tidy_tables_and_figures(tmp_path, capsys, synthetic):
    files = [str(p) for p in synthetic if "distance" in p.name or "object_none" in p.name]
    assert main(["ingest", *files, "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "efficiency against the TX-RX distance (SYNTHETIC DATA)" in out
    assert "with joint units" in out and "without joint units" in out
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["experiment_distance.png", "measurements.csv", "spectra.csv",
                     "spectra.png"]
    with open(tmp_path / "measurements.csv", newline="") as handle:
        table = list(csv.DictReader(handle))
    assert len(table) == len(files)
    assert {"tx_rx_distance_m", "efficiency", "l2_H", "load_real_ohm"} <= set(table[0])
    assert float(table[0]["efficiency"]) == pytest.approx(
        summary_rows(ingest([files[0]]))[0]["efficiency"], rel=1e-15, abs=0)
    with open(tmp_path / "spectra.csv", newline="") as handle:
        assert sum(1 for _ in handle) == 1 + 101 * len(files)


def test_coil_ports_give_the_coils_l_k_and_q(tmp_path, kanada, kanada_link):
    # A TX/RX measurement with the series capacitors inside the terminals: the fitted
    # capacitance comes out of L and Q, leaving the coils' own values (model: exact).
    from wptskin.iotools.sidecar import Sidecar, write_sidecar
    from wptskin.link import coil_parameters
    from wptskin.measure.ports import port_impedance

    design, link = kanada, kanada_link
    f = np.linspace(5.5e6, 8e6, 101)
    write_touchstone(tmp_path / "pair.s2p", f, port_impedance(link, f, ["tx", "unit 1"]))
    write_sidecar(tmp_path / "pair.toml", Sidecar(ports=("tx", "unit 1")))
    (row,) = summary_rows(ingest([tmp_path / "pair.s2p"]))
    params = coil_parameters(design)
    # the series-resonance fit takes L constant over the band, but the wires' internal
    # inductance makes L_TX fall by 0.16 % from 5.5 to 8 MHz: the fitted C absorbs
    # part of it and leaves L 0.2 % low. 3e-3 covers that bias, k and Q follow.
    assert row["l1"] == pytest.approx(params.inductance[0, 0], rel=3e-3, abs=0)
    assert row["l2"] == pytest.approx(params.inductance[1, 1], rel=3e-3, abs=0)
    assert row["k"] == pytest.approx(params.coupling[0, 1], rel=3e-3, abs=0)
    assert row["q2"] == pytest.approx(params.quality_factor[1], rel=5e-3, abs=0)


# ---------------------------------------------------------------- capacitors per port


def _real_copy(real, tmp_path, sidecar=None):
    copy = tmp_path / "pair.s2p"
    shutil.copy(real, copy)
    if sidecar is not None:
        (tmp_path / "pair.toml").write_text(sidecar)
    return copy


def test_settings_per_port_from_the_sidecar_and_the_argument(tmp_path, real):
    (base,) = summary_rows(ingest([real]))
    w = 2 * math.pi * 6.78e6
    # a given value: L1 moves by exactly 1 / (omega^2 C) at the design point's fit
    path = _real_copy(real, tmp_path, '[measurement]\nseries_capacitance = ["948 pF", "auto"]\n')
    (item,) = ingest([path])
    (row,) = summary_rows([item])
    assert row["c1"] == pytest.approx(948e-12, rel=1e-15, abs=0)
    assert row["l1_note"] == "coil L, series C of 948 pF (given) taken out"
    # the local quadratic fit of 1/(omega^2 C) over 11 points: 1e-7 of L1
    assert row["l1"] == pytest.approx(base["l1"] + 1 / (w**2 * 948e-12), rel=1e-7, abs=0)
    assert row["efficiency"] == base["efficiency"]  # series C never moves it
    # the argument overrides the sidecar, one setting for every port
    (row,) = summary_rows(ingest([path], capacitance="none"))
    assert math.isnan(row["c1"]) and math.isnan(row["c2"]) and row["l2"] < 0
    assert row["l1_note"] == row["l2_note"] == "effective L = Im Z / omega (no capacitor fitted)"
    # "fit" at port 1, which has no series resonance: fitted around the design frequency,
    # with the warning kept in the file's warnings and the note saying it
    (item,) = ingest([path], capacitance=["fit", "auto"])
    (row,) = summary_rows([item])
    assert row["c1"] == pytest.approx(948e-12, rel=5e-3, abs=0)
    assert row["l1_note"].startswith("L with a series C of 945.8 pF forced out")
    assert any("port 1: the series R-L-C fitted over" in w for w in item.warnings)
    assert row["efficiency"] == base["efficiency"]


def test_capacitors_false_keeps_the_effective_l(tmp_path, real):
    # an old sidecar: capacitors = false (the terminals exclude the tuning capacitors)
    path = _real_copy(real, tmp_path, "[measurement]\ncapacitors = false\n")
    (row,) = summary_rows(ingest([path]))
    assert math.isnan(row["c2"]) and row["l2"] < 0
    assert row["l2_note"] == "effective L = Im Z / omega (no capacitor fitted)"
    # ... unless the argument asks explicitly
    (row,) = summary_rows(ingest([path], capacitance=("auto", "fit")))
    assert row["c2"] == pytest.approx(91.45e-12, rel=1e-3, abs=0)


def test_capacitor_settings_text():
    assert capacitor_settings("fit,none") == ("fit", None)
    assert capacitor_settings(" auto , 948pF") == ("auto", pytest.approx(948e-12, rel=1e-15))
    assert capacitor_settings([None, 1e-9]) == (None, 1e-9)


@pytest.mark.parametrize("value, match", [
    ("fitt", r"`capacitance` must be 'auto', 'fit', 'none' or a positive capacitance .*"
             r"got 'fitt'"),
    ("fit,-1 pF", r"`capacitance\[1\]` must be 'auto', 'fit', 'none' or a positive"),
    ("fit,948 kg", r"`capacitance\[1\]` must be .* got '948 kg'"),
    ([], r"`capacitance` must give one setting or one per port; got none"),
])
def test_bad_capacitor_settings(value, match):
    with pytest.raises(InputError, match=match):
        capacitor_settings(value)


def test_settings_must_match_the_ports(tmp_path, real):
    path = _real_copy(real, tmp_path)
    with pytest.raises(InputError, match=r"`capacitance` must give one setting or one per "
                       r"port of the file's 2 port\(s\); got 3") as info:
        ingest([path], capacitance="fit,none,auto")
    assert info.value.path == str(path)
    (tmp_path / "pair.toml").write_text('[measurement]\nseries_capacitance = ["fit", '
                                        '"none", "auto"]\n')
    with pytest.raises(InputError, match=r"`measurement.series_capacitance` must give one "
                       r"setting or one per port of the file's 2 port") as info:
        ingest([path])
    assert info.value.path == str(tmp_path / "pair.toml")


def test_cli_states_what_each_l_is(tmp_path, capsys, real):
    import json

    assert main(["ingest", str(real), "-o", str(tmp_path), "--capacitance",
                 "948pF,auto"]) == 0
    out = capsys.readouterr().out
    header, _, line = out.splitlines()[2:5]
    assert header.split()[4:10] == ["L1", "[uH]", "C1", "[pF]", "L2", "[uH]"]
    assert "948 (given)" in line and "91.45" in line
    assert "L1, L2: the coil's L where C1, C2 give the series capacitor fitted out" in out
    assert "where C is '-', the effective L = Im Z / omega" in out
    with open(tmp_path / "measurements.csv", newline="") as handle:
        (table,) = list(csv.DictReader(handle))
    assert float(table["c1_F"]) == pytest.approx(948e-12, rel=1e-15, abs=0)
    assert table["l1_note"] == "coil L, series C of 948 pF (given) taken out"
    assert table["l2_note"] == "coil L, series C of 91.45 pF fitted out"
    assert main(["ingest", str(real), "-o", str(tmp_path / "j"), "--json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)["files"]
    assert row["c1"] is None or math.isnan(row["c1"])
    assert row["l1_note"] == "effective L = Im Z / omega (no capacitor fitted)"
    assert row["c2"] == pytest.approx(91.45e-12, rel=1e-3, abs=0)
    with pytest.raises(SystemExit) as info:
        main(["ingest", str(real), "-o", str(tmp_path), "--capacitance", "fitt"])
    assert info.value.code == 2
    assert "`--capacitance` must be 'auto', 'fit', 'none'" in capsys.readouterr().err
