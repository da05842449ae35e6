"""Kinematics core: DH records, forward kinematics and the geometric Jacobian.

Layers: closed forms (planar 2R), finite differences of forward kinematics, hypothesis
properties (batching, base invariance), and the independent oracle roboticstoolbox-python
``DHRobot.jacob0`` / ``fkine``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign.kinematics import (
    DHLink,
    DHRobot,
    dh_parameters,
    forward_kinematics,
    geometric_jacobian,
    joint_transforms,
)

#: Central differences with step 1e-6 on unit-size robots are accurate to about 1e-9.
ATOL_FD = 1e-7
#: Two independent double-precision implementations agree to this.
ATOL_ORACLE = 1e-10


def random_transform(rng: np.random.Generator) -> np.ndarray:
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    T = np.eye(4)
    T[:3, :3] = Q
    T[:3, 3] = rng.normal(size=3)
    return T


def random_robot(rng: np.random.Generator, n: int, base_tool: bool = True) -> DHRobot:
    links = tuple(
        DHLink(a=rng.normal(), alpha=rng.uniform(-np.pi, np.pi), d=rng.normal(),
               offset=rng.uniform(-np.pi, np.pi))
        for _ in range(n)
    )
    if base_tool:
        return DHRobot(links, base=random_transform(rng), tool=random_transform(rng))
    return DHRobot(links)


def fd_jacobian(robot: DHRobot, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    J = np.empty((6, robot.n))
    T0 = forward_kinematics(robot, q)
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = h
        Tp = forward_kinematics(robot, q + dq)
        Tm = forward_kinematics(robot, q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        # world-frame angular velocity: (R(q+h) - R(q-h)) R(q)^T / 2h is skew(omega)
        W = (Tp[:3, :3] - Tm[:3, :3]) @ T0[:3, :3].T / (2 * h)
        J[3:, i] = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
    return J


# --- closed forms -------------------------------------------------------------------

def test_planar_2r_closed_form():
    l1, l2 = 0.7, 0.4
    r = DHRobot((DHLink(l1, 0.0, 0.0), DHLink(l2, 0.0, 0.0)))
    q = np.array([0.3, -1.1])
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s12, c12 = np.sin(q.sum()), np.cos(q.sum())
    expected = np.array([
        [-l1 * s1 - l2 * s12, -l2 * s12],
        [l1 * c1 + l2 * c12, l2 * c12],
        [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [1.0, 1.0],
    ])
    np.testing.assert_allclose(geometric_jacobian(r, q), expected, atol=1e-15)
    T = forward_kinematics(r, q)
    np.testing.assert_allclose(T[:2, 3], [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12], atol=1e-15)


def test_link_transform_is_standard_dh_product():
    a, alpha, d, off, q = 0.3, 0.9, -0.2, 0.4, 1.3
    r = DHRobot((DHLink(a, alpha, d, off),))

    def Rz(t):
        c, s = np.cos(t), np.sin(t)
        return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])

    def Rx(t):
        c, s = np.cos(t), np.sin(t)
        return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])

    def Tr(x, z):
        T = np.eye(4)
        T[0, 3], T[2, 3] = x, z
        return T

    expected = Rz(q + off) @ Tr(0, d) @ Tr(a, 0) @ Rx(alpha)
    np.testing.assert_allclose(forward_kinematics(r, [q]), expected, atol=1e-15)


def test_joint_transforms_frames_and_tool_not_applied():
    rng = np.random.default_rng(1)
    r = random_robot(rng, 4)
    q = rng.normal(size=4)
    T = joint_transforms(r, q)
    assert T.shape == (5, 4, 4)
    np.testing.assert_array_equal(T[0], r.base)
    np.testing.assert_allclose(T[-1] @ r.tool, forward_kinematics(r, q), atol=1e-14)
    J = geometric_jacobian(r, q)
    np.testing.assert_allclose(J[3:], T[:-1, :3, 2].T, atol=1e-15)


# --- finite differences ---------------------------------------------------------------

@pytest.mark.parametrize("seed", range(5))
def test_jacobian_matches_finite_differences(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    r = random_robot(rng, n)
    q = rng.uniform(-np.pi, np.pi, size=n)
    np.testing.assert_allclose(geometric_jacobian(r, q), fd_jacobian(r, q), atol=ATOL_FD)


# --- properties -------------------------------------------------------------------

@settings(max_examples=25, deadline=None)
@given(n=st.integers(1, 7), seed=st.integers(0, 2**32 - 1),
       lead=st.sampled_from([(3,), (2, 3), (1, 1, 2)]))
def test_batched_equals_loop(n, seed, lead):
    rng = np.random.default_rng(seed)
    r = random_robot(rng, n)
    q = rng.uniform(-np.pi, np.pi, size=(*lead, n))
    J = geometric_jacobian(r, q)
    T = forward_kinematics(r, q)
    assert J.shape == (*lead, 6, n) and T.shape == (*lead, 4, 4)
    for idx in np.ndindex(*lead):
        np.testing.assert_allclose(J[idx], geometric_jacobian(r, q[idx]), atol=1e-14)
        np.testing.assert_allclose(T[idx], forward_kinematics(r, q[idx]), atol=1e-14)


@settings(max_examples=25, deadline=None)
@given(n=st.integers(1, 7), seed=st.integers(0, 2**32 - 1))
def test_base_rotation_rotates_jacobian(n, seed):
    """Moving the base by G rotates both Jacobian blocks by G's rotation."""
    rng = np.random.default_rng(seed)
    r = random_robot(rng, n)
    G = random_transform(rng)
    moved = DHRobot(r.links, base=G @ r.base, tool=r.tool)
    q = rng.uniform(-np.pi, np.pi, size=n)
    J, Jm = geometric_jacobian(r, q), geometric_jacobian(moved, q)
    R = G[:3, :3]
    np.testing.assert_allclose(Jm[:3], R @ J[:3], atol=1e-12)
    np.testing.assert_allclose(Jm[3:], R @ J[3:], atol=1e-12)


