"""Single velocity polytopes: vertices and facets against pycapacity and qhull.

pycapacity's ``velocity_polytope`` (hyperplane shifting and a half-space intersection by
qhull) is an independent implementation: on the Panda's position Jacobians at random
configurations, with the URDF's velocity limits, every post-failure polytope's vertices and
unit facets match it as sets within 1e-9, and ``min_k d_k`` is the guaranteed speed.
"""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.velocity import (
    VelocityPolytope,
    guaranteed_speed,
    post_failure_polytopes,
    velocity_polytope,
)
from tests._extras import needs_example_robots

from .test_speed import corners, qhull_speed

ATOL = 1e-9


def same_sets(X: np.ndarray, Y: np.ndarray, atol: float) -> bool:
    """Every row of X is within ``atol`` of a row of Y and vice versa (max norm)."""
    d = np.max(np.abs(X[:, None, :] - Y[None, :, :]), axis=-1)
    return bool(np.all(d.min(axis=1) <= atol) and np.all(d.min(axis=0) <= atol))


def unit_facets(H: np.ndarray, d: np.ndarray) -> np.ndarray:
    norms = np.linalg.norm(H, axis=1)
    return np.c_[H / norms[:, None], d / norms]


def test_a_box_polytope():
    P = velocity_polytope([[2.0, 0.0, 0.0], [0.0, 1.0, 1.0]], [1.0, 0.5, 0.5], [-1.0, 0.0, -0.5])
    assert isinstance(P, VelocityPolytope) and P.dimension == 2
    assert same_sets(P.vertices, np.array([[-2, -0.5], [-2, 1], [2, -0.5], [2, 1.0]]), 1e-12)
    assert P.guaranteed_speed == pytest.approx(0.5)
    np.testing.assert_allclose(P.centre, [0.0, 0.25])
    assert P.contains([0.0, 0.0]) and not P.contains([0.0, 1.1])
    assert "facets=4" in repr(P) and "<table>" in P._repr_html_() and P.to_dict()["joints"] == [1, 2, 3]


def test_planar_2r_after_a_failure_is_a_segment():
    J = np.array([[-0.9, -0.4], [1.1, 0.3]])
    P = post_failure_polytopes(J, [2.0, 3.0])[0]  # joint 1 locks: joint 2 moves alone
    assert P.dimension == 1 and P.guaranteed_speed == 0.0
    assert same_sets(P.vertices, np.array([[-1.2, 0.9], [1.2, -0.9]]), 1e-12)
    assert P.contains([0.6, -0.45]) and not P.contains([0.6, 0.45])
    assert np.min(P.offsets) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize(("m", "n"), [(2, 5), (3, 6), (4, 6)])
def test_vertices_and_facets_agree_with_qhull(m, n):
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(m * n)
    J = rng.normal(size=(m, n))
    hi = rng.uniform(0.5, 2.0, n)
    lo = -rng.uniform(0.0, 2.0, n)
    P = velocity_polytope(J, hi, lo)
    hull = ConvexHull(corners(J, lo, hi))
    assert same_sets(P.vertices, hull.points[hull.vertices], ATOL)
    ref = unit_facets(hull.equations[:, :-1], -hull.equations[:, -1])
    ours = np.c_[P.normals, P.offsets]
    assert same_sets(ours, np.unique(ref.round(12), axis=0), ATOL)
    assert P.guaranteed_speed == pytest.approx(qhull_speed(J, lo, hi), abs=ATOL)


def test_flat_polytope_in_space():
    J = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 0.0]])
    P = velocity_polytope(J, 1.0)
    assert P.dimension == 2 and P.guaranteed_speed == 0.0
    assert len(P.vertices) == 6  # a hexagon in the xy plane
    assert P.contains([0.5, 0.5, 0.0]) and not P.contains([0.5, 0.5, 1e-3])


def test_too_many_joints_are_refused():
    with pytest.raises(ValueError, match="at most 16"):
        velocity_polytope(np.ones((3, 17)), 1.0)


@pytest.fixture(scope="module")
def panda(panda_urdf):
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf] (pinocchio)")
    from ftdesign.interop.urdf import load_urdf

    return load_urdf(panda_urdf, "panda_hand_tcp")


@needs_example_robots
def test_panda_velocity_limits_from_the_urdf(panda):
    np.testing.assert_array_equal(panda.velocity_limits, [2.175] * 4 + [2.61] * 3)


@needs_example_robots
@pytest.mark.parametrize("symmetric", [True, False])
def test_panda_polytopes_match_pycapacity(panda, symmetric):
    robot = pytest.importorskip("pycapacity.robot",
                                reason="needs pip install ftdesign[pycapacity] (pycapacity)")
    from ftdesign.interop.pycapacity import post_failure_pycapacity

    rng = np.random.default_rng(24)
    q = rng.uniform(panda.lower, panda.upper, size=(3, 7))
    J = panda.jacobian(q)[:, :3]  # position task
    hi = np.asarray(panda.velocity_limits)
    lo = -hi if symmetric else -rng.uniform(0.2, 1.0, 7) * hi
    for Jq in J:
        ours = post_failure_polytopes(Jq, hi, lo)
        exported = post_failure_pycapacity(Jq, hi, lo)
        r = guaranteed_speed(Jq, hi, lo)
        for i, P in enumerate(ours):
            keep = np.delete(np.arange(7), i)
            ref = robot.velocity_polytope(Jq[:, keep], hi[keep], lo[keep])
            assert same_sets(P.vertices, np.asarray(ref.vertices).T, ATOL)
            theirs = unit_facets(np.asarray(ref.H), np.asarray(ref.d).ravel())
            assert same_sets(np.c_[P.normals, P.offsets], theirs, ATOL)
            assert r[i] == pytest.approx(float(np.min(theirs[:, -1])), abs=ATOL)
            assert P.guaranteed_speed == r[i]
            np.testing.assert_array_equal(exported[i].vertices, P.vertices.T)
            np.testing.assert_array_equal(exported[i].H, P.normals)


def test_sections_hold_the_inscribed_disc():
    from ftdesign.velocity import polytope_slice

    rng = np.random.default_rng(12)
    for _ in range(5):
        J = rng.normal(size=(3, 6))
        for P in post_failure_polytopes(J, rng.uniform(0.5, 2.0, 6), -rng.uniform(0.1, 2, 6)):
            B = np.linalg.qr(rng.normal(size=(3, 2)))[0].T  # a random plane through 0
            poly = polytope_slice(P, B)
            edges = np.roll(poly, -1, axis=0) - poly
            normal = np.c_[edges[:, 1], -edges[:, 0]] / np.linalg.norm(edges, axis=1)[:, None]
            distance = np.abs(np.sum(normal * poly, axis=1))
            assert np.all(distance >= P.guaranteed_speed - 1e-9)
            assert np.all(P.contains(poly @ B))  # its vertices lie in the polytope
