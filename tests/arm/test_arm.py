"""The arm record and its builders: every field checked once, errors naming the argument."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ftdesign.arm import Arm, ArmSource, arm_from_chain, arm_from_links, check_limits_inside
from ftdesign.checks import JointLimitsError
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.kinematics.chain import ChainJoints


def _chain(n=4):
    return dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * n))


class _Prismatic(ChainJoints):
    """A chain whose third joint is prismatic (only the joint data is read)."""

    def jacobian(self, q):  # pragma: no cover - not evaluated here
        raise AssertionError("the arm record reads only the joint data")

    def forward_kinematics(self, q):  # pragma: no cover - not evaluated here
        raise AssertionError("the arm record reads only the joint data")


def test_planar_arm_fields():
    arm = arm_from_links([1, 2, 3], probabilities=[0.1, 0.1, 0.2])
    assert isinstance(arm, Arm)
    assert arm.kind == "planar" and arm.is_planar and arm.chain is None
    assert arm.n == 3
    assert arm.joint_types == ("revolute",) * 3
    assert arm.joint_units == ("deg",) * 3
    assert arm.task.row_names == ("x", "y")
    np.testing.assert_array_equal(arm.link_lengths, [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(arm.physical_limits, np.tile([-np.inf, np.inf], (3, 1)))
    assert arm.artificial_limits is None
    np.testing.assert_allclose(arm.weights, [0.25, 0.25, 0.5], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(arm.limits_A, arm.physical_limits)
    assert arm.source.option == "python" and arm.name == "planar 3R"


def test_equal_weights_when_no_probabilities():
    np.testing.assert_allclose(arm_from_links([1, 1, 1, 1]).weights, [0.25] * 4)


def test_arrays_are_read_only_copies():
    lengths = np.array([1.0, 1.0, 1.0])
    arm = arm_from_links(lengths)
    lengths[0] = 5.0
    assert arm.link_lengths[0] == 1.0
    with pytest.raises(ValueError):
        arm.link_lengths[0] = 2.0
    with pytest.raises(ValueError):
        arm.physical_limits[0, 0] = 2.0


def test_spatial_arm_defaults_to_the_chain_limits():
    chain = _chain(3)
    chain = type(chain)(chain.robot, np.array([-1.0, -2.0, -3.0]), np.array([1.0, 2.0, 3.0]))
    arm = arm_from_chain(chain, task="full")
    assert arm.kind == "spatial" and not arm.is_planar and arm.chain is chain
    assert arm.task.m == 6 and arm.link_lengths is None
    np.testing.assert_array_equal(arm.physical_limits, [[-1, 1], [-2, 2], [-3, 3]])


def test_prismatic_units():
    chain = _Prismatic("p", ("a", "b", "c"), ("revolute", "revolute", "prismatic"),
                       [-1.0, -1.0, -0.1], [1.0, 1.0, 0.1])
    arm = arm_from_chain(chain)
    assert arm.joint_units == ("deg", "deg", "m")
    np.testing.assert_array_equal(arm.physical_limits[2], [-0.1, 0.1])


@pytest.mark.parametrize("lengths, match", [
    ([1, -1, 1], "lengths must be finite, non-negative"),
    ([0, 0, 0], "not all zero"),
    ([1, np.nan, 1], "finite"),
    ([1, np.inf, 1], "finite"),
    ([], "non-empty"),
    ([[1, 1], [1, 1]], "1-D"),
])
def test_bad_lengths(lengths, match):
    with pytest.raises(ValueError, match=match):
        arm_from_links(lengths)


def test_bad_limits_name_the_argument_and_joint():
    with pytest.raises(JointLimitsError, match="physical_limits of joint 1 must have lo <= hi"
                       ) as info:
        arm_from_links([1, 1, 1], physical_limits=[[-1, 1], [1, -1], [-1, 1]])
    assert info.value.joint == 1 and info.value.name == "physical_limits"
    with pytest.raises(JointLimitsError, match="artificial_limits must not contain NaN") as info:
        arm_from_links([1, 1, 1], artificial_limits=[[-1, 1], [-1, 1], [np.nan, 1]])
    assert info.value.joint == 2
    with pytest.raises(JointLimitsError, match="one .lo, hi. pair per joint"):
        arm_from_links([1, 1, 1], physical_limits=[[-1, 1]] * 2)


def test_artificial_limits_inside_physical():
    C = [[-1, 1]] * 3
    with pytest.raises(JointLimitsError, match="artificial_limits of joint 2 must lie inside"
                       ) as info:
        arm_from_links([1, 1, 1], physical_limits=C, artificial_limits=[[-1, 1]] * 2 + [[0, 2]])
    assert info.value.joint == 2
    arm = arm_from_links([1, 1, 1], physical_limits=C, artificial_limits=[[-0.5, 0.5]] * 3)
    np.testing.assert_array_equal(arm.limits_A, [[-0.5, 0.5]] * 3)


def test_a_full_turn_takes_any_artificial_range():
    # a revolute joint that turns fully reads its angles modulo a turn
    C = np.array([[-np.pi, np.pi]])
    check_limits_inside(np.array([[2.0, 5.0]]), C, ("revolute",))
    with pytest.raises(JointLimitsError):
        check_limits_inside(np.array([[2.0, 5.0]]), C, ("prismatic",))


def test_bad_probabilities():
    with pytest.raises(ValueError, match="probabilities must have one value per joint"):
        arm_from_links([1, 1, 1], probabilities=[0.5, 0.5])
    with pytest.raises(ValueError, match="probabilities must each be at most 1"):
        arm_from_links([1, 1, 1], probabilities=[0.5, 0.5, 2])


def test_chain_type_and_task_are_checked():
    with pytest.raises(TypeError, match="chain must be a KinematicChain"):
        arm_from_chain([1, 1, 1])
    with pytest.raises(ValueError, match="task"):
        arm_from_chain(_chain(), task="sideways")


def test_source_json_and_label():
    s = ArmSource("xacro", path="a.xacro", ee="tool", xacro_args={"l": "0.5"})
    assert s.to_dict() == {"xacro": "a.xacro", "ee": "tool", "xacro_args": {"l": "0.5"}}
    assert s.label == "--xacro a.xacro"
    assert ArmSource("dh", path="t.csv").to_dict() == {"dh": "t.csv"}
    assert ArmSource("design", path="d.json").to_dict() == {"design": "d.json"}
    with pytest.raises(ValueError, match="option must be one of"):
        ArmSource("stl")


@given(st.lists(st.floats(0.01, 10), min_size=2, max_size=7),
       st.lists(st.floats(0.001, 1), min_size=7, max_size=7))
def test_weights_are_eq4(lengths, p):
    p = p[: len(lengths)]
    w = arm_from_links(lengths, probabilities=p).weights
    np.testing.assert_allclose(w, np.asarray(p) / np.sum(p), rtol=1e-14)
    assert abs(w.sum() - 1.0) < 1e-12


def test_arm_with_rebuilds_and_checks():
    from ftdesign.arm import arm_with

    arm = arm_from_links([1, 1, 1], physical_limits=[[-1, 1]] * 3)
    new = arm_with(arm, link_lengths=[2, 1, 1], artificial_limits=[[-0.5, 0.5]] * 3)
    np.testing.assert_array_equal(new.link_lengths, [2, 1, 1])
    np.testing.assert_array_equal(new.physical_limits, arm.physical_limits)
    with pytest.raises(JointLimitsError, match="must lie inside"):
        arm_with(arm, artificial_limits=[[-2, 0.5]] * 3)
    spatial = arm_from_chain(_chain(3))
    with pytest.raises(ValueError, match="link_lengths are for planar arms"):
        arm_with(spatial, link_lengths=[1, 1, 1])
    assert arm_with(spatial, probabilities=[1, 0, 0]).weights.tolist() == [1.0, 0.0, 0.0]
