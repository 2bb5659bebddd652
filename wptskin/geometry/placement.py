"""Coils placed on a bent body: conformal mapping of straight-body coordinates.

A coil is built for the straight body: x along the body, y across it, z up (the skin's
normal). A backbone (any object with ``frame(s)``, ``joints``, ``curvatures`` and
``centre(i)``, such as :class:`wptskin.posture.ArcChain`) bends the body in the plane
z = 0. A point (x, y, z) of the straight body goes to

- ``placement="top"`` (the coil plane parallel to the bending plane):
  P = B(s) + y N(s) + z e_z,
- ``placement="side"`` (the coil on a side wall, wrapping the bend):
  P = B(s) - w (side_offset + z) N(s) + w y e_z,

with s = ``start`` + x the arc length along the backbone, B its position, N its left
normal (to the left of the direction of increasing s) and w = ``wall``: +1 puts the coil
on the wall at -N (the right-hand wall, looking from the head along the body), -1 on the
wall at +N; the two are each other turned by half a turn about the backbone. A coil's +z
(its normal, the TX's stacked turns) points out of the body through the wall, so an RX at
``height`` -d sits d inside the wall. :func:`side_wall` picks w for the convex or concave
side of a bend. The coil keeps its length along the body. Parts that run along the body at a
constant offset become exact arcs on curved stretches (recorded in the filament's
``arcs`` for exact integration) and stay straight on straight ones; parts across the body
stay straight; other parts on curved stretches are followed by short chords. Both maps
keep the handedness of the coil (their Jacobian on a straight stretch is a rotation).

:func:`place_rigid` puts a rigid coil (an RX on its joint unit) at one arc length,
aligned with the local tangent.
"""

from __future__ import annotations

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.geometry.arcs import Arc
from wptskin.geometry.filament import Filament

__all__ = ["conform", "place_rigid", "side_wall", "PLACEMENTS", "SIDES"]

#: The allowed values of ``placement``.
PLACEMENTS = ("top", "side")
#: The sides of a bend a side-wall coil can be on (:func:`side_wall`).
SIDES = ("convex", "concave")

#: Largest angle of a chord of a mapped arc, and of a followed curve [rad].
CHORD_ANGLE = np.pi / 24
#: Pieces that turn by less than this are straight (their sagitta is below 1e-10 of
#: their length), e.g. arcs of a gait whose angle is zero up to rounding [rad].
STRAIGHT_SWEEP = 1e-9


def side_wall(backbone, side: str) -> int:
    """The ``wall`` (+1 or -1) on the convex or concave side of a backbone's first bend.

    Parameters
    ----------
    backbone : ArcChain-like
        The body's centreline (``curvatures`` and ``lengths`` of its arcs, head first).
    side : {"convex", "concave"}
        The outside of the bend (the wall on the far side from the centre of curvature)
        or its inside.

    Returns
    -------
    int
        +1 (the wall at -N) or -1 (at +N), for :func:`conform` and :func:`place_rigid`.
        The bend is the first arc from the head that turns by more than
        :data:`STRAIGHT_SWEEP`: for a C its only arc, for an S its head-side half (whose
        convex side is the concave side of the other half). On a straight body
        ``"convex"`` is +1 and ``"concave"`` -1, so that the two are still the two walls.

    Examples
    --------
    >>> from wptskin.posture import c_shape
    >>> bend = c_shape(0.6, 0.03)          # turns left: its centre is on +N
    >>> side_wall(bend, "convex"), side_wall(bend, "concave")
    (1, -1)
    """
    _validate.one_of(side, SIDES, "side")
    curvatures = np.asarray(backbone.curvatures, dtype=float)
    lengths = np.diff(np.asarray(backbone.joints, dtype=float))
    bent = np.flatnonzero(np.abs(curvatures * lengths) > STRAIGHT_SWEEP)
    turn = 1 if bent.size == 0 else int(np.sign(curvatures[bent[0]]))
    return turn if side == "convex" else -turn


