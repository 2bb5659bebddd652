"""A design's windings alone: their L and R without any other coil or metal.

What a calibration's measured L and R are compared with (:func:`coil_alone`,
:func:`coil_inductance`, :func:`coil_resistance`), and what :class:`wptskin.link.Link`
scales to a placed coil's wire length (:func:`winding_resistance`,
:func:`winding_length`); each is memoised. :func:`filament_resistance` is the AC
resistance of any placed coil, kept in the disk cache (the exact proximity solution takes
seconds over a measurement's grid).
"""

from __future__ import annotations

import functools

import numpy as np

from wptskin.em import ac_resistance, external_inductance, internal_inductance
from wptskin.geometry import Filament
from wptskin.link._cache_keys import coil_key_parts
from wptskin.runtime.cache import cached

__all__ = ["coil_alone", "coil_inductance", "coil_resistance", "winding_resistance",
           "winding_length", "filament_resistance"]


def coil_alone(winding, frequency: float, proximity: str = "exact") -> tuple[float, float]:
    """Self-inductance and AC resistance of a winding alone (no other coil, no metal).

    Parameters
    ----------
    winding : Winding
        The winding (:class:`wptskin.design.Winding`, placement-free).
    frequency : float
        Frequency [Hz].
    proximity : {"exact", "ferreira", "none"}, optional
        The proximity-effect model (:func:`wptskin.em.ac_resistance`; the design's
        ``proximity``).

    Returns
    -------
    (float, float)
        L [H] with the internal inductance at ``frequency``, and R [ohm] with skin and
        proximity effect: what a calibration's measured L and R are compared with.
        Each is kept (:func:`coil_inductance`, :func:`coil_resistance`).
    """
    return coil_inductance(winding, frequency), coil_resistance(winding, frequency,
                                                                proximity)


@functools.lru_cache(maxsize=64)
def coil_inductance(winding, frequency: float) -> float:
    """Self-inductance of a winding alone at ``frequency`` [H] (a memo of the last 64)."""
    coil = winding.filament("coil")
    return float(external_inductance(coil) + internal_inductance(coil, frequency))


@functools.lru_cache(maxsize=256)
def winding_resistance(winding, frequency: tuple, proximity: str = "exact") -> np.ndarray:
    """AC resistance of a winding alone at each frequency [ohm], shape (F,) (a memo).

    Parameters
    ----------
    winding : Winding
        The winding (placement-free).
    frequency : tuple of float
        Frequencies [Hz].
    proximity : {"exact", "ferreira", "none"}, optional
        The proximity-effect model (:func:`wptskin.em.ac_resistance`).
    """
    out = np.array(filament_resistance(winding.filament("coil"), np.array(frequency),
                                       proximity), dtype=float).reshape(-1)
    out.setflags(write=False)
    return out


#: The modules that compute a coil's AC resistance (their source is in its cache key).
_RESISTANCE_MODULES = ("wptskin.em.resistance", "wptskin.em.multipole", "wptskin.em.proximity",
                       "wptskin.em.skin", "wptskin.em.wire", "wptskin.em.field",
                       "wptskin.em.inductance", "wptskin.em._segments", "wptskin.em._arcs")


def filament_resistance(coil: Filament, freq: np.ndarray, proximity: str) -> np.ndarray:
    """:func:`wptskin.em.ac_resistance` at each frequency [ohm], kept in the disk cache.

    The exact proximity solution takes seconds over a measurement's grid; a later run
    with the same coil, frequencies and code reads it back, bit for bit.
    """
    freq = np.atleast_1d(np.asarray(freq, dtype=float))
    return cached("resistance", (coil_key_parts(coil), freq, proximity),
                  lambda: np.asarray(ac_resistance(coil, freq, proximity), dtype=float),
                  _RESISTANCE_MODULES)


@functools.lru_cache(maxsize=256)
def winding_length(winding) -> float:
    """Wire length of a winding [m] (a memo)."""
    return float(winding.filament("coil").length)


@functools.lru_cache(maxsize=64)
def coil_resistance(winding, frequency: float, proximity: str = "exact") -> float:
    """AC resistance of a winding alone at ``frequency`` [ohm] (a memo of the last 64)."""
    return float(filament_resistance(winding.filament("coil"), frequency, proximity)[0])
