import numpy as np
from matplotlib.figure import Figure

from wptskin.optimise import Problem, optimise
from wptskin.optimise.pareto import pareto_front
from wptskin.optimise.spec import DesignStudy
from wptskin.report.optimise_figures import optimisation_figure, pareto_figure


def peak_at_37mm(design):
    """An objective [1] without a link: its maximum 0.8 at a 3.7 cm TX."""
    return 0.8 - ((design.tx.width - 0.037) / 0.05) ** 2


def test_optimise_figures_draw_into_the_axes_or_figure_given(kanada, assert_same_drawing):
    # 49-54 g of conductor over the widths: a 52 g limit leaves some points infeasible
    problem = Problem(design=kanada, names=["tx.width"], bounds=[(0.02, 0.08)],
                      objective=peak_at_37mm, constraints=[("max_mass", 0.052)])
    result = optimise(problem, maxiter=2, popsize=3, progress=False)
    front = pareto_front(problem, "conductor_mass", n=6, progress=False)
    study = DesignStudy(problem=problem, result=result, at_design=peak_at_37mm(kanada),
                        design_values={"tx.width": 0.04}, sensitivity=[], pareto=front)
    outer = Figure(layout="constrained")
    first, second = outer.subfigures(1, 2)
    assert optimisation_figure(study, fig=second) is second
    assert not first.axes
    default = optimisation_figure(study)
    assert_same_drawing(default, second)
    assert np.any(~result.history_arrays()[2])  # infeasible points are drawn too
    mine = Figure()
    left, right = mine.subplots(1, 2)
    assert pareto_figure(front, "t", ax=right) is mine
    assert not left.has_data()
    assert_same_drawing(pareto_figure(front, "t").axes[0], right)
