"""Level-1 kernels: the Neumann integral between straight segments, in closed form.

For segments A (p0 -> p1) and B (q0 -> q1) these give the geometric part of the mutual
inductance,

    N(A, B) = integral_A integral_B  dl_A . dl_B / |r_A - r_B|   [m],

so that M = mu0 / (4 pi) N. Nothing is validated. Every configuration is handled in
closed form or by converged quadrature, without NaN:

- segments that share an end point: Grover's formula for filaments meeting at a point;
- segments far apart (midpoints ``FAR_PAIR`` (l + m) apart or more), where the closed
  forms below lose (distance / length)^2 times the rounding error: 4-, 6- or
  8-point Gauss-Legendre along the shorter one, the inner integral in closed form
  (error below 1e-17);
- segments of very unequal lengths (one shorter than ``UNEQUAL`` of the other), where
  the closed forms lose the length ratio: the adaptive quadrature of the near-parallel
  band below, along the shorter one;
- parallel segments (sine of the angle below ``PARALLEL_SIN`` = 1e-15), collinear ones
  included: Grover's formula for parallel filaments with offsets (treating tilted
  segments as parallel errs by the tilt times dM/dtilt, so the band is kept at rounding
  level);
- all others at an angle whose sine is at least ``GENERAL_SIN``: the antiderivative of
  1/R over two lines in the coordinates of their common perpendicular (Grover's formula
  for filaments in any desired positions);
- nearly parallel segments in between, where that formula loses digits to cancellation
  (its error grows like 1e-16 / sin^2): the inner integral in closed form and the outer
  one by adaptive Gauss-Kronrod (7-15) quadrature to a relative 1e-14. The inner
  integral beyond an end of the other segment is ln((far + R_far)/(near + R_near)) as a
  log1p of a ratio formed without subtraction (the difference of two asinh cancels).

Measured against mpmath (30 digits) over tilts 1e-16..0.1 rad, distances 1e-3..10^3
lengths and length ratios down to 1e-6: 2e-13 relative or better (the worst just above
``GENERAL_SIN`` for short segments).

The far-field sums of :mod:`wptskin.em._far` (first and second differences of 1/R over
quadrature nodes) are compiled here too.

With ``a2`` = a^2 > 0 the same formulas give the reduced kernel 1/sqrt(R^2 + a^2), the
integral between one segment's axis and a filament on the other's wire surface, which the
self-inductance of a round wire of radius a needs (every d^2 of the formulas becomes
d^2 + a^2).

The kernels are compiled with numba; a pair costs about 0.1-0.5 us.

References: F. W. Grover, *Inductance Calculations*, 1946, ch. 5; C. R. Paul,
*Inductance: Loop and Partial*, 2010, ch. 5.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["neumann_segments", "neumann_sum", "neumann_self_sum", "neumann_rows",
           "neumann_self_rows", "self_segment", "pair",
           "PARALLEL_SIN", "GENERAL_SIN", "FAR_PAIR", "UNEQUAL", "segment_inner", "sub3", "dot3",
           "cross3", "GK_X", "GK_WK", "GK_WG", "first_difference_sum",
           "second_difference_sum"]

#: Below this sine of the angle between two segments they are treated as parallel.
PARALLEL_SIN = 1e-15
#: From this sine on the general closed form is used (its cancellation error is ~1e-13).
GENERAL_SIN = 3e-2
#: Segments whose midpoints are this many times the sum of their lengths apart, or more,
#: are integrated by Gauss-Legendre quadrature (the closed forms cancel there).
FAR_PAIR = 2.0
#: A segment shorter than this fraction of the other's length is integrated by quadrature
#: along it, the inner integral over the long one in closed form (the closed forms of the
#: pair lose the ratio of the lengths: 4e-13 relative at 1e-4, 2e-11 at 1e-6).
UNEQUAL = 1e-3

_jit = numba.njit(cache=True, nogil=True)


@_jit
def sub3(a, b):
    """The difference a - b of two 3-vectors (tuples or arrays), as a tuple."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@_jit
