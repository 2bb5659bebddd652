import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wptskin.circuit.twoport import (
    Compensation,
    best_resistive_load,
    compensated_z,
    detuning_cost,
    efficiency_at_load,
    input_impedance,
    operating_point,
)
from wptskin.errors import InputError, WptskinWarning

F = 6.78e6
W = 2 * np.pi * F
# The paper's coils: TX 2.5 uH / 1.5 ohm, RX 2.1 uH / 0.7 ohm, M = 0.17 uH (k = 0.074).
L1, R1, L2, R2, M = 2.5e-6, 1.5, 2.1e-6, 0.7, 0.17e-6
SIDES = [None, "series", "parallel"]


def coils(l1=L1, r1=R1, l2=L2, r2=R2, m=M, omega=W):
    """z = R + j omega L, shape omega.shape + (2, 2)."""
    omega = np.asarray(omega)[..., None, None]
    return np.diag([r1, r2]) + 1j * omega * np.array([[l1, m], [m, l2]])


def series_caps(l1=L1, l2=L2, omega=W, esr=0.0):
    return (Compensation("series", capacitance=1 / (omega**2 * l1), esr=esr),
            Compensation("series", capacitance=1 / (omega**2 * l2), esr=esr))


def caps(topologies, c1=1 / (W**2 * L1), c2=1 / (W**2 * L2), esr1=0.0, esr2=0.0):
    t1, t2 = topologies
    return (None if t1 is None else Compensation(t1, capacitance=c1, esr=esr1),
            None if t2 is None else Compensation(t2, capacitance=c2, esr=esr2))


# --- hand-computed series-series link at resonance ------------------------------------------

def test_series_series_closed_forms_at_resonance():
    # Textbook closed forms (Zargham & Gulak 2012): Z_in = R1 + w^2 M^2 / (R2 + R_L),
    # eta = w^2 M^2 R_L / ((R2 + R_L)(R1 (R2 + R_L) + w^2 M^2)). Only rounding differs:
    # the reactances cancel to ~1e-14 of 100 ohm.
    z, (tx, rx) = coils(), series_caps()
    loads = np.array([0.5, 2.0, 5.0, 10.0, 50.0])
    wm2 = (W * M) ** 2
    expected_zin = R1 + wm2 / (R2 + loads)
    expected_eta = wm2 * loads / ((R2 + loads) * (R1 * (R2 + loads) + wm2))
    zin = input_impedance(z, F, loads, tx, rx)
    assert zin.real == pytest.approx(expected_zin, rel=1e-12, abs=0)
    assert np.all(np.abs(zin.imag) < 1e-12 * 100)
    assert efficiency_at_load(z, F, loads, tx, rx) == pytest.approx(expected_eta, rel=1e-12,
                                                                     abs=0)


def test_best_resistive_load_is_the_max_efficiency_formula():
    # eta_max = chi / (1 + sqrt(1 + chi))^2 with chi = k^2 Q1 Q2, at R_L = R2 sqrt(1 + chi)
    # (Zargham & Gulak 2012), computed here from k and the Qs, independently of the code.
    k = M / np.sqrt(L1 * L2)
    chi = k**2 * (W * L1 / R1) * (W * L2 / R2)
    eta_max = chi / (1 + np.sqrt(1 + chi)) ** 2
    r_opt = R2 * np.sqrt(1 + chi)
    z, (tx, rx) = coils(), series_caps()
    best = best_resistive_load(z, F, tx, rx)
    assert best.resistance == pytest.approx(r_opt, rel=1e-12, abs=0)
    assert best.efficiency == pytest.approx(eta_max, rel=1e-12, abs=0)
    assert efficiency_at_load(z, F, r_opt, tx, rx) == pytest.approx(eta_max, rel=1e-12, abs=0)
    # It is a maximum: 0.1 % either side loses ~ (1e-3)^2 / 2 relative.
    assert np.all(efficiency_at_load(z, F, r_opt * np.array([0.999, 1.001]), tx, rx) < eta_max)


