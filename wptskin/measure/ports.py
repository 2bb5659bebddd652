r"""The impedance a VNA sees at chosen coils of a link: the model of a measurement.

A measurement connects some coils to VNA ports and leaves the others as they are. This
module reduces a :class:`~wptskin.link.Link` to that port matrix:

- a port coil keeps its tuning capacitor if the measured terminals include it
  (``capacitors=True``, the chip capacitors of the skin are part of the coil);
- the TX, when it is not a port but the drive loop is, is the resonator that its
  capacitor closes: it is eliminated with that termination;
- every other coil (an RX or a drive loop that is not a port) is left open: with a
  series capacitor, open terminals carry no current and the coil drops out.

Notes
-----
With the port set P and the terminated resonators T of impedance Z_T (their
capacitors), the currents of T follow from 0 = Z_tp I_p + (Z_tt + Z_T) I_t, so the port
matrix is the Schur complement Z' = Z_pp - Z_pt (Z_tt + Z_T)^{-1} Z_tp.
"""

from __future__ import annotations

import numpy as np

from wptskin.errors import InputError
from wptskin.link import Link

__all__ = ["port_indices", "port_impedance", "port_names", "default_ports"]


def default_ports(design) -> tuple[str, str]:
    """The usual two ports of a measurement: the drive loop (or the TX) and the first RX."""
    first = design.units[0].name
    return ("drive", first) if design.drive_loop is not None else ("tx", first)


def port_names(link: Link) -> tuple[str, ...]:
    """The names a port may be given: "tx", "drive" and each joint unit's name."""
    names = ["tx", *[u.name for u in link.design.units]]
    if "drive" in link.roles:
        names.append("drive")
    return tuple(names)


def port_indices(link: Link, ports) -> list[int]:
    """Coil indices of the ports, given as "tx", "drive" or joint-unit names.

    Raises
    ------
    InputError
        If a name is unknown or repeated, or fewer than one port is given.
    """
    allowed = port_names(link)
    ports = [ports] if isinstance(ports, str) else list(ports)
    if not ports or len(set(ports)) != len(ports) or any(p not in allowed for p in ports):
        raise InputError(f"`ports` must be distinct names among {list(allowed)}; got "
                         f"{ports}.")
    units = [u.name for u in link.design.units]
    rx = link.indices("rx")
    out = []
    for p in ports:
        if p == "tx":
            out.append(link.indices("tx")[0])
        elif p == "drive":
            out.append(link.indices("drive")[0])
        else:
            out.append(rx[units.index(p)])
    return out


def port_impedance(link: Link, frequency, ports, capacitors: bool = True) -> np.ndarray:
    """The impedance matrix at the port coils, the rest terminated as a robot has them.

    Parameters
    ----------
    link : Link
        The placed coils (straight, bent, near metal...).
    frequency : array_like, shape (F,)
        Frequencies [Hz].
    ports : sequence of str
        The coils on VNA ports, in port order: "tx", "drive" or joint-unit names.
    capacitors : bool, optional
        Whether the port terminals include the coils' tuning capacitors (default True).

    Returns
    -------
    numpy.ndarray, shape (F, P, P), complex
        Port impedance matrix [ohm].
    """
    idx = port_indices(link, ports)
    freq = np.atleast_1d(np.asarray(frequency, dtype=float))
    tx = link.indices("tx")[0]
    resonator = tx not in idx and "drive" in link.roles and link.indices("drive")[0] in idx
    bare = [i for i in idx if not capacitors]
    if resonator:
        bare.append(tx)
    z = link.impedance(freq, without=bare)
    if not resonator:
        return z[:, idx][:, :, idx]
    caps = link.capacitances()
    closing = 1 / (1j * 2 * np.pi * freq * (caps["series"][tx] + caps["parallel"][tx]))
    z_pp = z[:, idx][:, :, idx]
    z_pt = z[:, idx, tx]
    z_tt = z[:, tx, tx] + closing
    return z_pp - z_pt[:, :, None] * z_pt[:, None, :] / z_tt[:, None, None]
