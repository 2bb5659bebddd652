r"""Coils above a layered conducting and magnetic half-space (Dodd and Deeds).

Metal near the coils (a motor, a pipe, the robot's frame) or a ferrite sheet between a
coil and the metal changes the coils' impedance matrix. This module computes that change,
``dZ = dR + j omega dL`` [ohm], for coils above a planar stack of layers below the plane
``z = surface``: each layer has a thickness (the last one is infinitely thick), a
conductivity and a relative permeability; air is above.

Public functions:

- :func:`reflection_coefficient`: the TE (transverse electric) reflection coefficient
  ``R(lambda)`` of the stack;
- :func:`halfspace_kernel`: the reflected kernel ``K(rho, H)`` between two points;
- :func:`halfspace_impedance`: the change ``dZ`` of the impedance matrix of filaments.

Model
-----
Quasi-static magnetic fields (no displacement current; sizes << the 44 m wavelength at
6.78 MHz) and phasors with ``e^{j omega t}``. A horizontal, divergence-free current (a
closed loop parallel to the surface) excites only TE fields; in each layer the vector
potential satisfies ``nabla^2 A = j omega mu0 mu_r sigma A``, so a Fourier-Bessel mode
``J0(lambda rho)`` decays as ``exp(-lambda_i |z|)`` with
``lambda_i = sqrt(lambda^2 + j omega mu0 mu_r,i sigma_i)`` (Re > 0). The field reflected
by the stack changes the mutual impedance of filaments ``a`` and ``b`` by (Dodd and Deeds
[1]_, written for filaments)

.. math::

    \Delta Z_{ab} = \frac{j\omega\mu_0}{4\pi}\oint_a\oint_b
        d\mathbf l_a\cdot d\mathbf l_b\,K(\rho, h_a + h_b),
    \qquad
    K(\rho, H) = \int_0^\infty R(\lambda)\,J_0(\lambda\rho)\,e^{-\lambda H}
        \,d\lambda,

with ``rho`` the horizontal distance of the two points and ``h`` their heights above the
surface. The free-space part is Neumann's formula with ``K -> 1/r``, since
``int_0^inf J0(lambda rho) exp(-lambda |z|) d lambda = 1/sqrt(rho^2 + z^2)``.

Sign convention, verified in ``tests/em/test_halfspace.py``: ``R`` is the ratio of the
reflected to the incident vector potential (``A`` continuous and ``(1/mu) dA/dz``
continuous at every interface), so for one half-space ``R = (mu_r lambda - lambda_1) /
(mu_r lambda + lambda_1)``. A perfect conductor gives ``R = -1``: the tangential ``E``
vanishes on the surface and ``dL_ab = -M(a, b')``, where ``b'`` is ``b`` mirrored in
the surface and ``M`` is Neumann's mutual inductance: the image of a horizontal current
runs the other way, and the coil's inductance drops. A non-conducting half-space of
permeability ``mu_r`` gives the constant ``R = (mu_r - 1)/(mu_r + 1)`` and
``dL_ab = +R M(a, b')``: an image with the same current, raising ``L``. Reciprocity
(``dZ_ab = dZ_ba``) and passivity (``dR_aa >= 0``) follow.

Vertical current, open paths. ``K`` is exact for horizontal currents whose divergence
vanishes (closed loops parallel to the surface). For an open path (the windings of
:mod:`wptskin.geometry`, whose leads close elsewhere) ``dZ`` is the change of the partial
mutual impedance, exact in the image limits and otherwise defined, as any partial
inductance is, only up to how the circuit closes: the part of ``K`` that is constant over
the coil cancels for closed circuits but adds ``j omega mu0/(4 pi) K_0 |g|^2`` for an open
path whose ends are ``g`` apart. For metals it is negligible; in a weak conductor
(skin depth ``delta`` >> coil) ``K_0 = -(2/3)(1 + j)/delta`` dominates the small ``dL``
and changes ``dR`` by several per cent (a 55 x 4 cm turn with a 6 mm lead gap 1 cm over
wood: open 32 uohm, closed 28 uohm). Segments that are not parallel to the surface (the
step between stacked turns) carry a vertical current, which also couples through the TM
(transverse magnetic) field this model leaves out: :func:`halfspace_impedance` warns and
keeps, for them, the full image term ``R_s M(a, b')``, which is exact for a perfect
conductor and a non-conducting magnetic half-space (whose images are known for every
current direction: ``-b'`` and ``+R b'``), plus the horizontal components in the rest.

Numerics
--------
``K`` splits into an image part and a smooth remainder,

.. math::

    K(\rho, H) = \frac{R_s}{\sqrt{\rho^2 + H^2}}
        + \int_0^\infty (R(\lambda) - R_s)\,J_0(\lambda\rho)\,e^{-\lambda H}
        \,d\lambda,

exactly for any constant ``R_s``. The split constant is the value of ``R`` at the
spatial frequency of the geometry, ``R_s = R(1 / H_min)`` with ``H_min`` twice the lowest
height (for one ``K(rho, H)`` call, ``R(1/H)``). The large-``lambda`` limit ``R_inf =
(mu_r - 1)/(mu_r + 1)`` of the top layer would not do: it is 0 for copper and leaves the
whole image term in the quadrature, while near ``lambda = 1/H`` copper has ``R = -1 +
(1 - j) lambda delta + ...``, so that with ``R_s = R(1/H)`` the remainder is of relative
size ``delta / H`` (``1e-3`` here). The image part of ``dZ`` is ``j omega R_s M(a, b')``
from the closed-form Neumann engine (:func:`wptskin.em.mutual_inductance`) on the
mirrored filaments, over the true arcs. The remainder is

- in ``lambda``: composite Gauss-Legendre (16 nodes a panel) on panels that double from
  ``1e-12 / H`` (the stack's scales, skin depths of 25 um to km and layer thicknesses,
  are resolved on this logarithmic grid) and are at most ``2 / H`` and three periods of
  ``J0`` long, up to ``38 / H`` (``e^-38 = 3e-17``); against adaptive quadrature the
  error is below ``1e-13`` of the remainder;
- in ``rho``: for each height sum ``H``, a table on ``x = asinh(rho / H)`` of piecewise
  Chebyshev interpolants (16 nodes on panels 0.5 wide), checked on building at the middle
  of every panel and refined until the interpolation error is below ``1e-12`` of the
  largest value; typical errors are ``1e-14``. Small groups of point pairs (a slanted
  step has its own heights) are evaluated directly;
- along the filaments: Gauss-Legendre points (``order``, 10 by default) on panels no longer
  than ``H_min``, on straight segments and on the true arcs (circles, rounded corners),
  so no polygon error enters. The remainder kernel is analytic within ``H`` of the path,
  which bounds the error by about ``4.2^(-2 order)``: ``1e-12`` of the remainder at
  ``order = 10``.

Accuracy: the image part to rounding, the remainder to about ``1e-12`` of itself, so
``dL`` and ``dR`` (which comes from the remainder alone) are both good to ``1e-12``
relative for the paper's geometry (coils 2-55 cm at 0.5-3 cm over copper, aluminium or
stainless steel), far inside the ``1e-8`` aimed at: against the classical single
integral for a circular loop the tests measure ``dL`` to ``1e-15`` and ``dR`` to
``4e-13``.

Cost: ``P = order x (wire length / H_min + number of segments and arcs)`` Gauss points,
``P^2 / 2`` kernel evaluations (a compiled table look-up, about 0.1 us each) and one table
(a few ms) per distinct height sum, plus the closed-form image term. The paper's TX (55 x
4 cm, 2 turns, planar) over copper: 1250 points and 0.08 s at 1 cm, 2370 points and 0.27
s at 5 mm; the cost grows like ``1 / h^2``. A stacked winding's slanted steps have
heights of their own and add about 0.1 s.

Non-metal objects
-----------------
Wood (about 1e-4 S/m) and tap water (0.005-0.05 S/m), with ``mu_r = 1``, change the
coils little at 6.78 MHz, because the skin depth ``delta = 1 / sqrt(pi f mu0 sigma)`` (19 m
for wood, 2.7-0.86 m for tap water) is far larger than the coils: the induced eddy
currents are weak. For ``delta >> size``, ``R = -j omega mu0 sigma / (4 lambda^2)``: the
loss is the volume integral of ``sigma |E|^2`` with the coil's free-space ``E = -j omega
A``, ``dR ~ sigma omega^2 (area)^2 / h``, and ``dL`` changes only at order
``sigma^(3/2)`` for closed coils (the ``dL`` of the open windings below is set by their
lead gap, see above). Computed for the paper's coils 1 cm above a half-space
(TX 55 x 4 cm, 2 turns, 1.31 ohm, 2.77 uH; RX 4 cm, 4 turns, 0.44 ohm, 1.60 uH):

============  ==========  ===========  ==========  ===========
medium        TX dR       TX dL/L      RX dR       RX dL/L
============  ==========  ===========  ==========  ===========
wood 1e-4     0.10 mohm   -6e-8        7.7 uohm    -1e-8
tap 0.005     4.6 mohm    -1.8e-6      0.35 mohm   -1.2e-7
tap 0.05      42 mohm     -3.8e-5      3.4 mohm    -1.8e-6
sea water 5   1.75 ohm    -0.80 %      0.25 ohm    -0.095 %
============  ==========  ===========  ==========  ===========

So wood and soft tap water cost under 0.4 % of R and nothing measurable of L: negligible.
It stops being true as ``sigma omega^2 size^3`` grows: hard tap water or river water of
0.05 S/m adds 3 % to the TX resistance (0.8 % to the RX's), and sea water (``delta`` =
8.6 cm, the coils' size) more than doubles it, just as metal would.

Two effects are left out of this quasi-static magnetic model. The displacement current
in the medium: for water ``omega eps0 eps_r`` = 0.03 S/m exceeds tap water's
conductivity, but it changes ``lambda_1^2`` by ``omega^2 mu0 eps``, about 1e-4 of the
``lambda^2 ~ 1e4 m^-2`` that matter here. And, more important, the electric (capacitive)
coupling of the coil's voltage to a dielectric, lossy medium (water's ``eps_r`` is 80;
the resonant TX carries hundreds of volts): it detunes the coil through its stray
capacitance and adds a dielectric loss, which needs an electric model of the coil (its
self-capacitance, as in :mod:`wptskin.link`), not this magnetic one.

The generalised reflection coefficient is computed by the stable recursion of Chew
[2]_; the image part is Neumann's formula [3]_ and, over a perfect conductor, Maxwell's
loop and its image [4]_.

References
----------
.. [1] C. V. Dodd, W. E. Deeds, "Analytical solutions to eddy-current probe-coil
   problems", J. Appl. Phys. 39 (1968) 2829-2838.
.. [2] W. C. Chew, *Waves and Fields in Inhomogeneous Media*, IEEE Press, 1995, ch. 2
   (generalised reflection coefficients of a layered medium, the stable recursion).
.. [3] F. W. Grover, *Inductance Calculations*, Van Nostrand, 1946 (Neumann's formula,
   the image part).
.. [4] J. C. Maxwell, *A Treatise on Electricity and Magnetism* (1873), art. 701
   (coaxial loops; a loop over a perfect conductor and its image).
"""

