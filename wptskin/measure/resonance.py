r"""Series resonance: the series R-L-C fit, its detection, and a series capacitor taken out.

A port whose coil is tuned by a series capacitor inside the terminals has
Z = R + j(omega L - 1/(omega C)); Im Z / omega is then the *effective* inductance of coil
and capacitor, not the coil's. :func:`series_resonance_fit` fits that model to one port,
:func:`series_resonance` finds the port's series resonance if it has one (Im Z rising
through zero, a series R-L-C describing it), and :func:`capacitance_setting` and
:func:`series_capacitance` turn a port's ``capacitance`` setting (a value, ``"fit"``,
``"auto"`` or none) into the capacitor that :func:`~wptskin.measure.extract.one_port` and
:func:`~wptskin.measure.extract.two_port` take out of L and Q, with the note
(:func:`inductance_note`) saying which L a result holds.

The fits take arrays, frequency (F,) [Hz] and z (F, N, N) [ohm], and a port; a
measurement ``m`` (:func:`~wptskin.iotools.read_touchstone`) is passed as
``series_resonance(m.frequency, m.network.z, port)``.

Examples
--------
A series R-L-C one-port (1 uH, 550 pF, 0.5 ohm):

>>> import numpy as np
>>> f = np.linspace(5e6, 8e6, 31)
>>> w = 2 * np.pi * f
>>> z = 0.5 + 1j * (w * 1e-6 - 1 / (w * 550e-12))
>>> fit = series_resonance_fit(f, z.reshape(-1, 1, 1))
>>> round(fit.inductance * 1e6, 9), round(fit.capacitance * 1e12, 6), round(fit.resistance, 9)
(1.0, 550.0, 0.5)
"""

from __future__ import annotations

import warnings

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError, WptskinWarning
from wptskin.measure.impedance_data import effective_one_port, zero_crossings
from wptskin.measure.results import EFFECTIVE_INDUCTANCE, OnePortResult, SeriesResonanceFit

__all__ = ["series_resonance_fit", "series_resonance", "capacitance_setting",
           "series_capacitance", "inductance_note", "SERIES_FIT_TOLERANCE",
           "CAPACITANCE_WORDS"]

#: A series R-L-C describes a port (:func:`series_resonance`) when the rms residual of
#: its fit is at most this fraction of the rms reactance over the points fitted.
SERIES_FIT_TOLERANCE = 0.05

#: The words a capacitance setting may be, besides a capacitance.
CAPACITANCE_WORDS = ("none", "auto", "fit")


def _capacitance_text(capacitance: float) -> str:
    """948e-12 as '948 pF', 2.2e-8 as '22 nF' (4 significant digits)."""
    for unit, scale in (("uF", 1e-6), ("nF", 1e-9), ("pF", 1e-12)):
        if abs(capacitance) >= scale or unit == "pF":
            return f"{capacitance / scale:.4g} {unit}"
    return ""  # pragma: no cover - the loop always returns


def inductance_note(capacitance: float | None, fitted: bool = True,
                    forced: bool = False) -> str:
    """What a port's L is: the coil's with a series C taken out, or the effective L.

    Parameters
    ----------
    capacitance : float or None
        The series capacitance taken out of L and Q [F]; None: none.
    fitted : bool, optional
        Whether it was fitted (True) or given (False).
    forced : bool, optional
        Whether it was fitted at a port whose data show no series resonance where the
        fit puts one (so that L is a fit parameter, not the coil's).

    Examples
    --------
    >>> inductance_note(948e-12)
    'coil L, series C of 948 pF fitted out'
    >>> inductance_note(2.2e-8, fitted=False)
    'coil L, series C of 22 nF (given) taken out'
    >>> inductance_note(None)
    'effective L = Im Z / omega (no capacitor fitted)'
    """
    if capacitance is None:
        return EFFECTIVE_INDUCTANCE
    text = _capacitance_text(capacitance)
    if forced:
        return (f"L with a series C of {text} forced out (the data show no series "
                f"resonance: not the coil's L)")
    return (f"coil L, series C of {text} fitted out" if fitted else
            f"coil L, series C of {text} (given) taken out")

