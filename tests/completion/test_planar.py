"""Task completion of planar arms: closed forms, an independent oracle, Monte Carlo and
properties (``docs/task.md``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ftdesign.completion import (
    REASONS,
    check_path,
    check_tracking,
    evaluate_trajectory,
    forward_points,
    plan_trajectory,
    recovery_trajectory,
)
from ftdesign.completion import reference as oracle
from ftdesign.completion.planar import locked_chain

UNLIMITED = [(-math.inf, math.inf)] * 3


def _trajectory_through(lengths, points, max_step=np.pi, samples=180, rng=None):
    """Some trajectory through the samples (the plan for zero weights)."""
    t = check_tracking(lengths, max_step=max_step, samples=samples)
    return plan_trajectory(t, check_path(points, dim=2), np.zeros(len(lengths))).trajectory


def _annulus(lengths, i, c):
    base, _, L, _, _ = locked_chain(lengths, i, [c])
    return base[0], abs(L[0, 0] - L[0, 1]), L[0, 0] + L[0, 1]


def test_one_waypoint_path_is_complete_by_definition():
    t = check_tracking([1, 1, 1], max_step=0.1)
    r = plan_trajectory(t, check_path([[1.0, 1.0]], dim=2), np.ones(3) / 3)
    assert r.probability == 1.0
    assert r.recoverable.shape == (1, 3)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000))
def test_unbounded_steps_and_no_limits_recover_exactly_inside_the_annulus(seed):
    """With no limits and no step bound, joint i frozen at c leaves a 2R arm whose reach is
    an annulus about its base: S_i(k) = 1 exactly when every later waypoint lies in it."""
    rng = np.random.default_rng(seed)
    lens = rng.uniform(0.3, 1.2, 3)
    K = 8
    r = rng.uniform(0.1, 0.95, K) * lens.sum()
    a = rng.uniform(-np.pi, np.pi, K)
    X = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
    q = _trajectory_through(lens, X)
    t = check_tracking(lens)
    res = evaluate_trajectory(t, check_path(X, dim=2), q, np.ones(3) / 3)
    checked = 0
    for k in range(K - 1):
        for i in range(3):
            base, inner, outer = _annulus(lens, i, q[k, i])
            d = np.linalg.norm(X[k + 1:] - base, axis=1)
            margin = np.minimum(d - inner, outer - d)
            if np.any(np.abs(margin) < 1e-6):
                continue  # on the boundary: either answer is right to rounding
            assert res.recoverable[k, i] == bool(np.all(margin > 0)), (k, i)
            if not res.recoverable[k, i]:
                assert REASONS[res.reasons[k, i]] == "out of reach"
                assert margin[res.first_failed[k, i] - k - 1] < 0
            checked += 1
    assert checked > 0


def test_a_bounded_step_can_fail_where_every_waypoint_is_reachable():
    """Joint 1 locked: the 2R arm left (links 2, 3) must swing its first joint through a
    half turn to follow a path passing close by its base, which a 10 degree step cannot."""
    lens = np.array([1.0, 1.0, 1.0])
    q0 = np.array([0.0, 2.0, 1.0])                 # arm at rest; joint 1 locks at 0
    start = forward_points(lens, q0)
    base = np.array([1.0, 0.0])                    # the locked arm's base
    s = np.linspace(0, 1, 40)[1:]
    # from the start, through points at 0.05 from the base, to the other side of it
    end = 2 * base - start
    X = np.vstack([start, (1 - s)[:, None] * start + s[:, None] * end])
    X[1:] += np.array([0.05, 0.0]) * np.sin(np.pi * s)[:, None]
    assert np.all(np.linalg.norm(X - base, axis=1) <= 2.0)   # all inside the annulus [0, 2]
    t = check_tracking(lens, max_step=np.radians(10))
    status, first = _track(t, X, 0, q0, 0)
    expected = oracle.can_finish(lens, UNLIMITED, np.radians(10), X, q0, 0, 0)
    assert (status, first) == expected
    assert REASONS[status] == "step too large"
    t180 = check_tracking(lens, max_step=np.pi)
    assert _track(t180, X, 0, q0, 0)[0] == 0


def _track(t, X, i, q0, k):
    from ftdesign.completion.planar import track_after_lock

    st_, ff = track_after_lock(t, X, i, np.asarray(q0)[None], [k])
    return int(st_[0]), int(ff[0])


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([5.0, 12.0, 30.0]), st.booleans())
def test_post_lock_search_matches_a_waypoint_by_waypoint_reference(seed, step_deg, limited):
    rng = np.random.default_rng(seed)
    lens = rng.uniform(0.4, 1.0, 3)
    lim = (np.radians([[-160, 170], [-150, 150], [-140, 120]]) if limited
           else np.tile([-np.inf, np.inf], (3, 1)))
    K = 25
    c = rng.uniform(-0.5, 0.5, 2) * lens.sum() * 0.5
    rad = rng.uniform(0.15, 0.45) * lens.sum()
    th = rng.uniform(-np.pi, np.pi) + np.linspace(0, rng.uniform(0.5, 3.0), K)
    X = c + rad * np.stack([np.cos(th), np.sin(th)], axis=1)
    t = check_tracking(lens, physical_limits=lim, max_step=np.radians(step_deg), samples=72)
    try:
        q = plan_trajectory(t, check_path(X, dim=2), np.zeros(3)).trajectory
    except ValueError:
        return  # no pre-failure trajectory on these samples
    res = evaluate_trajectory(t, check_path(X, dim=2), q, np.ones(3) / 3)
    for k in range(K - 1):
        for i in range(3):
            st_, ff = oracle.can_finish(lens, [tuple(r) for r in lim], np.radians(step_deg), X,
                                        q[k], i, k)
            assert (int(res.reasons[k, i]), int(res.first_failed[k, i])) == (st_, ff), (k, i)


def _random_case(seed, K=50, step_deg=8.0, samples=120):
    rng = np.random.default_rng(seed)
    lens = np.array([1.0, 0.8, 0.5])
    s = np.linspace(0, 1, K)
    X = np.stack([2.0 - 2.5 * s, 0.3 + 1.2 * np.sin(np.pi * s)], axis=1)
    X += rng.normal(0, 0.01, X.shape)
    lim = np.radians([[-170, 170], [-150, 150], [-150, 150]])
    t = check_tracking(lens, physical_limits=lim, max_step=np.radians(step_deg), samples=samples)
    return t, check_path(X, dim=2), np.array([0.2, 0.3, 0.5])


def test_monte_carlo_of_locks_matches_the_probability():
    t, path, w = _random_case(3)
    res = plan_trajectory(t, path, w)
    assert 0.05 < res.probability < 0.95
    rng = np.random.default_rng(7)
    draws = 400
    joints = rng.choice(3, size=draws, p=w)
    segments = rng.choice(path.size - 1, size=draws, p=path.segment_weights)
    hits = 0
    for i, k in zip(joints, segments, strict=True):
        rec = recovery_trajectory(t, path.waypoints, int(i), res.trajectory[k], int(k))
        assert (rec is not None) == bool(res.recoverable[k, i])
        if rec is None:
            continue
        hits += 1
        # the recovery finishes the path: FK, the frozen joint, the step bound, limits
        np.testing.assert_allclose(forward_points(t.lengths, rec[1:]), path.waypoints[k + 1:],
                                   atol=1e-9)
        np.testing.assert_allclose(rec[:, i], res.trajectory[k, i], atol=1e-12)
        assert np.abs(np.diff(rec, axis=0)).max() <= t.max_step + 1e-9
        assert np.all((rec >= t.lower - 1e-9) & (rec <= t.upper + 1e-9))
    p_hat = hits / draws
    sd = math.sqrt(res.probability * (1 - res.probability) / draws)
    assert abs(p_hat - res.probability) <= 4 * sd


def test_the_plan_beats_every_trajectory_through_the_same_samples():
    t, path, w = _random_case(5)
    plan = plan_trajectory(t, path, w)
    assert plan.settings["plan_value"] == pytest.approx(plan.probability, abs=1e-12)
    rng = np.random.default_rng(1)
    for _ in range(4):  # other trajectories through the samples: plans for other weights
        other = plan_trajectory(t, path, rng.dirichlet(np.ones(3)))
        p = evaluate_trajectory(t, path, other.trajectory, w).probability
        assert p <= plan.probability + 1e-12
    oracle_p = oracle.probability(t.lengths, list(zip(t.lower, t.upper, strict=True)),
                                  t.max_step, path.waypoints, plan.trajectory, w,
                                  path.segment_weights)
    assert oracle_p == pytest.approx(plan.probability, abs=1e-12)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.floats(-np.pi, np.pi))
def test_rotating_the_base_with_the_path_leaves_p_unchanged(seed, alpha):
    """Turning the path by alpha about the base, and joint 1 (unlimited) with it."""
    rng = np.random.default_rng(seed)
    lens = rng.uniform(0.5, 1.0, 3)
    K = 12
    th = rng.uniform(-1, 1) + np.linspace(0, 1.5, K)
    X = 0.6 * lens.sum() * np.stack([np.cos(th), np.sin(th)], axis=1)
    lim = np.radians([[-360, 360], [-150, 150], [-150, 150]])
    lim[0] = [-np.inf, np.inf]
    t = check_tracking(lens, physical_limits=lim, max_step=np.radians(15), samples=72)
    w = rng.dirichlet(np.ones(3))
    q = plan_trajectory(t, check_path(X, dim=2), np.zeros(3)).trajectory
    R = np.array([[np.cos(alpha), -np.sin(alpha)], [np.sin(alpha), np.cos(alpha)]])
    q_rot = q + np.array([alpha, 0.0, 0.0])
    a = evaluate_trajectory(t, check_path(X, dim=2), q, w)
    b = evaluate_trajectory(t, check_path(X @ R.T, dim=2), q_rot, w)
    np.testing.assert_array_equal(a.recoverable, b.recoverable)
    assert a.probability == pytest.approx(b.probability, abs=1e-12)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000))
def test_a_smaller_step_bound_never_raises_p(seed):
    t, path, w = _random_case(seed, K=25, step_deg=20.0, samples=72)
    q = plan_trajectory(t, path, w).trajectory
    own = np.degrees(np.abs(np.diff(q, axis=0)).max())
    values = []
    for bound in sorted({own, own + 2.0, 20.0, 45.0, 180.0}):
        tb = check_tracking(t.lengths, physical_limits=np.stack([t.lower, t.upper], 1),
                            max_step=np.radians(bound), samples=90)
        p = evaluate_trajectory(tb, path, q, w).probability
        assert 0.0 <= p <= 1.0
        values.append(p)
    assert all(b >= a - 1e-12 for a, b in zip(values, values[1:], strict=False))


def test_4r_locked_self_motion_converges_with_its_samples():
    """A 4R arm locked is a 3R arm with a one-parameter self-motion, sampled by its last
    link's absolute angle: S settles as the samples grow (docs/task.md has the table)."""
    from ftdesign.completion.planar import _chain_ik

    lens = np.array([0.8, 0.7, 0.6, 0.4])
    K = 12
    th = np.linspace(0.2, 1.4, K)
    X = 1.6 * np.stack([np.cos(th), np.sin(th)], axis=1)
    q = []
    for x, a in zip(X, th, strict=True):  # links 3 and 4 point away from the base
        ang, ok = _chain_ik(np.zeros((1, 2)), np.zeros(1), lens[None], x, np.array([[a, a]]))
        assert ok[0, 0, 0]
        q.append(ang[0, 0, 0])
    q = np.array(q)
    np.testing.assert_allclose(forward_points(lens, q), X, atol=1e-12)
    w = np.ones(4) / 4
    values = []
    for m in (8, 32, 128):
        t = check_tracking(lens, max_step=np.radians(15), locked_samples=m)
        values.append(evaluate_trajectory(t, check_path(X, dim=2), q, w).probability)
    assert 0.0 < values[-1] <= 1.0
    assert abs(values[-1] - values[-2]) <= 0.1