from __future__ import annotations

import dataclasses
import logging
import math
import os
import warnings
from numbers import Number

import numba
import numpy as np
from scipy import special

from wptskin import _validate
from wptskin.constants import MU0
from wptskin.em.inductance import mutual_inductance
from wptskin.errors import InputError, WptskinWarning
from wptskin.geometry import Filament

__all__ = ["reflection_coefficient", "halfspace_kernel", "halfspace_impedance"]

_log = logging.getLogger(__name__)

#: Default Gauss-Legendre points per panel along the filaments.
GAUSS_ORDER = 10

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
# Fewer point pairs than this at one height are evaluated without a table.
_DIRECT_BELOW = 600
# Elements of the largest temporary matrix (pairs times lambda nodes, or pairs).
_CHUNK = 1 << 21
# A segment or arc counts as horizontal when its vertical extent is below this fraction
# of its length.
_FLAT = 1e-9


# --------------------------------------------------------------------------------------
# The layered medium
# --------------------------------------------------------------------------------------


def _as_list(value):
    """``value`` as a list if it is a non-string iterable, else None."""
    if isinstance(value, (str, bytes)):
        return None
    try:
        return list(value)
    except TypeError:
        return None


def _check_layers(layers):
    """Validate ``layers`` and return thickness (L,), conductivity (L,), mu_r (L,) complex."""
    items = _as_list(layers)
    if not items:
        raise InputError("`layers` must be a non-empty sequence of (thickness [m], "
                         "conductivity [S/m], relative_permeability) tuples; got "
                         f"{layers!r}.")
    thickness, sigma, mu = [], [], []
    for i, layer in enumerate(items):
        name = f"layers[{i}]"
        entry = _as_list(layer)
        if entry is None or len(entry) != 3:
            raise InputError(f"`{name}` must be a (thickness [m], conductivity [S/m], "
                             f"relative_permeability) tuple; got {layer!r}.")
        t, s, m = entry
        infinite = isinstance(t, Number) and not isinstance(t, bool) and t == math.inf
        if i == len(items) - 1:
            if not infinite:
                raise InputError(f"`{name}` thickness must be inf (the last layer is a "
                                 f"half-space; add (inf, 0, 1) for air below a plate); "
                                 f"got {t!r}.")
            thickness.append(math.inf)
        elif infinite:
            raise InputError(f"`{name}` thickness must be a positive, finite length (only "
                             f"the last layer is infinitely thick); got {t!r}.")
        else:
            thickness.append(_validate.positive(t, f"{name} thickness"))
        sigma.append(_validate.non_negative(s, f"{name} conductivity", "conductivity"))
        if isinstance(m, bool) or not isinstance(m, Number):
            raise InputError(f"`{name}` relative_permeability must be a number; got {m!r}.")
        mc = complex(m)
        if not (np.isfinite(mc) and mc.real > 0 and mc.imag <= 0):
            raise InputError(f"`{name}` relative_permeability must be finite with a positive "
                             f"real part and an imaginary part <= 0 (magnetic loss, "
                             f"e^(j omega t)); got {m!r}.")
        mu.append(mc)
    return np.array(thickness), np.array(sigma), np.array(mu, dtype=complex)