def dot3(a, b):
    """The dot product a . b of two 3-vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@_jit
def cross3(a, b):
    """The cross product a x b of two 3-vectors, as a tuple."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@_jit
def _scale(a, k):
    return (a[0] * k, a[1] * k, a[2] * k)


@_jit
def _norm(a):
    return math.sqrt(dot3(a, a))


@_jit
def _same(a, b):
    return a[0] == b[0] and a[1] == b[1] and a[2] == b[2]


@_jit
def self_segment(length, radius):
    """Neumann integral of a round straight wire with itself, current on its surface [m].

    The integral between the axis and a parallel filament one radius away (the geometric
    mean distance of a circle from itself; Grover 1946, eq. 7):
    2 [l asinh(l/a) - sqrt(l^2 + a^2) + a].
    """
    return 2.0 * (length * math.asinh(length / radius) - math.hypot(length, radius) + radius)


@_jit
def pair(p0, p1, q0, q1, a2=0.0):
    """Neumann integral of segments p0->p1 and q0->q1 (3-tuples or arrays) [m].

    ``a2`` > 0 [m^2] gives the reduced kernel 1/sqrt(R^2 + a2) instead of 1/R.
    """
    # As tuples, so that every helper below is compiled for one argument type only.
    p0, p1 = (p0[0], p0[1], p0[2]), (p1[0], p1[1], p1[2])
    q0, q1 = (q0[0], q0[1], q0[2]), (q1[0], q1[1], q1[2])
    if a2 == 0.0 and (_same(p0, q0) or _same(p0, q1) or _same(p1, q0) or _same(p1, q1)):
        return _meeting(p0, p1, q0, q1)
    u = sub3(p1, p0)
    v = sub3(q1, q0)
    l, m = _norm(u), _norm(v)
    sin = _norm(cross3(u, v)) / (l * m)
    gap = _norm(sub3(sub3(q0, p0), _scale(sub3(u, v), 0.5)))
    if gap >= FAR_PAIR * (l + m):
        return _far_pair(p0, u, l, q0, v, m, a2, gap)
    if m < UNEQUAL * l:  # the closed forms lose l/m: integrate along the short one
        return _near_parallel(q0, q1, p0, p1, a2)
    if l < UNEQUAL * m:
        return _near_parallel(p0, p1, q0, q1, a2)
    if sin < PARALLEL_SIN:
        return _parallel(p0, p1, q0, q1, a2)
    if sin >= GENERAL_SIN:
        return _general(p0, p1, q0, q1, a2)
    return _near_parallel(p0, p1, q0, q1, a2)


@_jit
def _meeting(p0, p1, q0, q1):
    """Segments sharing an end point, both re-directed away from it (Grover 1946)."""
    a_leaves = _same(p0, q0) or _same(p0, q1)
    vertex = p0 if a_leaves else p1
    a = sub3(p1 if a_leaves else p0, vertex)
    b_leaves = _same(q0, vertex)
    b = sub3(q1 if b_leaves else q0, vertex)
    sign = 1.0 if a_leaves == b_leaves else -1.0
    l, m = _norm(a), _norm(b)
    # 1 - cos from the difference of the unit vectors keeps precision at small angles.
    diff = sub3(_scale(a, 1.0 / l), _scale(b, 1.0 / m))
    one_minus_cos = 0.5 * dot3(diff, diff)
    r = _norm(sub3(a, b))
    # I = cos [l ln((l + m + R)/(l - m + R)) + m ln((l + m + R)/(m - l + R))].
    den_l = _diff_plus_r(l, m, r, one_minus_cos)
    den_m = _diff_plus_r(m, l, r, one_minus_cos)
    if den_l <= 0.0 or den_m <= 0.0:  # the two segments overlap: the integral diverges
        return math.inf
    total = l + m + r
    return sign * (1.0 - one_minus_cos) * (l * math.log(total / den_l)
                                           + m * math.log(total / den_m))


@_jit
def _diff_plus_r(x, y, r, one_minus_cos):
    """X - y + R, written as 2 x y (1 - cos)/(R + y - x) where R ~ y - x would cancel."""
    if y > x:
        return 2.0 * x * y * one_minus_cos / (r + y - x)
    return x - y + r