def test_checkers_name_the_argument():
    with pytest.raises(ValueError, match="lengths must be 3 or 4"):
        check_tracking([1, 1])
    with pytest.raises(ValueError, match="max_step must be a positive"):
        check_tracking([1, 1, 1], max_step=0.0)
    with pytest.raises(ValueError, match="path must hold one waypoint per row with 2"):
        check_path(np.zeros((3, 4)), dim=2)
    with pytest.raises(ValueError, match="path must be finite"):
        check_path([[0, np.nan]], dim=2)
    t = check_tracking([1, 1, 1], max_step=np.radians(5))
    p = check_path([[3.0, 0.0], [0.0, 3.0]], dim=2)
    with pytest.raises(ValueError, match="trajectory steps joint 1 by 90 deg"):
        evaluate_trajectory(t, p, [[0, 0, 0], [np.pi / 2, 0, 0]], np.ones(3) / 3)
    with pytest.raises(ValueError, match="row 2 misses its waypoint"):
        evaluate_trajectory(t, p, [[0, 0, 0], [0, 0, 0]], np.ones(3) / 3)


def test_a_path_inside_the_ftw_is_always_finished_without_a_step_bound():
    """C unlimited, A finite, every waypoint in FTW(A) (decided point by point), the
    trajectory inside A and no step bound: every lock leaves every later waypoint reachable
    (x in T_i(A) for the lock angle, which lies in A_i), so P = 1."""
    from ftdesign.arm import arm_from_links
    from ftdesign.completion import task_completion
    from ftdesign.ftw import evaluate_tasks

    A = np.radians([[-60, 60], [-90, 90], [-90, 90]])
    arm = arm_from_links([1.0, 1.0, 1.0], artificial_limits=A, probabilities=[0.2, 0.3, 0.5])
    th = np.linspace(-0.25, 0.25, 15)
    X = np.stack([2.0 * np.cos(th), 2.0 * np.sin(th)], axis=1)
    assert evaluate_tasks(arm, X).guaranteed.all()
    res = task_completion(arm, check_path(X, dim=2), max_step=np.pi, samples=120)
    assert np.all((res.trajectory >= A[:, 0] - 1e-9) & (res.trajectory <= A[:, 1] + 1e-9))
    assert res.probability == pytest.approx(1.0, abs=1e-12)
    assert res.recoverable.all()


