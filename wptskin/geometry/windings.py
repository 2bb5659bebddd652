"""Rectangular windings: the helical TX of the skin and the square spiral RX coils.

Both generators build the same kind of path. Turn k is a (rounded) rectangle whose
centreline starts at the middle of its side at -x and runs counter-clockwise about +z.
Each turn stops ``lead_gap`` short of where it began and steps, in one straight segment,
to the start of the next turn: one pitch up (``winding="stacked"``) or one pitch inward
(``winding="planar"``). The last turn stops ``lead_gap`` short of a whole turn, or earlier
for a fractional number of turns, so the two leads of an integer-turn coil sit
``lead_gap`` apart on the side at -x. The path is open: the leads and the source beyond
them are not part of the filament. Neighbouring turns are one pitch apart except at the
steps, which run parallel to each other p g / hypot(p, g) apart (0.89 p for the default
lead gap g = 2 p), as the crossovers of a real tightly wound coil do.
"""

from __future__ import annotations

import math

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.geometry.arcs import Arc
from wptskin.geometry.filament import Filament
from wptskin.geometry.materials import Conductor

__all__ = ["rectangular_helix", "square_spiral", "rectangular_winding", "WINDINGS"]

#: The allowed values of ``winding``.
WINDINGS = ("stacked", "planar")

#: Rounded corners are polygons whose chords stay within this fraction of the wire radius
#: of the true arc (as far as segments no shorter than the wire radius allow).
CORNER_SAGITTA = 1 / 8


def rectangular_helix(length, width, turns, pitch, wire_radius, winding: str = "stacked",
                      corner_radius=0.0, conductor: str | Conductor = "galinstan",
                      lead_gap=None, name: str = "TX") -> Filament:
    """A rectangular coil of several turns: the TX of the skin.

    Parameters
    ----------
    length : float or str or pint.Quantity
        Side of the first turn along x, centreline to centreline [m].
    width : float or str or pint.Quantity
        Side of the first turn along y [m].
    turns : float
        Number of turns, at least 1; fractional turns are allowed.
    pitch : float or str or pint.Quantity
        Centreline spacing of neighbouring turns [m], at least two wire radii.
    wire_radius : float or str or pint.Quantity
        Radius of the conductor [m].
    winding : {"stacked", "planar"}, optional
        ``"stacked"``: turns one above the other along +z (the coil normal), the first turn
        at z = 0. ``"planar"``: turns nested inward in the plane z = 0.
    corner_radius : float or str or pint.Quantity, optional
        Radius of the rounded corners of the first turn [m]; 0 for sharp corners. Nested
        planar turns keep concentric corners (radius reduced by one pitch per turn, but
        not below the wire radius until it reaches zero). Corners are polygons whose
        chords lie within an eighth of a wire radius of the arc.
    conductor : str or Conductor, optional
        The conductor; galinstan by default (the liquid-metal skin).
    lead_gap : float or str or pint.Quantity, optional
        Distance along the side at -x between the start of a turn and the point where it
        steps to the next [m]; by default two pitches.
    name : str, optional
        A label.

    Returns
    -------
    Filament
        An open filament centred on the origin in x and y, long axis along x.

    Raises
    ------
    InputError
        For non-positive sizes, fewer than one turn, a pitch below two wire radii, a
        planar winding whose inner turn would collapse (the message gives how many turns
        fit), or a lead gap or corner radius that does not fit the turn.

    Examples
    --------
    >>> tx = rectangular_helix("55 cm", "4 cm", 2, "3 mm", "1 mm")
    >>> round(tx.length, 4)  # two turns of 2 x (55 + 4) cm, less the lead gap
    2.3547
    >>> sorted(set(tx.points[:, 2].round(4).tolist()))
    [0.0, 0.003]
    """
    return rectangular_winding(length, width, turns, pitch, wire_radius, winding,
                                corner_radius, conductor, lead_gap, name)