def series_resonance_fit(frequency, z, port: int = 0, window=None) -> SeriesResonanceFit:
    r"""Fit a series R-L-C, Z = R + j(omega L - 1/(omega C)), to one port.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Strictly increasing positive frequencies [Hz].
    z : array_like, shape (F, N, N), complex
        The impedance matrix at each frequency [ohm] (scikit-rf's axis order; the other
        ports open-circuited, as in Z); for a measurement ``m``
        (:func:`~wptskin.iotools.read_touchstone`), ``m.network.z``.
    port : int, optional
        The 0-based port (default 0).
    window : None, float or (float, float), optional
        The points used: None for the whole band (default); a float w > 0 for the points
        within f0 (1 - w) <= f <= f0 (1 + w) around the first zero crossing f0 of Im Z;
        a pair for the band [f_low, f_high] [Hz].

    Returns
    -------
    SeriesResonanceFit
        L [H], C [F], R [ohm] with standard errors, the resonance [Hz], the rms residual
        [ohm], the band used [Hz] and the number of points.

    Raises
    ------
    InputError
        If the arrays are invalid (see
        :func:`~wptskin.measure.impedance_data.impedance_arrays`) or ``port`` is not one
        of the ports; if ``window`` is invalid, leaves fewer than 2 points, or is relative
        while Im Z does not cross zero; if the fit gives a non-positive 1/C.

    Notes
    -----
    The model is linear in R, L and D = 1/C: Re Z = R and
    Im Z = omega L - D / omega, so the two parts are fitted by ordinary least squares
    (the columns scaled for conditioning). With n points and p parameters the residual
    variance is s^2 = SSR / (n - p) and the covariance s^2 (A^T A)^{-1}; the error of C is
    propagated as sigma_C = sigma_D / D^2.
    """
    res = effective_one_port(frequency, z, port)
    freq, z = res.frequency, res.impedance
    if window is None:
        use = np.ones(freq.size, dtype=bool)
    elif np.ndim(window) == 0:
        w = _validate.positive(window, "window", "dimensionless")
        if res.resonance is None:
            raise InputError("`window` must be None or a band (f_low, f_high) [Hz] when "
                             "Im Z does not cross zero; got a relative window "
                             f"{w!r} and no resonance in {freq[0]:g}-{freq[-1]:g} Hz.")
        f0 = res.resonance
        use = (freq >= f0 * (1 - w)) & (freq <= f0 * (1 + w))
    else:
        band = _band(window)
        use = (freq >= band[0]) & (freq <= band[1])
    n = int(np.count_nonzero(use))
    if n < 2:
        raise InputError(f"`window` must contain at least 2 frequency points; got {n}.")
    f, zz = freq[use], z[use]
    omega = 2 * np.pi * f
    r_hat = float(np.mean(zz.real))
    r_err = float(np.std(zz.real, ddof=1) / np.sqrt(n)) if n > 1 else float("nan")
    a = np.column_stack([omega, -1.0 / omega])
    scale = np.linalg.norm(a, axis=0)
    coef, *_ = np.linalg.lstsq(a / scale, zz.imag, rcond=None)
    l_hat, d_hat = coef / scale
    if not d_hat > 0:
        raise InputError(f"`z` must have a series capacitance (1/C > 0) in the band; "
                         f"the fit gives 1/C = {d_hat:.6g} 1/F.")
    fit = r_hat + 1j * (omega * l_hat - d_hat / omega)
    if n > 2:
        s2 = np.sum((zz.imag - a @ np.array([l_hat, d_hat]))**2) / (n - 2)
        cov = s2 * np.linalg.inv((a / scale).T @ (a / scale)) / np.outer(scale, scale)
        l_err, d_err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    else:
        l_err = d_err = float("nan")
    c_hat = 1.0 / d_hat
    lc = l_hat * c_hat
    f_res = 1.0 / (2 * np.pi * np.sqrt(lc)) if lc > 0 else float("nan")
    return SeriesResonanceFit(
        inductance=float(l_hat), capacitance=float(c_hat), resistance=r_hat,
        inductance_error=float(l_err), capacitance_error=float(d_err / d_hat**2),
        resistance_error=r_err, resonance=float(f_res),
        residual=float(np.sqrt(np.mean(np.abs(zz - fit)**2))),
        band=(float(f[0]), float(f[-1])), n_points=n)


def _rms(values) -> float:
    return float(np.sqrt(np.mean(np.abs(values)**2)))


