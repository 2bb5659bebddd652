"""Level-1 kernels: Neumann integrals over circular arcs, on the true curve.

The inner integral over an arc B at a point p in a direction tau,

    I_B(p, tau) = integral_B tau . dl_B / sqrt(|p - q|^2 + a2)   [1],

is written with theta = phi - psi (psi the azimuth of p about B's axis) as
r [C I_c + S I_s] with I_s = integral sin(theta)/sqrt(A - B cos theta), elementary, and
I_c = integral cos(theta)/sqrt(A - B cos theta), which the substitution theta = pi - 2u
turns into incomplete elliptic integrals of the first kind and of sin^2 u / Delta,
evaluated with Carlson's symmetric forms RF and RD (NIST DLMF 19.25.5, 19.25.9; B. C.
Carlson, Numer. Algorithms 10 (1995) 13-26). The outer integral over an arc A is done by
the trapezoidal rule for whole circles (spectrally accurate for periodic integrands,
doubled until two estimates agree) and by adaptive Gauss-Kronrod (7-15) otherwise.

Arcs are rows of 11 floats: centre (3), e1 (3), e2 (3), radius, sweep; a point is
c + r (cos phi e1 + sin phi e2), phi in [0, sweep].
"""

from __future__ import annotations

import math

import numba
import numpy as np

from wptskin.em._segments import GK_WG, GK_WK, GK_X, cross3, dot3, segment_inner, sub3

__all__ = ["carlson_rf", "carlson_rd", "arc_inner", "arcs_lines_sum", "arcs_arcs_sum",
           "arcs_self_sum", "arcs_lines_rows", "arcs_arcs_rows", "arcs_self_rows", "TOLERANCE"]

_jit = numba.njit(cache=True, nogil=True)

#: Relative tolerance of the outer quadratures, against the integral of |integrand|.
TOLERANCE = 1e-13


@_jit
def carlson_rf(x, y, z):
    """Carlson's RF(x, y, z) by duplication (x, y, z >= 0, at most one zero)."""
    for _ in range(100):
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * (sy + sz) + sy * sz
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
        mean = (x + y + z) / 3.0
        dx, dy, dz = (mean - x) / mean, (mean - y) / mean, (mean - z) / mean
        if max(abs(dx), abs(dy), abs(dz)) < 0.0025:
            break
    e2 = dx * dy - dz * dz
    e3 = dx * dy * dz
    return (1.0 + (e2 / 24.0 - 0.1 - 3.0 * e3 / 44.0) * e2 + e3 / 14.0) / math.sqrt(mean)


@_jit
def carlson_rd(x, y, z):
    """Carlson's RD(x, y, z) by duplication (x, y >= 0, at most one zero, z > 0)."""
    total, fac = 0.0, 1.0
    for _ in range(100):
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * (sy + sz) + sy * sz
        total += fac / (sz * (z + lam))
        fac *= 0.25
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
        mean = 0.2 * (x + y + 3.0 * z)
        dx, dy, dz = (mean - x) / mean, (mean - y) / mean, (mean - z) / mean
        if max(abs(dx), abs(dy), abs(dz)) < 0.0015:
            break
    ea = dx * dy
    eb = dz * dz
    ec = ea - eb
    ed = ea - 6.0 * eb
    ee = ed + ec + ec
    c1, c2, c3, c4 = 3.0 / 14.0, 1.0 / 6.0, 9.0 / 22.0, 3.0 / 26.0
    c5, c6 = 0.25 * c3, 1.5 * c4
    series = (1.0 + ed * (-c1 + c5 * ed - c6 * dz * ee)
              + dz * (c2 * ee + dz * (-c3 * ec + dz * c4 * ea)))
    return 3.0 * total + fac * series / (mean * math.sqrt(mean))


