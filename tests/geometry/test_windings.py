import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wptskin.errors import InputError
from wptskin.geometry import GALINSTAN, rectangular_helix, square_spiral
from wptskin.geometry._proximity import closest_non_neighbours


def winding_number(f) -> float:
    """Turns of the path about the z axis through the origin (the coil's axis)."""
    phi = np.unwrap(np.arctan2(f.points[:, 1], f.points[:, 0]))
    return (phi[-1] - phi[0]) / (2 * np.pi)


def test_paper_tx_stacked():
    tx = rectangular_helix("55 cm", "4 cm", 2, "3 mm", "1 mm")
    assert tx.conductor is GALINSTAN and not tx.closed and tx.name == "TX"
    np.testing.assert_allclose(tx.points.min(axis=0), [-0.275, -0.02, 0.0])
    np.testing.assert_allclose(tx.points.max(axis=0), [0.275, 0.02, 0.003])
    assert sorted(set(np.round(tx.points[:, 2], 12))) == [0.0, 0.003]
    # Each turn is the 2 (L + W) rectangle less the 6 mm lead gap (two pitches by default),
    # plus one straight step of sqrt(gap^2 + pitch^2) between the turns.
    gap, pitch = 0.006, 0.003
    expected = 2 * (2 * (0.55 + 0.04) - gap) + np.hypot(gap, pitch)
    assert tx.length == pytest.approx(expected, rel=1e-12, abs=0)
    # Leads: start at the middle of the -x side, end one lead gap further round, one up.
    np.testing.assert_allclose(tx.points[0], [-0.275, 0, 0])
    np.testing.assert_allclose(tx.points[-1], [-0.275, gap, pitch])
    # The winding number is the turns less the angle the lead gap subtends (<1 %).
    assert winding_number(tx) == pytest.approx(2, abs=0.01)


def test_planar_nests_inward_at_pitch():
    tx = rectangular_helix("55 cm", "4 cm", 3, "3 mm", "1 mm", winding="planar")
    assert np.all(tx.points[:, 2] == 0)
    xs = sorted(set(np.round(tx.points[:, 0], 12)))
    np.testing.assert_allclose(xs[:3], [-0.275, -0.272, -0.269])
    ys = sorted(set(np.round(tx.points[:, 1], 12)))
    np.testing.assert_allclose(ys[:3], [-0.02, -0.017, -0.014])


def test_paper_rx_spiral():
    rx = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm")
    assert rx.conductor.name == "copper" and rx.name == "RX"
    np.testing.assert_allclose(np.ptp(rx.points[:, :2], axis=0), [0.04, 0.04])
    assert winding_number(rx) == pytest.approx(4, abs=0.02)
    # Turn k is a square of side 4 cm - 2 k pitch: four turns of 4 sides less the lead gap
    # (1.2 mm) per turn, plus three inward steps of hypot(gap, pitch).
    sides = 0.04 - 2 * 0.0006 * np.arange(4)
    expected = (4 * sides - 0.0012).sum() + 3 * np.hypot(0.0012, 0.0006)
    assert rx.length == pytest.approx(expected, rel=1e-12, abs=0)


def test_stacked_spiral_has_equal_turns():
    rx = square_spiral("2 cm", 3, "1 mm", "0.2 mm", winding="stacked")
    assert sorted(set(np.round(rx.points[:, 2], 12))) == [0.0, 0.001, 0.002]
    np.testing.assert_allclose(np.ptp(rx.points[:, :2], axis=0), [0.02, 0.02])


def test_fractional_turns_end_part_way_round():
    half = rectangular_helix("20 cm", "4 cm", 1.5, "3 mm", "1 mm")
    np.testing.assert_allclose(half.points[-1], [0.1, 0.0, 0.003], atol=1e-15)
    assert winding_number(half) == pytest.approx(1.5, abs=1e-12)
    one = rectangular_helix("20 cm", "4 cm", 1, "3 mm", "1 mm")
    assert np.all(one.points[:, 2] == 0)


def test_rounded_corners_stay_on_the_rounded_rectangle():
    r = 0.01
    tx = rectangular_helix("30 cm", "4 cm", 1, "3 mm", "1 mm", corner_radius=r)
    x, y = np.abs(tx.points[:, 0]), np.abs(tx.points[:, 1])
    corner = (x > 0.15 - r) & (y > 0.02 - r)
    dist = np.hypot(x[corner] - (0.15 - r), y[corner] - (0.02 - r))
    np.testing.assert_allclose(dist, r, rtol=1e-12)
    # Chords stay within an eighth of a wire radius of the arc, none shorter than the wire.
    mid = 0.5 * (tx.points[1:] + tx.points[:-1])
    mx, my = np.abs(mid[:, 0]), np.abs(mid[:, 1])
    on_arc = (mx > 0.15 - r) & (my > 0.02 - r)
    sag = r - np.hypot(mx[on_arc] - (0.15 - r), my[on_arc] - (0.02 - r))
    assert on_arc.sum() >= 4 and 0 < sag.max() <= 1e-3 / 8
    assert tx.segment_lengths.min() >= 1e-3
    assert tx.length < 2 * (0.30 + 0.04)  # rounding shortens the path


