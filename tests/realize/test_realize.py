"""Robots from Jacobians: planar, positioning and spatial realizations.

Layers: the paper's Fig. 1 and Fig. 2 results (Section III.B), closed-form geometry
(axis distances, twists), hypothesis round trips Jacobian -> robot -> Jacobian checked
with our kinematics and with roboticstoolbox-python, and error messages.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign import isotropic_design, isotropic_jacobian
from ftdesign.checks import check_revolute_jacobian
from ftdesign.kinematics import geometric_jacobian, joint_transforms
from ftdesign.measures import post_failure_singular_values
from ftdesign.paper_data import (
    FIG1_LINK_LENGTHS,
    FIG1_PROBABILITIES,
    FIG2_POST_FAILURE_SINGULAR_VALUES,
)
from ftdesign.realize import (
    RealizationError,
    RobotDesign,
    axis_angles_of,
    axis_circle,
    orthogonal_axes,
    planar_link_lengths,
    realize_planar,
    realize_positioning,
    realize_spatial,
    verified_design,
)
from ftdesign.tolerances import ATOL_REALIZATION

#: Paper values are closed forms (sqrt 2 etc.), compared to double precision.
ATOL_PAPER = 1e-12
#: Fig. 2's singular values are printed to two digits; ours are exact (1, 1, 1/2).
ATOL_FIG2_EXACT = 1e-12


def probabilities(n: int):
    return st.lists(st.floats(0.0, 1.0, allow_nan=False), min_size=n, max_size=n).filter(
        lambda p: sum(p) > 1e-3)


def rtb_jacobian(design: RobotDesign) -> np.ndarray:
    """The issue's contract: build the roboticstoolbox robot from the JSON fields."""
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    from spatialmath import SE3

    doc = design.to_dict()
    robot = rtb.DHRobot(
        [rtb.RevoluteDH(a=lk["a"], alpha=lk["alpha"], d=lk["d"], offset=lk["offset"])
         for lk in doc["dh"]],
        base=SE3(np.array(doc["base"])), tool=SE3(np.array(doc["tool"])),
    )
    return robot.jacob0(np.array(doc["q"]))[doc["task_rows"]]


# --- Section III.B.1, Fig. 1 -----------------------------------------------------------

@pytest.mark.parametrize("case", list(FIG1_PROBABILITIES))
def test_fig1_link_lengths(case):
    """Fig. 1 (sigma = 1): l = [sqrt2, sqrt2, sqrt(2/3)], [1, sqrt2, 1], [1, 1, 1],
    [sqrt2, 1, 0]."""
    d = realize_planar(isotropic_jacobian(2, FIG1_PROBABILITIES[case]))
    np.testing.assert_allclose(d.link_lengths, FIG1_LINK_LENGTHS[case], atol=ATOL_PAPER)
    np.testing.assert_allclose(d.robot.a, FIG1_LINK_LENGTHS[case], atol=ATOL_PAPER)
    assert d.verification_error <= ATOL_REALIZATION
    np.testing.assert_array_equal(d.robot.base, np.eye(4))
    np.testing.assert_array_equal(d.robot.alpha, 0.0)
    np.testing.assert_array_equal(d.robot.d, 0.0)


@pytest.mark.parametrize("f", [0, 1, 2])
def test_fig1_failing_joint_axis_through_end_effector(f):
    """Fig. 1(b)-(d): the end effector sits on the axis of the failing joint."""
    p = np.zeros(3)
    p[f] = 1.0
    d = realize_planar(isotropic_jacobian(2, p))
    T = joint_transforms(d.robot, d.q)
    p_e = T[-1, :3, 3]
    assert np.linalg.norm(p_e[:2] - T[f, :2, 3]) <= ATOL_PAPER


# --- Section III.B.2, Fig. 2 -----------------------------------------------------------

def test_fig2_equal_post_failure_singular_values_of_the_robot():
    d = realize_positioning(isotropic_jacobian(3, [0.25] * 4))
    sv = post_failure_singular_values(d.realized_jacobian)
    np.testing.assert_allclose(sv, np.tile([1.0, 1.0, 0.5], (4, 1)), atol=ATOL_FIG2_EXACT)
    np.testing.assert_allclose(sv, np.tile(FIG2_POST_FAILURE_SINGULAR_VALUES, (4, 1)),
                               atol=0.005)  # printed to two digits


@pytest.mark.parametrize("f", range(4))
def test_fig2_failing_joint_axis_through_end_effector(f):
    p = np.zeros(4)
    p[f] = 1.0
    d = realize_positioning(isotropic_jacobian(3, p))
    T = joint_transforms(d.robot, d.q)
    z, o, p_e = T[f, :3, 2], T[f, :3, 3], T[-1, :3, 3]
    assert np.linalg.norm(np.cross(z, p_e - o)) <= ATOL_PAPER
    # post-failure ellipsoid a unit sphere
    sv = post_failure_singular_values(d.realized_jacobian)[f]
    np.testing.assert_allclose(sv, 1.0, atol=ATOL_PAPER)


