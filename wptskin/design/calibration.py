"""What a calibration adds to the model, and what a design asks to be fitted.

:class:`Calibration` holds the terms a calibration adds to a coil's model and the
measured values they meet; :class:`FitRequest` a design file's ``[fit]`` table, a
measurement (or the design's measured L) to fit the model to, with the parameter groups
a fit may free (:data:`FIT_PARAMETERS`, checked by :func:`check_fit_parameters`). The fit
itself is :mod:`wptskin.measure.calibrate`'s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin import _validate
from wptskin.design.parts import Winding
from wptskin.errors import InputError, warn_renamed

__all__ = ["Calibration", "FitRequest", "check_fit_parameters", "FIT_PARAMETERS",
           "GEOMETRY_PARAMETERS", "COUPLING_PARAMETERS", "TARGET_PARAMETERS",
           "REMOVED_FIT_PARAMETERS", "RENAMED_FIT_PARAMETERS"]


@dataclass(frozen=True, kw_only=True)
class Calibration:
    """What a calibration adds to a coil's model, and the measured values it meets.

    A calibration never replaces a computed quantity: its terms are added to the model
    in every posture and near every object, so that bending, metal and unit movement
    change the calibrated L, R and k as they change the model's. Fitted geometry (a
    pitch, the distance, a lateral offset) is not held here but in the design itself;
    ``geometry`` only records it.

    Parameters
    ----------
    series_inductance : float
        Inductance in series with the coil (its leads and contacts) [H], added to the
        model's self-inductance; it couples to no other coil, so k = M / sqrt(L1 L2)
        falls with it. A negative value is a correction of the model (metal it leaves
        out, a winding not as modelled), not a lead's inductance.
    extra_resistance : float
        Resistance added in series (leads, contacts, capacitor ESR) [ohm]; a fit may
        make it negative when the model's R is too high (the total must stay positive).
    coupling_scale : float
        Factor on the mutual inductances between the TX and the RX coils [1]; the TX's
        and the RX's factors multiply.
    inductance : float or None
        Measured self-inductance of the coil alone at the design frequency, on the
        straight body in free space [H]: a target, met by a series inductance
        L_measured - L_model (the coil's model there, computed once, then constant)
        unless a fit of the geometry (``tx.pitch``, ``rx.pitch``) meets it first, which
        leaves only the solver's remainder in series. Not with ``series_inductance``.
    resistance : float or None
        Measured AC resistance at the design frequency, straight, free space [ohm]: a
        target met by an extra series resistance R_measured - R_model, likewise
        constant. Not with ``extra_resistance``.
    geometry : tuple of (str, float, float)
        The design keys whose values were fitted, with the fitted and the file's value
        [m], e.g. ``("tx.pitch", 7.1e-3, 3e-3)``: shown in the calibration notes.
    source : str or None
        Where the values come from (a fitted measurement), shown with them.
    measured_on : Winding or None
        The winding the measured ``inductance`` and ``resistance`` belong to, whose model
        they are compared with; a :class:`Design` fills in its own (as read, or as a
        geometry fit leaves it), so that a design whose winding is changed later (a
        sweep, an optimiser) keeps the same series terms instead of meeting the measured
        values again with the new geometry.
    """

    series_inductance: float = 0.0
    extra_resistance: float = 0.0
    coupling_scale: float = 1.0
    inductance: float | None = None
    resistance: float | None = None
    geometry: tuple = ()
    source: str | None = None
    measured_on: Winding | None = None

    def __post_init__(self) -> None:
        if self.inductance is not None:
            _validate.positive(self.inductance, "inductance", "inductance")
        if self.resistance is not None:
            _validate.positive(self.resistance, "resistance", "resistance")
        for name, unit in (("series_inductance", "inductance [H]"),
                           ("extra_resistance", "resistance [ohm]")):
            if not np.isfinite(getattr(self, name)):
                raise InputError(f"`{name}` must be a finite {unit}; got "
                                 f"{getattr(self, name)!r}.")
        for target, term, unit in (("inductance", "series_inductance", "H"),
                                   ("resistance", "extra_resistance", "ohm")):
            if getattr(self, target) is not None and getattr(self, term) != 0.0:
                raise InputError(f"`{term}` must be 0 when the measured `{target}` is "
                                 f"given (the calibration meets it by a {term} of its "
                                 f"own); got {getattr(self, term):g} {unit}.")
        _validate.positive(self.coupling_scale, "coupling_scale", "dimensionless")
        object.__setattr__(self, "geometry", tuple((str(k), float(v), float(w))
                                                   for k, v, w in self.geometry))

    @property
    def active(self) -> bool:
        """Whether anything is calibrated."""
        return (self.inductance is not None or self.resistance is not None
                or self.series_inductance != 0.0 or self.extra_resistance != 0.0
                or self.coupling_scale != 1.0 or bool(self.geometry))


#: The parameter groups a calibration fit may free (:mod:`wptskin.measure.calibrate`): terms
#: added to the model (an extra resistance and a series inductance per coil, a k scale, a
#: distance offset, the tuning capacitances), then the design keys whose values are
#: fitted, the geometry itself (:data:`GEOMETRY_PARAMETERS`).
FIT_PARAMETERS = ("extra_resistance", "series_inductance", "coupling_scale",
                  "distance_offset", "capacitance", "tx.pitch", "rx.pitch",
                  "layout.tx_rx_distance", "layout.lateral_offset")

#: The groups that fit the design's geometry: the TX's and the RX's pitch, the TX-RX
#: distance (``distance_offset`` is its older name) and the RX's lateral offset.
GEOMETRY_PARAMETERS = ("tx.pitch", "rx.pitch", "layout.tx_rx_distance",
                       "layout.lateral_offset")

#: Groups that each describe the error of the TX-RX mutual inductance: at most one a fit.
COUPLING_PARAMETERS = ("coupling_scale", "distance_offset", "layout.tx_rx_distance",
                       "layout.lateral_offset")

#: Groups renamed (one name per quantity, issue 18), deprecated (kept one release), and
#: their new names: the design file's key of the TX-RX distance is now
#: ``layout.tx_rx_distance``.
RENAMED_FIT_PARAMETERS = {"layout.distance": "layout.tx_rx_distance"}

#: Groups that fit the design's measured L (``[calibration.tx]``/``[calibration.rx]``
#: ``inductance``) when there is no measurement file.
TARGET_PARAMETERS = ("tx.pitch", "rx.pitch")

#: Groups no longer fitted, with what replaces them.
REMOVED_FIT_PARAMETERS = {
    "inductance": "'inductance' replaced the model's L by a constant in every posture: "
                  "fit 'series_inductance' (a series L added to the model's) or "
                  "'tx.pitch' / 'rx.pitch' (the geometry that gives the measured L)",
}


def check_fit_parameters(parameters, measurement: bool = True) -> tuple[str, ...]:
    """The parameter groups of a fit, checked: known, compatible, fittable.

    Parameters
    ----------
    parameters : str or sequence of str
        Groups out of :data:`FIT_PARAMETERS` (or a deprecated name of
        :data:`RENAMED_FIT_PARAMETERS`, replaced by its new one with a DeprecationWarning).
    measurement : bool, optional
        Whether a measurement file is fitted; without one only the groups of
        :data:`TARGET_PARAMETERS` can be (they meet the design's measured L).

    Returns
    -------
    tuple of str

    Raises
    ------
    InputError
        A removed group (the message names its replacement), an unknown one, none, more
        than one of :data:`COUPLING_PARAMETERS`, or without a measurement a group that
        needs one.
    """
    params = (parameters,) if isinstance(parameters, str) else tuple(parameters)
    if any(p in RENAMED_FIT_PARAMETERS for p in params):
        for p in params:
            if p in RENAMED_FIT_PARAMETERS:
                warn_renamed(f"fit parameter {p!r}", repr(RENAMED_FIT_PARAMETERS[p]))
        params = tuple(RENAMED_FIT_PARAMETERS.get(p, p) for p in params)
    removed = [p for p in params if p in REMOVED_FIT_PARAMETERS]
    if removed:
        raise InputError(f"`parameters` must not have {REMOVED_FIT_PARAMETERS[removed[0]]}; "
                         f"got {list(params)}.")
    if not params or any(p not in FIT_PARAMETERS for p in params):
        raise InputError(f"`parameters` must be among {list(FIT_PARAMETERS)}; got "
                         f"{list(params)}.")
    coupling = [p for p in COUPLING_PARAMETERS if p in params]
    if len(coupling) > 1:
        raise InputError(f"`parameters` must have at most one of "
                         f"{', '.join(map(repr, COUPLING_PARAMETERS))}: they describe the "
                         f"same error (the TX-RX mutual inductance); got {coupling}.")
    if not measurement and any(p not in TARGET_PARAMETERS for p in params):
        raise InputError(f"`parameters` must be among {list(TARGET_PARAMETERS)} without a "
                         "measurement (they fit the geometry to the measured `inductance` of "
                         "[calibration.tx] / [calibration.rx]; the series terms follow from "
                         f"the measured values themselves); got {list(params)}.")
    return params


@dataclass(frozen=True, kw_only=True)
class FitRequest:
    """A measurement, or the design's measured L, that the design asks to be fitted to.

    Parameters
    ----------
    measurement : str or None
        The Touchstone file (a relative path is relative to the design file); None: the
        geometry groups meet the measured ``inductance`` of the design's
        :class:`Calibration` instead.
    ports : tuple of str
        The coils on its ports, in order: "tx", "drive" or joint-unit names (none
        without a measurement).
    parameters : tuple of str
        Groups out of :data:`FIT_PARAMETERS` to fit (:func:`check_fit_parameters`).
    capacitors : bool
        Whether the measured terminals include the tuning capacitors.
    band : (float, float) or None
        Frequencies fitted [Hz]; None: 0.8-1.2 times the design frequency.
    metal : bool
        Whether the design's metal objects were present during the measurement.
    """

    measurement: str | None
    ports: tuple = ()
    parameters: tuple = ("extra_resistance", "coupling_scale", "capacitance")
    capacitors: bool = True
    band: tuple | None = None
    metal: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "ports", tuple(self.ports))
        object.__setattr__(self, "parameters", check_fit_parameters(
            self.parameters, self.measurement is not None))
        if self.measurement is None and self.ports:
            raise InputError(f"`ports` must be left out without a `measurement` (the fit "
                             f"meets the measured L of the coils); got {list(self.ports)}.")
        if self.measurement is not None and not self.ports:
            raise InputError("`ports` must name the coils on the measurement's ports; got "
                             "none.")
        if self.band is not None:
            lo = _validate.positive(self.band[0], "band", "frequency")
            hi = _validate.positive(self.band[1], "band", "frequency")
            if not lo < hi:
                raise InputError(f"`band` must be [low, high] with low < high; got "
                                 f"{list(self.band)} Hz.")
            object.__setattr__(self, "band", (lo, hi))
