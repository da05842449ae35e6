"""Section II measures: closed forms, the paper's identities, properties and an SVD oracle."""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import ftdesign as ft
from ftdesign.measures import _CHUNK_VALUES

from .strategies import random_matrices


def reference_post_failure_sigma_min(J: np.ndarray, k: int) -> np.ndarray:
    """Straightforward oracle: an SVD of each reduced Jacobian."""
    n = J.shape[1]
    return np.array([
        np.linalg.svd(np.delete(J, list(S), axis=1), compute_uv=False)[-1]
        for S in combinations(range(n), k)
    ])


# --- closed forms ---------------------------------------------------------------------

def test_two_by_three_closed_form():
    # columns e1, e2, e1+e2: removing column 3 leaves I (sigma_min 1); removing column 1
    # leaves [[0, 1], [1, 1]] whose singular values are the golden-ratio pair.
    J = [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]
    golden = (np.sqrt(5) - 1) / 2
    assert_allclose(ft.post_failure_sigma_min(J), [golden, golden, 1.0], atol=1e-15)
    assert_allclose(ft.fault_tolerance(J, [0.0, 0.0, 1.0]), 1.0, atol=1e-15)
    assert_allclose(ft.measures.worst_case(J), golden, atol=1e-15)
    # manipulability: sqrt(det(J J^T)) = sqrt(3); reduced: |det| of each 2x2 = 1
    assert_allclose(ft.measures.manipulability(J), np.sqrt(3))
    assert_allclose(ft.measures.reduced_manipulability(J), [1.0, 1.0, 1.0])
    assert_allclose(ft.measures.relative_manipulability(J), np.full(3, 1 / np.sqrt(3)))


def test_reduced_jacobian_removes_columns():
    J = np.arange(12.0).reshape(2, 6)
    assert_allclose(ft.measures.reduced_jacobian(J, [0, 4]), J[:, [1, 2, 3, 5]])
    assert_allclose(ft.measures.reduced_jacobian(J[None], 2)[0], np.delete(J, 2, axis=1))


def test_failure_sets_and_weights():
    assert ft.probabilities.failure_sets(4, 2).tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]
    p = np.array([0.1, 0.2, 0.3, 0.4])
    w = ft.probabilities.failure_set_weights(p, 4, 2)
    prods = np.array([p[i] * p[j] for i, j in combinations(range(4), 2)])
    assert_allclose(w, prods / prods.sum())
    assert_allclose(ft.probabilities.failure_set_weights(p, 4, 1), p / p.sum())  # eq. (4)
    assert_allclose(ft.probabilities.weights_from_probabilities(p), p / p.sum())


def test_failure_set_weights_need_k_failing_joints():
    with pytest.raises(ValueError, match="at least 2 joints with a non-zero"):
        ft.probabilities.failure_set_weights([1.0, 0.0, 0.0, 0.0], 4, 2)


def test_null_space_sign_and_orthonormality():
    N = ft.measures.null_space([[1.0, -1.0, 0.0], [0.0, 1.0, -1.0]])
    assert_allclose(N[:, 0], np.ones(3) / np.sqrt(3))


def test_small_singular_values_keep_full_accuracy():
    # A column of zeros: losing any *other* column leaves a rank-deficient matrix with
    # sigma_min exactly 0; the Gram route alone would give ~1e-8.
    J = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    sm = ft.post_failure_sigma_min(J)
    assert_allclose(sm, [0.0, 0.0, 1.0], atol=1e-15)
    # a tiny but non-zero value
    eps = 1e-9
    J = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, eps]])
    assert_allclose(ft.post_failure_sigma_min(J)[1], eps, rtol=1e-6)


# --- the paper's identities -------------------------------------------------------------

@given(random_matrices())
def test_interlacing_inequality_eq7(J):
    """Eq. (7): sigma_1 >= ^i sigma_1 >= sigma_2 >= ... >= sigma_m >= ^i sigma_m."""
    sv = ft.measures.singular_values(J)
    post = ft.measures.post_failure_singular_values(J)
    tol = 1e-10 * max(sv[0], 1.0)
    assert np.all(post <= sv[None, :] + tol)
    assert np.all(post[:, :-1] >= sv[None, 1:] - tol)


@given(random_matrices(m_range=(1, 5), extra=(1, 1)))
def test_binet_cauchy_eq11(J):
    """Eq. (6) and (11): |n_i| = |det(^iJ)| / sqrt(det(J J^T))."""
    red = ft.measures.reduced_manipulability(J)
    assert_allclose(np.sum(red**2), np.linalg.det(J @ J.T), rtol=1e-9)
    n = ft.measures.null_space(J)[:, 0]
    assert_allclose(np.abs(n), red / ft.measures.manipulability(J), atol=1e-9)


@given(random_matrices(m_range=(1, 5), extra=(1, 3)), st.integers(0, 2**31))
def test_invariant_under_task_rotation(J, seed):
    """Rotating the task frame (e.g. the base) leaves every measure unchanged."""
    m = J.shape[0]
    Q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((m, m)))
    assert_allclose(ft.post_failure_sigma_min(Q @ J), ft.post_failure_sigma_min(J), atol=1e-10)


