"""Exact skin effect of an isolated, straight round wire.

The internal impedance per unit length of a round wire of radius ``a`` and conductivity
``sigma`` carrying a total current ``I`` (phasors with e^{j omega t}) is

    Z_i = R' + j omega L'_int = k J0(k a) / (2 pi a sigma J1(k a)),   k = (1 - j) / delta,

with the skin depth delta = 1 / sqrt(pi f mu0 mu_r sigma). Everything here depends on
the wire only through the ratio x = a / delta, so the kernels are written in terms of
``x`` and the per-length functions scale them by the DC values R'_dc = 1 / (sigma pi a^2)
and L'_dc = mu0 mu_r / (8 pi).

Examples
--------
>>> delta = skin_depth(5.8e7, 1.0, 6.78e6)  # copper at 6.78 MHz
>>> round(float(delta) * 1e6, 2)  # [um]
25.38
>>> z = internal_impedance_per_length(0.25e-3, 5.8e7, 1.0, 6.78e6)
>>> round(float(z.real) * 1e3, 2), round(float(z.imag) * 1e3, 2)  # [mohm/m]
(455.26, 431.55)
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy.special import jve

from wptskin.constants import MU0

__all__ = [
    "skin_depth",
    "internal_impedance_ratio",
    "internal_inductance_ratio",
    "internal_impedance_per_length",
    "internal_inductance_per_length",
    "radius_over_skin_depth",
]

#: Below this a / delta the power series is used, above it the Bessel functions. At the
#: switch the truncated series is good to about 1e-20, and the Bessel ratio loses less
#: than 1e-15 to the cancellation in its imaginary part (which grows as (delta / a)^2).
_SERIES_LIMIT = 1.0

#: Number of terms of the series in (k a)^2; the n-th is about (2 x^2 / j1,1^2)^n with
#: j1,1 = 3.8317 the first zero of J1, so 24 terms leave about 1e-21 at the switch.
_SERIES_TERMS = 24


def skin_depth(conductivity, relative_permeability, frequency):
    """Skin depth of a good conductor [m].

    Parameters
    ----------
    conductivity : float or ndarray
        Electrical conductivity sigma [S/m].
    relative_permeability : float or ndarray
        Relative permeability mu_r of the conductor [1].
    frequency : float or ndarray
        Frequency f [Hz]; 0 gives an infinite skin depth.

    Returns
    -------
    float or ndarray
        delta = 1 / sqrt(pi f mu0 mu_r sigma) [m], broadcast over the inputs.

    References
    ----------
    S. Ramo, J. R. Whinnery, T. Van Duzer, *Fields and Waves in Communication
    Electronics*, 3rd ed., Wiley, 1994, ch. 5 (internal impedance of round wires).

    Examples
    --------
    >>> round(float(skin_depth(3.46e6, 1.0, 6.78e6)) * 1e6, 1)  # galinstan [um]
    103.9
    """
    with np.errstate(divide="ignore"):
        return 1.0 / np.sqrt(np.pi * frequency * MU0 * relative_permeability * conductivity)


def _series_coefficients(terms: int) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients of Re(Z_i / R_dc) and 4 Im(Z_i / R_dc) / x^2 as polynomials in x^4.

    F(w) = (k a) J0(k a) / (2 J1(k a)) with w = (k a)^2 satisfies w F' = F - F^2 - w / 4,
    so F = sum c_n w^n with c_0 = 1 and c_n = -(delta_n1 / 4 + sum_{i=1}^{n-1} c_i c_{n-i})
    / (n + 1). With w = -2 j x^2 the even powers are real and the odd ones imaginary.
    """
    c = [Fraction(1)]
    for n in range(1, terms):
        convolution = sum((c[i] * c[n - i] for i in range(1, n)), Fraction(0))
        c.append(-(convolution + Fraction(int(n == 1), 4)) / (n + 1))
    real = [c[n] * (-4) ** (n // 2) for n in range(0, terms, 2)]
    inductance = [-8 * c[n] * (-4) ** (n // 2) for n in range(1, terms, 2)]
    return np.array(real, dtype=float), np.array(inductance, dtype=float)


_REAL_SERIES, _INDUCTANCE_SERIES = _series_coefficients(_SERIES_TERMS)


def _bessel_impedance_ratio(x):
    """Z_i / R_dc from exponentially scaled Bessel functions, for x > 0.

    jve(nu, z) = J_nu(z) exp(-|Im z|); the common scale factor cancels in the ratio, which
    therefore neither overflows nor loses accuracy for large a / delta.
    """
    ka = (1 - 1j) * x
    return ka * jve(0, ka) / (2 * jve(1, ka))


def internal_impedance_ratio(radius_over_skin_depth):
    """Internal impedance of a round wire relative to its DC resistance [1].

    Parameters
    ----------
    radius_over_skin_depth : float or ndarray
        x = a / delta [1], >= 0; the result is good to a few 1e-16 from 0 to beyond 1e9.

    Returns
    -------
    complex or ndarray of complex
        Z_i / R'_dc = (k a) J0(k a) / (2 J1(k a)) [1], with k a = (1 - j) x; exactly 1 at
        x = 0. Its real part is R_ac / R_dc, its imaginary part omega L'_int / R'_dc.

    Notes
    -----
    For x < 1 the power series in (k a)^2 is summed (it converges for x < j1,1 / sqrt(2)
    = 2.71, j1,1 the first zero of J1), which keeps the small imaginary part accurate;
    from x = 1 on, the ratio of exponentially scaled Bessel functions is used. The series
    begins

        Z_i / R'_dc = 1 + x^4 / 48 - x^8 / 2880 + ... + j (x^2 / 4 - x^6 / 384 + ...),

    and for large x (Hankel's expansion, NIST DLMF 10.17.3)

        Z_i / R'_dc = x / 2 + 1 / 4 + 3 / (32 x) - 63 / (1024 x^3) + ...
                      + j (x / 2 - 3 / (32 x) - 3 / (32 x^2) - 63 / (1024 x^3) + ...).

    References
    ----------
    S. Ramo, J. R. Whinnery, T. Van Duzer, *Fields and Waves in Communication
    Electronics*, 3rd ed., Wiley, 1994, sec. 5.6.
    NIST Digital Library of Mathematical Functions, https://dlmf.nist.gov/10 (Bessel
    functions: 10.2, power series 10.8, asymptotic expansions 10.17).

    Examples
    --------
    >>> complex(internal_impedance_ratio(0.0))
    (1+0j)
    >>> z = internal_impedance_ratio(10.0)
    >>> round(float(z.real), 6), round(float(z.imag), 6)
    (5.259302, 4.989628)
    """
    x = np.asarray(radius_over_skin_depth, dtype=float)
    small = x < _SERIES_LIMIT
    xs = np.where(small, x, 0.0)
    x4 = xs**4
    series = (np.polynomial.polynomial.polyval(x4, _REAL_SERIES)
              + 0.25j * xs**2 * np.polynomial.polynomial.polyval(x4, _INDUCTANCE_SERIES))
    bessel = _bessel_impedance_ratio(np.where(small, _SERIES_LIMIT, x))
    return np.where(small, series, bessel)[()]


def internal_inductance_ratio(radius_over_skin_depth):
    """Internal inductance of a round wire relative to its DC value [1].

    Parameters
    ----------
    radius_over_skin_depth : float or ndarray
        x = a / delta [1], >= 0.

    Returns
    -------
    float or ndarray
        L'_int / L'_dc = 4 Im(Z_i / R'_dc) / x^2 [1], with L'_dc = mu0 mu_r / (8 pi);
        exactly 1 at x = 0, about 2 / x for large x.

    Notes
    -----
    omega L'_int / R'_dc = x^2 L'_int / (4 L'_dc) because omega mu0 mu_r sigma a^2 = 2 x^2.
    The series branch (x < 1) divides by x^2 analytically,

        L'_int / L'_dc = 1 - x^4 / 96 + 13 x^8 / 69120 - ...,

    so the ratio is exact at DC and loses nothing at low frequency.

    Examples
    --------
    >>> float(internal_inductance_ratio(0.0))
    1.0
    >>> round(float(internal_inductance_ratio(10.0)), 6)
    0.199585
    """
    x = np.asarray(radius_over_skin_depth, dtype=float)
    small = x < _SERIES_LIMIT
    series = np.polynomial.polynomial.polyval(np.where(small, x, 0.0) ** 4, _INDUCTANCE_SERIES)
    xb = np.where(small, _SERIES_LIMIT, x)
    bessel = 4 * _bessel_impedance_ratio(xb).imag / xb**2
    return np.where(small, series, bessel)[()]


def radius_over_skin_depth(radius, conductivity, relative_permeability, frequency):
    """The ratio x = a / delta of a wire's radius to its skin depth [1].

    Parameters
    ----------
    radius : float or ndarray
        Wire radius a [m].
    conductivity : float or ndarray
        Electrical conductivity sigma [S/m].
    relative_permeability : float or ndarray
        Relative permeability mu_r [1].
    frequency : float or ndarray
        Frequency f [Hz], >= 0. The inputs broadcast against each other.

    Returns
    -------
    float or ndarray
        x = a sqrt(pi f mu0 mu_r sigma) [1], the variable of the kernels here and in
        :mod:`wptskin.em.proximity`; 0 at f = 0, where the skin depth is infinite.
    """
    return radius * np.sqrt(np.pi * frequency * MU0 * relative_permeability * conductivity)


def internal_impedance_per_length(radius, conductivity, relative_permeability, frequency):
    """Internal impedance per unit length of a straight round wire [ohm/m].

    Parameters
    ----------
    radius : float or ndarray
        Wire radius a [m].
    conductivity : float or ndarray
        Electrical conductivity sigma [S/m].
    relative_permeability : float or ndarray
        Relative permeability mu_r of the wire [1]; it enters both the skin depth and the
        internal inductance.
    frequency : float or ndarray
        Frequency f [Hz], >= 0. The inputs broadcast against each other.

    Returns
    -------
    complex or ndarray of complex
        Z'_i = R' + j omega L'_int [ohm/m]; at f = 0 exactly 1 / (sigma pi a^2).

    Notes
    -----
    The field inside the wire obeys the diffusion equation; with e^{j omega t} phasors the
    axial electric field is E_z(r) proportional to J0(k r), k^2 = -j omega mu0 mu_r sigma,
    and Ampere's law at r = a gives the total current, so

        Z'_i = E_z(a) / I = k J0(k a) / (2 pi a sigma J1(k a)),  k = (1 - j) / delta.

    This is the internal impedance only (flux inside the wire); the external inductance
    belongs to the geometry. For a / delta >> 1, R' -> 1 / (2 pi a sigma delta) (1 +
    delta / (2 a) + 3 delta^2 / (16 a^2) + ...) and omega L'_int -> R'. See
    :func:`internal_impedance_ratio` for the evaluation and its accuracy.

    References
    ----------
    S. Ramo, J. R. Whinnery, T. Van Duzer, *Fields and Waves in Communication
    Electronics*, 3rd ed., Wiley, 1994, sec. 5.6.
    NIST Digital Library of Mathematical Functions, https://dlmf.nist.gov/10.

    Examples
    --------
    Galinstan wire of 1 mm radius at 6.78 MHz:

    >>> z = internal_impedance_per_length(1e-3, 3.46e6, 1.0, 6.78e6)
    >>> round(float(z.real) * 3.46e6 * 3.141592653589793 * 1e-6, 3)  # R_ac / R_dc
    5.071
    """
    x = radius_over_skin_depth(radius, conductivity, relative_permeability, frequency)
    return internal_impedance_ratio(x) / (conductivity * np.pi * radius**2)


def internal_inductance_per_length(radius, conductivity, relative_permeability, frequency):
    """Internal inductance per unit length of a straight round wire [H/m].

    Parameters
    ----------
    radius : float or ndarray
        Wire radius a [m].
    conductivity : float or ndarray
        Electrical conductivity sigma [S/m].
    relative_permeability : float or ndarray
        Relative permeability mu_r of the wire [1].
    frequency : float or ndarray
        Frequency f [Hz], >= 0. The inputs broadcast against each other.

    Returns
    -------
    float or ndarray
        L'_int = Im(Z'_i) / omega [H/m]; at f = 0 exactly mu0 mu_r / (8 pi) (uniform
        current).

    Notes
    -----
    L'_int = mu0 mu_r / (8 pi) * 4 Im(Z_i / R'_dc) / x^2 with x = a / delta; see
    :func:`internal_inductance_ratio`. For a / delta >> 1, L'_int -> mu0 mu_r delta /
    (4 pi a) (the flux within a skin depth).

    Examples
    --------
    >>> round(float(internal_inductance_per_length(1e-3, 5.8e7, 1.0, 0.0)) * 1e9, 6)  # [nH/m]
    50.0
    """
    x = radius_over_skin_depth(radius, conductivity, relative_permeability, frequency)
    return MU0 * relative_permeability / (8 * np.pi) * internal_inductance_ratio(x)
