"""The guaranteed speed r_S of ftdesign.velocity against closed forms, bounds and oracles.

- closed forms: ``n - 1 = m`` orthonormal remaining columns with limits ``+-v`` give a cube
  of half-width ``v`` (``r = v``); a planar 2R after a failure is a segment (``r = 0``);
- the bounds ``sigma_m(J_-i) <= r_i <= sqrt(n - 1) sigma_m(J_-i)`` for limits ``+-1``
  (hypothesis, ``sigma_m = 0`` when ``n - 1 < m``);
- an independent H-representation: qhull's facets of the vertices, ``r = min b_k / ||a_k||``,
  to 1e-9, for symmetric and asymmetric limits and ``k`` failures;
- the Chebyshev-ball linear programme: equal for symmetric limits, larger for asymmetric
  ones (its centre is free);
- scaling of ``J`` and of the limits, and the limiting direction on the boundary.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from ftdesign.checks import check_velocity_limits
from ftdesign.probabilities import failure_sets
from ftdesign.velocity import guaranteed_speed, speed_and_direction

ATOL = 1e-9


def rotation(m: int, rng: np.random.Generator) -> np.ndarray:
    Q, R = np.linalg.qr(rng.normal(size=(m, m)))
    return Q * np.sign(np.diag(R))


def corners(J: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Every ``J qdot`` with each joint at one of its limits, shape (2^n, m)."""
    n = J.shape[1]
    pattern = np.array(list(itertools.product([0, 1], repeat=n)), dtype=bool)
    return np.where(pattern, hi, lo) @ J.T


