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
  than ``h_f + H_min / 2`` on a filament whose lowest height is ``h_f`` (``H_min`` on the
  lowest one), on straight segments and on the true arcs (circles, rounded corners), so
  no polygon error enters. The remainder kernel is analytic within ``H`` of the path, and
  every pair a filament's point is in has ``H >= h_f + H_min / 2``, the panel's length:
  that bounds the error by about ``4.2^(-2 order)``, ``1e-12`` of the remainder at
  ``order = 10``. (A coil higher than the lowest one gets longer panels, so fewer points:
  the paper's report, with RX coils at 2 cm and a loop at 5 mm, sums 0.4 times the pairs
  it would with panels of ``H_min`` everywhere.)

Accuracy: the image part to rounding, the remainder to about ``1e-12`` of itself, so
``dL`` and ``dR`` (which comes from the remainder alone) are both good to ``1e-12``
relative for the paper's geometry (coils 2-55 cm at 0.5-3 cm over copper, aluminium or
stainless steel), far inside the ``1e-8`` aimed at: against the classical single
integral for a circular loop the tests measure ``dL`` to ``1e-15`` and ``dR`` to
``4e-13``.

Cost: ``P = order x (wire length / panel + number of segments and arcs)`` Gauss points,
``P^2 / 2`` kernel evaluations (a compiled table look-up, about 0.1 us each) and one table
(a few ms) per distinct height sum, plus the closed-form image term. The paper's TX (55 x
4 cm, 2 turns, planar) over copper: 1250 points and 0.08 s at 1 cm, 2370 points and 0.27
s at 5 mm; the cost grows like ``1 / h^2``. A stacked winding's slanted steps have
heights of their own and add about 0.1 s.

Where the code is: this module holds the checked functions and the filaments' Gauss
points; the stack's validation and reflection recursion are in
``wptskin.em._halfspace_layers``, the remainder's quadrature, tables, compiled look-ups
and pair sums in ``wptskin.em._halfspace_kernel``.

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

import math
import warnings

import numpy as np

from wptskin import _validate
from wptskin.constants import MU0
from wptskin.em._halfspace_kernel import Remainder, remainder_sum
from wptskin.em._halfspace_layers import (
    angular_frequency,
    as_list,
    layer_arrays,
    stack_reflection,
)
from wptskin.em.inductance import mutual_inductance
from wptskin.errors import InputError, WptskinWarning
from wptskin.geometry import Filament

__all__ = ["reflection_coefficient", "halfspace_kernel", "halfspace_impedance"]

#: Default Gauss-Legendre points per panel along the filaments.
GAUSS_ORDER = 10

# A segment or arc counts as horizontal when its vertical extent is below this fraction
# of its length.
_FLAT = 1e-9


# --------------------------------------------------------------------------------------
# The layered medium
# --------------------------------------------------------------------------------------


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
    omega = angular_frequency(frequency)
    thickness, sigma, mu = layer_arrays(layers)
    out = stack_reflection(lam_arr, omega, thickness, sigma, mu)
    return complex(out) if out.ndim == 0 else out


# --------------------------------------------------------------------------------------
# The remainder kernel
# --------------------------------------------------------------------------------------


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
    omega = angular_frequency(frequency)
    thickness, sigma, mu = layer_arrays(layers)
    split = complex(stack_reflection(1.0 / big_h, omega, thickness, sigma, mu))
    flat = rho_arr.ravel()
    out = split / np.hypot(flat, big_h) + Remainder(omega, thickness, sigma, mu,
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
    items = [filaments] if isinstance(filaments, Filament) else as_list(filaments)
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
        Longest panel along every filament [m]; by default a filament's own lowest
        height above the surface plus the lowest of all filaments (``H_min`` for the
        lowest filament).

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
    thickness, sigma, mu = layer_arrays(layers)
    order = _validate.count(order, "order", minimum=1)
    own = [float(np.concatenate([f.points[:, 2], _arc_samples(f, 65)[:, 2]]).min()) - surf
           for f in items]
    # Each filament's panels span its own lowest height plus the lowest of all, never more
    # than the height sum H of any pair it is in: the bound of the module notes holds.
    panels = ([h + min(own) for h in own] if panel_length is None
              else [_validate.positive(panel_length, "panel_length")] * len(items))
    n = len(items)
    image = np.empty((n, n))
    mirrored = [f.mirrored(surf) for f in items]
    for i in range(n):
        for j in range(i, n):
            image[i, j] = image[j, i] = mutual_inductance(items[i], mirrored[j])
    pos, dl, owner = [], [], []
    for i, f in enumerate(items):
        p, d = _gauss_points(f, panels[i], order)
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
    omegas = [2.0 * np.pi * float(f_k) for f_k in freq.ravel()]
    splits = [complex(stack_reflection(1.0 / big_h_min, omega, thickness, sigma, mu))
              for omega in omegas]
    rests = remainder_sum(points, [Remainder(omega, thickness, sigma, mu, split, rho_max)
                                   for omega, split in zip(omegas, splits, strict=True)], n)
    for k, (omega, split) in enumerate(zip(omegas, splits, strict=True)):
        out[k] = 1j * omega * (split * image + MU0 / (4.0 * np.pi) * rests[k])
    return out[0] if freq.ndim == 0 else out