def test_best_resistive_load_is_a_maximum_for_every_topology():
    # Brute force over a fine logarithmic grid of resistances (1e-4 relative steps).
    z = coils()
    grid = np.geomspace(0.01, 1e4, 200_001)
    for topologies in itertools.product(SIDES, SIDES):
        tx, rx = caps(topologies, esr1=0.05, esr2=0.1)
        best = best_resistive_load(z, F, tx, rx)
        eta = efficiency_at_load(z, F, grid, tx, rx)
        assert best.efficiency >= eta.max() * (1 - 1e-12), topologies
        assert best.efficiency == pytest.approx(eta.max(), rel=1e-7, abs=0), topologies


def test_agrees_with_max_efficiency_z_where_the_optimum_is_resistive():
    # Cross-check with the efficiency module (written separately): at resonance the
    # conjugate-matched optimum of the compensated two-port is a resistance, and lossless
    # capacitors cannot change the maximum over complex loads.
    from wptskin.circuit.efficiency import max_efficiency_z

    z, (tx, rx) = coils(), series_caps()
    complex_opt = max_efficiency_z(compensated_z(z, F, tx, rx))
    assert best_resistive_load(z, F, tx, rx).efficiency == pytest.approx(
        complex_opt.efficiency, rel=1e-12, abs=0)
    assert max_efficiency_z(z).efficiency == pytest.approx(complex_opt.efficiency, rel=1e-12,
                                                           abs=0)
    # A detuned RX wants a reactive load, which a resistance cannot give.
    detuned = coils(l2=1.03 * L2)
    assert (best_resistive_load(detuned, F, tx, rx).efficiency
            < max_efficiency_z(compensated_z(detuned, F, tx, rx)).efficiency - 1e-3)


# --- consistency: power, reciprocity, the two routes, scikit-rf -----------------------------

def _element_sides():
    return st.sampled_from(SIDES)


@settings(max_examples=150, deadline=None)
@given(t1=_element_sides(), t2=_element_sides(),
       detune1=st.floats(0.7, 1.4), detune2=st.floats(0.7, 1.4),
       esr1=st.floats(0, 0.5), esr2=st.floats(0, 0.5),
       k=st.just(0.0) | st.floats(1e-4, 0.5),
       r_load=st.floats(0.1, 300), x_load=st.floats(-100, 100),
       z_source=st.complex_numbers(max_magnitude=50).map(lambda c: abs(c.real) + 1j * c.imag))
