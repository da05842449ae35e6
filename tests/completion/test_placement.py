"""The placement search of a spatial path (issue 22, item 3): rigid motions keep the path's
shape, the search is deterministic given its seed, respects its budget and never reports
less than the plan where the path was given; the convergence figure of both bounds."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from ftdesign.arm import arm_from_chain
from ftdesign.completion import check_path, task_completion
from ftdesign.completion.placement import place_spatial_path, placed_path
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.plotting.completion import plot_completion_convergence
from ftdesign.report import lint_figure

STEP = np.radians(10.0)

#: The spatial 5R arm of test_spatial.py (standard DH: a, alpha, d).
ARM_5R = DHRobot((DHLink(0.0, np.pi / 2, 0.4), DHLink(0.5, 0.0, 0.0),
                  DHLink(0.4, np.pi / 2, 0.05), DHLink(0.0, -np.pi / 2, 0.3),
                  DHLink(0.15, 0.0, 0.0)))

Q_5R = np.array([0.3, 0.5, -0.9, 0.6, 0.4])

coords = st.floats(-2.0, 2.0, allow_nan=False)
angles = st.floats(-np.pi, np.pi, allow_nan=False)


def _arm():
    chain = dh_chain(ARM_5R, [-3.0] * 5, [3.0] * 5)
    return chain, arm_from_chain(chain, probabilities=[0.1, 0.3, 0.2, 0.2, 0.2])


def _short_path(chain, K=4):
    x0 = chain.forward_kinematics(Q_5R)[:3, 3]
    return check_path(x0 + np.linspace(0.0, 1.0, K)[:, None] * [0.06, 0.04, -0.02], dim=3)


def _pairwise(P):
    return np.linalg.norm(P[:, None, :] - P[None, :, :], axis=-1)


@given(st.lists(st.tuples(coords, coords, coords), min_size=2, max_size=6),
       st.tuples(coords, coords, coords), angles)
def test_a_placed_spatial_path_keeps_its_shape(points, centre, yaw):
    """Distances between waypoints and their heights above each other are kept, the
    centroid goes to the centre, and the horizontal offsets turn by the yaw."""
    X = np.array(points)
    moved = placed_path(check_path(X, dim=3), np.array(centre), yaw).waypoints
    np.testing.assert_allclose(_pairwise(moved), _pairwise(X), atol=1e-9)
    np.testing.assert_allclose(moved.mean(axis=0), centre, atol=1e-9)
    np.testing.assert_allclose(np.diff(moved[:, 2]), np.diff(X[:, 2]), atol=1e-9)
    d, e = X[1, :2] - X[0, :2], moved[1, :2] - moved[0, :2]
    turned = np.array([np.cos(yaw) * d[0] - np.sin(yaw) * d[1],
                       np.sin(yaw) * d[0] + np.cos(yaw) * d[1]])
    np.testing.assert_allclose(e, turned, atol=1e-9)


@given(st.lists(st.tuples(coords, coords, coords, angles, angles, angles), min_size=2,
                max_size=5), st.tuples(coords, coords, coords), angles)
def test_a_placed_pose_path_turns_every_orientation_by_the_yaw(poses, centre, yaw):
    X = np.array(poses)
    moved = placed_path(check_path(X, dim=6), np.array(centre), yaw).waypoints
    R = Rotation.from_rotvec(X[:, 3:6]).as_matrix()
    M = Rotation.from_rotvec(moved[:, 3:6]).as_matrix()
    Rz = Rotation.from_rotvec([0.0, 0.0, yaw]).as_matrix()
    np.testing.assert_allclose(M, Rz @ R, atol=1e-9)
    # the relative orientations of the waypoints (the path's own shape) are kept
    np.testing.assert_allclose(np.swapaxes(M[:-1], 1, 2) @ M[1:],
                               np.swapaxes(R[:-1], 1, 2) @ R[1:], atol=1e-9)
    np.testing.assert_allclose(_pairwise(moved[:, :3]), _pairwise(X[:, :3]), atol=1e-9)


def test_the_planar_placement_is_unchanged_by_the_spatial_one():
    p = placed_path(check_path([[0.0, 0.0], [2.0, 0.0]], dim=2), np.array([1.0, 1.0]),
                    np.pi / 2)
    np.testing.assert_allclose(p.waypoints, [[1.0, 0.0], [1.0, 2.0]], atol=1e-12)


def test_the_search_keeps_its_budget_is_seeded_and_never_loses():
    """A stand-in objective (no planning): the best placements lie near a point none of
    the starts hits, so the pattern search has to walk there."""
    _, arm = _arm()
    path = _short_path(*_arm()[:1])
    goal = np.array([0.3, -0.2, 0.5])
    calls = []

    def solve(p, samples):
        calls.append(samples)
        return float(max(0.0, 1.0 - np.linalg.norm(p.waypoints.mean(axis=0) - goal)))

    runs = [place_spatial_path(arm, path, solve=solve, samples=8, starts=3, budget=20, seed=s)
            for s in (5, 5, 6)]
    a, b, c = runs
    np.testing.assert_array_equal(a.centre, b.centre)
    assert a.rotation == b.rotation and a.starts == b.starts
    assert a.starts != c.starts  # another seed, other random starts
    for r in runs:
        assert r.evaluations <= 20 and r.budget == 20 and r.coarse_samples == 2
        assert r.probability >= r.baseline
        assert sum(s.get("searched", False) for s in r.starts) == 1
        assert r.starts[0]["start"][:3] == pytest.approx(path.waypoints.mean(axis=0).tolist())
    # the coarse plans use a quarter of the samples, the final two the full resolution
    assert calls.count(8) == 6 and len(calls) == 6 + sum(r.evaluations for r in runs)
    # better than every start: the pattern search moved toward the goal
    assert a.probability > max(s["coarse_probability"] for s in a.starts if "searched" not in s)


def test_the_given_placement_is_kept_when_nothing_is_better():
    _, arm = _arm()
    path = _short_path(_arm()[0])
    here = path.waypoints.mean(axis=0)

    def solve(p, samples):  # only the given placement tracks the path
        return 0.7 if np.allclose(p.waypoints.mean(axis=0), here) else 0.0

    found = place_spatial_path(arm, path, solve=solve, samples=8, starts=2, budget=9)
    assert found.probability == found.baseline == 0.7 and found.gain == 0.0
    np.testing.assert_array_equal(found.centre, here)
    assert found.rotation == 0.0


def test_placing_a_spatial_path_plans_and_never_loses_against_the_given_placement():
    chain, arm = _arm()
    path = _short_path(chain)
    kw = {"max_step": STEP, "samples": 4, "seed": 1}
    res = task_completion(arm, path, place=True, starts=1, place_budget=3, **kw)
    pl = res.placement
    given = task_completion(arm, path, **kw)
    assert pl.baseline == given.probability
    assert res.probability == pl.probability >= given.probability
    assert res.mode == "plan" and pl.evaluations <= 3
    np.testing.assert_allclose(res.path.waypoints,
                               placed_path(path, pl.centre, pl.rotation).waypoints)
    np.testing.assert_allclose(_pairwise(res.path.waypoints), _pairwise(path.waypoints),
                               atol=1e-12)
    reached = chain.forward_kinematics(res.trajectory)[:, :3, 3]
    assert np.abs(reached - res.path.waypoints).max() <= 1e-6
    assert 0.0 <= res.probability <= res.probability_upper <= 1.0
    doc = pl.to_dict()
    assert len(doc["centre"]) == 3 and doc["budget"] == 3 and doc["coarse_samples"] == 2


def test_placement_inputs_are_checked():
    chain, arm = _arm()
    path = _short_path(chain)
    with pytest.raises(ValueError, match="budget must be an integer >= 1, got 0"):
        task_completion(arm, path, place=True, place_budget=0, samples=4)
    with pytest.raises(ValueError, match="give no trajectory with place"):
        task_completion(arm, path, place=True, trajectory=np.zeros((4, 5)))
    with pytest.raises(ValueError, match="tracks 3 coordinates per waypoint, got 2"):
        task_completion(arm, check_path([[0.5, 0.1], [0.5, 0.2]], dim=2), place=True)


def test_the_convergence_figure_of_both_bounds_passes_the_lint():
    ax = plot_completion_convergence([8, 16, 32, 64], [0.62, 0.7, 0.7, 0.81],
                                     upper=[0.9, 0.9, 0.95, 0.95])
    assert lint_figure(ax.figure) == []
    assert [ln.get_label() for ln in ax.lines] == ["P_lower (verified recoveries)",
                                                  "P_upper (locks proven lost only)"]
    assert ax.get_ylim()[1] <= 1.0 + 0.1 and max(ax.get_yticks()) <= 1.0


def test_placing_a_pose_path_turns_the_poses_the_arm_tracks():
    """The full task on a 7R arm (that of test_spatial.py): the plan at the placement meets
    the placed poses, whose orientations turned by the yaw."""
    robot = DHRobot((DHLink(0.0, np.pi / 2, 0.3), DHLink(0.0, -np.pi / 2, 0.0),
                     DHLink(0.05, np.pi / 2, 0.4), DHLink(-0.05, -np.pi / 2, 0.0),
                     DHLink(0.0, np.pi / 2, 0.35), DHLink(0.0, -np.pi / 2, 0.0),
                     DHLink(0.0, 0.0, 0.1)))
    chain = dh_chain(robot, [-np.pi] * 7, [np.pi] * 7)
    T0 = chain.forward_kinematics(np.array([0.2, 0.6, -0.3, -1.2, 0.4, 0.8, 0.1]))
    rv = Rotation.from_matrix(T0[:3, :3]).as_rotvec()
    s = np.linspace(0, 1, 4)[:, None]
    X = np.hstack([T0[:3, 3] + s * [0.03, 0.02, 0.0], np.tile(rv, (4, 1))])
    path = check_path(X, dim=6)
    res = task_completion(arm_from_chain(chain, task="full"), path, samples=2, place=True,
                          starts=2, place_budget=3, seed=2)
    pl = res.placement
    assert res.probability == pl.probability >= pl.baseline
    T = chain.forward_kinematics(res.trajectory)
    W = res.path.waypoints
    assert np.abs(T[:, :3, 3] - W[:, :3]).max() <= 1e-6
    Rz = Rotation.from_rotvec([0.0, 0.0, pl.rotation]).as_matrix()
    R = np.broadcast_to(Rz @ Rotation.from_rotvec(rv).as_matrix(), (4, 3, 3))
    np.testing.assert_allclose(T[:, :3, :3], R, atol=2e-6)
    assert pl.rotation != 0.0  # this seed moves the path: the turn is tested
