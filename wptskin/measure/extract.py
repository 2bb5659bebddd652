r"""Extraction of coil and link parameters from measured impedances.

One port (:func:`one_port`): inductance L(f) = Im Z / omega [H], resistance R(f) = Re Z
[ohm] and quality factor Q(f) = Im Z / Re Z. Two ports (:func:`two_port`): the
self-impedances Z11, Z22, the mutual impedance (the average of Z12 and Z21, with the
asymmetry reported), M, k, Q1, Q2, the maximum efficiency and its optimal load at every
frequency, and the resonant frequency of each side. :func:`at_frequency` gives any of
these at the design frequency from a local least-squares fit, with a standard error.
The results are the records of :mod:`wptskin.measure.results`.

What L is, per port: a port whose coil is tuned by a series capacitor inside the
terminals has Z = R + j(omega L - 1/(omega C)); Im Z / omega is then the *effective*
inductance of coil and capacitor, not the coil's. Either port can have its series C
taken out (``capacitance`` of :func:`one_port` and :func:`two_port`: a value, ``"fit"``,
or ``"auto"``, which fits it only where
:func:`~wptskin.measure.resonance.series_resonance` finds a series resonance), and every
result says per port which L it holds (``inductance_notes``).

Points where the data cannot describe a passive network (Re Z < 0 at one port; at two
ports R11 R22 - R21^2 <= 0, so that chi is undefined, or a measured Z whose Hermitian part
is not positive definite, or a Rollett factor K <= 1) are masked: the efficiency and
load there are NaN and the frequencies are listed, never turned into numbers.

:func:`one_port` and :func:`two_port` take arrays, frequency (F,) [Hz] and z (F, N, N)
(F, 2, 2 for :func:`two_port`) [ohm]; a measurement ``m``
(:func:`~wptskin.iotools.read_touchstone`) is passed as
``two_port(m.frequency, m.network.z)``.

Examples
--------
Two coupled coils (2.5 and 2.1 uH, M = 0.17 uH, 1.5 and 0.7 ohm) at 6.78 MHz:

>>> import numpy as np
>>> f = np.array([6.78e6])
>>> w = 2 * np.pi * f
>>> z = np.array([[[1.5 + 2.5e-6j * w[0], 0.17e-6j * w[0]],
...                [0.17e-6j * w[0], 0.7 + 2.1e-6j * w[0]]]])
>>> res = two_port(f, z)
>>> round(float(res.coupling[0]), 4), round(float(res.efficiency[0]), 4)
(0.0742, 0.7542)
"""

from __future__ import annotations

import dataclasses

import numpy as np

from wptskin import _validate
from wptskin.circuit import max_efficiency_z
from wptskin.circuit.tuning import ISM_BANDS
from wptskin.errors import InputError
from wptskin.measure.impedance_data import (
    effective_one_port,
    first_zero_crossing,
    impedance_arrays,
    quality_factor,
)
from wptskin.measure.resonance import CAPACITANCE_WORDS, capacitance_setting, series_capacitance
from wptskin.measure.results import (
    EFFECTIVE_INDUCTANCE,
    OnePortResult,
    PointEstimate,
    TwoPortResult,
)

__all__ = ["one_port", "two_port", "at_frequency", "DESIGN_FREQUENCY"]

#: The frequency a measurement is read at when none is given [Hz]: the centre of the
#: 6.78 MHz ISM band (ITU RR 5.138), which resonant skins like the paper's use. Not a
#: paper constant: a design's own frequency is passed wherever a design is known.
DESIGN_FREQUENCY = ISM_BANDS[0].centre


# ------------------------------------------------------------------ one port


