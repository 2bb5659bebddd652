"""Circular arcs that a filament's polyline approximates, kept for exact integration.

A filament is always a polyline (its ``points``), which plots, Biot-Savart and DC length
use. Where the true path is a circular arc (a loop, a rounded corner, a side bent along
the body), the filament also records the arc, so that the inductance engine can
integrate over the true curve instead of the polygon.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin.errors import InputError

__all__ = ["Arc"]


@dataclass(frozen=True, eq=False, kw_only=True)
class Arc:
    """A circular arc c + r (cos phi e1 + sin phi e2), phi from 0 to ``sweep``.

    Parameters
    ----------
    first, stop : int
        The filament's segments ``first`` to ``stop - 1`` are the polygon inscribed in
        this arc, in the arc's direction.
    center : ndarray, shape (3,)
        Centre of the circle [m].
    radius : float
        Radius [m].
    e1, e2 : ndarray, shape (3,)
        Orthonormal vectors: e1 points from the centre to the arc's start, e2 is the
        direction of travel there; the arc turns about e1 x e2.
    sweep : float
        Angle swept [rad], in (0, 2 pi]; 2 pi is a whole circle.
    """

    first: int
    stop: int
    center: np.ndarray
    radius: float
    e1: np.ndarray
    e2: np.ndarray
    sweep: float

    def __post_init__(self) -> None:
        for name in ("center", "e1", "e2"):
            v = np.array(getattr(self, name), dtype=float)
            v.setflags(write=False)
            object.__setattr__(self, name, v)
        ortho = np.array([self.e1 @ self.e1, self.e2 @ self.e2, self.e1 @ self.e2])
        if not np.allclose(ortho, [1, 1, 0], atol=1e-9) or not (
                0 < self.sweep <= 2 * np.pi * (1 + 1e-12)) or not self.radius > 0:
            raise InputError(f"`arc` must have orthonormal e1, e2, a positive radius and a "
                             f"sweep in (0, 2 pi]; got radius {self.radius}, sweep "
                             f"{self.sweep}, e1.e1, e2.e2, e1.e2 = {ortho.tolist()}.")

    @property
    def length(self) -> float:
        """Arc length r * sweep [m]."""
        return self.radius * self.sweep

    @property
    def closed(self) -> bool:
        """Whether the arc is a whole circle."""
        return self.sweep >= 2 * np.pi * (1 - 1e-12)

    def moved(self, rotation_matrix: np.ndarray, shift: np.ndarray) -> Arc:
        """The arc after x -> R x + shift (R a rotation matrix)."""
        return Arc(first=self.first, stop=self.stop, center=rotation_matrix @ self.center + shift,
                   radius=self.radius, e1=rotation_matrix @ self.e1, e2=rotation_matrix @ self.e2,
                   sweep=self.sweep)

    def as_row(self) -> np.ndarray:
        """The arc as 11 floats for the kernels: centre, e1, e2, radius, sweep."""
        return np.concatenate([self.center, self.e1, self.e2, [self.radius, self.sweep]])
