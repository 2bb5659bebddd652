r"""The voltage-mode class-D amplifier: output voltage and losses.

A class-D bridge switched at f with 50 % duty makes a square wave at its output: 0..V_in
for a half bridge (DC blocked by the series capacitor), -V_in..V_in for a full bridge.
A series-resonant load passes only the fundamental, of amplitude

    V_1 = (2 / pi) V_in (half bridge),   V_1 = (4 / pi) V_in (full bridge),

so the amplifier is a sinusoidal source V_1 behind the on-resistance of the switches in
the current path, R_path = R_on (half) or 2 R_on (full) (Kazimierczuk, *RF Power
Amplifiers*, 2nd ed., ch. 6). Harmonics are neglected: the third sees |Z| of a Q ~ 70
resonator detuned by a factor 3 and carries a fraction (R / |Z_3|)^2 / 9 of the power.

Losses besides the load current's I^2 R_path:

- ZVS tank: an inductor L_zvs across the switch node(s) carries a triangular current of
  peak V_in / (8 f L_zvs) (half bridge, from the node to the mid-point capacitor: a
  +-V_in/2 square) or V_in / (4 f L_zvs) (full bridge, between the nodes: +-V_in); its
  rms, I_pk / sqrt(3), is in quadrature with the load current, so the switches and the
  inductor's resistance dissipate I_zvs,rms^2 (R_path + R_zvs). With ZVS there is no
  switching loss (Kazimierczuk, sec. 6.12).
- Gate drive: N_switches Q_G V_GS f (the gate charge is dumped every cycle).
- Overhead: the logic, oscillator and gate drivers' quiescent power, constant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin import _validate
from wptskin._display import Display
from wptskin.circuit.parts import ClassDAmplifier

__all__ = ["fundamental_amplitude", "AmplifierLoss", "amplifier_loss"]


def fundamental_amplitude(amplifier: ClassDAmplifier, supply_voltage: float) -> float:
    """Amplitude of the output voltage's fundamental [V] from the DC supply [V]."""
    return (2.0 if amplifier.bridge == "half" else 4.0) / np.pi * float(supply_voltage)


@dataclass(frozen=True, repr=False, kw_only=True)
class AmplifierLoss(Display):
    """The amplifier's losses [W] at one operating point.

    Attributes
    ----------
    conduction : float
        The load current's loss in the switches, |I|^2 R_path / 2.
    zvs : float
        The ZVS tank current's loss in the switches and the tank inductor.
    gate : float
        Gate-drive loss.
    overhead : float
        Logic and driver quiescent power.
    """

    conduction: float
    zvs: float
    gate: float
    overhead: float

    @property
    def total(self) -> float:
        """Sum of the losses [W]."""
        return self.conduction + self.zvs + self.gate + self.overhead


def amplifier_loss(amplifier: ClassDAmplifier, supply_voltage: float, current_amplitude,
                   frequency: float) -> AmplifierLoss:
    """Losses of the amplifier delivering a sinusoidal current.

    Parameters
    ----------
    amplifier : ClassDAmplifier
        The amplifier.
    supply_voltage : float
        DC input V_in [V].
    current_amplitude : float
        Amplitude of the output current [A].
    frequency : float
        Switching frequency [Hz].

    Returns
    -------
    AmplifierLoss
    """
    i = float(abs(current_amplitude))
    _validate.positive(frequency, "frequency", "frequency")
    _validate.non_negative(supply_voltage, "supply_voltage", "voltage")
    r_path = amplifier.path_resistance
    zvs = 0.0
    if amplifier.zvs_inductance is not None:
        swing = 8.0 if amplifier.bridge == "half" else 4.0
        peak = supply_voltage / (swing * frequency * amplifier.zvs_inductance)
        zvs = (peak / np.sqrt(3)) ** 2 * (r_path + amplifier.zvs_resistance)
    sw = amplifier.switch
    return AmplifierLoss(conduction=0.5 * i * i * r_path, zvs=float(zvs),
                         gate=amplifier.switches * sw.gate_charge * sw.gate_voltage * frequency,
                         overhead=amplifier.overhead_power)
