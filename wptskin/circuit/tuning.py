"""Tuning capacitors: resonance, the four classic topologies, standard values, the band.

The capacitances here make the coils resonate at a frequency f; the two-port they form
with the coils is evaluated by :mod:`wptskin.circuit.twoport`. Standard part values come
from the IEC 60063 E series, :data:`ISM_BANDS` lists the ISM bands of the ITU Radio
Regulations (:func:`ism_band` finds the one holding a frequency), and :func:`band_check`
tests a response over a band.

Examples
--------
>>> c = series_capacitance(2.5e-6, 6.78e6)
>>> round(c * 1e12, 2)  # [pF]
220.41
>>> round_to_e_series(c, "E24").value
2.2e-10
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

import numpy as np

from wptskin import _validate
from wptskin.circuit._checks import two_port
from wptskin.circuit.twoport import Compensation
from wptskin.errors import InputError, WptskinWarning, renamed_parameter

__all__ = ["ISM_BAND", "ISM_BANDS", "IsmBand", "ism_band", "nearest_ism_band", "TOPOLOGIES",
           "E_SERIES", "CapacitorPair", "StandardCapacitance",
           "BandCheck", "series_capacitance", "parallel_capacitance",
           "topology_capacitances", "compensate", "e_series", "round_to_e_series",
           "band_check"]

#: The 6.78 MHz ISM band (ITU-R Radio Regulations, 5.138; the AirFuel Resonant band) [Hz].
ISM_BAND = (6.765e6, 6.795e6)


class IsmBand(NamedTuple):
    """A band designated for industrial, scientific and medical (ISM) applications."""

    #: Lower and upper edge [Hz].
    low: float
    high: float
    #: Centre frequency [Hz].
    centre: float
    #: Where the ITU Radio Regulations designate it, and any regional restriction.
    where: str


#: The ISM bands of the ITU Radio Regulations (Article 5, footnotes 5.138 and 5.150),
#: lowest first [Hz]. 5.138 bands are subject to special authorisation by the
#: administration concerned; 5.150 bands are designated world-wide (or per region).
ISM_BANDS = (
    IsmBand(6.765e6, 6.795e6, 6.78e6, "RR 5.138"),
    IsmBand(13.553e6, 13.567e6, 13.56e6, "RR 5.150"),
    IsmBand(26.957e6, 27.283e6, 27.12e6, "RR 5.150"),
    IsmBand(40.66e6, 40.70e6, 40.68e6, "RR 5.150"),
    IsmBand(433.05e6, 434.79e6, 433.92e6, "RR 5.138, Region 1"),
    IsmBand(902e6, 928e6, 915e6, "RR 5.150, Region 2"),
    IsmBand(2.4e9, 2.5e9, 2.45e9, "RR 5.150"),
    IsmBand(5.725e9, 5.875e9, 5.8e9, "RR 5.150"),
    IsmBand(24.0e9, 24.25e9, 24.125e9, "RR 5.150"),
    IsmBand(61.0e9, 61.5e9, 61.25e9, "RR 5.138"),
    IsmBand(122e9, 123e9, 122.5e9, "RR 5.138"),
    IsmBand(244e9, 246e9, 245e9, "RR 5.138"),
)


def ism_band(frequency) -> IsmBand | None:
    """The ISM band that holds ``frequency``, or None.

    Parameters
    ----------
    frequency : float or str or pint.Quantity
        Frequency [Hz].

    Returns
    -------
    IsmBand or None
        The band of :data:`ISM_BANDS` with ``low <= frequency <= high``.

    Examples
    --------
    >>> ism_band(13.56e6).low, ism_band("27.12 MHz").where
    (13553000.0, 'RR 5.150')
    >>> ism_band(10e6) is None
    True
    """
    f = _validate.positive(frequency, "frequency", "frequency")
    return next((b for b in ISM_BANDS if b.low <= f <= b.high), None)


def nearest_ism_band(frequency) -> IsmBand:
    """The ISM band whose centre is nearest to ``frequency`` on a log scale.

    >>> nearest_ism_band(10e6).centre
    13560000.0
    """
    f = _validate.positive(frequency, "frequency", "frequency")
    return min(ISM_BANDS, key=lambda b: abs(np.log(b.centre / f)))

#: Primary-secondary compensation topologies: S = series, P = parallel capacitor.
TOPOLOGIES = ("SS", "SP", "PS", "PP")

#: The E series of IEC 60063 that :func:`round_to_e_series` knows.
E_SERIES = ("E6", "E12", "E24", "E48", "E96")

#: E24 in IEC 60063, as integers of two digits. It is not the geometric series
#: 10^(i/24) rounded to two digits: 2.7, 3.0, 3.3, 3.6, 3.9, 4.3 and 4.7 are 0.1 above
#: it, 8.2 is 0.1 below.
#: E12 and E6 are every second and every fourth value.
_E24 = (10, 11, 12, 13, 15, 16, 18, 20, 22, 24, 27, 30,
        33, 36, 39, 43, 47, 51, 56, 62, 68, 75, 82, 91)

#: Parts of a parallel pair are at least this fraction of the target capacitance (the
#: smallest chip capacitors and their tolerances make smaller trimming parts pointless).
PAIR_MIN_FRACTION = 0.01

#: Fewer grid points than this inside the band draw a warning from :func:`band_check`.
MIN_BAND_POINTS = 3


class CapacitorPair(NamedTuple):
    """Primary (TX) and secondary (RX) capacitance [F]."""

    tx: float | np.ndarray
    rx: float | np.ndarray


class StandardCapacitance(NamedTuple):
    """A capacitance made of standard parts, and what the rounding changes."""

    #: The capacitance of the part(s) [F].
    value: float | np.ndarray
    #: The part values, shape (..., 1), or (..., 2) for a parallel pair, larger first [F].
    parts: np.ndarray
    #: value / target - 1 [1].
    relative_error: float | np.ndarray
    #: Relative shift of the resonant frequency, sqrt(target / value) - 1 [1].
    relative_frequency_shift: float | np.ndarray


class BandCheck(NamedTuple):
    """The worst value of a response in a band and whether a requirement holds there."""

    #: The response where it is closest to (or furthest beyond) its limit.
    worst: float
    #: The frequency of ``worst`` [Hz].
    worst_frequency: float
    #: Whether the requirement holds over the whole band.
    passed: bool
    #: Distance of ``worst`` inside its limit (negative: violated), in the response's unit.
    margin: float


def series_capacitance(inductance, frequency) -> float | np.ndarray:
    """Capacitance in series with an inductance that resonates at ``frequency`` [F].

    Parameters
    ----------
    inductance : float or array_like
        Inductance L [H], > 0.
    frequency : float or array_like
        Resonant frequency f [Hz], > 0; broadcasts against ``inductance``.

    Returns
    -------
    float or ndarray
        C = 1 / (omega^2 L), omega = 2 pi f [F].

    Notes
    -----
    The reactance of the loop, omega L - 1 / (omega C), vanishes at f whatever the
    series resistance.

    Examples
    --------
    >>> round(series_capacitance("2.5 uH", "6.78 MHz") * 1e12, 3)  # [pF]
    220.415
    """
    inductance = _validate.positive_values(inductance, "inductance", "inductance")
    omega = 2 * np.pi * _validate.positive_values(frequency, "frequency", "frequency")
    return 1 / (omega**2 * inductance)


def parallel_capacitance(inductance, frequency, resistance=0.0) -> float | np.ndarray:
    """Capacitance across a coil that makes the tank's impedance real at ``frequency`` [F].

    Parameters
    ----------
    inductance : float or array_like
        Inductance L of the coil [H], > 0.
    frequency : float or array_like
        Frequency f [Hz], > 0.
    resistance : float or array_like, optional
        Series resistance R of the coil [ohm], >= 0 (default 0).

    Returns
    -------
    float or ndarray
        C = L / (R^2 + omega^2 L^2) [F]; 1 / (omega^2 L) for a lossless coil.

    Notes
    -----
    The admittance j omega C + 1 / (R + j omega L) is real when
    omega C = omega L / (R^2 + omega^2 L^2). This zero-phase frequency lies slightly
    below the frequency of maximum tank impedance; both tend to 1 / (2 pi sqrt(L C)) as
    Q = omega L / R grows (the relative difference is of order 1 / Q^2).

    Examples
    --------
    >>> round(parallel_capacitance(2.5e-6, 6.78e6, resistance=1.5) * 1e12, 3)  # [pF]
    220.371
    """
    inductance = _validate.positive_values(inductance, "inductance", "inductance")
    omega = 2 * np.pi * _validate.positive_values(frequency, "frequency", "frequency")
    resistance = _validate.non_negative_values(resistance, "resistance", "resistance")
    return inductance / (resistance**2 + (omega * inductance) ** 2)


@renamed_parameter("mutual", "mutual_inductance")  # the old name, kept one release
def topology_capacitances(l_tx, l_rx, mutual_inductance, frequency, topology,
                          load_resistance=None) -> CapacitorPair:
    """Primary and secondary capacitance of the SS, SP, PS and PP topologies [F].

    Parameters
    ----------
    l_tx, l_rx : float or array_like
        Self-inductance of the TX (primary) and RX (secondary) coil [H], > 0.
    mutual_inductance : float or array_like
        Mutual inductance M [H], M^2 < L_TX L_RX (its sign does not matter). The old
        keyword ``mutual`` is accepted one more release, with a DeprecationWarning.
    frequency : float or array_like
        Operating frequency f [Hz], > 0.
    topology : {"SS", "SP", "PS", "PP"}
        Primary then secondary capacitor: S in series, P in parallel.
    load_resistance : float or array_like, optional
        The (AC) load resistance R_L [ohm], > 0; needed by PS and PP, whose primary
        capacitance depends on it. SS and SP do not use it.

    Returns
    -------
    CapacitorPair
        ``tx`` and ``rx`` capacitance [F].

    Notes
    -----
    As in Wang, Covic and Stielau (2004), the secondary resonates its own
    self-inductance at f, C_RX = 1 / (omega^2 L_RX), in both S and P secondaries, and
    the primary capacitance makes the input impedance real at f. With omega = 2 pi f,
    L_1 = L_TX, L_2 = L_RX, R = R_L, the reflected impedance is omega^2 M^2 / R for a
    series secondary and M^2 R / L_2^2 - j omega M^2 / L_2 for a parallel one, so

    - SS: C_TX = 1 / (omega^2 L_1);
    - SP: C_TX = 1 / (omega^2 (L_1 - M^2 / L_2));
    - PS: C_TX = L_1 / (omega^2 L_1^2 + omega^4 M^4 / R^2);
    - PP: C_TX = L' / ((M^2 R / L_2^2)^2 + omega^2 L'^2),  L' = L_1 - M^2 / L_2.

    Assumptions: lossless capacitors and coils (R_TX = R_RX = 0), a resistive load, and
    M and L taken at f. SS stays exact with coil resistances and any load. SP is
    load-independent only for a lossless secondary; R_RX leaves a small input phase,
    below R_RX / (omega L_2) (0.005 rad for the paper's coils at R_L = 100 ohm). PS and
    PP are exact only at the load they were computed for, and their parallel primary
    sees R_TX and R_RX as well as the reflected load, which the formulas leave out: for
    the paper's coils (1.5 and 0.7 ohm) the PS input phase is 0.02 rad at R_L = 10 ohm
    but 0.38 rad (22 degrees) at 1 ohm. The input impedance can also be real at other
    frequencies (bifurcation) when the secondary Q is large compared with the primary's.

    References
    ----------
    C.-S. Wang, G. A. Covic, O. H. Stielau, "Power transfer capability and bifurcation
    phenomena of loosely coupled inductive power transfer systems", IEEE Trans. Ind.
    Electron. 51 (2004) 148-157.

    Examples
    --------
    The paper's coils (2.5 and 2.1 uH, M = 0.17 uH) at 6.78 MHz [pF]:

    >>> for t in TOPOLOGIES:
    ...     c = topology_capacitances(2.5e-6, 2.1e-6, 0.17e-6, 6.78e6, t, load_resistance=10)
    ...     print(t, round(c.tx * 1e12, 1), round(c.rx * 1e12, 1))
    SS 220.4 262.4
    SP 221.6 262.4
    PS 219.9 262.4
    PP 221.6 262.4
    """
    topology = _validate.one_of(topology, TOPOLOGIES, "topology")
    l1 = _validate.positive_values(l_tx, "l_tx", "inductance")
    l2 = _validate.positive_values(l_rx, "l_rx", "inductance")
    m = _validate.finite_values(mutual_inductance, "mutual_inductance", "inductance")
    if np.any(m**2 >= l1 * l2):
        raise InputError("`mutual_inductance` must be finite with M^2 < l_tx l_rx (|k| < 1) "
                         f"[H]; got {m!r}.")
    omega = 2 * np.pi * _validate.positive_values(frequency, "frequency", "frequency")
    c_rx = 1 / (omega**2 * l2)
    if topology == "SS":
        return CapacitorPair(1 / (omega**2 * l1), c_rx)
    leakage = l1 - m**2 / l2
    if topology == "SP":
        return CapacitorPair(1 / (omega**2 * leakage), c_rx)
    if load_resistance is None:
        raise InputError(f"`load_resistance` must be given for the {topology} topology, "
                         "whose primary capacitance depends on the load [ohm]; got None.")
    r = _validate.positive_values(load_resistance, "load_resistance", "resistance")
    if topology == "PS":
        return CapacitorPair(l1 / ((omega * l1) ** 2 + (omega**2 * m**2 / r) ** 2), c_rx)
    return CapacitorPair(leakage / ((m**2 * r / l2**2) ** 2 + (omega * leakage) ** 2), c_rx)


def compensate(z, frequency, topology, load_resistance=None) -> tuple[Compensation,
                                                                       Compensation]:
    """TX and RX capacitors of a topology for the coils ``z``, ready for the two-port.

    Parameters
    ----------
    z : array_like, shape (..., 2, 2)
        Impedance matrix of the coils (TX is port 1) at ``frequency`` [ohm].
    frequency : float or array_like
        Operating frequency [Hz], > 0, broadcasting against the leading axes of ``z``.
    topology : {"SS", "SP", "PS", "PP"}
        Primary then secondary capacitor: S in series, P in parallel.
    load_resistance : float or array_like, optional
        The AC load resistance [ohm]; needed by PS and PP.

    Returns
    -------
    (Compensation, Compensation)
        The TX and RX capacitor (lossless), from :func:`topology_capacitances` with
        L_TX = Im(z_11) / omega, L_RX = Im(z_22) / omega and M = Im(z_12) / omega.

    Examples
    --------
    >>> import numpy as np
    >>> from wptskin.circuit.twoport import input_impedance
    >>> w = 2 * np.pi * 6.78e6
    >>> z = np.array([[1.5 + 1j * w * 2.5e-6, 1j * w * 0.17e-6],
    ...               [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
    >>> tx, rx = compensate(z, 6.78e6, "SS")
    >>> tx.topology, round(tx.capacitance * 1e12, 1)
    ('series', 220.4)
    >>> np.round(input_impedance(z, 6.78e6, 10.0, tx, rx), 3)
    np.complex128(6.402-0j)
    """
    z = two_port(z)
    omega = 2 * np.pi * _validate.positive_values(frequency, "frequency", "frequency")
    inductance = z.imag / np.asarray(omega)[..., None, None]
    caps = topology_capacitances(inductance[..., 0, 0], inductance[..., 1, 1],
                                 inductance[..., 0, 1], frequency, topology, load_resistance)
    kinds = {"S": "series", "P": "parallel"}
    return (Compensation(kinds[topology[0]], capacitance=caps.tx),
            Compensation(kinds[topology[1]], capacitance=caps.rx))


def e_series(series="E24") -> np.ndarray:
    """The values of an IEC 60063 E series in one decade, [1, 10).

    Parameters
    ----------
    series : {"E6", "E12", "E24", "E48", "E96"}
        The series; its number is the count of values per decade.

    Returns
    -------
    ndarray, shape (n,)
        The values in increasing order, e.g. 1.0, 1.5, 2.2, 3.3, 4.7, 6.8 for E6.

    Notes
    -----
    E6, E12 and E24 are the standard's two-digit list (E12 and E6 take every second and
    fourth E24 value). E48 and E96 are the three-digit lists, which equal the geometric
    series 10^(i/n) rounded to three significant digits (IEC 60063; only E192 has an
    exception, 9.20).

    Examples
    --------
    >>> e_series("E6")
    array([1. , 1.5, 2.2, 3.3, 4.7, 6.8])
    >>> e_series("E96")[:4]
    array([1.  , 1.02, 1.05, 1.07])
    """
    mantissas, digits = _series_integers(series)
    return mantissas / 10.0 ** (digits - 1)


def round_to_e_series(capacitance, series="E24", *, pair=False) -> StandardCapacitance:
    """The nearest standard capacitance, or the best pair of standard parts in parallel.

    Parameters
    ----------
    capacitance : float or array_like
        The wanted capacitance [F], > 0 (strings with units are accepted).
    series : {"E6", "E12", "E24", "E48", "E96"}, optional
        The E series of the parts (default E24).
    pair : bool, optional
        Combine two parts in parallel, each at least ``PAIR_MIN_FRACTION`` (1 %) of the
        target (default False: a single part).

    Returns
    -------
    StandardCapacitance
        ``value`` [F], ``parts`` [F], ``relative_error`` and ``relative_frequency_shift``.

    Notes
    -----
    "Nearest" minimises |value - C|, i.e. the relative error against the target (ties go
    to the smaller value). The resonant frequency 1 / (2 pi sqrt(L C)) then moves by
    sqrt(C / value) - 1, about minus half the relative error. For the pair, all pairs of
    parts of the series of at least 1 % of C are tried; among equally good pairs the
    one with the smallest second part wins. A pair always has two parts, so it can be
    worse than one part that happens to be near C; its error is at most a quarter of the
    largest step of the series (12.5 % for E6, 2.5 % for E24, 0.6 % for E96).

    Examples
    --------
    >>> r = round_to_e_series(235e-12, "E24")
    >>> r.value, round(float(r.relative_error), 4)
    (2.4e-10, 0.0213)
    >>> r = round_to_e_series(235e-12, "E24", pair=True)
    >>> r.parts.tolist(), round(float(r.relative_error), 12)
    ([2.2e-10, 1.5e-11], 0.0)
    """
    target = _validate.positive_values(capacitance, "capacitance", "capacitance")
    series = _validate.one_of(series, E_SERIES, "series")
    if pair:
        parts = np.array([_best_pair(c, series) for c in np.ravel(target)])
        parts = parts.reshape(np.shape(target) + (2,))
    else:
        parts = _nearest_standard(target, series)[..., None]
    value = parts.sum(axis=-1) if pair else parts[..., 0]
    if np.ndim(target) == 0:
        value = float(value)
    return StandardCapacitance(value=value, parts=parts, relative_error=value / target - 1,
                               relative_frequency_shift=np.sqrt(target / value) - 1)


def band_check(frequency, response, *, lower=None, upper=None,
               band=ISM_BAND) -> BandCheck:
    """The worst value of a response in a frequency band, and whether it meets a limit.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Frequency grid [Hz], strictly increasing, covering ``band``.
    response : array_like, shape (F,)
        A real response on the grid, e.g. an efficiency from
        :func:`wptskin.circuit.twoport.efficiency_at_load`, or ``np.abs(np.angle(z_in))``
        [rad] of an input impedance.
    lower, upper : float, optional
        The requirement ``lower <= response <= upper``; at least one must be given.
    band : (float, float), optional
        The band [Hz] (default :data:`ISM_BAND`, 6.765-6.795 MHz).

    Returns
    -------
    BandCheck
        ``worst`` (the value with the least margin), ``worst_frequency`` [Hz],
        ``passed`` and ``margin`` (min(response - lower, upper - response) at the worst
        point; negative if the requirement fails).

    Warns
    -----
    WptskinWarning
        If fewer than ``MIN_BAND_POINTS`` (3) grid points fall in the band: a coarse grid
        can miss a dip.

    Notes
    -----
    The response is taken at the grid points inside the band and, linearly
    interpolated, at the two band edges, so that a grid not aligned with the band still
    sees its edges, where a resonant response is usually worst.

    Examples
    --------
    Efficiency within 2 % (relative) of its peak over the band:

    >>> import numpy as np
    >>> f = np.linspace(6.70e6, 6.86e6, 161)
    >>> eta = 0.8 - 2e-13 * (f - 6.78e6) ** 2  # a synthetic resonance peak
    >>> check = band_check(f, eta, lower=0.98 * eta.max())
    >>> check.passed, round(check.worst, 5), check.worst_frequency
    (True, 0.79996, 6765000.0)
    """
    freq = _validate.finite_array(frequency, "frequency", "(F,)", 1, dimension="frequency")
    values = _real_response(response, freq.shape)
    low, high = _band(band, freq)
    if lower is None and upper is None:
        raise InputError("`lower` or `upper` must be given (the requirement); got neither.")
    inside = (freq >= low) & (freq <= high)
    if np.count_nonzero(inside) < MIN_BAND_POINTS:
        warnings.warn(f"only {np.count_nonzero(inside)} grid points fall in the band "
                      f"{low:g}-{high:g} Hz; a coarse grid can miss a dip.", WptskinWarning,
                      stacklevel=2)
    f_band = np.concatenate(([low], freq[inside], [high]))
    r_band = np.concatenate(([np.interp(low, freq, values)], values[inside],
                             [np.interp(high, freq, values)]))
    margins = np.full(r_band.shape, np.inf)
    if lower is not None:
        margins = np.minimum(margins, r_band - float(lower))
    if upper is not None:
        margins = np.minimum(margins, float(upper) - r_band)
    worst = int(np.argmin(margins))
    return BandCheck(worst=float(r_band[worst]), worst_frequency=float(f_band[worst]),
                     passed=bool(margins[worst] >= 0), margin=float(margins[worst]))


# --- helpers ------------------------------------------------------------------------------

def _series_integers(series) -> tuple[np.ndarray, int]:
    """The series as integer mantissas (10..91 or 100..976) and their digit count."""
    n = int(_validate.one_of(series, E_SERIES, "series")[1:])
    if n <= 24:
        return np.array(_E24[:: 24 // n], dtype=float), 2
    return np.round(100 * 10 ** (np.arange(n) / n)), 3


def _nearest_standard(c, series) -> np.ndarray:
    """The standard value nearest to each ``c`` (> 0), in the unit of ``c``."""
    mantissas, digits = _series_integers(series)
    exponent = np.floor(np.log10(c)).astype(int) - (digits - 1)
    scaled = _times_power_of_ten(c, -exponent)  # in [10^(d-1), 10^d), up to rounding
    # The decade's values, with the last of the decade below and the first above.
    table = np.concatenate(([mantissas[-1] / 10], mantissas, [10 * mantissas[0]]))
    integers = np.concatenate(([mantissas[-1]], mantissas, [mantissas[0]]))
    offset = np.concatenate(([-1], np.zeros(len(mantissas), int), [1]))
    above = np.clip(np.searchsorted(table, scaled), 1, len(table) - 1)
    index = np.where(table[above] - scaled < scaled - table[above - 1], above, above - 1)
    return _times_power_of_ten(integers[index], exponent + offset[index])


def _times_power_of_ten(x, n):
    """Return x 10^n, correctly rounded for integers x and |n| <= 22 (10^|n| is exact)."""
    n = np.asarray(n)
    return np.where(n >= 0, x * 10.0 ** np.abs(n), x / 10.0 ** np.abs(n))


def _best_pair(c: float, series: str) -> tuple[float, float]:
    """The two standard parts, larger first, whose sum is nearest to ``c``."""
    mantissas, digits = _series_integers(series)
    smallest = PAIR_MIN_FRACTION * c
    # A part of 2 C or more leaves an error of at least C: never the best pair.
    decades = np.arange(np.floor(np.log10(smallest)), np.floor(np.log10(2 * c)) + 1,
                        dtype=int)
    parts = np.concatenate([_times_power_of_ten(mantissas, d - (digits - 1))
                            for d in decades])
    parts = parts[(parts >= smallest) & (parts < 2 * c)]
    larger, smaller = np.meshgrid(parts, parts, indexing="ij")
    keep = np.tril(np.ones(larger.shape, bool))  # larger >= smaller
    error = np.abs(larger[keep] + smaller[keep] - c)
    best = np.lexsort((-larger[keep], error))[0]  # among equals, the smallest second part
    return float(larger[keep][best]), float(smaller[keep][best])


def _real_response(response, shape) -> np.ndarray:
    arr = np.asarray(response)
    if np.iscomplexobj(arr):
        raise InputError("`response` must be real, e.g. np.abs() or np.angle() of a complex "
                         f"response; got dtype {arr.dtype}.")
    arr = _validate.finite_array(arr, "response", f"{shape}", 1, dimension="dimensionless")
    if arr.shape != shape:
        raise InputError(f"`response` must have the shape of `frequency`, {shape}; "
                         f"got shape {arr.shape}.")
    return arr


def _band(band, freq) -> tuple[float, float]:
    try:
        low, high = (float(x) for x in band)
    except (TypeError, ValueError) as err:
        raise InputError(f"`band` must be a pair (low, high) [Hz]; got {band!r}.") from err
    if not 0 < low < high:
        raise InputError(f"`band` must satisfy 0 < low < high [Hz]; got {band!r}.")
    if np.any(np.diff(freq) <= 0):
        raise InputError("`frequency` must be strictly increasing [Hz]; got "
                         f"{freq.tolist()}.")
    if freq[0] > low or freq[-1] < high:
        raise InputError(f"`frequency` must cover the band {low:g}-{high:g} Hz; got "
                         f"{freq[0]:g}-{freq[-1]:g} Hz.")
    return low, high
