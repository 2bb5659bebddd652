"""The full-bridge rectifier driven by a sinusoidal current."""

import numpy as np
import pytest

from wptskin.circuit.parts import BOLTZMANN_VOLTAGE, PARTS, Diode
from wptskin.circuit.rectifier import RectifierPoint, bridge_rectifier
from wptskin.errors import InputError

PMEG = PARTS["PMEG6010"]


def ideal_diode(series_resistance=0.0):
    # n = 1e-9 makes the exponential part of v_d at most n V_T ln(1 + I / I_s), 1e-10 V
    # for the currents used here; I_s = 1 mA keeps the log small near i = 0 as well.
    return Diode("ideal", saturation_current=1e-3, emission_coefficient=1e-9,
                 series_resistance=series_resistance, junction_capacitance=40e-12)


# --- ideal diodes and pure resistance --------------------------------------------------------

@pytest.mark.parametrize(("dc_voltage", "dc_current"), [(5.0, 0.1), (12.0, 0.02), (3.3, 1.0)])
def test_ideal_diode_limit_is_steigerwald(dc_voltage, dc_current):
    point = bridge_rectifier(ideal_diode(), dc_voltage, dc_current)
    # 2 v_d <= 2 n V_T ln(1 + I_p / I_s) = 4e-10 V at most against V_dc >= 3.3 V: the
    # departure from the ideal bridge is below 2e-10 (relative), so 1e-9 is safe.
    bound = 2e-9 * BOLTZMANN_VOLTAGE * np.log1p(np.pi * dc_current / 2 / 1e-3) / dc_voltage
    assert bound < 2e-10
    assert point.peak_current == pytest.approx(np.pi * dc_current / 2, rel=1e-15, abs=0)
    assert point.input_voltage == pytest.approx(4 * dc_voltage / np.pi, rel=1e-9, abs=0)
    assert point.resistance == pytest.approx(8 * dc_voltage / (np.pi ** 2 * dc_current),
                                             rel=1e-9, abs=0)
    # Load resistance R_L = V_dc / I_dc: R_ac = 8 R_L / pi^2.
    assert point.resistance == pytest.approx(8 / np.pi ** 2 * dc_voltage / dc_current,
                                             rel=1e-9, abs=0)
    # The diode loss is a few n V_T I: tiny in absolute terms, not relative to the output.
    assert 0 < point.diode_loss < 1e-9 * dc_voltage * dc_current


@pytest.mark.parametrize(("dc_voltage", "dc_current", "r_s"),
                         [(5.0, 0.1, 0.5), (0.0, 0.3, 0.05), (12.0, 1.0, 0.2)])
def test_pure_resistance_diode(dc_voltage, dc_current, r_s):
    # Two diodes carry |i| = I_p |sin| with v = |i| R_s: P_d = 2 mean(i^2 R_s) = R_s I_p^2,
    # and V_1 = 4 V_dc / pi + (4 / pi) int_0^pi I_p R_s sin^2 = 4 V_dc / pi + 2 R_s I_p, so
    # R_ac = 8 V_dc / (pi^2 I_dc) + 2 R_s (two R_s in series).
    # The log term is below n V_T / (I_s R_s) <= 6e-11 of the resistive one everywhere
    # (ln(1 + x) <= x); 64-point Gauss-Legendre integrates sin^2 to rounding. Hence 1e-9.
    diode = Diode("resistor", saturation_current=1.0, emission_coefficient=1e-10,
                  series_resistance=r_s, junction_capacitance=0.0)
    assert 1e-10 * BOLTZMANN_VOLTAGE / (1.0 * r_s) < 6e-11
    point = bridge_rectifier(diode, dc_voltage, dc_current)
    ip = np.pi * dc_current / 2
    assert point.diode_loss == pytest.approx(r_s * ip ** 2, rel=1e-9, abs=0)
    assert point.input_voltage == pytest.approx(4 * dc_voltage / np.pi + 2 * r_s * ip,
                                                rel=1e-9, abs=0)
    assert point.resistance == pytest.approx(
        8 * dc_voltage / (np.pi ** 2 * dc_current) + 2 * r_s, rel=1e-9, abs=0)


# --- power balance and a time-domain check ---------------------------------------------------

@pytest.mark.parametrize("diode", [PMEG, ideal_diode(0.3)], ids=["PMEG6010", "resistive"])
@pytest.mark.parametrize(("dc_voltage", "dc_current"),
                         [(5.0, 0.1), (0.0, 0.05), (5.3, 1.2), (24.0, 1e-4)])
def test_power_balance(diode, dc_voltage, dc_current):
    point = bridge_rectifier(diode, dc_voltage, dc_current)
    # (1/2) V_1 I_p = V_dc I_dc + P_d holds algebraically for the quadrature sums: rounding.
    assert 0.5 * point.input_voltage * point.peak_current == pytest.approx(
        dc_voltage * dc_current + point.diode_loss, rel=1e-12, abs=0)
    assert point.input_power == pytest.approx(
        0.5 * point.input_voltage * point.peak_current, rel=1e-12, abs=0)
    assert point.resistance == pytest.approx(point.input_voltage / point.peak_current,
                                             rel=1e-15, abs=0)


