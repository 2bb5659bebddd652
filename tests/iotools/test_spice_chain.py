"""Tests of wptskin.iotools.spice_chain and chain_simulation: netlist text, validation and
ngspice transients.

The netlist and validation tests need no simulator; the transient tests skip when ngspice is
not installed. Each transient runs in well under a second (times in the report).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from wptskin.errors import InputError, WptskinWarning
from wptskin.iotools.chain_simulation import ChainSimulation, simulate_chain
from wptskin.iotools.ngspice import ngspice_available
from wptskin.iotools.spice_chain import DEAD_TIME_FRACTION, ChainCircuit, chain_netlist

needs_ngspice = pytest.mark.skipif(not ngspice_available(), reason="ngspice is not installed")

F = 6.78e6  # Hz
W = 2 * math.pi * F
L = 1e-6  # H
C_RES = 1 / (W**2 * L)  # F, resonant with L at F


def three_coils(**changes) -> ChainCircuit:
    """Drive loop 0, relay 1 (terminated), receiver 2 (loaded), an unused coil 3."""
    ind = np.array([
        [0.3e-6, 0.12e-6, 0.01e-6, 0.02e-6],
        [0.12e-6, 1e-6, 0.15e-6, 0.0],
        [0.01e-6, 0.15e-6, 1.2e-6, 0.0],
        [0.02e-6, 0.0, 0.0, 0.5e-6],
    ])
    args = dict(frequency=F, supply_voltage=12.0, bridge="full", switch_resistance=0.05,
                names=("loop", "relay", "rx", "spare"), inductance=ind,
                resistance=np.array([0.2, 0.5, 0.6, 0.3]),
                series_capacitance=np.array([1.8e-9, C_RES, 0.0, 1e-9]), driven=0,
                loaded=(2,), terminated=(1,), load_current=(0.25,),
                filter_capacitance=220e-9, initial_output_voltage=(9.0,))
    args.update(changes)
    return ChainCircuit(**args)


def lines_starting(text: str, prefix: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith(prefix)]


# --- netlist text --------------------------------------------------------------------------

def test_k_lines_have_the_coupling_factors_of_the_written_coils():
    c = three_coils()
    text = chain_netlist(c, 1e-6, 1e-9)
    k_lines = {line.split()[0]: line.split() for line in lines_starting(text, "K")}
    # coil 3 is not written, so its couplings are not either; 1-2 and 0-1, 0-2 are
    assert set(k_lines) == {"K_0_1", "K_0_2", "K_1_2"}
    for name, (i, j) in {"K_0_1": (0, 1), "K_0_2": (0, 2), "K_1_2": (1, 2)}.items():
        expected = c.inductance[i, j] / math.sqrt(c.inductance[i, i] * c.inductance[j, j])
        assert k_lines[name][1:3] == [f"L_{i}", f"L_{j}"]
        assert float(k_lines[name][3]) == pytest.approx(expected, rel=1e-11, abs=0)


def test_zero_coupling_gets_no_k_line():
    ind = np.array([[1e-6, 0.0], [0.0, 1e-6]])
    c = ChainCircuit(frequency=F, supply_voltage=5.0, bridge="half", switch_resistance=0.1,
                     names=("a", "b"), inductance=ind, resistance=np.array([1.0, 1.0]),
                     series_capacitance=np.array([C_RES, C_RES]), driven=0, terminated=(1,))
    assert lines_starting(chain_netlist(c, 1e-6, 1e-9), "K") == []


def test_every_element_appears():
    c = three_coils()
    text = chain_netlist(c, 2e-6, 1e-9, start_time=1e-6)
    for i in (0, 1, 2):
        assert len(lines_starting(text, f"L_{i} ")) == 1
        assert len(lines_starting(text, f"R_{i} ")) == 1
        assert len(lines_starting(text, f"Vi_{i} ")) == 1
    assert lines_starting(text, "L_3") == []  # the spare coil is not written
    assert lines_starting(text, "C_0 ") == ["C_0 c_0 l_0 1.8e-09"]
    assert lines_starting(text, "C_2") == []  # 0 F: a short
    assert lines_starting(text, "Vi_2 ") == ["Vi_2 acn_2 l_2 0"]
    # the relay is closed on itself (through ground, its only connection)
    assert lines_starting(text, "Vi_1 ") == ["Vi_1 0 c_1 0"]
    assert lines_starting(text, "R_1 ") == ["R_1 r_1 0 0.5"]
    # full bridge: two legs of two switches with body diodes, the coil between sw1 and sw2
    assert len(lines_starting(text, "S_")) == 4
    assert len([x for x in lines_starting(text, "D_") if x.endswith("dbody")]) == 4
    assert lines_starting(text, "R_0 ") == ["R_0 r_0 sw2 0.2"]
    diodes = [x for x in lines_starting(text, "D_2_")]
    assert diodes == ["D_2_1 acp_2 out_2 drect", "D_2_2 acn_2 out_2 drect",
                      "D_2_3 0 acp_2 drect", "D_2_4 0 acn_2 drect"]
    assert lines_starting(text, "Cf_2 ") == ["Cf_2 out_2 0 2.2e-07 IC=9"]
    assert lines_starting(text, "Iload_2 ") == ["Iload_2 ld_2 0 DC 0.25"]
    assert lines_starting(text, "Rload") == []
    assert len(lines_starting(text, ".model drect D(")) == 1
    assert "RON=0.05" in lines_starting(text, ".model swmod SW(")[0]
    assert lines_starting(text, ".tran") == [".tran 1e-09 2e-06 1e-06 1e-09 uic"]
    assert text.rstrip().endswith(".end")
    assert ".control" not in text


def test_gate_timing_has_the_dead_time():
    c = three_coils()
    text = chain_netlist(c, 1e-6, 1e-9)
    period = 1 / F
    (gate_a,) = lines_starting(text, "Vgate_a")
    (gate_b,) = lines_starting(text, "Vgate_b")
    a = [float(x) for x in re.search(r"PULSE\((.*)\)", gate_a).group(1).split()]
    b = [float(x) for x in re.search(r"PULSE\((.*)\)", gate_b).group(1).split()]
    assert a[2] == pytest.approx(DEAD_TIME_FRACTION * period, rel=1e-10, abs=0)
    assert b[2] == pytest.approx((0.5 + DEAD_TIME_FRACTION) * period, rel=1e-10, abs=0)
    for p in (a, b):
        assert p[6] == pytest.approx(period, rel=1e-10, abs=0)
        # on between the 50 % points of the edges for half a period less the dead time
        assert p[3] / 2 + p[5] + p[4] / 2 == pytest.approx(
            (0.5 - DEAD_TIME_FRACTION) * period, rel=1e-10, abs=0)


def test_half_bridge_and_resistance_load():
    c = three_coils(bridge="half", load_current=(), load_resistance=(30.0,))
    text = chain_netlist(c, 1e-6, 1e-9)
    assert len(lines_starting(text, "S_")) == 2
    assert "sw2" not in text
    assert lines_starting(text, "R_0 ") == ["R_0 r_0 0 0.2"]
    assert lines_starting(text, "Rload_2 ") == ["Rload_2 ld_2 0 30"]
    assert lines_starting(text, "Iload") == []


def test_diode_parameters_are_written():
    c = three_coils(diode={"IS": 2e-7, "n": 1.1, "CJO": 1e-10, "TT": 5e-9})
    (model,) = lines_starting(chain_netlist(c, 1e-6, 1e-9), ".model drect")
    assert model == ".model drect D(IS=2e-07 N=1.1 CJO=1e-10 TT=5e-09)"


def test_circuit_is_frozen_and_its_arrays_read_only():
    c = three_coils()
    with pytest.raises(AttributeError):
        c.frequency = 1.0
    with pytest.raises(ValueError):
        c.resistance[0] = 1.0
    assert c.load_current == (0.25,) and c.load_resistance == (None,)


# --- validation ----------------------------------------------------------------------------

@pytest.mark.parametrize(("changes", "message"), [
    ({"frequency": 0.0}, "`frequency` must be a positive frequency"),
    ({"supply_voltage": -1.0}, "`supply_voltage` must be a positive voltage"),
    ({"bridge": "quarter"}, "`bridge` must be one of 'half', 'full'"),
    ({"switch_resistance": 0.0}, "`switch_resistance` must be a positive resistance"),
    ({"names": ("a", "a", "b", "c")}, "`names` must be unique"),
    ({"names": ("a", "b", "c")}, r"`inductance` must have shape \(3, 3\)"),
    ({"inductance": np.eye(4) * 1e-6 + np.triu(np.ones((4, 4)) * 1e-8, 1)},
     "`inductance` must be symmetric"),
    ({"inductance": np.full((4, 4), 1e-6)}, r"coupling factors \|k\| < 1"),
    ({"inductance": np.diag([1e-6, 0.0, 1e-6, 1e-6])}, "positive self-inductances"),
    ({"resistance": np.ones(3)}, r"`resistance` must have shape \(4,\)"),
    ({"resistance": np.array([0.2, 0.0, 0.6, 0.3])}, r"`resistance\[1\]` must be positive"),
    ({"series_capacitance": np.array([-1e-9, 0, 0, 0])}, "`series_capacitance` must be non"),
    ({"driven": 4}, "`driven` must be a coil index"),
    ({"loaded": (5,)}, "`loaded` must hold coil indices"),
    ({"terminated": (2,)}, "must name different coils"),
    ({"loaded": (2, 2)}, "`loaded` must not repeat"),
    ({"load_current": (0.25, 0.1)}, "`load_current` must have one entry per loaded coil"),
    ({"load_resistance": (10.0,)}, r"exactly one of `load_current\[0\]`"),
    ({"load_current": (None,)}, r"exactly one of `load_current\[0\]`"),
    ({"load_current": (-0.1,)}, r"`load_current\[0\]` must be a positive current"),
    ({"initial_output_voltage": (1.0, 2.0)}, "`initial_output_voltage` must have one"),
    ({"initial_output_voltage": (-1.0,)}, "must be a non-negative voltage"),
    ({"filter_capacitance": 0.0}, "`filter_capacitance` must be a positive capacitance"),
    ({"diode": {"XTI": 3.0}}, "`diode` keys must be among"),
    ({"diode": {"IS": 0.0}}, r"`diode\['IS'\]` must be a positive"),
    ({"diode": {"RS": -1.0}}, r"`diode\['RS'\]` must be a non-negative"),
    ({"diode": 3}, "`diode` must be a mapping"),
    ({"bridge": "half", "series_capacitance": np.array([0.0, 0, 0, 0])},
     r"`series_capacitance\[0\]` must be positive for the driven coil of a half bridge"),
])
def test_bad_circuits_are_refused(changes, message):
    with pytest.raises(InputError, match=message):
        three_coils(**changes)


@pytest.mark.parametrize(("args", "message"), [
    ((0.0, 1e-9), "`stop_time` must be a positive time"),
    ((1e-6, 0.0), "`step` must be a positive time"),
    ((1e-6, 2e-6), "`step` must be at most `stop_time`"),
    ((1e-6, 1e-9, 1e-6), "`start_time` must be below `stop_time`"),
])
def test_bad_times_are_refused(args, message):
    with pytest.raises(InputError, match=message):
        chain_netlist(three_coils(), *args)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"settle_periods": 0}, "`settle_periods` must be a whole number of at least 1"),
    ({"average_periods": 1}, "`average_periods` must be a whole number of at least 2"),
    ({"steps_per_period": 10}, "`steps_per_period` must be a whole number of at least 20"),
])
def test_bad_simulation_arguments_are_refused(kwargs, message):
    with pytest.raises(InputError, match=message):
        simulate_chain(three_coils(), **kwargs)


def test_simulate_needs_a_circuit():
    with pytest.raises(InputError, match="`circuit` must be a ChainCircuit"):
        simulate_chain("circuit")


# --- transients ----------------------------------------------------------------------------

@needs_ngspice
@pytest.mark.parametrize("bridge", ["half", "full"])
def test_series_resonance_matches_the_fundamental(bridge):
    # One coil, R = 2 ohm, L = 1 uH, C resonant at 6.78 MHz.
    # The switch node (half bridge) is a 0..V square wave
    #     v(t) = V/2 + (2 V / pi) sum_{n odd} sin(n w t) / n,
    # the full bridge's output a -V..V one with fundamental amplitude 4 V / pi. The series C
    # blocks the DC level; at w the LC impedance vanishes, so the fundamental current has the
    # amplitude I1 = a1 / (R + R_sw) with a1 = 2 V / pi (half) or 4 V / pi (full) and R_sw
    # the on-resistance in the current path, R_on (half) or 2 R_on (full). Hence
    #     coil loss = amplifier output power = I1^2 R / 2 = a1^2 R / (2 (R + R_sw)^2),
    #     switch loss = I1^2 R_sw / 2,     supply power = a1^2 / (2 (R + R_sw)).
    # Harmonic n sees |Z_n| ~ w L (n - 1/n) (113.6 ohm for n = 3), so it carries the power
    # fraction (1/n^2) ((R + R_sw) / |Z_n|)^2: 3.8e-5 for n = 3, less above - negligible.
    # The 2 % dead time shortens the conduction and lets the body diodes (0.7 V) carry the
    # current at the edges: it lowers the fundamental by a few tenths of a percent in
    # power (measured: -0.8 %), so the tolerance is 2 %.
    v_in, r, r_on = 10.0, 2.0, 0.1
    c = ChainCircuit(frequency=F, supply_voltage=v_in, bridge=bridge, switch_resistance=r_on,
                     names=("tx",), inductance=np.array([[L]]), resistance=np.array([r]),
                     series_capacitance=np.array([C_RES]), driven=0)
    # tau = 2 L / (R + R_sw) < 1 us = 7 periods: 100 periods settle to e^-14
    sim = simulate_chain(c, settle_periods=100, average_periods=20, steps_per_period=200)
    assert isinstance(sim, ChainSimulation)
    a1, r_sw = (2 * v_in / math.pi, r_on) if bridge == "half" else (4 * v_in / math.pi,
                                                                      2 * r_on)
    i1 = a1 / (r + r_sw)
    assert sim.coil_loss[0] == pytest.approx(i1**2 * r / 2, rel=0.02, abs=0)
    assert sim.amplifier_output_power == pytest.approx(i1**2 * r / 2, rel=0.02, abs=0)
    assert sim.coil_current_rms[0] == pytest.approx(i1 / math.sqrt(2), rel=0.01, abs=0)
    assert sim.supply_power == pytest.approx(a1**2 / (2 * (r + r_sw)), rel=0.02, abs=0)
    # the switch loss includes the body diodes' dead-time conduction: 10 % tolerance
    assert sim.switch_loss == pytest.approx(i1**2 * r_sw / 2, rel=0.1, abs=0)
    # power balance at the bridge output: the L and C store, not dissipate
    assert sim.amplifier_output_power == pytest.approx(sim.coil_loss[0], rel=1e-3, abs=0)
    assert sim.supply_power == pytest.approx(sim.switch_loss + sim.amplifier_output_power,
                                             rel=1e-6, abs=0)
    assert sim.rectifier_input_power.shape == (0,)
    assert sim.periods == 20
    assert sim.stop_time == pytest.approx(120 / F, rel=1e-12, abs=0)


def coupled(**changes) -> ChainCircuit:
    """Resonant TX and RX, k = 0.2, RX into a full-bridge rectifier and 20 ohm."""
    k = 0.2
    args = dict(frequency=F, supply_voltage=10.0, bridge="half", switch_resistance=0.1,
                names=("tx", "rx"), inductance=np.array([[L, k * L], [k * L, L]]),
                resistance=np.array([0.5, 0.5]), series_capacitance=np.array([C_RES, C_RES]),
                driven=0, loaded=(1,), load_resistance=(20.0,), filter_capacitance=100e-9,
                initial_output_voltage=(8.0,))
    args.update(changes)
    return ChainCircuit(**args)


@needs_ngspice
def test_coupled_chain_conserves_energy():
    # Estimate: R_ac ~ 8 R_L / pi^2 = 16 ohm, RX Q ~ w L / 16.7 = 2.5; the reflected
    # resistance (w M)^2 / 16.7 = 4.3 ohm gives ~3.5 W and v_dc ~ sqrt(P R_L) ~ 8 V (the IC).
    # The filter's R_L C = 2 us = 14 periods: 200 periods settle far below 1 %.
    sim = simulate_chain(coupled(), settle_periods=200, average_periods=20)
    total = sim.switch_loss + sim.coil_loss.sum() + sim.rectifier_input_power.sum()
    assert sim.supply_power == pytest.approx(total, rel=0.01, abs=0)
    assert sim.rectifier_input_power == pytest.approx(
        sim.rectifier_loss + sim.dc_output_power, rel=1e-12, abs=0)
    assert sim.dc_voltage[0] > 5.0
    assert abs(sim.dc_voltage_drift[0]) < 0.01 * sim.dc_voltage[0]
    # resistance load: P = <v^2> / R >= <v>^2 / R (equal up to the ripple)
    assert sim.dc_output_power[0] == pytest.approx(sim.dc_voltage[0] ** 2 / 20.0, rel=0.01,
                                                   abs=0)
    assert 0 < sim.rectifier_loss[0] < sim.rectifier_input_power[0]
    assert sim.coil_loss == pytest.approx(
        np.array([0.5, 0.5]) * sim.coil_current_rms**2, rel=1e-12, abs=0)


@needs_ngspice
def test_unsettled_chain_warns():
    # 1 uF from 0 V through 20 ohm: R C = 20 us = 136 periods, far from settled after 5
    c = coupled(filter_capacitance=1e-6, initial_output_voltage=(0.0,))
    with pytest.warns(WptskinWarning, match="had not settled"):
        sim = simulate_chain(c, settle_periods=5, average_periods=5, steps_per_period=100)
    assert sim.dc_voltage_drift[0] > 0.01 * sim.dc_voltage[0]


@needs_ngspice
def test_relay_chain_with_current_load_conserves_energy():
    # drive loop -> relay (terminated) -> receiver (loaded, constant 0.25 A sink)
    c = three_coils(series_capacitance=np.array([1 / (W**2 * 0.3e-6), C_RES,
                                                  1 / (W**2 * 1.2e-6), 1e-9]))
    sim = simulate_chain(c, settle_periods=300, average_periods=20, steps_per_period=200)
    total = sim.switch_loss + sim.coil_loss.sum() + sim.rectifier_input_power.sum()
    assert sim.supply_power == pytest.approx(total, rel=0.01, abs=0)
    assert sim.coil_loss[3] == 0 and sim.coil_current_rms[3] == 0
    assert sim.dc_output_power[0] == pytest.approx(0.25 * sim.dc_voltage[0], rel=1e-6, abs=0)