def _plan_value_by_brute_force(t, path, w):
    """Every sample scored with a full post-lock search, then one dynamic programme."""
    from ftdesign.completion.plan import _best_paths, _neighbours
    from ftdesign.completion.planar import prefailure_samples, track_after_lock

    X = path.waypoints
    pairs = [prefailure_samples(t, x) for x in X]
    samples = np.stack([p[0] for p in pairs])
    valid = np.stack([p[1] for p in pairs])
    reward = np.zeros(valid.shape)
    kk, ss = np.nonzero(valid[:-1])
    for i in range(t.n):
        st_, _ = track_after_lock(t, X, i, samples[kk, ss], kk, backend="numpy")
        reward[kk, ss] += w[i] * path.segment_weights[kk] * (st_ == 0)
    V, _ = _best_paths(t, samples, valid, reward, _neighbours(t), backend="numpy")
    return V[-1].max()


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([4.0, 8.0, 20.0, 180.0]))
def test_the_plan_is_the_optimum_of_scoring_every_sample_fully(seed, step_deg):
    """The plan (on the compiled route: the unit-vector kernel, each lock walked forwards or
    backwards) has the value of the numpy route's post-lock search run on every sample,
    then one dynamic programme."""
    rng = np.random.default_rng(seed)
    t, path, w = _random_case(seed, K=40, step_deg=step_deg, samples=60)
    w = rng.dirichlet(np.ones(3))
    try:
        expected = _plan_value_by_brute_force(t, path, w)
    except ValueError:
        return
    if not np.isfinite(expected):
        return
    from ftdesign._compiled import numba_available

    for backend in ("numpy", "numba") if numba_available() else ("numpy",):
        plan = plan_trajectory(t, path, w, backend=backend)
        assert plan.probability == pytest.approx(expected, abs=1e-12)
        assert plan.settings["plan_value"] == pytest.approx(expected, abs=1e-12)
