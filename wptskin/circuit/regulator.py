r"""The linear regulator: dropout, ground current and loss.

A PNP low-dropout regulator passes its load current I_out from input to output and draws
a ground current I_gnd(I_out) besides, so I_in = I_out + I_gnd. It regulates while
V_in >= V_out + V_do(I_out) (the dropout voltage) and V_in <= V_in,max; below that the
pass transistor saturates and V_out = V_in - V_do. It dissipates

    P = (V_in - V_out) I_out + V_in I_gnd

(Microchip MIC2915x datasheet DS20005685, "Application information"). Dropout and
ground current are interpolated linearly in the datasheet's tables. Above V_in,max or
the current limit the point is flagged out of regulation but its output is left at
V_out: what the part then does (shut down, fold back) is not modelled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin import _validate
from wptskin._display import Display
from wptskin.circuit.parts import LinearRegulator

__all__ = ["RegulatorPoint", "regulator_point", "dropout_voltage", "ground_current",
           "minimum_input_voltage"]


def _lookup(table, current) -> float:
    rows = np.asarray(table, dtype=float)
    return float(np.interp(current, rows[:, 0], rows[:, 1]))


def dropout_voltage(regulator: LinearRegulator, output_current: float) -> float:
    """Dropout voltage at an output current [V]."""
    return _lookup(regulator.dropout, output_current)


def ground_current(regulator: LinearRegulator, output_current: float) -> float:
    """Ground current at an output current [A]."""
    return _lookup(regulator.ground_current, output_current)


def minimum_input_voltage(regulator: LinearRegulator, output_current: float) -> float:
    """The lowest input voltage that keeps the output in regulation [V]."""
    return regulator.output_voltage + dropout_voltage(regulator, output_current)


@dataclass(frozen=True, repr=False, kw_only=True)
class RegulatorPoint(Display):
    """The regulator at one operating point (SI units).

    Attributes
    ----------
    input_voltage, output_voltage : float
        [V].
    output_current, ground_current, input_current : float
        [A].
    in_regulation : bool
        V_out + V_do <= V_in <= V_in,max and I_out within the current limit.
    loss : float
        (V_in - V_out) I_out + V_in I_gnd [W].
    """

    input_voltage: float
    output_voltage: float
    output_current: float
    ground_current: float
    input_current: float
    in_regulation: bool
    loss: float


def regulator_point(regulator: LinearRegulator, input_voltage: float,
                    output_current: float) -> RegulatorPoint:
    """The regulator with ``input_voltage`` [V] and a load of ``output_current`` [A].

    Raises
    ------
    InputError
        If the voltage or the current is negative or not finite.
    """
    v_in = _validate.non_negative(input_voltage, "input_voltage", "voltage")
    i_out = _validate.non_negative(output_current, "output_current", "current")
    i_gnd = ground_current(regulator, i_out)
    drop = dropout_voltage(regulator, i_out)
    regulating = (v_in >= regulator.output_voltage + drop
                  and v_in <= regulator.max_input_voltage
                  and i_out <= regulator.current_limit)
    v_out = regulator.output_voltage if regulating else max(
        min(v_in - drop, regulator.output_voltage), 0.0)
    return RegulatorPoint(input_voltage=v_in, output_voltage=v_out, output_current=i_out,
                          ground_current=i_gnd, input_current=i_out + i_gnd,
                          in_regulation=bool(regulating),
                          loss=(v_in - v_out) * i_out + v_in * i_gnd)
