from matplotlib.figure import Figure

from wptskin.power.budget import operating_point
from wptskin.power.gait import gait_power
from wptskin.report.power_figures import gait_power_figure, waterfall_figure
from wptskin.studies import PAPER_OBSTACLE


def test_waterfall_draws_into_the_axes_given(kanada, assert_same_drawing):
    budget = operating_point(kanada)
    default = waterfall_figure(budget)
    mine = Figure()
    left, right = mine.subplots(1, 2)
    assert waterfall_figure(budget, ax=left) is mine
    assert not right.has_data()
    assert_same_drawing(default.axes[0], left)
    assert [t.get_text() for t in left.get_yticklabels()] == [
        t.get_text() for t in default.axes[0].get_yticklabels()]


def test_gait_power_figure_draws_into_the_figure_given(kanada, assert_same_drawing):
    result = gait_power(kanada, "obstacle", progress=False,
                        obstacle={**PAPER_OBSTACLE, "duration": 4.0, "dt": 2.0})
    default = gait_power_figure(result, "t")
    outer = Figure(layout="constrained")
    _, mine = outer.subfigures(1, 2)
    assert gait_power_figure(result, "t", fig=mine) is mine
    assert len(mine.axes) == 3
    assert_same_drawing(default, mine)
