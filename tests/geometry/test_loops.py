import numpy as np
import pytest

from wptskin.errors import InputError
from wptskin.geometry import circular_loop, polyline


def vector_area(points):
    """(1/2) sum p_i x p_{i+1}: the oriented area of a closed polygon times its normal."""
    return 0.5 * np.cross(points, np.roll(points, -1, axis=0)).sum(axis=0)


def test_loop_on_circle_about_normal():
    normal = np.array([1.0, 2.0, 2.0]) / 3.0
    loop = circular_loop(0.02, 1e-4, center=[0.1, 0, -0.2], normal=normal, segments=100)
    rel = loop.points - [0.1, 0, -0.2]
    np.testing.assert_allclose(np.linalg.norm(rel, axis=1), 0.02, rtol=1e-14)
    np.testing.assert_allclose(rel @ normal, 0.0, atol=1e-16)
    # Counter-clockwise about the normal; a regular 100-gon has area n/2 r^2 sin(2 pi/n).
    area = vector_area(rel)
    np.testing.assert_allclose(area, 50 * 0.02**2 * np.sin(2 * np.pi / 100) * normal,
                               rtol=1e-12)
    assert loop.closed and loop.n_segments == 100


def test_loop_default_segments():
    assert circular_loop(0.02, 1e-4).n_segments == 64
    # A thick wire gets fewer, longer segments (no shorter than the wire radius).
    thick = circular_loop(0.01, 2e-3)
    assert thick.n_segments == 31 and thick.segment_lengths.min() >= 2e-3


def test_loop_with_units():
    loop = circular_loop("2 cm", "0.1 mm", normal=(0, 0, -1), segments=8)
    assert vector_area(loop.points)[2] < 0
    assert np.linalg.norm(loop.points[0]) == pytest.approx(0.02)


@pytest.mark.parametrize("kwargs, message", [
    ({"radius": 0.0}, "`radius` must be a positive length"),
    ({"wire_radius": 0.02}, r"`wire_radius` must be smaller than `radius` \(0.01 m\)"),
    ({"segments": 2}, "`segments` must be a whole number of at least 3; got 2"),
    ({"segments": 10.5}, "`segments` must be a whole number"),
    ({"normal": (0, 0, 0)}, "`normal` must be a non-zero 3-vector"),
    ({"center": (0, 0)}, r"`center` must have shape \(3,\)"),
])
def test_loop_bad_input(kwargs, message):
    args = {"radius": 0.01, "wire_radius": 1e-4, **kwargs}
    with pytest.raises(InputError, match=message):
        circular_loop(**args)


def test_polyline_open_and_closed():
    pts = [[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]]
    assert polyline(pts, 1e-3, closed=False).length == pytest.approx(0.2)
    assert polyline(pts, 1e-3).length == pytest.approx(0.2 + 0.1 * np.sqrt(2))


def test_polyline_that_crosses_itself():
    bowtie = [[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]]
    with pytest.raises(InputError, match=r"does not intersect itself; got segments 0 and 2 "
                                         "meeting"):
        polyline(bowtie, 1e-3)


def test_polyline_that_touches_itself():
    touching = [[0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 0, 0], [1, -1, 0]]
    with pytest.raises(InputError, match="does not intersect itself"):
        polyline(touching, 1e-3, closed=False)


def test_polyline_folding_back():
    with pytest.raises(InputError, match="segment 0 folding back onto the next one"):
        polyline([[0, 0, 0], [1, 0, 0], [0.5, 0, 0]], 1e-3, closed=False)


def test_polyline_crossing_in_projection_only_is_fine():
    over = [[0, 0, 0], [1, 1, 0], [1, 0, 0.01], [0, 1, 0.01]]
    assert polyline(over, 1e-3, closed=False).n_segments == 3


@pytest.mark.parametrize("closing", [[0, 0, 0], [0.0, -0.0, 0.0]])
def test_a_repeated_closing_point_is_dropped(closing):
    # Issue 19: a closed polyline whose last point repeats the first is the same loop.
    square = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    again = polyline([*square, closing], 1e-3)
    plain = polyline(square, 1e-3)
    np.testing.assert_array_equal(again.points, plain.points)
    assert again.closed and again.n_segments == plain.n_segments == 4
    np.testing.assert_array_equal(again.segments, plain.segments)
    assert again.length == plain.length == 4.0


def test_an_open_polyline_ending_where_it_starts_is_refused():
    # Open, the repeated point is a real vertex: the last segment meets the first.
    with pytest.raises(InputError, match="must describe a path that does not intersect "
                                         "itself; got segments 0 and 3 meeting"):
        polyline([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]], 1e-3, closed=False)