def _omega(frequency) -> float:
    freq = _validate.frequencies(frequency, positive=True)
    if freq.ndim != 0:
        raise InputError(f"`frequency` must be a single positive frequency; got shape "
                         f"{freq.shape}.")
    return 2.0 * np.pi * float(freq)


def _reflection(lam, omega, thickness, sigma, mu):
    """TE reflection coefficient of the stack at spatial frequencies ``lam`` [1/m] (kernel).

    The generalised reflection coefficient from the bottom up (Chew [2]):
    ``G_{i-1} = (r_{i-1,i} + G_i e_i) / (1 + r_{i-1,i} G_i e_i)``, ``e_i =
    exp(-2 lambda_i d_i)`` (|e_i| <= 1, so nothing overflows), with the interface
    coefficients ``r_ij = (mu_j lambda_i - mu_i lambda_j) / (mu_j lambda_i + mu_i
    lambda_j)`` written with the numerator ``mu_j^2 lambda_i^2 - mu_i^2 lambda_j^2``
    expanded, which is free of cancellation at large ``lambda``. Layer 0 is the air.
    """
    lam = np.asarray(lam, dtype=float)
    lam2 = lam * lam
    mus = np.concatenate([[1.0 + 0.0j], mu])
    sig = np.concatenate([[0.0], sigma])
    source = 1j * omega * MU0 * mus * sig  # lambda_i^2 - lambda^2
    lams = [lam + 0j if source[i] == 0 else np.sqrt(lam2 + source[i])
            for i in range(len(mus))]

    def interface(i, j):
        num = ((mus[j] ** 2 - mus[i] ** 2) * lam2
               + 1j * omega * MU0 * mus[i] * mus[j] * (mus[j] * sig[i] - mus[i] * sig[j]))
        return num / (mus[j] * lams[i] + mus[i] * lams[j]) ** 2

    n = len(mu)
    gamma = interface(n - 1, n)
    for i in range(n - 1, 0, -1):
        e = np.exp(-2.0 * lams[i] * thickness[i - 1]) * gamma
        r = interface(i - 1, i)
        gamma = (r + e) / (1.0 + r * e)
    return gamma


