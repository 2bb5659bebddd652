r"""Extraction of coil and link parameters from measured impedances.

One port: inductance L(f) = Im Z / omega [H], resistance R(f) = Re Z [ohm] and quality
factor Q(f) = Im Z / Re Z, and a series-resonance fit R + j(omega L - 1/(omega C)).
Two ports: the self-impedances Z11, Z22, the mutual impedance (the average of Z12 and
Z21, with the asymmetry reported), M, k, Q1, Q2, the maximum efficiency and its optimal
load at every frequency, and the resonant frequency of each side. :func:`at_frequency`
gives any of these at the design frequency from a local least-squares fit, with a
standard error.

What L is, per port: a port whose coil is tuned by a series capacitor inside the
terminals has Z = R + j(omega L - 1/(omega C)); Im Z / omega is then the *effective*
inductance of coil and capacitor, not the coil's. Either port can have its series C
taken out (``capacitance`` of :func:`one_port` and :func:`two_port`: a value, ``"fit"``,
or ``"auto"``, which fits it only where :func:`series_resonance` finds a series
resonance), and every result says per port which L it holds (``inductance_notes``).

Points where the data cannot describe a passive network (Re Z < 0 at one port; at two
ports R11 R22 - R21^2 <= 0, so that chi is undefined, or a measured Z whose Hermitian part
is not positive definite, or a Rollett factor K <= 1) are masked: the efficiency and
load there are NaN and the frequencies are listed, never turned into numbers.

The functions take a :class:`~wptskin.iotools.touchstone.Measurement` (from
:func:`~wptskin.iotools.read_touchstone`) or anything with scikit-rf's ``f`` [Hz] and
``z`` (F, N, N) [ohm] attributes, such as an ``skrf.Network``; skrf itself is never
imported here.

Examples
--------
A series R-L-C one-port (1 uH, 550 pF, 0.5 ohm) given as a minimal network-like object:

>>> import numpy as np
>>> from types import SimpleNamespace
>>> f = np.linspace(5e6, 8e6, 31)
>>> w = 2 * np.pi * f
>>> z = 0.5 + 1j * (w * 1e-6 - 1 / (w * 550e-12))
>>> net = SimpleNamespace(f=f, z=z.reshape(-1, 1, 1))
>>> fit = series_resonance_fit(net)
>>> round(fit.inductance * 1e6, 9), round(fit.capacitance * 1e12, 6), round(fit.resistance, 9)
(1.0, 550.0, 0.5)
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np

from wptskin import _validate
from wptskin._display import Display
from wptskin.circuit import max_efficiency_z
from wptskin.errors import InputError, WptskinWarning

__all__ = ["OnePortResult", "SeriesResonanceFit", "TwoPortResult", "PointEstimate",
           "one_port", "series_resonance_fit", "series_resonance", "two_port",
           "at_frequency", "zero_crossings", "network_arrays", "inductance_note",
           "DESIGN_FREQUENCY", "SERIES_FIT_TOLERANCE", "EFFECTIVE_INDUCTANCE",
           "CAPACITANCE_WORDS"]

#: The design frequency of the skin [Hz] (the 6.78 MHz ISM band).
DESIGN_FREQUENCY = 6.78e6

#: A series R-L-C describes a port (:func:`series_resonance`) when the rms residual of
#: its fit is at most this fraction of the rms reactance over the points fitted.
SERIES_FIT_TOLERANCE = 0.05

#: What L is at a port with no capacitor taken out (:func:`inductance_note`).
EFFECTIVE_INDUCTANCE = "effective L = Im Z / omega (no capacitor fitted)"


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


# ------------------------------------------------------------------ results


@dataclass(frozen=True, repr=False)
class OnePortResult(Display):
    """L, R and Q of one port versus frequency.

    Attributes
    ----------
    frequency : numpy.ndarray, shape (F,)
        Frequencies [Hz].
    impedance : numpy.ndarray, shape (F,), complex
        Open-circuit input impedance Z of the port [ohm] (Z_pp of the Z matrix).
    inductance : numpy.ndarray, shape (F,)
        L = Im Z / omega [H] (the effective inductance, negative below a series
        resonance), plus 1 / (omega^2 C) if a series capacitance C was taken out.
    resistance : numpy.ndarray, shape (F,)
        R = Re Z [ohm].
    quality_factor : numpy.ndarray, shape (F,)
        Q = omega L / Re Z (Im Z / Re Z without a capacitor taken out); NaN where
        Re Z <= 0.
    unphysical : numpy.ndarray, shape (F,), bool
        True where Re Z < 0 (the port would deliver power: a calibration artefact).
    resonance : float or None
        The first frequency where Im Z crosses zero [Hz], interpolated
        (see :func:`zero_crossings`); None if it does not cross in the band.
    port : int
        The 0-based port index.
    capacitance : float or None
        The series capacitance taken out of L and Q [F] (None: none).
    capacitance_fit : SeriesResonanceFit or None
        The fit that gave it (None if it was given or none was taken out).
    inductance_notes : tuple of str
        What ``inductance`` is (:func:`inductance_note`), as a 1-tuple.
    """

    frequency: np.ndarray
    impedance: np.ndarray
    inductance: np.ndarray
    resistance: np.ndarray
    quality_factor: np.ndarray
    unphysical: np.ndarray
    resonance: float | None
    port: int
    capacitance: float | None = None
    capacitance_fit: object = None
    inductance_notes: tuple = (EFFECTIVE_INDUCTANCE,)

    #: The quantities :func:`at_frequency` estimates.
    quantities = ("impedance", "inductance", "resistance", "quality_factor")

    @property
    def unphysical_frequency(self) -> np.ndarray:
        """The frequencies [Hz] where Re Z < 0."""
        return self.frequency[self.unphysical]


@dataclass(frozen=True, repr=False)
class SeriesResonanceFit(Display):
    """A series R-L-C fitted to one port, Z = R + j(omega L - 1/(omega C)).

    Attributes
    ----------
    inductance, capacitance, resistance : float
        L [H], C [F] and R [ohm].
    inductance_error, capacitance_error, resistance_error : float
        Their standard errors from the least-squares fit [H], [F], [ohm] (0 for exact
        data; NaN with fewer than 3 points).
    resonance : float
        1 / (2 pi sqrt(L C)) [Hz] (NaN if L C <= 0).
    residual : float
        Root-mean-square of abs(Z - Z_fit) over the points used [ohm].
    band : tuple of float
        The lowest and highest frequency used [Hz].
    n_points : int
        The number of points used.
    """

    inductance: float
    capacitance: float
    resistance: float
    inductance_error: float
    capacitance_error: float
    resistance_error: float
    resonance: float
    residual: float
    band: tuple[float, float]
    n_points: int


@dataclass(frozen=True, repr=False)
class TwoPortResult(Display):
    """Self and mutual impedances, M, k, Q and maximum efficiency of a two-port.

    Attributes
    ----------
    frequency : numpy.ndarray, shape (F,)
        Frequencies [Hz].
    z11, z22 : numpy.ndarray, shape (F,), complex
        Self-impedances [ohm].
    z12_measured, z21_measured : numpy.ndarray, shape (F,), complex
        The transfer impedances as measured [ohm].
    z21 : numpy.ndarray, shape (F,), complex
        The mutual impedance used, (Z12 + Z21) / 2 [ohm].
    asymmetry : numpy.ndarray, shape (F,)
        abs(Z12 - Z21) / max(abs(Z12), abs(Z21)), the relative non-reciprocity.
    l1, l2 : numpy.ndarray, shape (F,)
        Inductances [H]: Im Z_ii / omega (the effective inductance), plus
        1 / (omega^2 C_i), the coil's, if a series capacitance C_i was taken out (see
        :func:`two_port` and ``inductance_notes``).
    mutual : numpy.ndarray, shape (F,)
        M = Im Z21 / omega [H]; its sign (and that of k) follows the port orientation.
    coupling : numpy.ndarray, shape (F,)
        k = M / sqrt(L1 L2); NaN where L1 L2 <= 0.
    q1, q2 : numpy.ndarray, shape (F,)
        omega L_i / Re Z_ii (Im Z_ii / Re Z_ii without de-embedding); NaN where
        Re Z_ii <= 0.
    chi : numpy.ndarray, shape (F,)
        The figure of merit abs(Z21)^2 / (R11 R22 - R21^2) of the symmetrised matrix;
        NaN where masked.
    stability : numpy.ndarray, shape (F,)
        Rollett's K = (2 R11 R22 - Re(Z12 Z21)) / abs(Z12 Z21) of the measured matrix.
    efficiency : numpy.ndarray, shape (F,)
        Maximum efficiency over all loads, from
        :func:`~wptskin.circuit.max_efficiency_z` on the symmetrised matrix; NaN where
        masked.
    load : numpy.ndarray, shape (F,), complex
        The optimal load [ohm]; NaN where masked.
    chi_undefined : numpy.ndarray, shape (F,), bool
        R11 <= 0, R22 <= 0 or R11 R22 - R21^2 <= 0 (symmetrised matrix).
    not_passive : numpy.ndarray, shape (F,), bool
        The Hermitian part of the measured Z is not positive definite, or K <= 1.
    resonance1, resonance2 : float or None
        The first zero crossing of Im Z11 and Im Z22 [Hz] (see :func:`zero_crossings`);
        None if there is none in the band.
    capacitance : tuple of (float or None)
        The series capacitances de-embedded from each side [F] (None: not de-embedded).
    capacitance_fit : tuple of (SeriesResonanceFit or None)
        The fit that gave each side's capacitance (None: given, or none taken out).
    inductance_notes : tuple of str
        What ``l1`` and ``l2`` are (:func:`inductance_note`), for example
        ``("effective L = Im Z / omega (no capacitor fitted)", "coil L, series C of
        91.45 pF fitted out")``.
    """

    frequency: np.ndarray
    z11: np.ndarray
    z22: np.ndarray
    z12_measured: np.ndarray
    z21_measured: np.ndarray
    z21: np.ndarray
    asymmetry: np.ndarray
    l1: np.ndarray
    l2: np.ndarray
    mutual: np.ndarray
    coupling: np.ndarray
    q1: np.ndarray
    q2: np.ndarray
    chi: np.ndarray
    stability: np.ndarray
    efficiency: np.ndarray
    load: np.ndarray
    chi_undefined: np.ndarray
    not_passive: np.ndarray
    resonance1: float | None
    resonance2: float | None
    capacitance: tuple = (None, None)
    capacitance_fit: tuple = (None, None)
    inductance_notes: tuple = (EFFECTIVE_INDUCTANCE, EFFECTIVE_INDUCTANCE)

    #: The quantities :func:`at_frequency` estimates.
    quantities = ("z11", "z22", "z21", "z12_measured", "z21_measured", "asymmetry", "l1",
                  "l2", "mutual", "coupling", "q1", "q2", "chi", "efficiency", "load")

    @property
    def masked(self) -> np.ndarray:
        """Where efficiency and load are NaN, for either reason: shape (F,), bool."""
        return self.chi_undefined | self.not_passive

    @property
    def masked_frequency(self) -> np.ndarray:
        """The frequencies [Hz] where efficiency and load are masked."""
        return self.frequency[self.masked]


@dataclass(frozen=True, repr=False)
class PointEstimate(Display):
    """Values at one frequency from local polynomial least-squares fits.

    Attributes
    ----------
    frequency : float
        The frequency [Hz].
    values : dict of str to float or complex
        Each quantity at ``frequency``, in the unit of the result's attribute.
    errors : dict of str to float or complex
        The standard error of each value (the intercept's, from the fit's residual
        variance); complex for a complex quantity, its real and imaginary parts being the
        errors of the real and imaginary parts. NaN with too few unmasked points.
    n_points : dict of str to int
        The number of (unmasked) points fitted for each quantity.
    degree : int
        The polynomial degree.
    capacitance : tuple of (float or None)
        The series capacitance taken out of each port's L and Q [F] (None: none), as in
        the result.
    inductance_notes : tuple of str
        What each port's L is (the result's ``inductance_notes``).
    """

    frequency: float
    values: dict = field(default_factory=dict)
    errors: dict = field(default_factory=dict)
    n_points: dict = field(default_factory=dict)
    degree: int = 2
    capacitance: tuple = ()
    inductance_notes: tuple = ()

    def __getitem__(self, name: str):
        return self.values[name]


# ------------------------------------------------------------------ input


def network_arrays(data, name: str = "data") -> tuple[np.ndarray, np.ndarray]:
    """Return frequency (F,) [Hz] and z (F, N, N) [ohm] from a Measurement or Network.

    Raises
    ------
    InputError
        If ``data`` has no ``f`` and ``z`` of matching shapes.
    """
    net = getattr(data, "network", data)
    if not (hasattr(net, "f") and hasattr(net, "z")):
        raise InputError(f"`{name}` must be a Measurement or an skrf.Network (with `f` "
                         f"[Hz] and `z` [ohm]); got {type(data).__name__}.")
    freq = np.asarray(net.f, dtype=float).reshape(-1)
    z = np.asarray(net.z)
    if z.ndim != 3 or z.shape[0] != freq.size or z.shape[1] != z.shape[2]:
        raise InputError(f"`{name}` must have z of shape (F, N, N) with F = {freq.size}; "
                         f"got shape {z.shape}.")
    freq = _validate.frequencies(freq, f"{name}.f", positive=True)
    if freq.size > 1 and np.any(np.diff(freq) <= 0):
        raise InputError(f"`{name}.f` must be strictly increasing; got {freq.tolist()} Hz.")
    if not np.all(np.isfinite(z)):
        bad = int(np.argwhere(~np.all(np.isfinite(z), axis=(1, 2)))[0, 0])
        raise InputError(f"`{name}` must have finite Z (S = 1 somewhere gives an infinite "
                         f"Z); got {z[bad].tolist()} ohm at {freq[bad]:g} Hz.")
    return freq, z.astype(complex)


def _ratio(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """Return num / den where den > 0, NaN elsewhere (no warnings)."""
    return np.divide(num, den, out=np.full(np.shape(num), np.nan), where=den > 0)


def zero_crossings(frequency, reactance, direction: str = "both") -> np.ndarray:
    r"""Frequencies where a reactance crosses zero, interpolated.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Increasing frequencies [Hz].
    reactance : array_like, shape (F,)
        X(f) [ohm], for example Im Z11.
    direction : {"both", "rising", "falling"}, optional
        Which crossings: all (default), those where X rises through zero (series
        resonances, by Foster's reactance theorem) or falls through it (parallel
        resonances of a lossy port). An exact zero takes the direction of the sign
        change around it.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The crossings [Hz], increasing: points where X is exactly 0 and, between two
        points of opposite sign, the root of the line through (f^2, f X).

    Notes
    -----
    For a series L-C, omega X = omega^2 L - 1/C is linear in omega^2, so interpolating
    f X against f^2 gives its resonance exactly; for other reactances it is as good as
    linear interpolation.

    Examples
    --------
    >>> [float(x) for x in zero_crossings([1.0, 3.0], [-3.0, 5.0 / 3.0])]  # X = f - 4/f
    [2.0]
    >>> zero_crossings([1.0, 3.0], [-3.0, 5.0 / 3.0], direction="falling").size
    0
    """
    _validate.one_of(direction, ("both", "rising", "falling"), "direction")
    f = np.asarray(frequency, dtype=float)
    x = np.asarray(reactance, dtype=float)
    y, u = f * x, f**2
    sign = np.sign(x)
    zero = np.flatnonzero(sign == 0)
    # the sign before and after an exact zero (0 at the ends of the band)
    before = np.array([next((s for s in sign[j::-1] if s), 0.0) for j in zero])
    after = np.array([next((s for s in sign[j:] if s), 0.0) for j in zero])
    i = np.flatnonzero(sign[:-1] * sign[1:] < 0)
    if direction == "rising":  # a touch (the same sign either side) is neither
        zero = zero[(before <= 0) & (after >= 0) & (before != after)]
        i = i[sign[i] < 0]
    elif direction == "falling":
        zero = zero[(before >= 0) & (after <= 0) & (before != after)]
        i = i[sign[i] > 0]
    roots = list(f[zero])
    roots += list(np.sqrt(u[i] - y[i] * (u[i + 1] - u[i]) / (y[i + 1] - y[i])))
    return np.array(sorted(roots), dtype=float)


def _first_crossing(frequency, reactance) -> float | None:
    roots = zero_crossings(frequency, reactance)
    return float(roots[0]) if roots.size else None


# ------------------------------------------------------------------ one port


def one_port(data, port: int = 0, *, capacitance=None, window=0.1,
             fit_near=None) -> OnePortResult:
    r"""L, R and Q versus frequency at one port.

    Parameters
    ----------
    data : Measurement or skrf.Network
        The measurement (any number of ports; the others are open-circuited, as in Z).
    port : int, optional
        The 0-based port (default 0).
    capacitance : None, "none", "auto", "fit" or float, optional
        A series capacitance to take out of L and Q [F] (a value, or a string with its
        unit such as ``"948 pF"``), as for one side of :func:`two_port`. Default None:
        L = Im Z / omega, the effective inductance.
    window : float or (float, float), optional
        The ``window`` of :func:`series_resonance` for ``"auto"`` and ``"fit"``.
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
        If ``data`` is not a network, has non-finite Z, ``port`` is not one of its
        ports, or ``capacitance`` is invalid (see :func:`two_port`).

    Notes
    -----
    Z = R + j X with X = omega L, so L = X / omega and Q = X / R. Below a series
    resonance X < 0 and L is negative: it is then the effective inductance of the
    coil and capacitor together. With a series C taken out,
    L = (X + 1 / (omega C)) / omega and Q = omega L / R.

    Examples
    --------
    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> f = np.array([1e6, 2e6])
    >>> z = (0.1 + 2j * np.pi * f * 2.8e-6).reshape(-1, 1, 1)
    >>> res = one_port(SimpleNamespace(f=f, z=z))
    >>> [round(float(x) * 1e6, 12) for x in res.inductance]
    [2.8, 2.8]
    """
    freq, z = network_arrays(data)
    n = z.shape[1]
    if isinstance(port, bool) or not isinstance(port, (int, np.integer)) \
            or not 0 <= port < n:
        raise InputError(f"`port` must be a port index from 0 to {n - 1}; got {port!r}.")
    zp = z[:, port, port]
    omega = 2 * np.pi * freq
    r, x = zp.real, zp.imag
    raw = OnePortResult(frequency=freq, impedance=zp, inductance=x / omega, resistance=r,
                        quality_factor=_ratio(x, r), unphysical=r < 0,
                        resonance=_first_crossing(freq, x), port=int(port))
    setting = _setting(capacitance, "capacitance")
    if setting is None:
        return raw
    c, fit, note = _series_capacitance(setting, raw, window, "capacitance", fit_near)
    if c is None:
        return raw
    x = x + 1.0 / (omega * c)
    return dataclasses.replace(raw, inductance=x / omega, quality_factor=_ratio(x, r),
                               capacitance=c, capacitance_fit=fit, inductance_notes=(note,))


def series_resonance_fit(data, port: int = 0, window=None) -> SeriesResonanceFit:
    r"""Fit a series R-L-C, Z = R + j(omega L - 1/(omega C)), to one port.

    Parameters
    ----------
    data : Measurement, skrf.Network or OnePortResult
        The measurement (or a one-port result from :func:`one_port`).
    port : int, optional
        The 0-based port (default 0); ignored for a ``OnePortResult``.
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
        If ``window`` is invalid, leaves fewer than 2 points, or is relative while Im Z
        does not cross zero; if the fit gives a non-positive 1/C.

    Notes
    -----
    The model is linear in R, L and D = 1/C: Re Z = R and
    Im Z = omega L - D / omega, so the two parts are fitted by ordinary least squares
    (the columns scaled for conditioning). With n points and p parameters the residual
    variance is s^2 = SSR / (n - p) and the covariance s^2 (A^T A)^{-1}; the error of C is
    propagated as sigma_C = sigma_D / D^2.
    """
    res = data if isinstance(data, OnePortResult) else one_port(data, port)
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
        raise InputError(f"`data` must have a series capacitance (1/C > 0) in the band; "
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


def series_resonance(data, port: int = 0, window=0.1,
                     tolerance: float = SERIES_FIT_TOLERANCE) -> SeriesResonanceFit | None:
    r"""The port's series resonance, if it has one: a coil tuned by a series capacitor.

    Parameters
    ----------
    data : Measurement, skrf.Network or OnePortResult
        The measurement (or a one-port result from :func:`one_port`).
    port : int, optional
        The 0-based port (default 0); ignored for a ``OnePortResult``.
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
        If ``window`` or ``tolerance`` is invalid.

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
    >>> from types import SimpleNamespace
    >>> f = np.linspace(1e6, 15e6, 281)
    >>> w = 2 * np.pi * f
    >>> coil = 0.5 + 1j * w * 3e-6                        # no capacitor: no resonance
    >>> series_resonance(SimpleNamespace(f=f, z=coil.reshape(-1, 1, 1))) is None
    True
    >>> tuned = coil - 1j / (w * 100e-12)                 # 3 uH with 100 pF: 9.19 MHz
    >>> fit = series_resonance(SimpleNamespace(f=f, z=tuned.reshape(-1, 1, 1)))
    >>> round(fit.capacitance * 1e12, 9), round(fit.resonance / 1e6, 3)
    (100.0, 9.189)
    """
    res = data if isinstance(data, OnePortResult) else one_port(data, port)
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
            fit = series_resonance_fit(res, window=(lo, hi))
        except InputError:  # 1/C <= 0: not a series capacitor
            continue
        if fit.inductance > 0 and lo <= fit.resonance <= hi and (
                fit.residual <= tol * _rms(x[use])):
            return fit
    return None


def _band(window) -> tuple[float, float]:
    band = _validate.finite_array(window, "window", "(2,)", 1, 2, "frequency")
    if not band[0] < band[1]:
        raise InputError(f"`window` must be (f_low, f_high) with f_low < f_high [Hz]; "
                         f"got {band.tolist()} Hz.")
    return float(band[0]), float(band[1])


# ------------------------------------------------------------------ two ports


#: The words a capacitance setting may be, besides a capacitance.
CAPACITANCE_WORDS = ("none", "auto", "fit")


def _setting(value, name: str):
    """One port's setting: None (none), "auto", "fit", or a capacitance [F]."""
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


