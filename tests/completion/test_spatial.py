"""Task completion of spatial arms: the verified lower bound, the proven upper bound, the
reach shells, the plan (issue 22, "Spatial arms")."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from ftdesign.arm import arm_from_chain
from ftdesign.completion import REASONS, check_path, task_completion
from ftdesign.completion.reach import locked_reach, reach_bound
from ftdesign.completion.spatial import targets_from_path, verify_recovery
from ftdesign.completion.spatial_plan import (
    check_spatial_tracking,
    evaluate_spatial,
    plan_spatial,
    self_motion_samples,
)
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.tolerances import ATOL_COMPLETION_FK, ATOL_COMPLETION_STEP

STEP = np.radians(10.0)

#: A spatial 5R arm with skew axes (standard DH: a, alpha, d).
ARM_5R = DHRobot((DHLink(0.0, np.pi / 2, 0.4), DHLink(0.5, 0.0, 0.0),
                  DHLink(0.4, np.pi / 2, 0.05), DHLink(0.0, -np.pi / 2, 0.3),
                  DHLink(0.15, 0.0, 0.0)))

Q_5R = np.array([0.3, 0.5, -0.9, 0.6, 0.4])


def _chain(lo=-3.0, hi=3.0):
    return dh_chain(ARM_5R, [lo] * 5, [hi] * 5)


def _track(chain, max_step=STEP, samples=4, task="position"):
    C = np.stack([chain.lower, chain.upper], axis=1)
    return check_spatial_tracking(chain, task=task, physical_limits=C, artificial_limits=C,
                                  max_step=max_step, samples=samples)


def _line(chain, q, K, delta):
    x0 = chain.forward_kinematics(q)[:3, 3]
    return x0 + np.linspace(0.0, 1.0, K)[:, None] * np.asarray(delta)


def _assert_recoveries_verified(chain, res, X, max_step):
    """Every counted recovery reaches its waypoints by the chain's own FK to 1e-6, keeps the
    locked joint frozen, stays inside C and steps within the bound; and S = 1 exactly
    where one is stored."""
    K, n = res.recoverable.shape
    assert set(res.recoveries) == {(int(i), int(k)) for k, i in
                                   np.argwhere(res.recoverable[:-1])}
    for (i, k), rec in res.recoveries.items():
        assert rec.shape == (K - k, n)
        np.testing.assert_array_equal(rec[0], res.trajectory[k])
        p = chain.forward_kinematics(rec)[:, :3, 3]
        assert np.abs(p - X[k:]).max() <= ATOL_COMPLETION_FK
        assert np.all(rec[:, i] == rec[0, i])
        assert np.all(rec >= chain.lower - 1e-9) and np.all(rec <= chain.upper + 1e-9)
        assert np.abs(np.diff(rec, axis=0)).max(initial=0.0) <= max_step + 1e-9


def test_reach_shells_hold_every_configuration():
    """The healthy and every locked shell contain the end effector at random
    configurations (a rigorous bound: any violation would be a wrong proof)."""
    chain = _chain()
    bound = reach_bound(chain, chain.lower, chain.upper)
    rng = np.random.default_rng(1)
    q = rng.uniform(-np.pi, np.pi, (400, 5))
    p = chain.forward_kinematics(q)[:, :3, 3]
    assert np.linalg.norm(p - bound.points[0], axis=1).max() <= bound.radius + 1e-9
    for i in range(5):
        c = q[:20, i]
        centre, r_out, r_in = locked_reach(bound, chain, i, c)
        assert np.all(r_out <= bound.radius + 1e-9)
        for b in range(20):
            qq = q.copy()
            qq[:, i] = c[b]
            d = np.linalg.norm(chain.forward_kinematics(qq)[:, :3, 3] - centre[b], axis=1)
            assert d.max() <= r_out[b] + 1e-9 and d.min() >= r_in[b] - 1e-9


def test_a_waypoint_beyond_the_locked_reach_is_lost_in_both_bounds():
    chain = _chain()
    folded = Q_5R.copy()
    folded[2] = -2.8                      # elbow folded: joint 3 locked here reaches little
    stretched = Q_5R.copy()
    stretched[2] = 0.0
    X = chain.forward_kinematics(np.stack([folded, stretched]))[:, :3, 3]
    bound = reach_bound(chain, chain.lower, chain.upper)
    centre, r_out, _ = locked_reach(bound, chain, 2, [folded[2]])
    assert np.linalg.norm(X[1] - centre[0]) > r_out[0] + 1e-3   # the premise
    track = _track(chain, max_step=np.pi)                          # no step bound
    res = evaluate_spatial(track, check_path(X, dim=3), np.stack([folded, stretched]),
                           np.full(5, 0.2))
    assert not res.recoverable[0, 2] and not res.recoverable_upper[0, 2]
    assert REASONS[res.reasons[0, 2]] == "out of reach" and res.first_failed[0, 2] == 1
    assert [f["proven"] for f in res.failures() if f["joint"] == 3] == [True]
    assert res.probability <= res.probability_upper <= 0.8 + 1e-12


def test_a_short_path_well_inside_is_recoverable_after_any_lock():
    chain = _chain()
    X = _line(chain, Q_5R, 6, [0.02, -0.015, 0.01])
    track = _track(chain)
    targets = targets_from_path(X, full=False)
    samples, valid, _ = self_motion_samples(replace(track, samples=1), targets)
    assert valid[:, 0].all()
    q = samples[:, 0]
    res = evaluate_spatial(track, check_path(X, dim=3), q, np.full(5, 0.2))
    assert res.recoverable.all() and res.recoverable_upper.all()
    assert res.probability == pytest.approx(1.0) and res.probability_upper == pytest.approx(1.0)
    _assert_recoveries_verified(chain, res, X, STEP)
    for (i, k), rec in res.recoveries.items():
        assert verify_recovery(track, targets, res.trajectory[k], i, k, rec) == -1
        broken = rec.copy()
        broken[-1, (i + 1) % 5] += 1e-4       # off its waypoint by about 1e-5 m or more
        if len(rec) > 1:
            assert verify_recovery(track, targets, res.trajectory[k], i, k, broken) == len(X) - 1


def test_one_waypoint_path_has_probability_one():
    chain = _chain()
    arm = arm_from_chain(chain)
    X = chain.forward_kinematics(Q_5R)[None, :3, 3]
    res = task_completion(arm, check_path(X, dim=3), trajectory=Q_5R[None], samples=2)
    assert res.probability == 1.0 and res.probability_upper == 1.0
    planned = task_completion(arm, check_path(X, dim=3), samples=2)
    assert planned.probability == 1.0 and planned.mode == "plan"


def test_plan_is_deterministic_and_at_least_the_given_trajectory():
    chain = _chain()
    arm = arm_from_chain(chain, probabilities=[0.1, 0.3, 0.2, 0.2, 0.2])
    X = _line(chain, Q_5R, 8, [0.15, 0.1, -0.05])
    path = check_path(X, dim=3)
    track = _track(chain, samples=6)
    samples, valid, _ = self_motion_samples(track, targets_from_path(X, full=False))
    given = samples[:, 0]
    res = task_completion(arm, path, trajectory=given, samples=6, seed=3)
    assert res.mode == "evaluate" and res.settings["plan_gain"] >= -1e-12
    a = plan_spatial(track, path, arm.weights)
    b = plan_spatial(track, path, arm.weights)
    np.testing.assert_array_equal(a.trajectory, b.trajectory)
    assert a.probability == b.probability == pytest.approx(a.settings["plan_value"])
    assert 0.0 <= a.probability <= a.probability_upper <= 1.0
    assert np.all(a.recoverable <= a.recoverable_upper)
    _assert_recoveries_verified(chain, a, X, STEP)


def test_checks_name_what_is_wrong():
    chain = _chain()
    X = _line(chain, Q_5R, 3, [0.02, 0.0, 0.0])
    track = _track(chain)
    with pytest.raises(ValueError, match="misses its waypoint"):
        evaluate_spatial(track, check_path(X, dim=3), np.tile(Q_5R, (3, 1)), np.full(5, 0.2))
    with pytest.raises(ValueError, match="position or the full pose"):
        check_spatial_tracking(chain, task="planar", physical_limits=[[-1, 1]] * 5,
                               artificial_limits=[[-1, 1]] * 5, max_step=STEP)
    arm = arm_from_chain(chain, task="x,y,rz")
    with pytest.raises(ValueError, match="--task position"):
        task_completion(arm, check_path(X, dim=3))
    with pytest.raises(ValueError, match="tracks positions"):
        task_completion(arm_from_chain(chain), check_path(X[:, :2], dim=2))


def test_full_task_tracks_poses():
    """A 7R arm tracking poses: one joint locked leaves 6, so locks can be recovered; the
    recoveries meet the poses to 1e-6 (position and rotation angle)."""
    robot = DHRobot((DHLink(0.0, np.pi / 2, 0.3), DHLink(0.0, -np.pi / 2, 0.0),
                     DHLink(0.05, np.pi / 2, 0.4), DHLink(-0.05, -np.pi / 2, 0.0),
                     DHLink(0.0, np.pi / 2, 0.35), DHLink(0.0, -np.pi / 2, 0.0),
                     DHLink(0.0, 0.0, 0.1)))
    chain = dh_chain(robot, [-np.pi] * 7, [np.pi] * 7)
    q0 = np.array([0.2, 0.6, -0.3, -1.2, 0.4, 0.8, 0.1])
    T0 = chain.forward_kinematics(q0)
    from scipy.spatial.transform import Rotation

    rv = Rotation.from_matrix(T0[:3, :3]).as_rotvec()
    K = 5
    X = np.hstack([T0[:3, 3] + np.linspace(0, 1, K)[:, None] * [0.03, 0.02, 0.0],
                   np.tile(rv, (K, 1)) + np.linspace(0, 1, K)[:, None] * [0.0, 0.0, 0.05]])
    arm = arm_from_chain(chain, task="full")
    res = task_completion(arm, check_path(X, dim=6), samples=3)
    assert 0.0 <= res.probability <= res.probability_upper <= 1.0
    assert res.probability > 0.5
    R = Rotation.from_rotvec(X[:, 3:]).as_matrix()
    for (_, k), rec in res.recoveries.items():
        T = chain.forward_kinematics(rec)
        assert np.abs(T[:, :3, 3] - X[k:, :3]).max() <= ATOL_COMPLETION_FK
        assert np.abs(T[:, :3, :3] - R[k:]).max() <= 2 * ATOL_COMPLETION_FK


def test_panda_bounds_and_verified_recoveries(panda_urdf):
    from ftdesign.interop import load_urdf

    chain = load_urdf(panda_urdf, "panda_hand_tcp")
    arm = arm_from_chain(chain, task="position")
    q_home = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.78])
    X = _line(chain, q_home, 10, [0.25, 0.15, -0.1])
    path = check_path(X, dim=3)
    res = task_completion(arm, path, samples=4, seed=1)
    assert 0.0 <= res.probability <= res.probability_upper <= 1.0
    assert np.all(res.recoverable <= res.recoverable_upper)
    doc = res.to_dict()
    assert doc["probability_lower"] == doc["probability_of_completion"]
    assert np.array(doc["recoverable"]["upper"]).shape == (10, 7)
    _assert_recoveries_verified(chain, res, X, STEP)
    # the Panda's shells hold its configurations too
    bound = reach_bound(chain, chain.lower, chain.upper)
    q = np.random.default_rng(2).uniform(chain.lower, chain.upper, (500, 7))
    for i in range(7):
        centre, r_out, r_in = locked_reach(bound, chain, i, q[:, i])
        d = np.linalg.norm(chain.forward_kinematics(q)[:, :3, 3] - centre, axis=1)
        assert np.all(d <= r_out + 1e-9) and np.all(d >= r_in - 1e-9)
    one = task_completion(arm, check_path(X[:1], dim=3), samples=2)
    assert one.probability == 1.0 and one.probability_upper == 1.0
    assert ATOL_COMPLETION_STEP < ATOL_COMPLETION_FK


def test_compiled_and_numpy_steps_decide_alike():
    pytest.importorskip("numba", reason="needs pip install ftdesign[fast] (numba)")
    chain = _chain()
    X = _line(chain, Q_5R, 6, [0.12, -0.1, 0.08])
    track = _track(chain)
    samples, valid, _ = self_motion_samples(replace(track, samples=1),
                                            targets_from_path(X, full=False))
    path = check_path(X, dim=3)
    a = evaluate_spatial(track, path, samples[:, 0], np.full(5, 0.2), backend="numba")
    b = evaluate_spatial(track, path, samples[:, 0], np.full(5, 0.2), backend="numpy")
    np.testing.assert_array_equal(a.recoverable, b.recoverable)
    np.testing.assert_array_equal(a.reasons, b.reasons)
    for key, rec in a.recoveries.items():
        np.testing.assert_allclose(rec, b.recoveries[key], atol=1e-8)


def test_more_samples_never_lower_the_plan():
    """Sample p has its own generator and only ever takes over lower-numbered samples: the
    samples of a small run are the first ones of a larger run, so the optimum grows."""
    chain = _chain()
    X = _line(chain, Q_5R, 8, [0.12, 0.08, -0.06])
    targets = targets_from_path(X, full=False)
    small, v_small, _ = self_motion_samples(_track(chain, samples=2), targets)
    large, v_large, _ = self_motion_samples(_track(chain, samples=5), targets)
    np.testing.assert_array_equal(v_small, v_large[:, :2])
    np.testing.assert_array_equal(small[v_small], large[:, :2][v_small])
    path = check_path(X, dim=3)
    w = np.full(5, 0.2)
    lo = plan_spatial(_track(chain, samples=2), path, w).settings["plan_value"]
    hi = plan_spatial(_track(chain, samples=5), path, w).settings["plan_value"]
    assert hi >= lo - 1e-12


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_unlimited_joints_step_by_wrapped_differences():
    """No limits: joints wrap, a trajectory shifted by a turn is the same trajectory, and
    no infinite limit enters the arithmetic (warnings are errors here)."""
    chain = dh_chain(ARM_5R)
    arm = arm_from_chain(chain)
    X = _line(chain, Q_5R, 6, [-0.1, 0.06, -0.03])
    path = check_path(X, dim=3)
    plan = task_completion(arm, path, samples=2)
    assert plan.settings["reach_radius"] > 1.0
    turned = task_completion(arm, path, trajectory=plan.trajectory + 2 * np.pi, samples=2)
    np.testing.assert_array_equal(turned.recoverable, plan.recoverable)
    assert turned.probability == plan.probability


def test_reach_shells_hold_a_chain_with_a_prismatic_joint(tmp_path):
    pytest.importorskip("mujoco", reason="needs pip install ftdesign[mjcf] (mujoco)")
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[mjcf] (pinocchio)")
    from ftdesign.interop.arm import RobotInput, load_arm
    from tests.interop.test_mjcf import ARM

    f = tmp_path / "arm.xml"
    f.write_text(ARM)
    arm = load_arm(RobotInput(mjcf=str(f), ee="tcp"))
    chain, (lo, hi) = arm.chain, arm.physical_limits.T
    assert "prismatic" in chain.joint_types
    bound = reach_bound(chain, lo, hi)
    q = np.random.default_rng(0).uniform(np.where(np.isfinite(lo), lo, -np.pi),
                                         np.where(np.isfinite(hi), hi, np.pi), (1000, chain.n))
    p = chain.forward_kinematics(q)[:, :3, 3]
    for i in range(chain.n):
        centre, r_out, r_in = locked_reach(bound, chain, i, q[:, i])
        d = np.linalg.norm(p - centre, axis=1)
        assert np.all(d <= r_out + 1e-9) and np.all(d >= r_in - 1e-9)