def one_port(frequency, z, port: int = 0, *, capacitance=None, window=0.1,
             fit_near=None) -> OnePortResult:
    r"""L, R and Q versus frequency at one port.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Strictly increasing positive frequencies [Hz].
    z : array_like, shape (F, N, N), complex
        The impedance matrix at each frequency [ohm] (scikit-rf's axis order; any number
        of ports, the others open-circuited, as in Z); for a measurement ``m``
        (:func:`~wptskin.iotools.read_touchstone`), ``m.network.z``.
    port : int, optional
        The 0-based port (default 0).
    capacitance : None, "none", "auto", "fit" or float, optional
        A series capacitance to take out of L and Q [F] (a value, or a string with its
        unit such as ``"948 pF"``), as for one side of :func:`two_port`. Default None:
        L = Im Z / omega, the effective inductance.
    window : float or (float, float), optional
        The ``window`` of :func:`~wptskin.measure.resonance.series_resonance` for
        ``"auto"`` and ``"fit"``.
    fit_near : float, optional
        For ``"fit"`` without a series resonance, as in :func:`two_port` [Hz].

    Returns
    -------
    OnePortResult
        Frequency [Hz], Z [ohm], L [H], R [ohm], Q, the mask of points with Re Z < 0,
        the first zero crossing of Im Z [Hz] and the capacitance taken out.

    Raises
    ------
    InputError
        If ``frequency`` is not strictly increasing positive frequencies of shape (F,),
        ``z`` is not finite of shape (F, N, N), ``port`` is not one of its ports, or
        ``capacitance`` is invalid (see :func:`two_port`).

    Notes
    -----
    Z = R + j X with X = omega L, so L = X / omega and Q = X / R. Below a series
    resonance X < 0 and L is negative: it is then the effective inductance of the
    coil and capacitor together. With a series C taken out,
    L = (X + 1 / (omega C)) / omega and Q = omega L / R.

    Examples
    --------
    >>> import numpy as np
    >>> f = np.array([1e6, 2e6])
    >>> z = (0.1 + 2j * np.pi * f * 2.8e-6).reshape(-1, 1, 1)
    >>> res = one_port(f, z)
    >>> [round(float(x) * 1e6, 12) for x in res.inductance]
    [2.8, 2.8]
    """
    raw = effective_one_port(frequency, z, port)
    setting = capacitance_setting(capacitance, "capacitance")
    if setting is None:
        return raw
    c, fit, note = series_capacitance(setting, raw, window, "capacitance", fit_near)
    if c is None:
        return raw
    omega = 2 * np.pi * raw.frequency
    x = raw.impedance.imag + 1.0 / (omega * c)
    return dataclasses.replace(raw, inductance=x / omega,
                               quality_factor=quality_factor(x, raw.resistance),
                               capacitance=c, capacitance_fit=fit, inductance_notes=(note,))


# ------------------------------------------------------------------ two ports


def _capacitances(capacitance, freq, z, window, fit_near=None) -> tuple:
    """Per side: the series capacitances [F] (or None), their fits (or None), L notes."""
    if capacitance is None:
        return (None, None), (None, None), (EFFECTIVE_INDUCTANCE,) * 2
    if isinstance(capacitance, str) and capacitance.strip() in CAPACITANCE_WORDS:
        capacitance = (capacitance, capacitance)
    if isinstance(capacitance, str) or np.ndim(capacitance) != 1 or len(capacitance) != 2:
        raise InputError("`capacitance` must be None, 'none', 'auto', 'fit' or a pair (C1, "
                         "C2) of capacitances [F], None, 'none', 'auto' or 'fit'; got "
                         f"{capacitance!r}.")
    got = []
    for side, value in enumerate(capacitance):
        name = f"capacitance[{side}]"
        setting = capacitance_setting(value, name)
        got.append((None, None, EFFECTIVE_INDUCTANCE) if setting is None else
                   series_capacitance(setting, effective_one_port(freq, z, side), window,
                                      name, fit_near))
    return tuple(zip(*got, strict=True))


