"""Calibration fits recover known perturbations from noisy synthetic measurements."""

import dataclasses

import numpy as np
import pytest

from tests.conftest import ROOT
from wptskin.cli import main
from wptskin.design import Calibration
from wptskin.errors import InputError
from wptskin.iotools import parse_design, read_design
from wptskin.iotools.export import with_vna_noise, write_touchstone
from wptskin.link import Link
from wptskin.measure.calibrate import calibrated_design, distance_shifted, fit_calibration
from wptskin.measure.ports import port_impedance

F = np.linspace(5.5e6, 8.0e6, 101)
NOISE = 1e-4


@pytest.fixture(scope="module")
def link(kanada_link):
    """The paper's design's link (the root conftest's ``kanada_link``)."""
    return kanada_link


def perturbed(link):
    """The 'real' coils: extra R on both sides, k 12 % low, capacitors 3 % off."""
    d = link.design
    caps = link.capacitances()
    truth = dataclasses.replace(
        d, calibration={"tx": Calibration(extra_resistance=0.3),
                        "rx": Calibration(extra_resistance=0.15, coupling_scale=0.88)},
        tuning=dataclasses.replace(d.tuning, tx_capacitance=caps["series"][0] * 1.03,
                                   rx_capacitance=caps["series"][1] * 0.97))
    values = {"R_TX extra": 0.3, "R_RX extra": 0.15, "k scale": 0.88,
              "C_TX": caps["series"][0] * 1.03, "C_RX": caps["series"][1] * 0.97}
    return dataclasses.replace(link, design=truth), values


def measured(model_link, ports, seed=7):
    """The model's port matrix Z (F, P, P) [ohm] at F through VNA noise."""
    return with_vna_noise(F, port_impedance(model_link, F, ports), NOISE, seed)


@pytest.mark.parametrize("ports", [["tx", "unit 1"], ["drive", "unit 1"]])
def test_fit_recovers_resistance_coupling_and_capacitance(link, ports):
    truth_link, truth = perturbed(link)
    fit = fit_calibration(link, F, measured(truth_link, ports), ports)
    assert set(fit.values) == set(truth)
    for name, value in truth.items():
        # the errors are those of the noise; 5 sigma, and the recovery must be close in
        # absolute terms too (R to 2 %, k to 0.2 %, C to 0.05 %)
        assert abs(fit.values[name] - value) < 5 * fit.errors[name] + 1e-15, name
        rel = {"R_TX extra": 0.02, "R_RX extra": 0.02, "k scale": 2e-3}.get(name, 5e-4)
        assert fit.values[name] == pytest.approx(value, rel=rel, abs=0), name
    for key in fit.residual_after:
        assert fit.residual_after[key] < 0.005 < 0.05 < fit.residual_before[key], key
    assert fit.at_bound == ()
    assert any(line.startswith("k scale: 0.8") and "(model 1)" in line for line in fit.notes)
    # the fitted design, through a new link, is the fitted model
    again = port_impedance(Link.from_design(fit.design), F, ports)
    assert np.allclose(again, port_impedance(fit.link, F, ports), rtol=1e-12, atol=0)
    notes = dataclasses.replace(link, design=fit.design).calibration_notes
    assert all("fitted to measurement" in n for n in notes)


def test_distance_offset_recovers_the_true_gap(link):
    design = link.design
    far = Link.from_design(dataclasses.replace(design, tx_rx_distance=0.012))
    ports = ["tx", "unit 2"]
    fit = fit_calibration(link, F, measured(far, ports), ports, ["distance_offset"])
    # 2 mm further, found to 10 um (noise 1e-4 on S)
    assert fit.values["distance offset"] == pytest.approx(0.002, abs=1e-5)
    assert fit.design.tx_rx_distance == pytest.approx(0.012, abs=1e-5)


def test_distance_shift_moves_rx_along_its_axis_away_from_the_tx(link):
    moved = distance_shifted(link, 0.003)
    for i in link.indices("rx"):
        shift = moved.coils[i].points - link.coils[i].points
        assert np.allclose(shift, [0, 0, -0.003], rtol=0, atol=1e-15)
    assert np.array_equal(moved.coils[0].points, link.coils[0].points)


def test_one_port_fit(link):
    truth_link, truth = perturbed(link)
    fit = fit_calibration(link, F, measured(truth_link, ["unit 1"]), ["unit 1"],
                          ["extra_resistance", "capacitance"])
    assert set(fit.values) == {"R_RX extra", "C_RX"}
    assert fit.values["R_RX extra"] == pytest.approx(truth["R_RX extra"], rel=0.02, abs=0)


