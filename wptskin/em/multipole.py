"""Exact eddy currents in parallel round wires: the two-dimensional multipole solution.

N straight, parallel round conductors (centres c_i, radii a_i, conductivity sigma_i,
relative permeability mu_i) carry the total currents I_i (peak phasors, e^{j omega t})
and may sit in a uniform transverse field H0. The axial vector potential A obeys

    inside wire i:  nabla^2 A + k_i^2 A = const_i,   k_i^2 = -j omega mu0 mu_i sigma_i,
    outside:        nabla^2 A = 0,

with A and (1/mu) dA/dr continuous at every surface. With w = z - c_i = r e^{j phi} the
position relative to wire i (z = x + j y), the field inside is
sum_n C_n J_n(k_i r) e^{j n phi}, and the field outside near wire i is

    A = (incident)  sum_{n>=1} [P_in (w / a_i)^n + Q_in (conj(w) / a_i)^n]
      + (own)       -mu0 I_i / (2 pi) ln r
                    + sum_{n>=1} [T_in (a_i / conj(w))^n + S_in (a_i / w)^n],

the incident part being the uniform field and the fields of the other wires (their
line currents and multipoles, re-expanded about c_i). Matching harmonic n at r = a_i
gives each wire's multipoles from the field that falls on it,

    T_in = Gamma_in P_in,   S_in = Gamma_in Q_in,
    Gamma_n = [n (mu_r - 1) + x r_{n+1}] / [n (mu_r + 1) - x r_{n+1}],
    x = k a,  r_m = J_m(x) / J_{m-1}(x),

(for mu_r = 1, Gamma_n = J_{n+1}(ka) / J_{n-1}(ka)); the n = 0 harmonic is the isolated
wire's skin effect. With the re-expansions

    ln|w + t| = ln|t| - sum_n (-1)^n / (2 n) [(w / t)^n + (conj(w) / conj(t))^n],
    (a_j / (w + t))^m = sum_n binom(m + n - 1, n) (-1)^n (a_j / t)^m (a_i / t)^n (w / a_i)^n,

t = c_i - c_j, the incident coefficients of all wires satisfy one linear system,

    P_i = B^P_i + sum_{j != i} H_ij Gamma_j Q_j,
    Q_i = B^Q_i + sum_{j != i} conj(H_ij) Gamma_j P_j,
    H_ij[n, m] = binom(m + n - 1, n) (-1)^n (a_i / t_ij)^n (a_j / t_ij)^m,

truncated at the multipole order M and solved with :func:`numpy.linalg.solve`, with BLAS
limited to one thread (:func:`wptskin.runtime.blas.one_blas_thread`). The time-averaged
power per unit length that enters wire i through its surface (Poynting) is

    P'_i = Re(Z'_i) |I_i|^2 / 2 - (2 pi omega / mu0) sum_{n=1}^{M} n Im(Gamma_in)
           (|P_in|^2 + |Q_in|^2)                                             [W/m],

Z'_i the isolated wire's internal impedance (:mod:`wptskin.em.skin`): the n = 0 term is
the skin effect of the wire's own current, the others are the proximity loss of the
field that falls on it, including its neighbours' eddy currents and the non-uniformity
of their field. Nothing is assumed about the skin depth.

The truncation error of the loss falls as q^{2M}, q = max_i a_i / (|c_i - c_j| - x_j),
x_j the distance from c_j of the limit point of the bipolar coordinates of the closest
pair (where the images of a perfectly conducting pair accumulate); for two equal wires
q = e^{-mu}, cosh mu = D / (2a). A first order is chosen so that 10 |Gamma_M / Gamma_1|
q^{2M} stays below a tolerance (1e-12 by default): measured truncation errors of the
loss are about 5 q^{2M} in a strong skin effect (Gamma_n ~ -1) and fall with
|Gamma_n| ~ |ka|^2 / (4 n^2) for n >> |ka|. The solution is then checked: the order is
doubled until the two highest harmonics carry less than the tolerance of every wire's
loss (for nearly touching wires with the same current the estimate is pessimistic:
their field vanishes in the gap).

References: C. Manneback, "An integral equation for skin effect in parallel conductors",
J. Math. Phys. 1 (1922) 123-146; G. S. Smith, "Proximity effect in systems of parallel
conductors", J. Appl. Phys. 43 (1972) 2196-2203; R. L. Stoll, *The Analysis of Eddy
Currents*, Clarendon, 1974; J. A. Tegopoulos, E. E. Kriezis, *Eddy Currents in Linear
Conducting Media*, Elsevier, 1985.

Examples
--------
Two galinstan wires of 1 mm radius, 3 mm apart, with the same current at 6.78 MHz (the
shipped TX's turns): the proximity effect adds 17.6 % to the skin-effect resistance
(Ferreira's uniform-field model: 20.0 %).

>>> r = parallel_wire_resistance([[0, 0], [3e-3, 0]], 1e-3, 3.46e6, 6.78e6)
>>> from wptskin.em.skin import internal_impedance_per_length
>>> skin = internal_impedance_per_length(1e-3, 3.46e6, 1.0, 6.78e6).real
>>> np.round(r / skin, 4)
array([1.1759, 1.1759])
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.special import comb, jve

from wptskin import _validate
from wptskin.constants import MU0
from wptskin.em.skin import internal_impedance_per_length
from wptskin.errors import InputError, WptskinWarning
from wptskin.runtime.blas import one_blas_thread

__all__ = ["parallel_wire_losses", "parallel_wire_resistance", "multipole_order",
           "reflection_coefficients", "loss_forms", "first_order", "MAX_ORDER",
           "ORDER_TOLERANCE"]

#: The largest multipole order used; a geometry that would need more (wires all but
#: touching in a strong skin effect) is solved at this order with a warning.
MAX_ORDER = 200
#: The default bound on the relative truncation error of the losses.
ORDER_TOLERANCE = 1e-12
#: The highest order tried first when the a-priori estimate asks for more.
_START_ORDER = 32
#: Unknowns x frequencies solved at once; bounds the temporaries to about 100 MB.
_BLOCK = 3_000_000


# --- level 1: kernels on SI arrays, no validation ---------------------------------------

def _bessel_ratios(x, count: int):
    """r_m = J_m(x) / J_{m-1}(x) for m = 1 ... count, shape x.shape + (count,).

    Where |x| > count / 2 from exponentially scaled Bessel functions (no order is then far
    beyond the argument, so nothing underflows); elsewhere by the backward recurrence
    r_m = x / (2 m - x r_{m+1}) started 40 orders above ``count`` from r = 0, which
    converges by at least (|x| / 2m)^2 <= 1/16 per step and is exact at x = 0.
    """
    x = np.asarray(x, dtype=complex)
    out = np.empty(x.shape + (count,), dtype=complex)
    big = np.abs(x) > count / 2
    if np.any(big):
        j = jve(np.arange(count + 1), x[big][:, None])
        out[big] = j[:, 1:] / j[:, :-1]
    small = ~big
    if np.any(small):
        xs = x[small]
        r = np.zeros_like(xs)
        for m in range(count + 40, 0, -1):
            r = xs / (2 * m - xs * r)
            if m <= count:
                out[small, m - 1] = r
    return out


def reflection_coefficients(ka, relative_permeability, order: int):
    """Gamma_n, n = 1 ... order: a wire's multipole field per incident harmonic [1].

    Parameters
    ----------
    ka : complex or ndarray
        k a = (1 - j) a / delta for each wire (and frequency).
    relative_permeability : float or ndarray
        mu_r, broadcast against ``ka``.
    order : int
        The highest harmonic.

    Returns
    -------
    ndarray of complex, shape ka.shape + (order,)
        Gamma_n = [n (mu_r - 1) + ka r_{n+1}] / [n (mu_r + 1) - ka r_{n+1}] with
        r_m = J_m(ka) / J_{m-1}(ka): the field (a / conj(w))^n scattered by the wire
        for the incident (w / a)^n (and likewise for the conjugate pair). Exactly
        (mu_r - 1) / (mu_r + 1) at DC; -1 for a perfect conductor; |Gamma_n| ~
        |ka|^2 / (4 n^2) for n >> |ka|.
    """
    ka = np.asarray(ka, dtype=complex)
    n = np.arange(1, order + 1)
    mu = np.asarray(relative_permeability, dtype=float)[..., None]
    xr = ka[..., None] * _bessel_ratios(ka, order + 1)[..., 1:]
    return (n * (mu - 1) + xr) / (n * (mu + 1) - xr)


def _coupling(z, radius, order: int):
    """H_ij[n, m] of the module docstring, shape (N, M, N, M); zero blocks on i = j."""
    count = len(z)
    n = np.arange(1, order + 1)
    t = z[:, None] - z[None, :]
    np.fill_diagonal(t, 1.0)  # the i = j blocks are zeroed below
    own = (radius[:, None] / t)[:, :, None] ** n                  # (a_i / t)^n, (i, j, n)
    other = (radius[None, :] / t)[:, :, None] ** n                # (a_j / t)^m, (i, j, m)
    binom = comb(n[:, None] + n[None, :] - 1, n[:, None]) * (-1.0) ** n[:, None]
    h = binom[None, None] * own[:, :, :, None] * other[:, :, None, :]   # (i, j, n, m)
    h[np.arange(count), np.arange(count)] = 0.0
    return h.transpose(0, 2, 1, 3)


def _sources(z, radius, currents, fields, order: int):
    """B^P and B^Q, shape (2, N, M, S): the incident field of the line currents and H0."""
    count, n = len(z), np.arange(1, order + 1)
    t = z[:, None] - z[None, :]
    np.fill_diagonal(t, 1.0)
    b = np.zeros((2, count, order, currents.shape[1]), dtype=complex)
    for k, tk in enumerate((t, np.conj(t))):
        term = (-1.0) ** n / n * (radius[:, None, None] / tk[:, :, None]) ** n  # (i, j, n)
        term[np.arange(count), np.arange(count)] = 0.0
        b[k] = MU0 / (4 * np.pi) * np.einsum("ijn,js->ins", term, currents)
    hx, hy = fields[:, 0], fields[:, 1]
    b[0, :, 0] += MU0 / 2 * radius[:, None] * (-1j * hx - hy)[None, :]
    b[1, :, 0] += MU0 / 2 * radius[:, None] * (1j * hx - hy)[None, :]
    return b


def multipole_order(z, radius, gamma_all, tol: float = ORDER_TOLERANCE) -> int:
    """An a-priori order: the smallest M with 10 max |Gamma_M / Gamma_1| q^{2M} < tol.

    ``gamma_all`` holds Gamma_n for n = 1 ... MAX_ORDER, shape (..., N, MAX_ORDER); q as
    in the module docstring. Returns MAX_ORDER if no order up to it is enough by this
    estimate, which is pessimistic for nearly touching wires with the same current
    (their field vanishes in the gap): :func:`loss_forms` checks the solution itself.
    """
    count = len(z)
    if count == 1:
        return 1
    d = np.abs(z[:, None] - z[None, :])
    np.fill_diagonal(d, np.inf)
    ai, aj = radius[:, None], radius[None, :]
    with np.errstate(invalid="ignore"):
        s = (d**2 + aj**2 - ai**2) / d             # limit point of wire j, from c_j
        xj = (s - np.sqrt(np.maximum(s**2 - 4 * aj**2, 0.0))) / 2
        q = np.where(np.isfinite(d), ai / (d - xj), 0.0)
    q = float(np.max(q))
    size = np.abs(gamma_all)
    first = size[..., :1]
    # relative to the first harmonic, which carries the loss of a (nearly) uniform field
    relative = np.divide(size, first, out=np.zeros_like(size), where=first > 0)
    decay = np.max(relative.reshape(-1, size.shape[-1]), axis=0)
    n = np.arange(1, decay.size + 1)
    # the largest |Gamma| at this order or above, so that the estimate only falls with M
    tail = np.maximum.accumulate(decay[::-1])[::-1]
    good = np.nonzero(10 * tail * q ** (2 * n) < tol)[0]
    return int(good[0]) + 1 if good.size else decay.size


def loss_forms(z, radius, conductivity, relative_permeability, frequency, currents, fields,
               order: int | None = None, tol: float = ORDER_TOLERANCE):
    """Proximity loss of each wire as a Hermitian form in the sources [W/m].

    Parameters
    ----------
    z : ndarray of complex, shape (N,)
        Wire centres x + j y [m].
    radius, conductivity, relative_permeability : ndarray, shape (N,)
        a [m], sigma [S/m], mu_r [1] of each wire.
    frequency : ndarray, shape (F,)
        Frequencies [Hz], >= 0.
    currents : ndarray of complex, shape (N, S)
        Total current of each wire for each of S source patterns [A].
    fields : ndarray of complex, shape (S, 2)
        Uniform transverse field (H_x, H_y) of each pattern [A/m].
    order : int, optional
        Multipole order M. By default the a-priori :func:`multipole_order` (at most
        _START_ORDER, at least 4 for several wires), doubled up to :data:`MAX_ORDER`
        until the two highest harmonics carry less than ``tol`` of every wire's loss
        (the loss is a sum of non-negative harmonic terms that fall geometrically); a
        warning if MAX_ORDER is not enough.

    Returns
    -------
    forms : ndarray of complex, shape (F, N, S, S)
        W with the eddy-current loss of wire i, for the sources sum_s v_s (pattern s),
        v^H W_i v [W/m] (the n >= 1 harmonics; the skin effect of the wire's own current
        is not included).
    order : int
        The multipole order used.
    """
    with one_blas_thread():  # many small solves: threads cost more than they save
        return _loss_forms(z, radius, conductivity, relative_permeability, frequency,
                           currents, fields, order, tol)


def _loss_forms(z, radius, conductivity, relative_permeability, frequency, currents, fields,
                order, tol):
    """:func:`loss_forms`, with the BLAS threads as they are."""
    omega = 2 * np.pi * frequency
    ka = _wave_numbers(radius, conductivity, relative_permeability, omega)
    if order is not None:
        return _solve_forms(z, radius, relative_permeability, omega, ka, currents, fields,
                            order)[0], order
    order = _first_order(z, radius, relative_permeability, ka, tol)
    if len(z) == 1:  # no coupling: the uniform field excites n = 1 only, exactly
        return _solve_forms(z, radius, relative_permeability, omega, ka, currents, fields,
                            1)[0], 1
    while True:
        forms, terms = _solve_forms(z, radius, relative_permeability, omega, ka, currents,
                                    fields, order)
        total = terms.sum(axis=-1)
        tail = np.divide(terms[..., -2:].sum(axis=-1), total, out=np.zeros_like(total),
                         where=total > 0)
        if np.all(tail < tol) or order == MAX_ORDER:
            break
        order = min(2 * order, MAX_ORDER)
    if not np.all(tail < tol):
        warnings.warn(f"the wires are so close that the multipole series needs more than "
                      f"{MAX_ORDER} orders; the losses are good to about "
                      f"{float(np.max(tail)):.1g} only", WptskinWarning, stacklevel=4)
    return forms, order


def _wave_numbers(radius, conductivity, relative_permeability, omega):
    """The k a = (1 - j) a / delta of each wire (axis 1) at each omega (axis 0) [1]."""
    return radius * np.sqrt(-1j * omega[:, None] * MU0 * relative_permeability
                            * conductivity)


def _first_order(z, radius, relative_permeability, ka, tol) -> int:
    """The order :func:`loss_forms` starts from, given each wire's k a.

    The a-priori :func:`multipole_order`, 4 to _START_ORDER for several wires; 1 for one.
    """
    order = multipole_order(z, radius, reflection_coefficients(
        ka, relative_permeability, MAX_ORDER), tol)
    return 1 if len(z) == 1 else int(np.clip(order, 4, _START_ORDER))


def first_order(z, radius, conductivity, relative_permeability, frequency,
                tol: float = ORDER_TOLERANCE) -> int:
    """The multipole order :func:`loss_forms` starts from for these wires [1].

    Parameters are as for :func:`loss_forms`. Returns the a-priori
    :func:`multipole_order`, clipped to 4 ... 32 for several wires (1 for one); the
    solution may double it until the losses converge. For estimating the work
    (:mod:`wptskin.link.workload`).
    """
    z = np.asarray(z, dtype=complex)
    count = len(z)
    radius = np.broadcast_to(np.asarray(radius, dtype=float), (count,))
    conductivity = np.broadcast_to(np.asarray(conductivity, dtype=float), (count,))
    mu = np.broadcast_to(np.asarray(relative_permeability, dtype=float), (count,))
    omega = 2 * np.pi * np.atleast_1d(np.asarray(frequency, dtype=float))
    return _first_order(z, radius, mu, _wave_numbers(radius, conductivity, mu, omega), tol)


def _solve_forms(z, radius, relative_permeability, omega, ka, currents, fields, order):
    """The forms of :func:`loss_forms` at one order, and the harmonics' loss terms.

    Returns ``forms`` (F, N, S, S) and ``terms`` (F, N, S, M): the loss of harmonic n
    of wire i for pattern s alone, n |Im Gamma_n| (|P_n|^2 + |Q_n|^2) 2 pi omega / mu0.
    """
    count, patterns = len(z), currents.shape[1]
    gamma = reflection_coefficients(ka, relative_permeability, order)   # (F, N, M)
    size = count * order
    h = _coupling(z, radius, order).reshape(size, size)
    b = _sources(z, radius, currents, fields, order).reshape(2 * size, patterns)
    g = gamma.reshape(len(omega), size)
    weight = -2 * np.pi * omega[:, None, None] / MU0 * np.arange(1, order + 1) * gamma.imag
    forms = np.empty((len(omega), count, patterns, patterns), dtype=complex)
    terms = np.empty((len(omega), count, patterns, order))
    step = max(1, _BLOCK // (2 * size) ** 2)
    eye = np.eye(size)
    for lo in range(0, len(omega), step):
        sl = slice(lo, lo + step)
        mat = np.empty((len(g[sl]), 2 * size, 2 * size), dtype=complex)
        mat[:, :size, :size] = eye
        mat[:, size:, size:] = eye
        mat[:, :size, size:] = -h[None] * g[sl, None, :]
        mat[:, size:, :size] = -np.conj(h)[None] * g[sl, None, :]
        sol = np.linalg.solve(mat, np.broadcast_to(b, (len(mat),) + b.shape))
        sol = sol.reshape(len(mat), 2, count, order, patterns)
        forms[sl] = np.einsum("fin,fkins,fkint->fist", weight[sl], np.conj(sol), sol)
        terms[sl] = np.einsum("fin,fkins->fisn", weight[sl], np.abs(sol) ** 2)
    return forms, terms


# --- level 2: checked functions ---------------------------------------------------------

def _per_wire(value, count: int, name: str, dimension: str):
    """A positive scalar or (N,) array of a per-wire property, as a float (N,) array."""
    arr = np.asarray(_validate.positive_values(value, name, dimension), dtype=float)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.size != count):
        raise InputError(f"`{name}` must be one value or one per wire ({count}); got shape "
                         f"{arr.shape}.")
    return np.broadcast_to(arr, (count,)).copy()


def _checked_centres(centres) -> np.ndarray:
    """The wire centres as a finite (N, 2) array [m], N >= 1."""
    try:
        c = _validate.finite_array(centres, "centres", "(N, 2)", 2, 2)
    except (TypeError, ValueError) as err:
        if isinstance(err, InputError):
            raise
        raise InputError(f"`centres` must be an (N, 2) array of numbers in m; got "
                         f"{centres!r}.") from err
    if len(c) == 0:
        raise InputError("`centres` must hold at least one wire; got shape (0, 2).")
    return c


def _complex_array(value, name: str, unit: str) -> np.ndarray:
    """``value`` as a complex array, or an InputError naming it."""
    try:
        return np.asarray(value, dtype=complex)
    except (TypeError, ValueError) as err:
        raise InputError(f"`{name}` must be (complex) numbers in {unit}; got {value!r}.") \
            from err


def _checked(centres, radii, conductivity, frequency, currents, relative_permeability,
             field, order):
    """Validate the inputs of the public functions; returns them as kernel arrays."""
    c = _checked_centres(centres)
    count = len(c)
    a = _per_wire(radii, count, "radii", "length")
    sigma = _per_wire(conductivity, count, "conductivity", "conductivity")
    mu = _per_wire(relative_permeability, count, "relative_permeability", "dimensionless")
    freq = _validate.frequencies(frequency)
    z = c[:, 0] + 1j * c[:, 1]
    gap = np.abs(z[:, None] - z[None, :]) - a[:, None] - a[None, :]
    np.fill_diagonal(gap, np.inf)
    i, j = np.unravel_index(np.argmin(gap), gap.shape)
    if gap[i, j] <= 0:
        raise InputError(f"`centres` must keep the wires apart (centre distance above the "
                         f"sum of the radii); wires {min(i, j)} and {max(i, j)} are "
                         f"{abs(z[i] - z[j]):g} m apart with radii {a[i]:g} and {a[j]:g} m.")
    cur = _complex_array(currents, "currents", "A")
    if cur.shape != (count,) or not np.all(np.isfinite(cur)):
        raise InputError(f"`currents` must be {count} finite (complex) currents in A, one "
                         f"per wire; got {np.asarray(currents).tolist()!r}.")
    h0 = np.zeros(2, dtype=complex) if field is None else _complex_array(field, "field", "A/m")
    if h0.shape != (2,) or not np.all(np.isfinite(h0)):
        raise InputError(f"`field` must be a finite (H_x, H_y) pair in A/m; got "
                         f"{np.asarray(field).tolist()!r}.")
    if order is not None:
        order = _validate.count(order, "order")
    return z, a, sigma, mu, freq, cur, h0, order


def parallel_wire_losses(centres, radii, conductivity, frequency, currents,
                         relative_permeability=1.0, field=None, order=None):
    """Time-averaged loss per unit length of each of N parallel round wires [W/m].

    Parameters
    ----------
    centres : array_like, shape (N, 2)
        Centres of the wires' cross-sections [m]; no two wires may touch or overlap.
    radii : float or array_like, shape (N,)
        Wire radii [m], > 0.
    conductivity : float or array_like, shape (N,)
        Conductivities [S/m], > 0.
    frequency : float or array_like, shape (F,)
        Frequencies [Hz], >= 0.
    currents : array_like of complex, shape (N,)
        Total (peak) current of each wire [A], any phases; 0 for a passive neighbour.
    relative_permeability : float or array_like, shape (N,), optional
        mu_r of each wire [1], > 0 (default 1).
    field : (complex, complex), optional
        A uniform transverse field (H_x, H_y) [A/m] (peak) in which the wires sit.
    order : int, optional
        Multipole order; by default the smallest for a relative error of 1e-12
        (:data:`ORDER_TOLERANCE`), at most :data:`MAX_ORDER`.

    Returns
    -------
    ndarray, shape frequency.shape + (N,)
        P'_i = Re(Z'_i) |I_i|^2 / 2 + the proximity loss of the field that falls on wire i
        (module docstring) [W/m].

    Raises
    ------
    InputError
        For wires that touch or overlap, non-positive radii, conductivities or
        permeabilities, negative frequencies, a currents array of the wrong length, a
        field that is not two numbers, or an order below 1.

    Examples
    --------
    An isolated wire: the exact skin effect, Re(Z'_i) |I|^2 / 2.

    >>> p = parallel_wire_losses([[0, 0]], 0.25e-3, 5.8e7, 6.78e6, [1.0])
    >>> round(float(p[0]) * 1e3, 2)  # [mW/m per A^2]
    227.63
    """
    z, a, sigma, mu, freq, cur, h0, order = _checked(
        centres, radii, conductivity, frequency, currents, relative_permeability, field,
        order)
    flat = freq.reshape(-1)
    forms, _ = loss_forms(z, a, sigma, mu, flat, cur[:, None], h0[None, :], order)
    skin = internal_impedance_per_length(a, sigma, mu, flat[:, None]).real
    loss = 0.5 * skin * np.abs(cur) ** 2 + forms[:, :, 0, 0].real
    return loss.reshape(freq.shape + (len(z),))


def parallel_wire_resistance(centres, radii, conductivity, frequency, currents=None,
                             relative_permeability=1.0, order=None):
    """AC resistance per unit length of each of N parallel round wires [ohm/m].

    Parameters
    ----------
    centres, radii, conductivity, frequency, relative_permeability, order
        As for :func:`parallel_wire_losses`.
    currents : array_like of complex, shape (N,), optional
        Total current of each wire [A], none zero; by default the same current in every
        wire (the turns of one coil).

    Returns
    -------
    ndarray, shape frequency.shape + (N,)
        R'_i = 2 P'_i / |I_i|^2 [ohm/m]: the skin effect plus the proximity effect of the
        other wires, exact in two dimensions; Re(Z'_i) for an isolated wire.

    Raises
    ------
    InputError
        As :func:`parallel_wire_losses`, and for a zero current.

    Examples
    --------
    A two-wire line (opposite currents), 0.25 mm copper wires 0.6 mm apart at 6.78 MHz:

    >>> r = parallel_wire_resistance([[0, 0], [0.6e-3, 0]], 0.25e-3, 5.8e7, 6.78e6,
    ...                              currents=[1, -1])
    >>> np.round(r * 1e3, 1)  # [mohm/m], against 455.3 for an isolated wire
    array([741.2, 741.2])
    """
    count = len(_checked_centres(centres))
    cur = np.ones(count) if currents is None else _complex_array(currents, "currents", "A")
    if np.any(cur == 0):
        raise InputError(f"`currents` must all be non-zero for a resistance; got "
                         f"{np.asarray(cur).tolist()!r} A (use parallel_wire_losses for "
                         "passive wires).")
    loss = parallel_wire_losses(centres, radii, conductivity, frequency, cur,
                                relative_permeability, None, order)
    return 2 * loss / np.abs(np.asarray(cur, dtype=complex)) ** 2
