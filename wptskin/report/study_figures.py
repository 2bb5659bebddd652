"""Figures of the design studies that have no figure of their own elsewhere.

Uses matplotlib's object API (no pyplot). Also the helpers the study figures share:
:func:`draw_marks` draws reference values (:class:`~wptskin.report.marks.Mark`) and
:func:`zoom_efficiency` fits an efficiency axis to what it shows.

Examples
--------
>>> from wptskin.link.environment import WidthPoint, WidthStudy
>>> from wptskin.link.measures import Measure
>>> from wptskin.report.marks import Mark
>>> study = WidthStudy(measure=Measure(name="pair_direct"), unit="unit 1", metal=("motors",),
...                    loop_rule=None, points=tuple(
...     WidthPoint(width=w, efficiency=e, efficiency_with_metal=m)
...     for w, e, m in [(0.02, 0.72, 0.70), (0.04, 0.78, 0.77), (0.06, 0.71, 0.70)]))
>>> ax = width_figure(study, marks=[Mark(0.74, "paper: 4 cm", x=0.04)]).axes[0]
>>> [t.get_text() for t in ax.get_legend().get_texts()]
['without motors', 'with motors', 'paper: 4 cm']
>>> ax.get_ylabel()
'maximum efficiency, pair_direct [%]'
>>> [round(float(y), 2) for y in ax.get_ylim()]  # 70-78 %, 8 % and 18 % of 8 points beyond
[69.36, 79.44]
"""

from __future__ import annotations

from collections.abc import Sequence
from numbers import Real

import numpy as np
from matplotlib.figure import Figure

from wptskin.errors import InputError
from wptskin.report._canvas import axes_or_new
from wptskin.report.marks import Mark

__all__ = ["width_figure", "draw_marks", "zoom_efficiency", "MARK_COLOUR"]

#: The colour of reference marks: black, apart from the data's colours.
MARK_COLOUR = "black"
_POINT_STYLES = ({"marker": "*", "ms": 13, "mfc": MARK_COLOUR},
                 {"marker": "D", "ms": 8, "mfc": "white"},
                 {"marker": "P", "ms": 10, "mfc": MARK_COLOUR},
                 {"marker": "X", "ms": 9, "mfc": "white"})
_LINE_STYLES = ("--", "-.", ":", (0, (6, 2, 1, 2, 1, 2)))


def _check_marks(marks, x_kind: str) -> list[Mark]:
    """The marks as a list, each checked against the figure's x axis.

    ``x_kind`` is ``"number"`` (an axis in an SI unit) or ``"category"`` (names).
    """
    if isinstance(marks, Mark) or isinstance(marks, str) or not isinstance(marks, Sequence):
        raise InputError(f"`marks` must be a sequence of Mark; got {marks!r}.")
    out = []
    for i, mark in enumerate(marks):
        if not isinstance(mark, Mark):
            raise InputError(f"`marks[{i}]` must be a Mark; got {mark!r}.")
        if isinstance(mark.y, bool) or not isinstance(mark.y, Real) or not np.isfinite(mark.y):
            raise InputError(f"`marks[{i}].y` must be a finite number (an efficiency [1]); "
                             f"got {mark.y!r}.")
        if not isinstance(mark.label, str):
            raise InputError(f"`marks[{i}].label` must be a string; got {mark.label!r}.")
        x = mark.x
        if x_kind == "category" and x is not None and not isinstance(x, str):
            raise InputError(f"`marks[{i}].x` must be a category name (a string) or None on "
                             f"this figure's categorical axis; got {x!r}.")
        if x_kind == "number" and x is not None and (
                isinstance(x, bool) or not isinstance(x, Real) or not np.isfinite(x)):
            raise InputError(f"`marks[{i}].x` must be a finite number in the axis' SI unit "
                             f"[m] or None; got {x!r}.")
        out.append(mark)
    return out