@pytest.mark.parametrize("kwargs, match", [
    ({"parameters": ["size"]}, r"`parameters` must be among"),
    ({"parameters": ["coupling_scale", "distance_offset"]}, "describe the same error"),
    ({"ports": ["tx"]}, r"`ports` must name the measurement's 2 port"),
    ({"ports": ["tx", "unit 7"]}, r"`ports` must be distinct names"),
    ({"band": (7e6, 6e6)}, r"`band` must be \(low, high\)"),
    ({"band": (6.78e6, 6.8e6)}, "must have more points in the band"),
    ({"frequency": F[::-1]}, r"`frequency` must be strictly increasing"),
    ({"frequency": F[:100]}, r"`z` must have shape \(F, N, N\) with F = 100"),
    ({"z": np.ones((F.size, 2, 1))}, r"`z` must have shape \(F, N, N\) with F = 101, one "
     r"matrix per frequency; got shape \(101, 2, 1\)"),
    ({"z": np.full((F.size, 2, 2), np.inf)}, r"`z` must be finite"),
])
def test_bad_requests(link, kwargs, match):
    args = {"frequency": F, "z": measured(link, ["tx", "unit 1"]), "ports": ["tx", "unit 1"],
            **kwargs}
    with pytest.raises(InputError, match=match):
        fit_calibration(link, **args)


def test_bare_drive_ports_show_only_the_tx_capacitor(link):
    ports = ["drive", "unit 1"]
    z = port_impedance(link, F, ports, capacitors=False)
    fit = fit_calibration(link, F, z, ports, ["capacitance"], capacitors=False)
    assert set(fit.values) == {"C_TX"}
    # noise-free data of the model itself: the fit stays at the model's value
    assert fit.values["C_TX"] == pytest.approx(fit.initial["C_TX"], rel=1e-9, abs=0)


def test_nothing_to_fit_is_an_error(link):
    meas = measured(link, ["tx", "unit 1"])
    with pytest.raises(InputError, match="must free at least one parameter"):
        fit_calibration(link, F, meas, ["tx", "unit 1"], ["capacitance"], capacitors=False)


FIT_BLOCK = """
[calibration.fit]
measurement = "bench.s2p"
ports = ["drive", "unit 1"]
parameters = ["extra_resistance", "coupling_scale", "capacitance"]
band = ["6 MHz", "7.5 MHz"]
"""


@pytest.fixture()
def fitted_file(tmp_path, link, kanada_path):
    truth_link, _ = perturbed(link)
    ports = ["drive", "unit 1"]
    write_touchstone(tmp_path / "bench.s2p", F, measured(truth_link, ports))
    path = tmp_path / "design.toml"
    path.write_text(kanada_path.read_text() + FIT_BLOCK)
    return path


def test_design_file_asks_for_calibration(fitted_file, kanada):
    design = read_design(fitted_file)
    assert design.fit.measurement == str(fitted_file.parent / "bench.s2p")
    assert design.fit.band == (6e6, 7.5e6)
    calibrated, fit = calibrated_design(design)
    assert calibrated.fit is None and fit.source == "bench.s2p"
    assert calibrated.name == f"{design.name} [fitted to bench.s2p]"
    assert calibrated.calibration["rx"].coupling_scale == pytest.approx(0.88, rel=2e-3,
                                                                         abs=0)
    notes = Link.from_design(calibrated).calibration_notes
    assert any("fitted to bench.s2p" in n and "k to the TX x 0.88" in n for n in notes)
    assert calibrated_design(kanada)[1] is None