@_jit
def _f_and_g(u, kp2):
    """F(u) = int_0^u dv/D and G(u) = int_0^u sin^2 v/D dv, D = sqrt(cos^2 + kp2 sin^2)."""
    m = math.floor(u / math.pi + 0.5)
    w = u - m * math.pi  # in [-pi/2, pi/2]
    s, c = math.sin(w), math.cos(w)
    y = c * c + kp2 * s * s
    f = s * carlson_rf(c * c, y, 1.0)
    g = s * s * s * carlson_rd(c * c, y, 1.0) / 3.0
    if m != 0.0:
        f += 2.0 * m * carlson_rf(0.0, kp2, 1.0)
        g += 2.0 * m * carlson_rd(0.0, kp2, 1.0) / 3.0
    return f, g


@_jit
def arc_inner(p, tau, arc, a2):
    """Integral over the arc of tau . dl / sqrt(|p - q|^2 + a2) [1] (see module)."""
    c = (arc[0], arc[1], arc[2])
    e1 = (arc[3], arc[4], arc[5])
    e2 = (arc[6], arc[7], arc[8])
    r, sweep = arc[9], arc[10]
    d = sub3(p, c)
    n = cross3(e1, e2)
    r1, r2, z = dot3(d, e1), dot3(d, e2), dot3(d, n)
    rho = math.hypot(r1, r2)
    psi = math.atan2(r2, r1)
    alpha, beta = dot3(tau, e1), dot3(tau, e2)
    cos_c = beta * math.cos(psi) - alpha * math.sin(psi)
    sin_c = -(alpha * math.cos(psi) + beta * math.sin(psi))
    big_a = rho * rho + r * r + z * z + a2
    big_b = 2.0 * rho * r
    theta0, theta1 = -psi, sweep - psi
    d0 = math.sqrt(big_a - big_b * math.cos(theta0))
    d1 = math.sqrt(big_a - big_b * math.cos(theta1))
    i_s = 2.0 * (math.cos(theta0) - math.cos(theta1)) / (d0 + d1)
    apb = big_a + big_b
    kp2 = ((rho - r) ** 2 + z * z + a2) / apb  # 1 - k^2 without cancellation
    f0, g0 = _f_and_g(0.5 * (math.pi - theta0), kp2)
    f1, g1 = _f_and_g(0.5 * (math.pi - theta1), kp2)
    i_c = 2.0 / math.sqrt(apb) * (2.0 * (g0 - g1) - (f0 - f1))
    return r * (cos_c * i_c + sin_c * i_s)


@_jit
def _arc_point(arc, phi):
    cp, sp = math.cos(phi), math.sin(phi)
    r = arc[9]
    p = (arc[0] + r * (cp * arc[3] + sp * arc[6]), arc[1] + r * (cp * arc[4] + sp * arc[7]),
         arc[2] + r * (cp * arc[5] + sp * arc[8]))
    t = (-sp * arc[3] + cp * arc[6], -sp * arc[4] + cp * arc[7], -sp * arc[5] + cp * arc[8])
    return p, t


@_jit
def _integrand(phi, arc_a, kind, other, a2):
    """r_A times the inner integral of element ``other`` (0: line (6,), 1: arc (11,))."""
    p, t = _arc_point(arc_a, phi)
    if kind == 0:
        q0 = (other[0], other[1], other[2])
        v = sub3((other[3], other[4], other[5]), q0)
        m = math.sqrt(dot3(v, v))
        b = (v[0] / m, v[1] / m, v[2] / m)
        inner = dot3(t, b) * segment_inner(0.0, p, t, q0, b, m, a2)
    else:
        inner = arc_inner(p, t, other, a2)
    return arc_a[9] * inner


