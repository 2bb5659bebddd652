"""Where a figure function draws: into the caller's axes or figure, or a new figure.

Every figure function of :mod:`wptskin.report` takes ``ax=`` (one axes) or ``fig=``
(several axes, a :class:`~matplotlib.figure.Figure` or
:class:`~matplotlib.figure.SubFigure`) so that users can compose them; given None, it
draws a new figure of its own size with matplotlib's constrained layout.
"""

from __future__ import annotations

from matplotlib.figure import Figure

__all__ = ["axes_or_new", "figure_or_new"]


def axes_or_new(ax, figsize: tuple[float, float]):
    """The figure of ``ax`` and ``ax``, or a new figure of ``figsize`` [in] and its axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        The caller's axes.
    figsize : (float, float)
        Width and height of a new figure [in].

    Returns
    -------
    (matplotlib.figure.Figure, matplotlib.axes.Axes)
        ``(ax.figure, ax)``, or a new constrained-layout figure and its one axes.
    """
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.add_subplot()


def figure_or_new(fig, figsize: tuple[float, float]):
    """``fig``, or a new constrained-layout figure of ``figsize`` [in] if it is None."""
    return Figure(figsize=figsize, layout="constrained") if fig is None else fig
