"""Figures of the power chain: the waterfall of a budget, and power over a gait.

Uses matplotlib's object API (no pyplot); write with
:func:`wptskin.report.figure_files.save_figure`. Each function draws a new figure, or
into the axes (``ax=``) or figure (``fig=``) given. The budget as text:
:func:`wptskin.report.text.budget_text`.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from wptskin.report._canvas import axes_or_new, figure_or_new

__all__ = ["waterfall_figure", "gait_power_figure"]

_LOSS, _GAIN, _TOTAL = "#b5651d", "#2e8b57", "#1f5fa8"


def waterfall_figure(budget, title: str = "", *, ax=None) -> Figure:
    """Where the watts go: the supply, each loss taken off in turn, the delivered power.

    Parameters
    ----------
    budget : PowerBudget
        From :func:`wptskin.power.budget.operating_point`.
    title : str, optional
        The figure's title.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (of a figure of yours) instead of a new figure (9 in wide,
        0.32 in per bar).

    Returns
    -------
    matplotlib.figure.Figure
        A horizontal waterfall: the supply bar (blue), each loss as a brown bar ending
        where the power left after it begins, the power delivered to each unit (green),
        each bar labelled in W and in percent of the input; the figure of ``ax`` if one
        was given.
    """
    rows = [r for r in budget.stages() if r[1] > 1e-6 or r[0] == "DC supply"]
    supply = rows[0][1]
    fig, ax = axes_or_new(ax, (9, 0.32 * len(rows) + 1.6))
    level = supply
    for y, (name, value) in enumerate(rows):
        if name == "DC supply":
            left, colour = 0.0, _TOTAL
        elif name.startswith("delivered"):
            left, colour = level - value, _GAIN
            level -= value
        else:
            left, colour = level - value, _LOSS
            level -= value
        ax.barh(y, value, left=left, color=colour, height=0.7)
        ax.annotate(f"{value:.2f} W ({100 * value / supply:.1f} %)",
                    (left + value, y), xytext=(3, 0), textcoords="offset points",
                    va="center", fontsize=7)
    ax.set_yticks(range(len(rows)), [name for name, _ in rows], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, supply * 1.25)
    ax.set_xlabel("power [W]")
    ax.grid(axis="x", alpha=0.3)
    ax.set_title(title or f"power budget: {budget.delivered_power:.2f} W delivered of "
                 f"{supply:.2f} W ({100 * budget.efficiency:.1f} %)")
    return fig


def gait_power_figure(result, title: str = "", *, fig=None) -> Figure:
    """Power to each joint unit and its cell's charge over a gait.

    Parameters
    ----------
    result : GaitPower
        From :func:`wptskin.power.gait.gait_power`.
    title : str, optional
        The figure's title.
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new 10 x 8 in figure).

    Returns
    -------
    matplotlib.figure.Figure
        (a) power from the link into each unit's battery board and the power its load
        received [W]; (b) power into (+) or out of (-) each cell [W]; (c) each cell's
        state of charge [%], brown-outs marked with red crosses.
    """
    t = result.times
    fig = figure_or_new(fig, (10, 8))
    ax_p, ax_c, ax_q = fig.subplots(3, 1, sharex=True)
    for k, name in enumerate(result.names):
        line, = ax_p.step(t, result.board_input[:, k], where="post", label=f"{name}: link")
        ax_p.step(t, result.load[:, k], where="post", ls="--", color=line.get_color(),
                  label=f"{name}: load")
        ax_c.step(t, result.cell[:, k], where="post", color=line.get_color(), label=name)
        edges = np.append(t, t[-1] + (t[-1] - t[-2] if len(t) > 1 else 1.0))
        ax_q.plot(edges, 100 * result.charge[:, k], color=line.get_color(), label=name)
        out = result.browned_out[:, k]
        if np.any(out):
            ax_q.plot(t[out], 100 * result.charge[1:, k][out], "x", color="red", ms=7)
    ax_p.set_title("(a) power into each battery board (link) and to each load", loc="left")
    ax_p.set_ylabel("power [W]")
    ax_c.set_title("(b) cell power: + charging, - discharging", loc="left")
    ax_c.set_ylabel("power [W]")
    ax_c.axhline(0, color="0.7", lw=0.8)
    ax_q.set_title("(c) state of charge" + (" (x: brown-out)" if np.any(
        result.browned_out) else ""), loc="left")
    ax_q.set_ylabel("charge [%]")
    ax_q.set_xlabel("time [s]")
    for ax in (ax_p, ax_c, ax_q):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3, loc="best")
    fig.suptitle(title or f"{result.gait} gait")
    return fig
