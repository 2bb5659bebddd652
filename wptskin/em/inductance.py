"""Self and mutual inductance of filaments from the Neumann integral.

Level 2 of the API: functions on :class:`~wptskin.geometry.Filament` objects that
validate their input and call the closed-form segment kernels of
:mod:`wptskin.em._segments`.

Conventions: a filament's inductance is that of its path as drawn; for an open path
(the windings of :mod:`wptskin.geometry.windings`) it is the partial inductance of the
path, without the leads and source that close the circuit across the lead gap.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence

import numpy as np

from wptskin import _validate
from wptskin.constants import MU0
from wptskin.em import _arcs, _far, _segments
from wptskin.em.skin import internal_inductance_per_length
from wptskin.errors import InputError
from wptskin.geometry import Filament
from wptskin.runtime.progress import progress

__all__ = ["mutual_inductance", "self_inductance", "external_inductance",
           "internal_inductance", "inductance_matrix", "coupling_coefficients",
           "SAME_CIRCLE", "MIN_WIRE_TO_ARC_RADIUS", "CHUNK_PAIRS", "PAIRS_PER_CHUNK"]

#: Two recorded arcs whose circles agree to this fraction of the radius (centres, radii,
#: and planes: tilt times radius) lie on the same circle: in double precision the arc
#: kernels cannot tell such circles apart (the squared distance of a point of one from
#: the other is lost against r^2 below about 2e-8 r), so their mutual inductance is refused.
SAME_CIRCLE = 1e-7

#: The smallest wire radius, as a fraction of the radius of a filament's arcs, for which
#: the arc kernels resolve the reduced kernel 1/sqrt(R^2 + a^2): below about 2e-8 the a^2
#: is lost against r^2 in double precision (a 1000 km loop needs a wire of 10 cm or more).
MIN_WIRE_TO_ARC_RADIUS = 1e-7

#: A Neumann integral (one self-inductance, or the mutual inductance of two filaments) of
#: more element pairs than this runs in chunks of rows, with a progress bar on a terminal
#: (5 s of straight-segment pairs at about 4e6 /s; the shipped coils have under 1e4 pairs,
#: a TX of 10,000 turns 1.8e9). Below it each sum is one call of its compiled kernel.
CHUNK_PAIRS = 20_000_000
#: Element pairs per chunk of rows (about half a second of segment pairs). The chunks
#: depend on the sizes alone, and each carries the running total into the next, so a
#: chunked sum equals the one-call sum to the last bit, bar or not.
PAIRS_PER_CHUNK = 2_000_000


def mutual_inductance(a: Filament, b: Filament) -> float:
    """Mutual inductance of two filaments [H].

    Parameters
    ----------
    a, b : Filament
        The two wires' centrelines; the wire radius plays no part.

    Returns
    -------
    float
        M = mu0/(4 pi) times the Neumann integral [H]: in closed form between straight
        segments, so exact for polylines, and on the true curve for the arcs a filament
        records (circles, rounded corners). Its sign follows the directions of the two
        paths.

    Raises
    ------
    InputError
        If an argument is not a Filament, or the two paths share a stretch of wire:
        overlapping collinear segments, or recorded arcs on the same circle (to
        :data:`SAME_CIRCLE` of the radius) whose angular ranges overlap, such as a loop
        and a copy of it translated by zero or by 1e-15 m; or if a recorded arc of one
        crosses the other's centreline (closer than the thinner wire's radius, at an
        angle): the wires would overlap.

    Notes
    -----
    Accuracy (relative, measured against Maxwell's formula, Grover's closed forms, the
    dipole limits and mpmath at 30 digits; ``tests/em/test_accuracy_limits.py`` and
    ``test_properties.py`` sweep these continuously):

    - straight segments at any tilt, 0 to pi/2, and any distance: 1e-13 or better
      (parallel below a sine of 1e-15, quadrature of a closed inner integral up to
      0.03, the general closed form above; segments 2 (l + m) apart or more, or one
      shorter than 1e-3 of the other, by Gauss-Legendre quadrature along one of them);
    - coils whose bounding radius is below 1/20 of the distance from its centre to the
      other coil (far apart, or a small loop inside a large one) are integrated with the
      kernel's first or second difference about a vertex of each, which removes the
      cancellation of the pairwise sums: coaxial circles follow Maxwell to 1e-14 at any
      distance (1 cm loops 1 m or 1 km apart), a 1 um square at the centre of a 1 km one
      is B_centre x area to 1e-15 (+ 0.41 (s/L)^2, the next term);
    - nearer coils with arcs: about 1e-12 (the arc quadratures stop at 1e-13 of the
      integral of |integrand|); polylines: 1e-13.

    Two filaments of more than :data:`CHUNK_PAIRS` element pairs are summed in chunks of
    rows with a progress bar on a terminal, to the same bits as in one call.

    Every length only enters through ratios, so sizes from micrometres to kilometres
    are computed alike (L and M scale exactly with size, up to rounding). What limits
    accuracy then is the input itself: coordinates rounded to eps |x| give a coil at
    distance D from the origin a size known to eps D / size, and two coils nearly
    touching a gap known to eps size / gap (4e-10 relative for unit circles 1.4e-7
    apart).

    Examples
    --------
    >>> from wptskin.geometry import polyline
    >>> a = polyline([[0, 0, 0], [1, 0, 0]], 1e-3, closed=False)
    >>> b = a.translated([0, 0.1, 0])
    >>> f"{mutual_inductance(a, b):.6e}"  # Grover: two parallel 1 m filaments 10 cm apart
    '4.186471e-07'
    """
    _check_filament(a, "a")
    _check_filament(b, "b")
    return _mutual(a, b, "`a` and `b`")


def _mutual(a: Filament, b: Filament, names: str) -> float:
    """M of two checked filaments [H]; ``names`` names the pair in the error messages."""
    pair = _arcs_on_one_circle(a, b)
    if pair is not None:
        i, j = pair
        arc = a.arcs[i]
        raise InputError(f"{names} must not share a stretch of wire (their mutual inductance "
                         f"diverges); got arc {i} of {a.name!r} and arc {j} of {b.name!r} on "
                         f"the same circle (radius {arc.radius:.6g} m, centre "
                         f"{arc.center.tolist()} m, to {SAME_CIRCLE:g} of the radius) over "
                         "overlapping angles.")
    limit = min(a.wire_radius, b.wire_radius)
    meet = _far.crossing(a, b, limit) if _spheres_meet(a, b, limit) else None
    if meet is not None:
        distance, point = meet
        raise InputError(f"{names} must not overlap (their wires would cross); got the "
                         f"centrelines of {a.name!r} and {b.name!r} crossing "
                         f"{distance:.3g} m apart near {np.round(point, 12).tolist()} m, "
                         f"less than the wire radius {limit:.3g} m.")
    value = MU0 / (4 * np.pi) * _neumann(a, b)
    if not np.isfinite(value):
        raise InputError(f"{names} must not share a stretch of wire (their mutual inductance "
                         f"diverges); got overlapping collinear segments of {a.name!r} and "
                         f"{b.name!r}.")
    return value


def _spheres_meet(a: Filament, b: Filament, margin: float) -> bool:
    """Whether the bounding spheres of a and b come within ``margin`` [m]."""
    (c_a, r_a), (c_b, r_b) = _far_coil(a)[1], _far_coil(b)[1]
    return bool(np.linalg.norm(c_a - c_b) <= r_a + r_b + margin)


def _arcs_on_one_circle(a: Filament, b: Filament) -> tuple[int, int] | None:
    """The first pair (i, j) of arcs of a and b on the same circle over overlapping angles.

    Arcs are on the same circle when centres, radii and planes (tilt times radius) agree
    to :data:`SAME_CIRCLE` of the radius; their angles overlap when b's range of angles,
    seen in a's frame (either way round), meets a's over more than SAME_CIRCLE [rad], so
    arcs that only meet end to end pass. None if no pair is.
    """
    rows_a, rows_b = a.arc_rows[:, None, :], b.arc_rows[None, :, :]
    if rows_a.size == 0 or rows_b.size == 0:
        return None
    r_a, r_b = rows_a[..., 9], rows_b[..., 9]
    tol = SAME_CIRCLE * np.maximum(r_a, r_b)
    e1_a, e2_a, e1_b = rows_a[..., 3:6], rows_a[..., 6:9], rows_b[..., 3:6]
    n_a, n_b = np.cross(e1_a, e2_a), np.cross(e1_b, rows_b[..., 6:9])
    same = ((np.abs(r_a - r_b) <= tol)
            & (np.linalg.norm(rows_a[..., :3] - rows_b[..., :3], axis=-1) <= tol)
            & (np.linalg.norm(np.cross(n_a, n_b), axis=-1) * r_a <= tol))
    if not same.any():
        return None
    # b's angles in a's frame: [low, low + sweep_b], b running either way round.
    sweep_a, sweep_b = rows_a[..., 10], rows_b[..., 10]
    start = np.arctan2(np.sum(e1_b * e2_a, axis=-1), np.sum(e1_b * e1_a, axis=-1))
    low = np.where(np.sum(n_a * n_b, axis=-1) > 0, start, start - sweep_b)
    low = (low + SAME_CIRCLE) % (2 * np.pi) - SAME_CIRCLE  # in [-tol, 2 pi - tol)
    overlap = same & ((low < sweep_a - SAME_CIRCLE)
                      | (low + sweep_b > 2 * np.pi + SAME_CIRCLE))
    if not overlap.any():
        return None
    i, j = np.argwhere(overlap)[0]
    return int(i), int(j)


def self_inductance(f: Filament, frequency=None) -> float:
    """Self-inductance of a round-wire filament [H].

    Parameters
    ----------
    f : Filament
        The wire: its centreline, radius and conductor.
    frequency : float or array_like or str or pint.Quantity, optional
        Frequency or frequencies [Hz] for the internal inductance; None (or 0) means DC,
        uniform current.

    Returns
    -------
    float or ndarray
        L = L_ext + L_int [H], shaped like ``frequency``.

    Notes
    -----
    The external part is the Neumann integral of the path with itself with the reduced
    kernel 1/sqrt(R^2 + a^2): the integral between the wire's axis and a filament on its
    surface, a the geometric mean distance of a circle from itself (Grover 1946, ch. 2;
    C. R. Paul, *Inductance: Loop and Partial*, 2010, ch. 5). It is the inductance with
    the current on the wire's surface, accurate to O((a / l)^2) for parts of length l.
    Between straight segments (each segment with itself and segments meeting at an angle
    included) it is in closed form, with every d^2 of Grover's formulas read as
    d^2 + a^2, so splitting a straight wire changes nothing; recorded arcs are integrated
    on the true curve (a circle gives Maxwell's formula at separation a, i.e.
    mu0 R (ln(8R/a) - 2) + O(a^2/R^2)).

    The internal part is Im(Z_i) / omega per metre of wire from the exact Bessel-function
    internal impedance of a round wire (mu0 mu_r / (8 pi) per metre at DC), times the
    length.

    A wire of more than :data:`CHUNK_PAIRS` element pairs (thousands of turns) is summed
    in chunks of rows with a progress bar on a terminal; the value is the same to the
    last bit.

    Raises
    ------
    InputError
        If ``f`` is not a Filament, or its wire radius is below
        :data:`MIN_WIRE_TO_ARC_RADIUS` times the radius of one of its arcs: a loop of
        radius R needs a wire radius of at least 1e-7 R (1000 km: 10 cm), a range that
        every real coil is far inside.
    """
    value = external_inductance(f) + internal_inductance(f, frequency)
    return float(value) if np.ndim(value) == 0 else value


def external_inductance(f: Filament) -> float:
    """The external part of a filament's self-inductance, current on the wire surface [H].

    See :func:`self_inductance` for the model and the valid range; it does not depend on
    frequency.
    """
    _check_filament(f, "f")
    _check_wire_resolves_arcs(f, "f")
    a2 = f.wire_radius**2
    lines, arcs = f.line_segments, f.arc_rows
    own, arcs_lines, arcs_own = _sums(
        ((_segments.neumann_self_rows, (lines, f.wire_radius), len(lines), None),
         (_arcs.arcs_lines_rows, (arcs, lines, a2), len(arcs), len(lines)),
         (_arcs.arcs_self_rows, (arcs, a2), len(arcs), None)),
        f"inductance of {f.name}")
    return MU0 / (4 * np.pi) * (own + 2 * arcs_lines + arcs_own)


def _sums(sums, desc: str) -> list[float]:
    """The value of each Neumann sum of ``sums``, in chunks of rows if they are large.

    ``sums`` holds (rows kernel, arguments, rows, width): the kernel adds rows lo..hi to
    a running total; ``width`` is the pairs of each row, or None for a triangle (row i
    of n pairs with itself and the n - 1 - i after it). Up to :data:`CHUNK_PAIRS` pairs
    in all, each sum is one call over all its rows (what its ``*_sum`` kernel does);
    above, the rows go in the chunks of :func:`_row_chunks`, with a progress bar over
    the pairs.
    """
    sizes = [rows * width if width is not None else rows * (rows + 1) // 2
             for *_, rows, width in sums]
    if sum(sizes) <= CHUNK_PAIRS:
        return [part(*args, 0, rows, 0.0) for part, args, rows, _ in sums]
    bar = progress(None, desc, "pair", total=sum(sizes))
    values = []
    try:
        for part, args, rows, width in sums:
            total = 0.0
            for lo, hi, pairs in _row_chunks(rows, width):
                total = part(*args, lo, hi, total)
                bar.update(pairs)
            values.append(total)
    finally:
        bar.close()
    return values


def _row_chunks(rows: int, width: int | None) -> list[tuple[int, int, int]]:
    """(lo, hi, pairs) of consecutive rows, about :data:`PAIRS_PER_CHUNK` pairs each.

    A row starts a new chunk when the pairs before it reach the next multiple of
    PAIRS_PER_CHUNK, so the chunks depend on ``rows`` and ``width`` alone (``width``
    None: row i holds rows - i pairs). No chunks for a sum without pairs.
    """
    counts = (np.full(rows, width, dtype=np.int64) if width is not None
              else rows - np.arange(rows, dtype=np.int64))
    if rows == 0 or counts[0] == 0:
        return []
    before = np.concatenate([[0], np.cumsum(counts)])
    block = before[:-1] // PAIRS_PER_CHUNK
    edges = np.concatenate([[0], np.flatnonzero(np.diff(block)) + 1, [rows]])
    return [(int(lo), int(hi), int(before[hi] - before[lo]))
            for lo, hi in zip(edges[:-1], edges[1:], strict=True)]


def internal_inductance(f: Filament, frequency=None):
    """Internal inductance of a filament's wire, flux inside the conductor [H].

    Parameters
    ----------
    f : Filament
        The wire.
    frequency : float or array_like or str or pint.Quantity, optional
        Frequency or frequencies [Hz]; None means DC.

    Returns
    -------
    float or ndarray
        Im(Z'_i) / omega times the wire length, from the exact round-wire internal
        impedance; mu0 mu_r l / (8 pi) at DC. Shaped like ``frequency``.
    """
    _check_filament(f, "f")
    freq = 0.0 if frequency is None else _validate.frequencies(frequency)
    value = internal_inductance_per_length(f.wire_radius, f.conductor.conductivity,
                                           f.conductor.relative_permeability,
                                           freq) * f.length
    return float(value) if np.ndim(value) == 0 else value


def inductance_matrix(filaments: Sequence[Filament], frequency=None) -> np.ndarray:
    """Inductance matrix of several filaments [H].

    Parameters
    ----------
    filaments : sequence of Filament
        The coils, n of them.
    frequency : float or str or pint.Quantity, optional
        Frequency [Hz] for the internal inductance of the diagonal; None means DC.

    Returns
    -------
    ndarray, shape (n, n)
        Symmetric: self-inductances on the diagonal, mutual inductances off it [H].

    Raises
    ------
    InputError
        For what :func:`self_inductance` and :func:`mutual_inductance` refuse, naming the
        filaments by index (``filaments[i]``): coincident coils, for example.
    """
    try:
        items = list(filaments)
    except TypeError as err:
        raise InputError(f"`filaments` must be a sequence of Filament; got "
                         f"{type(filaments).__name__}.") from err
    if not items:
        raise InputError("`filaments` must contain at least one Filament; got none.")
    n = len(items)
    if frequency is not None and np.ndim(_validate.frequencies(frequency)) != 0:
        raise InputError(f"`frequency` must be one frequency [Hz] (or None for DC); got "
                         f"{frequency!r}.")
    for i, fi in enumerate(items):
        _check_filament(fi, f"filaments[{i}]")
        _check_wire_resolves_arcs(fi, f"filaments[{i}]")
    out = np.empty((n, n))
    for i, fi in enumerate(items):
        out[i, i] = self_inductance(fi, frequency)
        for j in range(i + 1, n):
            out[i, j] = out[j, i] = _mutual(fi, items[j],
                                            f"`filaments[{i}]` and `filaments[{j}]`")
    return out


def coupling_coefficients(inductance: np.ndarray) -> np.ndarray:
    """Coupling coefficients k_ij = M_ij / sqrt(L_i L_j) of an inductance matrix [1].

    Parameters
    ----------
    inductance : array_like, shape (n, n)
        A symmetric inductance matrix with a positive diagonal [H].

    Returns
    -------
    ndarray, shape (n, n)
        Ones on the diagonal.
    """
    try:
        mat = np.asarray(inductance, dtype=float)
    except (TypeError, ValueError) as err:
        raise InputError(f"`inductance` must be a square matrix of numbers [H]; got "
                         f"{inductance!r}.") from err
    if (mat.ndim != 2 or mat.shape[0] != mat.shape[1] or not np.all(np.isfinite(mat))
            or np.any(np.diag(mat) <= 0)):
        raise InputError("`inductance` must be a square matrix with a positive diagonal "
                         f"and finite entries [H]; got shape {mat.shape}, diagonal "
                         f"{np.diag(mat).tolist() if mat.ndim == 2 else None}.")
    scale = np.sqrt(np.diag(mat))
    return mat / np.outer(scale, scale)


def _neumann(a: Filament, b: Filament) -> float:
    """Neumann integral between two filaments over their lines and true arcs [m].

    Filaments far apart against the size of one of them (:data:`_far.FAR_RATIO`) go to
    :func:`_far.far_neumann`, which subtracts what cancels; the others to the closed forms.
    """
    (coil_a, sphere_a), (coil_b, sphere_b) = _far_coil(a), _far_coil(b)
    how = _far.choose(coil_a, coil_b, sphere_a, sphere_b)
    if how is not None:
        mode, swap = how
        return _far.far_neumann(*((coil_b, coil_a) if swap else (coil_a, coil_b)), mode)
    lines_a, lines_b, arcs_a, arcs_b = a.line_segments, b.line_segments, a.arc_rows, b.arc_rows
    lines, arcs_lines_b, arcs_lines_a, arcs = _sums(
        ((_segments.neumann_rows, (lines_a, lines_b), len(lines_a), len(lines_b)),
         (_arcs.arcs_lines_rows, (arcs_a, lines_b, 0.0), len(arcs_a), len(lines_b)),
         (_arcs.arcs_lines_rows, (arcs_b, lines_a, 0.0), len(arcs_b), len(lines_a)),
         (_arcs.arcs_arcs_rows, (arcs_a, arcs_b, 0.0), len(arcs_a), len(arcs_b))),
        f"mutual inductance of {a.name} and {b.name}")
    return lines + arcs_lines_b + arcs_lines_a + arcs


#: Each filament's (lines, arcs, delta) and bounding sphere, kept while it lives.
_FAR_COILS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _far_coil(f: Filament):
    """A filament as :mod:`wptskin.em._far` takes it, and its bounding sphere.

    ((lines, arcs, end minus start [m]), (centre [m], radius [m])).
    """
    known = _FAR_COILS.get(f)
    if known is None:
        delta = np.zeros(3) if f.closed else f.points[-1] - f.points[0]
        coil = (f.line_segments, f.arc_rows, delta)
        known = _FAR_COILS[f] = (coil, _far.bounding_sphere(coil[0], coil[1]))
    return known


def _check_wire_resolves_arcs(f: Filament, name: str) -> None:
    for k, arc in enumerate(f.arcs):
        if f.wire_radius < MIN_WIRE_TO_ARC_RADIUS * arc.radius:
            raise InputError(f"`{name}.wire_radius` must be at least {MIN_WIRE_TO_ARC_RADIUS:g} "
                             f"times the radius of each arc of {f.name!r} (the arc kernels "
                             f"resolve no thinner wire); got {f.wire_radius:.6g} m for arc {k} "
                             f"of radius {arc.radius:.6g} m.")


def _check_filament(f, name: str) -> None:
    if not isinstance(f, Filament):
        raise InputError(f"`{name}` must be a Filament; got {type(f).__name__}.")
