"""Figures of the posture models: the serpenoid fitting study and obstacle-aided locomotion.

Uses matplotlib's object API (:class:`matplotlib.figure.Figure`, no pyplot); write the
figures with :func:`wptskin.report.figure_files.save_figure`. Lengths are drawn in cm.
Each function draws a new figure, or into the axes (``ax=``) or figure (``fig=``) given.

Examples
--------
>>> from wptskin.posture import fitting_study
>>> from wptskin.studies import PAPER_FITTING
>>> study = fitting_study(**{**PAPER_FITTING, "n_draws": 5}, n_phases=4, n_points=61)
>>> fig = fitting_figure(study)
>>> [ax.get_title(loc="left")[:3] for ax in fig.axes]
['(a)', '(b)', '(c)', '(d)', '(e)']
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from wptskin.posture import (
    FittingStudy,
    ObstacleSequence,
    fitting_rmse,
    gait_posture,
    serpenoid_points,
    winding_angle,
)
from wptskin.report._canvas import axes_or_new, figure_or_new
from wptskin.report.marks import Mark
from wptskin.report.study_figures import draw_marks, zoom_efficiency

__all__ = ["fitting_figure", "obstacle_figure", "posture_figure", "bending_figure", "gait_figure"]

_SERPENOID_COLOUR = "0.7"
_EQUAL_COLOUR = "#1f5fa8"
_RANDOM_COLOUR = "#b5651d"
_HELD_COLOUR = "#2e8b57"
_LETTERS = "abcdefghijklmnopqrstuvwxyz"


def fitting_figure(study: FittingStudy, phase: float = 0.0, *, fig=None) -> Figure:
    """RMSE against N, and the fitted arc chains over the serpenoid.

    Parameters
    ----------
    study : FittingStudy
        From :func:`wptskin.posture.fitting_study`.
    phase : float, optional
        omega t [rad] of the drawn chains (panels b onwards).
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new figure,
        12 in wide).

    Returns
    -------
    matplotlib.figure.Figure
        (a) RMSE [cm] against the number of segments N: equal segments (cycle average,
        and at ``phase``) and random segments (mean over the draws, with the min-max range
        as error bars); (b), (c), ... one panel per N: the serpenoid trimmed to the body
        (grey) and the chain of N equal arcs (blue, joints as dots), head-registered (both
        leave the head at the origin in the same direction) and drawn with the
        serpenoid's axis along +x, titled with the RMSE at ``phase``.
    """
    counts = np.asarray(study.segment_counts)
    table = study.table()
    fig = figure_or_new(fig, (12, 1.6 * max(len(counts), 3) + 0.8))
    grid = fig.add_gridspec(len(counts), 2, width_ratios=[1.0, 1.6])
    ax = fig.add_subplot(grid[:, 0])
    equal_at = np.array([fitting_rmse(np.full(n, study.total_length / n), study.alpha0,
                                      study.quarter_length, phase, study.n_points,
                                      study.align) for n in counts])
    ax.plot(counts, 100 * table["equal_mean"], "o-", color=_EQUAL_COLOUR,
            label="equal segments, cycle mean")
    ax.plot(counts, 100 * equal_at, "o:", color=_EQUAL_COLOUR, mfc="white",
            label=f"equal segments, \u03c9t = {phase:.2f} rad")
    mean = 100 * table["random_mean"]
    ax.errorbar(counts + 0.05, mean, yerr=[mean - 100 * table["random_min"],
                                           100 * table["random_max"] - mean],
                fmt="s--", color=_RANDOM_COLOUR, capsize=3,
                label=f"random segments ({study.random_rmse.shape[1]} draws): mean, "
                      f"min-max")
    ax.set_xticks(counts)
    ax.set_xlabel("number of segments N")
    ax.set_ylabel("RMSE [cm]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"(a) fitting error ({study.align} registration)", loc="left")

    s = np.linspace(0.0, study.total_length, study.n_points)
    serp = 100 * serpenoid_points(phase, s, study.alpha0, study.quarter_length, 1.0,
                                  frame="axis")
    # draw in the serpenoid's axis frame: turn the head-registered chain by alpha(t, 0)
    turn = float(winding_angle(phase, 0.0, study.alpha0, study.quarter_length, 1.0))
    rotation = np.array([[np.cos(turn), -np.sin(turn), 0.0],
                         [np.sin(turn), np.cos(turn), 0.0], [0.0, 0.0, 1.0]])
    for row, n in enumerate(counts):
        panel = fig.add_subplot(grid[row, 1])
        lengths = np.full(n, study.total_length / n)
        chain = gait_posture(phase, lengths, study.alpha0, study.quarter_length, 1.0)
        pts = 100 * chain.frame(s)[0] @ rotation.T
        joints = 100 * chain.joint_positions @ rotation.T
        panel.plot(serp[:, 0], serp[:, 1], color=_SERPENOID_COLOUR, lw=4,
                   label="serpenoid")
        panel.plot(pts[:, 0], pts[:, 1], color=_EQUAL_COLOUR, lw=1.5, label=f"{n} arcs")
        panel.plot(joints[:, 0], joints[:, 1], "o", color=_EQUAL_COLOUR, ms=4)
        rmse = fitting_rmse(lengths, study.alpha0, study.quarter_length, phase,
                            study.n_points, "head")
        panel.set_title(f"({_LETTERS[row + 1]}) N = {n}: RMSE {100 * rmse:.2f} cm "
                        f"(head registration)", loc="left", fontsize=9)
        panel.set_aspect("equal")
        panel.set_ylabel("y [cm]")
        panel.legend(fontsize=7, loc="upper right")
        if row == len(counts) - 1:
            panel.set_xlabel("x [cm]")
    fig.suptitle(f"Arc-chain fit of the serpenoid: L_all = {100 * study.total_length:g} cm, "
                 f"l = {100 * study.quarter_length:g} cm, \u03b1\u2080 = {study.alpha0:g} rad")
    return fig


def obstacle_figure(sequence: ObstacleSequence, snapshots: int = 5, *, fig=None) -> Figure:
    """Snapshots of obstacle-aided locomotion and the joint positions over time.

    Parameters
    ----------
    sequence : ObstacleSequence
        From :func:`wptskin.posture.obstacle_sequence`.
    snapshots : int, optional
        Number of postures drawn, equally spaced in time over the first travel.
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new 11 x 4.5 in figure).

    Returns
    -------
    matplotlib.figure.Figure
        (a) the postures (body frame, head at the origin along +x), the held section in
        green; (b) the arc length of every joint unit against time [cm], with the resets
        marked.
    """
    fig = figure_or_new(fig, (11, 4.5))
    shape_ax, time_ax = fig.subplots(1, 2, width_ratios=[1.4, 1.0])
    j, k = sequence.held
    first = np.flatnonzero(sequence.times <= sequence.travel_time + 1e-12)
    picks = np.unique(np.linspace(first[0], first[-1], max(snapshots, 1)).round().astype(int))
    for n, index in enumerate(picks):
        chain = sequence.posture(index)
        s = np.linspace(0.0, chain.total_length, 400)
        pts = 100 * chain.frame(s)[0]
        shade = 0.25 + 0.6 * n / max(len(picks) - 1, 1)
        shape_ax.plot(pts[:, 0], pts[:, 1], color=str(round(1 - shade, 3)), lw=1)
        lo, hi = chain.joints[j], chain.joints[k]
        inside = (s >= lo) & (s <= hi)
        shape_ax.plot(pts[inside, 0], pts[inside, 1], color=_HELD_COLOUR, lw=2.5,
                      label="held section" if n == 0 else None)
        units = 100 * chain.joint_positions[1:]
        shape_ax.plot(units[:, 0], units[:, 1], "o", color="k", ms=3)
    shape_ax.set_aspect("equal")
    shape_ax.set_xlabel("x [cm]")
    shape_ax.set_ylabel("y [cm]")
    shape_ax.legend(fontsize=8)
    shape_ax.set_title(f"(a) {len(picks)} postures over one travel", loc="left")

    joints = 100 * sequence.joints
    for unit in range(1, joints.shape[1]):
        held = j <= unit <= k
        time_ax.plot(sequence.times, joints[:, unit], color=_HELD_COLOUR if held else "0.4",
                     lw=1.8 if held else 1.0, label=f"unit {unit}")
    for t in sequence.reset_times:
        time_ax.axvline(t, color="0.6", ls=":", lw=1)
    time_ax.set_xlabel("time [s]")
    time_ax.set_ylabel("arc length from the head [cm]")
    time_ax.legend(fontsize=7)
    time_ax.set_title("(b) joint units (held in green), resets dotted", loc="left")
    return fig


_TX, _RX, _LOOP = "#b5651d", "#1f5fa8", "#2e8b57"


def posture_figure(design, chain, coils, title: str = "", *, ax=None) -> Figure:
    """The robot's centreline and its coils drawn to scale, seen from above.

    Parameters
    ----------
    design : Design
        The design (for the roles and unit names of the coils).
    chain : ArcChain
        The posture.
    coils : list of Filament
        ``design.coils(chain, ...)``.
    title : str, optional
        Figure title.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (of a figure of yours) instead of a new 8 x 6 in figure.

    Returns
    -------
    matplotlib.figure.Figure
        Centreline with its joints, the TX, the RX coils (named) and any drive loop, in
        cm; the figure of ``ax`` if one was given.
    """
    fig, ax = axes_or_new(ax, (8, 6))
    s = np.linspace(0, chain.total_length, 400)
    pos = chain.frame(s)[0]
    ax.plot(100 * pos[:, 0], 100 * pos[:, 1], color="0.6", ls="--", lw=0.9,
            label="body centreline")
    joints = chain.joint_positions
    ax.plot(100 * joints[:, 0], 100 * joints[:, 1], "o", color="0.4", ms=3,
            label="arc joints")
    colours = {"tx": _TX, "rx": _RX, "drive": _LOOP}
    labels = {"tx": "TX", "rx": "RX", "drive": "drive loop"}
    seen = set()
    for coil, role in zip(coils, design.roles, strict=True):
        pts = 100 * coil.points
        ax.plot(pts[:, 0], pts[:, 1], color=colours[role], lw=1.0 if role == "tx" else 1.4,
                label=None if role in seen else labels[role])
        seen.add(role)
    rx = [c for c, role in zip(coils, design.roles, strict=True) if role == "rx"]
    for coil, unit in zip(rx, design.units, strict=True):
        centre = 100 * coil.points.mean(axis=0)
        ax.annotate(unit.name, centre[:2], xytext=(0, 10), textcoords="offset points",
                    ha="center", fontsize=8, color=_RX)
    ax.set_aspect("equal")
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("y [cm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(title or f"{design.name}: posture (head at the origin, heading +x)",
                 fontsize=10)
    return fig


def _bending_groups(rows):
    """The rows of a bending study by (shape, side): lists of (radius [cm], StudyRow)."""
    groups = {}
    for r in rows[1:]:
        shape = getattr(r, "shape", None) or r.name.split()[0]
        radius = getattr(r, "radius", None)
        radius = float(r.name.split("=")[1].split()[0]) if radius is None else 100 * radius
        groups.setdefault((shape, getattr(r, "side", None)), []).append((radius, r))
    return groups


def bending_figure(rows, design, marks: Sequence[Mark] = (), *, fig=None) -> Figure:
    """Efficiency and TX inductance against bending radius for C and S shapes.

    Parameters
    ----------
    rows : list of StudyRow
        From :func:`wptskin.link.bending.bending_study` ("straight" first; with a side wall,
        rows for its convex and concave sides, ``StudyRow.side``).
    design : Design
        The design.
    marks : sequence of Mark, optional
        Reference values on the efficiency panels
        (:func:`~wptskin.report.study_figures.draw_marks`): ``y`` an efficiency [1],
        ``x`` a bending radius [m] or None for a line (the lowest efficiency measured in
        any bend, say).
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new 10 x 4 in
        figure, 15 x 4 in on a side wall).

    Returns
    -------
    matplotlib.figure.Figure
        On the top wall: (a) maximum (matched: ``joint_loop``, or ``joint_direct``
        without a drive loop) and fixed-tuning (``fixed_efficiency``) total efficiency vs
        radius [cm], the straight body as a line, the axis zoomed to the curves and the
        marks (:func:`~wptskin.report.study_figures.zoom_efficiency`); (b) the change of
        L_TX [%]. On a side wall: (a) the same with the wall on the convex side of the
        bend (for an S, of its head-side half), (b) on the concave side, each with the
        lowest RX alone (``pair_direct``) dotted, on one efficiency axis; (c) the change
        of L_TX for both sides (convex solid, concave dashed).
    """
    straight = rows[0].result
    groups = _bending_groups(rows)
    sides = list(dict.fromkeys(side for _, side in groups))
    on_wall = sides != [None]
    fig = figure_or_new(fig, (15 if on_wall else 10, 4))
    panels = [fig.add_subplot(1, len(sides) + 1, i + 1) for i in range(len(sides) + 1)]
    effs, ind = panels[:-1], panels[-1]
    drive = "loop" if design.drive_loop is not None else "direct"
    shown = [100 * straight.joint_as_driven]
    for eff, side in zip(effs, sides, strict=True):
        prefix = "" if side is None else f", {side}"
        for shape, marker, colour in (("C", "o", "C0"), ("S", "s", "C1")):
            picked = groups.get((shape, side), [])
            if not picked:
                continue
            radius = [x for x, _ in picked]
            matched = [100 * r.result.joint_as_driven for _, r in picked]
            line, = eff.plot(radius, matched, marker=marker, color=colour,
                             label=f"{shape}{prefix}: matched maximum (joint_{drive})")
            shown += matched
            if picked[0][1].result.fixed_efficiency is not None:
                fixed = [100 * r.result.fixed_efficiency for _, r in picked]
                eff.plot(radius, fixed, ls="--", marker=marker, color=line.get_color(),
                         label=f"{shape}{prefix}: capacitors and loads of the straight body")
                shown += fixed
            if on_wall and picked[0][1].result.pair_direct is not None:
                lowest = [100 * np.min(r.result.pair_direct) for _, r in picked]
                eff.plot(radius, lowest, ls=":", marker=marker, color=line.get_color(),
                         label=f"{shape}{prefix}: lowest RX alone, TX driven (pair_direct)")
                shown += lowest
            ind.plot(radius, [100 * (r.result.tx_inductance / straight.tx_inductance - 1)
                              for _, r in picked], marker=marker, color=colour,
                     ls="--" if side == "concave" else "-", label=f"{shape}{prefix}")
        eff.axhline(100 * straight.joint_as_driven, color="0.4", lw=0.8, ls=":",
                    label=f"straight (joint_{drive})")
        if on_wall and straight.pair_direct is not None:
            shown.append(100 * np.min(straight.pair_direct))
    for eff in effs:
        shown += draw_marks(eff, marks)
    for k, (eff, side) in enumerate(zip(effs, sides, strict=True)):
        zoom_efficiency(eff, shown)
        eff.set_xlabel("bending radius [cm]")
        eff.set_ylabel("total efficiency into all RX [%]" if not on_wall else
                       "efficiency [%]")
        where = "" if side is None else f", TX on the {side} wall"
        eff.set_title(f"({_LETTERS[k]}) efficiency under bending{where}", loc="left",
                      fontsize=10)
        eff.legend(fontsize=6 if on_wall else 7)
        eff.grid(alpha=0.3)
    ind.axhline(0, color="0.4", lw=0.8)
    ind.set_xlabel("bending radius [cm]")
    ind.set_ylabel("change of L_TX [%]")
    ind.set_title(f"({_LETTERS[len(effs)]}) TX inductance", loc="left", fontsize=10)
    ind.legend(fontsize=8)
    ind.grid(alpha=0.3)
    wall = ", TX on a side wall" if on_wall else ""
    fig.suptitle(f"{design.name}: efficiency and L_TX under C and S bends (centred on "
                 f"{design.units[0].name}{wall})")
    return fig


def gait_figure(phases, results, design, *, fig=None) -> Figure:
    """Coupling and efficiency of every RX over one gait cycle.

    Parameters
    ----------
    phases : ndarray
        omega t of each posture [rad].
    results : list of PostureResult
        From :func:`wptskin.link.bending.gait_series`.
    design : Design
        The design.
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new 10 x 4 in figure).

    Returns
    -------
    matplotlib.figure.Figure
        (a) k(t) per RX; (b) the maximum efficiency per RX (``pair_loop``, or
        ``pair_direct`` without a drive loop) and the total (``joint_loop`` or
        ``joint_direct``), with the fixed-tuning total (``fixed_efficiency``) dashed.
    """
    fig = figure_or_new(fig, (10, 4))
    kax, eax = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    k = np.array([r.coupling for r in results])
    eta = np.array([r.pair_as_driven for r in results])
    deg = np.degrees(phases)
    drive = "loop" if design.drive_loop is not None else "direct"
    for i, unit in enumerate(design.units):
        kax.plot(deg, k[:, i], marker=".", label=unit.name)
        eax.plot(deg, 100 * eta[:, i], marker=".", label=f"{unit.name} alone (pair_{drive})")
    eax.plot(deg, [100 * r.joint_as_driven for r in results], color="k",
             label=f"all RX, matched (joint_{drive})")
    if results[0].fixed_efficiency is not None:
        eax.plot(deg, [100 * r.fixed_efficiency for r in results], color="k", ls="--",
                 label="all RX, straight-body tuning")
    for ax, label in ((kax, "coupling coefficient k"), (eax, "efficiency [%]")):
        ax.set_xlabel("gait phase omega t [deg]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    kax.set_title("(a) coupling over a serpentine cycle", loc="left", fontsize=10)
    eax.set_title("(b) efficiency over the cycle", loc="left", fontsize=10)
    return fig
