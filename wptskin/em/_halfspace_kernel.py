"""The remainder kernel of a layered half-space: quadrature in lambda and tables in rho.

The private half of :mod:`wptskin.em.halfspace` that computes the smooth part of the
reflected kernel, ``K_rem(rho, H) = int (R(lambda) - R_s) J0(lambda rho) e^{-lambda H}
d lambda``: the composite Gauss-Legendre rule in ``lambda``, the piecewise Chebyshev
tables in ``asinh(rho / H)`` (:class:`Remainder`, one per frequency and stack), the
compiled table look-ups (numba, ``cache=True``: compiled at their first use, about 1 s),
and the sum of the kernel over pairs of Gauss points (:func:`remainder_sum`). The
numerics and their accuracy are described in the module notes of
:mod:`wptskin.em.halfspace`.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import os

import numba
import numpy as np
from scipy import special

from wptskin.em._halfspace_layers import stack_reflection
from wptskin.runtime.blas import one_blas_thread

__all__ = ["Remainder", "remainder_sum", "pair_sums"]

_log = logging.getLogger(__name__)

# Quadrature in lambda: nodes per panel, the lowest panel edge and the upper limit (both
# times 1/H), the longest panel (times 1/H) and in periods of J0 at the largest rho.
_LAMBDA_NODES = 16
_LAMBDA_FLOOR = 1e-12
_LAMBDA_CEIL = 38.0
_LAMBDA_WIDTH = 2.0
_LAMBDA_PERIODS = 3.0
# Tables in x = asinh(rho / H): Chebyshev nodes per panel, panel width, the tolerance of
# the check at the panel middles (relative to the largest value) and the refinements.
_TABLE_NODES = 16
_TABLE_WIDTH = 0.5
_TABLE_TOL = 1e-12
_TABLE_REFINE = 4
# Fewer point pairs than this at one height are evaluated without a table (tables are kept
# on disk, so a table pays for itself on the second run even for a small block).
_DIRECT_BELOW = 100
# Elements of the largest temporary matrix (pairs times lambda nodes, or pairs).
_CHUNK = 1 << 21


def _lambda_rule(height: float, rho_max: float):
    """Nodes and weights [1/m] for int_0^inf f(lambda) J0(lambda rho) e^{-lambda H}."""
    top = _LAMBDA_CEIL / height
    cap = _LAMBDA_WIDTH / height
    if rho_max > 0:
        cap = min(cap, _LAMBDA_PERIODS * 2.0 * np.pi / rho_max)
    edges = [0.0, min(_LAMBDA_FLOOR / height, top)]
    while edges[-1] < top:
        e = edges[-1]
        edges.append(min(2.0 * e, e + cap, top))
    edges = np.array(edges)
    x, w = np.polynomial.legendre.leggauss(_LAMBDA_NODES)
    half = 0.5 * np.diff(edges)[:, None]
    mid = 0.5 * (edges[1:] + edges[:-1])[:, None]
    return (half * x + mid).ravel(), (half * w).ravel()


def _cheb_nodes(n: int) -> np.ndarray:
    return np.cos(np.pi * (np.arange(n) + 0.5) / n)


def _cheb_coefficients(values: np.ndarray) -> np.ndarray:
    """Chebyshev coefficients (..., n) of the interpolant through first-kind nodes."""
    n = values.shape[-1]
    k = np.arange(n)
    basis = np.cos(np.outer(k, np.pi * (k + 0.5) / n))
    coef = 2.0 / n * values @ basis.T
    coef[..., 0] *= 0.5
    return coef


_jit = numba.njit(cache=True, nogil=True)


@_jit
def _panel_value(s, width, coef, panels):
    """A table's interpolant at s = asinh(rho / H): Clenshaw's recurrence on its panel.

    ``coef`` (P, N) holds the ``panels`` panels' Chebyshev coefficients (P >= panels);
    s beyond the last panel extrapolates it.
    """
    x = s / width
    k = min(int(x), panels - 1)
    t = 2.0 * (x - k) - 1.0
    b1 = 0j
    b2 = 0j
    for m in range(coef.shape[1] - 1, 0, -1):
        b1, b2 = 2.0 * t * b1 - b2 + coef[k, m], b1
    return t * b1 - b2 + coef[k, 0]


@_jit
def _table_values(rho, height, width, coef):
    out = np.empty(rho.size, dtype=np.complex128)
    for i in range(rho.size):
        out[i] = _panel_value(math.asinh(rho[i] / height), width, coef, coef.shape[0])
    return out


@_jit
def _table_pairs(pa, da, oa, pb, db, ob, same, height, widths, panels, coefs, out):
    """Add sum (dl_i . dl_j)_horizontal K_rem(rho_ij) over pairs to out[f, owner_i, owner_j].

    ``pa``, ``da`` (m, 2): positions and weighted tangents; ``oa`` (m,) owners; likewise
    for b. With ``same`` (a and b are the same points) each pair is visited once. One
    table per frequency f: ``widths`` (F,), ``panels`` (F,) and ``coefs`` (F, P, N)
    (each padded to the most panels); the distance, its asinh and the tangents' product
    are worked out once for all of them.
    """
    for i in range(pa.shape[0]):
        start = i if same else 0
        for j in range(start, pb.shape[0]):
            rho = math.hypot(pa[i, 0] - pb[j, 0], pa[i, 1] - pb[j, 1])
            dot = da[i, 0] * db[j, 0] + da[i, 1] * db[j, 1]
            s = math.asinh(rho / height)
            for f in range(widths.shape[0]):
                val = dot * _panel_value(s, widths[f], coefs[f], panels[f])
                out[f, oa[i], ob[j]] += val
                if same and j != i:
                    out[f, ob[j], oa[i]] += val


@dataclasses.dataclass
class _Table:
    """Piecewise Chebyshev interpolant of K_rem(rho, H) on x = asinh(rho / H)."""

    height: float
    width: float
    coef: np.ndarray  # (panels, nodes) complex

    @property
    def rho_max(self) -> float:
        return self.height * np.sinh(self.width * len(self.coef))

    def __call__(self, rho: np.ndarray) -> np.ndarray:
        return _table_values(np.ascontiguousarray(rho, dtype=float), self.height,
                             self.width, self.coef)


class Remainder:
    """K_rem(rho, H) = int (R(lambda) - split) J0(lambda rho) e^{-lambda H} d lambda.

    One frequency and one stack; tables are built on demand and kept per height sum H.
    """

    def __init__(self, omega, thickness, sigma, mu, split, rho_max=0.0):
        self.args = (omega, thickness, sigma, mu)
        self.split = split
        self.rho_max = rho_max  # the range of rho that tables cover, at least [m]
        self.tables: dict[float, _Table] = {}

    def direct(self, rho: np.ndarray, height: float) -> np.ndarray:
        """Quadrature in lambda at every rho (1-D array) [1/m]."""
        if rho.size == 0:
            return np.zeros(0, dtype=complex)
        lam, w = _lambda_rule(height, float(rho.max()))
        g = (stack_reflection(lam, *self.args) - self.split) * (w * np.exp(-lam * height))
        out = np.empty(rho.size, dtype=complex)
        step = max(1, _CHUNK // lam.size)
        with one_blas_thread():  # hundreds of these products: threads cost, not help
            for s in range(0, rho.size, step):
                out[s:s + step] = special.j0(np.outer(rho[s:s + step], lam)) @ g
        return out

    def _build(self, height: float, rho_max: float) -> _Table:
        """The table for ``height`` covering ``rho_max``, from the disk cache if there.

        The table spans a whole number of panels of :data:`_TABLE_WIDTH` in x (the range
        rounded up), so that it depends on ``rho_max`` only through that number: a coil
        edited a little finds the table of the one before in the cache
        (:func:`wptskin.runtime.cache.cached`), and the values are the same whether it
        was read or computed.
        """
        from wptskin.runtime.cache import cached

        x_max = np.arcsinh(rho_max / height) * (1.0 + 1e-12) + 1e-12
        panels = max(1, math.ceil(x_max / _TABLE_WIDTH))
        coef = cached("halfspace-table", (*self.args, self.split, height, panels),
                      lambda: self._coefficients(height, panels), (__name__,
                                                                   "wptskin.em._halfspace_layers"))
        return _Table(height, panels * _TABLE_WIDTH / len(coef), coef)

    def _coefficients(self, height: float, panels: int) -> np.ndarray:
        """The Chebyshev coefficients (panels', nodes) of the table over ``panels`` panels.

        The panels are halved until the interpolant matches the kernel at every panel's
        middle to :data:`_TABLE_TOL` of the largest value (at most :data:`_TABLE_REFINE`
        times), so that panels' >= panels.
        """
        x_max = panels * _TABLE_WIDTH
        t = _cheb_nodes(_TABLE_NODES)
        for _ in range(_TABLE_REFINE + 1):
            width = x_max / panels
            coef = np.empty((panels, _TABLE_NODES), dtype=complex)
            check_x = width * (np.arange(panels) + 0.5)
            check = np.empty(panels, dtype=complex)
            # Panels far out need more lambda nodes: build them in groups of similar rho.
            for first in range(0, panels, 4):
                group = np.arange(first, min(first + 4, panels))
                x = width * (group[:, None] + 0.5 * (t + 1.0))
                rho = height * np.sinh(np.concatenate([x.ravel(), check_x[group]]))
                values = self.direct(rho, height)
                coef[group] = _cheb_coefficients(values[:x.size].reshape(x.shape))
                check[group] = values[x.size:]
            table = _Table(height, width, coef)
            scale = np.max(np.abs(coef[:, 0])) + np.max(np.abs(check))
            error = np.max(np.abs(table(height * np.sinh(check_x)) - check))
            if error <= _TABLE_TOL * scale:
                break
            panels *= 2
        else:
            _log.debug("K_rem table at H = %g m: interpolation error %.2g of the scale",
                       height, error / scale)
        return coef

    def table(self, height: float, rho_max: float = 0.0) -> _Table:
        """The table for ``height`` [m], covering at least ``rho_max`` and self.rho_max."""
        table = self.tables.get(height)
        if table is None or rho_max > table.rho_max:
            table = self.tables[height] = self._build(height, max(rho_max, self.rho_max))
        return table

    def __call__(self, rho: np.ndarray, height: float) -> np.ndarray:
        """K_rem at the 1-D array ``rho`` [m] for the height sum ``height`` [m]."""
        table = self.tables.get(height)
        if rho.size < _DIRECT_BELOW and (table is None or rho.max() > table.rho_max):
            return self.direct(rho, height)
        return self.table(height, float(rho.max(initial=0.0)))(rho)


def remainder_sum(points, kernels: list[Remainder], n: int) -> np.ndarray:
    """sum_i sum_j (dl_i . dl_j)_horizontal K_rem(rho_ij, h_i + h_j) per filament pair [m].

    One sum per kernel (a frequency each), shape (F, n, n): the pairs are visited once
    for all of them.
    """
    pos, dl, owner, height = points
    count = len(kernels)
    # Points of vertical wire have no horizontal current: their every term is zero, and
    # each of their heights would be a class of its own, its blocks too small for a table.
    flat = (dl[:, 0] != 0.0) | (dl[:, 1] != 0.0)
    if not flat.all():
        pos, dl, owner, height = pos[flat], dl[flat], owner[flat], height[flat]
    if len(pos) == 0:
        return np.zeros((count, n, n), dtype=complex)
    onehot = np.zeros((len(pos), n))
    onehot[np.arange(len(pos)), owner] = 1.0
    # Height classes: equal heights (to 1e-12 of the largest) share their tables.
    quantum = 1e-12 * float(height.max())
    keys, inverse = np.unique(np.round(height / quantum), return_inverse=True)
    members = [np.flatnonzero(inverse == c) for c in range(len(keys))]
    level = np.array([height[m].mean() for m in members])
    flat_pos = np.ascontiguousarray(pos[:, :2])
    flat_dl = np.ascontiguousarray(dl[:, :2])
    blocks, tabled = [], []
    for u in range(len(members)):
        for v in range(u, len(members)):
            iu, iv = members[u], members[v]
            big_h = float(level[u] + level[v])
            block = np.zeros((count, n, n), dtype=complex)
            if len(iu) * len(iv) >= _DIRECT_BELOW:
                # built here, in order: tables are Python
                tables = [kernel.table(big_h) for kernel in kernels]
                coefs = np.zeros((count, max(len(tb.coef) for tb in tables), _TABLE_NODES),
                                 dtype=complex)
                for f, tb in enumerate(tables):
                    coefs[f, :len(tb.coef)] = tb.coef
                tabled.append((flat_pos[iu], flat_dl[iu], owner[iu], flat_pos[iv],
                               flat_dl[iv], owner[iv], u == v, big_h,
                               np.array([tb.width for tb in tables]),
                               np.array([len(tb.coef) for tb in tables]), coefs, block))
            else:
                rho = np.hypot(pos[iu, 0][:, None] - pos[iv, 0],
                               pos[iu, 1][:, None] - pos[iv, 1])
                dot = dl[iu, 0][:, None] * dl[iv, 0] + dl[iu, 1][:, None] * dl[iv, 1]
                for f, kernel in enumerate(kernels):
                    k = kernel.direct(rho.ravel(), big_h).reshape(rho.shape)
                    block[f] = onehot[iu].T @ ((dot * k) @ onehot[iv])
            blocks.append((block, u == v))
    pair_sums(tabled)
    out = np.zeros((count, n, n), dtype=complex)
    for block, same in blocks:  # in the same order, whichever thread filled them
        out += block if same else block + block.transpose(0, 2, 1)
    return 0.5 * (out + out.transpose(0, 2, 1))


def pair_sums(calls) -> None:
    """Run the :func:`_table_pairs` calls, on two threads when there are several.

    The compiled kernel releases the GIL, and each call fills its own block, so the
    blocks are the same as one after the other.
    """
    if len(calls) < 2 or (os.cpu_count() or 1) < 2:
        for args in calls:
            _table_pairs(*args)
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=2) as pool:
        for done in [pool.submit(_table_pairs, *args) for args in calls]:
            done.result()

