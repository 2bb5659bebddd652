import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from wptskin.errors import InputError, UnitError, WptskinWarning
from wptskin.geometry import COPPER, GALINSTAN, Filament
from wptskin.units import ureg

SQUARE = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]


def test_closed_square_segments_and_length():
    f = Filament(SQUARE, wire_radius=1e-3)
    assert f.closed and f.n_segments == 4
    assert f.segments.shape == (4, 2, 3)
    np.testing.assert_array_equal(f.segments[-1], [[0, 1, 0], [0, 0, 0]])
    assert f.length == 4.0
    assert f.conductor is COPPER


def test_open_path_and_repeated_closing_point():
    assert Filament(SQUARE, wire_radius=1e-3, closed=False).n_segments == 3
    again = Filament([*SQUARE, SQUARE[0]], wire_radius=1e-3)
    assert len(again.points) == 4 and again.length == 4.0


def test_immutable():
    f = Filament(SQUARE, wire_radius=1e-3)
    with pytest.raises(ValueError):
        f.points[0, 0] = 5.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.wire_radius = 2.0
    source = np.array(SQUARE, dtype=float)
    g = Filament(source, wire_radius=1e-3)
    source[0, 0] = 9.0
    assert g.points[0, 0] == 0.0  # the caller's array is copied, not shared


def test_units_and_conductor_names():
    f = Filament(ureg.Quantity(np.array(SQUARE) * 10, "mm"), wire_radius="0.1 mm",
                 conductor="galinstan")
    assert f.length == pytest.approx(0.04)
    assert f.wire_radius == pytest.approx(1e-4)
    assert f.conductor is GALINSTAN


def test_translated_and_rotated_return_new_objects():
    f = Filament(SQUARE, wire_radius=1e-3, name="sq")
    moved = f.translated([1, 2, 3])
    np.testing.assert_allclose(moved.points - f.points, np.broadcast_to([1, 2, 3], (4, 3)))
    assert moved.name == "sq" and moved is not f
    turned = f.rotated(axis=[0, 0, 1], angle="90 deg")
    np.testing.assert_allclose(turned.points[1], [0, 1, 0], atol=1e-15)
    same = f.rotated(Rotation.from_euler("z", np.pi / 2))
    np.testing.assert_allclose(same.points, turned.points, atol=1e-15)
    about = f.rotated(axis=[0, 0, 1], angle=np.pi, center=[0.5, 0.5, 0])
    np.testing.assert_allclose(about.points[0], [1, 1, 0], atol=1e-15)


def test_rigid_transforms_preserve_lengths():
    rng = np.random.default_rng(1)
    f = Filament(rng.normal(size=(7, 3)), wire_radius=1e-3, closed=False)
    g = f.rotated(Rotation.random(random_state=2)).translated(rng.normal(size=3))
    np.testing.assert_allclose(g.segment_lengths, f.segment_lengths, rtol=1e-13)


@pytest.mark.parametrize("kwargs, message", [
    ({}, "`rotation` must be a scipy Rotation, or `axis` and `angle`"),
    ({"axis": [0, 0, 1]}, "`rotation` must be a scipy Rotation, or `axis` and `angle`"),
    ({"rotation": "z"}, "`rotation` must be a single scipy Rotation"),
    ({"rotation": Rotation.random(2, random_state=0)}, "must be a single scipy Rotation"),
    ({"rotation": Rotation.identity(), "angle": 1.0}, "must not be given together"),
    ({"axis": [0, 0, 0], "angle": 1.0}, "`axis` must be a non-zero 3-vector"),
])
def test_rotated_bad_arguments(kwargs, message):
    with pytest.raises(InputError, match=message):
        Filament(SQUARE, wire_radius=1e-3).rotated(**kwargs)


def test_rotated_angle_with_wrong_unit():
    with pytest.raises(UnitError, match="`angle` must be an angle"):
        Filament(SQUARE, wire_radius=1e-3).rotated(axis=[0, 0, 1], angle="3 m")


@pytest.mark.parametrize("points, kwargs, message", [
    ([[0, 0, 0], [1, 0, 0]], {}, r"at least 3 distinct vertices for a closed filament; got 2"),
    ([[0, 0, 0]], {"closed": False}, r"at least 2 distinct vertices for a open"),
    ([[0, 0], [1, 0], [1, 1]], {}, r"`points` must have shape \(n, 3\); got shape \(3, 2\)"),
    ([[0, 0, 0], [np.nan, 0, 0], [1, 1, 0]], {}, "`points` must contain only finite"),
    ([[0, 0, 0], [0, 0, 0], [1, 1, 0]], {}, "must not repeat a vertex; got vertex 0"),
    # a string is read as a quantity, element by element ('a' is pint's annum)
    ([["a", 0, 0], [1, 0, 0], [1, 1, 0]], {}, r"`points\[0\]\[0\]` must be a length"),
    ([[{}, 0, 0], [1, 0, 0], [1, 1, 0]], {}, "`points` must be a number, an array of numbers"),
])
def test_bad_points(points, kwargs, message):
    with pytest.raises(InputError, match=message):
        Filament(points, wire_radius=1e-3, **kwargs)


@pytest.mark.parametrize("radius", [0.0, -1e-3, np.inf])
def test_bad_wire_radius(radius):
    with pytest.raises(InputError, match="`wire_radius` must be a positive length"):
        Filament(SQUARE, wire_radius=radius)


def test_unknown_conductor():
    with pytest.raises(InputError, match="`conductor` must be a Conductor or one of 'copper'"):
        Filament(SQUARE, wire_radius=1e-3, conductor="unobtainium")


def test_segment_shorter_than_wire_radius_warns():
    with pytest.warns(WptskinWarning, match="shorter than the wire radius"):
        Filament([[0, 0, 0], [1e-4, 0, 0], [1e-4, 1, 0]], wire_radius=1e-3, closed=False)


def test_repr_mentions_essentials():
    text = repr(Filament(SQUARE, wire_radius=1e-3, name="sq"))
    assert "sq" in text and "length=4 m" in text and "copper" in text