def _series_capacitance(setting, res: OnePortResult, window, name: str,
                        fit_near=None) -> tuple:
    """The capacitance [F] (or None), its fit (or None) and the L note of a setting."""
    if not isinstance(setting, str):
        return setting, None, inductance_note(setting, fitted=False)
    fit = series_resonance(res, window=window)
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
        fit = series_resonance_fit(res, window=band)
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


def _capacitances(capacitance, data, window, fit_near=None) -> tuple:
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
        setting = _setting(value, name)
        got.append((None, None, EFFECTIVE_INDUCTANCE) if setting is None else
                   _series_capacitance(setting, one_port(data, side), window, name, fit_near))
    return tuple(zip(*got, strict=True))


def two_port(data, *, capacitance=None, window=0.1, fit_near=None) -> TwoPortResult:
    r"""Self and mutual impedances, M, k, Q and maximum efficiency versus frequency.

    Parameters
    ----------
    data : Measurement or skrf.Network
        A two-port measurement, port 1 the transmitter and port 2 the receiver.
    capacitance : None, str or (C1, C2), optional
        The series capacitance to take out of L and Q of each side: a value [F] (or a
        string with its unit, ``"948 pF"``); None or ``"none"`` (take none out);
        ``"auto"`` (the capacitance of :func:`series_resonance` if that side has a
        series resonance, else none); ``"fit"`` (the same, but an error where there is
        none, unless ``window`` is a band or ``fit_near`` is given: then the series
        R-L-C fitted over that band, with a warning if its resonance lies where the data
        show none). One word applies to both sides. Default None: L = Im Z_ii / omega,
        the effective inductance, negative below a series resonance. Efficiency, load,
        chi and M are not affected; ``inductance_notes`` says what each side's L is.
    window : float or (float, float), optional
        The ``window`` of :func:`series_resonance` for ``"auto"`` and ``"fit"`` (default
        0.1: 10 % either side of each rising zero crossing of Im Z_ii).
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
        If ``data`` is not a two-port network, has non-finite Z, or ``capacitance`` is
        invalid or ``"fit"`` at a side without a series resonance (``window`` a float
        and no ``fit_near``).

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
    freq, z = network_arrays(data)
    if z.shape[1] != 2:
        raise InputError(f"`data` must be a two-port network; got {z.shape[1]} port(s).")
    caps, fits, notes = _capacitances(capacitance, data, window, fit_near)
    omega = 2 * np.pi * freq
    z11, z22, z12, z21 = z[:, 0, 0], z[:, 1, 1], z[:, 0, 1], z[:, 1, 0]
    zm = (z12 + z21) / 2
    scale = np.maximum(np.abs(z12), np.abs(z21))
    asym = _ratio(np.abs(z12 - z21), scale)
    asym = np.where(scale > 0, asym, 0.0)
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
    q1, q2 = _ratio(omega * l1, r11), _ratio(omega * l2, r22)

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
        asymmetry=asym, l1=l1, l2=l2, mutual=mutual, coupling=coupling, q1=q1, q2=q2,
        chi=chi, stability=stability, efficiency=eta, load=load,
        chi_undefined=chi_undefined, not_passive=not_passive,
        resonance1=_first_crossing(freq, z11.imag),
        resonance2=_first_crossing(freq, z22.imag), capacitance=caps,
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
