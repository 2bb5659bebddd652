"""Figures of measurements: model against measurement, and the paper's experiments.

Uses matplotlib's object API (no pyplot); write the figures with
:func:`wptskin.report.figure_files.save_figure`. Frequencies are drawn in MHz,
lengths in cm, efficiencies in percent. Each function draws a new figure, or into the
axes (``ax=``) or figure (``fig=``) given.

Examples
--------
>>> import numpy as np
>>> f = np.linspace(6e6, 7.5e6, 31)
>>> w = 2 * np.pi * f
>>> z = np.zeros((31, 2, 2), complex)
>>> z[:, 0, 0] = z[:, 1, 1] = 1 + 1j * (w * 2e-6 - 1 / (w * 275e-12))
>>> z[:, 0, 1] = z[:, 1, 0] = 1j * w * 0.2e-6
>>> fig = overlay_figure(f, z, {"model": z * 1.02})
>>> [ax.get_title(loc="left") for ax in fig.axes]
['(a) Z11', '(b) Z22', '(c) Z21', '(d) maximum efficiency']
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from wptskin.errors import InputError
from wptskin.measure.extract import DESIGN_FREQUENCY, two_port
from wptskin.report._canvas import axes_or_new, figure_or_new
from wptskin.report.marks import Mark
from wptskin.report.study_figures import draw_marks, zoom_efficiency

__all__ = ["overlay_figure", "experiment_figure", "spectra_figure", "EXPERIMENT_TITLES"]

_MEASURED = "black"
_MODEL_STYLES = ("-", "--", ":", "-.")
_RE, _IM = "#1f5fa8", "#b5651d"

#: The titles of the paper's experiments (Kanada et al. 2025, Fig. 6).
EXPERIMENT_TITLES = {"distance": "efficiency against the TX-RX distance",
                     "bending": "efficiency against the bending radius",
                     "objects": "efficiency with objects near the skin"}


def _efficiency(frequency, z):
    result = two_port(frequency, z)
    return result.efficiency, result.masked


def overlay_figure(frequency, measured, models: dict, title: str = "",
                   design_frequency: float = DESIGN_FREQUENCY, *, fig=None) -> Figure:
    """Z11, Z22, Z21 and the maximum efficiency against frequency, models over a measurement.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Frequencies [Hz].
    measured : array_like, shape (F, P, P), complex
        Measured impedance matrix [ohm], P = 1 or 2.
    models : dict of str to array_like, shape (F, P, P)
        Model impedance matrices at the same frequencies, by label (e.g. "model",
        "calibrated").
    title : str, optional
        The figure's title.
    design_frequency : float, optional
        Marked with a vertical line [Hz].
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new figure, 11 x 7.5
        in for two ports, 11 x 4.2 in for one).

    Returns
    -------
    matplotlib.figure.Figure
        Two ports: (a) Z11, (b) Z22, (c) Z21 (the average of Z12 and Z21), each as R and
        X (measurement as dots, each model as a line style); (d) the maximum efficiency
        [%], the measurement's masked (unphysical) points as crosses on the axis. One
        port: (a) R and X, (b) Q.
    """
    f = np.asarray(frequency, dtype=float)
    z = np.asarray(measured, dtype=complex)
    mhz = f / 1e6
    ports = z.shape[1]
    fig = figure_or_new(fig, (11, 7.5 if ports == 2 else 4.2))
    if title:
        fig.suptitle(title)
    if ports == 2:
        axes = fig.subplots(2, 2, sharex=True).ravel()
        elements = [("(a) Z11", 0, 0), ("(b) Z22", 1, 1), ("(c) Z21", 1, 0)]
    else:
        axes = fig.subplots(1, 2, sharex=True).ravel()
        elements = [("(a) Z11", 0, 0)]
    for ax, (name, i, j) in zip(axes, elements, strict=False):
        meas = (z[:, i, j] + z[:, j, i]) / 2
        ax.plot(mhz, meas.real, "o", ms=3, color=_RE, mfc="none", label="R measured")
        ax.plot(mhz, meas.imag, "s", ms=3, color=_IM, mfc="none", label="X measured")
        for (label, zm), style in zip(models.items(), _MODEL_STYLES, strict=False):
            zm = np.asarray(zm)
            mod = (zm[:, i, j] + zm[:, j, i]) / 2
            ax.plot(mhz, mod.real, style, color=_RE, lw=1.4, label=f"R {label}")
            ax.plot(mhz, mod.imag, style, color=_IM, lw=1.4, label=f"X {label}")
        ax.axhline(0, color="0.8", lw=0.8)
        ax.set_title(name, loc="left")
        ax.set_ylabel("impedance [ohm]")
    last = axes[len(elements)]
    if ports == 2:
        eta, masked = _efficiency(f, z)
        last.plot(mhz, 100 * eta, "o", ms=3, color=_MEASURED, mfc="none", label="measured")
        if np.any(masked):
            last.plot(mhz[masked], np.zeros(np.count_nonzero(masked)), "x", color="red",
                      ms=5, label="masked (unphysical)")
        for (label, zm), style in zip(models.items(), _MODEL_STYLES, strict=False):
            eta_m, _ = _efficiency(f, np.asarray(zm))
            last.plot(mhz, 100 * eta_m, style, color=_MEASURED, lw=1.4, label=label)
        last.set_title("(d) maximum efficiency", loc="left")
        last.set_ylabel("efficiency [%]")
        last.set_ylim(bottom=0)
    else:
        q = z[:, 0, 0].imag / np.where(z[:, 0, 0].real > 0, z[:, 0, 0].real, np.nan)
        last.plot(mhz, q, "o", ms=3, color=_MEASURED, mfc="none", label="measured")
        for (label, zm), style in zip(models.items(), _MODEL_STYLES, strict=False):
            zz = np.asarray(zm)[:, 0, 0]
            last.plot(mhz, zz.imag / zz.real, style, color=_MEASURED, lw=1.4, label=label)
        last.set_title("(b) Q = X / R", loc="left")
        last.set_ylabel("Q")
    for ax in axes:
        if f[0] <= design_frequency <= f[-1]:
            ax.axvline(design_frequency / 1e6, color="0.6", lw=0.8, ls=":")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    for ax in axes[-2:]:
        ax.set_xlabel("frequency [MHz]")
    return fig


def _percent(rows, key="efficiency"):
    return np.array([100 * r[key] for r in rows])


def _errors(rows):
    return np.array([0.0 if math.isnan(r["efficiency_error"]) else 100 * r[
        "efficiency_error"] for r in rows])


def _change(points: float) -> str:
    """A change of efficiency [percentage points] as a signed label, to 0.1 point.

    >>> _change(-14.51), _change(0.3), _change(-0.0004)
    ('-14.5 pts', '+0.3 pts', '< 0.1 pts')
    """
    return "< 0.1 pts" if abs(points) < 0.05 else f"{points:+.1f} pts"


def _units_label(value) -> str:
    return {True: "with joint units", False: "without joint units"}.get(value, "untagged")


def experiment_figure(group: str, rows: list[dict], title: str = "",
                      marks: Sequence[Mark] = (), *, ax=None) -> Figure:
    """One of the paper's experiments from ingested summary rows.

    Parameters
    ----------
    group : {"distance", "bending", "objects"}
        The experiment (:func:`wptskin.measure.ingest.experiment_groups`).
    rows : list of dict
        Its summary rows (:func:`wptskin.measure.ingest.summary_rows`).
    title : str, optional
        The figure's title (default: the experiment's).
    marks : sequence of Mark, optional
        Reference values to compare with (:func:`~wptskin.report.study_figures.draw_marks`),
        ``y`` an efficiency [1]; ``x`` a distance or bending radius [m], or an object's
        name on the objects plot; None for a horizontal line.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (of a figure of yours) instead of a new 7 x 4.5 in figure.

    Returns
    -------
    matplotlib.figure.Figure
        distance: efficiency [%] against distance [cm], a line through the means per
        joint-unit state, every file a marker with its fit's standard error; bending:
        efficiency against bending radius for C and S, the straight body as a dashed
        line; objects: one point per object (the mean of its files), labelled with its
        efficiency and its change from "none" in percentage points, "none" also as a
        dotted line. The efficiency axis is zoomed to the data, error bars and marks
        (:func:`~wptskin.report.study_figures.zoom_efficiency`). The figure of ``ax`` if
        one was given.

    Raises
    ------
    InputError
        For an unknown group, or a mark whose ``x`` does not suit the plot's axis.
    """
    if group not in EXPERIMENT_TITLES:
        raise InputError(f"`group` must be one of {list(EXPERIMENT_TITLES)}; got {group!r}.")
    fig, ax = axes_or_new(ax, (7, 4.5))
    ax.set_title(title or EXPERIMENT_TITLES[group])
    synthetic = any(r["synthetic"] for r in rows)
    shown: list[float] = []
    if group == "distance":
        for state, marker in ((False, "o"), (True, "s"), (None, "^")):
            sel = sorted((r for r in rows if r["joint_units"] is state),
                         key=lambda r: r["tx_rx_distance"])
            if not sel:
                continue
            d = np.array([100 * r["tx_rx_distance"] for r in sel])
            eta, err = _percent(sel), _errors(sel)
            line = ax.errorbar(d, eta, yerr=err, fmt=marker, ms=5, capsize=2, mfc="none",
                               label=_units_label(state))
            means = sorted({x: np.mean(_percent([r for r, y in zip(sel, d, strict=True)
                                                 if y == x])) for x in d}.items())
            ax.plot(*zip(*means, strict=True), "-", color=line[0].get_color(), lw=1)
            shown += [*(eta - err), *(eta + err)]
        ax.set_xlabel("TX-RX distance [cm]")
        shown += draw_marks(ax, marks)
    elif group == "bending":
        straight = [r for r in rows if r["posture"] in (None, "straight")]
        if straight:
            level = float(np.mean(_percent(straight)))
            ax.axhline(level, color="0.4", ls="--", label="straight")
            shown.append(level)
        for shape, marker in (("C", "o"), ("S", "s")):
            sel = sorted((r for r in rows if r["posture"] == shape),
                         key=lambda r: r["bend_radius"])
            if sel:
                eta, err = _percent(sel), _errors(sel)
                ax.errorbar([100 * r["bend_radius"] for r in sel], eta, yerr=err,
                            fmt=marker + "-", ms=5, capsize=2, mfc="none",
                            label=f"{shape} shape")
                shown += [*(eta - err), *(eta + err)]
        ax.set_xlabel("bending radius [cm]")
        shown += draw_marks(ax, marks)
    else:
        names = list(dict.fromkeys(["none", *(r["object"] for r in rows)]))
        names = [n for n in names if any(r["object"] == n for r in rows)]
        values = [float(np.mean(_percent([r for r in rows if r["object"] == n])))
                  for n in names]
        reference = values[0] if names and names[0] == "none" else None
        if reference is not None:
            ax.axhline(reference, color="0.6", ls=":", lw=1, zorder=1,
                       label=f"no object: {reference:.1f} %")
        ax.plot(names, values, "o", ms=8, color="#1f5fa8", zorder=3)
        for name, value in zip(names, values, strict=True):
            text = f"{value:.1f} %"
            if reference is not None and name != "none":
                text += f"\n{_change(value - reference)}"
            ax.annotate(text, (name, value), xytext=(8, 0), textcoords="offset points",
                        ha="left", va="center", fontsize=8)
        ax.set_xlabel("object near the skin")
        shown += values
        shown += draw_marks(ax, marks, categorical=True)
        ax.margins(x=0.25)
    ax.set_ylabel("maximum efficiency [%]")
    zoom_efficiency(ax, shown)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[1]:
        ax.legend()
    if synthetic:
        ax.set_title("SYNTHETIC DATA (model-generated)", loc="right", color="red",
                     fontsize=8)
    return fig


def spectra_figure(files, labels=None, *, fig=None) -> Figure:
    """Maximum efficiency and |k| against frequency for ingested two-port files.

    Parameters
    ----------
    files : sequence of IngestedFile
        From :func:`wptskin.measure.ingest.ingest`; one-port files are skipped.
    labels : sequence of str, optional
        Legend labels (default: the file names).
    fig : matplotlib.figure.Figure or SubFigure, optional
        An empty figure of yours to draw into and return (default: a new 13 x 4.8 in
        figure).

    Returns
    -------
    matplotlib.figure.Figure
        (a) maximum efficiency [%], masked points left out; (b) |k|, for the files whose
        ports are coils (a drive-loop port sees the TX resonator, so k between the
        ports is not a coupling coefficient); the legend, beside the panels, names the
        files.
    """
    from pathlib import Path

    fig = figure_or_new(fig, (13, 4.8))
    ax_eta, ax_k = fig.subplots(1, 2, sharex=True)
    labels = [Path(f.path).stem for f in files] if labels is None else list(labels)
    for item, label in zip(files, labels, strict=True):
        res = item.result
        if not hasattr(res, "efficiency"):
            continue
        mhz = res.frequency / 1e6
        line, = ax_eta.plot(mhz, 100 * res.efficiency, lw=1, label=label)
        sidecar = getattr(item, "sidecar", None)
        if "drive" not in (getattr(sidecar, "ports", None) or ()):
            ax_k.plot(mhz, np.abs(res.coupling), lw=1, color=line.get_color())
    ax_eta.set_title("(a) maximum efficiency", loc="left")
    ax_eta.set_ylabel("efficiency [%]")
    ax_k.set_title("(b) coupling |k|", loc="left")
    ax_k.set_ylabel("|k|")
    for ax in (ax_eta, ax_k):
        ax.set_xlabel("frequency [MHz]")
        ax.grid(alpha=0.3)
    if len(labels) <= 30:
        fig.legend(*ax_eta.get_legend_handles_labels(), loc="outside right upper",
                   fontsize=7)
    return fig
