import numpy as np
import pytest

from wptskin.link import link_summary
from wptskin.link.bending import (
    bending_study,
    fixed_tuning,
    gait_series,
    obstacle_series,
    posture_result,
)
from wptskin.posture import c_shape, straight
from wptskin.studies import PAPER_OBSTACLE


@pytest.fixture(scope="module")
def design(kanada):
    """The paper's design (the root conftest's ``kanada``)."""
    return kanada


@pytest.fixture(scope="module")
def study(design):
    return bending_study(design, (0.03, 0.06, 0.09))  # the paper's radii


def test_straight_backbone_matches_the_straight_link(design):
    # The straight ArcChain puts the body from 0 to L instead of centred: a translation,
    # which changes no inductance (to rounding) and so no efficiency.
    summary = link_summary(design)
    on_chain = posture_result(design, straight(design.body_length))
    flat = posture_result(design)
    assert on_chain.joint_as_driven == pytest.approx(flat.joint_as_driven,
                                                          rel=1e-9, abs=0)
    assert flat.joint_as_driven == pytest.approx(summary.joint_loop,
                                                      rel=1e-12, abs=0)
    np.testing.assert_allclose(on_chain.coupling, flat.coupling, rtol=1e-9)


def test_bending_study_rows_and_trends(study):
    names = [r.name for r in study]
    assert names == ["straight", "C r = 3 cm", "S r = 3 cm", "C r = 6 cm", "S r = 6 cm",
                     "C r = 9 cm", "S r = 9 cm"]
    ref = study[0].result
    assert ref.fixed_efficiency == pytest.approx(ref.joint_as_driven, rel=1e-12, abs=0)
    change = {r.name: r.result.tx_inductance / ref.tx_inductance - 1 for r in study[1:]}
    # Bending the skin lowers L_TX, the more the tighter: the U's two arms face each other.
    assert all(c < 0 for c in change.values())
    assert abs(change["C r = 3 cm"]) > abs(change["C r = 6 cm"]) > abs(change["C r = 9 cm"])
    for row in study[1:]:
        # The matched maximum bounds what fixed capacitors and loads achieve.
        assert row.result.fixed_efficiency <= row.result.joint_as_driven + 1e-12
        # The paper measured more than 50 % in every posture; the model stays above it.
        assert row.result.pair_as_driven.min() > 0.5


def test_fixed_tuning_writes_the_straight_capacitors(design):
    fixed, loads = fixed_tuning(design)
    assert fixed.tuning.tx_capacitance == pytest.approx(191.7e-12, rel=1e-3, abs=0)
    assert len(loads) == len(design.units)


def test_gait_cycle_and_obstacle_sequence(design):
    phases, results = gait_series(design, steps=4)
    assert len(results) == 4 and phases[1] == pytest.approx(np.pi / 2)
    k = np.array([r.coupling for r in results])
    # The TX follows the body and the RX ride on the joints, so k varies little (< 2 %).
    assert np.ptp(k, axis=0).max() < 0.02 * k.max()
    sequence, moving = obstacle_series(design, **{**PAPER_OBSTACLE, "duration": 20.0,
                                                  "dt": 5.0})
    assert len(moving) == len(sequence.times) == 5
    assert sequence.joints[1, 1] > sequence.joints[0, 1]  # the held shape moved rearward
    assert all(r.joint_as_driven > 0.5 for r in moving)


def test_side_placement_of_a_bent_body(design):
    chain = c_shape(design.body_length, 0.09, centre=0.2)
    side = posture_result(design, chain, placement="side", side_offset=0.02)
    assert 0 < side.joint_as_driven < 1 and np.all(side.coupling > 0)