@_jit
def _parallel(p0, p1, q0, q1, a2):
    """Parallel segments: Grover's alpha-beta-gamma-delta formula (collinear included)."""
    u = sub3(p1, p0)
    l = _norm(u)
    e = _scale(u, 1.0 / l)
    v = sub3(q1, q0)
    m = _norm(v)
    sign = 1.0 if dot3(v, e) > 0 else -1.0
    rel = sub3(q0 if sign > 0 else q1, p0)  # B re-directed along A
    o = dot3(rel, e)
    perp = sub3(rel, _scale(e, o))
    d = math.sqrt(dot3(perp, perp) + a2)
    if d == 0.0 and o < l and o + m > 0.0:  # collinear and overlapping
        return math.inf
    return sign * (_primitive(o + m, d) - _primitive(o + m - l, d) - _primitive(o, d)
                   + _primitive(o - l, d))


@_jit
def _primitive(x, d):
    """H(x) = x asinh(x/d) - sqrt(x^2 + d^2), with H'' = 1/sqrt(x^2 + d^2).

    For collinear segments (d = 0) the terms |x| ln d, whose four-corner sum vanishes when
    the segments do not overlap, are dropped: H = |x| ln(2|x|) - |x|, with 0 ln 0 = 0.
    """
    ax = abs(x)
    if d > 0.0:
        return ax * math.asinh(ax / d) - math.hypot(x, d)
    return (ax * math.log(2.0 * ax) if ax > 0.0 else 0.0) - ax


@_jit
def _general(p0, p1, q0, q1, a2):
    """Segments at an angle: the antiderivative in common-perpendicular coordinates."""
    u, v = sub3(p1, p0), sub3(q1, q0)
    l, m = _norm(u), _norm(v)
    a, b = _scale(u, 1.0 / l), _scale(v, 1.0 / m)
    c = dot3(a, b)
    if c == 0.0:  # perpendicular: dl_A . dl_B vanishes everywhere
        return 0.0
    n = cross3(a, b)
    s2 = dot3(n, n)
    s = math.sqrt(s2)
    w = sub3(p0, q0)
    aw, bw = dot3(a, w), dot3(b, w)
    foot_a = (c * bw - aw) / s2  # parameters of the common perpendicular's feet
    foot_b = (bw - c * aw) / s2
    d = math.sqrt((dot3(w, n) / s) ** 2 + a2)
    x0, x1 = -foot_a, l - foot_a
    y0, y1 = -foot_b, m - foot_b
    return c * (_corner(x1, y1, c, s, d) - _corner(x0, y1, c, s, d)
                - _corner(x1, y0, c, s, d) + _corner(x0, y0, c, s, d))


@_jit
def _corner(x, y, c, s, d):
    """F(x, y) with d^2 F / dx dy = 1/R, R^2 = x^2 + y^2 - 2 x y c + d^2."""
    # R^2 = (x - y c)^2 + y^2 s^2 + d^2, summed with hypot so tiny terms cannot underflow.
    r = math.hypot(math.hypot(x - y * c, y * s), d)
    f = _x_log(x, y - x * c, r, s, d) + _x_log(y, x - y * c, r, s, d)
    if d > 0.0:
        f -= (d / s) * math.atan((d * d * c + x * y * s * s) / (d * r * s))
    return f


@_jit
def _x_log(x, proj, r, s, d):
    """X ln(proj + R), using proj + R = (x^2 s^2 + d^2)/(R - proj) when proj < 0.

    hypot keeps x^2 s^2 + d^2 from underflowing to 0 for tiny x and d.
    """
    if x == 0.0:
        return 0.0
    if proj >= 0.0:
        return x * math.log(proj + r)
    return x * (2.0 * math.log(math.hypot(x * s, d)) - math.log(r - proj))