def qhull_speed(J: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    """``min_k b_k / ||a_k||`` over qhull's facets of the corner points (full-dimensional)."""
    eq = ConvexHull(corners(J, lo, hi)).equations
    return float(np.min(-eq[:, -1] / np.linalg.norm(eq[:, :-1], axis=1)))


def chebyshev_radius(J: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    """Radius of the largest ball anywhere inside the polytope (centre free), by LP."""
    eq = ConvexHull(corners(J, lo, hi)).equations
    A, b = eq[:, :-1], -eq[:, -1]
    norms = np.linalg.norm(A, axis=1)
    m = J.shape[0]
    res = linprog(np.r_[np.zeros(m), -1.0], A_ub=np.c_[A, norms], b_ub=b,
                  bounds=[(None, None)] * m + [(0, None)], method="highs")
    assert res.status == 0
    return float(res.x[-1])


@pytest.mark.parametrize("m", [2, 3, 4, 5, 6])
def test_orthonormal_remaining_columns_give_a_cube(m):
    rng = np.random.default_rng(m)
    v = 1.7
    Q = rotation(m, rng)
    J = np.c_[Q, rng.normal(size=m)]  # joint m + 1 fails: Q remains
    r, u = speed_and_direction(J, v)
    assert r[-1] == pytest.approx(v, rel=1e-12)
    assert np.max(np.abs(Q.T @ u[-1])) == pytest.approx(1.0, abs=1e-12)  # a face normal
    # the same cube found by the shared normals of the general route (one more column)
    J2 = np.c_[Q, np.zeros((m, 1)), rng.normal(size=m)]
    r2 = guaranteed_speed(J2, v, failures=2)
    s = [tuple(S) for S in failure_sets(m + 2, 2)].index((m, m + 1))
    assert r2[s] == pytest.approx(v, rel=1e-12)


def test_planar_2r_after_a_failure_is_a_segment():
    J = np.array([[-0.9, -0.4], [1.1, 0.3]])  # a planar 2R at some configuration
    r, u = speed_and_direction(J, [2.0, 3.0])
    assert r.tolist() == [0.0, 0.0]
    for i in range(2):  # the limiting direction is orthogonal to the one column left
        assert abs(u[i] @ J[:, 1 - i]) < 1e-12
        assert np.linalg.norm(u[i]) == pytest.approx(1.0)


def test_lost_rank_gives_exactly_zero():
    J = np.array([[1.0, 2.0, 0.0, 1.0], [0.0, 0.0, 1.0, 0.0], [1.0, 2.0, 0.0, 1.0]])
    r = guaranteed_speed(J, 1.0)  # rows 1 and 3 equal: rank 2 < 3 whatever fails
    assert r.tolist() == [0.0] * 4
    assert guaranteed_speed(np.zeros((3, 5)), 1.0).tolist() == [0.0] * 5


def test_a_joint_that_cannot_move_is_as_if_locked():
    rng = np.random.default_rng(3)
    J = rng.normal(size=(3, 6))
    hi = rng.uniform(0.5, 2.0, 6)
    lo = -rng.uniform(0.5, 2.0, 6)
    hi0, lo0 = hi.copy(), lo.copy()
    hi0[2] = lo0[2] = 0.0
    r = guaranteed_speed(J, hi0, lo0)
    assert r[2] == pytest.approx(guaranteed_speed(J, hi, lo)[2], rel=1e-12)
    keep = [0, 1, 3, 4, 5]
    assert r[0] == pytest.approx(qhull_speed(J[:, keep[1:]], lo[keep[1:]], hi[keep[1:]]),
                                 abs=ATOL)


jacobians = st.integers(2, 6).flatmap(lambda m: st.tuples(
    st.just(m), st.integers(m, m + 3), st.integers(0, 2**32 - 1)))


@given(jacobians)
def test_bounds_by_the_post_failure_sigma_min(case):
    m, n, seed = case
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(m, n)) * rng.uniform(0.1, 3.0, n)
    r = guaranteed_speed(J, 1.0)
    for i in range(n):
        Ji = np.delete(J, i, axis=1)
        sv = np.linalg.svd(Ji, compute_uv=False)
        sigma_m = sv[m - 1] if n - 1 >= m else 0.0
        assert sigma_m * (1 - 1e-12) - 1e-15 <= r[i] <= np.sqrt(n - 1) * sigma_m * (1 + 1e-12)


@pytest.mark.parametrize(("m", "n", "k"), [(2, 4, 1), (3, 6, 1), (3, 7, 2), (4, 6, 1),
                                           (5, 7, 1), (6, 7, 1), (4, 7, 3)])
@pytest.mark.parametrize("symmetric", [True, False])
def test_qhull_h_representation(m, n, k, symmetric):
    rng = np.random.default_rng(10 * m + n + k)
    J = rng.normal(size=(3, m, n))
    hi = rng.uniform(0.3, 2.5, n)
    lo = -hi if symmetric else -rng.uniform(0.0, 2.5, n)
    r = guaranteed_speed(J, hi, lo, failures=k)
    for b in range(3):
        for s, S in enumerate(failure_sets(n, k)):
            keep = np.setdiff1d(np.arange(n), S)
            assert r[b, s] == pytest.approx(qhull_speed(J[b][:, keep], lo[keep], hi[keep]),
                                            abs=ATOL)


def test_chebyshev_ball_equals_the_speed_only_for_symmetric_limits():
    rng = np.random.default_rng(7)
    J = rng.normal(size=(3, 6))
    hi = rng.uniform(0.5, 2.0, 6)
    keep = np.arange(1, 6)  # joint 1 fails
    r_sym = guaranteed_speed(J, hi)[0]
    assert r_sym == pytest.approx(chebyshev_radius(J[:, keep], -hi[keep], hi[keep]), abs=ATOL)
    lo = -0.2 * hi
    r_asym = guaranteed_speed(J, hi, lo)[0]
    free = chebyshev_radius(J[:, keep], lo[keep], hi[keep])
    assert free > r_asym + 0.05  # the free ball sits near the shifted centre
    assert r_asym == pytest.approx(qhull_speed(J[:, keep], lo[keep], hi[keep]), abs=ATOL)


def test_asymmetric_limits_follow_the_issue_formula():
    rng = np.random.default_rng(11)
    J = rng.normal(size=(3, 5))
    hi = rng.uniform(0.5, 2.0, 5)
    lo = -rng.uniform(0.0, 1.0, 5)
    r, u = speed_and_direction(J, hi, lo)
    for i in range(5):
        Ji = np.delete(J, i, axis=1)
        d = u[i] @ Ji  # the support in u: sum_j max(u.J_j qmax_j, u.J_j qmin_j)
        support = np.sum(np.maximum(d * np.delete(hi, i), d * np.delete(lo, i)))
        assert support == pytest.approx(r[i], abs=1e-12)
        assert np.max(corners(Ji, np.delete(lo, i), np.delete(hi, i)) @ u[i]) == \
            pytest.approx(r[i], abs=1e-12)


def test_origin_on_the_boundary_gives_zero():
    J = np.array([[1.0, 0.0, 1.0, 2.0], [0.0, 1.0, 1.0, -1.0]])
    r = guaranteed_speed(J, [1.0, 1.0, 1.0, 1.0], [0.0, 0.0, 0.0, 0.0])  # forward only
    assert np.all(r <= 1e-15)


@given(st.integers(0, 2**32 - 1), st.floats(-8.0, 8.0).filter(lambda c: abs(c) > 1e-3),
       st.floats(1e-3, 1e3))
def test_scaling(seed, c, v):
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(3, 6))
    hi = rng.uniform(0.5, 2.0, 6)
    lo = -rng.uniform(0.1, 2.0, 6)
    r = guaranteed_speed(J, hi)
    np.testing.assert_allclose(guaranteed_speed(c * J, hi), abs(c) * r, rtol=1e-12, atol=1e-15)
    ra = guaranteed_speed(J, hi, lo)
    np.testing.assert_allclose(guaranteed_speed(abs(c) * J, hi, lo), abs(c) * ra, rtol=1e-12,
                               atol=1e-15)
    np.testing.assert_allclose(guaranteed_speed(J, v * hi, v * lo), v * ra, rtol=1e-12,
                               atol=1e-15)