@pytest.mark.parametrize(("dc_voltage", "dc_current"),
                         [(5.0, 0.1), (0.0, 0.01), (5.3, 1.0), (12.0, 1e-4)])
def test_against_time_domain_waveform(dc_voltage, dc_current):
    # Sample i(t) = I_p sin(wt) at 2^16 midpoints of a period, build the bridge's input
    # voltage sign(i) (V_dc + 2 v_d(|i|)), and take its in-phase fundamental and the mean
    # diode power 2 v_d(|i|) |i| by the (periodic) midpoint rule. Against adaptive
    # quadrature the library's 64-point Gauss-Legendre is off by up to 1.5e-8 (relative;
    # the log1p near the current zeros), the sampling by up to 4e-9 (the |sin| kinks):
    # 1e-7 is five times their sum.
    n = 2 ** 16
    theta = (np.arange(n) + 0.5) * 2 * np.pi / n
    point = bridge_rectifier(PMEG, dc_voltage, dc_current)
    i = point.peak_current * np.sin(theta)
    v_d = PMEG.voltage(np.abs(i))
    v = np.sign(i) * (dc_voltage + 2 * v_d)
    v1 = 2 * np.mean(v * np.sin(theta))
    quadrature = 2 * np.mean(v * np.cos(theta))
    loss = np.mean(2 * v_d * np.abs(i))
    assert point.input_voltage == pytest.approx(v1, rel=1e-7, abs=0)
    assert point.diode_loss == pytest.approx(loss, rel=1e-7, abs=0)
    # The wave is odd about the current zero, so no quadrature component (rounding only,
    # relative to V_1).
    assert abs(quadrature) < 1e-12 * v1
    # And the DC side: the rectified current's mean is I_dc (midpoint rule on |sin|,
    # error (pi / n)^2 / 12 ~ 2e-10 relative).
    assert np.mean(np.abs(i)) == pytest.approx(dc_current, rel=1e-9, abs=0)


def test_pmeg6010_operating_point():
    # 5 V, 0.1 A out of PMEG6010s. V_1 = (4 / pi) (V_dc + int_0^pi v_d sin), and
    # 0 < int_0^pi v_d(I_p sin t) sin t dt < 2 v_d(I_p) since v_d grows with the current,
    # so R_ac lies between the ideal 8 R_L / pi^2 = 40.5 ohm and that times
    # 1 + 2 v_d(I_p) / V_dc; the efficiency is below 1.
    point = bridge_rectifier(PMEG, 5.0, 0.1)
    ideal = 8 * 50.0 / np.pi ** 2
    v_peak = float(PMEG.voltage(point.peak_current))
    assert ideal < point.resistance < ideal * (1 + 2 * v_peak / 5.0)
    efficiency = 0.5 / point.input_power
    assert 0.8 < efficiency < 1.0


def test_returns_floats():
    point = bridge_rectifier(PMEG, np.float64(5.0), np.float64(0.1))
    assert isinstance(point, RectifierPoint)
    for value in (point.dc_voltage, point.dc_current, point.peak_current, point.input_voltage,
                  point.resistance, point.capacitance, point.diode_loss):
        assert type(value) is float


# --- capacitance and admittance --------------------------------------------------------------

@pytest.mark.parametrize("dc_voltage", [0.0, 1.0, 5.0, 24.0])
def test_capacitance_at_half_the_output_voltage(dc_voltage):
    point = bridge_rectifier(PMEG, dc_voltage, 0.1)
    # Two series pairs of C_j in parallel: C_j at the mean reverse voltage V_dc / 2.
    expected = PMEG.junction_capacitance / (1 + dc_voltage / 2 / PMEG.junction_potential) ** 0.5
    assert point.capacitance == pytest.approx(expected, rel=1e-14, abs=0)
    assert point.capacitance == pytest.approx(float(PMEG.capacitance(dc_voltage / 2)),
                                              rel=1e-15, abs=0)


def test_admittance():
    point = bridge_rectifier(PMEG, 5.0, 0.1)
    f = 6.78e6
    y = point.admittance(f)
    assert y.real == pytest.approx(1 / point.resistance, rel=1e-15, abs=0)
    assert y.imag == pytest.approx(2 * np.pi * f * point.capacitance, rel=1e-15, abs=0)
    assert point.admittance(0.0) == pytest.approx(1 / point.resistance, rel=1e-15, abs=0)


# --- bad input ---------------------------------------------------------------------------------

@pytest.mark.parametrize("dc_current", [0.0, -0.1, np.nan, np.inf])
def test_bad_current(dc_current):
    with pytest.raises(InputError, match="`dc_current` must be a positive current"):
        bridge_rectifier(PMEG, 5.0, dc_current)


@pytest.mark.parametrize("dc_voltage", [-1e-3, -5.0, np.nan, np.inf])
def test_bad_voltage(dc_voltage):
    with pytest.raises(InputError, match="`dc_voltage` must be a non-negative voltage"):
        bridge_rectifier(PMEG, dc_voltage, 0.1)