@_jit
def segment_inner(t, p0, a, q0, b, m, a2):
    """Integral over B (from q0 along unit b, length m) of dt'/sqrt(|p - q|^2 + a2) [1]."""
    rel = sub3((p0[0] + t * a[0], p0[1] + t * a[1], p0[2] + t * a[2]), q0)
    along = dot3(rel, b)
    perp = sub3(rel, _scale(b, along))
    h = math.sqrt(dot3(perp, perp) + a2)
    if along < 0.0 or along > m:  # p projects beyond an end of B: the asinh terms cancel
        near = -along if along < 0.0 else along - m
        far = near + m
        r_near, r_far = math.sqrt(near * near + h * h), math.sqrt(far * far + h * h)
        # asinh(far/h) - asinh(near/h) = ln((far + R_far) / (near + R_near)), the difference
        # of the numerator and denominator written without subtraction (h = 0 included).
        return math.log1p(m * (1.0 + (far + near) / (r_far + r_near)) / (near + r_near))
    if h > 0.0:
        return math.asinh((m - along) / h) + math.asinh(along / h)
    # On B itself (a node where crossing wires meet: the singularity is integrable and
    # one node's value does not matter); as before, the finite log of the two distances.
    near, far = min(along, m - along), max(along, m - along)
    return math.log(far / near)


# Gauss-Kronrod 7-15 nodes on [-1, 1] (positive half; the last is 0) and weights.
GK_X = np.array([0.991455371120812639, 0.949107912342758525, 0.864864423359769073,
                  0.741531185599394440, 0.586087235467691130, 0.405845151377397167,
                  0.207784955007898468, 0.0])
GK_WK = np.array([0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                   0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                   0.204432940075298892, 0.209482141084727828])
GK_WG = np.array([0.0, 0.129484966168869693, 0.0, 0.279705391489276668, 0.0,
                   0.381830050505118945, 0.0, 0.417959183673469388])


# Gauss-Legendre nodes and weights on [-1, 1], 4, 6 and 8 points.
GL4_X, GL4_W = np.polynomial.legendre.leggauss(4)
GL6_X, GL6_W = np.polynomial.legendre.leggauss(6)
GL8_X, GL8_W = np.polynomial.legendre.leggauss(8)


@_jit
def _far_pair(p0, u, l, q0, v, m, a2, gap):
    """Segments far apart (midpoints ``gap`` >= FAR_PAIR (l + m) apart): Gauss-Legendre.

    The inner integral over the longer segment in closed form, the outer one over the
    shorter by n-point Gauss-Legendre. The points of the longer are gap - (l + m)/2 from
    the shorter or more, x - 1 of its half-lengths with x >= 7 (x >= 15 from 4 (l + m),
    x >= 63 from 16 (l + m)), so the integrand is analytic within the ellipse of
    rho = x + sqrt(x^2 - 1) and the rule's error is below rho^(-2n): 5e-19 (8 points),
    2e-18 (6), 2e-17 (4). Every node adds with the same sign: no cancellation, where the
    general closed form loses (distance / length)^2 times the rounding error.
    """
    if l > m:
        p0, u, l, q0, v, m = q0, v, m, p0, u, l
    a, b = _scale(u, 1.0 / l), _scale(v, 1.0 / m)
    ratio = gap / (l + m)
    nodes, weights = (GL4_X, GL4_W) if ratio >= 16.0 else (
        (GL6_X, GL6_W) if ratio >= 4.0 else (GL8_X, GL8_W))
    total = 0.0
    for k in range(len(nodes)):
        total += weights[k] * segment_inner(0.5 * l * (1.0 + nodes[k]), p0, a, q0, b, m, a2)
    return dot3(a, b) * 0.5 * l * total


