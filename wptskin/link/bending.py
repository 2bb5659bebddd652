"""Coupling and efficiency of a design as the body bends and the joint units move.

Level 3: each step places the coils on a posture (:meth:`wptskin.design.Design.coils`),
builds the link (:class:`wptskin.link.Link`) and evaluates it with the functions of
:mod:`wptskin.link`; nothing here is physics of its own.

"Fixed tuning" means what a built robot has: the capacitors chosen for the straight body
(and the loads that were optimal there) kept while the body bends. The matched maximum
efficiency, which the paper reports, re-optimises the loads at every posture.

Where the coils sit is the design's ``placement`` (:class:`wptskin.design.Design`): on the
top wall, or on a side wall half the body's width from the backbone, on the convex or
concave side of the bend (:func:`wptskin.geometry.placement.side_wall`). A side wall is
on the outside of one bend and the inside of the next, so :func:`bending_study` gives
both sides; a sequence of postures (:func:`gait_series`, :func:`obstacle_series`) keeps
one wall throughout, the one on the named side of its first bent posture.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from wptskin._display import Display
from wptskin.design import Design
from wptskin.errors import InputError, deprecated_alias
from wptskin.geometry.placement import SIDES, STRAIGHT_SWEEP, side_wall
from wptskin.link.drive import drive_configuration
from wptskin.link.model import Link
from wptskin.link.summary import link_summary
from wptskin.runtime.progress import progress

__all__ = ["PostureResult", "posture_result", "fixed_tuning", "StudyRow", "bending_study",
           "gait_series", "obstacle_series", "gait_postures", "obstacle_postures",
           "bend_centre", "shape_chain", "sequence_wall"]


@dataclass(frozen=True, repr=False, kw_only=True)
class PostureResult(Display):
    """A design's link in one posture.

    Attributes
    ----------
    tx_inductance : float
        The TX's self-inductance at the design frequency [H].
    coupling : ndarray, shape (n_rx,)
        k between the TX and each RX [1].
    pair_as_driven : ndarray, shape (n_rx,)
        The pair measure of the way the design is driven: ``pair_loop`` if it has a drive
        loop, else ``pair_direct``; the maximum efficiency of the TX with each RX alone
        [1].
    joint_as_driven : float
        ``joint_loop`` if the design has a drive loop, else ``joint_direct``: the maximum
        total efficiency into all RX together [1].
    fixed_efficiency : float or None
        The total efficiency into all RX, driven as the design is, with the capacitors
        *and* the loads of the straight body kept [1] (not a maximum: the loads are
        fixed too); None for the straight body itself or a design without tuning.
    pair_direct : ndarray, shape (n_rx,), or None
        ``pair_direct``: the maximum efficiency of the TX with each RX alone, the TX port
        driven, the other receivers (and the drive loop) removed, the capacitors re-tuned
        to the posture's L [1]. The same as ``pair_as_driven`` for a design without a
        drive loop.
    """

    tx_inductance: float
    coupling: np.ndarray
    pair_as_driven: np.ndarray
    joint_as_driven: float
    fixed_efficiency: float | None
    pair_direct: np.ndarray | None = None

    # The old names, deprecated (one name per measure, issue 18); kept one release.
    max_efficiency = deprecated_alias("PostureResult", "max_efficiency", "pair_as_driven")
    joint_max_efficiency = deprecated_alias("PostureResult", "joint_max_efficiency",
                                            "joint_as_driven")
    pair_direct_efficiency = deprecated_alias("PostureResult", "pair_direct_efficiency",
                                              "pair_direct")


def fixed_tuning(design: Design) -> tuple[Design, list]:
    """The design with its capacitors fixed at their straight-body values, and the loads.

    Returns
    -------
    (Design, list of complex)
        The design whose ``tuning`` has the straight body's capacitances written in, and
        the loads [ohm] that were jointly optimal for the straight body (the design's load
        resistance instead, if it gives one).
    """
    straight = Link.from_design(design)
    caps = straight.capacitances()
    tx_c = caps["series"][0] + caps["parallel"][0]
    rx_index = straight.indices("rx")[0]
    rx_c = caps["series"][rx_index] + caps["parallel"][rx_index]
    tuning = dataclasses.replace(design.tuning, tx_capacitance=tx_c or None,
                                 rx_capacitance=rx_c or None, e_series=None)
    fixed = dataclasses.replace(design, tuning=tuning)
    used = drive_configuration(straight, np.array([design.frequency]),
                          bool(straight.indices("drive")))
    loads = ([design.load_resistance] * len(used.loaded) if design.load_resistance is not None
             else used.optimal_loads())
    return fixed, loads


def posture_result(design: Design, backbone=None, placement: str | None = None,
                   side_offset=None, fixed=None, *, side: str | None = None,
                   wall: int | None = None) -> PostureResult:
    """Coupling and efficiencies of a design in a posture.

    Parameters
    ----------
    design : Design
        The design.
    backbone : ArcChain-like, optional
        The posture (:mod:`wptskin.posture`); None: straight (the same link for either
        placement: the coils differ by a rigid motion).
    placement, side_offset, side, wall
        As for :meth:`wptskin.design.Design.coils` (default: the design's placement, on
        the wall half the body's width out, on the design's side of the first bend).
    fixed : (Design, list), optional
        :func:`fixed_tuning` of the design, to evaluate the straight body's capacitors
        and loads in this posture.

    Returns
    -------
    PostureResult
    """
    coils = None if backbone is None else design.coils(backbone, placement, side_offset,
                                                       side=side, wall=wall)
    link = Link.from_design(design, coils)
    summary = link_summary(design, link, band=False)  # the efficiencies at f0 only
    rx = link.indices("rx")
    pair = summary.pair_loop if summary.pair_loop is not None else summary.pair_direct
    joint = summary.joint_as_driven
    fixed_eta = None
    if fixed is not None and design.tuning is not None:
        fixed_design, loads = fixed
        fixed_link = Link(design=fixed_design, coils=link.coils, roles=link.roles,
                          external=link.external)
        used = drive_configuration(fixed_link, np.array([design.frequency]),
                              bool(link.indices("drive")))
        fixed_eta = float(used.efficiency(0, loads).efficiency)
    return PostureResult(tx_inductance=float(summary.parameters.inductance[0, 0]),
                         coupling=summary.parameters.coupling[0, rx],
                         pair_as_driven=np.asarray(pair), joint_as_driven=float(joint),
                         fixed_efficiency=fixed_eta,
                         pair_direct=np.asarray(summary.pair_direct))


@dataclass(frozen=True, repr=False, kw_only=True)
class StudyRow(Display):
    """One posture of a study: its name and the result.

    Attributes
    ----------
    name : str
        E.g. ``"C r = 3 cm"``, or ``"C r = 3 cm, convex"`` on a side wall.
    result : PostureResult
        The link in that posture.
    shape : {"straight", "C", "S"} or None
        The posture's shape, when the row is one of :func:`bending_study`'s.
    radius : float or None
        Its bend radius [m] (None when straight).
    side : {"convex", "concave"} or None
        For coils on a side wall: the side of the (first) bend the wall is on; None on
        the top wall and for the straight body, where the two walls are alike.
    """

    name: str
    result: PostureResult
    shape: str | None = None
    radius: float | None = None
    side: str | None = None


def bend_centre(design: Design, length: float) -> float:
    """Arc length at which a bend of ``length`` is centred: the first unit, kept on the body."""
    wanted = design.units[0].position
    return float(np.clip(wanted, length / 2, design.body_length - length / 2))


def shape_chain(design: Design, shape: str, radius=None, centre=None):
    """The backbone of a named shape for a design's body.

    Parameters
    ----------
    design : Design
        The design (its body length and first unit).
    shape : {"straight", "C", "S"}
        The shape: straight, one half-circle bend, or two opposite ones.
    radius : float, optional
        Bending radius [m]; required for C and S.
    centre : float, optional
        Arc length the bend is centred on [m]; default :func:`bend_centre`.

    Returns
    -------
    ArcChain
    """
    from wptskin.posture import c_shape, s_shape, straight

    if shape == "straight":
        return straight(design.body_length)
    if radius is None:
        raise InputError(f"`--radius` must be given for a {shape} shape; got none.")
    arcs = {"C": 1, "S": 2}[shape]
    centre = bend_centre(design, arcs * np.pi * radius) if centre is None else centre
    maker = c_shape if shape == "C" else s_shape
    return maker(design.body_length, radius, centre=centre)


def bending_study(design: Design, radii, placement: str | None = None,
                  side_offset=None, sides=None) -> list[StudyRow]:
    """The bending study: straight, then C and S shapes of each radius.

    Parameters
    ----------
    design : Design
        The design (tuned, so that the fixed-capacitor efficiency can be given).
    radii : sequence of float
        Bend radii of the backbone [m] (:func:`wptskin.studies.bending_values` gives
        the design's).
    placement, side_offset
        As for :meth:`wptskin.design.Design.coils` (default the design's placement, the
        wall half the body's width out).
    sides : sequence of {"convex", "concave"}, optional
        For a side wall: the sides of the bend to evaluate; default both.

    Returns
    -------
    list of StudyRow
        "straight", then "C r = ..." and "S r = ..." for each radius; on a side wall
        "C r = ..., convex", "C r = ..., concave" and the same for S (for an S, the side of
        its head-side half: the convex S has the wall on the outside of the first arc and
        the inside of the second). Each bend is a half circle (S: two, turning opposite
        ways) centred on the first joint unit where it fits, otherwise as close to it as
        the body allows.
    """
    from wptskin.posture import c_shape, s_shape

    placement = design.placement if placement is None else placement
    if placement == "side":
        sides = SIDES if sides is None else tuple(sides)
        if not sides or any(s not in SIDES for s in sides):
            raise InputError(f"`sides` must be among {list(SIDES)}; got {list(sides)}.")
    else:
        sides = (None,)
    fixed = fixed_tuning(design) if design.tuning is not None else None
    rows = [StudyRow(name="straight", result=posture_result(design, None, placement,
                                                           side_offset, fixed),
                     shape="straight")]
    for radius in progress(radii, "bending", "radius"):
        for label, shape, arcs in (("C", c_shape, 1), ("S", s_shape, 2)):
            chain = shape(design.body_length, radius,
                          centre=bend_centre(design, arcs * np.pi * radius))
            for side in sides:
                name = f"{label} r = {100 * radius:g} cm" + (f", {side}" if side else "")
                rows.append(StudyRow(name=name, result=posture_result(
                    design, chain, placement, side_offset, fixed, side=side or "convex"),
                    shape=label, radius=float(radius), side=side))
    return rows


def sequence_wall(design: Design, postures, placement=None, side=None) -> int | None:
    """The one wall a sequence of postures keeps: the named side of its first bent one.

    Parameters
    ----------
    design : Design
        The design (its ``placement`` and ``side`` unless given).
    postures : sequence of ArcChain
        The sequence, in order.
    placement, side : str, optional
        As for :meth:`wptskin.design.Design.coils`.

    Returns
    -------
    int or None
        The ``wall`` (+1 or -1) to pass to :meth:`~wptskin.design.Design.coils` for every
        posture (:func:`wptskin.geometry.placement.side_wall` of the first posture with a
        bent arc, else of the first); None on the top wall.
    """
    if (design.placement if placement is None else placement) != "side":
        return None
    side = design.side if side is None else side
    for backbone in postures:
        curvatures = np.asarray(backbone.curvatures, dtype=float)
        if np.any(np.abs(curvatures * np.diff(np.asarray(backbone.joints)))
                  > STRAIGHT_SWEEP):
            return side_wall(backbone, side)
    return side_wall(postures[0], side)


def gait_series(design: Design, steps: int = 16, alpha0: float = 0.7,
                quarter_length=None, placement: str | None = None, side_offset=None,
                side: str | None = None):
    """Coupling and efficiency over one cycle of serpentine locomotion.

    Parameters
    ----------
    design : Design
        The design; its joint units split the body into the gait's segments (the last
        segment ends at the tail).
    steps : int, optional
        Postures per cycle.
    alpha0 : float, optional
        Winding angle [rad] (the paper's 0.7).
    quarter_length : float, optional
        l [m]; the paper's L_all / 4 by default.
    placement, side_offset, side
        As for :meth:`wptskin.design.Design.coils`; on a side wall the coils stay on the
        wall that is on ``side`` of the first bent posture's first bend.

    Returns
    -------
    (ndarray, list of PostureResult)
        The phases omega t [rad] of the cycle and the result at each.
    """
    phases, postures = gait_postures(design, steps, alpha0, quarter_length)
    fixed = fixed_tuning(design) if design.tuning is not None else None
    wall = sequence_wall(design, postures, placement, side)
    results = [posture_result(design, backbone, placement, side_offset, fixed, wall=wall)
               for backbone in progress(postures, "gait", "posture")]
    return phases, results


def gait_postures(design: Design, steps: int = 16, alpha0: float = 0.7,
                  quarter_length=None):
    """The backbones of one serpentine cycle: (phases omega t [rad], list of ArcChain).

    The joint units split the body into the gait's segments (see :func:`gait_series`).
    """
    from wptskin.posture import gait_posture

    joints = [u.position for u in design.units[:-1]]
    lengths = np.diff([0.0, *joints, design.body_length])
    quarter = design.body_length / 4 if quarter_length is None else quarter_length
    phases = 2 * np.pi * np.arange(steps) / steps
    return phases, [gait_posture(phase, lengths, alpha0, quarter, 1.0) for phase in phases]


def obstacle_series(design: Design, *, angles, held, speed: float, duration: float,
                    dt: float, placement: str | None = None, side_offset=None,
                    side: str | None = None):
    """Coupling and efficiency while a held shape moves rearward (obstacle-aided gait).

    The paper's sequence is :data:`wptskin.studies.PAPER_OBSTACLE`
    (``obstacle_series(design, **PAPER_OBSTACLE)``, or :func:`wptskin.studies.obstacle`).

    Parameters
    ----------
    design : Design
        The design; its repositionable units start at their positions (the segment
        boundaries), the last (fixed) unit stays where the design puts it.
    angles : sequence of float
        theta_i of the segments at the start [rad], one per segment (the design's units
        bound them).
    held : (int, int)
        The paper's units j < k whose section keeps its shape.
    speed, duration, dt : float
        Speed of the held units [m/s], length and time step of the sequence [s].
    placement, side_offset, side
        As for :func:`gait_series`.

    Returns
    -------
    (ObstacleSequence, list of PostureResult)
        The sequence (:func:`wptskin.posture.obstacle_sequence`, with the arc model's h
        the design's :attr:`~wptskin.design.Design.robot_width`, which changes the motor
        displacements, not the shape) and the
        link at each sample, the RX following their moving units. The units reset to the
        front when the moving unit comes within one RX length of the fixed unit.
    """
    sequence, placed = obstacle_postures(design, angles=angles, held=held, speed=speed,
                                         duration=duration, dt=dt)
    tuning = fixed_tuning(design) if design.tuning is not None else None
    wall = sequence_wall(design, [backbone for _, backbone in placed], placement, side)
    results = [posture_result(moved, backbone, placement, side_offset, tuning, wall=wall)
               for moved, backbone in progress(placed, "obstacle crossing", "posture")]
    return sequence, results


def obstacle_postures(design: Design, *, angles, held, speed: float, duration: float,
                      dt: float):
    """The obstacle-aided sequence and, at each sample, (design with moved units, ArcChain).

    Arguments as for :func:`obstacle_series`.
    """
    from wptskin.posture import obstacle_sequence

    joints = [u.position for u in design.units[:-1]]
    lengths = np.diff([0.0, *joints, design.body_length])
    fixed_unit = design.units[-1]
    rear = design.body_length - (fixed_unit.position - design.rx.length)
    sequence = obstacle_sequence(lengths, angles, held, speed, duration, dt,
                                 design.robot_width, design.body_length, min_length=rear)
    placed = []
    for i in range(len(sequence.times)):
        moved = [dataclasses.replace(u, position=float(s)) for u, s in
                 zip(design.units[:-1], sequence.joints[i, 1:-1], strict=True)]
        placed.append((dataclasses.replace(design, units=(*moved, fixed_unit)),
                       sequence.posture(i)))
    return sequence, placed