def reflection_coefficient(lam, frequency, layers):
    r"""TE reflection coefficient R(lambda) of a layered half-space [1].

    Parameters
    ----------
    lam : float or array_like
        Spatial frequencies lambda [1/m], > 0: the radial wavenumbers of the Fourier-Bessel
        modes ``J0(lambda rho)``.
    frequency : float or str or pint.Quantity
        Frequency [Hz], > 0.
    layers : sequence of tuple
        ``(thickness [m], conductivity [S/m], relative_permeability [1])`` from the surface
        down; the last thickness must be ``inf``. ``relative_permeability`` may be complex,
        ``mu' - j mu''`` with ``mu'' >= 0`` (magnetic loss, ``e^{j omega t}``).

    Returns
    -------
    complex or ndarray of complex
        R, shaped like ``lam``: the reflected over the incident vector potential of a mode
        at the surface. ``|R| <= 1`` for passive layers.

    Raises
    ------
    InputError
        For non-positive or non-finite ``lam``, a non-positive frequency, or bad layers.

    Notes
    -----
    For one half-space (Dodd and Deeds [1])

    .. math::

        R = \frac{\mu_r\lambda - \lambda_1}{\mu_r\lambda + \lambda_1},
        \qquad \lambda_1 = \sqrt{\lambda^2 + j\omega\mu_0\mu_r\sigma};

    for a stack, the generalised reflection coefficient from the bottom up (Chew [2],
    the transmission-line analogy with admittances ``lambda_i / mu_i``),

    .. math::

        \tilde R_{i-1} = \frac{r_{i-1,i} + \tilde R_i e^{-2\lambda_i d_i}}
            {1 + r_{i-1,i}\tilde R_i e^{-2\lambda_i d_i}},
        \qquad r_{ij} = \frac{\mu_j\lambda_i - \mu_i\lambda_j}
            {\mu_j\lambda_i + \mu_i\lambda_j},

    which only ever multiplies by ``|exp(-2 lambda_i d_i)| <= 1``: stable for thick layers
    and large ``lambda``. Limits: ``R -> -1`` for a perfect conductor, ``R -> (mu_r - 1) /
    (mu_r + 1)`` of the top layer as ``lambda -> inf``, ``R -> -1`` as ``lambda -> 0``
    when any layer conducts.

    Examples
    --------
    >>> r = reflection_coefficient([1.0, 100.0], 6.78e6, [(math.inf, 5.8e7, 1.0)])
    >>> print([f"{x:.5f}" for x in r])  # copper: an almost perfect mirror, lambda << 1/delta
    ['-0.99997-0.00003j', '-0.99746-0.00253j']
    >>> complex(reflection_coefficient(50.0, "6.78 MHz", [(math.inf, 0.0, 3.0)]))
    (0.5+0j)
    """
    lam_arr = np.asarray(lam, dtype=float)
    if not np.all(np.isfinite(lam_arr)) or np.any(lam_arr <= 0):
        raise InputError(f"`lam` must contain positive, finite spatial frequencies [1/m]; "
                         f"got {lam_arr.tolist()}.")
    omega = _omega(frequency)
    thickness, sigma, mu = _check_layers(layers)
    out = _reflection(lam_arr, omega, thickness, sigma, mu)
    return complex(out) if out.ndim == 0 else out