def test_custom_lead_gap():
    rx = square_spiral("4 cm", 2, "1 mm", "0.25 mm", lead_gap="5 mm")
    np.testing.assert_allclose(rx.points[-1], [-0.019, 0.005, 0.0])


@pytest.mark.parametrize("kwargs, message", [
    ({"length": 0}, "`length` must be a positive length; got 0.0 m"),
    ({"width": "-4 cm"}, "`width` must be a positive length"),
    ({"turns": 0.5}, r"`turns` must be at least 1 \(a coil needs one whole turn\); got 0.5"),
    ({"pitch": "1.5 mm"}, r"`pitch` must be at least two wire radii \(0.002 m\), or the turns "
                          "would overlap; got 0.0015 m"),
    ({"winding": "wound"}, "`winding` must be one of 'stacked', 'planar'; got 'wound'"),
    ({"winding": "planar", "turns": 8}, r"`turns` must be at most 7 for a planar winding "
                                        r"0.04 m wide at a pitch of 0.003 m \(the inner turn "
                                        "would collapse\\); got 8"),
    ({"corner_radius": "3 cm"}, r"`corner_radius` must be at most half the shorter side "
                                r"\(0.02 m\)"),
    ({"lead_gap": "2.5 cm"}, r"`lead_gap` must be shorter than the straight part of the inner "
                             r"turn's side at -x \(0.02 m\)"),
    ({"wire_radius": 0}, "`wire_radius` must be a positive length"),
    # issue 19: a TX 0.1 mm wide with a 1 mm wire was accepted and computed
    ({"width": "0.1 mm"}, r"`width` must be more than two wire radii \(0.002 m\), or the "
                          "opposite sides' wires would touch; got 0.0001 m"),
    ({"length": "2 mm"}, r"`length` must be more than two wire radii \(0.002 m\)"),
])
def test_helix_bad_input(kwargs, message):
    args = {"length": "55 cm", "width": "4 cm", "turns": 2, "pitch": "3 mm",
            "wire_radius": "1 mm", **kwargs}
    with pytest.raises(InputError, match=message):
        rectangular_helix(**args)


def test_spiral_too_many_turns_says_how_many_fit():
    with pytest.raises(InputError, match="`turns` must be at most 33 for a planar winding"):
        square_spiral("4 cm", 40, "0.6 mm", "0.25 mm")
    assert winding_number(square_spiral("4 cm", 33, "0.6 mm", "0.25 mm")) == pytest.approx(
        33, abs=0.5)


@settings(max_examples=60, deadline=None)
@given(length=st.floats(0.02, 0.6), aspect=st.floats(0.1, 1.0), turns=st.floats(1, 6),
       pitch_in_radii=st.floats(2.0, 6.0), winding=st.sampled_from(["stacked", "planar"]),
       rounded=st.floats(0, 1))
def test_windings_never_intersect_themselves(length, aspect, turns, pitch_in_radii, winding,
                                             rounded):
    a = 2e-4
    width = max(length * aspect, 0.01)
    pitch = pitch_in_radii * a
    if winding == "planar" and width - 2 * np.ceil(turns - 1) * pitch <= 4 * pitch:
        return  # would collapse: tested above
    corner = rounded * 0.25 * width
    inner = width - 2 * (np.ceil(turns) - 1) * (pitch if winding == "planar" else 0)
    if inner / 2 - max(corner - (np.ceil(turns) - 1) * pitch, 0) <= 2 * pitch:
        return  # the lead gap would not fit: tested above
    f = rectangular_helix(length, width, turns, pitch, a, winding=winding,
                          corner_radius=corner, lead_gap=2 * pitch)
    assert closest_non_neighbours(f.segments, f.closed, skip_length=0.0)[0] > 0
    # Parts of the path more than three pitches apart along it (other turns, or the far side
    # of a corner) are a pitch apart, except (1) the diagonal steps of neighbouring turns,
    # parallel and pitch * gap / hypot(gap, pitch) = pitch * 2/sqrt(5) apart (gap = 2 pitch
    # here), and (2) rounded corners, whose polygon chords cut in by at most a/8.
    dist, _, _ = closest_non_neighbours(f.segments, f.closed, skip_length=3 * pitch)
    assert dist >= min(pitch * 2 / np.sqrt(5), pitch - a / 8) * (1 - 1e-9)
    # Fractional turns are fractions of the last turn's length, not of its angle, so only
    # the whole turns are compared, allowing for the angle the lead gap subtends at the
    # axis from the innermost turn's side at -x.
    half_x = length / 2 - (np.ceil(turns) - 1) * (pitch if winding == "planar" else 0)
    allowance = np.arctan(2 * pitch / half_x) / (2 * np.pi)
    assert np.floor(turns) - allowance * (1 + 1e-9) < winding_number(f) <= np.ceil(turns)
