"""The SPICE transient of the power chain, reduced to period-averaged powers.

:func:`simulate_chain` writes a :class:`~wptskin.iotools.spice_chain.ChainCircuit` with
:func:`~wptskin.iotools.spice_chain.chain_netlist` (whose module describes the circuit and
its node names), runs it through :func:`wptskin.iotools.ngspice.run_ngspice` and averages
the waveforms over whole periods into a :class:`ChainSimulation`.

Powers
------
ngspice's time points are not uniform, so :func:`simulate_chain` interpolates every
waveform linearly onto a uniform grid of N points per period over the last P whole periods
and averages the products on that grid (the periodic trapezoidal rule):

- supply power ``V_in <i_supply>``;
- switch loss ``sum_s <v_s i_s>`` over the switch-plus-body-diode pairs (conduction,
  diode and switching losses together);
- amplifier output power ``<v_out i_driven>`` at the bridge output terminals;
- coil loss ``R_i <i_i^2>`` and RMS current ``sqrt(<i_i^2>)``;
- rectifier input power ``<v_ac i_ac>``, DC output power ``<v_dc i_load>``, their
  difference (the rectifier loss) and the DC voltage ``<v_dc>``.

In steady state the energy stored in the reactive elements is periodic, so the supply power
equals switch loss + coil losses + rectifier input powers. The drift of the period-average
DC voltage from the first to the last averaged period is reported as a settling check; a
drift above 1 % of the DC voltage gives a :class:`~wptskin.errors.WptskinWarning`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from wptskin._validate import count
from wptskin.errors import InputError, WptskinError, WptskinWarning
from wptskin.iotools.ngspice import run_ngspice
from wptskin.iotools.spice_chain import ChainCircuit, chain_netlist

__all__ = ["ChainSimulation", "simulate_chain"]

#: Relative drift of the DC voltage over the averaging window that triggers a warning.
SETTLING_TOLERANCE = 0.01


@dataclass(frozen=True, eq=False, kw_only=True)
class ChainSimulation:
    """Period-averaged results of a transient simulation of a :class:`~.ChainCircuit`.

    Attributes
    ----------
    supply_power : float
        Power drawn from the DC supply, V_in times the average supply current [W].
    switch_loss : float
        Sum over the switches (with their body diodes) of the average v * i [W].
    amplifier_output_power : float
        Average of v_out * i_out at the bridge output into the driven coil branch [W].
    coil_loss : numpy.ndarray, shape (n,)
        R_i times the mean square current of each coil; 0 for coils not written [W].
    coil_current_rms : numpy.ndarray, shape (n,)
        RMS current of each coil; 0 for coils not written [A].
    rectifier_input_power : numpy.ndarray, shape (n_loaded,)
        Average AC power into each rectifier, v_ac * i_ac [W].
    rectifier_loss : numpy.ndarray, shape (n_loaded,)
        Rectifier input power minus DC output power [W].
    dc_output_power : numpy.ndarray, shape (n_loaded,)
        Average of v_dc * i_load of each rectifier [W].
    dc_voltage : numpy.ndarray, shape (n_loaded,)
        Average output voltage of each rectifier [V].
    dc_voltage_drift : numpy.ndarray, shape (n_loaded,)
        Average DC voltage over the last averaged period minus that over the first [V].
    periods : int
        Number of whole periods averaged.
    stop_time : float
        End time of the transient [s].
    """

    supply_power: float
    switch_loss: float
    amplifier_output_power: float
    coil_loss: np.ndarray
    coil_current_rms: np.ndarray
    rectifier_input_power: np.ndarray
    rectifier_loss: np.ndarray
    dc_output_power: np.ndarray
    dc_voltage: np.ndarray
    dc_voltage_drift: np.ndarray
    periods: int
    stop_time: float


def _vectors(circuit: ChainCircuit) -> list[str]:
    names = ["v(sw1)", "i(vsupply)"]
    if circuit.legs == 2:
        names.append("v(sw2)")
    for leg in range(1, circuit.legs + 1):
        names += [f"i(vs_hi{leg})", f"i(vs_lo{leg})"]
    names += [f"i(vi_{i})" for i in circuit.written]
    for i in circuit.loaded:
        names += [f"v(acp_{i})", f"v(acn_{i})", f"v(out_{i})", f"i(vload_{i})"]
    return names


def simulate_chain(circuit: ChainCircuit, settle_periods: int = 400,
                   average_periods: int = 20, steps_per_period: int = 200,
                   timeout: float = 300.0) -> ChainSimulation:
    """Simulate ``circuit`` with ngspice and average the powers over whole periods.

    The transient runs for ``settle_periods + average_periods`` periods with a largest
    time step of T / ``steps_per_period``; the waveforms of the last ``average_periods``
    periods are interpolated onto a uniform grid of ``steps_per_period`` points per period
    and averaged (see the module docstring for the quantities).

    Parameters
    ----------
    circuit : ChainCircuit
        The chain to simulate.
    settle_periods : int, optional
        Periods simulated before the averaging window (at least 1).
    average_periods : int, optional
        Whole periods averaged (at least 2, so that the drift can be measured).
    steps_per_period : int, optional
        Points per period of the largest time step and of the averaging grid (at least 20).
    timeout : float, optional
        Wall-clock limit of the ngspice run [s].

    Returns
    -------
    ChainSimulation
        The averaged powers, currents and voltages.

    Raises
    ------
    InputError
        If an argument is out of range.
    WptskinError
        If ngspice is missing or fails.

    Warns
    -----
    WptskinWarning
        If the DC voltage of a rectifier drifts by more than 1 % over the averaging window
        (the chain had not reached its steady state).
    """
    if not isinstance(circuit, ChainCircuit):
        raise InputError(f"`circuit` must be a ChainCircuit; got {type(circuit).__name__}.")
    settle = count(settle_periods, "settle_periods", minimum=1)
    periods = count(average_periods, "average_periods", minimum=2)
    per = count(steps_per_period, "steps_per_period", minimum=20)
    period = circuit.period
    t0 = settle * period
    stop = (settle + periods) * period
    step = period / per
    netlist = chain_netlist(circuit, stop, step, start_time=(settle - 1) * period)
    vectors = _vectors(circuit)
    data = run_ngspice(netlist, vectors, timeout=timeout)
    time = data["time"]
    if time[0] > t0 + 1e-6 * period or time[-1] < stop * (1 - 1e-9):
        raise WptskinError(f"the ngspice output must cover [{t0:g}, {stop:g}] s; "
                         f"got [{time[0]:g}, {time[-1]:g}] s.")
    grid = t0 + np.arange(periods * per) * step

    def wave(name: str) -> np.ndarray:
        return np.interp(grid, time, data[name])

    vin = circuit.supply_voltage
    v_sw1 = wave("v(sw1)")
    supply = vin * float(np.mean(-wave("i(vsupply)")))
    switch_v = [(vin - v_sw1, v_sw1)]
    v_out = v_sw1
    if circuit.legs == 2:
        v_sw2 = wave("v(sw2)")
        switch_v.append((vin - v_sw2, v_sw2))
        v_out = v_sw1 - v_sw2
    switch = 0.0
    for leg, (v_hi, v_lo) in enumerate(switch_v, start=1):
        switch += float(np.mean(v_hi * wave(f"i(vs_hi{leg})")))
        switch += float(np.mean(v_lo * wave(f"i(vs_lo{leg})")))
    n = len(circuit.names)
    coil_loss = np.zeros(n)
    coil_rms = np.zeros(n)
    currents = {}
    for i in circuit.written:
        currents[i] = wave(f"i(vi_{i})")
        mean_square = float(np.mean(currents[i] ** 2))
        coil_loss[i] = circuit.resistance[i] * mean_square
        coil_rms[i] = math.sqrt(mean_square)
    amplifier = float(np.mean(v_out * currents[circuit.driven]))
    m = len(circuit.loaded)
    rect_in = np.zeros(m)
    dc_power = np.zeros(m)
    dc_voltage = np.zeros(m)
    drift = np.zeros(m)
    for j, i in enumerate(circuit.loaded):
        v_ac = wave(f"v(acp_{i})") - wave(f"v(acn_{i})")
        rect_in[j] = float(np.mean(v_ac * currents[i]))
        v_dc = wave(f"v(out_{i})")
        dc_power[j] = float(np.mean(v_dc * wave(f"i(vload_{i})")))
        dc_voltage[j] = float(np.mean(v_dc))
        by_period = v_dc.reshape(periods, per).mean(axis=1)
        drift[j] = float(by_period[-1] - by_period[0])
        if abs(drift[j]) > SETTLING_TOLERANCE * abs(dc_voltage[j]):
            warnings.warn(
                f"The power chain had not settled: the DC voltage of rectifier {j} (coil "
                f"{circuit.names[i]!r}) drifted by {drift[j]:.4g} V over the last {periods} "
                f"periods, more than {SETTLING_TOLERANCE:.0%} of its {dc_voltage[j]:.4g} V; "
                "simulate more settle_periods or give a better initial_output_voltage.",
                WptskinWarning, stacklevel=2)
    for arr in (coil_loss, coil_rms, rect_in, dc_power, dc_voltage, drift):
        arr.flags.writeable = False
    loss = rect_in - dc_power
    loss.flags.writeable = False
    return ChainSimulation(
        supply_power=supply, switch_loss=switch, amplifier_output_power=amplifier,
        coil_loss=coil_loss, coil_current_rms=coil_rms, rectifier_input_power=rect_in,
        rectifier_loss=loss, dc_output_power=dc_power, dc_voltage=dc_voltage,
        dc_voltage_drift=drift, periods=periods, stop_time=stop)
