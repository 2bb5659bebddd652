import numpy as np
import pytest

from wptskin.em import magnetic_field
from wptskin.report.field_figure import field_figure, field_maps


@pytest.fixture(scope="module")
def design(kanada):
    """The paper's design (the root conftest's ``kanada``)."""
    return kanada


def test_maps_are_biot_savart_of_the_tx(design):
    maps = field_maps(design, current=2.0, resolution=21)
    ys, zs, vec = maps["section"]
    assert vec.shape == (len(zs), len(ys), 3)
    tx = design.coils()[0]
    x0 = design.units[0].position - design.body_length / 2
    direct = magnetic_field([tx], [2.0], [x0, ys[3], zs[4]])
    np.testing.assert_allclose(vec[4, 3], direct, rtol=1e-12)
    # Field at the RX centres is what the text output reports, linear in the current.
    half = field_maps(design, current=1.0, resolution=3)["rx_centres"]
    np.testing.assert_allclose(maps["rx_centres"], 2 * half, rtol=1e-12)


def test_figure_draws_two_maps_with_a_colour_bar(design):
    fig = field_figure(design, resolution=21)
    axes = fig.axes
    assert len(axes) == 3  # two maps and the colour bar
    assert axes[0].get_title(loc="left").startswith("(a)")
    assert axes[1].get_title(loc="left").startswith("(b)")
    assert len(axes[1].lines) == 3  # the three RX outlines
    assert "uT" in axes[2].get_ylabel()


def test_field_figure_draws_into_the_figure_given(design, assert_same_drawing):
    from matplotlib.figure import Figure

    default = field_figure(design, 2.0, resolution=21)
    outer = Figure(layout="constrained")
    mine = outer.subfigures(2, 1)[1]
    assert field_figure(design, 2.0, resolution=21, fig=mine) is mine
    assert len(mine.axes) == 3 and not outer.subfigs[0].axes  # two maps, the colour bar
    assert_same_drawing(default, mine)
