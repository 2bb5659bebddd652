"""The named studies of a design: what the report and ``wptskin study`` run.

Level 3: each study calls the pipelines of :mod:`wptskin.link.environment`,
:mod:`wptskin.link.bending`, :mod:`wptskin.posture`, :mod:`wptskin.measure.synthetic` and
:mod:`wptskin.power.budget` and returns their data; the report draws them. Every range a study
sweeps comes from the design: the design file's ``[studies.NAME]`` table if it gives one,
else a default derived from the design's own dimensions (the ``*_values`` functions say
how). The paper's ranges are those of ``coil_designs/kanada2025.toml``, written there.

- ``width``: maximum efficiency against the TX width, without and with the metal under
  the joint units (the motors), default 0.5-2 times the design's width in 7 steps;
- ``distance`` and ``objects``: the efficiency of the two-port a VNA would measure (from
  the drive loop, or the TX without one, to the first unit's RX), at TX-RX distances of
  0.5-2 times the design's (default), with and without the motors, and with wood, water
  and each of the design's metal objects near the skin, in the rows
  :func:`wptskin.measure.ingest.summary_rows` gives for measurements, so that the same tables and
  figures show both;
- ``bending``: C and S shapes of three radii up to the largest S the body holds, and
  straight, matched and with the straight body's tuning;
- ``fitting``: the arc-chain fit of a serpenoid of the body's length against the number
  of segments, four counts from the design's unit count less one;
- ``gait``: coupling and efficiency over a serpentine cycle;
- ``power``: the power budget (:mod:`wptskin.power.budget`) and, with a ``[reference]`` input
  power, the supply that draws it.

The paper's constants that are no design's (the obstacle-aided sequence,
:data:`PAPER_OBSTACLE`; the serpenoid's winding angle, :data:`DEFAULT_ALPHA0`) live here
too, and the functions below this module take them as arguments; what the paper's skin
is (its widths, distances, radii, 7.6 W) is in ``coil_designs/kanada2025.toml``.
"""

from __future__ import annotations

import dataclasses
import math
from types import MappingProxyType

import numpy as np

from wptskin.design import Design, Winding
from wptskin.errors import InputError
from wptskin.iotools.sidecar import Conditions
from wptskin.link import bending, environment
from wptskin.measure.extract import two_port
from wptskin.measure.ports import port_impedance
from wptskin.measure.synthetic import NON_METALS, Experiment, experiment_link, experiment_ports

__all__ = ["STUDIES", "width_values", "distance_values", "bending_values", "width",
           "experiments", "experiment_rows", "bending_rows", "fitting", "gait", "power",
           "obstacle", "DEFAULT_ALPHA0", "PAPER_OBSTACLE_SPEED", "PAPER_OBSTACLE",
           "PAPER_EXPERIMENTS", "PAPER_FITTING"]

# ---- the paper's constants ---------------------------------------------------------------
# A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot", IEEE RA-L 2025.

#: Serpenoid winding angle of the fitting and gait studies unless the design sets one
#: [rad] (Kanada et al. 2025 use 0.7 rad; Hirose's serpenoid gaits run 0.5-1.0 rad).
DEFAULT_ALPHA0 = 0.7

#: The speed of the held units in obstacle-aided locomotion [m/s]: the paper's 0.76 cm/s
#: (section "Joint-position-based Obstacle-aided Locomotion", the demonstration of its
#: Fig. 8b).
PAPER_OBSTACLE_SPEED = 0.0076

#: The paper's obstacle-aided sequence, as keyword arguments of the obstacle functions.
#:
#: ``wptskin posture --gait obstacle`` and ``wptskin budget --gait obstacle`` run it
#: through :func:`wptskin.link.bending.obstacle_series` and
#: :func:`~wptskin.link.bending.obstacle_postures`; it is read-only
#: (``{**PAPER_OBSTACLE, "duration": 60.0}`` changes one item):
#:
#: - ``angles``: theta_i of the segments at the start [rad], the middle one bent by
#:   1.2 rad (ASSUMED: the paper's Fig. 8b shows one bent section, no angle);
#: - ``held``: the units (j, k) whose section keeps its shape, the two repositionable
#:   ones (the paper's three-unit robot);
#: - ``speed``: :data:`PAPER_OBSTACLE_SPEED`;
#: - ``duration``, ``dt``: 30 s sampled every 2 s (ASSUMED: long enough for the held
#:   units to reach the rear and reset at 0.76 cm/s on the 60 cm body).
PAPER_OBSTACLE = MappingProxyType({"angles": (0.0, 1.2, 0.0), "held": (1, 2),
                                   "speed": PAPER_OBSTACLE_SPEED, "duration": 30.0,
                                   "dt": 2.0})