@pytest.mark.parametrize("p", [[0.25] * 4, [1, 0, 0, 0], [0, 0, 0, 1], [0.1, 0.4, 0.2, 0.3]])
def test_positioning_default_twists_are_right_angles(p):
    """The paper's choice for Fig. 2: consecutive twists +-90 deg."""
    d = realize_positioning(isotropic_jacobian(3, p))
    np.testing.assert_allclose(np.abs(d.robot.alpha[:-1]), np.pi / 2, atol=1e-12)


# --- closed-form geometry -------------------------------------------------------------

def test_axis_at_distance_norm_v_from_end_effector():
    rng = np.random.default_rng(4)
    J = rng.normal(size=(3, 5))
    d = realize_positioning(J, axis_angles=rng.uniform(-np.pi, np.pi, 5))
    T = joint_transforms(d.robot, d.q)
    p_e = T[-1, :3, 3]
    for i in range(5):
        z, o = T[i, :3, 2], T[i, :3, 3]
        assert abs(np.linalg.norm(np.cross(z, p_e - o)) - np.linalg.norm(J[:, i])) < 1e-12
        assert abs(z @ J[:, i]) < 1e-12


def test_axis_angles_parameterize_the_circle():
    rng = np.random.default_rng(5)
    J = rng.normal(size=(3, 4))
    t = rng.uniform(-np.pi, np.pi, 4)
    d = realize_positioning(J, axis_angles=t)
    W = joint_transforms(d.robot, d.q)[:-1, :3, 2].T
    np.testing.assert_allclose(axis_angles_of(J, W), t, atol=1e-12)
    # default axes are admissible and recovered by the explicit-axes route
    W0 = orthogonal_axes(J)
    d0 = realize_positioning(J, axes=W0)
    np.testing.assert_allclose(joint_transforms(d0.robot, d0.q)[:-1, :3, 2].T, W0, atol=1e-12)
    for v in (J[:, 0], np.zeros(3), np.array([0.0, 0.0, 2.0])):
        e1, e2 = axis_circle(v)
        np.testing.assert_allclose([e1 @ e1, e2 @ e2, e1 @ e2, e1 @ v, e2 @ v],
                                   [1, 1, 0, 0, 0], atol=1e-15)


