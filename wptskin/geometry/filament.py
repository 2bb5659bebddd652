"""The :class:`Filament`: the centreline of a round wire as a polyline.

A filament is immutable. Its transforms (:meth:`Filament.translated`,
:meth:`Filament.rotated`) return new filaments; the point array is read-only.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import KW_ONLY, dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError, WptskinWarning
from wptskin.geometry.arcs import Arc
from wptskin.geometry.materials import COPPER, Conductor, conductor

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

__all__ = ["Filament"]


@dataclass(frozen=True, eq=False)
class Filament:
    """The centreline of a round wire, as a polyline in 3-D.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Vertices of the centreline [m]. For a closed filament the last vertex connects back
        to the first; a repeated first point at the end is dropped.
    wire_radius : float
        Radius of the conductor's cross-section [m].
    closed : bool, optional
        Whether the path returns to its first point.
    conductor : Conductor or str, optional
        The conductor material (default copper).
    name : str, optional
        A label used in tables and figures.
    arcs : tuple of Arc, optional
        Circular arcs that runs of segments are inscribed in (see
        :mod:`wptskin.geometry.arcs`); the inductance engine integrates over these true
        curves. Generators fill this in; a plain polyline has none.

    Examples
    --------
    >>> f = Filament([[0, 0, 0], [1, 0, 0], [1, 1, 0]], wire_radius=1e-3, closed=False)
    >>> f.n_segments, float(f.length)
    (2, 2.0)
    >>> f.translated([0, 0, 1]).points[:, 2].tolist()
    [1.0, 1.0, 1.0]
    """

    points: np.ndarray
    _: KW_ONLY
    wire_radius: float
    closed: bool = True
    conductor: Conductor = field(default=COPPER)
    name: str = ""
    arcs: tuple[Arc, ...] = ()

    def __post_init__(self) -> None:
        pts = _validate.finite_array(self.points, "points", "(n, 3)", 2, 3)
        closed = bool(self.closed)
        if closed and len(pts) > 1 and np.array_equal(pts[0], pts[-1]):
            pts = pts[:-1]
        minimum = 3 if closed else 2
        if len(pts) < minimum:
            raise InputError(f"`points` must have at least {minimum} distinct vertices for a "
                             f"{'closed' if closed else 'open'} filament; got {len(pts)}.")
        pts = pts.copy()
        pts.setflags(write=False)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "closed", closed)
        object.__setattr__(self, "wire_radius", _validate.positive(self.wire_radius,
                                                                   "wire_radius"))
        object.__setattr__(self, "conductor", conductor(self.conductor))
        lengths = self.segment_lengths
        if np.any(lengths == 0):
            i = int(np.flatnonzero(lengths == 0)[0])
            raise InputError(f"`points` must not repeat a vertex; got vertex {i} equal to the "
                             f"next one, {pts[i].tolist()}.")
        object.__setattr__(self, "arcs", tuple(self.arcs))
        end = 0
        for arc in self.arcs:
            if not isinstance(arc, Arc) or not end <= arc.first < arc.stop <= len(lengths):
                raise InputError(f"`arcs` must be Arc objects over increasing, disjoint runs "
                                 f"of the {len(lengths)} segments; got {arc!r}.")
            end = arc.stop
        if lengths.min() < self.wire_radius:
            warnings.warn(f"filament {self.name!r}: a segment is {lengths.min():.3g} m long, "
                          f"shorter than the wire radius {self.wire_radius:.3g} m; thin-wire "
                          "models lose accuracy there.", WptskinWarning, stacklevel=3)

    @property
    def segments(self) -> np.ndarray:
        """Start and end point of every straight segment, shape (m, 2, 3) [m]."""
        ends = np.roll(self.points, -1, axis=0) if self.closed else self.points[1:]
        return np.stack([self.points[: len(ends)], ends], axis=1)

    @property
    def n_segments(self) -> int:
        """The number of straight segments, m."""
        return len(self.points) if self.closed else len(self.points) - 1

    @property
    def segment_vectors(self) -> np.ndarray:
        """End minus start of every segment, shape (m, 3) [m]."""
        seg = self.segments
        return seg[:, 1] - seg[:, 0]

    @property
    def segment_lengths(self) -> np.ndarray:
        """Length of every segment, shape (m,) [m]."""
        return np.linalg.norm(self.segment_vectors, axis=1)

    @property
    def length(self) -> float:
        """Total length of the centreline [m], arcs at their true length."""
        lengths = self.segment_lengths
        for arc in self.arcs:
            lengths[arc.first:arc.stop] = 0.0
        return float(lengths.sum() + sum(arc.length for arc in self.arcs))

    @cached_property
    def line_segments(self) -> np.ndarray:
        """The segments that are not inscribed in an arc, shape (m', 2, 3) [m]."""
        keep = np.ones(self.n_segments, dtype=bool)
        for arc in self.arcs:
            keep[arc.first:arc.stop] = False
        return np.ascontiguousarray(self.segments[keep])

    @cached_property
    def arc_rows(self) -> np.ndarray:
        """The arcs as rows of 11 floats (:meth:`Arc.as_row`), shape (k, 11)."""
        return np.array([a.as_row() for a in self.arcs]).reshape(len(self.arcs), 11)

    def translated(self, offset) -> Filament:
        """Return a copy moved by ``offset`` (3-vector [m] or a quantity)."""
        shift = _validate.vector3(offset, "offset")
        return dataclasses.replace(self, points=self.points + shift,
                                   arcs=tuple(a.moved(np.eye(3), shift) for a in self.arcs))

    def rotated(self, rotation: Rotation | None = None, *, axis=None, angle=None,
                center=(0.0, 0.0, 0.0)) -> Filament:
        """Return a copy rotated about ``center``.

        Parameters
        ----------
        rotation : scipy.spatial.transform.Rotation, optional
            The rotation. Give either this or ``axis`` and ``angle``.
        axis : array_like, shape (3,), optional
            Rotation axis (any length; right-hand rule).
        angle : float or str or pint.Quantity, optional
            Rotation angle [rad], or a quantity such as ``"90 deg"``.
        center : array_like, shape (3,), optional
            The fixed point of the rotation [m].

        Returns
        -------
        Filament
        """
        if rotation is None:
            if axis is None or angle is None:
                raise InputError("`rotation` must be a scipy Rotation, or `axis` and `angle` "
                                 f"must both be given; got axis={axis!r}, angle={angle!r}.")
            theta = _validate.finite_array(angle, "angle", "()", 0, dimension="angle")
            from scipy.spatial.transform import Rotation

            rotation = Rotation.from_rotvec(_validate.unit_vector(axis, "axis") * float(theta))
        elif not is_rotation(rotation):
            raise InputError(f"`rotation` must be a single scipy Rotation; got {rotation!r}.")
        elif axis is not None or angle is not None:
            raise InputError("`rotation` and `axis`/`angle` must not be given together; "
                             f"got rotation={rotation!r}, axis={axis!r}, angle={angle!r}.")
        c = _validate.vector3(center, "center")
        matrix = rotation.as_matrix()
        return dataclasses.replace(self, points=rotation.apply(self.points - c) + c,
                                   arcs=tuple(a.moved(matrix, c - matrix @ c)
                                              for a in self.arcs))

    def mirrored(self, height=0.0) -> Filament:
        """Return the mirror image in the horizontal plane z = ``height`` [m].

        The path keeps its order, so the image's current runs the mirrored way round (the
        image of a loop above a perfect conductor carries minus this current).
        """
        z0 = float(_validate.finite_array(height, "height", "()", 0))
        flip = np.diag([1.0, 1.0, -1.0])
        shift = np.array([0.0, 0.0, 2.0 * z0])
        with warnings.catch_warnings():  # the original already warned about short segments
            warnings.simplefilter("ignore", WptskinWarning)
            return dataclasses.replace(self, points=self.points @ flip + shift,
                                       arcs=tuple(a.moved(flip, shift) for a in self.arcs))

    def __repr__(self) -> str:
        return (f"Filament(name={self.name!r}, {len(self.points)} points, "
                f"length={self.length:.4g} m, wire_radius={self.wire_radius:.3g} m, "
                f"closed={self.closed}, conductor={self.conductor.name!r})")


def is_rotation(rotation) -> bool:
    """Whether ``rotation`` is one scipy ``Rotation`` (scipy loaded only when it may be).

    Used by :meth:`Filament.rotated` and by the bodies of :mod:`wptskin.geometry.bodies`.
    """
    import sys

    spatial = sys.modules.get("scipy.spatial.transform")
    return (spatial is not None and isinstance(rotation, spatial.Rotation)
            and rotation.single)
