"""Self-collision with capsule links: pinocchio + coal against a closed-form segment distance.

The reference :func:`segment_distance` is written here, independently of the library: the
distance between two 3-D segments from the minimum of ``|P(s) - Q(t)|^2`` over the unit
square, taken in closed form (the interior stationary point when the segments are not
parallel, else the four edges, each a clamped one-dimensional minimum).
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from ftdesign import isotropic_jacobian
from ftdesign.family.collision import collision_map
from ftdesign.family.geometry import scale_design
from ftdesign.interop.collision import (
    SelfCollisionModel,
    capsule_segments,
    relevant_joints,
    skeleton_length,
    world_segments,
)
from ftdesign.kinematics import DHLink, DHRobot, joint_transforms
from ftdesign.realize import realize_positioning

pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")


def _point_segment(p, a, b):
    d = b - a
    dd = d @ d
    t = 0.0 if dd == 0 else min(max((p - a) @ d / dd, 0.0), 1.0)
    return float(np.linalg.norm(p - (a + t * d)))


def segment_distance(p0, p1, q0, q1) -> float:
    """Closed-form distance between segments [p0, p1] and [q0, q1]."""
    p0, p1, q0, q1 = (np.asarray(x, dtype=float) for x in (p0, p1, q0, q1))
    u, v, w = p1 - p0, q1 - q0, p0 - q0
    a, b, c, d, e = u @ u, u @ v, v @ v, u @ w, v @ w
    det = a * c - b * b
    if det > 1e-14 * max(a * c, 1e-300):
        s = (b * e - c * d) / det
        t = (a * e - b * d) / det
        if 0.0 <= s <= 1.0 and 0.0 <= t <= 1.0:
            return float(np.linalg.norm(w + s * u - t * v))
    # the minimum lies on an edge of the unit square: an end point against a segment
    return min(_point_segment(p0, q0, q1), _point_segment(p1, q0, q1),
               _point_segment(q0, p0, p1), _point_segment(q1, p0, p1))


def test_reference_against_dense_sampling():
    rng = np.random.default_rng(0)
    s = np.linspace(0, 1, 401)
    for _ in range(40):
        p0, p1, q0, q1 = rng.normal(size=(4, 3))
        P = p0 + s[:, None] * (p1 - p0)
        Q = q0 + s[:, None] * (q1 - q0)
        brute = np.min(np.linalg.norm(P[:, None] - Q[None], axis=-1))
        ref = segment_distance(p0, p1, q0, q1)
        assert ref <= brute + 1e-12
        assert brute - ref <= 0.02 * (np.linalg.norm(p1 - p0) + np.linalg.norm(q1 - q0))
    # parallel and crossing cases by hand
    o, x = np.zeros(3), np.array([1.0, 0, 0])
    assert segment_distance(o, x, o + [0, 2, 0], x + [0, 2, 0]) == pytest.approx(2.0)
    assert segment_distance(o, x, [0.5, -1, 0], [0.5, 1, 0]) == pytest.approx(0.0)
    assert segment_distance(o, x, [3, 1, 0], [4, 1, 0]) == pytest.approx(np.sqrt(5))


def _reference_distances(model, q):
    seg = world_segments(model.robot, q)
    return np.array([[segment_distance(*seg[k, a], *seg[k, b]) - 2 * model.radius
                      for a, b in model.pairs] for k in range(len(q))])


def _planar(lengths):
    return DHRobot(tuple(DHLink(float(v), 0.0, 0.0) for v in lengths))


def _positioning():
    return scale_design(realize_positioning(isotropic_jacobian(3, [1, 1, 1, 1])), 1.0).robot


@pytest.mark.parametrize("robot, radius", [(_planar([0.3, 0.3, 0.4]), 0.02),
                                           (_planar([0.25, 0.25, 0.25, 0.25]), 0.04),
                                           (_positioning(), 0.03)],
                         ids=["planar 3R", "planar 4R", "positioning 4R"])
def test_coal_distances_match_the_closed_form(robot, radius):
    model = SelfCollisionModel(robot, radius)
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (150, robot.n))
    got = model.distances(q)
    want = _reference_distances(model, q)
    np.testing.assert_allclose(got, want, atol=1e-9)
    hit = model.collisions(q)
    np.testing.assert_array_equal(hit, (want < 0).any(axis=1))
    assert 0 < hit.mean() < 1


def test_segments_follow_the_dh_frames():
    robot = _positioning()
    segs = capsule_segments(robot)
    q = np.random.default_rng(5).uniform(-3, 3, (4, robot.n))
    W = world_segments(robot, q, segs)
    T = joint_transforms(robot, q)
    origins = T[:, :, :3, 3]
    # consecutive segments join, the chain runs from the base to the tool origin
    np.testing.assert_allclose(W[:, 1:, 0], W[:, :-1, 1], atol=1e-12)
    np.testing.assert_allclose(W[:, 0, 0], origins[:, 0], atol=1e-12)
    tool = (T[:, -1] @ robot.tool)[:, :3, 3]
    np.testing.assert_allclose(W[:, -1, 1], tool, atol=1e-12)
    # every frame origin o_k lies on the polyline, at the end of link k's normal
    for k in range(1, robot.n + 1):
        ends = [s for i, s in enumerate(segs) if s.link == k]
        idx = segs.index(ends[0])
        np.testing.assert_allclose(W[:, idx, 1], origins[:, k], atol=1e-12)
    assert skeleton_length(robot) == pytest.approx(1.0)


def test_relevant_joints_and_adjacent_links_exempt():
    arm = _planar([1.0, 1.0, 1.0])
    model = SelfCollisionModel(arm, 0.1)
    assert model.pairs.tolist() == [[0, 2]]
    assert relevant_joints(arm).tolist() == [False, True, True]
    # only links 1 and 3 are checked: link 3 turned back across link 1 collides
    assert model.collisions([0.0, 0.0, 0.0]) == np.False_
    assert model.collisions([0.0, np.radians(150), np.radians(150)]) == np.True_
    # a zero-length link has no body: a 2R arm cannot collide with itself
    assert len(SelfCollisionModel(_planar([1.0, 1.0, 0.0]), 0.1).pairs) == 0
    assert relevant_joints(_positioning())[0] == np.False_


def test_collision_free_fraction_against_the_reference():
    arm = _planar([1 / 3, 1 / 3, 1 / 3])
    cm = collision_map(arm, 0.03, resolution=128)
    model = SelfCollisionModel(arm, 0.03)
    q = np.random.default_rng(7).uniform(-np.pi, np.pi, (1500, 3))
    ref = float(np.mean(~(_reference_distances(model, q) < 0).any(axis=1)))
    assert abs(cm.fraction - ref) <= 3 * np.sqrt(ref * (1 - ref) / len(q)) + cm.error_bound
    # the table lookup answers like coal away from the boundary
    agree = np.mean(cm.free(q) == ~model.collisions(q))
    assert agree >= 1 - 2 * cm.error_bound
    # thicker links collide more; radius 0 only where segments cross
    assert collision_map(arm, 0.06, resolution=64).fraction < cm.fraction
    assert collision_map(arm, 0.0, resolution=64).fraction > cm.fraction
    # joint limits restrict the box: fully folded configurations excluded
    lim = np.radians([[-180, 180], [-90, 90], [-90, 90]])
    assert collision_map(arm, 0.03, lim, resolution=64).fraction == pytest.approx(1.0)


def test_sampled_collision_fraction_beyond_three_relevant_joints():
    arm = _planar([0.2] * 5)
    cm = collision_map(arm, 0.02, samples=2048, seed=1)
    assert cm.table is None and cm.samples == 2048 and cm.joints == (1, 2, 3, 4)
    q = np.random.default_rng(2).uniform(-np.pi, np.pi, (64, 5))
    np.testing.assert_array_equal(cm.free(q), ~SelfCollisionModel(arm, 0.02).collisions(q))


def test_model_pickles_without_pinocchio_objects():
    model = SelfCollisionModel(_planar([0.3, 0.3, 0.4]), 0.02)
    before = model.collisions([[0.0, 2.9, 2.9]])
    clone = pickle.loads(pickle.dumps(model))
    np.testing.assert_array_equal(clone.collisions([[0.0, 2.9, 2.9]]), before)


def test_errors():
    with pytest.raises(ValueError, match="radius"):
        SelfCollisionModel(_planar([1, 1, 1]), -0.1)
    with pytest.raises(TypeError, match="DHRobot"):
        SelfCollisionModel("arm", 0.1)
    with pytest.raises(ValueError, match="3 joint values"):
        SelfCollisionModel(_planar([1, 1, 1]), 0.1).collisions([[0.0, 1.0]])
    with pytest.raises(ValueError, match="pair per joint"):
        collision_map(_planar([1, 1, 1]), 0.1, [[0, 1]])


def test_links_around_a_bodiless_link_are_adjacent():
    """Axes 2 and 3 intersect (a = d = 0 for link 2): links 1 and 3 meet at one point and
    are exempt; links 1 and 4 are still checked."""
    arm = DHRobot((DHLink(0.4, np.pi / 2, 0.0), DHLink(0.0, -np.pi / 2, 0.0),
                   DHLink(0.4, 0.0, 0.0), DHLink(0.3, 0.0, 0.0)))
    model = SelfCollisionModel(arm, 0.08)
    links = [(model.segments[a].link, model.segments[b].link) for a, b in model.pairs]
    assert 2 not in {s.link for s in model.segments}
    assert (1, 3) not in links and (1, 4) in links
    q = np.random.default_rng(4).uniform(-np.pi, np.pi, (1000, 4))
    hit = model.collisions(q)
    assert 0 < hit.mean() < 1
    np.testing.assert_array_equal(hit, (_reference_distances(model, q) < 0).any(axis=1))