# --- batched evaluation against the straightforward oracle -----------------------------

@pytest.mark.parametrize("m,n,k", [(2, 3, 1), (3, 5, 2), (6, 7, 1), (6, 9, 3), (1, 4, 2)])
def test_batched_matches_svd_loop(m, n, k):
    rng = np.random.default_rng(m * 100 + n * 10 + k)
    Js = rng.standard_normal((4, 5, m, n))
    got = ft.post_failure_sigma_min(Js, k)
    assert got.shape == (4, 5, len(list(combinations(range(n), k))))
    for idx in np.ndindex(4, 5):
        assert_allclose(got[idx], reference_post_failure_sigma_min(Js[idx], k), rtol=1e-10,
                        atol=1e-12)


def test_chunking_does_not_change_results(monkeypatch):
    rng = np.random.default_rng(3)
    Js = rng.standard_normal((50, 3, 5))
    whole = ft.measures.post_failure_singular_values(Js, 2)
    monkeypatch.setattr("ftdesign.measures._CHUNK_VALUES", 100)
    assert _CHUNK_VALUES > 100
    assert_allclose(ft.measures.post_failure_singular_values(Js, 2), whole, atol=0, rtol=0)


def test_analysis_record_and_dict():
    J = ft.isotropic_jacobian(3, [0.1, 0.2, 0.3, 0.4])
    a = ft.analyze_jacobian(J, [0.1, 0.2, 0.3, 0.4])
    d = a.to_dict()
    assert d["failures"] == 1
    assert [f["joints"] for f in d["failure_sets"]] == [[1], [2], [3], [4]]
    assert_allclose([f["weight"] for f in d["failure_sets"]], [0.1, 0.2, 0.3, 0.4])
    assert_allclose(d["post_failure_sigma_min"], [f["sigma_min"] for f in d["failure_sets"]])
    assert_allclose(d["fault_tolerance"], ft.optimal_fault_tolerance([0.1, 0.2, 0.3, 0.4]))
    assert np.asarray(d["null_space"]).shape == (4, 1)
    batch = ft.analyze_jacobian(np.stack([J, 2 * J]))
    assert batch.fault_tolerance.shape == (2,)
    assert_allclose(batch.fault_tolerance[1], 2 * batch.fault_tolerance[0])
    with pytest.raises(ValueError, match="single Jacobian"):
        batch.to_dict()


def test_k_failures_weights_in_analysis():
    p = [0.1, 0.2, 0.3, 0.4, 0.5]
    J = ft.isotropic_jacobian(3, p)
    a = ft.analyze_jacobian(J, p, failures=2)
    assert a.failure_sets.shape == (10, 2)
    assert_allclose(a.fault_tolerance, a.post_failure_sigma_min @ a.set_weights)
    assert_allclose(a.worst_case, a.post_failure_sigma_min.min())


def test_worst_case_over_all_sets_and_over_possible_sets():
    # issue 11: columns 1 and 3 zero, joints 2 and 4 never fail. Over all pairs the worst
    # case is 0 (locking 2 and 4 leaves nothing); over the one pair that can fail, {1, 3},
    # the robot keeps sigma_min = 1.
    J = [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    p = [1, 0, 1, 0]
    assert float(ft.measures.worst_case(J, 2)) == 0.0
    assert float(ft.measures.worst_case_possible(J, p, 2)) == 1.0
    a = ft.analyze_jacobian(J, p, 2)
    assert float(a.worst_case) == 0.0 and float(a.worst_case_possible) == 1.0
    d = a.to_dict()
    assert (d["worst_case"], d["worst_case_possible"]) == (0.0, 1.0)
    # with every probability positive the two agree, batched too
    Js = np.random.default_rng(0).standard_normal((5, 2, 4))
    assert_allclose(ft.measures.worst_case_possible(Js, [0.1, 0.2, 0.3, 0.4], 2),
                    ft.measures.worst_case(Js, 2), rtol=0, atol=0)
    with pytest.raises(ValueError, match="at least one positive"):
        ft.measures.min_over_possible_sets([1.0, 2.0], [0.0, 0.0])


def test_numpy_route_within_1e10_relative_of_the_svd_loop():
    # Plain Gram eigenvalues carry about eps * lambda_max / lambda relative error; the numpy
    # route sends the values below RTOL_GRAM_REFINE_NUMPY to the SVD so that this stays under
    # 1e-10 on a large random stack (with the compiled route's 1e-6 it reached 1.1e-10 here).
    rng = np.random.default_rng(0)
    J = rng.standard_normal((20000, 6, 7))
    ref = np.stack([np.linalg.svd(np.delete(J, f, axis=2), compute_uv=False)[:, -1]
                    for f in range(7)], -1)
    got = ft.post_failure_sigma_min(J, backend="numpy")
    assert np.max(np.abs(got - ref) / ref) <= 1e-10