#: The paper's fitting study of the arc model on a serpenoid (Fig. 5, section
#: "Simulation-based Accuracy of Serpentine Locomotion"), as keyword arguments of
#: :func:`wptskin.posture.fitting_study`: L_all = 60 cm, l = 15 cm, alpha_0 = 0.7 rad,
#: N = 2..5 arcs, 1000 random segment sets, none shorter than the 2 cm joint spacing.
#: :func:`fitting` takes them from a design (its body, its units, ``[studies.fitting]``).
PAPER_FITTING = MappingProxyType({"total_length": 0.6, "quarter_length": 0.15,
                                  "alpha0": DEFAULT_ALPHA0, "segment_counts": (2, 3, 4, 5),
                                  "n_draws": 1000, "min_length": 0.02})

#: The paper's VNA experiments, as keyword arguments of
#: :func:`wptskin.measure.synthetic.paper_experiments` (``wptskin synthesize``): the
#: TX-RX distances 0.5-2.0 cm in 0.5 cm steps (Fig. 6a) and the radii 3, 6 and 9 cm of
#: the C and S postures (Fig. 6b) [m]; the design's own ranges are in its
#: ``[studies]`` tables (:func:`distance_values`, :func:`bending_values`).
PAPER_EXPERIMENTS = MappingProxyType({"distances": (0.005, 0.010, 0.015, 0.020),
                                      "bend_radii": (0.03, 0.06, 0.09)})


def _mm(x: float) -> float:
    """``x`` [m] rounded to a tenth of a millimetre (clean labels, exact repeats)."""
    return float(np.round(x, 4))


def width_values(design: Design) -> tuple[float, ...]:
    """The TX widths of the width study [m].

    The design file's ``[studies.width] values``, else 7 widths from half to twice the
    design's TX width (the paper's 2-8 cm around its 4 cm), leaving out any that cannot
    carry the TX's turns (a planar winding narrower than its turns need).
    """
    values = design.study("width").values
    if values is None:
        values = tuple(_mm(w) for w in np.linspace(0.5, 2.0, 7) * design.tx.width)
    return tuple(w for w in values if _winding_fits(design.tx, w))


def _winding_fits(tx: Winding, width: float) -> bool:
    try:
        dataclasses.replace(tx, width=width)
    except InputError:
        return False
    return True


def distance_values(design: Design) -> tuple[float, ...]:
    """The TX-RX distances of the distance study [m].

    The design file's ``[studies.distance] values``, else 0.5, 1, 1.5 and 2 times the
    design's distance (the paper's 0.5-2 cm around its 1 cm), leaving out distances at
    which the wires would touch.
    """
    values = design.study("distance").values
    if values is None:
        values = tuple(_mm(f * design.tx_rx_distance) for f in (0.5, 1.0, 1.5, 2.0))
    touching = design.tx.wire_radius + design.rx.wire_radius
    return tuple(d for d in values if d > touching)


def bending_values(design: Design) -> tuple[float, ...]:
    """The bending radii of the bending study [m].

    The design file's ``[studies.bending] values``, else three radii from r_min to
    r_max: r_max is 95 % of the largest radius whose S shape (two opposite half circles,
    2 pi r of arc) fits in the body, rounded down to a millimetre, and r_min the larger
    of r_max / 3 and three quarters of the RX coil's side (a tighter bend than that
    folds the skin round the rigid receiver). For the paper's 60 cm body and 4 cm RX:
    3, 6 and 9 cm.
    """
    values = design.study("bending").values
    if values is not None:
        return values
    r_max = math.floor(0.95 * design.body_length / (2 * np.pi) * 1000) / 1000
    r_min = max(r_max / 3, 0.75 * max(design.rx.length, design.rx.width))
    if r_min >= r_max:
        return (r_max,)
    return tuple(_mm(r) for r in np.linspace(r_min, r_max, 3))


def width(design: Design, measure="pair_direct"):
    """Maximum efficiency against the TX width, without and with the motors.

    Parameters
    ----------
    design : Design
        The design.
    measure : Measure or str, optional
        The measure (:mod:`wptskin.link.measures`); default ``"pair_direct"``, the paper's
        (FEKO, Fig. 3c): the first unit's RX alone, the TX port driven.

    Returns
    -------
    WidthStudy
        :func:`wptskin.link.environment.width_study` over :func:`width_values` with the
        design's ``under_units`` metal (the motors), else all its metal; without metal
        the "with" values are NaN.
    """
    return environment.width_study(design, width_values(design), measure=measure)


def object_names(design: Design) -> list[str]:
    """The objects of the objects study: none, the non-metals, the design's metal objects.

    "metal pipe" stands for the design's object named "pipe"; other objects that do not
    sit under the units go by their names.
    """
    metal = dict.fromkeys("metal pipe" if m.name == "pipe" else m.name
                          for m in design.metal if not m.under_units)
    return ["none", *NON_METALS, *metal]


