"""The design of a skin: what a design file describes, as plain SI data.

A :class:`Design` holds the TX winding, the RX winding carried by every joint unit, where
the units sit along the body, how far the RX coils are from the TX, and the operating
frequency. :meth:`Design.coils` places the coils for the straight body:

- the TX lies in the plane z = 0 (its stacked turns rise along +z), centred on the
  body's midpoint, long axis along x;
- the body runs along x from -L/2 (head) to +L/2 (tail), so a unit at arc length s from
  the head sits at x = s - L/2;
- each RX lies in the plane z = -``tx_rx_distance``, centred on its unit, parallel to
  the TX (both normals +z).

Readers of design files (:mod:`wptskin.iotools`) build this object; the physics layers
take the filaments it returns.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass, field

import numpy as np

from wptskin import _validate
from wptskin.circuit.parts import Battery, BatteryManager, ClassDAmplifier, Diode, LinearRegulator
from wptskin.design.specs import STUDY_NAMES, Reference, StudyOptions
from wptskin.errors import InputError
from wptskin.geometry import WINDINGS, Conductor, Filament, rectangular_winding
from wptskin.geometry.bodies import box, cylinder, plate
from wptskin.geometry.placement import PLACEMENTS, SIDES, conform, place_rigid, side_wall

__all__ = ["Winding", "JointUnit", "Tuning", "Calibration", "DriveLoop", "Metal", "Design",
           "COMPENSATIONS", "METAL_KINDS", "design_digest"]

#: The kinds of conducting object a design can hold.
METAL_KINDS = ("box", "plate", "pipe")

#: How a coil's tuning capacitor is connected.
COMPENSATIONS = ("series", "parallel", "none")
#: The proximity-effect models of :func:`wptskin.em.ac_resistance` (its
#: ``PROXIMITY_MODELS``, repeated here: the design layer does not import em).
PROXIMITY_MODELS = ("exact", "ferreira", "none")


@dataclass(frozen=True)
class Winding:
    """The parameters of one rectangular winding, in SI units.

    Parameters
    ----------
    length, width : float
        Sides of the first (outer) turn, centreline to centreline [m].
    turns : float
        Number of turns (>= 1).
    pitch : float
        Turn-to-turn centreline spacing [m].
    wire_radius : float
        Conductor radius [m].
    winding : {"stacked", "planar"}
        How the turns are arranged (see :func:`wptskin.geometry.rectangular_helix`).
    conductor : Conductor
        The conductor material.
    corner_radius : float, optional
        Radius of the outer turn's corners [m].
    lead_gap : float or None, optional
        Lead gap [m]; None for the generator's default.
    """

    length: float
    width: float
    turns: float
    pitch: float
    wire_radius: float
    winding: str
    conductor: Conductor
    corner_radius: float = 0.0
    lead_gap: float | None = None

    def __post_init__(self) -> None:
        _validate.one_of(self.winding, WINDINGS, "winding")
        self.filament("check")  # validates every parameter together

    def filament(self, name: str) -> Filament:
        """The winding as a filament centred on the origin, normal +z."""
        return rectangular_winding(self.length, self.width, self.turns, self.pitch,
                                   self.wire_radius, self.winding, self.corner_radius,
                                   self.conductor, self.lead_gap, name)


@dataclass(frozen=True)
class JointUnit:
    """A joint unit carrying one RX coil.

    Parameters
    ----------
    name : str
        A label, unique within the design.
    position : float
        Arc length from the head to the centre of the unit's RX coil [m].
    """

    name: str
    position: float


@dataclass(frozen=True)
class Tuning:
    """The tuning capacitors of the TX and of every RX.

    Parameters
    ----------
    tx, rx : {"series", "parallel", "none"}
        How each side's capacitor is connected to its coil.
    frequency : float or None
        Frequency the capacitors resonate the coils at [Hz]; None: the design frequency.
    tx_capacitance, rx_capacitance : float or None
        Fixed capacitances [F]; None: computed for resonance with the coil's L.
    tx_self_capacitance : float
        The TX's own capacitance across its terminals [F] (0: none).
    e_series : str or None
        Round computed capacitances to this IEC 60063 series ("E6" ... "E96"); None:
        exact values.
    """

    tx: str = "series"
    rx: str = "series"
    frequency: float | None = None
    tx_capacitance: float | None = None
    rx_capacitance: float | None = None
    tx_self_capacitance: float = 0.0
    e_series: str | None = None

    def __post_init__(self) -> None:
        if self.e_series is not None:
            _validate.one_of(self.e_series, ("E6", "E12", "E24", "E48", "E96"), "e_series")
        _validate.one_of(self.tx, COMPENSATIONS, "tx")
        _validate.one_of(self.rx, COMPENSATIONS, "rx")
        for name in ("frequency", "tx_capacitance", "rx_capacitance"):
            if getattr(self, name) is not None:
                _validate.positive(getattr(self, name), name,
                                   "frequency" if name == "frequency" else "capacitance")
        _validate.non_negative(self.tx_self_capacitance, "tx_self_capacitance", "capacitance")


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


@dataclass(frozen=True)
class PowerSpec:
    """The power chain around the link: supply, amplifier, rectifiers, loads.

    Parameters
    ----------
    supply_voltage : float
        DC input of the amplifier [V].
    amplifier : ClassDAmplifier
        The amplifier driving the drive loop (or the TX).
    diode : Diode
        The diodes of every joint unit's full-bridge rectifier.
    regulator : LinearRegulator
        Every joint unit's regulator.
    loads : tuple of (str, float)
        Per joint unit, ("power", P [W]) drawn by the unit's electronics and motors, or
        ("resistance", R [ohm]) across the regulated output.
    manager : BatteryManager or None
        The battery board between regulator and load (None: the load is on the
        regulator).
    battery : Battery or None
        Each joint unit's backup cell.
    initial_charge : float
        State of charge of the cells at the start of a gait [1].
    filter_capacitance : float
        The rectifier's output capacitor [F] (used by the circuit simulation).
    output_capacitance : float or None
        A capacitor in series with the amplifier's output when it drives the drive loop
        [F]: None resonates the loop's own inductance at the design frequency (the
        series-resonant load a class-D stage is built for); 0: none, the loop untuned.
    """

    supply_voltage: float
    amplifier: ClassDAmplifier
    diode: Diode
    regulator: LinearRegulator
    loads: tuple
    manager: BatteryManager | None = None
    battery: Battery | None = None
    initial_charge: float = 1.0
    filter_capacitance: float = 10e-6
    output_capacitance: float | None = None

    def __post_init__(self) -> None:
        _validate.positive(self.supply_voltage, "supply_voltage", "voltage")
        if self.output_capacitance is not None:
            _validate.non_negative(self.output_capacitance, "output_capacitance",
                                   "capacitance")
        object.__setattr__(self, "loads", tuple(tuple(x) for x in self.loads))
        for kind, value in self.loads:
            _validate.one_of(kind, ("power", "resistance"), "loads")
            _validate.positive(value, "loads", "power" if kind == "power" else "resistance")
        if not 0 <= self.initial_charge <= 1:
            raise InputError(f"`initial_charge` must be between 0 and 1; got "
                             f"{self.initial_charge!r}.")
        if (self.battery is None) != (self.manager is None):
            raise InputError("`battery` and `battery_manager` must be given together; got "
                             "only one.")
        _validate.positive(self.filter_capacitance, "filter_capacitance", "capacitance")


@dataclass(frozen=True)
class OptimiseSpec:
    """What a design file asks to optimise (checked and converted by wptskin.optimise).

    Parameters
    ----------
    objective : str
        The objective's name.
    parameters : dict of str to (str, str)
        Each parameter's bounds as written (quantities with units).
    constraints : dict of str to value
        Constraint names and their limits as written.
    method : str
        "differential_evolution" or "local".
    seed : int
        Random seed.
    maxiter : int
        Iterations (generations).
    popsize : int
        Population size multiplier of differential evolution.
    pareto : tuple of str or None
        Two objectives for a Pareto front.
    samples : int
        Designs sampled for the Pareto front.
    measure : str or None
        The measure of an efficiency objective (:mod:`wptskin.link.measures`, e.g.
        ``"pair_direct"``); None: how the design is driven.
    """

    objective: str
    parameters: dict
    constraints: dict = field(default_factory=dict)
    method: str = "differential_evolution"
    seed: int = 0
    maxiter: int = 20
    popsize: int = 8
    pareto: tuple | None = None
    samples: int = 32
    measure: str | None = None


#: The parameter groups a calibration fit may free (:mod:`wptskin.measure.calibrate`): terms
#: added to the model (an extra resistance and a series inductance per coil, a k scale, a
#: distance offset, the tuning capacitances), then the design keys whose values are
#: fitted, the geometry itself (:data:`GEOMETRY_PARAMETERS`).
FIT_PARAMETERS = ("extra_resistance", "series_inductance", "coupling_scale",
                  "distance_offset", "capacitance", "tx.pitch", "rx.pitch",
                  "layout.distance", "layout.lateral_offset")

#: The groups that fit the design's geometry: the TX's and the RX's pitch, the TX-RX
#: distance (``distance_offset`` is its older name) and the RX's lateral offset.
GEOMETRY_PARAMETERS = ("tx.pitch", "rx.pitch", "layout.distance", "layout.lateral_offset")

#: Groups that each describe the error of the TX-RX mutual inductance: at most one a fit.
COUPLING_PARAMETERS = ("coupling_scale", "distance_offset", "layout.distance",
                       "layout.lateral_offset")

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
        Groups out of :data:`FIT_PARAMETERS`.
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


@dataclass(frozen=True)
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


@dataclass(frozen=True)
class DriveLoop:
    """A loop wired to the amplifier that drives the TX as a resonator.

    Parameters
    ----------
    winding : Winding
        Its square winding (``length == width``).
    position : float
        Arc length from the head to the loop's centre [m].
    distance : float
        Height of its plane above the TX's first turn, centreline to centreline [m].
    """

    winding: Winding
    position: float
    distance: float

    def __post_init__(self) -> None:
        _validate.non_negative(self.position, "position")
        _validate.positive(self.distance, "distance")


@dataclass(frozen=True)
class Metal:
    """A conducting object near the coils, in straight-body coordinates.

    Parameters
    ----------
    name : str
        A label.
    kind : {"box", "plate", "pipe"}
        A box (a motor), a flat plate, or a pipe along the body.
    conductor : Conductor
        Its material.
    size : tuple of float
        box: (x, y, z) edges; plate: (length, width, thickness); pipe: (radius, length,
        wall thickness) [m].
    position : float or None
        Arc length of its centre from the head [m]; None with ``under_units``.
    height : float
        Height of its centre above the TX's first turn [m] (negative: below).
    under_units : bool
        One copy under every RX, its top face ``gap`` below the RX plane.
    gap : float
        That gap [m].
    cells : int
        Mesh cells per edge (box), per side (plate) or along the axis (pipe).
    """

    name: str
    kind: str
    conductor: Conductor
    size: tuple
    position: float | None = None
    height: float = 0.0
    under_units: bool = False
    gap: float = 0.0
    cells: int = 6

    def __post_init__(self) -> None:
        _validate.one_of(self.kind, METAL_KINDS, "kind")
        object.__setattr__(self, "size", tuple(_validate.positive(v, "size") for v in
                                               self.size))
        if len(self.size) != 3:
            raise InputError(f"`size` must have three lengths; got {self.size}.")
        if self.under_units == (self.position is not None):
            raise InputError("`position` must be given unless `under_units` places the "
                             f"object under every RX; got position={self.position}, "
                             f"under_units={self.under_units}.")
        _validate.count(self.cells, "cells", minimum=2)


@dataclass(frozen=True)
class Design:
    """A whole skin design.

    Parameters
    ----------
    name : str
        Short name of the design.
    frequency : float
        Operating frequency [Hz].
    body_length : float
        Length of the robot's centreline, head to tail [m].
    tx : Winding
        The TX coil in the skin.
    rx : Winding
        The RX coil every joint unit carries.
    units : tuple of JointUnit
        The joint units, head to tail.
    tx_rx_distance : float
        Distance between the TX's first turn and the RX planes along the coil normal,
        conductor centreline to centreline [m].
    description : str, optional
        Free text.
    tuning : Tuning or None, optional
        The tuning capacitors; None: none (the coils alone).
    load_resistance : float or None, optional
        The AC-equivalent load of every RX [ohm]; None: only optimal loads are reported.
    calibration : dict, optional
        ``{"tx": Calibration, "rx": Calibration}``, either optional; "rx" applies to every
        RX coil.
    drive_loop : DriveLoop or None, optional
        A drive loop; with it the amplifier feeds the loop and the TX is a resonator.
    metal : tuple of Metal, optional
        Conducting objects near the coils (used by :meth:`bodies`).
    source : str, optional
        The file the design was read from.
    sha256 : str, optional
        SHA-256 of that file's bytes, for provenance.
    fit : FitRequest or None, optional
        A measurement to calibrate the model to before it is used
        (:func:`wptskin.measure.calibrate.calibrated_design`).
    power : PowerSpec or None, optional
        The power chain (:mod:`wptskin.power.budget`).
    measurements : tuple of str, optional
        Touchstone files of this design's coils (paths resolved against the design file),
        compared with the model in its report.
    optimise : OptimiseSpec or None, optional
        An optimisation the design file asks for (:mod:`wptskin.optimise`).
    studies : dict of str to StudyOptions, optional
        The design file's ``[studies]`` tables by study name (:meth:`study`).
    reference : Reference or None, optional
        Measured values of the built design that its report shows beside the model.
    band : (float, float) or None, optional
        The frequency band the link must work across [Hz]; None: the ISM band that
        holds the design frequency (:func:`wptskin.circuit.ism_band`), if any.
    body_width : float or None, optional
        The robot's width h [m], wall to wall: the arc model's h
        (:mod:`wptskin.posture.arc_model`) and twice the side wall's distance from the
        backbone; None: :attr:`robot_width`'s default.
    placement : {"top", "side"}, optional
        Where the skin's TX is worn when the body bends: on the top wall (coil plane
        parallel to the bending plane) or on a side wall, h / 2 from the backbone
        (:mod:`wptskin.geometry.placement`). The straight body's coils are the same
        either way up to a rigid motion.
    side : {"convex", "concave"}, optional
        For ``placement="side"``: the side of the bend the TX's wall is on
        (:func:`wptskin.geometry.placement.side_wall`: for an S, the side of its head-side
        half).
    lateral_offset : float, optional
        Every RX's offset across the body from the TX's centreline, in the RX's plane
        [m] (0: centred); the metal under the units moves with it. A calibration may fit
        it (``layout.lateral_offset``).
    proximity : {"exact", "ferreira", "none"}, optional
        The proximity-effect model of every coil's AC resistance
        (:func:`wptskin.em.ac_resistance`): the exact 2-D solution of the winding's
        cross-section (default), Ferreira's uniform-field model, or none (skin effect
        only). Design file: ``design.proximity``.
    """

    name: str
    frequency: float
    body_length: float
    tx: Winding
    rx: Winding
    units: tuple[JointUnit, ...]
    tx_rx_distance: float
    description: str = ""
    tuning: Tuning | None = None
    load_resistance: float | None = None
    calibration: dict = field(default_factory=dict)
    drive_loop: DriveLoop | None = None
    metal: tuple = ()
    source: str | None = None
    sha256: str | None = None
    fit: FitRequest | None = None
    power: PowerSpec | None = None
    measurements: tuple = ()
    optimise: OptimiseSpec | None = None
    studies: dict = field(default_factory=dict)
    reference: Reference | None = None
    band: tuple | None = None
    body_width: float | None = None
    placement: str = "top"
    side: str = "convex"
    lateral_offset: float = 0.0
    proximity: str = "exact"

    def __post_init__(self) -> None:
        _validate.one_of(self.proximity, PROXIMITY_MODELS, "proximity")
        if not np.isfinite(self.lateral_offset):
            raise InputError(f"`lateral_offset` must be a finite length [m]; got "
                             f"{self.lateral_offset!r}.")
        _validate.positive(self.frequency, "frequency", "frequency")
        self._check_body_layout()
        unknown = [name for name in self.studies if name not in STUDY_NAMES]
        if unknown:
            raise InputError(f"`studies` must name studies among {list(STUDY_NAMES)}; got "
                             f"{unknown}.")
        if self.band is not None:
            low, high = (_validate.positive(f, "band", "frequency") for f in self.band)
            if not low < high:
                raise InputError(f"`band` must be [low, high] with low < high; got "
                                 f"{list(self.band)} Hz.")
            object.__setattr__(self, "band", (low, high))
        length = _validate.positive(self.body_length, "body_length")
        if self.load_resistance is not None:
            _validate.positive(self.load_resistance, "load_resistance", "resistance")
        if self.drive_loop is not None and (self.tuning is None or self.tuning.tx == "none"):
            raise InputError("`tuning.tx` must be 'series' or 'parallel' when a drive loop "
                             "drives the TX as a resonator; got no TX capacitor.")
        if self.fit is not None:
            units = [u.name for u in self.units]
            allowed = ["tx", *units] + ["drive"] * (self.drive_loop is not None)
            if len(set(self.fit.ports)) != len(self.fit.ports) or any(
                    p not in allowed for p in self.fit.ports):
                raise InputError(f"`fit.ports` must be distinct names among {allowed}; got "
                                 f"{list(self.fit.ports)}.")
        object.__setattr__(self, "measurements", tuple(self.measurements))
        if self.power is not None and len(self.power.loads) != len(self.units):
            raise InputError(f"`power.loads` must give one load per joint unit "
                             f"({len(self.units)}); got {len(self.power.loads)}.")
        unknown = set(self.calibration) - {"tx", "rx"}
        if unknown or not all(isinstance(c, Calibration) for c in self.calibration.values()):
            raise InputError(f"`calibration` must map 'tx' and/or 'rx' to Calibration; got "
                             f"{self.calibration!r}.")
        object.__setattr__(self, "calibration", {  # measured values: on these windings
            side: c if c.measured_on is not None or (c.inductance is None and c.resistance
                                                     is None)
            else dataclasses.replace(c, measured_on=getattr(self, side))
            for side, c in self.calibration.items()})
        object.__setattr__(self, "units", tuple(self.units))
        touching = self.tx.wire_radius + self.rx.wire_radius
        if self.tx_rx_distance <= touching:
            raise InputError(f"`tx_rx_distance` must exceed the sum of the TX and RX wire "
                             f"radii ({touching:g} m), or the wires touch; got "
                             f"{self.tx_rx_distance:g} m.")
        half = max(self.rx.length, self.rx.width) / 2
        names = [u.name for u in self.units]
        if len(set(names)) != len(names):
            raise InputError(f"`units` must have distinct names; got {names}.")
        for unit in self.units:
            if not half <= unit.position <= length - half:
                raise InputError(f"`position` of unit {unit.name!r} must keep its RX on the "
                                 f"body, between {half:g} m and {length - half:g} m; got "
                                 f"{unit.position:g} m.")
        ordered = sorted(self.units, key=lambda u: u.position)
        for first, second in zip(ordered, ordered[1:], strict=False):
            if second.position - first.position < self.rx.length:
                raise InputError(f"`position` of unit {second.name!r} must be at least one "
                                 f"RX length ({self.rx.length:g} m) beyond unit "
                                 f"{first.name!r}'s, or their coils overlap; got "
                                 f"{second.position - first.position:g} m.")

    def _check_body_layout(self) -> None:
        """Check ``body_width``, ``placement`` and ``side``."""
        if self.body_width is not None:
            object.__setattr__(self, "body_width",
                               _validate.positive(self.body_width, "body_width"))
        _validate.one_of(self.placement, PLACEMENTS, "placement")
        _validate.one_of(self.side, SIDES, "side")
        if self.placement == "side" and self.robot_width / 2 < self.tx_rx_distance:
            raise InputError(f"`body_width` must be at least twice the TX-RX distance "
                             f"({2 * self.tx_rx_distance:g} m) for placement 'side': each "
                             f"RX faces the TX from that far inside the wall, and the wall "
                             f"is h / 2 from the backbone; got {self.robot_width:g} m.")

    @property
    def robot_width(self) -> float:
        """The body's width h [m]: ``body_width``, by default the wider of the TX and RX.

        The default is the narrowest body that holds both coils across it: the skin's TX
        on its top wall and each RX on a joint unit inside (for Kanada et al. 2025, who
        give no width, 4 cm).
        """
        if self.body_width is not None:
            return self.body_width
        return float(max(self.tx.width, self.rx.width))

    def study(self, name: str) -> StudyOptions:
        """The options of the study ``name`` (defaults when the file sets none)."""
        if name not in STUDY_NAMES:
            raise InputError(f"`study` must be one of {', '.join(STUDY_NAMES)}; got "
                             f"{name!r}.")
        return self.studies.get(name) or StudyOptions()

    def bodies(self, only: str | None = None) -> list:
        """The meshed conducting objects for the straight body [m].

        ``only``: the name of one object (all of its copies); None for all.
        """
        out = []
        half = self.body_length / 2
        for m in self.metal:
            if only is not None and m.name != only:
                continue
            if m.under_units:
                top = -self.tx_rx_distance - m.gap
                centres = [(u.position - half, self.lateral_offset, top - m.size[2] / 2)
                           for u in self.units]
            else:
                centres = [(m.position - half, 0.0, m.height)]
            for k, centre in enumerate(centres):
                label = m.name if len(centres) == 1 else f"{m.name} {k + 1}"
                if m.kind == "box":
                    out.append(box(m.size, centre, cells=m.cells, conductor=m.conductor,
                                   name=label))
                elif m.kind == "plate":
                    out.append(plate(m.size[0], m.size[1], m.size[2], centre,
                                     cells=(m.cells, m.cells), conductor=m.conductor,
                                     name=label))
                else:
                    out.append(cylinder(m.size[0], m.size[1], m.size[2], centre,
                                        axis=(1.0, 0.0, 0.0), cells=(16, m.cells),
                                        conductor=m.conductor, name=label))
        return out

    @property
    def roles(self) -> tuple[str, ...]:
        """The role of each coil of :meth:`coils`: ``"tx"``, ``"rx"`` or ``"drive"``."""
        return ("tx",) + ("rx",) * len(self.units) + ("drive",) * (self.drive_loop is not None)

    def coils(self, backbone=None, placement: str | None = None, side_offset=None,
              side: str | None = None, wall: int | None = None) -> list[Filament]:
        """The TX, one RX per unit, then the drive loop if any, placed on the body [m].

        Parameters
        ----------
        backbone : ArcChain-like, optional
            The body's centreline (:class:`wptskin.posture.ArcChain`); None: straight,
            the body centred on the origin along x.
        placement : {"top", "side"}, optional
            The coils parallel to the bending plane, or on a side wall
            (:mod:`wptskin.geometry.placement`); default the design's ``placement``.
        side_offset : float, optional
            For ``"side"``: the wall's distance from the centreline [m]; default half the
            body's width, ``robot_width / 2``.
        side : {"convex", "concave"}, optional
            For ``"side"``: the side of the backbone's first bend the wall is on
            (:func:`~wptskin.geometry.placement.side_wall`); default the design's.
        wall : {1, -1}, optional
            For ``"side"``: the wall itself (+1 at -N, -1 at +N), instead of ``side``; a
            sequence of postures keeps one wall, as a built robot does.

        Returns
        -------
        list of Filament
            On a backbone the TX follows the body (:func:`~wptskin.geometry.conform`) and
            each RX and the drive loop sit rigidly at their arc lengths, aligned with the
            tangent (:func:`~wptskin.geometry.place_rigid`). On a side wall every coil's
            normal points out through the wall: the TX on the wall, each RX
            ``tx_rx_distance`` inside it (``side_offset - tx_rx_distance`` from the
            backbone), facing it as on the top wall, the drive loop outside.
        """
        tx = self.tx.filament("TX")
        rx = self.rx.filament("RX").translated([0.0, self.lateral_offset, 0.0])
        loop = None if self.drive_loop is None else self.drive_loop.winding.filament(
            "drive loop")
        if backbone is None:
            half = self.body_length / 2
            rxs = [rx.translated([u.position - half, 0.0, -self.tx_rx_distance])
                   for u in self.units]
            loops = [] if loop is None else [loop.translated(
                [self.drive_loop.position - half, 0.0, self.drive_loop.distance])]
            return [tx, *[dataclasses.replace(r, name=f"RX {u.name}")
                          for r, u in zip(rxs, self.units, strict=True)], *loops]
        length = float(np.asarray(backbone.joints)[-1])
        if abs(length - self.body_length) > 1e-9 * self.body_length:
            raise InputError(f"`backbone` must be as long as the body ({self.body_length:g} "
                             f"m); got {length:g} m.")
        placement = self.placement if placement is None else placement
        _validate.one_of(placement, PLACEMENTS, "placement")
        offset = self.robot_width / 2 if side_offset is None else side_offset
        if wall is None:
            wall = side_wall(backbone, self.side if side is None else side)
        common = {"placement": placement, "side_offset": offset, "wall": wall}
        placed = [conform(tx, backbone, start=self.body_length / 2, **common)]
        placed += [place_rigid(rx, backbone, u.position, height=-self.tx_rx_distance,
                               name=f"RX {u.name}", **common) for u in self.units]
        if loop is not None:
            placed.append(place_rigid(loop, backbone, self.drive_loop.position,
                                      height=self.drive_loop.distance, **common))
        return placed


def design_digest(design: Design) -> str:
    """A SHA-256 (hex) of a design's contents, whatever file it was read from.

    Parameters
    ----------
    design : Design
        The design.

    Returns
    -------
    str
        The hash of ``repr`` of the design with ``source`` cleared: two designs with the
        same values (bit for bit) have the same digest.
    """
    text = repr(dataclasses.replace(design, source=None))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
