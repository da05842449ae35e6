"""The velocity jump at the moment of a failure (after Abdi, Nahavandi et al. 2012).

The minimum jump is the distance from ``J qdot`` to the post-failure polytope ``P_S``. The
oracle is the dual formula ``dist(x, P) = max_{||u|| = 1} (u . x - h_P(u))``, evaluated on
a fine circle of directions in the plane together with the edge normals (the
perpendiculars of the columns, where ``h_P`` has its kinks), independent of the bounded
least squares.
"""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.velocity import post_failure_polytopes, velocity_jump


def test_closed_form():
    J = np.array([[1.0, 0.0, 2.0], [0.0, 1.0, 2.0]])
    jump = velocity_jump(J, [0.0, 0.0, 0.5], 1.0)
    np.testing.assert_allclose(jump.immediate_jump, [0.0, 0.0, np.sqrt(2.0)], atol=1e-15)
    np.testing.assert_allclose(jump.minimum_jump, [0.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(jump.replanned_velocity[2], [1.0, 1.0, 0.0], atol=1e-12)
    slow = velocity_jump(J, [0.0, 0.0, 0.5], 0.5)
    assert slow.minimum_jump[2] == pytest.approx(np.sqrt(0.5), abs=1e-12)
    d = slow.to_dict()
    assert d["failure_sets"][2]["joints"] == [3] and d["end_effector_velocity"] == [1.0, 1.0]
    assert "{3}: 0.7071" in repr(slow) and "<table>" in slow._repr_html_()


def support(J, lo, hi, u):
    d = u @ J
    return np.sum(np.maximum(d * hi, d * lo), axis=-1)


@pytest.mark.parametrize("seed", range(2))
def test_minimum_jump_is_the_distance_to_the_post_failure_polytope(seed):
    rng = np.random.default_rng(seed)
    n = 4
    J = rng.normal(size=(2, n))
    hi = rng.uniform(0.3, 1.5, n)
    lo = -rng.uniform(0.0, 1.5, n)
    qdot = rng.uniform(lo, hi)
    jump = velocity_jump(J, qdot, hi, lo, failures=2)
    theta = np.linspace(0.0, 2.0 * np.pi, 200_001)
    circle = np.c_[np.cos(theta), np.sin(theta)]
    x = J @ qdot
    for s, S in enumerate(jump.failure_sets):
        keep = np.setdiff1d(np.arange(n), S)
        edges = np.c_[-J[1, keep], J[0, keep]] / np.linalg.norm(J[:, keep], axis=0)[:, None]
        u = np.r_[circle, edges, -edges]
        dist = max(0.0, float(np.max(u @ x - support(J[:, keep], lo[keep], hi[keep], u))))
        assert jump.minimum_jump[s] == pytest.approx(dist, abs=1e-8)
        q = jump.replanned_velocity[s]
        assert np.all(q[S] == 0.0) and np.all(q >= lo) and np.all(q <= hi)
        assert jump.minimum_jump[s] <= jump.immediate_jump[s] + 1e-12
        assert np.linalg.norm(x - J @ q) == pytest.approx(jump.minimum_jump[s], abs=1e-15)


def test_zero_inside_the_polytope():
    rng = np.random.default_rng(9)
    J = rng.normal(size=(3, 7))
    hi = np.r_[[2.175] * 4, [2.61] * 3]
    qdot = 0.05 * hi * rng.uniform(-1.0, 1.0, 7)  # slow: every P_i still holds J qdot
    jump = velocity_jump(J, qdot, hi)
    Ps = post_failure_polytopes(J, hi)
    for s, P in enumerate(Ps):
        if P.contains(J @ qdot):
            assert jump.minimum_jump[s] <= 1e-12


def test_a_joint_that_cannot_move_stays_still():
    J = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
    jump = velocity_jump(J, [0.0, 0.0, 0.5], [1.0, 0.0, 1.0], [-1.0, 0.0, -1.0])
    assert jump.replanned_velocity[2].tolist() == [0.5, 0.0, 0.0]
    assert jump.minimum_jump[2] == pytest.approx(0.5)


def test_refusals():
    with pytest.raises(ValueError, match="qdot must lie within the velocity limits"):
        velocity_jump(np.eye(2, 3), [2.0, 0.0, 0.0], 1.0)
    with pytest.raises(ValueError, match="qdot must have 3 values"):
        velocity_jump(np.eye(2, 3), [0.0, 0.0], 1.0)
