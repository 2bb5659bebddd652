"""How a link is driven: the TX port directly, or the drive loop driving the TX resonator.

:func:`drive_configuration` reduces a :class:`~wptskin.link.Link` to the port matrix of
the coils taking part, the driven port, the loaded ones and the capacitors that close the
resonators; :class:`DriveConfiguration` evaluates its optimum and its efficiency at given
loads (:func:`wptskin.circuit.network_max_efficiency`,
:func:`wptskin.circuit.network_efficiency`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin._display import Display
from wptskin.circuit.network import network_efficiency, network_max_efficiency
from wptskin.link.model import Link

__all__ = ["DriveConfiguration", "drive_configuration"]


@dataclass(frozen=True, repr=False, kw_only=True)
class DriveConfiguration(Display):
    """Who is driven, who is loaded, and what terminates the rest, over frequencies.

    Attributes
    ----------
    via_loop : bool
        The drive loop drives the TX as a resonator (else the TX is driven directly).
    frequency : ndarray, shape (F,)
        Frequencies [Hz].
    z : ndarray, shape (F, n, n)
        Port impedance matrix of the coils taking part [ohm].
    driven : int
        Index (in ``z``) of the driven coil.
    loaded : list of int
        Indices of the loaded coils (the RX).
    termination_capacitance : dict
        Resonators and the capacitor that closes each [F].
    """

    via_loop: bool
    frequency: np.ndarray
    z: np.ndarray
    driven: int
    loaded: list
    termination_capacitance: dict

    def terminations_at(self, index):
        """Termination impedances at the frequencies selected by ``index`` [ohm]."""
        omega = 2 * np.pi * self.frequency[index]
        return {i: 1 / (1j * omega * c) for i, c in self.termination_capacitance.items()} or None

    def optimum(self, index=0):
        """network_max_efficiency at the selected frequency: the jointly optimal loads."""
        return network_max_efficiency(self.z[index], self.driven, self.loaded,
                                      self.terminations_at(index))

    def optimal_loads(self, index=0) -> list:
        """The jointly optimal load of every RX at the selected frequency [ohm]."""
        return list(np.asarray(self.optimum(index).loads).reshape(-1))

    def efficiency(self, index, loads):
        """network_efficiency at the selected frequencies with the given loads."""
        return network_efficiency(self.z[index], self.driven,
                                  dict(zip(self.loaded, loads, strict=True)),
                                  self.terminations_at(index))


def drive_configuration(link: Link, frequency, via_loop: bool, exact: bool = False
                        ) -> DriveConfiguration:
    """The TX driven directly (drive loop left out), or the loop driving the TX resonator.

    ``exact``: the capacitors not rounded to the design's E-series.
    """
    tx, rx = 0, link.indices("rx")
    if not via_loop:
        keep = [tx, *rx]
        z = link.impedance(frequency, exact=exact)[:, keep][:, :, keep]
        return DriveConfiguration(via_loop=False, frequency=frequency, z=z, driven=0,
                                  loaded=list(range(1, len(keep))),
                                  termination_capacitance={})
    caps = link.capacitances(exact)
    c_tx = caps["series"][tx] + caps["parallel"][tx]
    return DriveConfiguration(via_loop=True, frequency=frequency,
                              z=link.impedance(frequency, without=[tx], exact=exact),
                              driven=link.indices("drive")[0], loaded=rx,
                              termination_capacitance={tx: c_tx})