# --- independent oracle: roboticstoolbox-python ------------------------------------------

@settings(max_examples=12, deadline=None)
@given(n=st.integers(1, 7), seed=st.integers(0, 2**32 - 1))
def test_matches_roboticstoolbox(n, seed):
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    from spatialmath import SE3

    rng = np.random.default_rng(seed)
    r = random_robot(rng, n)
    q = rng.uniform(-np.pi, np.pi, size=n)
    oracle = rtb.DHRobot(
        [rtb.RevoluteDH(a=lk.a, alpha=lk.alpha, d=lk.d, offset=lk.offset) for lk in r.links],
        base=SE3(r.base, check=False), tool=SE3(r.tool, check=False),
    )
    np.testing.assert_allclose(geometric_jacobian(r, q), oracle.jacob0(q), atol=ATOL_ORACLE)
    np.testing.assert_allclose(forward_kinematics(r, q), oracle.fkine(q).A, atol=ATOL_ORACLE)


# --- records and validation --------------------------------------------------------------

def test_dict_round_trip_and_immutability():
    rng = np.random.default_rng(3)
    r = random_robot(rng, 3)
    r = DHRobot(r.links, base=r.base, tool=r.tool, name="test")
    back = DHRobot.from_dict(r.to_dict())
    assert back == r
    assert back != DHRobot(r.links)
    assert dh_parameters(r).shape == (3, 4)
    with pytest.raises(ValueError, match="read-only"):
        r.base[0, 0] = 2.0
    with pytest.raises(AttributeError):
        r.name = "other"  # type: ignore[misc]
    assert DHLink.from_dict({"a": 1, "alpha": 0, "d": 0}).offset == 0.0


def test_validation_messages():
    link = DHLink(1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="at least one DHLink"):
        DHRobot(())
    with pytest.raises(TypeError, match=r"links\[1\] must be a DHLink"):
        DHRobot((link, (1.0, 0.0, 0.0)))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="links must be a sequence"):
        DHRobot(link)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="base must be a 4x4"):
        DHRobot((link,), base=np.eye(3))
    with pytest.raises(ValueError, match="tool must have a rotation"):
        DHRobot((link,), tool=2 * np.eye(4))
    with pytest.raises(ValueError, match="DHLink.a must be finite"):
        DHLink(np.nan, 0.0, 0.0)
    with pytest.raises(TypeError, match="DHLink.d must be a real number"):
        DHLink(1.0, 0.0, "x")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="missing alpha"):
        DHLink.from_dict({"a": 1.0, "d": 0.0})
    with pytest.raises(ValueError, match="'links' list"):
        DHRobot.from_dict({"base": np.eye(4).tolist()})
    with pytest.raises(TypeError, match="name must be a string"):
        DHRobot((link,), name=3)  # type: ignore[arg-type]
    r = DHRobot((link, link))
    with pytest.raises(ValueError, match="must have 2 joint values"):
        geometric_jacobian(r, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="must be finite"):
        forward_kinematics(r, [0.0, np.inf])
    with pytest.raises(TypeError, match="robot must be a DHRobot"):
        geometric_jacobian("robot", [0.0])  # type: ignore[arg-type]


# --- ChainJoints: the checked joint data of a chain adapter ---------------------------------

def test_chain_joints_are_checked():
    from ftdesign.kinematics.chain import ChainJoints, KinematicChain

    j = ChainJoints("arm", ["a", "b"], ["revolute", "prismatic"], [-1, 0], [1, 0.5])
    assert j.n == 2 and j.joint_names == ("a", "b") and j.lower.dtype == float
    assert not isinstance(j, KinematicChain)  # no jacobian: only the data part
    with pytest.raises(ValueError, match="one entry per joint"):
        ChainJoints("arm", ("a", "b"), ("revolute",), [0, 0], [1, 1])
    with pytest.raises(ValueError, match="must each be one of"):
        ChainJoints("arm", ("a",), ("spherical",), [0], [1])
    with pytest.raises(ValueError, match="lower <= upper"):
        ChainJoints("arm", ("a",), ("revolute",), [1.0], [0.0])
