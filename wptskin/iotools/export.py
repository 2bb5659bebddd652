"""Export a link's impedance matrix: scikit-rf Network, Touchstone, SPICE subcircuit.

scikit-rf is imported only when a Network or Touchstone file is made, so that
``import wptskin`` stays light.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from wptskin.errors import InputError
from wptskin.iotools.atomic import atomic_path

__all__ = ["to_network", "with_vna_noise", "write_touchstone", "spice_subcircuit",
           "write_spice"]


def _check_z(frequency, z):
    freq = np.atleast_1d(np.asarray(frequency, dtype=float))
    zz = np.asarray(z, dtype=complex)
    if zz.ndim == 2:
        zz = zz[None]
    if zz.ndim != 3 or zz.shape[1] != zz.shape[2] or zz.shape[0] != len(freq):
        raise InputError(f"`z` must have shape (F, N, N) with F = {len(freq)} frequencies; "
                         f"got {zz.shape}.")
    if np.any(freq <= 0) or np.any(np.diff(freq) <= 0):
        raise InputError(f"`frequency` must be positive and increasing; got {freq}.")
    return freq, zz


def to_network(frequency, z, name: str = "wptskin", z0: float = 50.0):
    """A scikit-rf Network from impedance parameters.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Frequencies [Hz], increasing.
    z : array_like, shape (F, N, N)
        Impedance matrices [ohm].
    name : str, optional
        The network's name.
    z0 : float, optional
        Reference impedance of every port for the S-parameters [ohm].

    Returns
    -------
    skrf.Network
    """
    import skrf

    freq, zz = _check_z(frequency, z)
    network = skrf.Network(frequency=skrf.Frequency.from_f(freq, unit="hz"),
                           s=skrf.network.z2s(zz, z0), z0=z0, name=name)
    return network


def with_vna_noise(frequency, z, level: float, seed: int, z0: float = 50.0) -> np.ndarray:
    """Impedances with a VNA's trace noise: complex Gaussian noise added to S.

    Parameters
    ----------
    frequency, z, z0
        As for :func:`to_network`.
    level : float
        Standard deviation of the real and of the imaginary part of the noise added to
        every S-parameter [1] (1e-3 is -60 dB, a typical trace noise at narrow IF
        bandwidth).
    seed : int
        Seed of numpy's default generator: the same seed gives the same noise.

    Returns
    -------
    numpy.ndarray, shape (F, N, N), complex
        The noisy impedance matrices [ohm], symmetrised if ``z`` was symmetric (the
        noise of S_ij and S_ji is the same draw, as the data of a reciprocal device
        averaged by the VNA's firmware would not be; it keeps the file reciprocal).
    """
    import skrf

    freq, zz = _check_z(frequency, z)
    if not np.isfinite(level) or level < 0:
        raise InputError(f"`level` must be a non-negative number; got {level!r}.")
    s = skrf.network.z2s(zz, z0)
    rng = np.random.default_rng(seed)
    noise = level * (rng.standard_normal(s.shape) + 1j * rng.standard_normal(s.shape))
    if np.allclose(zz, np.swapaxes(zz, 1, 2)):
        noise = np.triu(noise) + np.swapaxes(np.triu(noise, 1), 1, 2)
    return skrf.network.s2z(s + noise, z0)


def write_touchstone(path: str | os.PathLike, frequency, z, z0: float = 50.0,
                     comments: str = "") -> Path:
    """Write impedance parameters as a Touchstone file (.sNp, S in MA at ``z0``).

    Parameters
    ----------
    path : str or path-like
        Output file; the extension is replaced by ``.sNp`` for N ports.
    frequency, z, z0
        As for :func:`to_network`.
    comments : str, optional
        Lines written as comments at the top (provenance).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    network = to_network(frequency, z, Path(path).stem, z0)
    target = Path(path).with_suffix(f".s{network.nports}p")
    # return_string: scikit-rf would read a dot in the name ("0.5cm") as an extension
    text = network.write_touchstone(return_string=True, skrf_comment=False, form="ma",
                                    write_z0=False)
    header = "".join(f"! {line}\n" for line in _ascii(comments).splitlines())
    with atomic_path(target) as tmp:
        tmp.write_text(header + text)
    return target


def spice_subcircuit(name: str, coils: Sequence[str], inductance, resistance,
                     series_capacitance=None, parallel_capacitance=None,
                     comment: str = "") -> str:
    """A SPICE subcircuit of coupled coils with their resistances and capacitors.

    Parameters
    ----------
    name : str
        Subcircuit name.
    coils : sequence of str
        Coil names, N of them; the subcircuit's nodes are ``<coil>_p <coil>_n`` in order.
    inductance : array_like, shape (N, N)
        Inductance matrix [H]; the off-diagonal terms become one K line per pair.
    resistance : array_like, shape (N,)
        Series resistance of each coil [ohm].
    series_capacitance, parallel_capacitance : array_like of shape (N,), optional
        Capacitors in series with each coil's port, or across the coil (its self-
        capacitance or a parallel tuning capacitor) [F]; 0 or NaN for none.
    comment : str, optional
        Comment lines (provenance), written as ``*`` lines in ASCII.

    Returns
    -------
    str
        The netlist text: for each coil, port+ -> series C -> R -> L -> port-, with the
        parallel C across R and L.
    """
    lmat = np.asarray(inductance, dtype=float)
    n = len(coils)
    res = np.asarray(resistance, dtype=float)
    if lmat.shape != (n, n) or res.shape != (n,):
        raise InputError(f"`inductance` must be ({n}, {n}) and `resistance` ({n},) for "
                         f"{n} coils; got {lmat.shape} and {res.shape}.")
    if np.any(np.diag(lmat) <= 0) or not np.allclose(lmat, lmat.T, rtol=1e-12, atol=0):
        raise InputError("`inductance` must be symmetric with a positive diagonal; got "
                         f"{lmat.tolist()}.")
    k = lmat / np.sqrt(np.outer(np.diag(lmat), np.diag(lmat)))
    if np.any(np.abs(k[~np.eye(n, dtype=bool)]) >= 1):
        raise InputError("`inductance` must give coupling coefficients below 1 in "
                         "magnitude; got a pair at or above it.")
    series = _optional(series_capacitance, n, "series_capacitance")
    parallel = _optional(parallel_capacitance, n, "parallel_capacitance")
    tags = [_tag(c) for c in coils]
    nodes = " ".join(f"{t}_p {t}_n" for t in tags)
    lines = [f"* {line}" for line in (_ascii(comment) or "wptskin coupled coils").splitlines()]
    lines.append(f".SUBCKT {_tag(name)} {nodes}")
    for i, t in enumerate(tags):
        start = f"{t}_p"
        if series[i] > 0:
            lines.append(f"C_{t}_s {t}_p {t}_c {series[i]:.9e}")
            start = f"{t}_c"
        lines.append(f"R_{t} {start} {t}_l {res[i]:.9e}")
        lines.append(f"L_{t} {t}_l {t}_n {lmat[i, i]:.9e}")
        if parallel[i] > 0:
            lines.append(f"C_{t}_p {start} {t}_n {parallel[i]:.9e}")
    for i in range(n):
        for j in range(i + 1, n):
            lines.append(f"K_{tags[i]}_{tags[j]} L_{tags[i]} L_{tags[j]} {k[i, j]:.9f}")
    lines.append(f".ENDS {_tag(name)}")
    return "\n".join(lines) + "\n"


def write_spice(path: str | os.PathLike, text: str) -> Path:
    """Write a netlist (from :func:`spice_subcircuit`) through a temporary file."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def _optional(values, n, name):
    if values is None:
        return np.zeros(n)
    arr = np.nan_to_num(np.asarray(values, dtype=float), nan=0.0)
    if arr.shape != (n,) or np.any(arr < 0):
        raise InputError(f"`{name}` must be {n} non-negative capacitances [F]; got {values}.")
    return arr


def _ascii(text: str) -> str:
    """Text for ASCII-only formats: unit symbols spelled out, anything else as '?'."""
    for symbol, word in (("µ", "u"), ("Ω", "ohm"), ("°", "deg")):
        text = text.replace(symbol, word)
    return text.encode("ascii", "replace").decode("ascii")


def _tag(text: str) -> str:
    """A SPICE-safe node/element name from free text."""
    return re.sub(r"[^A-Za-z0-9_]+", "_", text).strip("_") or "x"
