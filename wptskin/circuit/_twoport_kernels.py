"""Kernels of the two-port: validated arrays in, arrays out.

The circuit of :mod:`wptskin.circuit.twoport` solved for 1 A into the input port, the
coils with their capacitors, the best resistive load and the resonant frequency of each
side. ``z`` is ``(..., 2, 2)`` [ohm], ``omega`` [rad/s], and a capacitor is any object with
``topology``, ``capacitance`` [F] and ``esr`` [ohm] (a
:class:`~wptskin.circuit.twoport.Compensation`); nothing is checked here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from wptskin.circuit.impedance import with_capacitor

if TYPE_CHECKING:
    from wptskin.circuit.twoport import Compensation

__all__ = ["PerAmpere", "solve_per_ampere", "compensated", "terminated", "resistive_optimum",
           "resonant_frequencies", "capacitor_impedance", "by_side"]


class PerAmpere(NamedTuple):
    """Phasors of the link per ampere into the input port."""

    input_impedance: np.ndarray
    load_voltage: np.ndarray
    load_current: np.ndarray
    coil_voltage: np.ndarray
    coil_current: np.ndarray
    capacitor_voltage: np.ndarray
    capacitor_current: np.ndarray

    @property
    def efficiency(self) -> np.ndarray:
        """Load power over input power [1]."""
        return np.real(self.load_voltage * np.conj(self.load_current)) / np.real(
            self.input_impedance)


def solve_per_ampere(z, omega, load, tx, rx) -> PerAmpere:
    """Solve the circuit for 1 A into the input port.

    The derivation is in :func:`wptskin.circuit.twoport.input_impedance`.
    """
    z11, z12, z21, z22 = z[..., 0, 0], z[..., 0, 1], z[..., 1, 0], z[..., 1, 1]
    zc1 = None if tx is None else capacitor_impedance(tx, omega)
    zc2 = None if rx is None else capacitor_impedance(rx, omega)
    z_rx = terminated(zc2, rx, load)
    z_coil = z11 - z12 * z21 / (z22 + z_rx)
    ones = np.ones_like(z_coil)
    if tx is None:
        z_in, i1, i_c1, v_c1 = z_coil, ones, 0 * ones, 0 * ones
    elif tx.topology == "series":
        z_in, i1, i_c1, v_c1 = z_coil + zc1, ones, ones, zc1 * ones
    else:
        share = 1 / (zc1 + z_coil)
        z_in, i1, i_c1 = zc1 * z_coil * share, zc1 * share, z_coil * share
        v_c1 = z_in
    i2 = -z21 * i1 / (z22 + z_rx)
    if rx is None:
        i_load, i_c2, v_c2 = -i2, 0 * i2, 0 * i2
    elif rx.topology == "series":
        i_load, i_c2, v_c2 = -i2, -i2, -zc2 * i2
    else:
        share = 1 / (zc2 + load)
        i_load, i_c2 = -i2 * zc2 * share, -i2 * load * share
        v_c2 = zc2 * i_c2
    return PerAmpere(
        input_impedance=z_in, load_voltage=load * i_load, load_current=i_load,
        coil_voltage=by_side(z11 * i1 + z12 * i2, z21 * i1 + z22 * i2),
        coil_current=by_side(i1, i2), capacitor_voltage=by_side(v_c1, v_c2),
        capacitor_current=by_side(i_c1, i_c2))


def compensated(z, omega, tx, rx):
    """``z`` with the TX and RX capacitors (None: none) at ports 1 and 2 [ohm]."""
    for port, comp in enumerate((tx, rx)):
        if comp is not None:
            z = with_capacitor(z, port, comp.topology, capacitor_impedance(comp, omega))
    return z


def terminated(zc, comp, load):
    """Impedance of the RX network (capacitor and load) seen from the RX coil."""
    if comp is None:
        return load
    if comp.topology == "series":
        return zc + load
    return zc * load / (zc + load)


def resistive_optimum(zc) -> tuple[np.ndarray, np.ndarray]:
    """The load resistance of maximum efficiency [ohm] and that efficiency [1]."""
    z11, z12, z21, z22 = zc[..., 0, 0], zc[..., 0, 1], zc[..., 1, 0], zc[..., 1, 1]
    a = z11.real
    b = 2 * z11.real * z22.real - np.real(z12 * z21)
    c = z11.real * np.abs(z22) ** 2 - np.real(z12 * z21 * np.conj(z22))
    return np.sqrt(c / a), np.abs(z21) ** 2 / (b + 2 * np.sqrt(a * c))


def resonant_frequencies(z, omega, compensations) -> np.ndarray:
    """1 / (2 pi sqrt(L C)) of each side, L = Im(z_ii) / omega [Hz].

    NaN on a side without a capacitor or with Im(z_ii) <= 0 (not an inductor).
    """
    sides = []
    for port, comp in enumerate(compensations):
        inductance = z[..., port, port].imag / omega
        if comp is None:
            sides.append(np.full(np.shape(inductance), np.nan))
        else:
            with np.errstate(invalid="ignore", divide="ignore"):
                product = np.where(inductance > 0, inductance * comp.capacitance, np.nan)
                sides.append(1 / (2 * np.pi * np.sqrt(product)))
    return by_side(*sides)


def capacitor_impedance(comp: Compensation, omega):
    """ESR + 1/(j omega C) of a capacitor [ohm]."""
    return comp.esr + 1 / (1j * omega * comp.capacitance)


def by_side(first, second) -> np.ndarray:
    """Stack TX and RX values on a last axis of length 2."""
    return np.stack(np.broadcast_arrays(first, second), axis=-1)