def square_spiral(outer, turns, pitch, wire_radius, winding: str = "planar",
                  conductor: str | Conductor = "copper", corner_radius=0.0, lead_gap=None,
                  name: str = "RX") -> Filament:
    """A square coil: the RX on each joint unit.

    Parameters
    ----------
    outer : float or str or pint.Quantity
        Side of the outermost turn, centreline to centreline [m].
    turns : float
        Number of turns, at least 1.
    pitch : float or str or pint.Quantity
        Centreline spacing of neighbouring turns [m], at least two wire radii.
    wire_radius : float or str or pint.Quantity
        Radius of the wire [m].
    winding : {"planar", "stacked"}, optional
        ``"planar"``: a flat spiral inward at ``pitch``; ``"stacked"``: equal turns one
        above the other along +z.
    conductor : str or Conductor, optional
        The wire's material; copper by default.
    corner_radius : float or str or pint.Quantity, optional
        Radius of the outer turn's corners [m].
    lead_gap : float or str or pint.Quantity, optional
        As for :func:`rectangular_helix`.
    name : str, optional
        A label.

    Returns
    -------
    Filament
        An open filament centred on the origin in x and y, in the plane z = 0 (planar).

    Examples
    --------
    >>> rx = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm")
    >>> round(rx.length, 4)
    0.6104
    >>> square_spiral("4 cm", 40, "0.6 mm", "0.25 mm")
    Traceback (most recent call last):
    ...
    wptskin.errors.InputError: `turns` must be at most 33 for a planar winding 0.04 m wide ...
    """
    return rectangular_winding(outer, outer, turns, pitch, wire_radius, winding,
                                corner_radius, conductor, lead_gap, name)


def rectangular_winding(length, width, turns, pitch, wire_radius, winding, corner_radius,
                        conductor, lead_gap, name) -> Filament:
    """A rectangular winding with every parameter explicit.

    :func:`rectangular_helix` and :func:`square_spiral` are this function with the defaults
    of a TX and of an RX; the parameters are theirs (``length = width = outer`` for the
    square). Returns an open :class:`Filament`.
    """
    lx = _validate.positive(length, "length")
    wy = _validate.positive(width, "width")
    p = _validate.positive(pitch, "pitch")
    a = _validate.positive(wire_radius, "wire_radius")
    r0 = _validate.non_negative(corner_radius, "corner_radius")
    n_turns = _validate.at_least(turns, 1.0, "turns", why="a coil needs one whole turn")
    _validate.one_of(winding, WINDINGS, "winding")
    if p < 2 * a:
        raise InputError(f"`pitch` must be at least two wire radii ({2 * a:g} m), or the "
                         f"turns would overlap; got {p:g} m.")
    for side, value in (("length", lx), ("width", wy)):
        if value <= 2 * a:  # opposite sides' wires would touch or cross
            raise InputError(f"`{side}` must be more than two wire radii ({2 * a:g} m), or "
                             f"the opposite sides' wires would touch; got {value:g} m.")
    if r0 > min(lx, wy) / 2:
        raise InputError(f"`corner_radius` must be at most half the shorter side "
                         f"({min(lx, wy) / 2:g} m); got {r0:g} m.")
    rings = math.ceil(n_turns - 1e-12)
    step = p if winding == "planar" else 0.0
    inner = min(lx, wy) - 2 * (rings - 1) * step
    if winding == "planar" and inner <= 2 * a:
        fit = math.ceil((min(lx, wy) - 2 * a) / (2 * p))
        raise InputError(f"`turns` must be at most {fit} for a planar winding "
                         f"{min(lx, wy):g} m wide at a pitch of {p:g} m (the inner turn would "
                         f"collapse); got {turns!r}.")
    r_inner = max(r0 - (rings - 1) * step, 0.0)
    room = (wy - 2 * (rings - 1) * step) / 2 - r_inner  # straight run before the start point
    gap = 2 * p if lead_gap is None else _validate.positive(lead_gap, "lead_gap")
    gap = min(gap, room / 2) if lead_gap is None else gap
    if gap >= room:
        raise InputError(f"`lead_gap` must be shorter than the straight part of the inner "
                         f"turn's side at -x ({room:g} m); got {gap:g} m.")

    geometry = []
    for k in range(rings):
        r = r0 - k * step  # concentric; a radius below the wire's is raised to the wire's
        geometry.append(_rounded_rectangle(lx - 2 * k * step, wy - 2 * k * step,
                                           0.0 if r <= 0 else max(r, a), a))
    last = n_turns - (rings - 1)
    if rings > 1 and last * geometry[-1][1][-1] < a:  # a last piece below the wire radius
        geometry.pop()
        rings, last = rings - 1, 1.0
    pieces, arcs, offset = [], [], 0
    for k, (ring, perimeter, corners) in enumerate(geometry):
        fraction = last if k == rings - 1 else 1.0
        cut = _cut(ring, perimeter, min(fraction * perimeter[-1], perimeter[-1] - gap), a)
        z = 0.0 if winding == "planar" else k * p
        pieces.append(np.column_stack([cut, np.full(len(cut), z)]))
        radius = 0.0 if not corners else np.hypot(*(ring[corners[0][0]]
                                                   - np.array(corners[0][2])))
        for first, stop, (cx, cy), start in corners:
            if stop < len(cut) - 1:  # the whole corner survived the cut
                e1 = np.array([np.cos(start), np.sin(start), 0.0])
                e2 = np.array([-np.sin(start), np.cos(start), 0.0])
                arcs.append(Arc(first=offset + first, stop=offset + stop,
                                center=np.array([cx, cy, z]), radius=radius, e1=e1, e2=e2,
                                sweep=0.5 * np.pi))
        offset += len(cut)
    return Filament(np.concatenate(pieces), wire_radius=a, closed=False, conductor=conductor,
                    name=name, arcs=tuple(arcs))


