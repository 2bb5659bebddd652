r"""Impedance data in: checked arrays, reactance zero crossings, a port's effective L, R, Q.

Impedance data are a frequency (F,) [Hz] and a matrix z (F, N, N) [ohm] in scikit-rf's
axis order; a measurement ``m`` (:func:`~wptskin.iotools.read_touchstone`) holds them as
``m.frequency`` and ``m.network.z``. :func:`impedance_arrays` checks a pair of arrays
with the one message template of the extraction functions. :func:`effective_one_port`
gives one port's L = Im Z / omega [H], R = Re Z [ohm] and Q = Im Z / Re Z with no
capacitor taken out (the extraction of :mod:`wptskin.measure.extract` and the fits of
:mod:`wptskin.measure.resonance` start from it), and :func:`zero_crossings` the
frequencies where a reactance crosses zero.
"""

from __future__ import annotations

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.measure.results import OnePortResult

__all__ = ["impedance_arrays", "effective_one_port", "quality_factor", "zero_crossings",
           "first_zero_crossing"]


def impedance_arrays(frequency, z, ports: int | None = None,
                     names: tuple[str, str] = ("frequency", "z")
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Return frequency (F,) [Hz] and z (F, N, N) [ohm], checked, z complex.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Strictly increasing positive frequencies [Hz].
    z : array_like, shape (F, N, N)
        The impedance matrix at each frequency [ohm], in scikit-rf's axis order.
    ports : int, optional
        The number of ports N that ``z`` must have (default None: any).
    names : (str, str), optional
        The names of ``frequency`` and ``z`` in error messages.

    Returns
    -------
    frequency : numpy.ndarray, shape (F,)
        The frequencies [Hz], float.
    z : numpy.ndarray, shape (F, N, N), complex
        The impedance matrices [ohm].

    Raises
    ------
    InputError
        If ``frequency`` is not a strictly increasing array of positive frequencies of
        shape (F,), or ``z`` is not finite or not of shape (F, N, N) (N = ``ports`` if
        given).
    """
    f_name, z_name = names
    freq = _validate.frequencies(frequency, f_name, positive=True)
    if freq.ndim != 1:
        raise InputError(f"`{f_name}` must have shape (F,); got shape {freq.shape}.")
    z = np.asarray(z)
    n = "N" if ports is None else ports
    if z.ndim != 3 or z.shape[0] != freq.size or z.shape[1] != z.shape[2] or (
            ports is not None and z.shape[1] != ports):
        raise InputError(f"`{z_name}` must have shape (F, {n}, {n}) with F = {freq.size}, "
                         f"one matrix per frequency; got shape {z.shape}.")
    if freq.size > 1 and np.any(np.diff(freq) <= 0):
        raise InputError(f"`{f_name}` must be strictly increasing; got {freq.tolist()} Hz.")
    if not np.all(np.isfinite(z)):
        bad = int(np.argwhere(~np.all(np.isfinite(z), axis=(1, 2)))[0, 0])
        raise InputError(f"`{z_name}` must be finite (S = 1 somewhere gives an infinite "
                         f"Z); got {z[bad].tolist()} ohm at {freq[bad]:g} Hz.")
    return freq, z.astype(complex)


def quality_factor(reactance: np.ndarray, resistance: np.ndarray) -> np.ndarray:
    """Return Q = X / R where R > 0, NaN elsewhere (no warnings).

    ``reactance`` X [ohm] (omega L, with any series capacitor taken out) and
    ``resistance`` R [ohm] are arrays of one shape; so is Q [1].
    """
    return np.divide(reactance, resistance, out=np.full(np.shape(reactance), np.nan),
                     where=resistance > 0)


def effective_one_port(frequency, z, port: int = 0) -> OnePortResult:
    r"""L, R and Q of one port with no capacitor taken out: L = Im Z / omega.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Strictly increasing positive frequencies [Hz].
    z : array_like, shape (F, N, N)
        The impedance matrix [ohm] (the other ports open-circuited, as in Z).
    port : int, optional
        The 0-based port (default 0).

    Returns
    -------
    OnePortResult
        Frequency [Hz], Z_pp [ohm], the effective L = Im Z_pp / omega [H], R = Re Z_pp
        [ohm], Q = Im Z_pp / Re Z_pp (NaN where Re Z_pp <= 0), the mask of points with
        Re Z_pp < 0 and the first zero crossing of Im Z_pp [Hz]; no capacitance.

    Raises
    ------
    InputError
        If the arrays are invalid (see :func:`impedance_arrays`) or ``port`` is not one
        of the ports.
    """
    freq, z = impedance_arrays(frequency, z)
    n = z.shape[1]
    if isinstance(port, bool) or not isinstance(port, (int, np.integer)) \
            or not 0 <= port < n:
        raise InputError(f"`port` must be a port index from 0 to {n - 1}; got {port!r}.")
    zp = z[:, port, port]
    omega = 2 * np.pi * freq
    r, x = zp.real, zp.imag
    return OnePortResult(frequency=freq, impedance=zp, inductance=x / omega, resistance=r,
                         quality_factor=quality_factor(x, r), unphysical=r < 0,
                         resonance=first_zero_crossing(freq, x), port=int(port))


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


def first_zero_crossing(frequency, reactance) -> float | None:
    """Return the lowest frequency where a reactance crosses zero [Hz], or None.

    ``frequency`` (F,) [Hz] and ``reactance`` (F,) [ohm] are as for
    :func:`zero_crossings`; None if the reactance does not cross zero in the band.
    """
    roots = zero_crossings(frequency, reactance)
    return float(roots[0]) if roots.size else None
