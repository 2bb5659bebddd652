"""Figures of the design studies that have no figure of their own elsewhere.

Uses matplotlib's object API (no pyplot).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["width_figure"]


def width_figure(rows, title: str = "") -> Figure:
    """Maximum efficiency against the TX width, without and with the motors.

    Parameters
    ----------
    rows : list of (width [m], without [1], with [1])
        From :func:`wptskin.studies.width` (NaN "with" values are not drawn).
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        Efficiency [%] against width [cm], the best width of each curve marked.
    """
    w = np.array([r[0] for r in rows]) * 100
    fig = Figure(figsize=(7, 4.2), layout="constrained")
    ax = fig.add_subplot()
    for values, label, marker in ((np.array([r[1] for r in rows]), "without motors", "o"),
                                  (np.array([r[2] for r in rows]), "with motors", "s")):
        if np.all(np.isnan(values)):
            continue
        line, = ax.plot(w, 100 * values, marker + "-", mfc="none", label=label)
        best = int(np.nanargmax(values))
        ax.annotate(f"best {w[best]:g} cm", (w[best], 100 * values[best]),
                    xytext=(0, 8), textcoords="offset points", ha="center", fontsize=8,
                    color=line.get_color())
    ax.set_xlabel("TX width [cm]")
    ax.set_ylabel("maximum efficiency, all RX [%]")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title or "efficiency against the TX width (the paper's Fig. 3c)")
    return fig