def two_port(frequency, z, *, capacitance=None, window=0.1,
             fit_near=None) -> TwoPortResult:
    r"""Self and mutual impedances, M, k, Q and maximum efficiency versus frequency.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Strictly increasing positive frequencies [Hz].
    z : array_like, shape (F, 2, 2), complex
        The impedance matrix at each frequency [ohm] (scikit-rf's axis order), port 1
        the transmitter and port 2 the receiver; for a measurement ``m``
        (:func:`~wptskin.iotools.read_touchstone`), ``m.network.z``.
    capacitance : None, str or (C1, C2), optional
        The series capacitance to take out of L and Q of each side: a value [F] (or a
        string with its unit, ``"948 pF"``); None or ``"none"`` (take none out);
        ``"auto"`` (the capacitance of
        :func:`~wptskin.measure.resonance.series_resonance` if that side has a series
        resonance, else none); ``"fit"`` (the same, but an error where there is none,
        unless ``window`` is a band or ``fit_near`` is given: then the series
        R-L-C fitted over that band, with a warning if its resonance lies where the data
        show none). One word applies to both sides. Default None: L = Im Z_ii / omega,
        the effective inductance, negative below a series resonance. Efficiency, load,
        chi and M are not affected; ``inductance_notes`` says what each side's L is.
    window : float or (float, float), optional
        The ``window`` of :func:`~wptskin.measure.resonance.series_resonance` for
        ``"auto"`` and ``"fit"`` (default 0.1: 10 % either side of each rising zero
        crossing of Im Z_ii).
    fit_near : float, optional
        For ``"fit"`` at a side without a series resonance and a float ``window`` w: fit
        over fit_near (1 - w) <= f <= fit_near (1 + w) [Hz] (the design frequency, as
        ``wptskin ingest`` does) instead of raising.

    Returns
    -------
    TwoPortResult
        Arrays of shape (F,) with units as listed there, the masks and the resonances.

    Raises
    ------
    InputError
        If ``frequency`` is not strictly increasing positive frequencies of shape (F,),
        ``z`` is not finite of shape (F, 2, 2), or ``capacitance`` is invalid or
        ``"fit"`` at a side without a series resonance (``window`` a float and no
        ``fit_near``).

    Warns
    -----
    WptskinWarning
        If a ``"fit"`` forced over a band puts a series resonance where Im Z_ii is far
        from zero: the series-LC model does not describe that side.

    Notes
    -----
    With Z_m = (Z12 + Z21) / 2 = R21 + j X21: M = X21 / omega, k = M / sqrt(L1 L2),
    Q_i = omega L_i / R_ii, chi = abs(Z_m)^2 / (R11 R22 - R21^2), and the maximum
    efficiency chi / (1 + sqrt(1 + chi))^2 and optimal load are those of
    :func:`~wptskin.circuit.max_efficiency_z` on the symmetrised matrix. With a series
    capacitance C_i de-embedded, L_i = (X_ii + 1 / (omega C_i)) / omega.

    A point is masked (efficiency, load and chi NaN) where chi is undefined (R11 <= 0,
    R22 <= 0 or R11 R22 - R21^2 <= 0) or where the measured network is not passive:
    its Hermitian part (Z + Z^H) / 2 is not positive definite, or Rollett's
    K = (2 R11 R22 - Re(Z12 Z21)) / abs(Z12 Z21) <= 1. For a passive reciprocal network
    the efficiency equals the maximum available gain (scikit-rf's ``Network.max_gain``).
    """
    freq, z = impedance_arrays(frequency, z, ports=2)
    caps, fits, notes = _capacitances(capacitance, freq, z, window, fit_near)
    omega = 2 * np.pi * freq
    z11, z22, z12, z21 = z[:, 0, 0], z[:, 1, 1], z[:, 0, 1], z[:, 1, 0]
    zm = (z12 + z21) / 2
    scale = np.maximum(np.abs(z12), np.abs(z21))
    asym = np.divide(np.abs(z12 - z21), scale, out=np.zeros(freq.size), where=scale > 0)
    r11, r22, r21 = z11.real, z22.real, zm.real

    x = [z11.imag, z22.imag]
    ell = []
    for side in (0, 1):
        extra = 0.0 if caps[side] is None else 1.0 / (omega * caps[side])
        ell.append((x[side] + extra) / omega)
    l1, l2 = ell
    mutual = zm.imag / omega
    prod = l1 * l2
    coupling = np.divide(mutual, np.sqrt(np.abs(prod)), out=np.full(freq.size, np.nan),
                         where=prod > 0)
    q1, q2 = quality_factor(omega * l1, r11), quality_factor(omega * l2, r22)

    det = r11 * r22 - r21**2
    chi_undefined = (r11 <= 0) | (r22 <= 0) | (det <= 0)
    herm = (z12 + np.conj(z21)) / 2
    det_h = r11 * r22 - np.abs(herm)**2
    p = np.abs(z12 * z21)
    stability = np.divide(2 * r11 * r22 - (z12 * z21).real, p,
                          out=np.full(freq.size, np.inf), where=p > 0)
    not_passive = (r11 <= 0) | (r22 <= 0) | (det_h <= 0) | (stability <= 1)
    ok = ~(chi_undefined | not_passive)

    chi = np.full(freq.size, np.nan)
    chi[ok] = np.abs(zm[ok])**2 / det[ok]
    eta = np.full(freq.size, np.nan)
    load = np.full(freq.size, complex(np.nan, np.nan))
    if np.any(ok):
        zs = np.stack([np.stack([z11, zm], -1), np.stack([zm, z22], -1)], -2)[ok]
        got = max_efficiency_z(zs)
        eta[ok], load[ok] = got.efficiency, got.load
    return TwoPortResult(
        frequency=freq, z11=z11, z22=z22, z12_measured=z12, z21_measured=z21, z21=zm,
        asymmetry=asym, l1=l1, l2=l2, mutual_inductance=mutual, coupling=coupling,
        q1=q1, q2=q2, chi=chi, stability=stability, efficiency=eta, load=load,
        chi_undefined=chi_undefined, not_passive=not_passive,
        resonance1=first_zero_crossing(freq, z11.imag),
        resonance2=first_zero_crossing(freq, z22.imag), capacitance=caps,
        capacitance_fit=fits, inductance_notes=notes)

