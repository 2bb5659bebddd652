import pytest
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from wptskin.report.geometry_figure import geometry_figure


@pytest.fixture(scope="module")
def design(kanada):
    """The paper's design (the root conftest's ``kanada``)."""
    return kanada


def texts(ax):
    return [t.get_text() for t in ax.texts]


def test_panels_and_what_they_show(design):
    fig = geometry_figure(design)
    top, side, detail, section = fig.axes
    assert [ax.get_title(loc="left")[:3] for ax in fig.axes] == ["(a)", "(b)", "(c)", "(d)"]
    # Top view: body centreline, the TX and three RX coils, names and dimensions.
    assert len(top.lines) == 1 + 1 + 1 + 3  # centreline, TX, drive loop, three RX
    assert {"unit 1\ns = 20 cm", "unit 2\ns = 40 cm", "fixed unit\ns = 55 cm",
            "TX length 55 cm", "width 4 cm"} <= set(texts(top))
    xs = top.lines[1].get_xdata()
    assert [line.get_label() for line in top.lines[1:3]] == ["TX", "drive loop"]
    assert min(xs) == pytest.approx(-27.5) and max(xs) == pytest.approx(27.5)
    assert "10 mm" in texts(side)
    assert "4 cm" in texts(detail)
    # True-scale section at the first RX: 2 stacked TX turns and 4 RX turns, both sides,
    # each wire a circle of its radius in cm.
    circles = [p for p in section.patches if isinstance(p, Circle)]
    radii = sorted(round(c.get_radius(), 6) for c in circles)
    assert radii == [0.025] * 8 + [0.1] * 4
    assert section.get_aspect() == 1.0



def test_geometry_figure_draws_into_the_figure_given(design, assert_same_drawing):
    default = geometry_figure(design)
    outer = Figure(layout="constrained")
    mine, _ = outer.subfigures(1, 2)
    assert geometry_figure(design, fig=mine) is mine
    assert len(mine.axes) == 4 and not outer.subfigs[1].axes
    assert_same_drawing(default, mine)
