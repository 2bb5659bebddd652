
import numpy as np
import pytest

from wptskin.em import ac_resistance, mutual_inductance, self_inductance
from wptskin.errors import WptskinWarning
from wptskin.iotools import read_design
from wptskin.link import Link, coil_parameters


@pytest.fixture(scope="module")
def setup(kanada):
    return kanada, coil_parameters(kanada)


def test_parameters_are_the_level_two_results(setup):
    design, params = setup
    tx, rx1 = design.coils()[:2]
    f = design.frequency
    assert params.names == ("TX", "RX unit 1", "RX unit 2", "RX fixed unit", "drive loop")
    assert params.inductance[0, 0] == pytest.approx(self_inductance(tx, f), rel=1e-14, abs=0)
    assert params.inductance[0, 1] == pytest.approx(mutual_inductance(tx, rx1), rel=1e-14,
                                                    abs=0)
    assert params.resistance[1] == pytest.approx(ac_resistance(rx1, f), rel=1e-14, abs=0)
    assert np.all(params.dc_resistance < params.skin_resistance)
    assert np.all(params.skin_resistance < params.resistance)


def test_q_and_k(setup):
    _, params = setup
    q = params.quality_factor
    assert q[0] == pytest.approx(2 * np.pi * 6.78e6 * params.inductance[0, 0]
                                 / params.resistance[0], rel=1e-14, abs=0)
    k = params.coupling
    assert np.allclose(np.diag(k), 1) and np.all(np.abs(k[0, 1:]) < 0.2)


def test_other_frequency(setup):
    design, _ = setup
    low = coil_parameters(design, "1 MHz")
    assert low.frequency == 1e6 and np.all(low.resistance < coil_parameters(design)
                                           .resistance)


CALIBRATED = '''
[calibration.tx]
inductance = "2.5 uH"
resistance = "1.5 ohm"

[calibration.rx]
extra_resistance = "0.25 ohm"

[tuning]
tx = "series"
rx = "parallel"
tx_self_capacitance = "2 pF"
'''


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory, kanada_path):
    path = tmp_path_factory.mktemp("d") / "cal.toml"
    text = kanada_path.read_text()
    text = text[:text.index("[tuning]")] + text[text.index("# Paper: three joint units"):]
    path.write_text(text + CALIBRATED)
    design = read_design(path)
    # the measured 2.5 uH is below the model's 2.874 uH: met by a negative series L
    with pytest.warns(WptskinWarning, match="which no lead has"):
        return design, Link.from_design(design)


def test_calibration_is_applied_and_reported(setup, calibrated):
    _, plain = setup
    design, link = calibrated
    f = [1e6, 6.78e6]
    lmat = link.inductance(f)
    tx = design.coils()[0]
    # The measured L and R are met at the design frequency by constant series terms,
    # added to the model's L(f) and R(f) (they never replace them).
    assert lmat[1, 0, 0] == pytest.approx(2.5e-6, rel=1e-12, abs=0)
    assert lmat[0, 0, 0] - self_inductance(tx, 1e6) == pytest.approx(
        2.5e-6 - self_inductance(tx, 6.78e6), rel=1e-12, abs=0)
    np.testing.assert_allclose(lmat[1, 1:, 1:], plain.inductance[1:, 1:], rtol=1e-12)
    r = link.resistance(f)
    assert r[1, 0] == pytest.approx(1.5, rel=1e-12, abs=0)
    assert r[0, 0] - ac_resistance(tx, 1e6) == pytest.approx(
        1.5 - ac_resistance(tx, 6.78e6), rel=1e-12, abs=0)
    np.testing.assert_allclose(r[1, 1:4], plain.resistance[1:4] + 0.25, rtol=1e-12)
    assert r[1, 4] == pytest.approx(plain.resistance[4], rel=1e-12, abs=0)  # the loop
    notes = link.calibration_notes
    assert notes[0].startswith("TX: L measured 2.5 µH (model 2.874 µH, straight, free space)"
                               ": -374.2 nH in series, a negative series L")
    # 1.5 ohm less the model's 1.291 ohm (exact proximity effect of the two turns)
    assert "R measured 1.5 Ω (model 1.291 Ω, straight, free space): +0.2087 Ω" in notes[0]
    assert all("+0.25 Ω in series" in n for n in notes[1:]) and len(notes) == 4
    assert not any(n.startswith("drive loop") for n in notes)  # not calibrated


def test_tuning_capacitors_resonate_the_calibrated_coils(calibrated):
    _, link = calibrated
    caps = link.capacitances()
    w = 2 * np.pi * 6.78e6
    assert caps["series"][0] == pytest.approx(1 / (w**2 * 2.5e-6), rel=1e-12, abs=0)
    assert caps["series"][1] == 0 and caps["parallel"][0] == 0
    assert caps["parallel"][1] == pytest.approx(1 / (w**2 * link.inductance(6.78e6)[0, 1, 1]),
                                                rel=1e-12, abs=0)
    assert caps["across_coil"][0] == pytest.approx(2e-12, rel=1e-12, abs=0)
    assert caps["series"][4] == caps["parallel"][4] == 0  # the drive loop is untuned
    z = link.impedance([6.78e6])
    assert z.shape == (1, 5, 5) and np.allclose(z[0], z[0].T)


def test_calibration_shows_in_the_inductance_output(calibrated):
    from wptskin.report.tables import inductance_table

    design, link = calibrated
    table = inductance_table(coil_parameters(design, link=link), design)
    assert "calibrated: TX: L measured 2.5 µH" in table.to_text()
    assert len(table.to_json()["calibrated"]) == 4


