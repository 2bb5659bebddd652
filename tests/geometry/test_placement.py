"""Coils on a bent body (wptskin.geometry.placement) with the posture package's backbones."""

import numpy as np
import pytest

from wptskin.em import mutual_inductance, self_inductance
from wptskin.errors import InputError
from wptskin.geometry import Filament, conform, place_rigid, rectangular_helix, square_spiral
from wptskin.posture import c_shape, s_shape, straight


@pytest.fixture(scope="module")
def tx():
    return rectangular_helix("30 cm", "4 cm", 2, "3 mm", "1 mm")


def test_straight_backbone_is_a_translation(tx):
    bent = conform(tx, straight(0.4), start=0.2)
    np.testing.assert_allclose(bent.points, tx.points + [0.2, 0, 0], atol=1e-15)
    assert bent.arcs == ()
    assert self_inductance(bent) == pytest.approx(self_inductance(tx), rel=1e-13, abs=0)


@pytest.mark.parametrize("shape", [c_shape, s_shape])
def test_the_tx_keeps_its_length_and_gets_exact_arcs(tx, shape):
    chain = shape(0.4, 0.06)
    bent = conform(tx, chain, start=0.2)
    # The centreline of the coil keeps its length along the body; each side along the
    # body becomes one arc per bent stretch, at radius 6 cm -+ 2 cm.
    assert bent.length == pytest.approx(tx.length, rel=1e-12, abs=0)
    radii = sorted({round(a.radius, 9) for a in bent.arcs})
    assert radii == [0.04, 0.08]
    for arc in bent.arcs:
        ends = bent.segments[arc.first:arc.stop].reshape(-1, 3)
        dist = np.linalg.norm((ends - arc.center)[:, :2], axis=1)
        np.testing.assert_allclose(dist, arc.radius, rtol=1e-12)
    # The exact arcs and their chords give nearly the same L (chords of pi/24 rad).
    plain = Filament(bent.points, wire_radius=bent.wire_radius, closed=False)
    assert self_inductance(plain) == pytest.approx(self_inductance(bent), rel=2e-3, abs=0)


def test_side_placement_wraps_the_wall_and_keeps_handedness():
    rx = square_spiral("4 cm", 3, "1 mm", "0.25 mm")
    chain = c_shape(0.4, 0.06)
    top = place_rigid(rx, chain, 0.2)
    side = place_rigid(rx, chain, 0.2, placement="side", side_offset=0.02)
    # Rigid placements keep all distances, so the self-inductance is unchanged.
    for placed in (top, side):
        assert self_inductance(placed) == pytest.approx(self_inductance(rx), rel=1e-12,
                                                        abs=0)
    assert np.ptp(side.points[:, 2]) == pytest.approx(0.04, rel=1e-12, abs=0)
    # A proper rotation: the right-hand normal of the spiral goes to -N on the side wall.
    area = 0.5 * np.cross(side.points, np.roll(side.points, -1, axis=0)).sum(axis=0)
    _, _, normal = chain.frame(0.2)
    assert np.dot(area, -np.asarray(normal).reshape(3)) > 0


def test_rx_follows_its_unit_along_the_bend(tx):
    chain = c_shape(0.4, 0.06)
    rx = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm")
    bent_tx = conform(tx, chain, start=0.2)
    moved = [mutual_inductance(bent_tx, place_rigid(rx, chain, s, height=-0.01))
             for s in (0.1, 0.2, 0.3)]
    # At the apex of the C the RX sits under the bent TX; all three couple.
    assert all(m > 0 for m in moved)


def test_bad_placements(tx):
    with pytest.raises(InputError, match="`start` must keep the coil on the backbone"):
        conform(tx, straight(0.2), start=0.1)
    with pytest.raises(InputError, match="`placement` must be one of 'top', 'side'"):
        conform(tx, straight(0.4), start=0.2, placement="under")
    # A 1.5 cm bend of a 4 cm wide coil would fold its inner side through the centre.
    with pytest.raises(InputError, match="must bend no tighter than the coil's offset from "
                                         "the centreline; got a radius of 0.015 m at an "
                                         "offset of 0.02 m"):
        conform(tx, c_shape(0.4, 0.015), start=0.2)


def test_gaps_are_kept_on_a_bent_body(kanada):
    chain = c_shape(kanada.body_length, 0.06, centre=0.2)
    tx, *rxs, loop = kanada.coils(chain)
    # Top placement: every RX lies 1 cm below the TX plane and the loop 5 mm above it.
    assert np.all(tx.points[:, 2] >= 0)
    for rx in rxs:
        np.testing.assert_allclose(rx.points[:, 2], -kanada.tx_rx_distance, atol=1e-15)
    np.testing.assert_allclose(loop.points[:, 2], kanada.drive_loop.distance, atol=1e-15)
    # Unit 1 sits at the apex of the C: its centre is on the backbone at s = 20 cm.
    centre = (rxs[0].points.max(axis=0) + rxs[0].points.min(axis=0)) / 2
    pos, _, _ = chain.frame(0.2)
    np.testing.assert_allclose(centre[:2], np.asarray(pos).reshape(3)[:2], atol=1e-12)