@_jit
def _near_parallel(p0, p1, q0, q1, a2):
    """Nearly parallel segments: closed-form inner integral, adaptive outer quadrature."""
    u, v = sub3(p1, p0), sub3(q1, q0)
    l, m = _norm(u), _norm(v)
    a, b = _scale(u, 1.0 / l), _scale(v, 1.0 / m)
    # Start from panels split where B's end points project onto A: the kinks of width h.
    # (The cuts are ordered by hand: sorting a list costs numba seconds of compilation.)
    t0, t1 = dot3(sub3(q0, p0), a), dot3(sub3(q1, p0), a)
    inside0, inside1 = 0.0 < t0 < l, 0.0 < t1 < l
    if inside0 and inside1 and t1 < t0:
        t0, t1 = t1, t0
    elif inside1 and not inside0:
        t0, inside0, inside1 = t1, True, False
    stack = [(0.0, l)]
    if inside0:
        stack = [(0.0, t0), (t0, l)]
        if inside1:
            stack = [(0.0, t0), (t0, t1), (t1, l)]
    total = 0.0
    scale = 0.0
    while stack:
        lo, hi = stack.pop()
        half, mid = 0.5 * (hi - lo), 0.5 * (hi + lo)
        centre = segment_inner(mid, p0, a, q0, b, m, a2)
        kronrod = GK_WK[7] * centre
        gauss = GK_WG[7] * centre
        for k in range(7):
            f = (segment_inner(mid - half * GK_X[k], p0, a, q0, b, m, a2)
                 + segment_inner(mid + half * GK_X[k], p0, a, q0, b, m, a2))
            kronrod += GK_WK[k] * f
            gauss += GK_WG[k] * f
        kronrod *= half
        gauss *= half
        scale = max(scale, abs(kronrod))
        if abs(kronrod - gauss) <= 1e-14 * scale or half < 1e-15 * l:
            total += kronrod
        else:
            stack.append((lo, mid))
            stack.append((mid, hi))
    return dot3(a, b) * total


@_jit
def first_difference_sum(pa, wa, pb, wb):
    """Sum of (wa_i . wb_j) [1/|pa_i - pb_j| - 1/|pa_i|] over node pairs [m].

    Quadrature nodes pa (n, 3), pb (m, 3) [m] and weighted tangents wa, wb [m] of
    :mod:`wptskin.em._far`; the difference is formed without subtraction,
    -(|p|^2 - |p - y|^2 ...) as -(2 p.d + d.d) / (|p| |p + d| (|p| + |p + d|)), d = -y.
    """
    total = 0.0
    for i in range(pa.shape[0]):
        p = (pa[i, 0], pa[i, 1], pa[i, 2])
        w = (wa[i, 0], wa[i, 1], wa[i, 2])
        np_ = _norm(p)
        row = 0.0
        for j in range(pb.shape[0]):
            d = (-pb[j, 0], -pb[j, 1], -pb[j, 2])
            npd = _norm((p[0] + d[0], p[1] + d[1], p[2] + d[2]))
            g = -(2.0 * dot3(p, d) + dot3(d, d)) / (np_ * npd * (np_ + npd))
            row += (w[0] * wb[j, 0] + w[1] * wb[j, 1] + w[2] * wb[j, 2]) * g
        total += row
    return total


@_jit
def second_difference_sum(big_r, pa, wa, pb, wb):
    """Sum of (wa_i . wb_j) G(R, a_i, -b_j) over node pairs [m].

    G is the second difference 1/|R+a+b| - 1/|R+a| - 1/|R+b| + 1/|R|, formed without
    subtraction (see :mod:`wptskin.em._far`).
    """
    r = (big_r[0], big_r[1], big_r[2])
    p0 = _norm(r)
    total = 0.0
    for i in range(pa.shape[0]):
        a = (pa[i, 0], pa[i, 1], pa[i, 2])
        w = (wa[i, 0], wa[i, 1], wa[i, 2])
        ra = (r[0] + a[0], r[1] + a[1], r[2] + a[2])
        p1 = _norm(ra)
        aa = dot3(a, a)
        dp = (2.0 * dot3(r, a) + aa) / (p1 + p0)  # |R+a| - |R|
        row = 0.0
        for j in range(pb.shape[0]):
            b = (-pb[j, 0], -pb[j, 1], -pb[j, 2])
            rb = (r[0] + b[0], r[1] + b[1], r[2] + b[2])
            q0 = _norm(rb)
            q1 = _norm((ra[0] + b[0], ra[1] + b[1], ra[2] + b[2]))
            dq = (2.0 * dot3(rb, a) + aa) / (q1 + q0)  # |R+a+b| - |R+b|
            n0 = 2.0 * dot3(r, b) + dot3(b, b)
            big_q0 = p0 * q0 * (p0 + q0)
            big_q1 = p1 * q1 * (p1 + q1)
            change = (dp * q1 + p0 * dq) * (p1 + q1) + p0 * q0 * (dp + dq)  # Q1 - Q0
            g = (n0 * change - 2.0 * dot3(a, b) * big_q0) / (big_q0 * big_q1)
            row += (w[0] * wb[j, 0] + w[1] * wb[j, 1] + w[2] * wb[j, 2]) * g
        total += row
    return total


