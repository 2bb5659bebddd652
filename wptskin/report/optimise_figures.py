"""Figures of an optimisation: the search, the objective around the optimum, the front.

Uses matplotlib's object API (no pyplot).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["optimisation_figure", "pareto_figure", "optimisation_text"]


def optimisation_figure(study, title: str = "") -> Figure:
    """The evaluations of an optimisation and the objective against its first parameter.

    Parameters
    ----------
    study : DesignStudy
        From :func:`wptskin.optimise.spec.design_study`.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        (a) every evaluation's objective in the order computed, infeasible ones as
        crosses, and the best so far; (b) the objective against the first parameter
        for every evaluation, the optimum (star) and the design's own value (diamond).
    """
    result = study.result
    xs, objective, feasible = result.history_arrays()
    name = study.problem.names[0]
    scale, unit = (100.0, "cm") if name.endswith(("width", "length", "outer", "pitch",
                                                   "radius", "distance")) else (1.0, "")
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    ax_h, ax_x = fig.subplots(1, 2)
    order = np.arange(1, len(objective) + 1)
    ok = feasible & np.isfinite(objective)
    ax_h.plot(order[ok], 100 * objective[ok], "o", ms=3, mfc="none", label="feasible")
    if np.any(~ok & np.isfinite(objective)):
        bad = ~ok & np.isfinite(objective)
        ax_h.plot(order[bad], 100 * objective[bad], "x", color="red", label="infeasible")
    best = np.fmax.accumulate(np.where(ok, objective, -np.inf))
    ax_h.step(order, 100 * np.where(np.isfinite(best), best, np.nan), where="post",
              color="black", label="best so far")
    ax_h.set_xlabel("evaluation")
    ax_h.set_ylabel(f"{study.problem.objective} [%]")
    ax_h.set_title("(a) the search", loc="left")
    ax_h.legend(fontsize=8)
    ax_x.plot(scale * xs[ok, 0], 100 * objective[ok], "o", ms=4, mfc="none",
              label="evaluations")
    ax_x.plot(scale * result.x[name], 100 * result.objective, "*", ms=14, color="#b5651d",
              label=f"optimum {scale * result.x[name]:.3g} {unit}")
    if name in study.design_values:
        ax_x.plot(scale * study.design_values[name], 100 * study.at_design, "D", ms=8,
                  color="#1f5fa8",
                  label=f"the design's {scale * study.design_values[name]:.3g} {unit}")
    ax_x.set_xlabel(f"{name} [{unit}]" if unit else name)
    ax_x.set_ylabel(f"{study.problem.objective} [%]")
    ax_x.set_title("(b) against the parameter", loc="left")
    ax_x.legend(fontsize=8)
    for ax in (ax_h, ax_x):
        ax.grid(alpha=0.3)
    fig.suptitle(title or f"optimising {study.problem.objective}")
    return fig


def pareto_figure(front, title: str = "") -> Figure:
    """The sampled designs of two objectives and their non-dominated front.

    Parameters
    ----------
    front : ParetoFront
        From :func:`wptskin.optimise.pareto.pareto_front`.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        Every feasible sample (grey) and the front (line and dots), first objective on
        the y axis [%], second on the x axis (grams for a mass).
    """
    a, b = front.objectives
    values = np.asarray(front.values, dtype=float)
    scale_b, label_b = (1e3, f"{b} [g]") if "mass" in b else (1.0, b)
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.add_subplot()
    ok = np.asarray(front.feasible, dtype=bool) & np.all(np.isfinite(values), axis=1)
    ax.plot(scale_b * values[ok, 1], 100 * values[ok, 0], "o", color="0.7", mfc="none",
            label="sampled designs")
    on = np.asarray(front.front, dtype=int)  # indices, sorted by the second objective
    ax.plot(scale_b * values[on, 1], 100 * values[on, 0], "o-", color="#b5651d",
            label="non-dominated")
    ax.set_xlabel(label_b)
    ax.set_ylabel(f"{a} [%]")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title or f"Pareto front: {a} against {b}")
    return fig


def optimisation_text(study) -> str:
    """The optimum, the design's own point and the sensitivity, as lines of text."""
    r, p = study.result, study.problem
    lines = [f"objective {p.objective} ({r.method}, seed {r.seed}): {r.n_evaluations} "
             f"evaluations ({r.n_computed} computed), {r.message}",
             "optimum: " + ", ".join(f"{n} = {v:.6g}" for n, v in r.x.items())
             + f" (SI): {100 * r.objective:.3f} %" + ("" if r.feasible else " INFEASIBLE"),
             "the design's own: " + ", ".join(f"{n} = {v:.6g}" for n, v in
                                              study.design_values.items())
             + f": {100 * study.at_design:.3f} % (the optimum gains "
             f"{100 * study.gain:+.3f} points)"]
    lines += [f"constraint {name}: margin {m:.4g}" for name, m in r.margins.items()]
    lines.append("sensitivity around the optimum:")
    for row in study.sensitivity:
        lines.append(f"  {row['parameter']}: {row['minus']:.5g} -> "
                     f"{100 * row['objective_minus']:.3f} %, {row['value']:.5g} -> "
                     f"{100 * row['objective']:.3f} %, {row['plus']:.5g} -> "
                     f"{100 * row['objective_plus']:.3f} %")
    if study.pareto is not None:
        a, b = study.pareto.objectives
        lines.append(f"Pareto front ({a} against {b}), {len(study.pareto.table)} designs:")
        for row in study.pareto.table:
            lines.append("  " + ", ".join(f"{k} = {v:.5g}" for k, v in row.items()))
    return "\n".join(lines)