def _rounded_rectangle(lx: float, wy: float, r: float, wire_radius: float):
    """One closed turn from its start back to it.

    Returns the vertices (k, 2), the arc length at each, and the corners as tuples
    (first vertex, last vertex, centre (x, y), start angle) of their quarter circles.
    """
    hx, hy = lx / 2, wy / 2
    n_arc = 0
    if r > 0:  # chords within CORNER_SAGITTA wire radii of the arc, none below a wire radius
        half_angle = np.arccos(max(1 - CORNER_SAGITTA * wire_radius / r, -1.0))
        # the most chords of at least a wire radius: 2 r sin(pi / (4 n)) >= a
        longest = np.floor(0.25 * np.pi / np.arcsin(min(1.0, wire_radius / (2 * r))) - 1e-9)
        n_arc = int(np.clip(np.ceil(0.25 * np.pi / half_angle), 1, max(longest, 1)))
    corners = [((-hx + r, -hy + r), np.pi), ((hx - r, -hy + r), 1.5 * np.pi),
               ((hx - r, hy - r), 0.0), ((-hx + r, hy - r), 0.5 * np.pi)]
    verts = [(-hx, 0.0)]
    arcs = []
    for (cx, cy), start in corners:
        phi = start + 0.5 * np.pi * np.arange(n_arc + 1) / max(n_arc, 1)
        points = [(cx + r * np.cos(f), cy + r * np.sin(f)) for f in phi[: n_arc + 1 or 1]]
        if np.allclose(points[0], verts[-1], rtol=0, atol=1e-15 * lx):
            points = points[1:]  # no straight run before this corner
        first = len(verts) - 1 if len(points) == n_arc else len(verts)
        verts.extend(points)
        if n_arc:
            arcs.append((first, len(verts) - 1, (cx, cy), start))
    if not np.allclose(verts[-1], (-hx, 0.0), rtol=0, atol=1e-15 * lx):
        verts.append((-hx, 0.0))
    verts = np.asarray(verts)
    arc_length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(verts, axis=0),
                                                                 axis=1))])
    return verts, arc_length, arcs


def _cut(verts: np.ndarray, arc_length: np.ndarray, until: float, snap: float) -> np.ndarray:
    """The vertices of a path up to arc length ``until``, ending exactly there.

    A vertex less than ``snap`` before the end is dropped, so that no segment is shorter
    than ``snap`` (the wire radius); the first vertex is always kept.
    """
    inside = arc_length < until - snap
    inside[0] = True
    end = np.array([np.interp(until, arc_length, verts[:, i]) for i in range(2)])
    return np.vstack([verts[inside], end])
