"""The records extraction returns, and what an L with no capacitor taken out is.

- :class:`OnePortResult`: L, R and Q of one port versus frequency
  (:func:`~wptskin.measure.extract.one_port`);
- :class:`SeriesResonanceFit`: a series R-L-C fitted to one port
  (:func:`~wptskin.measure.resonance.series_resonance_fit`);
- :class:`TwoPortResult`: self and mutual impedances, M, k, Q and the maximum efficiency
  of a two-port (:func:`~wptskin.measure.extract.two_port`);
- :class:`PointEstimate`: every quantity of a result at one frequency, with a standard
  error (:func:`~wptskin.measure.extract.at_frequency`).

Arrays have shape (F,), one value per measured frequency, in SI units (Hz, ohm, H, F).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wptskin._display import Display
from wptskin.errors import deprecated_alias, warn_renamed

__all__ = ["OnePortResult", "SeriesResonanceFit", "TwoPortResult", "PointEstimate",
           "EFFECTIVE_INDUCTANCE"]

#: What L is at a port with no capacitor taken out
#: (:func:`~wptskin.measure.resonance.inductance_note`).
EFFECTIVE_INDUCTANCE = "effective L = Im Z / omega (no capacitor fitted)"


@dataclass(frozen=True, repr=False, kw_only=True)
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
        The first frequency where Im Z crosses zero [Hz], interpolated (see
        :func:`~wptskin.measure.impedance_data.zero_crossings`); None if it does not
        cross in the band.
    port : int
        The 0-based port index.
    capacitance : float or None
        The series capacitance taken out of L and Q [F] (None: none).
    capacitance_fit : SeriesResonanceFit or None
        The fit that gave it (None if it was given or none was taken out).
    inductance_notes : tuple of str
        What ``inductance`` is (:func:`~wptskin.measure.resonance.inductance_note`), as
        a 1-tuple.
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

    #: The quantities :func:`~wptskin.measure.extract.at_frequency` estimates.
    quantities = ("impedance", "inductance", "resistance", "quality_factor")

    @property
    def unphysical_frequency(self) -> np.ndarray:
        """The frequencies [Hz] where Re Z < 0."""
        return self.frequency[self.unphysical]


@dataclass(frozen=True, repr=False, kw_only=True)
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


@dataclass(frozen=True, repr=False, kw_only=True)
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
        :func:`~wptskin.measure.extract.two_port` and ``inductance_notes``).
    mutual_inductance : numpy.ndarray, shape (F,)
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
        The first zero crossing of Im Z11 and Im Z22 [Hz] (see
        :func:`~wptskin.measure.impedance_data.zero_crossings`); None if there is none in
        the band.
    capacitance : tuple of (float or None)
        The series capacitances de-embedded from each side [F] (None: not de-embedded).
    capacitance_fit : tuple of (SeriesResonanceFit or None)
        The fit that gave each side's capacitance (None: given, or none taken out).
    inductance_notes : tuple of str
        What ``l1`` and ``l2`` are (:func:`~wptskin.measure.resonance.inductance_note`),
        for example ``("effective L = Im Z / omega (no capacitor fitted)", "coil L,
        series C of 91.45 pF fitted out")``.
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
    mutual_inductance: np.ndarray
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

    #: The quantities :func:`~wptskin.measure.extract.at_frequency` estimates.
    quantities = ("z11", "z22", "z21", "z12_measured", "z21_measured", "asymmetry", "l1",
                  "l2", "mutual_inductance", "coupling", "q1", "q2", "chi", "efficiency",
                  "load")

    # The old name, deprecated (one name per quantity, issue 18); kept one release.
    mutual = deprecated_alias("TwoPortResult", "mutual", "mutual_inductance")

    @property
    def masked(self) -> np.ndarray:
        """Where efficiency and load are NaN, for either reason: shape (F,), bool."""
        return self.chi_undefined | self.not_passive

    @property
    def masked_frequency(self) -> np.ndarray:
        """The frequencies [Hz] where efficiency and load are masked."""
        return self.frequency[self.masked]


@dataclass(frozen=True, repr=False, kw_only=True)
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
        if name == "mutual" and "mutual_inductance" in self.values:  # the old name
            warn_renamed('PointEstimate["mutual"]', '["mutual_inductance"]')
            name = "mutual_inductance"
        return self.values[name]