# --------------------------------------------------------------------------------------
# The remainder kernel
# --------------------------------------------------------------------------------------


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
def _table_value(rho, height, width, coef):
    """The table's interpolant at one rho [m] (Clenshaw's recurrence on its panel)."""
    x = math.asinh(rho / height) / width
    k = min(int(x), coef.shape[0] - 1)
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
        out[i] = _table_value(rho[i], height, width, coef)
    return out


@_jit
def _table_pairs(pa, da, oa, pb, db, ob, same, height, width, coef, out):
    """Add sum (dl_i . dl_j)_horizontal K_rem(rho_ij) over pairs to out[owner_i, owner_j].

    ``pa``, ``da`` (m, 2): positions and weighted tangents; ``oa`` (m,) owners; likewise
    for b. With ``same`` (a and b are the same points) each pair is visited once.
    """
    for i in range(pa.shape[0]):
        start = i if same else 0
        for j in range(start, pb.shape[0]):
            rho = math.hypot(pa[i, 0] - pb[j, 0], pa[i, 1] - pb[j, 1])
            val = (da[i, 0] * db[j, 0] + da[i, 1] * db[j, 1]) \
                * _table_value(rho, height, width, coef)
            out[oa[i], ob[j]] += val
            if same and j != i:
                out[ob[j], oa[i]] += val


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


