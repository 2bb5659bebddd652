"""The class-D amplifier: fundamental of the switch-node voltage and the losses."""

import numpy as np
import pytest

from wptskin.circuit.amplifier import AmplifierLoss, amplifier_loss, fundamental_amplitude
from wptskin.circuit.parts import PARTS, ClassDAmplifier, Switch
from wptskin.errors import InputError

# Samples per switching period for the numerical checks. Midpoint samples of a 50 % square
# wave give a discrete fundamental 2 V / (N sin(pi / N)) instead of 2 V / pi, a relative
# error (pi / N)^2 / 6 = 4e-10; the sampled triangle's mean square is off by 4 / N^2 =
# 9e-10. A tolerance of 1e-8 is ten times that and far below any modelling term.
N = 2 ** 16
TOL = 1e-8

SWITCH = Switch("test switch", on_resistance=0.03, gate_charge=2e-9, gate_voltage=5.0)


def amp(bridge, zvs_inductance=1.5e-6, zvs_resistance=0.2, overhead=0.25):
    return ClassDAmplifier("test amp", switch=SWITCH, bridge=bridge, overhead_power=overhead,
                           zvs_inductance=zvs_inductance, zvs_resistance=zvs_resistance)


def switch_node_voltage(bridge, supply):
    """One period of the output square wave at midpoint samples: 0..V (half), -V..V (full)."""
    t = (np.arange(N) + 0.5) / N
    high = t < 0.5
    if bridge == "half":
        return t, np.where(high, supply, 0.0)
    return t, np.where(high, supply, -supply)


def fourier_fundamental(v):
    """Amplitude of the first harmonic of one sampled period, from numpy's FFT."""
    return 2 * abs(np.fft.rfft(v)[1]) / len(v)


def zvs_current_mean_square(bridge, supply, frequency, inductance):
    """Mean square of the tank current: integrate v_L / L over a period, remove the mean.

    Across the tank the voltage is the switch-node square with its DC removed: a +-V/2
    square for the half bridge (node to the mid-point capacitor), +-V for the full bridge.
    """
    _, v = switch_node_voltage(bridge, supply)
    v_l = v - v.mean()
    dt = 1 / (frequency * N)
    # The current at each sample time: v_L is constant over each sample's cell, so the
    # integral up to the cell's middle is the sum of the earlier cells plus half its own.
    i = (np.cumsum(v_l) - v_l / 2) * dt / inductance
    i -= i.mean()
    return np.mean(i * i), i


# --- fundamental_amplitude -----------------------------------------------------------------

@pytest.mark.parametrize(("bridge", "factor"), [("half", 2), ("full", 4)])
@pytest.mark.parametrize("supply", [1.0, 12.0, 48.0])
def test_fundamental_against_fft_of_square_wave(bridge, factor, supply):
    _, v = switch_node_voltage(bridge, supply)
    numeric = fourier_fundamental(v)
    # The closed form 2 V / pi or 4 V / pi, and the FFT of the actual wave (see TOL).
    assert fundamental_amplitude(amp(bridge), supply) == pytest.approx(
        factor * supply / np.pi, rel=1e-15, abs=0)
    assert fundamental_amplitude(amp(bridge), supply) == pytest.approx(numeric, rel=TOL, abs=0)


def test_fundamental_is_a_float_and_linear():
    a = amp("full")
    assert isinstance(fundamental_amplitude(a, np.float64(3.0)), float)
    # Exactly linear in the supply (a product of floats): rounding only.
    assert fundamental_amplitude(a, 6.0) == pytest.approx(2 * fundamental_amplitude(a, 3.0),
                                                          rel=1e-15, abs=0)
    assert fundamental_amplitude(a, 0.0) == 0.0


# --- amplifier_loss ------------------------------------------------------------------------

@pytest.mark.parametrize(("bridge", "n_path"), [("half", 1), ("full", 2)])
@pytest.mark.parametrize("current", [0.3, -1.2, 0.8 - 0.6j])
def test_conduction_loss(bridge, n_path, current):
    a = amp(bridge)
    loss = amplifier_loss(a, 10.0, current, 6.78e6)
    # |I|^2 R_path / 2 with R_path = R_on (half) or 2 R_on (full); a few float products.
    expected = abs(current) ** 2 * n_path * SWITCH.on_resistance / 2
    assert loss.conduction == pytest.approx(expected, rel=1e-14, abs=0)
    assert a.path_resistance == pytest.approx(n_path * SWITCH.on_resistance, rel=1e-15, abs=0)


@pytest.mark.parametrize("bridge", ["half", "full"])
@pytest.mark.parametrize(("supply", "frequency", "inductance"),
                         [(10.0, 6.78e6, 2.2e-6), (24.0, 1e6, 10e-6), (5.0, 13.56e6, 0.5e-6)])