def experiments(design: Design, group: str) -> list[Experiment]:
    """The cases of the ``distance`` or ``objects`` study, as measurement conditions.

    ``distance``: each of :func:`distance_values`, straight, without and (if the design
    has metal under its units) with the joint units; ``objects``: each of
    :func:`object_names` at the design's distance, without the joint units.
    """
    if group == "distance":
        motors = any(m.under_units for m in design.metal)
        return [Experiment(f"distance_{1000 * d:g}mm{'_units' if units else ''}",
                           group="distance",
                           conditions=Conditions(tx_rx_distance=d, posture="straight",
                                                 object="none", joint_units=units))
                for d in distance_values(design) for units in (False, True)[:1 + motors]]
    if group == "objects":
        return [Experiment(f"object_{name.replace(' ', '_')}", group="objects",
                           conditions=Conditions(tx_rx_distance=design.tx_rx_distance,
                                                 posture="straight", object=name,
                                                 joint_units=False))
                for name in object_names(design)]
    raise InputError(f"`group` must be 'distance' or 'objects'; got {group!r}.")


def experiment_rows(design: Design, group: str) -> list[dict]:
    """The model's prediction of a VNA experiment (:func:`experiments`), as ingest rows.

    Each row has the keys :func:`wptskin.measure.ingest.experiment_groups` and the experiment
    figures use (``file`` is the case's name, ``synthetic`` False, errors NaN): the
    maximum efficiency of the two-port of :func:`wptskin.measure.synthetic.experiment_ports` at
    the design frequency.
    """
    f0 = np.array([design.frequency])
    ports = experiment_ports(design)
    rows = []
    for e in experiments(design, group):
        z = port_impedance(experiment_link(design, e), f0, ports)
        eta = float(two_port(f0, z).efficiency[0])
        c = e.conditions
        rows.append({"file": e.name, "synthetic": False, "tx_rx_distance": c.tx_rx_distance,
                     "posture": c.posture, "bend_radius": c.bend_radius or math.nan,
                     "object": c.object, "joint_units": c.joint_units, "efficiency": eta,
                     "efficiency_error": math.nan})
    return rows


def bending_rows(design: Design):
    """:func:`wptskin.link.bending.bending_study` over :func:`bending_values` (StudyRow list).

    The coils are where the design puts them (``[layout] placement``); on a side wall,
    every bend is evaluated with the wall on its convex and on its concave side
    (``StudyRow.side``), the straight body once.
    """
    return bending.bending_study(design, bending_values(design))


def fitting(design: Design):
    """:func:`wptskin.posture.fitting_study` on the design's body.

    The serpenoid spans the body (L_all = its length) with l = L_all / 4 and
    :data:`DEFAULT_ALPHA0` unless ``[studies.fitting]`` sets ``quarter_length`` and
    ``alpha0``; the segment counts are four from N - 1 up, around the design's N joint
    units (from 2 at least: one arc has nothing to fit), or ``segments``; random segment
    sets are ``draws`` (default 1000) with no segment shorter than 1/30 of the body (the
    paper's 2 cm joint spacing on 60 cm).
    """
    from wptskin.posture import fitting_study

    options = design.study("fitting")
    n = len(design.units)
    first = max(2, n - 1)
    counts = options.setting("segments", tuple(range(first, first + 4)))
    return fitting_study(total_length=design.body_length,
                         quarter_length=options.setting("quarter_length",
                                                        design.body_length / 4),
                         alpha0=options.setting("alpha0", DEFAULT_ALPHA0),
                         segment_counts=counts,
                         n_draws=options.setting("draws", PAPER_FITTING["n_draws"]),
                         min_length=design.body_length / 30)


def gait(design: Design):
    """Coupling and efficiency over a serpentine cycle: (phases, results).

    :func:`wptskin.link.bending.gait_series` with ``[studies.gait]`` ``steps`` (default 16)
    and ``alpha0`` (default :data:`DEFAULT_ALPHA0`).
    """
    options = design.study("gait")
    return bending.gait_series(design, steps=options.setting("steps", 16),
                               alpha0=options.setting("alpha0", DEFAULT_ALPHA0))


def obstacle(design: Design, **changes):
    """Coupling and efficiency during the paper's obstacle-aided sequence.

    :func:`wptskin.link.bending.obstacle_series` with :data:`PAPER_OBSTACLE`, any of
    whose items (and ``placement``, ``side_offset``, ``side``) ``changes`` replaces.

    Returns
    -------
    (ObstacleSequence, list of PostureResult)
    """
    return bending.obstacle_series(design, **{**PAPER_OBSTACLE, **changes})


def power(design: Design):
    """The power budget and the supply that draws the reference's input power, or None.

    Returns
    -------
    (PowerBudget, (float, PowerBudget) or None) or None
        None without a ``[power]`` table; the second item is None without a
        ``[reference] input_power`` or if no supply in range draws it.
    """
    from wptskin.power.budget import operating_point, supply_for_power

    if design.power is None:
        return None
    budget = operating_point(design)
    watts = design.reference and design.reference.input_power
    if watts is None:
        return budget, None
    try:
        return budget, supply_for_power(design, watts)
    except InputError:
        return budget, None


#: Every named study and the function that runs it.
STUDIES = {"width": width, "distance": lambda d: experiment_rows(d, "distance"),
           "objects": lambda d: experiment_rows(d, "objects"), "bending": bending_rows,
           "fitting": fitting, "gait": gait, "power": power}
