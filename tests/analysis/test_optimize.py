"""Self-motion optimization at an end-effector pose (ftdesign.analysis.optimize).

Oracles: a dense scan of the planar 3R self-motion manifold through closed-form inverse
kinematics; the optimal configurations of the paper's Fig. 6 robot (Section IV); and, on
the real Panda arm, the pose constraint, the joint limits and a non-negative gain.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ftdesign.analysis import analyze_configurations, sample_configurations
from ftdesign.analysis.optimize import ATOL_POSE, optimize_at_pose, pose_error, pose_target
from ftdesign.interop import load_urdf
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot
from tests._extras import example_urdf

L_FIG6 = np.array([0.30, 0.30, 0.40])


def planar(lengths, lower=None, upper=None):
    return dh_chain(DHRobot(tuple(DHLink(float(a), 0.0, 0.0) for a in lengths), name="3r"),
                    lower, upper)


def self_motion_scan(lengths, x, y, count=40_000):
    """All configurations of a planar 3R with its end effector at (x, y): for each
    orientation phi, closed-form 2R inverse kinematics of the wrist point (both elbows)."""
    l1, l2, l3 = lengths
    phi = np.linspace(-np.pi, np.pi, count, endpoint=False)
    wx, wy = x - l3 * np.cos(phi), y - l3 * np.sin(phi)
    c2 = (wx**2 + wy**2 - l1**2 - l2**2) / (2 * l1 * l2)
    ok = np.abs(c2) <= 1
    out = []
    for sign in (1.0, -1.0):
        t2 = sign * np.arccos(c2[ok])
        t1 = np.arctan2(wy[ok], wx[ok]) - np.arctan2(l2 * np.sin(t2), l1 + l2 * np.cos(t2))
        out.append(np.column_stack([t1, t2, phi[ok] - t1 - t2]))
    return np.concatenate(out)


@pytest.mark.parametrize("p", [None, [0.6, 0.3, 0.1], [0.0, 0.0, 1.0]])
def test_planar_3r_matches_dense_self_motion_scan(p):
    chain = planar(L_FIG6)
    q_ref = np.array([0.4, 1.0, 1.2])
    x, y = chain.forward_kinematics(q_ref)[:2, 3]
    scan = self_motion_scan(L_FIG6, x, y)
    assert_allclose(chain.forward_kinematics(scan)[:, :2, 3], [[x, y]] * len(scan), atol=1e-12)
    F_scan = analyze_configurations(chain, scan, task="planar",
                                    probabilities=p).analysis.fault_tolerance.max()
    r = optimize_at_pose(chain, [x, y, 0.0], task="planar", probabilities=p, q0=q_ref, starts=6, seed=1)
    assert r.fault_tolerance == pytest.approx(F_scan, abs=1e-6)
    assert r.position_error < ATOL_POSE and r.constraint == "position"
    assert r.gain >= 0 and r.fault_tolerance <= r.bound


@pytest.mark.parametrize("case, p, paper_deg, unique", [
    ("equal", None, (59, 39, 115), True),
    ("joint 2", [0.0, 1.0, 0.0], (59, 39, 115), False),
    ("joint 1", [1.0, 0.0, 0.0], (55, 44, 111), True),
    ("joint 3", [0.0, 0.0, 1.0], (55, 44, 111), True),
])
def test_fig6_optimal_configurations(case, p, paper_deg, unique):
    """Section IV, Fig. 6: l = [0.30, 0.30, 0.40]; the paper's optimal configurations
    (printed to the degree) are stationary on their self-motion manifolds, so optimizing at
    their end-effector positions from a perturbed start returns them (or their mirror
    images, which have the same singular values) to within 2 degrees.
    For joint 2 alone the optimum at that position is not unique (another configuration
    reaches the same value), so only the value is compared there."""
    chain = planar(L_FIG6)
    q_paper = np.radians(paper_deg)
    x, y = chain.forward_kinematics(q_paper)[:2, 3]
    r = optimize_at_pose(chain, [x, y, 0.0], task="planar", probabilities=p, q0=q_paper + 0.3, starts=4)
    F_paper = analyze_configurations(chain, q_paper[None], task="planar",
                                     probabilities=p).analysis.fault_tolerance[0]
    assert r.fault_tolerance >= F_paper - 1e-9
    assert r.fault_tolerance == pytest.approx(F_paper, abs=2e-2)  # rounding to 1 degree
    if unique:  # up to the mirror image in the line from the base to the end effector
        alpha = np.arctan2(y, x)
        mirror = np.array([2 * alpha - q_paper[0], -q_paper[1], -q_paper[2]])
        gaps = [np.degrees(np.abs(np.angle(np.exp(1j * (r.configuration - ref))))).max()
                for ref in (q_paper, mirror)]
        assert min(gaps) < 2.0, gaps


def test_joint_limits_respected():
    lo, hi = np.array([-3.0, 0.2, 0.2]), np.array([3.0, 0.6, 2.5])
    chain = planar(L_FIG6, lo, hi)
    q0 = np.array([0.5, 0.4, 1.0])
    x, y = chain.forward_kinematics(q0)[:2, 3]
    r = optimize_at_pose(chain, [x, y, 0.0], task="planar", q0=q0, starts=4)
    assert np.all(r.configuration >= lo - 1e-12) and np.all(r.configuration <= hi + 1e-12)
    assert r.position_error < ATOL_POSE
    free = optimize_at_pose(planar(L_FIG6), [x, y, 0.0], task="planar", q0=q0, starts=4)
    assert r.fault_tolerance <= free.fault_tolerance + 1e-9


def test_panda_full_pose():
    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    q0 = np.array([0.3, -0.3, 0.4, -2.2, 0.2, 2.0, 0.8])
    T = chain.forward_kinematics(q0)
    r = optimize_at_pose(chain, T, task="full", q0=q0, starts=6, seed=0)
    assert r.constraint == "pose"
    assert r.position_error < 10 * ATOL_POSE and r.orientation_error < 10 * ATOL_POSE
    assert_allclose(chain.forward_kinematics(r.configuration), T, atol=1e-8)
    assert np.all(r.configuration >= chain.lower) and np.all(r.configuration <= chain.upper)
    assert r.gain > 1e-3  # q0 is not stationary on its self-motion manifold
    a = analyze_configurations(chain, r.configuration[None], task="full")
    assert r.fault_tolerance == pytest.approx(float(a.analysis.fault_tolerance[0]), abs=1e-12)
    assert_allclose(r.post_failure_sigma_min, a.analysis.post_failure_sigma_min[0], atol=1e-12)


def test_panda_position_with_rpy_target_and_probabilities():
    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    q0 = sample_configurations(chain, 1, seed=9)[0]
    T = chain.forward_kinematics(q0)
    from scipy.spatial.transform import Rotation

    rpy = Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
    target = [*T[:3, 3], *rpy]
    p = [0.1, 0.1, 0.1, 0.5, 0.1, 0.05, 0.05]
    r = optimize_at_pose(chain, target, task="position", probabilities=p, q0=q0, starts=2)
    assert_allclose(r.target, T, atol=1e-12)
    assert r.orientation_error < 1e-8 and r.gain >= 0


def test_pose_helpers():
    T, kind = pose_target([0.1, 0.2, 0.3, np.pi / 2, 0.0, 0.0])
    assert kind == "pose"
    assert_allclose(T[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-15)
    e = pose_error(T, np.eye(4))
    assert_allclose(e, [0.1, 0.2, 0.3, np.pi / 2, 0, 0], atol=1e-15)
    assert pose_error(T, T, "position").shape == (3,)
    with pytest.raises(ValueError, match="X Y Z or X Y Z ROLL PITCH YAW"):
        pose_target([1.0, 2.0])
    with pytest.raises(ValueError, match="rotation in its upper-left"):
        pose_target(np.diag([2.0, 1.0, 1.0, 1.0]))


def test_optimize_errors():
    chain = planar(L_FIG6)
    with pytest.raises(ValueError, match=r"target pose \[2.0, 0.0, 0.0\] \(position\) is not "
                                         r"reachable within the joint limits"):
        optimize_at_pose(chain, [2.0, 0.0, 0.0], task="planar", starts=2)
    with pytest.raises(ValueError, match="fewer task rows than joints"):
        optimize_at_pose(chain, [0.5, 0.0, 0.0], task="position")
    with pytest.raises(ValueError, match="starts must be a non-negative integer"):
        optimize_at_pose(chain, [0.5, 0.0, 0.0], task="planar", starts=-1)
    with pytest.raises(ValueError, match=r"q0 must have one value per joint of 3r \(3\)"):
        optimize_at_pose(chain, [0.5, 0.0, 0.0], task="planar", q0=[0.0, 1.0])


def test_panda_optimum_is_stationary_on_its_self_motion_manifold():
    """7 joints, full pose: the self-motion manifold is a curve. Stepping along it both
    ways from the optimum (null vector of J, then Newton back onto the pose, written here
    independently of the library's inverse kinematics) must not increase F."""
    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    q0 = np.array([0.3, -0.3, 0.4, -2.2, 0.2, 2.0, 0.8])
    T = chain.forward_kinematics(q0)
    r = optimize_at_pose(chain, T, task="full", q0=q0, starts=0)
    q = r.configuration
    margin = np.minimum(q - chain.lower, chain.upper - q)
    assert np.all(margin > 0.05), "optimum on a joint limit: stationarity does not apply"

    def onto_pose(qq):
        for _ in range(20):
            e = pose_error(chain.forward_kinematics(qq), T)
            qq = qq - np.linalg.pinv(chain.jacobian(qq)) @ e
        assert np.max(np.abs(pose_error(chain.forward_kinematics(qq), T))) < 1e-12
        return qq

    n = np.linalg.svd(chain.jacobian(q))[2][-1]
    F = [analyze_configurations(chain, onto_pose(q + s * n)[None], task="full").analysis.fault_tolerance[0]
         for s in (-0.02, -0.005, 0.005, 0.02)]
    assert max(F) <= r.fault_tolerance + 1e-9
    assert r.fault_tolerance - max(F) < 1e-3  # a smooth maximum, not a kink at a singularity


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_never_worse_than_a_configuration_at_the_pose(seed):
    """Started from a configuration that holds the pose, the result holds the pose too and
    its F is at least that configuration's (the start is the first landing point)."""
    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    q = sample_configurations(chain, 1, seed=100 + seed)[0]
    T = chain.forward_kinematics(q)
    r = optimize_at_pose(chain, T, task="full", q0=q, starts=2, seed=seed)
    F_q = analyze_configurations(chain, q[None], task="full").analysis.fault_tolerance[0]
    assert_allclose(r.start, q, atol=1e-12)
    assert r.start_fault_tolerance == pytest.approx(F_q, abs=1e-12)
    assert r.fault_tolerance >= F_q - 1e-12
    assert_allclose(chain.forward_kinematics(r.configuration), T, atol=1e-8)
