import json
import math
import re
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import wptskin
from wptskin.cli import main


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"wptskin {wptskin.__version__}"


def test_help_lists_commands(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert "check" in out and "geometry" in out


def test_check_prints_table(capsys, kanada_path, kanada, printed):
    from wptskin.em.wire import dc_resistance

    assert main(["check", str(kanada_path)]) == 0
    out = capsys.readouterr().out
    rows = printed.table(out)
    assert out.splitlines()[0].startswith("kanada2025: ")
    coils = kanada.coils()
    windings = [kanada.tx, *[kanada.rx] * len(kanada.units), kanada.drive_loop.winding]
    assert len(rows["turns"]) == len(coils) == len(windings) == 5
    # every printed number is the design's (or the library's) to its printed digits
    for i, (coil, w) in enumerate(zip(coils, windings, strict=True)):
        assert int(rows["turns"][i]) == w.turns
        for label, want in [("length", w.length), ("width", w.width), ("pitch", w.pitch),
                            ("wire radius", w.wire_radius),
                            ("conductivity", w.conductor.conductivity),
                            ("wire length", coil.length),
                            ("DC resistance", dc_resistance(coil))]:
            printed.close(rows[label][i], want)
    positions = [u.position for u in kanada.units]
    for i, want in enumerate(positions, start=1):
        printed.close(rows["position"][i], want)
        printed.close(rows["height"][i], -kanada.tx_rx_distance)
    printed.close(printed.notes(out)["TX-RX distance"], kanada.tx_rx_distance)


def test_check_json_matches_table(capsys, kanada_path):
    assert main(["check", str(kanada_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["name"] for c in data["coils"]] == ["TX", "RX unit 1", "RX unit 2",
                                                  "RX fixed unit", "drive loop"]
    assert data["coils"][0]["turns"] == 2 and data["units"]["wire_length"] == "m"
    from wptskin.em.wire import dc_resistance
    from wptskin.iotools import read_design

    coils = read_design(kanada_path).coils()  # the table's own values, every digit
    assert [c["wire_length"] for c in data["coils"]] == [c.length for c in coils]
    assert [c["dc_resistance"] for c in data["coils"]] == [dc_resistance(c) for c in coils]
    assert data["units"]["dc_resistance"] == "ohm" and data["tx_rx_distance"] == 0.01


def test_bad_design_is_one_line_on_stderr_and_exit_1(tmp_path, capsys, kanada_path):
    bad = tmp_path / "bad.toml"
    head, tx = kanada_path.read_text().split("\n[tx]\n")
    bad.write_text(head + "\n[tx]\n" + tx.replace('width = "4 cm"', 'width = "4 kg"', 1))
    assert main(["check", str(bad)]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"wptskin: error: {bad}:")
    assert "`tx.width` must be a length" in lines[0]


def test_debug_shows_traceback(tmp_path):
    with pytest.raises(wptskin.errors.InputError):
        main(["--debug", "check", str(tmp_path / "missing.toml")])


def test_bad_arguments_exit_2(capsys, kanada_path):
    with pytest.raises(SystemExit) as info:
        main(["geometry", str(kanada_path)])  # no -o
    assert info.value.code == 2
    assert "required" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["frobnicate"])
    assert info.value.code == 2


def test_console_script_is_installed(kanada_path):
    exe = shutil.which("wptskin", path=str(Path(sys.executable).parent))
    assert exe is not None, "the wptskin console script is not installed beside python"
    run = subprocess.run([exe, "check", str(kanada_path), "--json"], capture_output=True,
                         text=True, check=False)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["coils"][0]["name"] == "TX"


def test_inductance_prints_l_m_k_r_q(capsys, kanada_path, kanada, printed):
    from wptskin.link import coil_parameters

    assert main(["inductance", str(kanada_path)]) == 0
    out = capsys.readouterr().out
    printed.close(printed.notes(out)["frequency"], 6.78e6)
    p = coil_parameters(kanada, None)  # the same inputs: the design's frequency
    rows = printed.table(out)
    n = len(p.names)
    for i in range(n):  # each printed to 4 significant digits
        printed.close(rows["L"][i], p.inductance[i, i])
        printed.close(rows["R DC"][i], p.dc_resistance[i])
        printed.close(rows["R skin"][i], p.skin_resistance[i])
        printed.close(rows["R"][i], p.resistance[i])
        printed.close(rows["Q"][i], p.quality_factor[i])
        for j, name in enumerate(p.names):
            printed.close(rows[f"M to {name}"][i], p.inductance[i, j])
            printed.close(rows[f"k to {name}"][i], p.coupling[i, j])
    # and the physics the table must show: symmetric M, k = 1 on the diagonal, Q = wL/R
    assert rows["M to RX unit 1"][0] == rows["M to TX"][1] and rows["k to TX"][0] == "1"
    q_tx = 2 * math.pi * 6.78e6 * printed.value(rows["L"][0]) / printed.value(rows["R"][0])
    assert q_tx == pytest.approx(printed.value(rows["Q"][0]), rel=1e-3)  # 4-digit inputs


def test_inductance_json_and_frequency_option(capsys, kanada_path, kanada):
    assert main(["inductance", str(kanada_path), "--json", "--frequency", "1 MHz"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["frequency"] == pytest.approx(1e6, rel=1e-12, abs=0)
    tx = data["coils"][0]
    assert tx["name"] == "TX" and data["units"]["l"] == "H"
    # the library's values for the same inputs; JSON keeps every digit, and the
    # computation is deterministic, so 1e-12 is rounding only
    from wptskin.link import coil_parameters

    p = coil_parameters(kanada, 1e6)
    for i, coil in enumerate(data["coils"]):
        assert coil["name"] == p.names[i]
        assert coil["l"] == pytest.approx(p.inductance[i, i], rel=1e-12)
        assert coil["r"] == pytest.approx(p.resistance[i], rel=1e-12)
        assert coil["r_skin"] == pytest.approx(p.skin_resistance[i], rel=1e-12)
        assert coil["q"] == pytest.approx(p.quality_factor[i], rel=1e-12)
        assert coil["k_to_rx_unit_1"] == pytest.approx(p.coupling[i, 1], rel=1e-12)
    # at 1 MHz the skin effect is weaker than at 6.78 MHz: a lower R, Q not 6.78x higher
    at_design = coil_parameters(kanada, None)
    assert tx["r"] < at_design.resistance[0]


def test_inductance_rejects_a_frequency_with_the_wrong_unit(capsys, kanada_path):
    with pytest.raises(SystemExit) as info:
        main(["inductance", str(kanada_path), "--frequency", "1 kg"])
    assert info.value.code == 2
    assert "`--frequency` must be a frequency" in capsys.readouterr().err


def test_field_writes_png_and_reports_rx_fields(tmp_path, capsys, kanada_path, kanada):
    out = tmp_path / "field.png"
    assert main(["field", str(kanada_path), "-o", str(out), "--current", "2 A", "--dpi", "40",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert data["current"] == 2.0 and set(data["field_at_rx_centres"]) == {
        "unit 1", "unit 2", "fixed unit"}
    # the TX's field at each RX centre from wptskin.em, same coil and points (1e-12:
    # the same sum, rounding); linear in the current, so also 2 x the field of 1 A
    from wptskin.em import magnetic_field

    half, z = kanada.body_length / 2, -kanada.tx_rx_distance
    centres = np.array([[u.position - half, 0.0, z] for u in kanada.units])
    field = np.linalg.norm(magnetic_field([kanada.coils()[0]], [1.0], centres), axis=-1)
    got = [data["field_at_rx_centres"][u.name] for u in kanada.units]
    np.testing.assert_allclose(got, 2.0 * field, rtol=1e-12)
    assert data["units"]["field_at_rx_centres"] == "T"


def test_link_prints_efficiencies(capsys, kanada_path, kanada, kanada_link, printed):
    from wptskin.link import link_summary

    assert main(["link", str(kanada_path)]) == 0
    out = capsys.readouterr().out
    s = link_summary(kanada, kanada_link)  # the same design and link, in the test
    notes, rows = printed.notes(out), printed.table(out)
    printed.close(notes["max efficiency all RX (joint_direct)"], s.joint_direct)
    printed.close(notes["max efficiency all RX via drive loop (joint_loop)"], s.joint_loop)
    printed.close(notes["drive loop cost in efficiency points"], s.joint_direct - s.joint_loop)
    printed.close(notes["band 6.765-6.795 MHz: worst efficiency"], s.band.worst)
    printed.close(notes["at"], s.band.worst_frequency)
    names = s.parameters.names
    for name, c in zip(names, s.capacitances["series"], strict=True):
        if c > 0:
            printed.close(notes[f"C series {name}"], c)
    for i in range(3):  # the RX columns
        printed.close(rows["k to TX"][i], s.parameters.coupling[0, i + 1])
        printed.close(rows["max efficiency alone (pair_direct)"][i], s.pair_direct[i])
        printed.close(rows["max efficiency alone via drive loop (pair_loop)"][i],
                      s.pair_loop[i])
        printed.close(rows["optimal load R alone"][i], s.pair_load[i].real)
        printed.close(rows["optimal load X alone"][i], s.pair_load[i].imag,
                      atol=1e-9 * abs(s.pair_load[i]))  # a residue shown as 0
        printed.close(rows["optimal load R joint"][i], s.joint_loads[i].real)
        printed.close(rows["optimal load X joint"][i], s.joint_loads[i].imag)
        printed.close(rows["power share joint"][i], s.joint_split[i])
    assert sum(printed.value(v) for v in rows["power share joint"]) == pytest.approx(
        1.0, abs=1.5e-4)  # three shares of 4 digits: the whole of the joint power


def test_link_exports_touchstone_and_spice(tmp_path, capsys, kanada_path, kanada,
                                           kanada_link):
    import skrf

    from wptskin.errors import WptskinWarning
    from wptskin.iotools import read_touchstone
    from wptskin.link import link_summary

    ts, cir = tmp_path / "link.s5p", tmp_path / "link.cir"
    assert main(["link", str(kanada_path), "--json", "--touchstone", str(ts), "--spice", str(cir),
                 "--start", "6 MHz", "--stop", "7.5 MHz", "--points", "7"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["touchstone"] == str(ts) and data["spice"] == str(cir)
    summary = link_summary(kanada, kanada_link)  # same inputs; JSON keeps every digit
    assert data["max_efficiency_all_rx_via_drive_loop_joint_loop"] == pytest.approx(
        summary.joint_loop, rel=1e-12)
    assert data["max_efficiency_all_rx_joint_direct"] == pytest.approx(
        summary.joint_direct, rel=1e-12)
    assert [c["max_efficiency_alone_pair_direct"] for c in data["coils"]] == pytest.approx(
        list(summary.pair_direct), rel=1e-12)
    # the exported Z(f) is the link's: S in MA at 50 ohm with scikit-rf's 17 digits
    # (found 6e-16 of the largest |Z| after Z -> S -> text -> S -> Z)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WptskinWarning)
        back = read_touchstone(ts)
    freq = np.linspace(6e6, 7.5e6, 7)
    np.testing.assert_allclose(back.frequency, freq, rtol=1e-12)
    want = kanada_link.impedance(freq)
    np.testing.assert_allclose(back.network.z, want, rtol=0, atol=1e-13 * np.abs(want).max())
    text = ts.read_text()
    assert text.startswith("! wptskin ") and "ports: TX, RX unit 1" in text
    text.encode("ascii")  # Touchstone is ASCII
    parsed = skrf.io.touchstone.Touchstone(str(ts))
    assert parsed.rank == 5 and len(parsed.f) == 7
    netlist = cir.read_text()
    netlist.encode("ascii")
    assert netlist.count("\nK_") == 10 and ".SUBCKT kanada2025 " in netlist


def test_posture_shape_and_figure(tmp_path, capsys, kanada_path, kanada):
    out = tmp_path / "c.png"
    assert main(["posture", str(kanada_path), "--shape", "C", "--radius", "6 cm", "-o", str(out),
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["name"] for c in data["postures"]] == ["straight", "C r = 6 cm"]
    assert out.read_bytes()[:4] == b"\x89PNG"
    # the library's posture results for the same shape (same code path: 1e-12)
    from wptskin.link import bending

    place = {"placement": kanada.placement, "side_offset": kanada.robot_width / 2}
    chain = bending.shape_chain(kanada, "C", 0.06, None)
    fixed = bending.fixed_tuning(kanada)
    straight = bending.posture_result(kanada, None, fixed=fixed, **place)
    bent = bending.posture_result(kanada, chain, fixed=fixed, **place, side=kanada.side)
    got = data["postures"][1]
    assert got["l_tx"] == pytest.approx(bent.tx_inductance, rel=1e-12)
    assert got["l_tx_change"] == pytest.approx(
        bent.tx_inductance / straight.tx_inductance - 1, rel=1e-9)
    assert got["l_tx_change"] < 0  # a bent helix has less inductance
    assert got["max_efficiency_all_rx_joint_loop"] == pytest.approx(bent.joint_as_driven,
                                                                    rel=1e-12)
    assert got["k_unit_1"] == pytest.approx(bent.coupling[0], rel=1e-12)


def test_posture_needs_a_radius(capsys, kanada_path):
    assert main(["posture", str(kanada_path), "--shape", "S"]) == 1
    assert "`--radius` must be given for a S shape" in capsys.readouterr().err


def test_posture_gait(capsys, kanada_path, kanada):
    from wptskin.link import bending
    from wptskin.studies import DEFAULT_ALPHA0

    assert main(["posture", str(kanada_path), "--gait", "serpentine", "--steps", "3"]) == 0
    out = capsys.readouterr().out
    _, results = bending.gait_series(kanada, steps=3, alpha0=DEFAULT_ALPHA0,
                                     placement=kanada.placement,
                                     side_offset=kanada.robot_width / 2, side=kanada.side)
    worst = min(r.joint_as_driven for r in results)
    alone = min(r.pair_as_driven.min() for r in results)
    found = re.search(r"worst: ([\d.]+ %) \(all RX, joint_loop\), ([\d.]+ %) \(one RX "
                      r"alone, pair_loop\)", out)
    assert found, out
    printed_worst, printed_alone = found.groups()
    assert abs(float(printed_worst[:-2]) / 100 - worst) <= 0.5e-4 + 1e-12  # 2 decimals of %
    assert abs(float(printed_alone[:-2]) / 100 - alone) <= 0.5e-4 + 1e-12
    assert main(["posture", str(kanada_path), "--gait", "serpentine", "--steps", "3",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["worst_joint_as_driven"] == pytest.approx(worst, rel=1e-12)
    assert [c["max_efficiency_all_rx_joint_loop"] for c in data["postures"]] == pytest.approx(
        [r.joint_as_driven for r in results], rel=1e-12)


def test_posture_fitting_study(tmp_path, capsys, kanada_path):
    out = tmp_path / "fit.png"
    assert main(["posture", str(kanada_path), "--study", "fitting", "-o", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["N"] == [2, 3, 4, 5] and out.exists()
    mean = data["equal_mean"]
    assert mean[0] > mean[1] > mean[2] > mean[3]  # more arcs fit the serpenoid better
    # every column is the library's study of the same design (its random segment sets
    # are seeded: the same numbers, to the 1e-12 of JSON's round trip)
    from wptskin import studies
    from wptskin.iotools import read_design

    table = studies.fitting(read_design(kanada_path)).table()
    assert set(table) <= set(data)
    for key, values in table.items():
        np.testing.assert_allclose(data[key], np.asarray(values, dtype=float), rtol=1e-12,
                                   atol=0, err_msg=key)


@pytest.fixture(scope="module")
def synthetic(root):
    """The shipped synthetic measurements."""
    return root / "measurements" / "synthetic"


def test_calibrate_fits_prints_and_draws(tmp_path, capsys, kanada_path, synthetic):
    out_png = tmp_path / "overlay.png"
    assert main(["calibrate", str(kanada_path), str(synthetic / "distance_1.5cm.s2p"),
                 "--fit", "distance_offset", "-o", str(out_png)]) == 0
    out = capsys.readouterr().out
    assert "ports drive, unit 1 (SYNTHETIC DATA)" in out  # ports from the sidecar
    # the file is the model's at 1.5 cm (noise 2e-4 on S) against the design's 1 cm: the
    # fit must find the 5 mm it was made with, within three of its standard errors
    found = re.search(r"distance offset: (\S+) mm \+- (\S+) mm \(model 0 mm\)", out)
    offset, error = float(found[1]), float(found[2])
    assert 0 < error < 0.01 and abs(offset - 5.0) <= 3 * error + 0.0005  # + printed digits
    for z in ("Z21", "Z22"):  # the fit takes out the misfit of the coupling
        before, after = map(float, re.search(rf"{z} rms residual: (\S+) % -> (\S+) %",
                                             out).groups())
        assert after < 1.0 < before
    found = re.search(r"maximum efficiency at 6.78 MHz: measured (\S+) \+- (\S+) %, model "
                      r"(\S+) %, calibrated (\S+) %", out)
    measured, error, model, calibrated = map(float, found.groups())
    assert abs(calibrated - measured) <= 2 * error < abs(model - measured)
    assert out_png.stat().st_size > 10_000
    assert main(["calibrate", str(kanada_path), str(synthetic / "distance_1.5cm.s2p"),
                 "--fit", "none", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data["efficiency"]) == {"measured", "model"} and "values" not in data
    assert main(["calibrate", str(kanada_path), str(synthetic / "distance_1.5cm.s2p"),
                 "--fit", "size"]) == 1
    assert "`parameters` must be among" in capsys.readouterr().err


def test_synthesize_writes_labelled_files(tmp_path, capsys, kanada_path):
    assert main(["synthesize", str(kanada_path), "-o", str(tmp_path), "--experiment", "bending",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["synthetic"] and len(data["written"]) == 7
    assert sorted(p.suffix for p in tmp_path.iterdir()) == [".s2p"] * 7 + [".toml"] * 7
    assert main(["synthesize", str(kanada_path), "-o", str(tmp_path), "--experiment",
                 "bending"]) == 1
    assert "never overwritten" in capsys.readouterr().err
    # without the trace noise, each file holds the model's Z of its experiment (computed
    # here with the library, the same inputs: to the 1e-12 a Touchstone round trip keeps)
    from wptskin.iotools import read_design, read_touchstone
    from wptskin.measure.synthetic import paper_experiments, synthetic_impedance
    from wptskin.studies import PAPER_EXPERIMENTS

    quiet = tmp_path / "quiet"
    assert main(["synthesize", str(kanada_path), "-o", str(quiet), "--experiment", "bending",
                 "--noise", "0", "--json"]) == 0
    capsys.readouterr()
    design = read_design(kanada_path)
    bending = [e for e in paper_experiments(design, **PAPER_EXPERIMENTS) if e.group == "bending"]
    assert len(bending) == 7
    for e in bending[:2]:  # the first two postures of the seven
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the file's own passivity notes
            m = read_touchstone(quiet / f"{e.name}.s2p")
        want = synthetic_impedance(design, e, m.frequency)
        np.testing.assert_allclose(m.network.z, want, rtol=0, atol=1e-12 * np.abs(want).max())


def test_ingest_json(tmp_path, capsys, synthetic):
    files = [str(p) for p in sorted(synthetic.glob("bending_*.s2p"))]
    assert main(["ingest", *files, "-o", str(tmp_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["files"]) == 7 and list(data["experiments"]) == ["bending"]
    assert data["experiments"]["bending"]["title"].endswith("(SYNTHETIC DATA)")
    # each file's values at 6.78 MHz are the extraction's of the same file, done here
    # (1e-12: the same computation; the maximum efficiency does not depend on the series
    # capacitors the sidecar takes out, nor do R and the optimal load)
    from wptskin.iotools import read_touchstone
    from wptskin.measure.extract import at_frequency, two_port

    for row, path in zip(data["files"], files, strict=True):
        m = read_touchstone(path)
        est = at_frequency(two_port(m.frequency, m.network.z), 6.78e6)
        assert row["file"] == path and row["frequency"] == 6.78e6
        assert row["efficiency"] == pytest.approx(est["efficiency"], rel=1e-12)
        assert row["efficiency_error"] == pytest.approx(est.errors["efficiency"], rel=1e-12)
        assert row["load_real"] == pytest.approx(est["load"].real, rel=1e-12)
        assert row["load_imag"] == pytest.approx(est["load"].imag, rel=1e-12)
        assert row["r1"] == pytest.approx(est["z11"].real, rel=1e-12)
        assert row["r2"] == pytest.approx(est["z22"].real, rel=1e-12)


def test_budget_prints_the_waterfall_and_draws_it(tmp_path, capsys, kanada_path, kanada):
    from wptskin import studies

    out_png = tmp_path / "budget.png"
    assert main(["budget", str(kanada_path), "-o", str(out_png)]) == 0
    out = capsys.readouterr().out
    assert "power budget at 9 V" in out and "delivered 3.600 W of" in out
    budget, _ = studies.power(kanada)  # the same design in the library
    stages = dict(budget.stages())
    supply = stages["DC supply"]
    shown = {m[1].strip(): (float(m[2]), float(m[3])) for m in re.finditer(
        r"^(.+?)\s+(\d+\.\d{3}) W\s+(\d+\.\d{2}) %$", out, re.M)}
    assert set(shown) == set(stages)  # every stage printed, none made up
    for name, (watts, percent) in shown.items():  # to the printed 3 and 2 decimals
        assert abs(watts - stages[name]) <= 0.5e-3 + 1e-12, name
        assert abs(percent - 100 * stages[name] / supply) <= 0.5e-2 + 1e-12, name
    found = re.search(r"delivered (\S+) W of (\S+) W: (\S+) % DC to DC", out)
    assert abs(float(found[1]) - budget.delivered_power) <= 0.5e-3
    assert abs(float(found[2]) - supply) <= 0.5e-3
    assert abs(float(found[3]) - 100 * budget.efficiency) <= 0.05
    assert budget.delivered_power == pytest.approx(sum(
        v for n, v in stages.items() if n.startswith("delivered to")), rel=1e-12)
    assert "the reference's 7.6 W in (Kanada et al. 2025, IEEE RA-L (measured)): drawn at a" in out
    assert out_png.stat().st_size > 10_000
    assert main(["budget", str(kanada_path), "--supply", "4.5 V", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["stages"]["DC supply"] > data["stages"]["delivered to unit 1"] > 0
    assert set(data["joint_units"]) == {"unit 1", "unit 2", "fixed unit"}


def test_posture_obstacle_runs_the_papers_sequence(capsys, kanada_path, kanada):
    assert main(["posture", str(kanada_path), "--gait", "obstacle", "--duration", "4",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert "obstacle-aided locomotion at 0.76 cm/s" in data["title"]
    assert [c["name"] for c in data["postures"]] == ["0 s", "2 s", "4 s"]  # the paper's dt
    # each posture's values are the library's for the same sequence (1e-12: same code)
    from wptskin import studies

    sequence, results = studies.obstacle(kanada, duration=4.0, placement=kanada.placement,
                                         side_offset=kanada.robot_width / 2, side=kanada.side)
    np.testing.assert_array_equal(sequence.times, [0.0, 2.0, 4.0])
    for row, r in zip(data["postures"], results, strict=True):
        assert row["l_tx"] == pytest.approx(r.tx_inductance, rel=1e-12)
        assert row["max_efficiency_all_rx_joint_loop"] == pytest.approx(r.joint_as_driven,
                                                                        rel=1e-12)
        assert [row[f"k_{u.name.replace(' ', '_')}"] for u in kanada.units] == pytest.approx(
            list(r.coupling), rel=1e-12)


def test_budget_over_a_gait(tmp_path, capsys, kanada_path, kanada):
    import dataclasses

    from wptskin import studies
    from wptskin.power.gait import gait_power

    out_png = tmp_path / "gait.png"
    assert main(["budget", str(kanada_path), "--gait", "obstacle", "--duration", "4", "--dt",
                 "2", "--supply", "3.6 V", "-o", str(out_png)]) == 0
    out = capsys.readouterr().out
    assert "obstacle gait, 3 postures over 4 s" in out and "brown-outs: none" in out
    design = dataclasses.replace(kanada, power=dataclasses.replace(kanada.power,
                                                                   supply_voltage=3.6))
    result = gait_power(design, "obstacle", steps=16, cycles=3, period=8.0, progress=False,
                        obstacle={**studies.PAPER_OBSTACLE, "duration": 4.0, "dt": 2.0})
    assert not result.brownouts()
    for k, name in enumerate(result.names):  # every printed number, to its decimals
        found = re.search(rf"^{name}: link (\S+)-(\S+) W into the battery board, load "
                          r"(\S+)-(\S+) W, charge (\S+) -> (\S+) %$", out, re.M)
        board, load, charge = (result.board_input[:, k], result.load[:, k],
                               result.charge[:, k])
        for text, want, half in [(found[1], board.min(), 0.5e-3), (found[2], board.max(), 0.5e-3),
                                 (found[3], load.min(), 0.5e-3), (found[4], load.max(), 0.5e-3),
                                 (found[5], 100 * charge[0], 0.05),
                                 (found[6], 100 * charge[-1], 0.05)]:
            assert abs(float(text) - want) <= half + 1e-12, (name, text, want)
    # at 3.6 V the link falls short of two units: their cells drain, the time is printed
    empty = result.time_to_empty()
    assert len(empty) == 2
    for name, seconds in empty.items():
        found = re.search(rf"^{name}: its cell would be empty (\d+) s after", out, re.M)
        assert abs(int(found[1]) - seconds) <= 0.5
    assert out_png.stat().st_size > 10_000


def test_budget_needs_a_power_table(capsys, root):
    fitted = root / "coil_designs" / "kanada2025_metal.toml"
    assert main(["budget", str(fitted)]) == 1
    assert "must have a [power] table" in capsys.readouterr().err


def test_sweep_command_writes_netcdf_and_resumes(tmp_path, capsys, kanada_path, kanada,
                                                kanada_link, printed):
    import xarray as xr

    from wptskin.link import link_summary

    sweep = tmp_path / "s.toml"
    sweep.write_text(f'[sweep]\ndesign = "{kanada_path}"\noutputs = ["joint_loop"]\n'
                     '[sweep.parameters]\n"tx.width" = ["3 cm", "4 cm"]\n'
                     'tx_rx_distance = ["1 cm", "2 cm"]\n')
    out, ckpt = tmp_path / "s.nc", tmp_path / "ckpt"
    args = ["sweep", str(sweep), "-o", str(out), "--checkpoint", str(ckpt), "--workers", "1"]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "4 cases (cartesian: tx.width (2) x tx_rx_distance (2))" in text
    assert "best joint efficiency (joint_loop)" in text and out.exists()
    first = xr.load_dataset(out, engine="h5netcdf")
    eta = first["joint_loop"]
    assert eta.dims == ("tx.width", "tx_rx_distance")
    # the case 4 cm, 1 cm is the design itself: its link's joint_loop, computed here (the
    # same computation: 1e-12); and the printed best is the grid's largest, where it is
    own = link_summary(kanada, kanada_link).joint_loop
    assert float(eta.sel({"tx.width": 0.04, "tx_rx_distance": 0.01})) == pytest.approx(
        own, rel=1e-12)
    found = re.search(r"best joint efficiency \(joint_loop\) (\S+ %) at tx.width = (\S+ m), "
                      r"tx_rx_distance = (\S+ m)", text)
    best = eta.where(eta == eta.max(), drop=True)
    printed.close(found[1], float(eta.max()))
    printed.close(found[2], float(best["tx.width"][0]))
    printed.close(found[3], float(best["tx_rx_distance"][0]))
    assert float(best["tx_rx_distance"][0]) == 0.01  # the nearer RX couple better
    assert main(args) == 0  # every case is in the checkpoint: the same result again
    capsys.readouterr()
    xr.testing.assert_identical(first, xr.load_dataset(out, engine="h5netcdf"))


def test_a_renamed_design_key_is_said_at_the_terminal(edited_design, line_of):
    """The CLI shows wptskin's deprecations, which Python hides outside __main__."""
    path, text = edited_design(("tx_rx_distance = ", "distance = "))
    done = subprocess.run([sys.executable, "-m", "wptskin.cli", "check", str(path)],
                          capture_output=True, text=True)
    assert done.returncode == 0
    line = line_of(text, "distance = ")
    assert (f"{path}:{line}: `layout.distance` is deprecated; use `layout.tx_rx_distance`"
            in done.stderr)


def test_control_characters_in_names_do_not_reach_the_terminal(edited_design, capsys):
    """A name holding ANSI escapes is printed with them escaped (issue 19 point 7)."""
    path, _ = edited_design(('name = "kanada2025"', 'name = "k\\u001b[2J\\u001b[31mred"'))
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out and "k\\x1b[2J\\x1b[31mred" in out
    assert main(["check", str(path), "--json"]) == 0  # JSON escapes them itself
    assert "\x1b" not in capsys.readouterr().out


def test_bad_output_paths_fail_before_any_work(tmp_path, capsys, kanada_path, monkeypatch):
    """issue 19 point 6: -o is checked first; a report into a file never builds."""
    import wptskin.report.build as build

    monkeypatch.setattr(build, "build_document", lambda *a, **k: pytest.fail("built"))
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    assert main(["report", str(kanada_path), "-o", str(blocker)]) == 1
    assert "`directory` must be a folder, not an existing file" in capsys.readouterr().err
    assert main(["report", str(kanada_path), "-o", str(blocker / "sub")]) == 1
    assert "is a file" in capsys.readouterr().err
    for output, message in ((tmp_path, "not an existing folder"),
                            (tmp_path / "g.docx", "must end in a figure format")):
        assert main(["posture", str(kanada_path), "--shape", "C", "-o", str(output)]) == 1
        err = capsys.readouterr().err
        assert err.startswith("wptskin: error: -o/--output: `path` must") and message in err


def test_a_commands_warning_is_one_line(tmp_path, kanada_path):
    # a design beyond the quasi-static model's validity: the warning names the file and
    # line, in one line, as the CLI's errors are (not Python's path:line: Category: text
    # and the source line); run as a user runs it, in a process of its own
    import subprocess
    import sys

    text = kanada_path.read_text(encoding="utf-8").replace('frequency = "6.78 MHz"',
                                                           'frequency = "1 THz"', 1)
    (tmp_path / "measurements").symlink_to(kanada_path.parents[1] / "measurements")
    (tmp_path / "coil_designs").mkdir()
    design = tmp_path / "coil_designs" / "thz.toml"
    design.write_text(text, encoding="utf-8")
    run = subprocess.run([sys.executable, "-m", "wptskin.cli", "check", str(design)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and "DC resistance" in run.stdout
    err = run.stderr.splitlines()
    said = [line for line in err if "quasi-static" in line]
    assert len(said) == 1 and said[0].startswith(f"wptskin: warning: {design}:12:")
    assert not any("ValidityWarning" in line for line in err)


def test_link_refuses_more_touchstone_points_than_fit_in_memory(tmp_path, capsys, kanada_path,
                                                                monkeypatch):
    # the exported Z(f) evaluates the model at every point (tens of kB each): a count
    # that cannot fit is refused at once, naming the option and what fits
    from wptskin.runtime import memory

    monkeypatch.setattr(memory, "available_memory", lambda: 2**30)  # 1 GiB free
    out = tmp_path / "z.s5p"
    assert main(["link", str(kanada_path), "--touchstone", str(out),
                 "--points", "10000000"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("wptskin: error: `--points` must fit in the available memory "
                          "(1 GiB); got 10000000 points") and err.endswith(": ask for fewer.")
    assert not out.exists()