def test_every_cli_output_says_it_is_calibrated(fitted_file, capsys):
    assert main(["link", str(fitted_file)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("CALIBRATED: the model is fitted to bench.s2p")
    assert "k scale: 0.8" in out and "Z21 rms residual" in out
    assert main(["inductance", str(fitted_file), "--json"]) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data["calibration"]["source"] == "bench.s2p"
    assert data["calibration"]["values"]["k scale"] == pytest.approx(0.88, rel=2e-3, abs=0)


@pytest.mark.parametrize("old, new, match, line_of", [
    ('ports = ["drive", "unit 1"]', 'ports = ["drive", "unit 9"]',
     r"`calibration.fit.ports` must be distinct names among", "ports ="),
    ('parameters = ["extra_resistance", "coupling_scale", "capacitance"]',
     'parameters = ["extra_resistance", "coupling"]',
     r"`calibration.fit.parameters\[1\]` must be one of", "parameters ="),
    ('parameters = ["extra_resistance", "coupling_scale", "capacitance"]',
     'parameters = ["coupling_scale", "distance_offset"]', "describe the same error",
     "parameters ="),
    ('band = ["6 MHz", "7.5 MHz"]', 'band = ["6 MHz"]',
     r"`calibration.fit.band` must be an array of exactly 2", "band ="),
    ('band = ["6 MHz", "7.5 MHz"]', 'band = ["7 MHz", "6 MHz"]', "low < high", "band ="),
    ('measurement = "bench.s2p"', 'measurement = 3', "must be a string", "measurement ="),
])
def test_fit_request_errors_name_key_and_line(old, new, match, line_of, kanada_path):
    text = kanada_path.read_text() + FIT_BLOCK.replace(old, new)
    with pytest.raises(InputError, match=match) as info:
        parse_design(text, path="d.toml")
    lines = text.splitlines()
    assert lines[info.value.line - 1].startswith(line_of)


def test_fit_finds_what_the_motors_do_as_the_eddy_solver_does(root):
    # Independent method: the PEEC eddy-current solution for the motor boxes
    # (wptskin.link.environment.metal_effects) against a fit of the model *without* them to
    # the shipped synthetic measurement *with* them (noise 2e-4 on S). The fit's L and R
    # are constants over 5.5-8 MHz while the eddy dL, dR vary slowly with f, so they
    # agree to a few tenths of a percent in L and a few percent in dR, not exactly.
    from wptskin.iotools import read_touchstone
    from wptskin.link.environment import metal_effects

    design = read_design(root / "coil_designs" / "kanada2025_metal.toml")
    effects = {e.name: e for e in metal_effects(design)}
    bare, motors = effects["no metal"], effects["motors"]
    # The synthetic file was written with the design's own (exact) proximity model, so
    # the model fitted is the same design without the motors: the fitted R is theirs.
    fitted = dataclasses.replace(design, metal=())
    m = read_touchstone(root / "measurements" / "synthetic" / "distance_1.0cm_units.s2p")
    fit = fit_calibration(Link.from_design(fitted), m.frequency, m.network.z,
                          ["drive", "unit 1"], ["extra_resistance", "coupling_scale",
                                                "capacitance", "series_inductance"])
    v = fit.values
    # the series inductance is added to the model's L (negative: the motors lower it)
    assert bare.inductance[1] + v["L_RX series"] == pytest.approx(motors.inductance[1],
                                                                  rel=4e-3, abs=0)
    assert bare.inductance[0] + v["L_TX series"] == pytest.approx(motors.inductance[0],
                                                                  rel=4e-3, abs=0)
    assert v["L_RX series"] < 0
    assert v["R_RX extra"] == pytest.approx(motors.resistance[1] - bare.resistance[1],
                                            rel=0.05, abs=0)
    # k scale multiplies M: the solver's M ratio is its k ratio times sqrt(L ratios)
    m_ratio = motors.coupling[0] / bare.coupling[0] * np.sqrt(
        motors.inductance[0] * motors.inductance[1]
        / (bare.inductance[0] * bare.inductance[1]))
    assert v["k scale"] == pytest.approx(m_ratio, rel=3e-3, abs=0)
    assert max(fit.residual_after.values()) < 0.005


# The shipped designs are listed at collection (one test each), so not the ``root`` fixture.
@pytest.mark.parametrize("path", sorted((ROOT / "coil_designs").glob("*.toml")),
                         ids=lambda p: p.name)
def test_shipped_designs_read_and_calibrate(path):
    design, fit = calibrated_design(read_design(path))
    fitted = ("kanada2025_fitted.toml", "kanada2025_calibrated.toml")
    assert (fit is not None) == (path.name in fitted)
    notes = Link.from_design(design).calibration_notes
    if path.name == fitted[0]:  # the shipped fit reaches the synthetic file's noise level
        assert max(fit.residual_after.values()) < 0.005
        assert notes and all(n.endswith("(fitted to distance_1.0cm_units.s2p)")
                             for n in notes)
        # added terms, each stated, the negative L a correction of the model
        assert all(" in series" in n and "a correction of the model" in n for n in notes)
    elif path.name == fitted[1]:  # the TX's pitch fitted to its measured 2.5 uH
        assert fit.residual_after["L_TX"] < 1e-10
        assert design.name == "kanada2025_calibrated [tx.pitch fitted to its measured L]"
        assert notes[0].startswith("TX: tx.pitch fitted 7.0")