def draw_marks(ax, marks, *, x_scale: float = 100.0, y_scale: float = 100.0,
               categorical: bool = False) -> list[float]:
    """Draw reference marks on an axis, each labelled in its legend.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axis.
    marks : sequence of Mark
        The marks: a point (black star, open diamond, ... in turn) where ``x`` is given,
        else a horizontal black line (dashed, dash-dotted, ... in turn) across the axis.
    x_scale : float, optional
        Axis units per SI unit of ``x`` (100: metres drawn in cm).
    y_scale : float, optional
        Axis units per unit of ``y`` (100: an efficiency [1] drawn in per cent).
    categorical : bool, optional
        The x axis holds category names: ``x`` is a name (a new name adds a category).

    Returns
    -------
    list of float
        The marks' y values in axis units, for :func:`zoom_efficiency`.

    Raises
    ------
    InputError
        For an item that is not a :class:`~wptskin.report.marks.Mark`, a y that is not a
        finite number, or an x of the wrong kind for the axis (a number on a categorical
        axis, a name on a numeric one).
    """
    marks = _check_marks(marks, "category" if categorical else "number")
    points = lines = 0
    ys = []
    for mark in marks:
        y = y_scale * float(mark.y)
        if mark.x is None:
            ax.axhline(y, color=MARK_COLOUR, lw=1.2, zorder=4,
                       ls=_LINE_STYLES[lines % len(_LINE_STYLES)], label=mark.label)
            lines += 1
        else:
            x = mark.x if categorical else x_scale * float(mark.x)
            ax.plot([x], [y], ls="none", color=MARK_COLOUR, mec=MARK_COLOUR, mew=1.3,
                    zorder=5, label=mark.label, **_POINT_STYLES[points % len(_POINT_STYLES)])
            points += 1
        ys.append(y)
    return ys


def zoom_efficiency(ax, values, *, margin: float = 0.08, headroom: float = 0.0,
                    min_span: float = 5.0, limits: tuple[float, float] = (0.0, 100.0)):
    """Fit an efficiency axis to the values it shows, with a margin.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axis.
    values : array_like
        Every value the axis must show, in axis units (data, error-bar ends, reference
        lines and marks); NaNs are ignored.
    margin : float, optional
        Space below and above the values [fraction of their span].
    headroom : float, optional
        Extra space above, for labels over the points [fraction of the span].
    min_span : float, optional
        The smallest span shown [axis units, points of efficiency], so that differences
        of a few hundredths of a point do not fill the axis.
    limits : (float, float), optional
        The axis never goes beyond these (0 and 100 %), unless a value does.

    Returns
    -------
    (float, float)
        The y limits set.
    """
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    if v.size == 0:
        return ax.get_ylim()
    lo, hi = float(v.min()), float(v.max())
    if hi - lo < min_span:
        mid = (lo + hi) / 2
        lo, hi = mid - min_span / 2, mid + min_span / 2
        if lo < limits[0] <= v.min():
            lo, hi = limits[0], limits[0] + min_span
        elif hi > limits[1] >= v.max():
            lo, hi = limits[1] - min_span, limits[1]
    span = hi - lo
    lo, hi = lo - margin * span, hi + (margin + headroom) * span
    lo = max(lo, min(limits[0], float(v.min())))
    hi = min(hi, max(limits[1], float(v.max())))
    ax.set_ylim(lo, hi)
    return lo, hi


def width_figure(study, title: str = "", marks: Sequence[Mark] = (), *,
                 ax=None) -> Figure:
    """Maximum efficiency against the TX width, without and with the motors.

    Parameters
    ----------
    study : WidthStudy
        From :func:`wptskin.studies.width` (NaN "with" values are not drawn).
    title : str, optional
        The figure's title (default: the study's measure).
    marks : sequence of Mark, optional
        Reference values (:func:`draw_marks`): ``x`` a width [m], ``y`` an efficiency [1].
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (of a figure of yours) instead of a new 7 x 4.2 in figure.

    Returns
    -------
    matplotlib.figure.Figure
        Efficiency [%] against width [cm], the best width of each curve marked, the
        efficiency axis (labelled with the measure) zoomed to the curves and the marks
        (:func:`zoom_efficiency`); the figure of ``ax`` if one was given.
    """
    points = study.points
    w = np.array([p.width for p in points]) * 100
    metal = ", ".join(study.metal) or "metal"
    fig, ax = axes_or_new(ax, (7, 4.2))
    shown = []
    for values, label, marker in (
            (np.array([p.efficiency for p in points]), f"without {metal}", "o"),
            (np.array([p.efficiency_with_metal for p in points]), f"with {metal}", "s")):
        if np.all(np.isnan(values)):
            continue
        line, = ax.plot(w, 100 * values, marker + "-", mfc="none", label=label)
        best = int(np.nanargmax(values))
        ax.annotate(f"best {w[best]:g} cm", (w[best], 100 * values[best]),
                    xytext=(0, 8), textcoords="offset points", ha="center", fontsize=8,
                    color=line.get_color())
        shown.extend(100 * values)
    shown += draw_marks(ax, marks)
    zoom_efficiency(ax, shown, headroom=0.1)
    ax.set_xlabel("TX width [cm]")
    ax.set_ylabel(f"maximum efficiency, {study.measure.name} [%]")
    ax.grid(alpha=0.3)
    ax.legend()
    receiver = f", {study.unit}'s RX" if study.unit else ""
    ax.set_title(title or f"maximum efficiency against the TX width ({study.measure}"
                 f"{receiver})", fontsize=11)
    return fig
