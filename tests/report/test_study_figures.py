import pytest
from matplotlib.figure import Figure

from wptskin.link.environment import WidthPoint, WidthStudy
from wptskin.link.measures import Measure
from wptskin.report.marks import Mark
from wptskin.report.study_figures import width_figure


@pytest.fixture(scope="module")
def study():
    return WidthStudy(measure=Measure(name="pair_direct"), unit="unit 1", metal=("motors",),
                      loop_rule=None, points=tuple(
                          WidthPoint(width=w, efficiency=e, efficiency_with_metal=m)
                          for w, e, m in [(0.02, 0.72, 0.70), (0.04, 0.78, 0.77),
                                          (0.06, 0.71, 0.70)]))


def test_width_figure_draws_into_the_axes_given(study, assert_same_drawing):
    marks = [Mark(0.74, "paper: 4 cm", x=0.04)]
    default = width_figure(study, marks=marks)
    mine = Figure()
    left, right = mine.subplots(1, 2)
    assert width_figure(study, marks=marks, ax=right) is mine
    assert not left.has_data() and len(mine.axes) == 2
    assert_same_drawing(default.axes[0], right)
    # the comparison sees a difference: another title, or the marks left out
    with pytest.raises(AssertionError):
        assert_same_drawing(default.axes[0], width_figure(study, "t", marks).axes[0])
    with pytest.raises(AssertionError):
        assert_same_drawing(default.axes[0], width_figure(study).axes[0])