@_jit
def _over_arc(arc_a, kind, other, a2):
    """Integral over arc A's angle of :func:`_integrand` [m]."""
    sweep = arc_a[10]
    if sweep >= 2.0 * math.pi * (1.0 - 1e-12):  # whole circle: periodic trapezoid rule
        n = 16
        total, size = 0.0, 0.0
        for k in range(n):
            f = _integrand(2.0 * math.pi * k / n, arc_a, kind, other, a2)
            total += f
            size += abs(f)
        while n < (1 << 14):
            added, added_size = 0.0, 0.0
            for k in range(n):
                f = _integrand(2.0 * math.pi * (k + 0.5) / n, arc_a, kind, other, a2)
                added += f
                added_size += abs(f)
            change = abs(0.5 * (total + added) - total)  # n times (T_2n - T_n) / (2 pi)
            total, size, n = total + added, size + added_size, 2 * n
            if change <= TOLERANCE * 0.5 * size:
                break
        return 2.0 * math.pi * total / n
    panels = max(1, int(math.ceil(sweep / (0.25 * math.pi))))
    stack = [(sweep * i / panels, sweep * (i + 1) / panels) for i in range(panels)]
    result, size = 0.0, 0.0
    while stack:
        lo, hi = stack.pop()
        half, mid = 0.5 * (hi - lo), 0.5 * (hi + lo)
        centre = _integrand(mid, arc_a, kind, other, a2)
        kronrod, gauss, absolute = GK_WK[7] * centre, GK_WG[7] * centre, GK_WK[7] * abs(
            centre)
        for k in range(7):
            f1 = _integrand(mid - half * GK_X[k], arc_a, kind, other, a2)
            f2 = _integrand(mid + half * GK_X[k], arc_a, kind, other, a2)
            kronrod += GK_WK[k] * (f1 + f2)
            gauss += GK_WG[k] * (f1 + f2)
            absolute += GK_WK[k] * (abs(f1) + abs(f2))
        size = max(size, absolute * half * sweep / (hi - lo))
        if abs(kronrod - gauss) * half <= TOLERANCE * size or half < 1e-12 * sweep:
            result += kronrod * half
        else:
            stack.append((lo, mid))
            stack.append((mid, hi))
    return result


@_jit
def arcs_lines_sum(arcs, lines, a2):
    """Sum over arcs (n, 11) and line segments (m, 2, 3) of the Neumann integral [m]."""
    return arcs_lines_rows(arcs, lines, a2, 0, arcs.shape[0], 0.0)


@_jit
def arcs_lines_rows(arcs, lines, a2, lo, hi, total):
    """``total`` plus the terms of :func:`arcs_lines_sum` of the arcs ``lo <= i < hi`` [m].

    Rows taken in order, each call carrying the previous total, give the same sum to the
    last bit as one call over all of them (as for every ``*_rows`` kernel here).
    """
    row = np.empty(6)
    line = arcs.shape[0] * 0  # an int64, not a literal 0: one compiled _over_arc for both
    for i in range(lo, hi):
        for j in range(lines.shape[0]):
            for k in range(3):  # element by element: a slice copy compiles shape checks
                row[k] = lines[j, 0, k]
                row[3 + k] = lines[j, 1, k]
            total += _over_arc(arcs[i], line, row, a2)
    return total


@_jit
def arcs_arcs_sum(arcs_a, arcs_b, a2):
    """Sum over two sets of arcs (n, 11), (m, 11) of the Neumann integral [m]."""
    return arcs_arcs_rows(arcs_a, arcs_b, a2, 0, arcs_a.shape[0], 0.0)


@_jit
def arcs_arcs_rows(arcs_a, arcs_b, a2, lo, hi, total):
    """``total`` plus the terms of :func:`arcs_arcs_sum` of the arcs ``lo <= i < hi`` of A."""
    arc = arcs_a.shape[0] * 0 + 1  # an int64 (see arcs_lines_rows)
    for i in range(lo, hi):
        for j in range(arcs_b.shape[0]):
            total += _over_arc(arcs_a[i], arc, arcs_b[j], a2)
    return total


@_jit
def arcs_self_sum(arcs, a2):
    """Sum over all ordered pairs of one set of arcs, each with itself included [m]."""
    return arcs_self_rows(arcs, a2, 0, arcs.shape[0], 0.0)


@_jit
def arcs_self_rows(arcs, a2, lo, hi, total):
    """``total`` plus the terms of :func:`arcs_self_sum` of the rows ``lo <= i < hi`` [m].

    Row i holds arc i with itself and twice with every later arc j > i (n - i terms).
    """
    arc = arcs.shape[0] * 0 + 1  # an int64 (see arcs_lines_rows)
    for i in range(lo, hi):
        total += _over_arc(arcs[i], arc, arcs[i], a2)
        for j in range(i + 1, arcs.shape[0]):
            total += 2.0 * _over_arc(arcs[i], arc, arcs[j], a2)
    return total