def _wall(wall) -> int:
    if isinstance(wall, bool) or wall not in (1, -1):
        raise InputError(f"`wall` must be +1 (the wall at -N) or -1 (at +N); got {wall!r}.")
    return int(wall)


def _map(backbone, x, y, z, start, placement, side_offset, wall=1):
    """Images of straight-body points (arrays of equal shape) [m]."""
    pos, _, normal = backbone.frame(start + np.asarray(x))
    up = np.array([0.0, 0.0, 1.0])
    if placement == "top":
        return pos + np.asarray(y)[..., None] * normal + np.asarray(z)[..., None] * up
    return pos - wall * (side_offset + np.asarray(z))[..., None] * normal + wall * np.asarray(
        y)[..., None] * up


def conform(f: Filament, backbone, start=0.0, placement: str = "top",
            side_offset=0.0, name: str | None = None, wall: int = 1) -> Filament:
    """A coil built for the straight body, bent with the body.

    Parameters
    ----------
    f : Filament
        The coil in straight-body coordinates [m] (x along the body).
    backbone : ArcChain-like
        The body's centreline.
    start : float or str or pint.Quantity, optional
        Arc length of the backbone at x = 0 [m].
    placement : {"top", "side"}, optional
        The coil parallel to the bending plane, or on the side wall (see the module).
    side_offset : float or str or pint.Quantity, optional
        For ``"side"``: the wall's distance from the centreline [m].
    name : str, optional
        The new filament's name (default: the old one).
    wall : {1, -1}, optional
        For ``"side"``: the wall at -N (+1) or +N (-1) (see the module,
        :func:`side_wall`).

    Returns
    -------
    Filament
        The bent coil, with exact arcs for the parts along the body on curved stretches.

    Raises
    ------
    InputError
        If the coil leaves the backbone, or a bend is tighter than the coil's offset
        from the centreline (a part would pass through the centre of curvature).
    """
    _validate.one_of(placement, PLACEMENTS, "placement")
    s0 = _validate.finite_array(start, "start", "()", 0)
    side = _validate.finite_array(side_offset, "side_offset", "()", 0)
    wall = _wall(wall)
    joints = np.asarray(backbone.joints, dtype=float)
    x = f.points[:, 0]
    if s0 + x.min() < -1e-12 or s0 + x.max() > joints[-1] + 1e-12:
        raise InputError(f"`start` must keep the coil on the backbone of length "
                         f"{joints[-1]:g} m; the coil spans {s0 + x.min():g} m to "
                         f"{s0 + x.max():g} m.")
    first = f.points[0]
    points = [_map(backbone, first[0], first[1], first[2], float(s0), placement, float(side),
                   wall)]
    arcs = []
    for p0, p1 in f.segments:
        cuts = [0.0, 1.0]
        if p1[0] != p0[0]:  # split where the piece crosses a joint of the backbone
            t = (joints - s0 - p0[0]) / (p1[0] - p0[0])
            cuts += [float(v) for v in t if 1e-12 < v < 1 - 1e-12]
        for a, b in zip(sorted(cuts)[:-1], sorted(cuts)[1:], strict=True):
            q0, q1 = p0 + a * (p1 - p0), p0 + b * (p1 - p0)
            _append_piece(points, arcs, backbone, q0, q1, float(s0), placement, float(side),
                          f.wire_radius, wall)
    pts = np.array(points)
    if f.closed:
        pts = pts[:-1]
    return Filament(pts, wire_radius=f.wire_radius, closed=f.closed, conductor=f.conductor,
                    name=f.name if name is None else name, arcs=tuple(arcs))