def series_resonance(frequency, z, port: int = 0, window=0.1,
                     tolerance: float = SERIES_FIT_TOLERANCE) -> SeriesResonanceFit | None:
    r"""The port's series resonance, if it has one: a coil tuned by a series capacitor.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Strictly increasing positive frequencies [Hz].
    z : array_like, shape (F, N, N), complex
        The impedance matrix at each frequency [ohm], as for
        :func:`series_resonance_fit`.
    port : int, optional
        The 0-based port (default 0).
    window : float or (float, float), optional
        A float w > 0: each rising zero crossing f_r of Im Z in the measured band is
        tried with a series R-L-C fitted over f_r (1 - w) <= f <= f_r (1 + w) (default
        0.1); a pair: the band [f_low, f_high] [Hz], fitted if a rising crossing lies in
        it.
    tolerance : float, optional
        The largest rms residual of the fit as a fraction of the rms reactance over the
        points fitted (default :data:`SERIES_FIT_TOLERANCE`).

    Returns
    -------
    SeriesResonanceFit or None
        The fit at the lowest rising crossing that a series R-L-C describes: L > 0,
        1/C > 0, its resonance within the window, and the residual within
        ``tolerance``; None if there is none.

    Raises
    ------
    InputError
        If the arrays are invalid (see
        :func:`~wptskin.measure.impedance_data.impedance_arrays`), ``port`` is not one of
        the ports, or ``window`` or ``tolerance`` is invalid.

    Notes
    -----
    By Foster's reactance theorem the reactance of a lossless one-port rises with
    frequency, through zero at its series resonances and through poles at its parallel
    ones; with losses a parallel resonance shows as X falling through zero. So a rising
    crossing marks a series resonance, and the fit around it checks that the port is
    R + j(omega L - 1/(omega C)) there, and not, for example, a coil whose effective
    inductance rises towards its self-resonance, which a series R-L-C fitted over a
    narrow band also matches (with a resonance where the data have none).

    Examples
    --------
    >>> import numpy as np
    >>> f = np.linspace(1e6, 15e6, 281)
    >>> w = 2 * np.pi * f
    >>> coil = 0.5 + 1j * w * 3e-6                        # no capacitor: no resonance
    >>> series_resonance(f, coil.reshape(-1, 1, 1)) is None
    True
    >>> tuned = coil - 1j / (w * 100e-12)                 # 3 uH with 100 pF: 9.19 MHz
    >>> fit = series_resonance(f, tuned.reshape(-1, 1, 1))
    >>> round(fit.capacitance * 1e12, 9), round(fit.resonance / 1e6, 3)
    (100.0, 9.189)
    """
    res = effective_one_port(frequency, z, port)
    tol = _validate.positive(tolerance, "tolerance", "dimensionless")
    freq, x = res.frequency, res.impedance.imag
    rising = zero_crossings(freq, x, "rising")
    if np.ndim(window) == 0:
        w = _validate.positive(window, "window", "dimensionless")
        tries = [(f_r * (1 - w), f_r * (1 + w)) for f_r in rising]
    else:
        lo, hi = _band(window)
        tries = [(lo, hi)] if np.any((rising >= lo) & (rising <= hi)) else []
    for lo, hi in tries:
        use = (freq >= lo) & (freq <= hi)
        if np.count_nonzero(use) < 4:  # 3 parameters: no residual to judge with fewer
            continue
        try:
            fit = series_resonance_fit(*_arrays(res), window=(lo, hi))
        except InputError:  # 1/C <= 0: not a series capacitor
            continue
        if fit.inductance > 0 and lo <= fit.resonance <= hi and (
                fit.residual <= tol * _rms(x[use])):
            return fit
    return None


def _arrays(res: OnePortResult) -> tuple[np.ndarray, np.ndarray]:
    """A one-port result's frequency (F,) [Hz] and its Z as z (F, 1, 1) [ohm]."""
    return res.frequency, res.impedance.reshape(-1, 1, 1)


def _band(window) -> tuple[float, float]:
    band = _validate.finite_array(window, "window", "(2,)", 1, 2, "frequency")
    if not band[0] < band[1]:
        raise InputError(f"`window` must be (f_low, f_high) with f_low < f_high [Hz]; "
                         f"got {band.tolist()} Hz.")
    return float(band[0]), float(band[1])


