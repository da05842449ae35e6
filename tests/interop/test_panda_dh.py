"""The Panda shipped as a standard DH table (ftdesign.interop.examples.panda_dh).

Layers: the table itself (Franka's published limits, the file read by ``load_dh`` as
``--dh`` reads it), a closed form (the tool point at q = 0), and the independent oracle:
example-robot-data's URDF chain through pinocchio, whose tool pose and [v; omega] world
Jacobian must agree at random configurations to 1e-9 (skipped without the test extra).
"""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose

from ftdesign.interop.dh import DHChain, load_dh
from ftdesign.interop.examples import panda_dh, panda_dh_file
from tests._extras import example_urdf, needs_example_robots

#: The brief's acceptance tolerance between the DH table and the URDF chain.
ATOL_PANDA_DH = 1e-9

#: Franka's documented joint limits, radians.
PANDA_LIMITS = [(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
                (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)]


def test_the_shipped_file_is_a_dh_table_with_the_published_limits():
    path = panda_dh_file()
    assert path.is_file() and path.suffix == ".json"
    arm = panda_dh()
    assert isinstance(arm, DHChain) and arm.n == 7 and arm.name == "panda"
    assert_allclose(np.stack([arm.lower, arm.upper], axis=1), PANDA_LIMITS, atol=0)
    again = load_dh(path)
    assert_allclose(again.robot.tool, arm.robot.tool, atol=0)


def test_tool_point_at_zero_is_the_stacked_offsets():
    # q = 0: links 1-7 stack d1 + d3 + d5 up, the wrist offset a6 forward and d7 down
    T = panda_dh().forward_kinematics(np.zeros(7))
    assert_allclose(T[:3, 3], [0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.2104], atol=1e-12)
    assert_allclose(T[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


@needs_example_robots
def test_pose_and_jacobian_match_the_urdf_chain():
    from ftdesign.interop import load_urdf

    urdf = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    dh = panda_dh()
    assert_allclose(urdf.lower, dh.lower, atol=0)
    assert_allclose(urdf.upper, dh.upper, atol=0)
    q = np.random.default_rng(7).uniform(dh.lower, dh.upper, (64, 7))
    Tu, Td = urdf.forward_kinematics(q), dh.forward_kinematics(q)
    assert_allclose(Td[:, :3, 3], Tu[:, :3, 3], atol=ATOL_PANDA_DH)
    assert_allclose(dh.jacobian(q), urdf.jacobian(q), atol=ATOL_PANDA_DH)
    # the tool frame too (the table turns it -45 deg about the joint-7 axis to match)
    assert_allclose(Td[:, :3, :3], Tu[:, :3, :3], atol=ATOL_PANDA_DH)


@needs_example_robots
def test_a_wrong_table_is_caught():
    # the check can fail: the elbow offset with the sign of link 3's a
    from ftdesign.interop import load_urdf
    from ftdesign.kinematics import DHLink, DHRobot, geometric_jacobian

    urdf = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    r = panda_dh().robot
    links = list(r.links)
    links[3] = DHLink(0.0825, links[3].alpha, links[3].d, links[3].offset)
    wrong = DHRobot(tuple(links), base=r.base, tool=r.tool)
    q = np.random.default_rng(8).uniform(urdf.lower, urdf.upper, (16, 7))
    assert np.abs(geometric_jacobian(wrong, q) - urdf.jacobian(q)).max() > 1e-3