def _append_piece(points, arcs, backbone, q0, q1, start, placement, side, wire_radius,
                  wall=1):
    """Append the image of the straight piece q0 -> q1 (within one arc of the backbone)."""
    s_mid = start + 0.5 * (q0[0] + q1[0])
    index = int(backbone.arc_index(s_mid))
    kappa = float(backbone.curvatures[index])
    along = q1[0] != q0[0] and q1[1] == q0[1] and q1[2] == q0[2]
    sweep = abs(kappa * (q1[0] - q0[0]))
    if sweep < STRAIGHT_SWEEP or q1[0] == q0[0]:  # straight stretch, or across: a line
        points.append(_map(backbone, q1[0], q1[1], q1[2], start, placement, side, wall))
        return
    n = max(1, int(np.ceil(sweep / CHORD_ANGLE)))
    if along:
        offset = q0[1] if placement == "top" else -wall * (side + q0[2])  # along N
        if offset * kappa > 1.0 - 1e-9:  # on or beyond the centre of curvature
            raise InputError(f"`backbone` must bend no tighter than the coil's offset from "
                             f"the centreline; got a radius of {abs(1 / kappa):g} m at an "
                             f"offset of {abs(offset):g} m.")
        radius = abs(offset - 1.0 / kappa)
        n = min(n, max(1, int(np.floor(sweep * radius / wire_radius))))
    t = np.linspace(0.0, 1.0, n + 1)[1:]
    xs, ys, zs = (q0[k] + t * (q1[k] - q0[k]) for k in range(3))
    first = len(points) - 1
    points.extend(_map(backbone, xs, ys, zs, start, placement, side, wall))
    if along:
        centre = np.array(backbone.centre(index), dtype=float)
        height = q0[2] if placement == "top" else wall * q0[1]
        centre[2] += height
        e1 = (points[first] - centre) / radius
        forward = 1.0 if (q1[0] - q0[0]) * kappa > 0 else -1.0
        e2 = forward * np.cross([0.0, 0.0, 1.0], e1)
        arcs.append(Arc(first=first, stop=first + n, center=centre, radius=radius, e1=e1, e2=e2,
                        sweep=sweep))


def place_rigid(f: Filament, backbone, s, placement: str = "top", side_offset=0.0,
                height=0.0, name: str | None = None, wall: int = 1) -> Filament:
    """A rigid coil centred on the backbone at arc length ``s``, aligned with its tangent.

    Parameters
    ----------
    f : Filament
        The coil in its own straight-body coordinates, centred on the origin [m].
    backbone : ArcChain-like
        The body's centreline.
    s : float or str or pint.Quantity
        Arc length of the coil's centre [m].
    placement : {"top", "side"}, optional
        As for :func:`conform`.
    side_offset : float, optional
        For ``"side"``: the wall's distance from the centreline [m].
    height : float, optional
        The coil's offset along its own normal (z), e.g. -distance below the TX [m].
    name : str, optional
        The new filament's name.
    wall : {1, -1}, optional
        As for :func:`conform`.

    Returns
    -------
    Filament
    """
    _validate.one_of(placement, PLACEMENTS, "placement")
    wall = _wall(wall)
    pos, tangent, normal = (np.asarray(v, dtype=float).reshape(3) for v in backbone.frame(
        _validate.finite_array(s, "s", "()", 0)))
    up = np.array([0.0, 0.0, 1.0])
    if placement == "top":  # x -> T, y -> N, z -> up
        axes, origin = np.column_stack([tangent, normal, up]), pos + height * up
    else:  # x -> T, y -> w up, z -> -w N (the wall at -w N)
        axes = np.column_stack([tangent, wall * up, -wall * normal])
        origin = pos - wall * (side_offset + height) * normal
    points = f.points @ axes.T + origin
    arcs = tuple(Arc(first=a.first, stop=a.stop, center=axes @ a.center + origin,
                     radius=a.radius, e1=axes @ a.e1, e2=axes @ a.e2, sweep=a.sweep)
                 for a in f.arcs)
    return Filament(points, wire_radius=f.wire_radius, closed=f.closed, conductor=f.conductor,
                    name=f.name if name is None else name, arcs=arcs)
