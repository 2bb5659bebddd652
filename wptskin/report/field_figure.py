"""Maps of the TX's magnetic field: a cross-section through an RX and the RX plane."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from wptskin.design import Design
from wptskin.em import magnetic_field
from wptskin.report._canvas import figure_or_new
from wptskin.report.geometry_figure import plane_crossings

__all__ = ["field_maps", "field_figure"]


def field_maps(design: Design, current: float = 1.0, resolution: int = 121):
    """|B| of the TX alone in two planes [T].

    Parameters
    ----------
    design : Design
        The design; coils placed for the straight body.
    current : float, optional
        TX current amplitude [A].
    resolution : int, optional
        Grid points along the longer side of each map.

    Returns
    -------
    dict
        ``"section"``: (y, z, B) in the plane x = the first RX's centre, spanning twice
        the TX width and from below the RX to above the TX [m, m, T], B of shape
        (nz, ny, 3);
        ``"rx_plane"``: (x, y, |B|) in the plane of the RX coils [m, m, T];
        ``"rx_centres"``: |B| at each RX centre [T].
    """
    tx = design.coils()[0]
    x0 = design.units[0].position - design.body_length / 2
    w, zr = design.tx.width, design.tx_rx_distance
    ztop = float(tx.points[:, 2].max())
    ys = np.linspace(-w, w, resolution)
    zs = np.linspace(-2 * zr, ztop + zr, max(resolution * 3 // 4, 2))
    yy, zz = np.meshgrid(ys, zs)
    section = magnetic_field([tx], [current], np.stack([np.full_like(yy, x0), yy, zz], -1))
    half = design.body_length / 2
    xs = np.linspace(-half, half, resolution)
    ys2 = np.linspace(-w, w, max(resolution // 4, 2))
    xx, yy2 = np.meshgrid(xs, ys2)
    plane = magnetic_field([tx], [current], np.stack([xx, yy2, np.full_like(xx, -zr)], -1))
    centres = np.array([[u.position - half, 0.0, -zr] for u in design.units])
    at_rx = np.linalg.norm(magnetic_field([tx], [current], centres), axis=-1)
    return {"section": (ys, zs, section),
            "rx_plane": (xs, ys2, np.linalg.norm(plane, axis=-1)), "rx_centres": at_rx}


def field_figure(design: Design, current: float = 1.0, resolution: int = 121, *,
                 fig=None) -> Figure:
    """Draw :func:`field_maps`: the section at the first RX and the RX plane, in uT.

    Parameters
    ----------
    design, current, resolution
        As for :func:`field_maps`.
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new 11 x 6.5 in
        figure).

    Returns
    -------
    matplotlib.figure.Figure
        Two log-scaled |B| maps with the coils' wires marked and a shared colour bar.
    """
    maps = field_maps(design, current, resolution)
    coils = design.coils()
    fig = figure_or_new(fig, (11, 6.5))
    grid = fig.add_gridspec(2, 1, height_ratios=[1.2, 1.0])
    ax1, ax2 = fig.add_subplot(grid[0]), fig.add_subplot(grid[1])
    ys, zs, vec = maps["section"]
    b1 = np.linalg.norm(vec, axis=-1)
    xs, ys2, b2 = maps["rx_plane"]
    lo = max(min(b1.min(), b2.min()), 1e-3 * max(b1.max(), b2.max())) * 1e6
    norm = LogNorm(vmin=lo, vmax=max(b1.max(), b2.max()) * 1e6)
    # The colour maps are images inside a vector PDF (thousands of quads drawn one by
    # one cost a second and make a slow page); lines, markers and text stay vectors.
    mesh = ax1.pcolormesh(100 * ys, 100 * zs, 1e6 * b1, norm=norm, cmap="viridis",
                          shading="auto", rasterized=True)
    ax1.streamplot(100 * ys, 100 * zs, vec[..., 1], vec[..., 2], color="white",
                   linewidth=0.5, density=1.2, arrowsize=0.6)
    x0 = design.units[0].position - design.body_length / 2
    for f, colour in [(coils[0], "#ff9f43"), (coils[1], "white")]:
        for y, z in plane_crossings(f, x0):
            ax1.plot(100 * y, 100 * z, "o", ms=3, color=colour, mec="black", mew=0.4)
    ax1.set_aspect("equal")
    ax1.set_xlabel("y [cm]")
    ax1.set_ylabel("z [cm]")
    ax1.set_title(f"(a) |B| in the section through {design.units[0].name} (TX wires orange, "
                  "RX wires white)", loc="left", fontsize=10)
    ax2.pcolormesh(100 * xs, 100 * ys2, 1e6 * b2, norm=norm, cmap="viridis",
                   shading="auto", rasterized=True)
    for f in (c for c, role in zip(coils, design.roles, strict=True) if role == "rx"):
        pts = 100 * f.points
        ax2.plot(pts[:, 0], pts[:, 1], color="white", lw=0.8)
    ax2.set_aspect("equal")
    ax2.set_xlabel("x along the body [cm]")
    ax2.set_ylabel("y [cm]")
    ax2.set_title(f"(b) |B| in the RX plane, {100 * design.tx_rx_distance:g} cm below the "
                  "TX", loc="left", fontsize=10)
    bar = fig.colorbar(mesh, ax=[ax1, ax2], shrink=0.9)
    bar.set_label(f"|B| [uT] for {current:g} A in the TX (RX open)")
    fig.suptitle(f"{design.name}: magnetic field of the TX")
    return fig