class _Remainder:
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
        g = (_reflection(lam, *self.args) - self.split) * (w * np.exp(-lam * height))
        out = np.empty(rho.size, dtype=complex)
        step = max(1, _CHUNK // lam.size)
        for s in range(0, rho.size, step):
            out[s:s + step] = special.j0(np.outer(rho[s:s + step], lam)) @ g
        return out

    def _build(self, height: float, rho_max: float) -> _Table:
        x_max = np.arcsinh(rho_max / height) * (1.0 + 1e-12) + 1e-12
        panels = max(1, math.ceil(x_max / _TABLE_WIDTH))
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
        return table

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


def halfspace_kernel(rho, height, frequency, layers):
    r"""The reflected kernel K(rho, H) between two points above a layered half-space [1/m].

    Parameters
    ----------
    rho : float or array_like
        Horizontal distances between the two points [m], >= 0.
    height : float or str or pint.Quantity
        The sum ``H = h_a + h_b`` of the two points' heights above the surface [m], > 0.
    frequency : float or str or pint.Quantity
        Frequency [Hz], > 0.
    layers : sequence of tuple
        The stack, as for :func:`reflection_coefficient`.

    Returns
    -------
    complex or ndarray of complex
        K [1/m], shaped like ``rho``; ``mu0 / (4 pi)`` times the double line integral of
        ``dl_a . dl_b K`` is the change of the mutual inductance (see the module notes).

    Notes
    -----
    .. math::

        K(\rho, H) = \int_0^\infty R(\lambda) J_0(\lambda\rho) e^{-\lambda H}
            d\lambda = \frac{R_s}{\sqrt{\rho^2 + H^2}}
            + \int_0^\infty (R - R_s) J_0(\lambda\rho) e^{-\lambda H} d\lambda,

    with ``R_s = R(1/H)``; the remainder by composite Gauss-Legendre quadrature in
    ``lambda`` (and, for many ``rho``, a Chebyshev table in ``asinh(rho / H)``), relative
    accuracy about ``1e-13`` of ``K``. A constant ``R`` (a non-conducting half-space) gives
    ``R / sqrt(rho^2 + H^2)`` (Dodd and Deeds [1]).

    Examples
    --------
    >>> k = halfspace_kernel([0.0, 0.03], 0.02, 6.78e6, [(math.inf, 0.0, 3.0)])
    >>> print(np.round(k.real * 0.02, 12))  # R = 1/2 times 1/sqrt(rho^2 + H^2)
    [0.5       0.2773501]
    """
    rho_arr = np.asarray(rho, dtype=float)
    if not np.all(np.isfinite(rho_arr)) or np.any(rho_arr < 0):
        raise InputError(f"`rho` must contain non-negative, finite distances [m]; got "
                         f"{rho_arr.tolist()}.")
    big_h = _validate.positive(height, "height")
    omega = _omega(frequency)
    thickness, sigma, mu = _check_layers(layers)
    split = complex(_reflection(1.0 / big_h, omega, thickness, sigma, mu))
    flat = rho_arr.ravel()
    out = split / np.hypot(flat, big_h) + _Remainder(omega, thickness, sigma, mu,
                                                    split)(flat, big_h)
    out = out.reshape(rho_arr.shape)
    return complex(out) if out.ndim == 0 else out


# --------------------------------------------------------------------------------------
# Filaments
# --------------------------------------------------------------------------------------


def _arc_samples(f: Filament, n: int) -> np.ndarray:
    """Points on the filament's true arcs, shape (k n, 3) [m]."""
    phi = np.linspace(0.0, 1.0, n)
    pts = [a.center + a.radius * (np.outer(np.cos(a.sweep * phi), a.e1)
                                  + np.outer(np.sin(a.sweep * phi), a.e2)) for a in f.arcs]
    return np.concatenate(pts) if pts else np.zeros((0, 3))


def _gauss_points(f: Filament, panel: float, order: int):
    """Gauss-Legendre points (P, 3) [m] and weighted tangents dl (P, 3) [m] of a filament.

    Straight segments and the true arcs are cut into panels no longer than ``panel``
    with ``order`` points each.
    """
    x, w = np.polynomial.legendre.leggauss(order)
    pos, dl = [], []
    seg = f.line_segments
    if len(seg):
        vec = seg[:, 1] - seg[:, 0]
        n = np.maximum(1, np.ceil(np.linalg.norm(vec, axis=1) / panel)).astype(int)
        rep = np.repeat(np.arange(len(seg)), n)
        k = np.concatenate([np.arange(m) for m in n])
        # Panel k of segment s covers u in [k, k + 1] / n_s; nodes at (k + (x + 1)/2) / n_s.
        u = (k[:, None] + 0.5 * (x + 1.0)) / n[rep][:, None]
        pos.append((seg[rep, 0][:, None, :] + u[..., None] * vec[rep][:, None, :])
                   .reshape(-1, 3))
        dl.append(((0.5 * w / n[rep][:, None])[..., None] * vec[rep][:, None, :])
                  .reshape(-1, 3))
    for a in f.arcs:
        m = max(1, math.ceil(a.length / panel))
        step = a.sweep / m
        phi = (step * (np.arange(m)[:, None] + 0.5 * (x + 1.0))).ravel()
        c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
        pos.append(a.center + a.radius * (c * a.e1 + s * a.e2))
        dl.append((a.radius * 0.5 * step * np.tile(w, m))[:, None] * (-s * a.e1 + c * a.e2))
    return np.concatenate(pos), np.concatenate(dl)


def _vertical_extent(f: Filament) -> tuple[int, float]:
    """Number of segments and arcs not parallel to the surface, and their largest dz [m]."""
    seg = f.line_segments
    dz = np.abs(seg[:, 1, 2] - seg[:, 0, 2]) if len(seg) else np.zeros(0)
    length = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1) if len(seg) else np.zeros(0)
    tilted = dz > _FLAT * length
    count, largest = int(tilted.sum()), float(dz.max(initial=0.0))
    for a in f.arcs:
        amplitude = a.radius * math.hypot(a.e1[2], a.e2[2])
        if amplitude > _FLAT * a.radius:
            count += 1
            largest = max(largest, 2.0 * amplitude)
    return count, largest


