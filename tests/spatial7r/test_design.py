"""Spatial 7R design (Section III.C): parameterization, solver, nearest weights, alignment."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign.measures import post_failure_sigma_min
from ftdesign.paper_data import EQ24_JACOBIAN, EQ24_WEIGHTS, SIGMA_7R
from ftdesign.spatial7r import (
    ATOL_EXACT_7R,
    angles_from_columns,
    columns_from_angles,
    isotropy_defect,
    linear_velocity_norms,
    nearest_realizable,
    revolute_defect,
    solve_revolute_isotropic,
    spatial_sigma,
)
from ftdesign.spatial7r._residual import IsotropyProblem
from ftdesign.spatial7r.alignment import align_jacobians
from ftdesign.spatial7r.design import optimal_revolute_jacobian
from ftdesign.spatial7r.nearest import closest_exact_design, regauge
from ftdesign.spatial7r.parameterization import column_derivatives

W_EASY = np.array([1, 2, 3, 4, 5, 6, 7.0])  # solved exactly by seed 0 in a few starts


@pytest.fixture(scope="module")
def easy():
    return solve_revolute_isotropic(W_EASY, seed=0)


@pytest.fixture(scope="module")
def equal():
    return optimal_revolute_jacobian(np.ones(7), seed=0, starts=6, nearest_starts=1)


# --- closed forms -------------------------------------------------------------------------

def test_sigma_is_sqrt_n_over_3():
    assert spatial_sigma(7) == pytest.approx(SIGMA_7R, abs=1e-15)
    assert spatial_sigma(9) == pytest.approx(np.sqrt(3.0), abs=1e-15)


def test_eq23_closed_form():
    w = EQ24_WEIGHTS / np.linalg.norm(EQ24_WEIGHTS)
    expected = np.sqrt(4 / 3 - 7 * EQ24_WEIGHTS**2 / (3 * np.sum(EQ24_WEIGHTS**2)))
    assert np.max(np.abs(linear_velocity_norms(w) - expected)) < 1e-14


def test_eq22_columns_are_revolute_and_invertible():
    rng = np.random.default_rng(3)
    th = rng.uniform(-1.4, 1.4, size=(7, 3))
    s = rng.uniform(0.2, 1.5, size=7)
    J = columns_from_angles(th, s)
    assert revolute_defect(J) < 1e-15
    assert np.max(np.abs(np.linalg.norm(J[:3], axis=0) - s)) < 1e-14
    th2, s2 = angles_from_columns(J)
    assert np.max(np.abs(columns_from_angles(th2, s2) - J)) < 1e-14


def test_column_derivatives_finite_differences():
    rng = np.random.default_rng(4)
    th, s, h = rng.normal(size=(7, 3)), rng.uniform(0.5, 1.2, 7), 1e-6
    D = column_derivatives(th, s)
    for k in range(3):
        e = np.zeros((7, 3))
        e[:, k] = h
        fd = (columns_from_angles(th + e, s) - columns_from_angles(th - e, s)) / (2 * h)
        assert np.max(np.abs(D[:, k, :].T - fd)) < 1e-9


def test_residual_jacobians_finite_differences():
    rng = np.random.default_rng(1)
    p = IsotropyProblem(7, 2)
    s, x, h = rng.uniform(0.5, 1.0, 7), rng.normal(size=18), 1e-6
    fd = np.array([(p.residual(x + h * e, s) - p.residual(x - h * e, s)) / (2 * h)
                   for e in np.eye(18)]).T
    assert np.max(np.abs(p.jacobian_angles(x, s) - fd)) < 1e-8
    fd = np.array([(p.residual(x, s + h * e) - p.residual(x, s - h * e)) / (2 * h)
                   for e in np.eye(7)]).T
    assert np.max(np.abs(p.jacobian_norms(x, s) - fd)) < 1e-8


def test_three_identities_make_the_system_square():
    """Traces of the v, omega and v-omega blocks of R vanish on the parameterization."""
    rng = np.random.default_rng(2)
    p = IsotropyProblem(7, 0)
    s = linear_velocity_norms(EQ24_WEIGHTS / np.linalg.norm(EQ24_WEIGHTS))
    x = rng.normal(size=18)
    J = columns_from_angles(p.angles(x), s)
    R = J @ J.T / (7 / 3) - np.eye(6)
    assert abs(np.trace(R[:3, :3])) < 1e-13
    assert abs(np.trace(R[3:, 3:])) < 1e-13
    assert abs(np.trace(R[:3, 3:])) < 1e-13
    assert np.linalg.matrix_rank(p.jacobian_angles(x, s), tol=1e-9) == 18


# --- the solver -----------------------------------------------------------------------------

def test_exact_solution_is_optimal(easy):
    J = easy.jacobian
    w = W_EASY / W_EASY.sum()
    assert easy.exact and easy.residual <= ATOL_EXACT_7R
    assert np.max(np.abs(np.linalg.svd(J, compute_uv=False) - SIGMA_7R)) < 1e-9
    assert revolute_defect(J) < 1e-9
    _, _, vt = np.linalg.svd(J)
    assert np.all(vt[-1] * np.sign(vt[-1].sum()) > 0)  # positive null vector
    assert np.max(np.abs(np.abs(vt[-1]) - w / np.linalg.norm(w))) < 1e-9
    assert np.max(np.abs(easy.weights - w)) < 1e-9
    # eq. (15): post-failure sigma_min = sigma w_i / ||w||
    assert np.max(np.abs(post_failure_sigma_min(J) - SIGMA_7R * w / np.linalg.norm(w))) < 1e-9


def test_solver_is_deterministic(easy):
    again = solve_revolute_isotropic(W_EASY, seed=0)
    assert np.array_equal(again.jacobian, easy.jacobian) and again.starts == easy.starts


def test_progress_callback_is_called():
    calls = []
    solve_revolute_isotropic(W_EASY, seed=0, starts=3, progress=lambda d, t: calls.append((d, t)))
    assert calls and calls[-1][0] <= 3 and all(t == 3 for _, t in calls)


def test_solver_more_joints_than_seven():
    s = solve_revolute_isotropic(np.ones(8), seed=0, starts=8)
    assert s.exact
    assert np.max(np.abs(np.linalg.svd(s.jacobian, compute_uv=False) - np.sqrt(8 / 3))) < 1e-9
    assert np.max(np.abs(s.row_norms - np.sqrt(2 / 8))) < 1e-9


def test_norm_bound_violation_is_not_exact():
    s = solve_revolute_isotropic([10, 1, 1, 1, 1, 1, 1], seed=0, starts=2)
    assert not s.exact and s.starts == 0


def test_eq24_weights_exact_from_eq24_branch():
    """Section III.C: the printed weights admit an exact design (from eq. 24's angles)."""
    d = optimal_revolute_jacobian(EQ24_WEIGHTS, starts=0, initial=[EQ24_JACOBIAN])
    assert d.exact and d.residual <= ATOL_EXACT_7R
    assert np.max(np.abs(d.weights - EQ24_WEIGHTS)) < 0.01  # acceptance bound


def test_closest_exact_design_matches_eq24_to_rounding():
    c = closest_exact_design(EQ24_JACOBIAN)
    assert c.exact
    a = align_jacobians(c.jacobian, EQ24_JACOBIAN)
    assert a.max_abs_gap < 0.01  # two-digit entries: one unit in the last digit
    assert np.max(np.abs(c.weights - EQ24_WEIGHTS)) <= 0.005  # rounds to the printed w


def test_equal_probabilities_not_exact(equal):
    """Section III.C: no optimal 7R Jacobian for equal probabilities was found."""
    assert not equal.exact
    assert equal.target_residual > 1e-3
    assert equal.residual <= ATOL_EXACT_7R  # the returned design is exact for its weights
    assert 0.08 < equal.distance < 0.09
    J = equal.jacobian
    assert np.max(np.abs(J @ J.T - 7 / 3 * np.eye(6))) < 1e-9
    _, _, vt = np.linalg.svd(J)
    nv = np.abs(vt[-1])
    assert np.max(np.abs(nv / nv.sum() - equal.weights)) < 1e-9


def test_nearest_of_realizable_is_itself_or_farther(easy):
    r = nearest_realizable(W_EASY, seed=0, starts=1, initial=[easy.jacobian])
    assert r.solution.exact and r.distance < 1e-6


# --- alignment ------------------------------------------------------------------------------

@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_alignment_recovers_rotation_and_signs(seed):
    rng = np.random.default_rng(seed)
    J = columns_from_angles(rng.normal(size=(7, 3)), rng.uniform(0.3, 1, 7))
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    signs = rng.choice([-1.0, 1.0], 7)
    ref = np.vstack([q @ J[:3], q @ J[3:]]) * signs
    a = align_jacobians(J, ref)
    assert a.max_abs_gap < 1e-12


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_defect_invariant_under_rotation_and_signs(seed):
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    J = EQ24_JACOBIAN
    nu = np.abs(np.linalg.svd(J)[2][-1])
    J2 = np.vstack([q @ J[:3], q @ J[3:]]) * rng.choice([-1.0, 1.0], 7)
    assert isotropy_defect(J2, nu) == pytest.approx(isotropy_defect(J, nu), abs=1e-12)


def test_regauge_puts_gauge_joint_on_z():
    rng = np.random.default_rng(0)
    J = columns_from_angles(rng.normal(size=(7, 3)), rng.uniform(0.3, 1, 7))
    th, s = regauge(J, 3)
    G = columns_from_angles(th, s)
    assert np.allclose(G[3:, 3], [0, 0, 1], atol=1e-12)
    assert abs(G[1, 3]) < 1e-12 and abs(G[2, 3]) < 1e-12


# --- independent oracle: roboticstoolbox --------------------------------------------------

def test_realized_robot_matches_rtb(easy):
    pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    from ftdesign.interop import to_rtb
    from ftdesign.realize import realize_spatial

    d = realize_spatial(easy.jacobian)
    rtb = to_rtb(d)
    J0 = rtb.jacob0(np.asarray(d.q))
    assert np.max(np.abs(J0 - easy.jacobian)) < 1e-9


def test_realized_robot_matches_pinocchio_via_urdf(easy):
    pin = pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign.interop import urdf_string
    from ftdesign.realize import realize_spatial

    d = realize_spatial(easy.jacobian)
    model = pin.buildModelFromXML(urdf_string(d))
    data = model.createData()
    q = np.asarray(d.q)
    qp = np.ravel(np.column_stack([np.cos(q), np.sin(q)])) if model.nq == 2 * q.size else q
    fid = model.getFrameId("tool")
    pin.computeJointJacobians(model, data, qp)
    pin.updateFramePlacements(model, data)
    J = np.asarray(pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    assert np.max(np.abs(J - easy.jacobian)) < 1e-9


# --- errors ---------------------------------------------------------------------------------

@pytest.mark.parametrize("bad, match", [
    ([1, 1, 1, 1, 1, 1], "at least 7"),
    ([1, -1, 1, 1, 1, 1, 1], "non-negative"),
    ([0, 0, 0, 0, 0, 0, 0], "not all zero"),
])
def test_solver_rejects_bad_weights(bad, match):
    with pytest.raises(ValueError, match=match):
        solve_revolute_isotropic(bad)


def test_solver_rejects_bad_starts():
    with pytest.raises(ValueError, match="starts must be a positive integer"):
        solve_revolute_isotropic(np.ones(7), starts=0)
    with pytest.raises(ValueError, match="starts must be a positive integer"):
        nearest_realizable(np.ones(7), starts=0)


def test_linear_velocity_norm_bound():
    with pytest.raises(ValueError, match="nu_i\\^2 <= 1 - 3/n"):
        linear_velocity_norms([0.9, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1])


def test_spatial_sigma_errors():
    with pytest.raises(ValueError, match="exceed the task dimension 6"):
        spatial_sigma(6)
    with pytest.raises(TypeError, match="integer number of joints"):
        spatial_sigma(7.0)


def test_alignment_shape_error():
    with pytest.raises(ValueError, match="shape \\(6, n\\)"):
        align_jacobians(np.zeros((6, 7)), np.zeros((6, 6)))


def test_closest_shape_error():
    with pytest.raises(ValueError, match="reference must have shape"):
        closest_exact_design(np.zeros((3, 7)))


# --- structure of the realizable set --------------------------------------------------------

def _gauge_state(J, w):
    from ftdesign.spatial7r.nearest import _PenaltyProblem

    prob = _PenaltyProblem(w, int(np.argmin(w)))
    th, _ = regauge(J, prob.iso.gauge)
    return prob, th[prob.iso.free].ravel()


def test_interior_solution_is_regular_and_persists(easy):
    """Square system: rank 18 at a solution, so nearby weights stay realizable (IFT)."""
    from ftdesign.spatial7r.solver import solve_angles

    w = easy.weights_target
    prob, x = _gauge_state(easy.jacobian, w)
    s, _ = prob.norms(np.zeros(6))
    sv = np.linalg.svd(prob.iso.jacobian_angles(x, s), compute_uv=False)
    assert sv[17] > 1e-4 * sv[0]  # full column rank 18 (the 21 rows hold 3 identities)
    rng = np.random.default_rng(0)
    for _ in range(3):
        d = prob.P @ rng.normal(size=6)
        w2 = w + 1e-3 * d / np.linalg.norm(d)
        nu2 = w2 / np.linalg.norm(w2)
        s2 = linear_velocity_norms(nu2)
        x2, res = solve_angles(prob.iso, x, s2)
        assert res <= ATOL_EXACT_7R


def test_equal_weights_nearest_point_is_a_fold_and_kkt(equal):
    """The nearest realizable point lies on a fold (rank 17) and w' - w is normal to it."""
    w = np.full(7, 1 / 7)
    prob, x = _gauge_state(equal.jacobian, w)
    z = prob.P.T @ (equal.weights - w)
    s, ds = prob.norms(z)
    Ax = prob.iso.jacobian_angles(x, s)
    Az = prob.iso.jacobian_norms(x, s) @ ds
    U, sv, _ = np.linalg.svd(Ax)
    assert sv[16] > 1e-3 * sv[0] and sv[17] < 1e-5 * sv[0]  # a fold: rank 17
    L = U[:, 17:]  # left null space: 3 identities + the fold
    normals = L.T @ Az
    nsv = np.linalg.svd(normals, compute_uv=False)
    assert nsv[1] < 1e-6 * nsv[0]  # one boundary normal
    normal = np.linalg.svd(normals)[2][0]
    cos = abs(normal @ z) / np.linalg.norm(z)
    assert cos > 0.999  # first-order optimality of the nearest point