def test_zvs_loss_against_integrated_triangle(bridge, supply, frequency, inductance):
    a = amp(bridge, zvs_inductance=inductance, zvs_resistance=0.15)
    mean_square, i = zvs_current_mean_square(bridge, supply, frequency, inductance)
    # The integrated triangle's peak is V / (8 f L) (half) or V / (4 f L) (full); the
    # samples sit half a step from the corners, so the peak is short by 2 / N (relative).
    peak = supply / ((8 if bridge == "half" else 4) * frequency * inductance)
    assert i.max() == pytest.approx(peak * (1 - 2 / N), rel=1e-12, abs=0)
    expected = mean_square * (a.path_resistance + a.zvs_resistance)
    loss = amplifier_loss(a, supply, 0.5, frequency)
    assert loss.zvs == pytest.approx(expected, rel=TOL, abs=0)


@pytest.mark.parametrize("bridge", ["half", "full"])
def test_zvs_current_is_in_quadrature_with_the_load_current(bridge):
    # The model adds the load and tank losses in R_path separately; that holds when the
    # cross term mean(i_load i_zvs) vanishes, i.e. the load current is in phase with the
    # switch-node fundamental. Check mean((i_load + i_zvs)^2) R_path against the parts.
    supply, frequency, inductance, current = 12.0, 6.78e6, 2.2e-6, 0.9
    a = amp(bridge, zvs_inductance=inductance, zvs_resistance=0.0)
    mean_square, i_zvs = zvs_current_mean_square(bridge, supply, frequency, inductance)
    t, v = switch_node_voltage(bridge, supply)
    # The square's fundamental is +sin(2 pi t) (high in the first half period).
    i_load = current * np.sin(2 * np.pi * t)
    total = np.mean((i_load + i_zvs) ** 2) * a.path_resistance
    loss = amplifier_loss(a, supply, current, frequency)
    # The cross term of the sampled signals vanishes to rounding by symmetry; the rest as TOL.
    assert loss.conduction + loss.zvs == pytest.approx(total, rel=TOL, abs=0)


@pytest.mark.parametrize("bridge", ["half", "full"])
def test_no_zvs_inductor_means_no_zvs_loss(bridge):
    loss = amplifier_loss(amp(bridge, zvs_inductance=None, zvs_resistance=0.5), 10.0, 1.0,
                          6.78e6)
    assert loss.zvs == 0.0
    assert isinstance(loss.zvs, float)


@pytest.mark.parametrize(("bridge", "n_switches"), [("half", 2), ("full", 4)])
def test_gate_and_overhead_loss(bridge, n_switches):
    a = amp(bridge, overhead=0.4)
    frequency = 6.78e6
    loss = amplifier_loss(a, 10.0, 1.0, frequency)
    # N Q_G V_G f: a product of four floats, rounding only.
    expected = n_switches * SWITCH.gate_charge * SWITCH.gate_voltage * frequency
    assert a.switches == n_switches
    assert loss.gate == pytest.approx(expected, rel=1e-15, abs=0)
    assert loss.overhead == 0.4
    # The gate loss does not depend on the load current or the supply.
    assert amplifier_loss(a, 30.0, 0.0, frequency).gate == loss.gate


def test_total_is_the_sum():
    loss = amplifier_loss(PARTS["EPC9065"], 12.0, 0.7, 6.78e6)
    assert isinstance(loss, AmplifierLoss)
    parts = (loss.conduction, loss.zvs, loss.gate, loss.overhead)
    assert all(p > 0 for p in parts)
    assert loss.total == pytest.approx(sum(parts), rel=1e-15, abs=0)


def test_epc9065_loss_values():
    # The paper's amplifier at 12 V, 0.7 A, 6.78 MHz, from the closed forms by hand:
    # conduction 0.7^2 * 0.048 / 2; tank peak 12 / (4 f 2.2 uH), rms^2 peak^2 / 3 in
    # 0.048 + 0.1 ohm; gate 4 * 1.6 nC * 5 V * f; overhead 0.3 W.
    f = 6.78e6
    loss = amplifier_loss(PARTS["EPC9065"], 12.0, 0.7, f)
    peak = 12.0 / (4 * f * 2.2e-6)
    assert loss.conduction == pytest.approx(0.7 ** 2 * 0.048 / 2, rel=1e-14, abs=0)
    assert loss.zvs == pytest.approx(peak ** 2 / 3 * 0.148, rel=1e-14, abs=0)
    assert loss.gate == pytest.approx(4 * 1.6e-9 * 5.0 * f, rel=1e-14, abs=0)
    assert loss.overhead == 0.3


def test_bad_frequency_or_supply():
    with pytest.raises(InputError, match="`frequency` must be a positive frequency"):
        amplifier_loss(PARTS["EPC9065"], 12.0, 1.0, 0.0)
    with pytest.raises(InputError, match="`supply_voltage` must be a non-negative"):
        amplifier_loss(PARTS["EPC9065"], -1.0, 1.0, 6.78e6)
