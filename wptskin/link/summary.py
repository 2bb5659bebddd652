"""What the link of a design achieves at its frequency: coil parameters and efficiencies.

:func:`coil_parameters` gives L, M, R and Q of every coil (:class:`CoilParameters`);
:func:`link_summary` the maximum efficiencies (each TX-RX pair, all RX jointly, through
the drive loop), the efficiency at the design's load, the response over the band
(:func:`design_band`) and the cost of rounding the capacitors (:class:`LinkSummary`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from wptskin import _validate
from wptskin._display import Display
from wptskin.circuit.efficiency import max_efficiency_z
from wptskin.circuit.network import network_max_efficiency
from wptskin.circuit.tuning import BandCheck, band_check, ism_band, nearest_ism_band
from wptskin.design import Design
from wptskin.em import ac_resistance, coupling_coefficients, dc_resistance
from wptskin.errors import WptskinWarning, deprecated_alias
from wptskin.link.drive import drive_configuration
from wptskin.link.measures import efficiency
from wptskin.link.model import Link

__all__ = ["CoilParameters", "coil_parameters", "LinkSummary", "link_summary",
           "BAND_TOLERANCE", "BAND_POINTS", "design_band"]


@dataclass(frozen=True, repr=False, kw_only=True)
class CoilParameters(Display):
    """Lumped parameters of the coils of a design at one frequency.

    Attributes
    ----------
    names : tuple of str
        The coils: the TX first, then one RX per joint unit.
    frequency : float
        The frequency [Hz].
    inductance : ndarray, shape (n, n)
        Self (diagonal) and mutual inductances [H], internal inductance at ``frequency``,
        calibration applied.
    dc_resistance : ndarray, shape (n,)
        DC resistances of the model [ohm].
    skin_resistance : ndarray, shape (n,)
        AC resistances of the model with the skin effect only [ohm].
    resistance : ndarray, shape (n,)
        AC resistances with skin and proximity effect, calibration applied [ohm].
    calibration_notes : tuple of str
        What the design's calibration adds to the model (empty if nothing).
    """

    names: tuple[str, ...]
    frequency: float
    inductance: np.ndarray
    dc_resistance: np.ndarray
    skin_resistance: np.ndarray
    resistance: np.ndarray
    calibration_notes: tuple[str, ...] = ()

    @property
    def coupling(self) -> np.ndarray:
        """Coupling coefficients k_ij = M_ij / sqrt(L_i L_j), shape (n, n) [1]."""
        return coupling_coefficients(self.inductance)

    @property
    def quality_factor(self) -> np.ndarray:
        """Q_i = omega L_i / R_i with the full AC resistance, shape (n,) [1]."""
        return 2 * np.pi * self.frequency * np.diag(self.inductance) / self.resistance


def coil_parameters(design: Design, frequency=None, link: Link | None = None
                    ) -> CoilParameters:
    """L, M, R and Q of every coil of a design, placed for the straight body.

    Parameters
    ----------
    design : Design
        The design.
    frequency : float or str or pint.Quantity, optional
        Frequency [Hz]; the design's operating frequency by default.
    link : Link, optional
        A link already built from ``design`` (saves recomputing the inductances).

    Returns
    -------
    CoilParameters
    """
    freq = design.frequency if frequency is None else _validate.positive(
        frequency, "frequency", "frequency")
    link = Link.from_design(design) if link is None else link
    return CoilParameters(
        names=link.names,
        frequency=freq,
        inductance=link.inductance(freq)[0],
        dc_resistance=np.array([dc_resistance(c) for c in link.coils]),
        skin_resistance=np.array([ac_resistance(c, freq, "none")
                                  for c in link.coils]),
        resistance=link.resistance(freq)[0],
        calibration_notes=link.calibration_notes,
    )



@dataclass(frozen=True, repr=False, kw_only=True)
class LinkSummary(Display):
    """What the link of a design achieves at its frequency.

    Attributes
    ----------
    parameters : CoilParameters
        L, M, R, Q of the coils (calibration applied).
    capacitances : dict of str to ndarray
        The design's tuning capacitors per coil: ``series``, ``parallel``,
        ``across_coil`` [F] (zeros without tuning).
    pair_direct : ndarray, shape (n_rx,)
        ``pair_direct`` (:mod:`wptskin.link.measures`): the maximum efficiency of the TX
        with each RX alone, the TX port driven, the other RX removed [1].
    pair_load : ndarray, shape (n_rx,), complex
        The optimal load at each RX's port (after its tuning capacitor) for that [ohm].
    joint_direct : float
        ``joint_direct``: the maximum total efficiency into all RX together, the TX port
        driven, loads jointly optimal [1].
    joint_loads : ndarray, shape (n_rx,), complex
        Those optimal loads [ohm].
    joint_split : ndarray, shape (n_rx,)
        How the delivered power divides between the RX at that optimum [1].
    pair_loop : ndarray or None
        ``pair_loop``, with a drive loop: the maximum efficiency from the loop through
        the resonant TX to each RX alone [1]; None without a drive loop.
    joint_loop : float or None
        ``joint_loop``, with a drive loop: the maximum total efficiency from the loop to
        all RX [1]; None without a drive loop.
    load_efficiency : float or None
        Efficiency with every RX loaded by the design's load resistance [1] (from the
        drive loop when there is one).
    load_split : ndarray or None
        Power split at that load [1].
    input_impedance : complex or None
        Impedance the source sees at the TX port with those loads [ohm].
    band : BandCheck or None
        The efficiency across the design's band (:func:`design_band`: its own, else the
        ISM band holding its frequency) with the capacitors and loads held at their
        values at the design frequency (the design's load, else the joint optimum),
        against the requirement of staying within ``BAND_TOLERANCE`` of its value there;
        None when the design has no band.
    band_frequency, band_efficiency : ndarray, shape (F,)
        That efficiency on a grid over the band [Hz, 1] (empty without a band).
    rounding_cost : float or None
        With E-series capacitors: the maximum efficiency with exact capacitors minus the
        efficiency with the rounded ones at the same (exact-optimal) loads [1].
    """

    _display_fields = ("joint_direct", "joint_loop", "pair_direct", "pair_loop",
                       "pair_load", "band", "rounding_cost")

    parameters: CoilParameters
    capacitances: dict
    pair_direct: np.ndarray
    pair_load: np.ndarray
    joint_direct: float
    joint_loads: np.ndarray
    joint_split: np.ndarray
    pair_loop: np.ndarray | None
    joint_loop: float | None
    load_efficiency: float | None
    load_split: np.ndarray | None
    input_impedance: complex | None
    band: BandCheck | None
    band_frequency: np.ndarray
    band_efficiency: np.ndarray
    rounding_cost: float | None

    @property
    def joint_as_driven(self) -> float:
        """The joint maximum of the way the design is driven [1].

        ``joint_loop`` if the design has a drive loop, else ``joint_direct``
        (:func:`wptskin.link.measures.default_measure`).
        """
        return self.joint_loop if self.joint_loop is not None else self.joint_direct

    # The old names, deprecated (one name per measure, issue 18); kept one release.
    pair_efficiency = deprecated_alias("LinkSummary", "pair_efficiency", "pair_direct")
    joint_efficiency = deprecated_alias("LinkSummary", "joint_efficiency", "joint_direct")
    loop_pair_efficiency = deprecated_alias("LinkSummary", "loop_pair_efficiency",
                                            "pair_loop")
    loop_joint_efficiency = deprecated_alias("LinkSummary", "loop_joint_efficiency",
                                             "joint_loop")
    best_joint_efficiency = deprecated_alias("LinkSummary", "best_joint_efficiency",
                                             "joint_as_driven")


def link_summary(design: Design, link: Link | None = None, *,
                 band: bool = True) -> LinkSummary:
    """Efficiencies and optimal loads of a design's link at its frequency.

    The steps: coil parameters (:func:`coil_parameters`); port impedance matrix with the
    tuning capacitors (:meth:`Link.impedance`); maximum efficiency of each TX-RX pair
    (:func:`wptskin.circuit.max_efficiency_z`) and of all RX jointly
    (:func:`wptskin.circuit.network_max_efficiency`), with the TX driven directly and,
    if the design has one, through the drive loop; the efficiency at the design's load
    (:func:`wptskin.circuit.network_efficiency`); the response over the ISM band; and
    the cost of rounding the capacitors to an E-series.

    Parameters
    ----------
    design : Design
        The design.
    link : Link, optional
        Its link (default: :meth:`Link.from_design`).
    band : bool, optional
        False leaves out the response over the band and the E-series rounding cost
        (``band``, ``band_frequency``, ``band_efficiency`` and ``rounding_cost`` empty),
        for callers that need only the efficiencies at the design frequency (a posture,
        an object, a sweep case).

    Returns
    -------
    LinkSummary
    """
    link = Link.from_design(design) if link is None else link
    params = coil_parameters(design, link=link)
    f0 = np.array([design.frequency])
    direct = drive_configuration(link, f0, via_loop=False)
    z = direct.z[0]
    rx = link.indices("rx")
    pairs = [max_efficiency_z(link.impedance(f0, only=[0, i])[0]) for i in rx]
    joint = network_max_efficiency(z, 0, direct.loaded)
    used = drive_configuration(link, f0, via_loop=bool(link.indices("drive")))
    best = used.optimum()
    loop_pairs = loop_joint = None
    if used.via_loop:  # the capacitors of these coils without metal, as link.impedance
        bare = Link(design=design, coils=link.coils, roles=link.roles, external=link.external)
        loop_pairs = efficiency(link, "pair_loop/fixed", reference=bare)
        loop_joint = float(best.efficiency)
    load_eff = load_split = z_in = None
    if design.load_resistance is not None:
        at_load = used.efficiency(0, [design.load_resistance] * len(used.loaded))
        load_eff, load_split, z_in = (float(at_load.efficiency), at_load.power_split,
                                      complex(at_load.input_impedance))
    fixed = ([design.load_resistance] * len(used.loaded) if design.load_resistance is not None
             else list(np.asarray(best.loads).reshape(-1)))  # the design's, else optimal
    full, edges = band, (design_band(design) if band else None)
    band = None
    band_f = band_eta = np.empty(0)
    if edges is not None:
        band_f = np.linspace(edges[0], edges[1], BAND_POINTS)
        band_eta = np.asarray(drive_configuration(link, band_f, used.via_loop).efficiency(
            slice(None), fixed).efficiency, dtype=float)
        # against the efficiency at the design frequency itself (which a band the design
        # names need not hold), never one interpolated from the band's grid
        at_f0 = float(used.efficiency(0, fixed).efficiency)
        band = band_check(band_f, band_eta, lower=at_f0 - BAND_TOLERANCE, band=edges)
    rounding = None
    if full and design.tuning is not None and design.tuning.e_series is not None:
        exact = drive_configuration(link, f0, used.via_loop, exact=True)
        ideal = exact.optimum()
        rounded = used.efficiency(0, exact.optimal_loads())
        rounding = float(ideal.efficiency) - float(rounded.efficiency)
    return LinkSummary(
        parameters=params, capacitances=link.capacitances(),
        pair_direct=np.array([float(p.efficiency) for p in pairs]),
        pair_load=np.array([complex(p.load) for p in pairs]),
        joint_direct=float(joint.efficiency),
        joint_loads=np.asarray(joint.loads, dtype=complex),
        joint_split=np.asarray(joint.power_split, dtype=float),
        pair_loop=loop_pairs, joint_loop=loop_joint,
        load_efficiency=load_eff, load_split=load_split, input_impedance=z_in, band=band,
        band_frequency=band_f, band_efficiency=band_eta, rounding_cost=rounding)


#: How far (absolute, in efficiency) the band check lets the efficiency fall below its
#: value at the design frequency.
BAND_TOLERANCE = 0.01

#: Frequencies of the band check's grid, edges included.
BAND_POINTS = 31


def design_band(design: Design) -> tuple[float, float] | None:
    """The band a design's link must work across [Hz], or None (with a warning).

    The design's own ``band`` if it names one, else the ISM band of the ITU Radio
    Regulations that holds the design frequency (:func:`wptskin.circuit.ism_band`).

    Warns
    -----
    WptskinWarning
        If the design names no band and its frequency lies in no ISM band (the nearest
        is named); the band check is then left out.
    """
    if design.band is not None:
        return design.band
    band = ism_band(design.frequency)
    if band is None:
        near = nearest_ism_band(design.frequency)
        warnings.warn(f"the design frequency {design.frequency / 1e6:g} MHz lies in no ISM "
                      f"band (the nearest is {near.low / 1e6:g}-{near.high / 1e6:g} MHz, "
                      f"{near.where}); no band check. Name the band the link must work "
                      "across with `design.band = [low, high]`.", WptskinWarning,
                      stacklevel=2)
        return None
    return (band.low, band.high)