def test_link_summary_against_the_zargham_gulak_formula(setup):
    from wptskin.circuit import max_efficiency
    from wptskin.link import link_summary

    design, params = setup
    summary = link_summary(design)
    k = params.coupling[0, 1:4]
    q = params.quality_factor
    # Series-tuned, no mutual resistance: each pair is exactly k^2 Q1 Q2's maximum.
    np.testing.assert_allclose(summary.pair_direct, max_efficiency(k, q[0], q[1:4]),
                               rtol=1e-10)
    # The optimal load of a series-tuned RX is R2 sqrt(1 + k^2 Q1 Q2), resistive.
    np.testing.assert_allclose(summary.pair_load.real,
                               params.resistance[1:4] * np.sqrt(1 + k**2 * q[0] * q[1:4]),
                               rtol=1e-9)
    np.testing.assert_allclose(summary.pair_load.imag, 0, atol=1e-9)
    assert summary.pair_direct.max() < summary.joint_direct < 1
    assert summary.joint_split.sum() == pytest.approx(1, rel=1e-12, abs=0)
    # Through the drive loop the TX is a lossy relay: less than driving it directly.
    assert 0.5 < summary.joint_loop < summary.joint_direct
    assert np.all(summary.pair_loop < summary.pair_direct)
    # The band grid contains 6.78 MHz, where the efficiency is the optimum itself.
    at = np.argmin(np.abs(summary.band_frequency - 6.78e6))
    assert summary.band_efficiency[at] == pytest.approx(summary.joint_loop,
                                                        rel=1e-9, abs=0)
    assert summary.band.passed and summary.band.worst <= summary.joint_loop


def test_link_summary_at_a_design_load(tmp_path, kanada_path):
    from wptskin.link import link_summary

    text = kanada_path.read_text().replace("[drive_loop]", '[load]\nresistance = "5 ohm"\n\n'
                                           "[drive_loop]")
    path = tmp_path / "load.toml"
    path.write_text(text)
    summary = link_summary(read_design(path))
    assert 0 < summary.load_efficiency <= summary.joint_loop
    assert summary.load_split.sum() == pytest.approx(1, rel=1e-12, abs=0)
    assert summary.input_impedance.real > 0


def test_e_series_capacitors_and_their_cost(tmp_path, kanada, kanada_path):
    from wptskin.circuit.tuning import e_series
    from wptskin.link import link_summary

    text = kanada_path.read_text().replace('rx = "series"\n',
                                  'rx = "series"\ne_series = "E12"\n', 1)
    path = tmp_path / "e12.toml"
    path.write_text(text)
    design = read_design(path)
    summary = link_summary(design)
    series = summary.capacitances["series"][:4]
    decade = 10.0 ** np.floor(np.log10(series))
    mantissas = np.asarray(e_series("E12"))  # one decade, 1.0 to 8.2
    assert all(np.min(np.abs(mantissas - m)) < 1e-9 for m in series / decade)
    # Exact capacitors are optimal; rounded ones (up to ~10 % off) cost efficiency at the
    # same loads, but less than the whole link.
    assert 0 < summary.rounding_cost < summary.joint_loop
    exact = link_summary(kanada)
    assert exact.rounding_cost is None
    # Without the band (postures, objects, sweep cases): the same efficiencies at f0,
    # no band response and no rounding cost.
    short = link_summary(design, band=False)
    for name in ("pair_direct", "joint_direct", "pair_loop",
                 "joint_loop", "joint_loads"):
        np.testing.assert_array_equal(getattr(short, name), getattr(summary, name))
    assert short.band is None and short.rounding_cost is None and summary.band is not None
    assert short.band_frequency.size == short.band_efficiency.size == 0


@pytest.mark.parametrize("tuning", ["series", "parallel"])
def test_a_pair_is_the_tx_with_that_rx_alone(tuning, kanada):
    # "alone" means the other receivers removed, not left open: a parallel-tuned coil
    # with an open port is a resonant loop that would absorb power. Independent check:
    # the same design with only that unit.
    import dataclasses

    from wptskin.link import link_summary

    design = dataclasses.replace(kanada, tuning=dataclasses.replace(kanada.tuning, rx=tuning))
    full = link_summary(design)
    for k, unit in enumerate(design.units):
        single = dataclasses.replace(design, units=(unit,), power=None)
        alone = link_summary(single)
        assert full.pair_direct[k] == pytest.approx(alone.pair_direct[0],
                                                        rel=1e-9, abs=0)
        assert full.pair_loop[k] == pytest.approx(
            alone.pair_loop[0], rel=1e-9, abs=0)
    assert np.all(full.pair_direct > 0.6)


@pytest.mark.parametrize("name, radius", [("kanada2025.toml", 0.03),
                                          ("examples/short_three_turn.toml", 0.0225)])
def test_a_bent_coil_keeps_its_winding_s_resistance(name, radius, root):
    """R on a bent body is the straight winding's (same cross-section, same wire length).

    The exact solution on the bent filaments (every cross-section solved as it lies)
    differs by at most 0.4 % at the tightest bend of each design's bending study
    (seen: 0.32 % on the paper's TX in a 3 cm C, 0.12 % on the short design's S).
    """
    from wptskin.link.bending import shape_chain

    design = read_design(root / "coil_designs" / name)
    straight = Link.from_design(design)
    for shape in ("C", "S"):
        bent = Link.from_design(design, design.coils(shape_chain(design, shape, radius)))
        model = bent.resistance(design.frequency)[0]
        np.testing.assert_allclose(model, straight.resistance(design.frequency)[0],
                                   rtol=1e-12)  # equal wire lengths: the same R
        exact = [float(ac_resistance(c, design.frequency, design.proximity))
                 for c in bent.coils]
        np.testing.assert_allclose(model, exact, rtol=4e-3)