def test_power_balance_and_circuit_laws(t1, t2, detune1, detune2, esr1, esr2, k, r_load,
                                        x_load, z_source):
    # P_in = P_L + R1 |I1|^2 / 2 + R2 |I2|^2 / 2 + sum ESR |I_C|^2 / 2 (energy conservation),
    # V = z I for the coils, KVL and KCL at the ports; all to rounding.
    z = coils(m=k * np.sqrt(L1 * L2))
    tx, rx = caps((t1, t2), detune1 / (W**2 * L1), detune2 / (W**2 * L2), esr1, esr2)
    load = r_load + 1j * x_load
    op = operating_point(z, F, load, tx, rx, source_voltage=10.0 + 3.0j,
                         source_impedance=z_source)
    i_coil, i_cap = op.coil_current, op.capacitor_current
    esr = np.array([esr1 if tx else 0.0, esr2 if rx else 0.0])
    losses = 0.5 * (np.array([R1, R2]) @ np.abs(i_coil) ** 2 + esr @ np.abs(i_cap) ** 2)
    assert op.input_power == pytest.approx(op.load_power + losses, rel=1e-9, abs=0)
    assert 0 <= op.efficiency <= 1
    assert op.coil_voltage == pytest.approx(z @ i_coil, rel=1e-9, abs=1e-9)
    assert op.load_voltage == pytest.approx(load * op.load_current, rel=1e-12, abs=0)
    # The source: V_s = Z_S I_in + V_in.
    assert z_source * op.input_current + op.input_voltage == pytest.approx(10 + 3j, rel=1e-9)
    if t1 == "series":   # V_in = V_C + V_1, one current
        assert op.input_voltage == pytest.approx(op.capacitor_voltage[0] + op.coil_voltage[0],
                                                 rel=1e-9, abs=1e-9)
        assert i_cap[0] == pytest.approx(op.input_current, rel=1e-12, abs=0)
    elif t1 == "parallel":   # one voltage, I_in = I_C + I_1
        assert op.capacitor_voltage[0] == pytest.approx(op.input_voltage, rel=1e-12, abs=0)
        assert op.input_current == pytest.approx(i_cap[0] + i_coil[0], rel=1e-9, abs=1e-12)
    if t2 == "series":   # V_2 = V_C + V_L, and the coil current goes to the load (-I_2)
        assert op.coil_voltage[1] == pytest.approx(op.capacitor_voltage[1] + op.load_voltage,
                                                   rel=1e-9, abs=1e-9)
        assert -i_coil[1] == pytest.approx(op.load_current, rel=1e-12, abs=0)
    elif t2 == "parallel":
        assert op.capacitor_voltage[1] == pytest.approx(op.load_voltage, rel=1e-9, abs=1e-12)
        assert -i_coil[1] == pytest.approx(i_cap[1] + op.load_current, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("topologies", list(itertools.product(SIDES, SIDES)))
def test_compensated_z_is_reciprocal_and_matches_the_input_impedance(topologies):
    z = coils()
    tx, rx = caps(topologies, 1.1 / (W**2 * L1), 0.95 / (W**2 * L2), 0.05, 0.1)
    zc = compensated_z(z, F, tx, rx)
    # Reciprocity: a passive network of coils and capacitors has Z12 = Z21.
    assert zc[0, 1] == pytest.approx(zc[1, 0], rel=1e-14, abs=0)
    # Two routes to Z_in: the ladder solved by input_impedance, and Z11 - Z12 Z21/(Z22 + Z_L).
    loads = np.array([1.0, 10.0 - 5j, 100.0 + 20j])
    from_z = zc[0, 0] - zc[0, 1] * zc[1, 0] / (zc[1, 1] + loads)
    assert input_impedance(z, F, loads, tx, rx) == pytest.approx(from_z, rel=1e-12, abs=0)
    # And from the other side: the mirrored link (RX driven, TX loaded) is the same two-port.
    mirrored = compensated_z(z[::-1, ::-1], F, rx, tx)
    assert mirrored[::-1, ::-1] == pytest.approx(zc, rel=1e-12, abs=0)
    from_rx = zc[1, 1] - zc[0, 1] * zc[1, 0] / (zc[0, 0] + loads)
    assert input_impedance(z[::-1, ::-1], F, loads, rx, tx) == pytest.approx(
        from_rx, rel=1e-12, abs=0)


@pytest.mark.parametrize("topologies", list(itertools.product(SIDES, SIDES)))
def test_scikit_rf_cascade(topologies):
    # scikit-rf builds the same circuit from its own elements (series and shunt R-C,
    # cascaded through S-parameters in a 50 ohm reference): the input impedance agrees
    # to ~1e-10 (the conversions to and from S lose a few digits).
    import skrf as rf

    f = np.linspace(6.6e6, 6.96e6, 7)
    z = coils(omega=2 * np.pi * f)
    c1, c2, esr1, esr2 = 230e-12, 250e-12, 0.08, 0.15
    tx, rx = caps(topologies, c1, c2, esr1, esr2)
    load = 12.0 - 3.0j
    media = rf.media.DefinedGammaZ0(rf.Frequency.from_f(f, unit="Hz"), z0=50)

    def element(kind, c, esr):
        branch = media.resistor(esr) ** media.capacitor(c)
        return {None: media.thru(), "series": branch,
                "parallel": media.shunt(branch ** media.short())}[kind]

    chain = (element(topologies[0], c1, esr1) ** rf.Network.from_z(z, frequency=media.frequency)
             ** element(topologies[1], c2, esr2))
    terminated = chain ** media.load((load - 50) / (load + 50))
    assert input_impedance(z, f, load, tx, rx) == pytest.approx(terminated.z[:, 0, 0],
                                                                 rel=1e-9, abs=0)
    assert compensated_z(z, f, tx, rx) == pytest.approx(chain.z, rel=1e-9, abs=1e-9)


def test_vectorised_over_frequency_and_load():
    f = np.linspace(6.7e6, 6.86e6, 5)
    z = coils(omega=2 * np.pi * f)
    tx, rx = caps(("parallel", "series"), esr1=0.1)
    loads = np.array([3.0, 5.0, 8.0, 13.0, 21.0])
    eta = efficiency_at_load(z, f, loads, tx, rx)
    zin = input_impedance(z, f, loads, tx, rx)
    for i in range(len(f)):  # the same numbers, up to the order of floating-point operations
        assert eta[i] == pytest.approx(efficiency_at_load(z[i], f[i], loads[i], tx, rx),
                                       rel=1e-14, abs=0)
        assert zin[i] == pytest.approx(input_impedance(z[i], f[i], loads[i], tx, rx),
                                       rel=1e-14, abs=0)
    op = operating_point(z, f, loads, tx, rx, source_voltage=1.0)
    assert op.coil_current.shape == op.capacitor_voltage.shape == (5, 2)
    assert op.input_power.shape == (5,)
    # Capacitances broadcast too: three RX capacitors at one frequency.
    sweep = Compensation("series", capacitance=np.array([0.9, 1.0, 1.1]) / (W**2 * L2))
    assert efficiency_at_load(coils(), F, 10.0, rx=sweep).shape == (3,)


# --- drive ---------------------------------------------------------------------------------

def test_available_power_goes_into_a_matched_input():
    # Into a conjugate-matched input the source delivers exactly P_avail = |V|^2 / (8 R_S);
    # a mismatched source delivers less (by 1 - |Gamma|^2).
    z, tx, rx = coils(), *caps(("series", "parallel"), 1.05 / (W**2 * L1), esr2=0.1)
    zin = complex(input_impedance(z, F, 10.0, tx, rx))
    op = operating_point(z, F, 10.0, tx, rx, available_power=2.5, source_impedance=zin.conjugate())
    assert op.input_power == pytest.approx(2.5, rel=1e-12, abs=0)
    rs = 50.0
    gamma = (zin - rs) / (zin + rs)
    op = operating_point(z, F, 10.0, tx, rx, available_power=2.5, source_impedance=rs)
    assert op.input_power == pytest.approx(2.5 * (1 - abs(gamma) ** 2), rel=1e-12, abs=0)
    # The same operating point from the source voltage sqrt(8 R_S P).
    by_voltage = operating_point(z, F, 10.0, tx, rx, source_voltage=np.sqrt(8 * rs * 2.5),
                                 source_impedance=rs)
    assert by_voltage.load_power == pytest.approx(op.load_power, rel=1e-14, abs=0)


def test_series_series_currents_voltages_and_power_factor():
    # Hand calculation for an ideal 10 V source: I1 = V / Z_in, |I2| = w M |I1| / (R2 + R_L),
    # capacitor stress |V_C| = |I| / (w C) = w L |I| at resonance, power factor 1.
    z, (tx, rx) = coils(), series_caps()
    r_load = 10.0
    zin = R1 + (W * M) ** 2 / (R2 + r_load)
    op = operating_point(z, F, r_load, tx, rx, source_voltage=10.0)
    i1 = 10.0 / zin
    i2 = W * M * i1 / (R2 + r_load)
    assert np.abs(op.coil_current) == pytest.approx([i1, i2], rel=1e-12, abs=0)
    assert np.abs(op.capacitor_voltage) == pytest.approx([W * L1 * i1, W * L2 * i2],
                                                          rel=1e-12, abs=0)
    assert op.load_power == pytest.approx(0.5 * i2**2 * r_load, rel=1e-12, abs=0)
    assert op.power_factor == pytest.approx(1.0, rel=1e-12, abs=0)
    # Detuned TX (+10 % capacitance): pf = R / sqrt(R^2 + X^2), X = w L1 - 1/(w C).
    c1 = 1.1 / (W**2 * L1)
    x = W * L1 - 1 / (W * c1)
    op = operating_point(z, F, r_load, Compensation("series", capacitance=c1), rx,
                         source_voltage=10.0)
    assert op.power_factor == pytest.approx(zin / np.hypot(zin, x), rel=1e-12, abs=0)
    assert np.angle(op.input_impedance) > 0  # inductive: the current lags


# --- detuning -------------------------------------------------------------------------------

def test_detuning_cost_is_zero_for_unchanged_coils():
    # Capacitors from the design inductances, the "tuned" ones from the coils' impedance:
    # the same numbers up to rounding, so nothing is lost.
    z = coils()
    fixed = series_caps()
    tuned = (Compensation("series", capacitance=1 / (W * z[0, 0].imag)),
             Compensation("series", capacitance=1 / (W * z[1, 1].imag)))
    cost = detuning_cost(z, F, 10.0, fixed, tuned)
    assert cost.efficiency_loss == pytest.approx(0.0, abs=1e-14)
    assert cost.load_power_ratio == pytest.approx(1.0, rel=1e-12, abs=0)
    assert cost.resonance_shift == pytest.approx([0.0, 0.0], abs=1e-6)  # [Hz] of 6.78 MHz
    assert cost.efficiency == pytest.approx(efficiency_at_load(z, F, 10.0, *fixed), rel=1e-14,
                                            abs=0)


def test_bent_skin_detunes_the_series_tx():
    # L_TX + 3 %: the series TX capacitor leaves X = w dL in series with the source. The
    # efficiency does not change (the same current flows through everything on the TX side)
    # but an ideal voltage source delivers R^2 / (R^2 + X^2) of the power; f_r moves by
    # 1/sqrt(1.03) - 1.
    r_load = 10.0
    bent = coils(l1=1.03 * L1)
    cost = detuning_cost(bent, F, r_load, series_caps(), series_caps(l1=1.03 * L1))
    r_in = R1 + (W * M) ** 2 / (R2 + r_load)
    x = W * 0.03 * L1
    assert cost.efficiency_loss == pytest.approx(0.0, abs=1e-14)
    assert cost.load_power_ratio == pytest.approx(r_in**2 / (r_in**2 + x**2), rel=1e-12, abs=0)
    assert cost.resonance_shift[0] == pytest.approx(F * (1 / np.sqrt(1.03) - 1), rel=1e-10,
                                                    abs=0)
    assert cost.resonance_shift[1] == pytest.approx(0.0, abs=1e-6)
    # A source impedance (matched at resonance) changes how much the power suffers.
    soft = detuning_cost(bent, F, r_load, series_caps(), series_caps(l1=1.03 * L1),
                         source_impedance=r_in)
    assert soft.load_power_ratio == pytest.approx(4 * r_in**2 / (4 * r_in**2 + x**2), rel=1e-12,
                                                  abs=0)


def test_metal_near_the_rx_costs_efficiency_and_retuning_recovers_it():
    # L_RX - 4 % and R_RX + 0.2 ohm: with the old capacitor the RX loop keeps a reactance
    # X2 = w dL2, and eta = w^2 M^2 R_L / (R1 |Z2|^2 + w^2 M^2 (R2 + R_L)) with
    # |Z2|^2 = (R2 + R_L)^2 + X2^2 (I1 = 1, I2 = j w M / Z2).
    r_load, l2, r2 = 10.0, 0.96 * L2, R2 + 0.2
    near_metal = coils(l2=l2, r2=r2)
    fixed, tuned = series_caps(), series_caps(l2=l2)
    cost = detuning_cost(near_metal, F, r_load, fixed, tuned)
    wm2 = (W * M) ** 2
    x2 = W * (l2 - L2)
    z2_sq = (r2 + r_load) ** 2 + x2**2
    assert cost.efficiency == pytest.approx(wm2 * r_load / (R1 * z2_sq + wm2 * (r2 + r_load)),
                                            rel=1e-12, abs=0)
    retuned = wm2 * r_load / ((r2 + r_load) * (R1 * (r2 + r_load) + wm2))
    assert cost.efficiency_tuned == pytest.approx(retuned, rel=1e-12, abs=0)
    assert cost.efficiency_loss > 0.01
    # A new load resistance wins some of it back, retuning more.
    assert cost.efficiency < cost.efficiency_best_resistance
    assert cost.efficiency_best_resistance < best_resistive_load(near_metal, F,
                                                                 *tuned).efficiency
    assert cost.resonance_shift[1] == pytest.approx(F * (1 / np.sqrt(0.96) - 1), rel=1e-10,
                                                    abs=0)


# --- bad input ------------------------------------------------------------------------------

def test_bad_compensation():
    with pytest.raises(InputError, match=r"`topology` must be one of 'series', 'parallel'"):
        Compensation("shunt", capacitance=1e-10)
    with pytest.raises(InputError, match=r"`capacitance` must be finite and positive \[F\]"):
        Compensation("series", capacitance=-1e-10)
    with pytest.raises(InputError, match=r"`capacitance` must be finite and positive"):
        Compensation("series", capacitance=[1e-10, np.inf])
    with pytest.raises(InputError, match=r"`esr` must be finite and non-negative \[ohm\]"):
        Compensation("series", capacitance=1e-10, esr=-0.1)
    with pytest.raises(InputError, match="`capacitance` must be a capacitance"):
        Compensation("series", capacitance="220 nH")


def test_bad_link_inputs():
    z = coils()
    with pytest.raises(InputError, match=r"`z` must have shape \(\.\.\., 2, 2\); got shape \(3,"):
        input_impedance(np.eye(3), F, 10.0)
    with pytest.raises(InputError, match="`z` must contain only finite impedances"):
        input_impedance(np.full((2, 2), np.nan), F, 10.0)
    with pytest.raises(InputError, match="`z` must be a complex array"):
        input_impedance([["a", "b"], ["c", "d"]], F, 10.0)
    with pytest.raises(InputError, match=r"`frequency` must be finite and positive \[Hz\]"):
        efficiency_at_load(z, -F, 10.0)
    with pytest.raises(InputError, match=r"`load` must be a passive impedance"):
        efficiency_at_load(z, F, -1.0 + 2j)
    with pytest.raises(InputError, match=r"`load` must be a passive impedance"):
        efficiency_at_load(z, F, [1.0, np.inf])
    with pytest.raises(InputError, match="`tx` must be a Compensation or None"):
        efficiency_at_load(z, F, 10.0, tx="series")
    with pytest.raises(InputError, match="must broadcast against the leading axes of `z`"):
        efficiency_at_load(np.stack([z] * 3), [F, F], 10.0)
    with pytest.raises(InputError, match="must broadcast.*rx.capacitance"):
        efficiency_at_load(z, [F, F], 10.0,
                           rx=Compensation("series", capacitance=[1e-10, 2e-10, 3e-10]))
    with pytest.warns(WptskinWarning, match="negative resistance"):
        efficiency_at_load(coils(r1=-0.1), F, 10.0)


def test_bad_drive_inputs():
    z, (tx, rx) = coils(), series_caps()
    with pytest.raises(InputError, match="exactly one of them"):
        operating_point(z, F, 10.0, tx, rx)
    with pytest.raises(InputError, match="exactly one of them"):
        operating_point(z, F, 10.0, tx, rx, source_voltage=1.0, available_power=1.0)
    with pytest.raises(InputError, match=r"`source_impedance` must have a positive real part"):
        operating_point(z, F, 10.0, tx, rx, available_power=1.0)
    with pytest.raises(InputError, match=r"`available_power` must be finite and positive \[W\]"):
        operating_point(z, F, 10.0, tx, rx, available_power=-1.0, source_impedance=5.0)
    with pytest.raises(InputError, match=r"`source_voltage` must be finite \[V\]"):
        operating_point(z, F, 10.0, tx, rx, source_voltage=np.nan)
    with pytest.raises(InputError, match="`source_impedance` must be a passive impedance"):
        operating_point(z, F, 10.0, tx, rx, source_voltage=1.0, source_impedance=-5.0)


def test_bad_optimum_and_detuning_inputs():
    lossless = coils(r1=0.0, r2=0.0)
    with pytest.raises(InputError, match="`z` must have a lossy input port"):
        best_resistive_load(lossless, F, *series_caps())
    with pytest.raises(InputError, match=r"`fixed` must be a \(tx, rx\) pair"):
        detuning_cost(coils(), F, 10.0, series_caps()[0], series_caps())
    with pytest.raises(InputError, match=r"`tuned` must be a \(tx, rx\) pair"):
        detuning_cost(coils(), F, 10.0, series_caps(), (None, None, None))
