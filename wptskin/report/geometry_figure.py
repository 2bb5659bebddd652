"""The geometry drawing of a design: top and side views with dimensions.

Uses matplotlib's object API (:class:`matplotlib.figure.Figure`, no pyplot), so it never
touches global state or needs a display; write the figure with
:func:`wptskin.report.figure_files.save_figure`.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from wptskin.design import Design
from wptskin.geometry import Filament
from wptskin.report._canvas import figure_or_new
from wptskin.units import format_quantity

__all__ = ["geometry_figure", "plane_crossings"]

_TX_COLOUR = "#b5651d"
_RX_COLOUR = "#1f5fa8"
_LOOP_COLOUR = "#2e8b57"


def geometry_figure(design: Design, *, fig=None) -> Figure:
    """Draw the coils of a design in top view, side view, an RX detail and a cross-section.

    Parameters
    ----------
    design : Design
        The design; coils are placed for the straight body.
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new 11 x 7.5 in
        figure).

    Returns
    -------
    matplotlib.figure.Figure
        Four panels, all in cm: (a) top view of the whole skin, (b) side view with the
        height exaggerated, (c) one RX coil in top view, (d) the cross-section through the
        first RX at true scale, with the TX-RX distance.
    """
    coils = design.coils()
    tx = coils[0]
    rxs = [c for c, role in zip(coils, design.roles, strict=True) if role == "rx"]
    loops = [c for c, role in zip(coils, design.roles, strict=True) if role == "drive"]
    fig = figure_or_new(fig, (11, 7.5))
    grid = fig.add_gridspec(2, 3, height_ratios=[1.0, 1.1])
    top = fig.add_subplot(grid[0, :])
    side = fig.add_subplot(grid[1, 0])
    detail = fig.add_subplot(grid[1, 1])
    section = fig.add_subplot(grid[1, 2])
    fig.suptitle(f"{design.name}: coil geometry (straight body, {len(rxs)} joint units)")

    # (a) top view
    half_body = 100 * design.body_length / 2
    top.axhspan(-100 * design.tx.width / 2 - 1, 100 * design.tx.width / 2 + 1,
                xmin=0, xmax=1, color="0.93", zorder=0, label="skin (TX width + 1 cm)")
    top.plot([-half_body, half_body], [0, 0], color="0.6", lw=0.8, ls="--", zorder=1,
             label=f"body centreline ({format_quantity(design.body_length, 'cm')})")
    _path(top, tx, (0, 1), _TX_COLOUR, "TX")
    for loop in loops:
        _path(top, loop, (0, 1), _LOOP_COLOUR, "drive loop")
    for i, rx in enumerate(rxs):
        _path(top, rx, (0, 1), _RX_COLOUR, "RX" if i == 0 else None)
        x = 100 * (design.units[i].position - design.body_length / 2)
        top.annotate(f"{design.units[i].name}\ns = "
                     f"{format_quantity(design.units[i].position, 'cm')}",
                     (x, 100 * design.rx.width / 2),
                     xytext=(0, 6), textcoords="offset points", ha="center", fontsize=8,
                     color=_RX_COLOUR)
    _dimension(top, (-100 * design.tx.length / 2, -100 * design.tx.width / 2 - 2.0),
               (100 * design.tx.length / 2, -100 * design.tx.width / 2 - 2.0),
               f"TX length {format_quantity(design.tx.length, 'cm')}")
    _dimension(top, (-100 * design.tx.length / 2 - 1.5, -100 * design.tx.width / 2),
               (-100 * design.tx.length / 2 - 1.5, 100 * design.tx.width / 2),
               f"width {format_quantity(design.tx.width, 'cm')}", vertical=True)
    top.set_aspect("equal")
    top.set_xlim(-half_body - 3, half_body + 3)
    top.set_ylim(-100 * design.tx.width / 2 - 4.5, 100 * design.tx.width / 2 + 4)
    top.set_xlabel("x along the body [cm] (head at left)")
    top.set_ylabel("y [cm]")
    top.set_title("(a) top view", loc="left", fontsize=10)
    top.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), fontsize=8, ncols=4,
               frameon=False)

    # (b) side view, height exaggerated
    _path(side, tx, (0, 2), _TX_COLOUR, None)
    for loop in loops:
        _path(side, loop, (0, 2), _LOOP_COLOUR, None)
    for rx in rxs:
        _path(side, rx, (0, 2), _RX_COLOUR, None)
    side.set_xlabel("x [cm]")
    side.set_ylabel("z [cm] (exaggerated)")
    side.set_title(f"(b) side view: TX {design.tx.turns:g} turns {design.tx.winding}, "
                   f"pitch {format_quantity(design.tx.pitch, 'mm')}", loc="left", fontsize=10)
    side.set_xlim(-half_body - 2, half_body + 2)
    zmin = -100 * design.tx_rx_distance
    zmax = 100 * max(c.points[:, 2].max() for c in coils)
    pad = 0.25 * (zmax - zmin)
    side.set_ylim(zmin - pad, zmax + pad)
    side.grid(alpha=0.3)
    _dimension(side, (-half_body, zmin), (-half_body, 0.0),
               format_quantity(design.tx_rx_distance, "mm"), vertical=True)

    # (c) RX detail
    rx = design.rx.filament("RX")
    _path(detail, rx, (0, 1), _RX_COLOUR, None)
    s = 100 * design.rx.length / 2
    _dimension(detail, (-s, -s - 0.5), (s, -s - 0.5),
               f"{format_quantity(design.rx.length, 'cm')}")
    detail.set_aspect("equal")
    detail.set_xlim(-s - 0.8, s + 0.8)
    detail.set_ylim(-s - 1.2, s + 0.8)
    detail.set_xlabel("x [cm]")
    detail.set_ylabel("y [cm]")
    detail.set_title(f"(c) RX: {design.rx.turns:g} turns, pitch "
                     f"{format_quantity(design.rx.pitch, 'mm')}, {design.rx.winding}",
                     loc="left", fontsize=10)

    # (d) cross-section through the first RX (plane x = its centre), true scale
    x0 = design.units[0].position - design.body_length / 2 if rxs else 0.0
    for f, colour in [(tx, _TX_COLOUR), *[(r, _RX_COLOUR) for r in rxs[:1]]]:
        for y, z in plane_crossings(f, x0):
            section.add_patch(Circle((100 * y, 100 * z), 100 * f.wire_radius, color=colour))
    w = 100 * design.tx.width / 2
    _dimension(section, (w + 0.6, zmin), (w + 0.6, 0.0),
               f"{format_quantity(design.tx_rx_distance, 'mm')}", vertical=True)
    section.set_aspect("equal")
    section.set_xlim(-w - 0.8, w + 1.8)
    section.set_ylim(zmin - 0.6, zmax + 0.6)
    section.set_xlabel("y [cm]")
    section.set_ylabel("z [cm]")
    section.set_title("(d) section at the first RX (true scale)", loc="left", fontsize=10)
    section.grid(alpha=0.3)
    return fig


def _path(ax, f: Filament, axes: tuple[int, int], colour: str, label) -> None:
    pts = 100 * f.points[:, axes]
    if f.closed:
        pts = np.vstack([pts, pts[:1]])
    ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=1.2, label=label)


def _dimension(ax, start, end, text: str, vertical: bool = False) -> None:
    ax.annotate("", xy=end, xytext=start,
                arrowprops={"arrowstyle": "<->", "color": "0.25", "lw": 0.8,
                            "shrinkA": 0, "shrinkB": 0})
    mid = ((start[0] + end[0]) / 2, (start[1] + end[1]) / 2)
    ax.annotate(text, mid, xytext=(4, 0) if vertical else (0, -3),
                textcoords="offset points", ha="left" if vertical else "center",
                va="center" if vertical else "top", fontsize=8, color="0.15",
                rotation=90 if vertical else 0)


def plane_crossings(f: Filament, x0: float) -> np.ndarray:
    """Points (y, z) [m] where the filament's segments cross the plane x = x0, shape (k, 2)."""
    seg = f.segments
    xa, xb = seg[:, 0, 0], seg[:, 1, 0]
    hit = (np.minimum(xa, xb) <= x0) & (np.maximum(xa, xb) > x0) & (xa != xb)
    t = (x0 - xa[hit]) / (xb[hit] - xa[hit])
    return (seg[hit, 0] + t[:, None] * (seg[hit, 1] - seg[hit, 0]))[:, 1:]
