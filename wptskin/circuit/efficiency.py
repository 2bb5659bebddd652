"""Maximum efficiency of an inductive link: from k and Q, and from a two-port Z matrix.

The maximum is taken over every complex load impedance: it is the efficiency of the link
when the receiver is loaded for the best efficiency (DESIGN.md: "efficiency" of a link
means this maximum unless a load is given). Efficiency at a given load, input impedance
and the compensation capacitors live in :mod:`wptskin.circuit.twoport` and
:mod:`wptskin.circuit.tuning`; links with more than two coils in
:mod:`wptskin.circuit.network`.

Conventions: phasors e^{j omega t}, Z = R + j X; impedance arrays have shape
``(..., 2, 2)`` [ohm] in scikit-rf's axis order, port 1 the source side, port 2 the load.
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

import numpy as np

from wptskin import _validate
from wptskin.circuit._checks import first_offending, impedance_matrix
from wptskin.errors import InputError, WptskinWarning

__all__ = ["MaxEfficiency", "max_efficiency", "max_efficiency_z"]


class MaxEfficiency(NamedTuple):
    """Maximum efficiency of a two-port and the load that attains it.

    Attributes
    ----------
    efficiency : float or ndarray, shape (...)
        Maximum power efficiency P_load / P_in over all complex loads, in [0, 1).
    load : complex or ndarray, shape (...)
        The optimal load impedance R_L + j X_L at port 2 [ohm].
    """

    efficiency: float | np.ndarray
    load: complex | np.ndarray


def max_efficiency(k, q1, q2):
    r"""Maximum efficiency of two coupled resonators from k, Q1 and Q2.

    Parameters
    ----------
    k : float or array_like
        Coupling coefficient M / sqrt(L1 L2), -1 <= k <= 1 (only k^2 matters).
    q1, q2 : float or array_like
        Unloaded quality factors omega L / R of the two coils, > 0 (``inf`` for a lossless
        coil). The three arguments broadcast against each other.

    Returns
    -------
    float or ndarray
        eta_max in [0, 1], with the broadcast shape of the inputs; a float if all three
        are scalars.

    Raises
    ------
    InputError
        If k is complex, not finite or |k| > 1, if a Q is not positive, or if the shapes
        do not broadcast.

    Notes
    -----
    With the figure of merit chi = k^2 Q1 Q2 (the square of the kQ product) [1]_ [2]_,

    .. math:: \eta_{max} = \frac{\chi}{(1 + \sqrt{1 + \chi})^2},

    reached with the receiver resonated and loaded by R_L = R2 sqrt(1 + chi). It is
    evaluated as (a / (1 + hypot(1, a)))^2 with a = |k| sqrt(Q1) sqrt(Q2): no difference
    of nearly equal numbers, so the relative error is a few ulp from chi = 1e-300 (where
    eta = chi / 4) to chi = 1e300 (where 1 - eta = 2 / sqrt(chi)), and neither k^2 Q1 Q2
    nor its square root overflow. The same value follows from a two-port Z matrix without
    mutual resistance, :func:`max_efficiency_z`.

    References
    ----------
    .. [1] M. Zargham, P. G. Gulak, "Maximum achievable efficiency in near-field coupled
       power-transfer systems", IEEE Trans. Biomed. Circuits Syst. 6 (2012) 228-245.
    .. [2] T. Ohira, "The kQ product as viewed by an analog circuit engineer", IEEE
       Circuits Syst. Mag. (2017).

    Examples
    --------
    >>> round(max_efficiency(0.02, 100, 200), 12)  # k^2 Q1 Q2 = 8: 8 / (1 + 3)^2
    0.5
    >>> max_efficiency([0.0, 0.073], 70, 128).round(4)  # the paper's TX and RX
    array([0.    , 0.7494])
    """
    kk = _real(k, "k", "a real coupling coefficient with -1 <= k <= 1",
               lambda x: np.abs(x) <= 1)
    a1 = _real(q1, "q1", "a positive quality factor", lambda x: x > 0)
    a2 = _real(q2, "q2", "a positive quality factor", lambda x: x > 0)
    try:
        kk, a1, a2 = np.broadcast_arrays(kk, a1, a2)
    except ValueError as err:
        raise InputError(f"`k`, `q1` and `q2` must broadcast to one shape; got shapes "
                         f"{np.shape(kk)}, {np.shape(a1)} and {np.shape(a2)}.") from err
    with np.errstate(invalid="ignore"):  # 0 * inf (k = 0 with a lossless coil) -> 0
        a = np.abs(kk) * np.sqrt(a1) * np.sqrt(a2)
    a = np.where(kk == 0, 0.0, a)
    eta = _eta_from_root_chi(a)
    return float(eta) if eta.ndim == 0 else eta


def max_efficiency_z(z, *, reciprocity_rtol: float = 1e-9) -> MaxEfficiency:
    r"""Maximum efficiency of a reciprocal two-port over all complex loads.

    Parameters
    ----------
    z : array_like, shape (..., 2, 2), complex
        Open-circuit impedance matrix [ohm], port 1 driven and port 2 loaded; for
        example ``(F, 2, 2)`` over F frequencies. Mutual resistance (Re Z21 != 0, from eddy
        currents in nearby metal or a measured network) is allowed.
    reciprocity_rtol : float, optional
        Largest |Z12 - Z21| / max(|Z12|, |Z21|) accepted as reciprocal (default 1e-9).
        Beyond it ``z`` is symmetrised, Z12 = Z21 = (Z12 + Z21) / 2, with a warning.

    Returns
    -------
    MaxEfficiency
        ``efficiency`` (...) in [0, 1) and ``load`` (...) complex [ohm]; a float and a
        complex for a single (2, 2) matrix. NaN where ``z`` is not passive.

    Raises
    ------
    InputError
        If ``z`` does not have shape (..., 2, 2) or is not finite.

    Warns
    -----
    WptskinWarning
        If ``z`` is not reciprocal within ``reciprocity_rtol`` (the warning gives the size
        of the asymmetry), or if it is not passive at some points: R11 <= 0, R22 <= 0 or
        R11 R22 - R21^2 <= 0. There, efficiency and load are NaN, not a number that a
        non-passive network cannot mean.

    Notes
    -----
    Write Z11 = R11 + j X11, Z22 = R22 + j X22 and Z12 = Z21 = R21 + j X21. With port
    currents I1, I2 the power dissipated in the network is the quadratic form
    R11 |I1|^2 + 2 R21 Re(I1 I2*) + R22 |I2|^2 and the power into the load is
    -Re(Z21 I1 I2*) - R22 |I2|^2. Any ratio I2 / I1 with positive load power is set by the
    load Z_L = -Z21 I1 / I2 - Z22, so the maximum of their ratio lambda is the largest
    root of the generalised eigenvalue problem of the two forms,
    lambda (1 + lambda) (R11 R22 - R21^2) = |Z21|^2 / 4. With the figure of merit [1]_ [2]_

    .. math:: \chi = (kQ)^2 = \frac{|Z_{21}|^2}{R_{11} R_{22} - R_{21}^2}
              = \frac{R_{21}^2 + X_{21}^2}{R_{11} R_{22} - R_{21}^2},

    eta_max = lambda / (1 + lambda) = chi / (1 + sqrt(1 + chi))^2, reached at

    .. math:: R_L = \sqrt{1 + \chi}\,\frac{R_{11} R_{22} - R_{21}^2}{R_{11}},\qquad
              X_L = \frac{R_{21} X_{21}}{R_{11}} - X_{22}.

    The whole of |Z21|^2 = R21^2 + X21^2 counts (the mutual resistance couples power as
    well as the mutual reactance), and the mutual resistance also lowers the
    denominator. Without mutual resistance chi = X21^2 / (R11 R22) = k^2 Q1 Q2 with
    k = X21 / sqrt(X11 X22) and Q = X / R, and the load is R22 sqrt(1 + chi) - j X22, as in
    :func:`max_efficiency` [3]_. For a passive reciprocal two-port the result equals the
    maximum available gain (simultaneous conjugate match), e.g. scikit-rf's
    ``Network.max_gain``; a non-reciprocal network is handled exactly by
    :func:`wptskin.circuit.network.network_max_efficiency`.

    References
    ----------
    .. [1] T. Ohira, "Maximum available efficiency formulation based on a black-box model
       of linear two-port power transfer systems", IEICE Electron. Express 11 (2014)
       20140448; T. Ohira, "How to estimate the coupling Q factor from two-port
       Z-parameters", IEEE COMPEM 2017, doi:10.1109/COMPEM.2017.7912719.
    .. [2] Y. Narusue, Y. Kawahara, T. Asami, "Load optimization factors for analyzing the
       efficiency of wireless power transfer systems using two-port network parameters",
       IEICE Electron. Express 17 (2020).
    .. [3] M. Zargham, P. G. Gulak, "Maximum achievable efficiency in near-field coupled
       power-transfer systems", IEEE Trans. Biomed. Circuits Syst. 6 (2012) 228-245.

    Examples
    --------
    The paper's TX and RX at 6.78 MHz (2.5 and 2.1 uH, 1.5 and 0.7 ohm, k = 0.073) with a
    mutual resistance of 0.05 ohm from metal nearby:

    >>> z = [[1.5 + 106.5j, 0.05 + 7.1j], [0.05 + 7.1j, 0.7 + 89.5j]]
    >>> eta, load = max_efficiency_z(z)
    >>> round(eta, 4), complex(round(load.real, 3), round(load.imag, 3))
    (0.7503, (4.895-89.263j))
    """
    rtol = _validate.non_negative(reciprocity_rtol, "reciprocity_rtol", "dimensionless")
    zz = impedance_matrix(z, "z", ports=2)
    z12, z21 = zz[..., 0, 1], zz[..., 1, 0]
    asymmetry = np.abs(z12 - z21)
    scale = np.maximum(np.abs(z12), np.abs(z21))
    if np.any(asymmetry > rtol * scale):
        worst = np.max(np.divide(asymmetry, scale, out=np.zeros_like(scale),
                                 where=scale > 0))
        warnings.warn(f"`z` is not reciprocal: |Z12 - Z21| is up to {worst:.3g} of "
                      f"max(|Z12|, |Z21|) (tolerance {rtol:.3g}); using Z12 = Z21 = "
                      "(Z12 + Z21) / 2.", WptskinWarning, stacklevel=2)
    zm = (z12 + z21) / 2
    r11, r22, x22 = zz[..., 0, 0].real, zz[..., 1, 1].real, zz[..., 1, 1].imag
    r21, x21 = zm.real, zm.imag
    det = r11 * r22 - r21**2
    passive = (r11 > 0) & (r22 > 0) & (det > 0)
    if not np.all(passive):
        bad = np.size(passive) - np.count_nonzero(passive)
        warnings.warn(f"`z` is not passive at {bad} of {np.size(passive)} points "
                      "(R11 <= 0, R22 <= 0 or R11 R22 - R21^2 <= 0); their efficiency and "
                      "load are NaN.", WptskinWarning, stacklevel=2)
    det = np.where(passive, det, 1.0)
    r11 = np.where(passive, r11, 1.0)
    root = np.abs(zm) / np.sqrt(det)  # sqrt(chi)
    eta = np.where(passive, _eta_from_root_chi(root), np.nan)
    load = np.hypot(1.0, root) * det / r11 + 1j * (r21 * x21 / r11 - x22)
    load = np.where(passive, load, complex(np.nan, np.nan))
    if eta.ndim == 0:
        return MaxEfficiency(float(eta), complex(load))
    return MaxEfficiency(eta, load)


def _eta_from_root_chi(a: np.ndarray) -> np.ndarray:
    """Return chi / (1 + sqrt(1 + chi))^2 from a = sqrt(chi) >= 0, without cancellation."""
    a = np.asarray(a, dtype=float)
    with np.errstate(invalid="ignore"):
        ratio = a / (1.0 + np.hypot(1.0, a))
    return np.where(np.isinf(a), 1.0, ratio**2)


def _real(value, name: str, requirement: str, ok) -> np.ndarray:
    """``value`` as a float array, requiring ``ok(x)`` (and not NaN) everywhere."""
    arr = np.asarray(value)
    if arr.dtype == object or arr.dtype.kind not in "biuf":
        raise InputError(f"`{name}` must be {requirement}; got {value!r}.")
    arr = arr.astype(float)
    bad = np.isnan(arr) | ~ok(arr)
    if np.any(bad):
        raise InputError(f"`{name}` must be {requirement}; got {first_offending(arr, bad)}.")
    return arr