def test_planar_zero_length_middle_link_and_zero_column():
    J = np.array([[-1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    d = realize_planar(J)
    np.testing.assert_allclose(d.link_lengths, [0.0, np.sqrt(2), 1.0, 0.0], atol=1e-15)
    assert d.verification_error <= ATOL_REALIZATION


def test_spatial_parallel_intersecting_and_coincident_axes():
    z, x = np.array([0, 0, 1.0]), np.array([1.0, 0, 0])

    def col(w, c):  # axis w through c, end effector at origin
        return np.r_[np.cross(w, -c), w]

    cases = {
        "parallel": [col(z, np.zeros(3)), col(z, x), col(z, 2 * x)],
        "intersecting": [col(z, x), col(x, x), col(np.array([0, 1.0, 0]), np.zeros(3))],
        "coincident": [col(z, x), col(z, x), col(-z, x), col(x, np.zeros(3))],
        "through EE": [col(z, np.zeros(3)), col(x, np.zeros(3))],
    }
    for name, cols in cases.items():
        J = np.array(cols).T
        d = realize_spatial(J)
        assert d.verification_error <= ATOL_REALIZATION, name
    J = np.array(cases["intersecting"]).T
    d = realize_spatial(J)
    np.testing.assert_allclose(d.robot.a[:2], 0.0, atol=1e-12)  # axes 1-2, 2-3 meet


# --- hypothesis round trips (issue acceptance) -----------------------------------------

@settings(max_examples=30, deadline=None)
@given(data=st.data(), n=st.integers(3, 6))
def test_round_trip_planar(data, n):
    p = data.draw(probabilities(n))
    sigma = data.draw(st.floats(0.1, 3.0))
    J = isotropic_jacobian(2, p, sigma)
    d = realize_planar(J)
    np.testing.assert_allclose(geometric_jacobian(d.robot, d.q)[:2], J, atol=ATOL_REALIZATION)
    np.testing.assert_allclose(rtb_jacobian(d), J, atol=ATOL_REALIZATION)
    np.testing.assert_allclose(d.robot.a, planar_link_lengths(J), atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(data=st.data(), n=st.integers(4, 6))
def test_round_trip_positioning(data, n):
    p = data.draw(probabilities(n))
    J = isotropic_jacobian(3, p, data.draw(st.floats(0.1, 3.0)))
    angles = data.draw(st.none() | st.lists(st.floats(-np.pi, np.pi), min_size=n, max_size=n))
    try:
        d = realize_positioning(J, axis_angles=angles)
    except RealizationError:
        # Standard DH is ill-conditioned for consecutive axes that are nearly, but not
        # exactly, parallel (the common normal runs off to ~1/angle); the library must
        # then refuse rather than return an inaccurate robot. Anything else is a bug.
        assert angles is not None
        W = np.array([np.cos(t) * axis_circle(J[:, i])[0] + np.sin(t) * axis_circle(J[:, i])[1]
                      for i, t in enumerate(angles)])
        s = np.linalg.norm(np.cross(W[:-1], W[1:]), axis=1)
        assert np.any((s > 0) & (s < 1e-6)), s
        return
    np.testing.assert_allclose(geometric_jacobian(d.robot, d.q)[:3], J, atol=ATOL_REALIZATION)
    np.testing.assert_allclose(rtb_jacobian(d), J, atol=ATOL_REALIZATION)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 8), seed=st.integers(0, 2**32 - 1))
def test_round_trip_spatial_random_revolute_columns(n, seed):
    rng = np.random.default_rng(seed)
    W = rng.normal(size=(3, n))
    W /= np.linalg.norm(W, axis=0)
    C = rng.normal(size=(3, n))  # points on the axes, end effector at the origin
    J = np.vstack([np.cross(W.T, -C.T).T, W])
    d = realize_spatial(J)
    np.testing.assert_allclose(d.full_jacobian, J, atol=ATOL_REALIZATION)
    np.testing.assert_allclose(rtb_jacobian(d), J, atol=ATOL_REALIZATION)


# --- records and errors ---------------------------------------------------------------

def test_design_record_to_dict():
    d = realize_planar(isotropic_jacobian(2, [1, 1, 1]), name="3R")
    doc = d.to_dict()
    assert set(doc) == {"robot", "jacobian", "dh", "q", "base", "tool", "link_lengths",
                        "task_rows", "verification_error"}
    assert doc["robot"] == "planar" and doc["task_rows"] == [0, 1]
    assert set(doc["dh"][0]) == {"a", "alpha", "d", "offset"}
    assert "link_lengths" not in realize_positioning(isotropic_jacobian(3, [1] * 4)).to_dict()
    with pytest.raises(ValueError, match="read-only"):
        d.q[0] = 1.0


def test_verification_raises():
    d = realize_planar(isotropic_jacobian(2, [1, 1, 1]))
    with pytest.raises(RealizationError, match="reproduces the target Jacobian only to"):
        verified_design("planar", d.robot, d.q + 1e-3, d.jacobian)
    assert issubclass(RealizationError, ValueError)


def test_input_errors():
    with pytest.raises(ValueError, match="2 rows"):
        realize_planar(np.ones((3, 4)))
    with pytest.raises(ValueError, match="3 rows"):
        realize_positioning(np.ones((2, 4)))
    with pytest.raises(ValueError, match="not both"):
        realize_positioning(np.ones((3, 4)), axis_angles=np.zeros(4), axes=np.ones((3, 4)))
    with pytest.raises(ValueError, match="axis_angles must have 4 values"):
        realize_positioning(np.ones((3, 4)), axis_angles=np.zeros(3))
    with pytest.raises(ValueError, match="axes column 1 must be a unit vector"):
        realize_positioning(np.ones((3, 2)), axes=np.ones((3, 2)))
    with pytest.raises(ValueError, match="axes column 2 must be orthogonal"):
        realize_positioning(np.eye(3)[:, :2], axes=np.array([[0, 0], [1, 1], [0, 0.0]]))
    with pytest.raises(ValueError, match="axes must have shape"):
        realize_positioning(np.eye(3)[:, :2], axes=np.eye(3))
    with pytest.raises(ValueError, match="J must be finite"):
        realize_planar([[np.nan, 1.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="kind must be one of"):
        RobotDesign("prismatic", None, [], [], (), 0.0)  # type: ignore[arg-type]


def test_spatial_rejects_non_revolute_columns_by_name():
    J = np.vstack([np.zeros((3, 3)), np.eye(3)])
    J[3, 1] = 2.0  # column 2: ||omega|| != 1
    with pytest.raises(ValueError, match=r"column 2 is not revolute: \|\|omega\|\| must be 1"):
        realize_spatial(J)
    J = np.vstack([np.eye(3), np.eye(3)])  # v parallel to omega
    with pytest.raises(ValueError, match="column 1 is not revolute: v must be orthogonal"):
        realize_spatial(J)
    with pytest.raises(ValueError, match="6 rows"):
        check_revolute_jacobian(np.ones((3, 4)))
    d = isotropic_design(3, [1, 1, 1, 1])
    assert d.jacobian.shape == (3, 4)


def test_design_from_dict_round_trip_and_reverification():
    import json

    for d in (realize_planar(isotropic_jacobian(2, [0.2, 0.3, 0.5])),
              realize_positioning(isotropic_jacobian(3, [0.1, 0.2, 0.3, 0.4]))):
        doc = json.loads(json.dumps(d.to_dict()))
        back = RobotDesign.from_dict(doc)
        assert back.robot == d.robot and back.kind == d.kind
        np.testing.assert_array_equal(back.q, d.q)
        doc["q"][0] += 0.1
        with pytest.raises(RealizationError):
            RobotDesign.from_dict(doc)
    with pytest.raises(ValueError, match="missing dh, q"):
        RobotDesign.from_dict({"robot": "planar", "jacobian": [[1.0]]})
    with pytest.raises(ValueError, match="robot must be one of"):
        RobotDesign.from_dict({"robot": "x", "jacobian": [[1.0]], "dh": [], "q": []})
    doc = realize_planar(isotropic_jacobian(2, [1, 1, 1])).to_dict()
    doc["jacobian"] = [[1.0, 2.0]]
    with pytest.raises(ValueError, match=r"jacobian must have shape \(2, 3\)"):
        RobotDesign.from_dict(doc)
    with pytest.raises(TypeError, match="must be a mapping"):
        RobotDesign.from_dict([1, 2])


@settings(max_examples=40, deadline=None)
@given(n=st.integers(2, 7), seed=st.integers(0, 2**32 - 1))
def test_round_trip_from_degenerate_dh_robots(n, seed):
    """Robots with parallel (alpha = 0), orthogonal and intersecting (a = 0) axes, and
    coincident axes (a = d = 0, alpha in {0, pi}): robot -> Jacobian -> robot -> Jacobian."""
    from ftdesign.kinematics import DHLink, DHRobot

    rng = np.random.default_rng(seed)
    links = tuple(
        DHLink(a=float(rng.choice([0.0, rng.uniform(0.1, 1.0)])),
               alpha=float(rng.choice([0.0, np.pi / 2, -np.pi / 2, np.pi])),
               d=float(rng.choice([0.0, rng.uniform(-1.0, 1.0)])))
        for _ in range(n))
    q = rng.choice([0.0, np.pi / 2, rng.uniform(-np.pi, np.pi)], size=n)
    J = geometric_jacobian(DHRobot(links), q)
    d = realize_spatial(J)
    np.testing.assert_allclose(d.full_jacobian, J, atol=ATOL_REALIZATION)
    np.testing.assert_allclose(rtb_jacobian(d), J, atol=ATOL_REALIZATION)


@pytest.mark.parametrize("angle,ok", [(1e-14, True), (1e-11, True), (1e-9, False),
                                      (1e-3, True)])
def test_nearly_parallel_consecutive_axes(angle, ok):
    """Axis 2 tilted by ``angle`` towards axis 1 in the plane that makes their common
    normal lie about 1/angle away: standard DH is ill-conditioned there. Below
    ATOL_PARALLEL the axes count as parallel; in between the call must refuse with
    RealizationError rather than return an inaccurate robot."""

    def col(w, c):
        w = w / np.linalg.norm(w)
        return np.r_[np.cross(w, -c), w]

    w2 = np.array([0.0, np.sin(angle), np.cos(angle)])
    J = np.array([col(np.array([0, 0, 1.0]), np.zeros(3)), col(w2, np.array([0.3, 1.0, 0])),
                  col(np.array([1.0, 0, 0]), np.array([0, 0, 1.0]))]).T
    if ok:
        assert realize_spatial(J).verification_error <= ATOL_REALIZATION
    else:
        with pytest.raises(RealizationError, match="reproduces the target Jacobian only"):
            realize_spatial(J)


@pytest.mark.parametrize("kind", ["planar", "positioning"])
def test_realized_jacobian_matches_finite_differences(kind):
    """The target Jacobian is the derivative of the realized robot's end-effector position."""
    from ftdesign.kinematics import forward_kinematics

    if kind == "planar":
        d = realize_planar(isotropic_jacobian(2, [0.1, 0.5, 0.2, 0.2]))
    else:
        d = realize_positioning(isotropic_jacobian(3, [0.1, 0.2, 0.3, 0.4, 0.5]))
    h, rows = 1e-6, list(d.task_rows)
    fd = np.empty_like(d.jacobian)
    for i in range(d.n):
        dq = np.zeros(d.n)
        dq[i] = h
        plus = forward_kinematics(d.robot, d.q + dq)[:3, 3]
        minus = forward_kinematics(d.robot, d.q - dq)[:3, 3]
        fd[:, i] = ((plus - minus) / (2 * h))[rows]
    np.testing.assert_allclose(fd, d.jacobian, atol=1e-8)