@_jit
def _pairs_elementwise(p0, p1, q0, q1, a2, out):
    for i in range(len(out)):
        out[i] = pair(p0[i], p1[i], q0[i], q1[i], a2)


@_jit
def neumann_sum(seg_a, seg_b):
    """Sum of the Neumann integrals of all segment pairs of two polylines [m].

    ``seg_a``, ``seg_b``: arrays (n, 2, 3) and (m, 2, 3) of segment end points [m].
    """
    return neumann_rows(seg_a, seg_b, 0, seg_a.shape[0], 0.0)


@_jit
def neumann_rows(seg_a, seg_b, lo, hi, total):
    """``total`` plus the terms of :func:`neumann_sum` of the rows ``lo <= i < hi`` of A [m].

    Rows taken in order, each call carrying the previous one's total, add the terms in
    the same order as one call over all rows: the sum is the same to the last bit.
    """
    for i in range(lo, hi):
        for j in range(seg_b.shape[0]):
            total += pair(seg_a[i, 0], seg_a[i, 1], seg_b[j, 0], seg_b[j, 1], 0.0)
    return total


@_jit
def neumann_self_sum(seg, radius):
    """Neumann integral of a polyline of round wire with itself, current on its surface [m].

    Every pair of segments, each with itself included, with the reduced kernel
    1/sqrt(R^2 + a^2): the integral between the wire's axis and a filament on its surface
    (at the geometric mean distance a of a circle from itself). Splitting a straight
    segment into pieces leaves it unchanged, and for smooth curves the sum converges to
    the thin-wire inductance as the segments shrink.
    """
    return neumann_self_rows(seg, radius, 0, seg.shape[0], 0.0)


@_jit
def neumann_self_rows(seg, radius, lo, hi, total):
    """``total`` plus the terms of :func:`neumann_self_sum` of the rows ``lo <= i < hi`` [m].

    Row i holds segment i with itself and with every later segment j > i (n - i terms);
    rows taken in order, each call carrying the previous total, give the same sum to the
    last bit as one call.
    """
    n = seg.shape[0]
    a2 = radius * radius
    for i in range(lo, hi):
        total += self_segment(_norm(sub3(seg[i, 1], seg[i, 0])), radius)
        for j in range(i + 1, n):
            total += 2.0 * pair(seg[i, 0], seg[i, 1], seg[j, 0], seg[j, 1], a2)
    return total


def neumann_segments(p0, p1, q0, q1, a2: float = 0.0) -> np.ndarray:
    """Neumann integral of each pair of segments (p0->p1, q0->q1), broadcasting [m].

    Parameters
    ----------
    p0, p1, q0, q1 : array_like, shape (..., 3)
        End points [m]. Segments must have non-zero length; overlapping collinear
        segments give inf.
    a2 : float, optional
        Square of a wire radius [m^2] for the reduced kernel 1/sqrt(R^2 + a2).

    Returns
    -------
    ndarray, shape (...)
        integral integral dl_A . dl_B / R [m]; multiply by mu0/(4 pi) for henries.
    """
    arrays = np.broadcast_arrays(*(np.asarray(v, float) for v in (p0, p1, q0, q1)))
    shape = arrays[0].shape[:-1]
    flat = [np.ascontiguousarray(v.reshape(-1, 3)) for v in arrays]
    out = np.empty(len(flat[0]))
    _pairs_elementwise(*flat, float(a2), out)
    return out.reshape(shape)