def _check_filaments(filaments, surface: float):
    items = [filaments] if isinstance(filaments, Filament) else _as_list(filaments)
    if not items:
        raise InputError(f"`filaments` must be a non-empty sequence of Filament; got "
                         f"{filaments!r}.")
    for i, f in enumerate(items):
        if not isinstance(f, Filament):
            raise InputError(f"`filaments[{i}]` must be a Filament; got {type(f).__name__}.")
        lowest = float(np.concatenate([f.points[:, 2], _arc_samples(f, 65)[:, 2]]).min())
        if lowest <= surface:
            raise InputError(f"`filaments` must lie above the surface (z > {surface:g} m); "
                             f"got filament {i} ({f.name!r}) reaching down to "
                             f"z = {lowest:g} m.")
        if lowest - surface < f.wire_radius:
            warnings.warn(f"filament {f.name!r} comes {lowest - surface:.3g} m close to the "
                          f"surface, within its wire radius {f.wire_radius:.3g} m: the wire "
                          "would cut into the layer and the thin-wire model loses accuracy.",
                          WptskinWarning, stacklevel=3)
        count, dz = _vertical_extent(f)
        if count:
            warnings.warn(f"filament {f.name!r}: {count} of its segments and arcs are not "
                          f"parallel to the surface (vertical extent up to {dz:.3g} m); "
                          "their vertical current is kept only in the image term "
                          "(exact for a perfect conductor or a non-conducting magnetic "
                          "half-space), its TM coupling to a conducting layer is left out.",
                          WptskinWarning, stacklevel=3)
    return items


def _remainder_sum(points, kernel: _Remainder, n: int) -> np.ndarray:
    """sum_i sum_j (dl_i . dl_j)_horizontal K_rem(rho_ij, h_i + h_j) per filament pair [m]."""
    pos, dl, owner, height = points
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
            block = np.zeros((n, n), dtype=complex)
            if len(iu) * len(iv) >= _DIRECT_BELOW:
                table = kernel.table(big_h)  # built here, in order: tables are Python
                tabled.append((flat_pos[iu], flat_dl[iu], owner[iu], flat_pos[iv],
                               flat_dl[iv], owner[iv], u == v, big_h, table.width,
                               table.coef, block))
            else:
                rho = np.hypot(pos[iu, 0][:, None] - pos[iv, 0],
                               pos[iu, 1][:, None] - pos[iv, 1])
                dot = dl[iu, 0][:, None] * dl[iv, 0] + dl[iu, 1][:, None] * dl[iv, 1]
                k = kernel.direct(rho.ravel(), big_h).reshape(rho.shape)
                block = onehot[iu].T @ ((dot * k) @ onehot[iv])
            blocks.append((block, u == v))
    _pair_sums(tabled)
    out = np.zeros((n, n), dtype=complex)
    for block, same in blocks:  # in the same order, whichever thread filled them
        out += block if same else block + block.T
    return 0.5 * (out + out.T)


def _pair_sums(calls) -> None:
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


