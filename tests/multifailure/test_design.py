"""Design for several simultaneous joint failures (Section III.D.2, Fig. 3).

Layers: the closed forms derived by hand (Fig. 3(b), k = 1 against eq. 15/29), the Fig. 3(a)
optimum of Roberts & Maciejewski (1996) against 200 locally optimized random starts,
finite differences of the smoothed objective's gradient, hypothesis properties (the k x k
identity against the measures module, soft-min bounds, interlacing, invariance) and the
error messages of every check.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ftdesign.measures import post_failure_sigma_min
from ftdesign.multifailure import (
    MU_FINAL,
    RM4R_WEIGHTED,
    RM4R_WORST,
    FailureObjective,
    MultiFailureDesign,
    certain_failure_jacobian,
    closed_form_design,
    design_multiple_failures,
    isotropic_post_failure_sigma_min,
    maximize_on_stiefel,
    objective_upper_bound,
    objective_value,
    optimize_isotropic_jacobians,
    random_stiefel,
    roberts_maciejewski_4r,
)
from ftdesign.multifailure.stiefel import project_tangent, retract_qr
from ftdesign.nullspace import optimal_fault_tolerance
from ftdesign.probabilities import failure_set_weights, failure_sets
from ftdesign.tolerances import ATOL_EXACT_CONSTRUCTION, ATOL_OPTIMIZED_OBJECTIVE
from tests.strategies import random_isotropic


def _line_angle_deg(v):
    """Direction of 2-vectors as lines, in [0, 180) degrees."""
    return np.degrees(np.arctan2(v[1], v[0])) % 180.0


# ---------------------------------------------------------------- the k x k identity


@given(st.integers(1, 4), st.integers(1, 3), st.integers(0, 2**32 - 1), st.data())
def test_isotropic_identity_matches_measures(m, r, seed, data):
    """sigma_min(J without S) = sigma sqrt(1 - ||Q_S||^2) = sigma sigma_min(N_S)."""
    n = m + r
    k = data.draw(st.integers(1, r))
    rng = np.random.default_rng(seed)
    J = random_isotropic(m, n, 1.0, rng)
    ref = post_failure_sigma_min(J, k)
    assert np.max(np.abs(isotropic_post_failure_sigma_min(J, k) - ref)) <= 1e-10
    for frame_kind in ("weighted", "worst"):
        obj = FailureObjective.from_problem(m, None, k, frame_kind, n=n)
        X = obj.frame_of(J[None])
        assert np.max(np.abs(obj.set_sigma_min(X)[0] - ref)) <= 1e-10
        Jb = obj.jacobian(X)[0]
        assert np.max(np.abs(post_failure_sigma_min(Jb, k) - ref)) <= 1e-10
        assert np.max(np.abs(Jb @ Jb.T - np.eye(m))) <= ATOL_EXACT_CONSTRUCTION


def test_null_and_range_frames_are_both_used():
    assert FailureObjective.from_problem(2, None, 2, "weighted", n=4).frame == "null"
    assert FailureObjective.from_problem(2, None, 2, "weighted", n=6).frame == "range"
    assert FailureObjective.from_problem(6, None, 2, "weighted", n=9).frame_dim == 3


# ---------------------------------------------------------------- gradient and smoothing


@pytest.mark.parametrize("m,n,k", [(2, 4, 2), (2, 6, 3), (6, 9, 2), (3, 5, 1), (2, 5, 2)])
@pytest.mark.parametrize("kind", ["weighted", "worst"])
@pytest.mark.parametrize("mu", [1e-1, 1e-3])
def test_smoothed_gradient_matches_finite_differences(m, n, k, kind, mu):
    rng = np.random.default_rng(m * 100 + n * 10 + k)
    p = rng.uniform(0.1, 1.0, n)
    obj = FailureObjective.from_problem(m, p, k, kind)
    X = random_stiefel(n, obj.frame_dim, 3, rng)
    _, G = obj.smoothed(X, mu)
    D = rng.standard_normal(X.shape)
    h = 1e-6 * mu
    fp, _ = obj.smoothed(X + h * D, mu)
    fm, _ = obj.smoothed(X - h * D, mu)
    fd = (fp - fm) / (2 * h)
    analytic = np.einsum("bij,bij->b", G, D)
    assert np.max(np.abs(fd - analytic)) <= 1e-5 * max(1.0, np.max(np.abs(analytic)))


@given(st.integers(0, 2**32 - 1), st.sampled_from([1e-1, 1e-2, 1e-4]),
       st.sampled_from(["weighted", "worst"]))
def test_soft_minimum_bounds(seed, mu, kind):
    """exact - mu log(count) <= smoothed <= exact."""
    rng = np.random.default_rng(seed)
    obj = FailureObjective.from_problem(2, rng.uniform(0.05, 1, 5), 2, kind)
    X = random_stiefel(5, obj.frame_dim, 4, rng)
    f, _ = obj.smoothed(X, mu)
    exact = obj.value(X)
    count = 2 if kind == "weighted" else 2 * len(obj.sets)
    assert np.all(f <= exact + 1e-12)
    assert np.all(f >= exact - mu * np.log(count) - 1e-12)


# ---------------------------------------------------------------- the Stiefel optimizer


def test_tangent_projection_and_retraction():
    rng = np.random.default_rng(3)
    X = random_stiefel(7, 3, 5, rng)
    Z = project_tangent(X, rng.standard_normal(X.shape))
    XtZ = np.swapaxes(X, -1, -2) @ Z
    assert np.max(np.abs(XtZ + np.swapaxes(XtZ, -1, -2))) <= ATOL_EXACT_CONSTRUCTION
    Y = retract_qr(X, 0.3 * Z)
    assert np.max(np.abs(np.swapaxes(Y, -1, -2) @ Y - np.eye(3))) <= ATOL_EXACT_CONSTRUCTION
    assert np.max(np.abs(retract_qr(X, 0 * Z) - X)) <= ATOL_EXACT_CONSTRUCTION


@pytest.mark.parametrize("memory", [None, 5])
def test_stiefel_optimizer_finds_dominant_subspace(memory):
    """max tr(X^T A X) over St(6, 2) is the sum of the two largest eigenvalues (Ky Fan);
    dense BFGS (memory None) and L-BFGS both find it."""
    rng = np.random.default_rng(0)
    B = rng.standard_normal((6, 6))
    A = B + B.T

    def fun(X):
        AX = A @ X
        return np.einsum("bij,bij->b", X, AX), 2 * AX

    res = maximize_on_stiefel(fun, random_stiefel(6, 2, 8, rng), memory=memory)
    top2 = np.sort(np.linalg.eigvalsh(A))[-2:].sum()
    assert np.max(np.abs(res.value - top2)) <= 1e-10
    assert np.all(res.converged)


# ---------------------------------------------------------------- Fig. 3(a)


def test_fig3a_closed_form_geometry_and_values():
    """Fig. 3(a): equal column norms sigma/sqrt(2), column lines 45 deg apart."""
    sigma = 2.0
    J = roberts_maciejewski_4r(sigma)
    assert np.max(np.abs(J @ J.T - sigma**2 * np.eye(2))) <= ATOL_EXACT_CONSTRUCTION
    assert np.max(np.abs(np.linalg.norm(J, axis=0) - sigma / np.sqrt(2))) <= ATOL_EXACT_CONSTRUCTION
    smin = post_failure_sigma_min(J, 2)
    # The failure pairs {1,3} and {2,4} leave perpendicular columns, the other four 45 deg.
    expect = sigma * np.array([np.sin(np.pi / 8), 1 / np.sqrt(2), np.sin(np.pi / 8),
                               np.sin(np.pi / 8), 1 / np.sqrt(2), np.sin(np.pi / 8)])
    assert failure_sets(4, 2).tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]
    assert np.max(np.abs(smin - expect)) <= ATOL_EXACT_CONSTRUCTION
    assert abs(objective_value(J, None, 2, "weighted") - sigma * RM4R_WEIGHTED) <= ATOL_EXACT_CONSTRUCTION
    assert abs(objective_value(J, None, 2, "worst") - sigma * RM4R_WORST) <= ATOL_EXACT_CONSTRUCTION
    assert abs(RM4R_WEIGHTED - 0.4908245486) <= 1e-10
    assert abs(RM4R_WORST - 0.3826834324) <= 1e-10


def test_fig3a_is_optimal_among_equal_norm_designs():
    """The closed-form argument of ``closed_form``'s docstring, checked on its family:
    equal column norms force w = (e^ia, -e^ia, e^ib, -e^ib)/2 (w_i = r_i^2 e^{2 i t_i});
    with d = (a - b)/2 the objectives are closed forms maximized at d = pi/4."""
    d = np.linspace(0.0, np.pi / 2, 721)
    a = 0.3
    w = np.stack([np.exp(1j * a) + 0 * d, -np.exp(1j * a) + 0 * d, np.exp(1j * (a - 2 * d)),
                  -np.exp(1j * (a - 2 * d))], axis=-1) / 2
    t = np.angle(w) / 2
    J = np.stack([np.cos(t), np.sin(t)], axis=-2) / np.sqrt(2)
    assert np.max(np.abs(J @ np.swapaxes(J, -1, -2) - np.eye(2))) <= ATOL_EXACT_CONSTRUCTION
    F = objective_value(J, None, 2, "weighted")
    W = objective_value(J, None, 2, "worst")
    F_formula = np.sqrt(2) / 6 * (1 + (np.sqrt(2) - 1) * np.sin(d / 2) + np.cos(d / 2))
    W_formula = np.sqrt((1 - np.maximum(np.abs(np.cos(d)), np.abs(np.sin(d)))) / 2)
    assert np.max(np.abs(F - F_formula)) <= ATOL_EXACT_CONSTRUCTION
    assert np.max(np.abs(W - W_formula)) <= ATOL_EXACT_CONSTRUCTION
    assert d[np.argmax(F)] == pytest.approx(np.pi / 4, abs=1e-12)
    assert d[np.argmax(W)] == pytest.approx(np.pi / 4, abs=1e-12)
    assert F.max() == pytest.approx(RM4R_WEIGHTED, abs=ATOL_EXACT_CONSTRUCTION)
    assert W.max() == pytest.approx(RM4R_WORST, abs=ATOL_EXACT_CONSTRUCTION)


@pytest.mark.parametrize("kind,best", [("weighted", RM4R_WEIGHTED), ("worst", RM4R_WORST)])
def test_fig3a_at_least_as_good_as_200_optimized_random_starts(kind, best):
    """No local optimum from 200 Haar-random isotropic starts beats Fig. 3(a)."""
    rng = np.random.default_rng(2018)
    J0 = np.stack([random_isotropic(2, 4, 1.0, rng) for _ in range(200)])
    start = objective_value(J0, None, 2, kind)
    J, values = optimize_isotropic_jacobians(J0, None, failures=2, objective=kind)
    assert np.all(values >= start - 1e-12)  # local optimization never makes a start worse
    assert np.max(values) <= best + 1e-12
    # And the optimizer does find it: most starts reach it (none reached it before).
    reached = values >= best - ATOL_OPTIMIZED_OBJECTIVE
    assert reached.mean() >= 0.9
    assert np.max(start) < best - 1e-3
    # Every start that reached the optimum has the Fig. 3(a) geometry.
    norms = np.linalg.norm(J[reached], axis=-2)
    assert np.max(np.abs(norms - 1 / np.sqrt(2))) <= 1e-4
    ang = np.sort(_line_angle_deg(np.moveaxis(J[reached], -2, 0)), axis=-1)
    gaps = np.diff(np.concatenate([ang, ang[:, :1] + 180.0], axis=-1), axis=-1)
    assert np.max(np.abs(gaps - 45.0)) <= 1e-2


def test_fig3a_design_function():
    d = design_multiple_failures(2, [0.1] * 4, failures=2, starts=8, seed=1)
    assert d.method == "optimized"
    assert abs(d.objective - RM4R_WEIGHTED) <= ATOL_OPTIMIZED_OBJECTIVE
    assert abs(d.worst - RM4R_WORST) <= 1e-6
    J = d.jacobian
    assert np.max(np.abs(J @ J.T - np.eye(2))) <= 1e-10
    assert d.start_objectives.shape == (8,)
    # Canonical task frame: joint 1's column along +x.
    assert abs(J[1, 0]) <= 1e-12 and J[0, 0] > 0


# ---------------------------------------------------------------- Fig. 3(b) and certain failures


def test_fig3b_joints_1_and_3_certain_to_fail():
    """Fig. 3(b): columns 1 and 3 vanish; after losing joints 1 and 3, sigma_min = sigma."""
    d = design_multiple_failures(2, [1.0, 0.0, 1.0, 0.0], failures=2, sigma=1.5)
    assert d.method == "closed form: certain failures"
    assert np.max(np.abs(d.jacobian[:, [0, 2]])) == 0.0
    i13 = failure_sets(4, 2).tolist().index([0, 2])
    assert d.set_weights[i13] == 1.0
    assert abs(d.post_failure_sigma_min[i13] - 1.5) <= ATOL_EXACT_CONSTRUCTION
    assert abs(d.objective - 1.5) <= ATOL_EXACT_CONSTRUCTION and abs(d.worst - 1.5) <= ATOL_EXACT_CONSTRUCTION


@pytest.mark.parametrize("kind", ["weighted", "worst"])
def test_fig3b_optimizer_agrees_with_closed_form(kind):
    d = design_multiple_failures(2, [1.0, 0.0, 1.0, 0.0], failures=2, objective=kind,
                                 starts=4, closed_form=False)
    assert d.method == "optimized"
    assert abs(d.objective - 1.0) <= ATOL_OPTIMIZED_OBJECTIVE
    # sigma_min = sqrt(1 - ||Q_S||^2): a deficit delta leaves ||Q_S|| ~ sqrt(2 delta).
    assert np.max(np.linalg.norm(d.jacobian[:, [0, 2]], axis=0)) <= 2e-4


@given(st.integers(1, 4), st.integers(1, 3), st.integers(0, 2**32 - 1), st.data())
def test_certain_failures_reach_the_bound(m, r, seed, data):
    """When at most n - m joints can fail, every possible failure set leaves sigma."""
    n = m + r
    rng = np.random.default_rng(seed)
    k = data.draw(st.integers(1, r))
    size = data.draw(st.integers(k, r))
    U = rng.choice(n, size, replace=False)
    p = np.zeros(n)
    p[U] = rng.uniform(0.1, 1.0, size)
    sigma = float(rng.uniform(0.5, 2.0))
    for kind in ("weighted", "worst"):
        cf = closed_form_design(m, p, k, objective=kind, sigma=sigma)
        assert cf is not None and cf.rule == "certain failures"
        J = cf.jacobian
        assert np.max(np.abs(J @ J.T - sigma**2 * np.eye(m))) <= 1e-10
        assert np.all(J[:, U] == 0.0)
        assert abs(objective_value(J, p, k, kind) - sigma) <= 1e-10


def test_certain_failure_jacobian_rest_is_single_failure_optimal():
    J = certain_failure_jacobian(2, 5, [4])
    assert np.all(J[:, 4] == 0)
    smin = post_failure_sigma_min(J[:, :4], 1)
    # eq. (29) for the 4 remaining joints, equal weights, r = 2: ||n_i|| = sqrt(2 / 4) ...
    assert np.max(np.abs(smin - np.sqrt(0.5))) <= ATOL_EXACT_CONSTRUCTION
    # ... and sigma_min = 1 after losing joint 5 alone.
    assert abs(post_failure_sigma_min(J, 1)[4] - 1.0) <= ATOL_EXACT_CONSTRUCTION


# ---------------------------------------------------------------- k = 1: eq. (15) / (29)


K1_CASES = [
    (2, [1, 1, 1]),  # eq. (15), Fig. 1 equal
    (2, [0.2, 0.5, 0.3]),
    (3, [0.1, 0.2, 0.3, 0.4]),
    (3, [0.1, 0.3, 0.2, 0.4, 0.05, 0.6]),  # r = 3, eq. (29)
    (4, [0.9, 0.1, 0.1, 0.1, 0.1, 0.1]),  # eq. (29) with a clamped norm
    (6, [0.15, 0.11, 0.11, 0.12, 0.19, 0.19, 0.12]),  # the 7R weights of Section III.C
]


@pytest.mark.parametrize("m,p", K1_CASES)
def test_k1_optimizer_recovers_eq15_eq29(m, p):
    p = np.asarray(p, dtype=float)
    best = optimal_fault_tolerance(p, 1.0, p.size - m)
    d = design_multiple_failures(m, p, failures=1, starts=4, closed_form=False)
    assert d.method == "optimized"
    assert abs(d.objective - best) <= ATOL_OPTIMIZED_OBJECTIVE
    assert d.objective <= best + 1e-12
    cf = design_multiple_failures(m, p, failures=1)
    assert cf.method == "closed form: single failure (eq. 15/29)"
    assert abs(cf.objective - best) <= ATOL_EXACT_CONSTRUCTION


@pytest.mark.parametrize("m,p", [(2, [1, 1, 1]), (3, [0.1, 0.3, 0.2, 0.4, 0.05, 0.6]),
                                 (2, [0.5, 0.0, 0.2, 0.3])])
def test_k1_worst_case_closed_form(m, p):
    p = np.asarray(p, dtype=float)
    s = np.count_nonzero(p)
    best = min(1.0, np.sqrt((p.size - m) / s))
    cf = design_multiple_failures(m, p, failures=1, objective="worst")
    assert abs(cf.objective - best) <= ATOL_EXACT_CONSTRUCTION
    d = design_multiple_failures(m, p, failures=1, objective="worst", starts=4,
                                 closed_form=False)
    assert abs(d.objective - best) <= ATOL_OPTIMIZED_OBJECTIVE and d.objective <= best + 1e-12


# ---------------------------------------------------------------- properties of designs


def test_design_properties_6x9_two_failures():
    """6 x 9, k = 2: isotropic, bounded by the k = 1 optimum, deterministic per seed."""
    p = np.linspace(0.05, 0.2, 9)
    d = design_multiple_failures(6, p, failures=2, starts=4, seed=7)
    J = d.jacobian
    assert np.max(np.abs(J @ J.T - np.eye(6))) <= 1e-10
    # Interlacing: losing a second joint never raises sigma_min above losing one of them.
    single = post_failure_sigma_min(J, 1)
    assert np.all(d.post_failure_sigma_min <= single[d.failure_sets].min(axis=1) + 1e-12)
    assert d.objective <= 1.0
    w = failure_set_weights(p, 9, 2)
    assert abs(d.objective - post_failure_sigma_min(J, 2) @ w) <= ATOL_EXACT_CONSTRUCTION
    assert d.objective >= np.max(d.start_objectives) - ATOL_EXACT_CONSTRUCTION
    again = design_multiple_failures(6, p, failures=2, starts=4, seed=7)
    assert np.array_equal(again.jacobian, d.jacobian)


def test_objective_invariant_under_base_rotation_and_column_signs():
    rng = np.random.default_rng(5)
    J = random_isotropic(3, 6, 1.0, rng)
    R, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    signs = rng.choice([-1.0, 1.0], 6)
    p = rng.uniform(0.1, 1, 6)
    for kind in ("weighted", "worst"):
        a = objective_value(J, p, 3, kind)
        assert abs(objective_value(R @ J * signs, p, 3, kind) - a) <= 1e-12


def test_worst_case_ignores_impossible_sets():
    J = roberts_maciejewski_4r()
    p = [1.0, 1.0, 1.0, 0.0]  # joint 4 never fails: sets {1,4}, {2,4}, {3,4} cannot occur
    smin = post_failure_sigma_min(J, 2)
    assert objective_value(J, p, 2, "worst") == pytest.approx(smin[[0, 1, 3]].min(), abs=0)


def test_to_dict_is_one_based_and_complete():
    d = design_multiple_failures(2, [1, 1, 1, 1], failures=2, starts=2)
    doc = d.to_dict()
    assert [f["joints"] for f in doc["failure_sets"]][0] == [1, 2]
    assert len(doc["failure_sets"]) == 6 and doc["failures"] == 2
    assert doc["objective"]["kind"] == "weighted" and doc["objective"]["failures"] == 2
    assert doc["objective"]["value"] == pytest.approx(RM4R_WEIGHTED, abs=ATOL_OPTIMIZED_OBJECTIVE)
    assert doc["fault_tolerance"] == doc["objective"]["value"]
    assert doc["worst_case_possible"] == d.worst
    assert sum(f["weight"] for f in doc["failure_sets"]) == pytest.approx(1.0, abs=1e-15)


def test_from_jacobian_matches_the_designer():
    d = design_multiple_failures(2, [0.2, 0.3, 0.5], failures=1)
    e = MultiFailureDesign.from_jacobian(d.jacobian, [0.2, 0.3, 0.5], 1, method=d.method,
                                         sigma=1.0)
    assert e.to_dict() == d.to_dict()
    with pytest.raises(ValueError, match="must be isotropic"):
        MultiFailureDesign.from_jacobian([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]], method="x")


def test_progress_is_reported():
    calls = []
    design_multiple_failures(2, None, failures=2, n=4, starts=3,
                             progress=lambda done, total: calls.append((done, total)))
    assert calls[-1][0] == calls[-1][1] and len(calls) == calls[-1][1] > 1


def test_mu_final_is_small():
    assert MU_FINAL <= 1e-9


# ---------------------------------------------------------------- errors


def test_errors():
    with pytest.raises(ValueError, match="objective must be one of"):
        design_multiple_failures(2, [1, 1, 1, 1], failures=2, objective="mean")
    with pytest.raises(TypeError, match="objective must be one of"):
        objective_value(np.eye(2, 4), None, 2, objective=3)
    with pytest.raises(ValueError, match="failures must be between 1 and"):
        design_multiple_failures(2, [1, 1, 1, 1], failures=3)
    with pytest.raises(ValueError, match="give n"):
        design_multiple_failures(2, None, failures=2)
    with pytest.raises(ValueError, match="n must equal"):
        design_multiple_failures(2, [1, 1, 1, 1], failures=2, n=5)
    with pytest.raises(ValueError, match="starts must be a positive integer"):
        design_multiple_failures(2, [1, 1, 1, 1], failures=2, starts=0)
    with pytest.raises(TypeError, match="starts must be a positive integer"):
        design_multiple_failures(2, [1, 1, 1, 1], failures=2, starts=2.5)
    with pytest.raises(TypeError, match="seed must be an integer"):
        design_multiple_failures(2, [1, 1, 1, 1], failures=2, seed="x")
    with pytest.raises(ValueError, match="at least 2 joints with a non-zero"):
        design_multiple_failures(2, [1, 0, 0, 0], failures=2)
    with pytest.raises(ValueError, match="at least 2 joints with a non-zero"):
        closed_form_design(2, [1, 0, 0, 0], 2)
    with pytest.raises(ValueError, match="at most n - m = 2 columns"):
        certain_failure_jacobian(2, 4, [0, 1, 2])
    with pytest.raises(ValueError, match=r"joints must be in \[0, 3\]"):
        certain_failure_jacobian(2, 4, [4])
    with pytest.raises(ValueError, match="J0 must hold isotropic"):
        optimize_isotropic_jacobians(np.array([[[1.0, 0, 0, 0], [0, 2.0, 0, 0]]]))
    with pytest.raises(ValueError, match=r"J0 must have shape \(B, m, n\)"):
        optimize_isotropic_jacobians(np.eye(2, 4))
    with pytest.raises(ValueError, match="give n when probabilities is None"):
        FailureObjective.from_problem(2, None, 2, "weighted")


# ---------------------------------------------------------------- brute-force oracle


def _planar_4r_grid(points: int) -> np.ndarray:
    """Every isotropic 2 x 4 Jacobian up to a task rotation, on a grid: Q = [I 0] expm(A).

    With A = [[0, B], [-B^T, 0]] and B = U diag(t) V^T, Q = [U cos(t) U^T, U sin(t) V^T];
    the principal angles t in [0, pi/2] reach every 2-plane of R^4, and the grid over the
    four entries of B in [-pi/2, pi/2] covers them.
    """
    g = np.linspace(-np.pi / 2, np.pi / 2, points)
    B = np.stack(np.meshgrid(g, g, g, g, indexing="ij"), axis=-1).reshape(-1, 2, 2)
    U, t, Vt = np.linalg.svd(B)
    left = (U * np.cos(t)[:, None, :]) @ np.swapaxes(U, -1, -2)
    right = (U * np.sin(t)[:, None, :]) @ Vt
    return np.concatenate([left, right], axis=-1)


@pytest.mark.parametrize("seed,kind", [(0, "weighted"), (1, "weighted"), (2, "weighted"),
                                       (1, "worst")])
def test_planar_4r_optimizer_beats_brute_force_grid(seed, kind):
    """Independent oracle: the optimizer is at least as good as a 20^4 grid search, for
    random unequal probabilities (no closed form). For seeds 1 and 2 the weighted problem
    has three local optima (the three ways to pair the joints), each drawing about a third
    of the starts: this test failed with 8 starts, which is why the default is 32."""
    p = np.random.default_rng(seed).uniform(0.1, 1.0, 4)
    Q = _planar_4r_grid(20)
    assert np.max(np.abs(Q @ np.swapaxes(Q, -1, -2) - np.eye(2))) <= 1e-12
    w = failure_set_weights(p, 4, 2)
    smin = isotropic_post_failure_sigma_min(Q, 2)
    grid = smin @ w if kind == "weighted" else smin.min(axis=-1)
    d = design_multiple_failures(2, p, failures=2, objective=kind, seed=seed)  # 32 starts
    assert d.objective >= grid.max() - 1e-12
    # ... and not by an implausible margin: the grid step is pi/19 ~ 0.17 rad.
    assert d.objective - grid.max() <= 0.05


# ---------------------------------------------------------------- the upper bound


@given(st.integers(1, 4), st.integers(1, 3), st.integers(0, 2**32 - 1), st.data())
def test_upper_bound_holds_for_random_isotropic_jacobians(m, r, seed, data):
    n = m + r
    k = data.draw(st.integers(1, r))
    rng = np.random.default_rng(seed)
    p = rng.uniform(0.0, 1.0, n)
    p[rng.random(n) < 0.3] = 0.0
    if np.count_nonzero(p) < k:
        p[:k] = 0.5
    J = np.stack([random_isotropic(m, n, 1.0, rng) for _ in range(20)])
    for kind in ("weighted", "worst"):
        bound = objective_upper_bound(m, p, k, objective=kind)
        assert np.all(objective_value(J, p, k, kind) <= bound + 1e-12)


@pytest.mark.parametrize("m,p", K1_CASES)
def test_upper_bound_k1_is_eq29_before_clamping(m, p):
    p = np.asarray(p, dtype=float)
    w = p / p.sum()
    r = p.size - m
    bound = objective_upper_bound(m, p, 1)
    assert abs(bound - min(1.0, np.sqrt(r * np.sum(w**2)))) <= ATOL_EXACT_CONSTRUCTION
    assert bound >= optimal_fault_tolerance(p, 1.0, r) - ATOL_EXACT_CONSTRUCTION
    if np.all(w * np.sqrt(r / np.sum(w**2)) <= 1.0):  # eq. (29) needs no clamping: tight
        assert abs(bound - optimal_fault_tolerance(p, 1.0, r)) <= ATOL_EXACT_CONSTRUCTION


def test_upper_bound_reported_and_tight_for_certain_failures():
    d = design_multiple_failures(2, [1, 0, 1, 0], failures=2, sigma=2.0)
    assert d.upper_bound == pytest.approx(2.0, abs=ATOL_EXACT_CONSTRUCTION) == d.objective
    d = design_multiple_failures(2, [1, 1, 1, 1], failures=2, starts=2)
    assert d.upper_bound == pytest.approx((1 / 6) ** 0.25, abs=ATOL_EXACT_CONSTRUCTION)
    assert d.objective < d.upper_bound
    assert d.to_dict()["objective"]["upper_bound"] == d.upper_bound


def test_generator_seed_and_sigma_are_kept():
    rng = np.random.default_rng(11)
    d = design_multiple_failures(3, [0.2, 0.4, 0.1, 0.3, 0.5], failures=2, sigma=1.7,
                                 starts=3, seed=rng)
    assert d.seed is None and d.to_dict()["objective"]["seed"] is None
    J = d.jacobian
    assert np.max(np.abs(J @ J.T - 1.7**2 * np.eye(3))) <= 1e-10
    J0 = np.stack([random_isotropic(3, 5, s, rng) for s in (0.5, 2.0)])
    J1, values = optimize_isotropic_jacobians(J0, None, failures=2, objective="worst")
    for s, Jb in zip((0.5, 2.0), J1, strict=True):
        assert np.max(np.abs(Jb @ Jb.T - s**2 * np.eye(3))) <= 1e-10
    assert np.all(values >= objective_value(J0, None, 2, "worst") - 1e-12)
