"""The names before one name per measure (issue 18) still work one release, with a warning.

Each old attribute warns with a DeprecationWarning that names the record, the old name and
the new one, points at the caller's line, and returns exactly the new attribute's value.
"""

import dataclasses

import numpy as np
import pytest

from wptskin.link import link_summary
from wptskin.link.bending import posture_result, shape_chain
from wptskin.link.environment import MetalEffect


def _same(old, new):
    if old is None or new is None:
        return old is new
    return np.array_equal(np.asarray(old), np.asarray(new))


def check_alias(record, owner: str, old: str, new: str):
    with pytest.warns(DeprecationWarning) as caught:
        value = getattr(record, old)
    assert [str(w.message) for w in caught] == [
        f"`{owner}.{old}` is deprecated; use `{new}`"]
    assert caught[0].filename == __file__  # the warning points at the caller
    assert _same(value, getattr(record, new))


@pytest.fixture(scope="module")
def summary(kanada):
    return link_summary(kanada, band=False)


@pytest.mark.parametrize(("old", "new"), [
    ("pair_efficiency", "pair_direct"), ("joint_efficiency", "joint_direct"),
    ("loop_pair_efficiency", "pair_loop"), ("loop_joint_efficiency", "joint_loop"),
    ("best_joint_efficiency", "joint_as_driven")])
def test_link_summary_aliases(summary, old, new):
    check_alias(summary, "LinkSummary", old, new)


def test_joint_as_driven_is_joint_loop_with_a_drive_loop_else_joint_direct(kanada, summary):
    assert summary.joint_as_driven == summary.joint_loop != summary.joint_direct
    bare = link_summary(dataclasses.replace(kanada, drive_loop=None), band=False)
    assert bare.joint_loop is None and bare.pair_loop is None
    assert bare.joint_as_driven == bare.joint_direct


@pytest.mark.parametrize(("old", "new"), [
    ("max_efficiency", "pair_as_driven"), ("joint_max_efficiency", "joint_as_driven"),
    ("pair_direct_efficiency", "pair_direct")])
def test_posture_result_aliases(kanada, old, new):
    result = posture_result(kanada, shape_chain(kanada, "C", 0.06))
    check_alias(result, "PostureResult", old, new)


def test_posture_result_as_driven_is_the_loop_measure(kanada, summary):
    result = posture_result(kanada)  # straight: the summary's values
    np.testing.assert_array_equal(result.pair_as_driven, summary.pair_loop)
    np.testing.assert_array_equal(result.pair_direct, summary.pair_direct)
    assert result.joint_as_driven == summary.joint_loop


def test_metal_effect_alias():
    one = np.ones(2)
    effect = MetalEffect(name="motors", inductance=one, resistance=one, coupling=one[:1],
                         resonance_shift=one, joint_as_driven=0.7712, fixed_efficiency=0.75)
    check_alias(effect, "MetalEffect", "max_efficiency", "joint_as_driven")
