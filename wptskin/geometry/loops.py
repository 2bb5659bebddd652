"""Circular loops and user-given polylines."""

from __future__ import annotations

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.geometry._proximity import closest_non_neighbours
from wptskin.geometry.arcs import Arc
from wptskin.geometry.filament import Filament
from wptskin.geometry.materials import Conductor

__all__ = ["circular_loop", "polyline", "plane_basis"]

#: Vertices of a circular loop when ``segments`` is not given, unless the wire is so thick
#: that segments would be shorter than its radius.
DEFAULT_LOOP_SEGMENTS = 64


def plane_basis(normal) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors (e1, e2) with e1 x e2 = ``normal`` (normalised).

    e1 is the direction of x projected into the plane, or of y when the normal is along x,
    so that a loop with normal +z starts on +x and runs counter-clockwise.
    """
    n = _validate.unit_vector(normal, "normal")
    ref = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = ref - n * (ref @ n)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


def circular_loop(radius, wire_radius, center=(0.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0),
                  segments: int | None = None, conductor: str | Conductor = "copper",
                  name: str = "loop") -> Filament:
    """A closed circular loop as a regular polygon inscribed in the circle.

    Parameters
    ----------
    radius : float or str or pint.Quantity
        Radius of the wire's centreline [m].
    wire_radius : float or str or pint.Quantity
        Radius of the wire [m]; less than ``radius``.
    center : array_like, shape (3,), optional
        Centre of the loop [m].
    normal : array_like, shape (3,), optional
        Direction of the loop's axis; the loop runs counter-clockwise about it.
    segments : int, optional
        Number of straight segments (>= 3) of the inscribed polygon that figures and
        Biot-Savart use. By default 64, or fewer for a wire so thick that segments would
        be shorter than its radius (but at least 8). Inductances integrate over the true
        circle, whatever this is.
    conductor : str or Conductor, optional
        The wire's material.
    name : str, optional
        A label.

    Returns
    -------
    Filament
        A closed filament with ``segments`` vertices on the circle and the circle in its
        ``arcs``.

    Examples
    --------
    >>> loop = circular_loop("1 cm", "0.1 mm", segments=4)
    >>> loop.points.round(6).tolist()[:2]
    [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0]]
    """
    r = _validate.positive(radius, "radius")
    a = _validate.positive(wire_radius, "wire_radius")
    if a >= r:
        raise InputError(f"`wire_radius` must be smaller than `radius` ({r:g} m); got {a:g} m.")
    if segments is None:
        segments = int(max(8, min(DEFAULT_LOOP_SEGMENTS, np.floor(2 * np.pi * r / a))))
    n = _validate.count(segments, "segments", minimum=3)
    e1, e2 = plane_basis(normal)
    c = _validate.vector3(center, "center")
    phi = 2 * np.pi * np.arange(n) / n
    pts = c + r * (np.outer(np.cos(phi), e1) + np.outer(np.sin(phi), e2))
    return Filament(pts, wire_radius=a, closed=True, conductor=conductor, name=name,
                    arcs=(Arc(first=0, stop=n, center=c, radius=r, e1=e1, e2=e2,
                              sweep=2 * np.pi),))


def polyline(points, wire_radius, closed: bool = True, conductor: str | Conductor = "copper",
             name: str = "polyline") -> Filament:
    """A filament through given vertices, checked for self-intersection.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Vertices [m] (or a pint quantity array). For a closed path a last vertex equal to
        the first is dropped, so listing the starting point again gives the same filament.
    wire_radius : float or str or pint.Quantity
        Radius of the wire [m].
    closed : bool, optional
        Whether the last vertex connects back to the first.
    conductor : str or Conductor, optional
        The wire's material.
    name : str, optional
        A label.

    Returns
    -------
    Filament

    Raises
    ------
    InputError
        If two segments that are not neighbours touch or cross (the path intersects
        itself), or for any invalid point array.

    Examples
    --------
    >>> square = polyline([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], 1e-3)
    >>> square.length
    4.0
    """
    f = Filament(points, wire_radius=wire_radius, closed=closed, conductor=conductor, name=name)
    unit = f.segment_vectors / f.segment_lengths[:, None]
    turn_cos = np.einsum("ij,ij->i", unit, np.roll(unit, -1, axis=0))
    if not f.closed:
        turn_cos = turn_cos[:-1]
    if np.any(turn_cos < -1 + 1e-12):
        k = int(np.argmin(turn_cos))
        raise InputError(f"`points` must describe a path that does not intersect itself; got "
                         f"segment {k} folding back onto the next one.")
    dist, i, j = closest_non_neighbours(f.segments, f.closed, skip_length=0.0)
    scale = np.ptp(f.points, axis=0).max()
    if dist <= 1e-9 * scale:
        raise InputError(f"`points` must describe a path that does not intersect itself; got "
                         f"segments {i} and {j} meeting (closest distance {dist:.3g} m).")
    return f