def test_powers_of_two_scale_exactly_over_the_double_range():
    rng = np.random.default_rng(5)
    J = rng.normal(size=(4, 3, 7))
    r = guaranteed_speed(J, 1.5)
    for e in (-500, -60, 60, 500):
        assert np.array_equal(guaranteed_speed(np.ldexp(J, e), 1.5), np.ldexp(r, e))


def test_a_stack_equals_its_members():
    rng = np.random.default_rng(8)
    J = rng.normal(size=(2, 5, 3, 7))
    hi = rng.uniform(0.5, 2.0, 7)
    lo = -rng.uniform(0.1, 2.0, 7)
    r, u = speed_and_direction(J, hi, lo)
    assert r.shape == (2, 5, 7) and u.shape == (2, 5, 7, 3)
    for idx in np.ndindex(2, 5):
        ri, ui = speed_and_direction(J[idx], hi, lo)
        np.testing.assert_allclose(ri, r[idx], rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(ui, u[idx], atol=1e-12)


def test_square_route_matches_the_general_route():
    from ftdesign.velocity import speed as sp

    rng = np.random.default_rng(4)
    J = rng.normal(size=(20, 6, 7))
    hi = rng.uniform(0.5, 2.0, 7)
    lo = -rng.uniform(0.1, 2.0, 7)
    sets = failure_sets(7, 1)
    J[3, :, 2] = J[3, :, 5]  # joints 3 and 6 parallel: J_{-i} singular for the others
    J[4, :, :3] = 0.0  # J loses rank: the single-factorization route hands it on
    r_sq, u_sq = sp._square(J, lo, hi, sets)
    r_one, u_one = sp._square_single(J, lo, hi, sets)
    r_gen, u_gen = sp._general(J, lo, hi, sets)
    for r, u in ((r_sq, u_sq), (r_one, u_one)):
        finite = np.isfinite(r_gen) & (r_gen > 1e-9)
        np.testing.assert_allclose(r[finite], r_gen[finite], rtol=1e-10)
        np.testing.assert_allclose(u[finite], u_gen[finite], atol=1e-8)
    full = guaranteed_speed(J, hi, lo)
    assert np.all(full[3, [0, 1, 3, 4, 6]] == 0.0) and np.all(full[4] == 0.0)


def test_checker_messages():
    with pytest.raises(ValueError, match="must be >= 0"):
        guaranteed_speed(np.eye(2, 3), [1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="lower limits must be <= 0"):
        guaranteed_speed(np.eye(2, 3), 1.0, [0.1, -1.0, -1.0])
    with pytest.raises(ValueError, match="one value per joint \\(3\\)"):
        guaranteed_speed(np.eye(2, 3), [1.0, 1.0])
    with pytest.raises(ValueError, match="must be finite"):
        check_velocity_limits([1.0, np.nan])
    with pytest.raises(ValueError, match="give the number of joints"):
        check_velocity_limits(1.0)
    with pytest.raises(TypeError, match="numeric"):
        check_velocity_limits("fast")
    with pytest.raises(ValueError, match="failures must be between 1 and"):
        guaranteed_speed(np.eye(2, 3), 1.0, failures=3)