def halfspace_impedance(filaments, frequency, layers, surface=0.0, *, order=GAUSS_ORDER,
                        panel_length=None) -> np.ndarray:
    r"""Change of the coils' impedance matrix caused by a layered half-space below them.

    Parameters
    ----------
    filaments : sequence of Filament
        The coils, n of them, all above the surface. Meant for filaments parallel to the
        surface (planar coils, stacked horizontal turns); segments with vertical extent
        warn (see the module notes).
    frequency : float or array_like or str or pint.Quantity
        Frequency [Hz], > 0, or a 1-D array of F frequencies.
    layers : sequence of tuple
        ``(thickness [m], conductivity [S/m], relative_permeability [1])`` from the surface
        down, the last thickness ``inf``; ``relative_permeability`` may be complex,
        ``mu' - j mu''`` (magnetic loss). E.g. ``[(inf, 5.8e7, 1)]`` for copper,
        ``[(1e-3, 0.01, 150), (inf, 5.8e7, 1)]`` for a ferrite sheet on copper,
        ``[(2e-3, 3.77e7, 1), (inf, 0, 1)]`` for a 2 mm aluminium plate in air.
    surface : float or str or pint.Quantity, optional
        The plane of the surface, z = ``surface`` [m].
    order : int, optional
        Gauss-Legendre points per panel along the filaments (default 10).
    panel_length : float or str or pint.Quantity, optional
        Longest panel along the filaments [m]; by default twice the lowest height above
        the surface, ``H_min``.

    Returns
    -------
    ndarray of complex, shape (n, n) or (F, n, n)
        ``dZ`` [ohm], symmetric: ``Re`` is the added resistance dR (eddy and magnetic
        loss), ``Im / omega`` the change of inductance dL. Add it to the free-space
        impedance matrix ``R + j omega L``.

    Raises
    ------
    InputError
        For bad layers or frequencies, filaments that are not above the surface, or a bad
        ``order`` or ``panel_length``.

    Warns
    -----
    WptskinWarning
        If a filament has segments that are not parallel to the surface, or comes within
        its wire radius of the surface.

    Notes
    -----
    .. math::

        \Delta Z_{ab} = j\omega R_s M(a, b')
            + \frac{j\omega\mu_0}{4\pi}\sum_{i \in a}\sum_{j \in b}
            (d\mathbf l_i\cdot d\mathbf l_j)\,
            \int_0^\infty (R(\lambda) - R_s) J_0(\lambda\rho_{ij})
            e^{-\lambda(h_i + h_j)} d\lambda,

    ``b'`` the mirror image of ``b`` in the surface, ``M`` Neumann's mutual inductance in
    closed form (:func:`wptskin.em.mutual_inductance`, over the true arcs), ``R_s =
    R(1/H_min)``, and the sum over Gauss-Legendre points on the straight segments and the
    true arcs (no polygon error). The split and the accuracy (about ``1e-10`` relative)
    are described in the module notes. A perfect conductor gives ``dL = -M(a, b')``, a
    non-conducting magnetic half-space ``dL = R M(a, b')`` (Dodd and Deeds [1]; Maxwell
    [4] for the image).

    Examples
    --------
    >>> from wptskin.geometry import circular_loop
    >>> loop = circular_loop("2 cm", "0.5 mm", center=(0, 0, 0.01))
    >>> dz = halfspace_impedance([loop], 6.78e6, [(math.inf, 5.8e7, 1.0)])
    >>> omega = 2 * np.pi * 6.78e6
    >>> print(f"dL = {dz[0, 0].imag / omega * 1e9:.3f} nH, dR = {dz[0, 0].real * 1e3:.3f} mohm")
    dL = -9.863 nH, dR = 0.775 mohm
    """
    surf = float(_validate.finite_array(surface, "surface", "()", 0))
    items = _check_filaments(filaments, surf)
    freq = _validate.frequencies(frequency, positive=True)
    if freq.ndim > 1 or freq.size == 0:
        raise InputError(f"`frequency` must be a positive frequency or a 1-D array of them; "
                         f"got shape {freq.shape}.")
    thickness, sigma, mu = _check_layers(layers)
    order = _validate.count(order, "order", minimum=1)
    lowest = min(float(np.concatenate([f.points[:, 2], _arc_samples(f, 65)[:, 2]]).min())
                 for f in items) - surf
    panel = 2.0 * lowest if panel_length is None else _validate.positive(panel_length,
                                                                         "panel_length")
    n = len(items)
    image = np.empty((n, n))
    mirrored = [f.mirrored(surf) for f in items]
    for i in range(n):
        for j in range(i, n):
            image[i, j] = image[j, i] = mutual_inductance(items[i], mirrored[j])
    pos, dl, owner = [], [], []
    for i, f in enumerate(items):
        p, d = _gauss_points(f, panel, order)
        pos.append(p)
        dl.append(d)
        owner.append(np.full(len(p), i))
    pos = np.concatenate(pos)
    height = pos[:, 2] - surf
    if height.min() <= 0:  # a tilted arc dipping below its samples
        raise InputError(f"`filaments` must lie above the surface (z > {surf:g} m); got a "
                         f"point at z = {pos[:, 2].min():g} m.")
    points = (pos, np.concatenate(dl), np.concatenate(owner), height)
    big_h_min = 2.0 * float(height.min())
    rho_max = float(np.hypot(*np.ptp(pos[:, :2], axis=0)))
    out = np.empty((freq.size, n, n), dtype=complex)
    for k, f_k in enumerate(freq.ravel()):
        omega = 2.0 * np.pi * float(f_k)
        split = complex(_reflection(1.0 / big_h_min, omega, thickness, sigma, mu))
        kernel = _Remainder(omega, thickness, sigma, mu, split, rho_max)
        rest = _remainder_sum(points, kernel, n)
        out[k] = 1j * omega * (split * image + MU0 / (4.0 * np.pi) * rest)
    return out[0] if freq.ndim == 0 else out