# ------------------------------------------------------------------ design point


def _local_fit(f: np.ndarray, y: np.ndarray, degree: int) -> tuple[float, float]:
    """Intercept at f = 0 of a degree-``degree`` fit and its standard error."""
    a = np.vander(f, degree + 1, increasing=True)
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    n, p = a.shape
    if n <= p:
        return float(coef[0]), float("nan")
    s2 = np.sum((y - a @ coef)**2) / (n - p)
    cov = s2 * np.linalg.inv(a.T @ a)
    return float(coef[0]), float(np.sqrt(max(cov[0, 0], 0.0)))


def at_frequency(result, frequency=DESIGN_FREQUENCY, window: int = 11,
                 degree: int = 2) -> PointEstimate:
    r"""Every quantity of a result at one frequency, with a standard error.

    Parameters
    ----------
    result : OnePortResult or TwoPortResult
        From :func:`one_port` or :func:`two_port`.
    frequency : float, optional
        The frequency [Hz] (default 6.78 MHz), inside the measured band.
    window : int, optional
        The number of points nearest ``frequency`` fitted (default 11).
    degree : int, optional
        The polynomial degree in f (default 2); needs ``window >= degree + 2`` for an
        error estimate.

    Returns
    -------
    PointEstimate
        Values and standard errors of every quantity in ``result.quantities``, in their
        attributes' units.

    Raises
    ------
    InputError
        If ``result`` is not a result, ``frequency`` is outside the band, or ``window``
        or ``degree`` are invalid.

    Notes
    -----
    Each quantity y(f) is fitted over the ``window`` points nearest ``frequency`` (masked,
    NaN points left out) by y = sum_k c_k ((f - f_d) / h)^k with h the half-width of the
    window, so c_0 is the value at f_d. A quantity that is NaN at more than half the
    window (masked points; k where L1 L2 <= 0) is NaN at f_d. Its standard error is
    sqrt(s^2 [(A^T A)^{-1}]_00) with s^2 = SSR / (n - p); it measures the scatter of the
    data about a smooth curve (noise), not calibration error. Real and imaginary parts
    are fitted separately.
    """
    if not isinstance(result, (OnePortResult, TwoPortResult)):
        raise InputError("`result` must be a OnePortResult or TwoPortResult; got "
                         f"{type(result).__name__}.")
    f_d = float(_validate.positive(frequency, "frequency", "frequency"))
    freq = result.frequency
    if not freq[0] <= f_d <= freq[-1]:
        raise InputError(f"`frequency` must be inside the measured band "
                         f"{freq[0]:g}-{freq[-1]:g} Hz; got {f_d:g} Hz.")
    deg = _validate.count(degree, "degree", minimum=0)
    win = _validate.count(window, "window", minimum=deg + 1)
    if win > freq.size:
        raise InputError(f"`window` must be at most the number of points, {freq.size}; "
                         f"got {win}.")
    idx = np.sort(np.argsort(np.abs(freq - f_d), kind="stable")[:win])
    f = freq[idx]
    h = max(float(np.max(np.abs(f - f_d))), 1e-300)
    u = (f - f_d) / h
    values, errors, counts = {}, {}, {}
    for name in result.quantities:
        y = np.asarray(getattr(result, name))[idx]
        good = np.isfinite(y)
        counts[name] = int(np.count_nonzero(good))
        if counts[name] < max(deg + 1, (win + 1) // 2):
            nan = complex(np.nan, np.nan) if np.iscomplexobj(y) else float("nan")
            values[name], errors[name] = nan, nan
            continue
        if np.iscomplexobj(y):
            vr, er = _local_fit(u[good], y[good].real, deg)
            vi, ei = _local_fit(u[good], y[good].imag, deg)
            values[name], errors[name] = complex(vr, vi), complex(er, ei)
        else:
            values[name], errors[name] = _local_fit(u[good], y[good], deg)
    caps = result.capacitance
    return PointEstimate(frequency=f_d, values=values, errors=errors, n_points=counts,
                         degree=deg, capacitance=caps if isinstance(caps, tuple) else (caps,),
                         inductance_notes=result.inductance_notes)