def capacitance_setting(value, name: str):
    """Return one port's capacitance setting: None (none), "auto", "fit" or a value [F].

    Parameters
    ----------
    value : None, str or float
        None or ``"none"``; ``"auto"`` or ``"fit"``; or a capacitance [F] (a float, or a
        string with its unit such as ``"948 pF"``).
    name : str
        The name in error messages (``"capacitance[1]"``).

    Returns
    -------
    None, str or float
        None, ``"auto"``, ``"fit"`` or the capacitance [F].

    Raises
    ------
    InputError
        If ``value`` is none of these, or a capacitance that is not positive.
    """
    if value is None or (isinstance(value, str) and value.strip() == "none"):
        return None
    if isinstance(value, str) and value.strip() in ("auto", "fit"):
        return value.strip()
    try:
        return _validate.positive(value, name, "capacitance")
    except InputError as err:
        raise InputError(f"`{name}` must be None, 'none', 'auto', 'fit' or a positive "
                         f"capacitance in F (such as 948e-12 or \"948 pF\"); got "
                         f"{value!r}.") from err


def series_capacitance(setting, res: OnePortResult, window, name: str,
                       fit_near=None) -> tuple:
    """Return the series capacitor a port's setting takes out, the fit and the L note.

    Parameters
    ----------
    setting : str or float
        ``"auto"``, ``"fit"`` or a capacitance [F], from :func:`capacitance_setting`.
    res : OnePortResult
        The port with no capacitor taken out
        (:func:`~wptskin.measure.impedance_data.effective_one_port`).
    window : float or (float, float)
        The ``window`` of :func:`series_resonance`.
    name : str
        The setting's name in error messages.
    fit_near : float, optional
        For ``"fit"`` without a series resonance and a float ``window`` w: fit over
        fit_near (1 - w) <= f <= fit_near (1 + w) [Hz] instead of raising.

    Returns
    -------
    capacitance : float or None
        The capacitance to take out [F]; None for ``"auto"`` at a port with no series
        resonance.
    fit : SeriesResonanceFit or None
        The fit that gave it (None if it was given or none is taken out).
    note : str
        What the port's L is then (:func:`inductance_note`).

    Raises
    ------
    InputError
        If ``setting`` is ``"fit"`` at a port with no series resonance, ``window`` a
        float and no ``fit_near``, or the forced fit fails.

    Warns
    -----
    WptskinWarning
        If a forced fit resonates where the data show no series resonance.
    """
    if not isinstance(setting, str):
        return setting, None, inductance_note(setting, fitted=False)
    fit = series_resonance(*_arrays(res), window=window)
    forced = False
    if fit is None and setting == "fit":
        band = window
        if np.ndim(window) == 0 and fit_near is not None:
            f_n = _validate.positive(fit_near, "fit_near", "frequency")
            w = _validate.positive(window, "window", "dimensionless")
            band = (f_n * (1 - w), f_n * (1 + w))
        elif np.ndim(window) == 0:
            raise InputError(
                f"`{name}` must be 'fit' only at a port with a series resonance (Im Z "
                f"rising through zero, a series R-L-C fitting within "
                f"{100 * SERIES_FIT_TOLERANCE:g} %), or with `window` a band (f_low, "
                f"f_high) [Hz] or `fit_near` a frequency to fit one anyway; got port "
                f"{res.port + 1}, which has none in {res.frequency[0]:g}-"
                f"{res.frequency[-1]:g} Hz.")
        fit = series_resonance_fit(*_arrays(res), window=band)
        forced = _warn_if_contradicted(fit, res)
    if fit is None:
        return None, None, EFFECTIVE_INDUCTANCE
    return fit.capacitance, fit, inductance_note(fit.capacitance, forced=forced)


def _warn_if_contradicted(fit: SeriesResonanceFit, res: OnePortResult) -> bool:
    """Warn, and return True, if a forced fit resonates where the data show none."""
    freq, x = res.frequency, res.impedance.imag
    if not freq[0] <= fit.resonance <= freq[-1]:
        return False
    x_at = float(np.interp(fit.resonance, freq, x))
    lo, hi = fit.band
    scale = _rms(x[(freq >= lo) & (freq <= hi)])
    if abs(x_at) > max(3 * fit.residual, SERIES_FIT_TOLERANCE * scale):
        warnings.warn(
            f"port {res.port + 1}: the series R-L-C fitted over {lo:g}-{hi:g} Hz "
            f"(C {_capacitance_text(fit.capacitance)}, L {fit.inductance * 1e6:.4g} uH) "
            f"resonates at {fit.resonance:g} Hz, where the measured Im Z is {x_at:+.4g} "
            f"ohm: the port has no series resonance there, so its L with this C taken out "
            f"is a fit parameter, not the coil's inductance.", WptskinWarning, stacklevel=4)
        return True
    return False


