r"""The full-bridge rectifier fed by a series-tuned receiver.

A series-tuned RX forces a nearly sinusoidal current i(t) = I_p sin(wt) into the bridge;
two diodes conduct in each half cycle and the capacitor-filtered output holds V_dc, so
the bridge's input voltage is the square-like wave sign(i) (V_dc + 2 v_d(|i|)). Then::

    I_dc = 2 I_p / pi,
    V_1 = (2 / pi) int_0^pi (V_dc + 2 v_d(I_p sin t)) sin t dt
        = (4 / pi) V_dc + (4 / pi) int_0^pi v_d(I_p sin t) sin t dt,

V_1 being the input voltage's fundamental, in phase with i; the bridge's input
resistance is R_ac = V_1 / I_p, which for ideal diodes is 8 V_dc / (pi^2 I_dc) =
8 R_L / pi^2 (Steigerwald 1988; Kazimierczuk & Czarkowski, *Resonant Power Converters*,
ch. 3). Two diodes carry |i| at any instant, so the four dissipate

    P_d = (2 / pi) int_0^pi v_d(I_p sin t) I_p sin t dt,

and (1/2) V_1 I_p = V_dc I_dc + P_d,
with v_d(i) = n V_T ln(1 + i / I_s) + i R_s, integrated by Gauss-Legendre quadrature.

Junction capacitance: while the input voltage swings between its two levels all four
diodes are off and the input sees their capacitances, two pairs of two in series, C_j in
all at the mean reverse voltage V_dc / 2. To first order it appears as a capacitance C_j
in parallel with R_ac (the charge it takes near each current zero is that of C_j swung
through 2 (V_dc + 2 v_d)); the ngspice comparison (:mod:`wptskin.power.spice`) shows how
good that is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin._display import Display
from wptskin.circuit.parts import Diode
from wptskin.errors import InputError

__all__ = ["RectifierPoint", "bridge_rectifier"]

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(64)
_THETA = (_NODES + 1) * np.pi / 2  # nodes on (0, pi)
_W = _WEIGHTS * np.pi / 2


@dataclass(frozen=True, repr=False, kw_only=True)
class RectifierPoint(Display):
    """The bridge at one DC operating point.

    Attributes
    ----------
    dc_voltage, dc_current : float
        Output voltage [V] and current [A].
    peak_current : float
        Amplitude I_p of the sinusoidal input current through the diodes [A].
    input_voltage : float
        Amplitude of the input voltage's fundamental [V].
    resistance : float
        R_ac = input_voltage / peak_current [ohm].
    capacitance : float
        The bridge's junction capacitance seen at its input [F].
    diode_loss : float
        Conduction loss of the four diodes [W].
    """

    dc_voltage: float
    dc_current: float
    peak_current: float
    input_voltage: float
    resistance: float
    capacitance: float
    diode_loss: float

    @property
    def input_power(self) -> float:
        """AC power into the bridge [W]: V_dc I_dc + diode loss."""
        return self.dc_voltage * self.dc_current + self.diode_loss

    def admittance(self, frequency: float) -> complex:
        """Input admittance 1 / R_ac + j omega C [S]."""
        return 1.0 / self.resistance + 2j * np.pi * frequency * self.capacitance


def bridge_rectifier(diode: Diode, dc_voltage: float, dc_current: float) -> RectifierPoint:
    """The bridge delivering ``dc_current`` [A] at ``dc_voltage`` [V].

    Raises
    ------
    InputError
        If the current is not positive or the voltage is negative.
    """
    if not dc_current > 0 or not np.isfinite(dc_current):
        raise InputError(f"`dc_current` must be a positive current [A]; got {dc_current!r}.")
    if not dc_voltage >= 0 or not np.isfinite(dc_voltage):
        raise InputError(f"`dc_voltage` must be a non-negative voltage [V]; got "
                         f"{dc_voltage!r}.")
    peak = np.pi * dc_current / 2
    s = np.sin(_THETA)
    vd = diode.voltage(peak * s)
    v1 = 4 / np.pi * dc_voltage + 4 / np.pi * np.sum(_W * vd * s)
    loss = 2 / np.pi * np.sum(_W * vd * peak * s)
    return RectifierPoint(dc_voltage=float(dc_voltage), dc_current=float(dc_current),
                          peak_current=float(peak), input_voltage=float(v1),
                          resistance=float(v1 / peak),
                          capacitance=float(diode.capacitance(dc_voltage / 2)),
                          diode_loss=float(loss))
