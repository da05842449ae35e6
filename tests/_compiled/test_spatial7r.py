"""The compiled MINPACK ``lmder`` of the 7R problems equals MINPACK's and scipy's, bit for bit.

:func:`ftdesign._compiled.spatial7r.lmder` and its MINPACK routines reorder MINPACK's
loops but not the arithmetic of any stored number, so they reach the same
numbers as MINPACK written out plainly (``minpack_reference.lmder``, in Python): checked on
hypothesis-generated starts and weights, for 7 and 8 joints and for the nearest-weights
penalty problem. On the 7-joint exact solve they also follow :func:`scipy.optimize.leastsq`
(``lm_fit``, the route without numba) to the last bit, and end to end
``optimal_revolute_jacobian`` gives the designs of the scipy-driven run (the Section III.C
design; the equal-probability design, nearest search included). Where a Jacobian is rank
deficient (8 joints; some steps of the penalty problem) scipy >= 1.15 differs from MINPACK:
its ``qrfac`` recomputes a downdated column norm over one entry too many, which matters
once a column has all but vanished. There the plain reference is the judge.

The pieces are also checked against independent references: ``enorm`` against its
unabridged form and ``numpy.linalg.norm`` (tiny, huge and zero entries included), ``qrfac``
as a pivoted QR, ``qrsolv`` and ``lmpar`` against ``numpy.linalg.lstsq`` on the damped
least-squares problem. The comparisons with scipy assume its MINPACK was compiled without
fused multiply-adds, as the x86-64 wheels are; elsewhere they are skipped.
"""

from __future__ import annotations

import platform

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import solve_triangular

pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")

from ftdesign._compiled import spatial7r as kernels  # noqa: E402
from ftdesign._compiled import use_backend  # noqa: E402
from ftdesign.paper_data import EQ24_WEIGHTS  # noqa: E402
from ftdesign.spatial7r import design as design_module  # noqa: E402
from ftdesign.spatial7r._residual import IsotropyProblem, row_norms_from_weights  # noqa: E402
from ftdesign.spatial7r.nearest import PENALTY_SCHEDULE, _PenaltyProblem  # noqa: E402
from ftdesign.spatial7r.parameterization import linear_velocity_norms  # noqa: E402
from ftdesign.spatial7r.solver import LM_FACTOR, LM_MAX_NFEV_PER_UNKNOWN, LM_TOL, lm_fit  # noqa: E402

from . import minpack_reference  # noqa: E402

bitwise = pytest.mark.skipif(
    platform.machine().lower() not in ("x86_64", "amd64"),
    reason="scipy's MINPACK may be compiled with fused multiply-adds on this platform",
)

EPS = np.finfo(float).eps


def isotropy_case(n: int, seed: int) -> tuple[IsotropyProblem, np.ndarray, np.ndarray]:
    """A compiled isotropy problem for random weights, its norms and a random start."""
    rng = np.random.default_rng(seed)
    while True:
        w = rng.dirichlet(np.ones(n))
        try:
            s = linear_velocity_norms(row_norms_from_weights(w, n - 6))
            break
        except ValueError:
            continue
    problem = IsotropyProblem(n, int(rng.integers(n)))
    assert problem._kernels is not None
    return problem, s, rng.uniform(-np.pi, np.pi, 3 * (n - 1))


# --- enorm, qrfac, qrsolv, lmpar against references ---------------------------------


@given(st.integers(0, 40), st.integers(0, 2**32 - 1))
def test_enorm_is_minpacks_and_the_norm(size, seed):
    rng = np.random.default_rng(seed)
    scale = rng.choice([1.0, 1e-25, 1e25, 1e-300, 1e300], size=size)
    v = rng.standard_normal(size) * scale
    v[rng.random(size) < 0.1] = 0.0
    got = kernels.enorm(v)
    assert got == kernels._enorm_scaled(v)  # the fast path is the full routine, exactly
    assert got == minpack_reference.enorm(v.tolist())
    with np.errstate(over="ignore", under="ignore"):
        ref = np.linalg.norm(v)  # overflows where enorm does not
    if np.isfinite(ref) and ref > 1e-290:
        assert abs(got - ref) <= 4 * EPS * ref
    else:  # where numpy over- or underflows, the scaled sums do not
        big = np.max(np.abs(v)) if size else 0.0
        assert big <= got <= big * np.sqrt(max(size, 1)) * (1 + 4 * EPS)


@given(st.integers(1, 11), st.integers(1, 30), st.integers(0, 2**32 - 1))
def test_column_norms_equal_enorm(n, m, seed):
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, m)) * rng.choice([1.0, 1e-30, 1e30], size=(n, 1))
    out = np.empty(n)
    kernels.column_norms(a, out)
    assert np.array_equal(out, [kernels.enorm(row) for row in a])


def factored(m: int, n: int, rng: np.random.Generator):
    A = rng.standard_normal((m, n))
    a = A.T.copy()  # (n, m), the columns contiguous
    ipvt = np.empty(n, dtype=np.uintp)
    rdiag, acnorm, wa = np.empty(n), np.empty(n), np.empty(n)
    kernels.qrfac(a, ipvt, rdiag, acnorm, wa)
    return A, a, ipvt.astype(np.intp), rdiag, acnorm


@given(st.integers(1, 12), st.integers(0, 6), st.integers(0, 2**32 - 1))
def test_qrfac_is_a_pivoted_qr(n, extra, seed):
    rng = np.random.default_rng(seed)
    m = n + extra
    A, a, ipvt, rdiag, acnorm = factored(m, n, rng)
    np.testing.assert_allclose(acnorm, np.linalg.norm(A, axis=0), rtol=1e-14)
    assert sorted(ipvt) == list(range(n))
    R = np.triu(a[:, :n].T, 1) + np.diag(rdiag)
    assert np.all(np.diff(np.abs(rdiag)) <= 1e-12 * np.abs(rdiag[0]))  # non-increasing
    AP = A[:, ipvt]
    np.testing.assert_allclose(R.T @ R, AP.T @ AP, atol=1e-12 * np.abs(A).max() ** 2 * m)


def damped_reference(A, ipvt, d_diag, b):
    """min ||A x - b||^2 + ||D x||^2 by lstsq on the stacked system."""
    n = A.shape[1]
    return np.linalg.lstsq(np.vstack([A, np.diag(d_diag)]), np.concatenate([b, np.zeros(n)]),
                           rcond=None)[0]


def qr_pieces(A, a, ipvt, rdiag, b):
    """R with its diagonal put back (as lmder hands it on) and the first n of Q^T b."""
    n = A.shape[1]
    r = a.copy()
    r[np.arange(n), np.arange(n)] = rdiag
    R = np.triu(r[:, :n].T, 1) + np.diag(rdiag)
    Q = solve_triangular(R, A[:, ipvt].T, trans="T", lower=False).T  # A P = Q R
    return r, Q.T @ b


@given(st.integers(1, 10), st.integers(0, 5), st.integers(0, 2**32 - 1))
def test_qrsolv_solves_the_damped_problem(n, extra, seed):
    rng = np.random.default_rng(seed)
    m = n + extra
    A, a, ipvt, rdiag, _ = factored(m, n, rng)
    b = rng.standard_normal(m)
    d = rng.uniform(0.1, 2.0, n)
    d[rng.random(n) < 0.2] = 0.0  # rows of D that MINPACK skips
    r, qtb = qr_pieces(A, a, ipvt, rdiag, b)
    x, sdiag, wa = np.empty(n), np.empty(n), np.empty(n)
    work, vec = kernels.qrsolv_work(n)
    r_before = r.copy()
    kernels.qrsolv(r, ipvt.astype(np.uintp), d, qtb, x, sdiag, wa, work, vec)
    assert np.array_equal(r, r_before)  # R is not touched
    np.testing.assert_allclose(x, damped_reference(A, ipvt, d, b), rtol=1e-8, atol=1e-10)


@given(st.integers(1, 10), st.integers(0, 5), st.floats(1e-3, 1e2), st.integers(0, 2**32 - 1))
def test_lmpar_step_solves_the_damped_problem_for_its_parameter(n, extra, delta, seed):
    rng = np.random.default_rng(seed)
    m = n + extra
    A, a, ipvt, rdiag, acnorm = factored(m, n, rng)
    b = rng.standard_normal(m)
    r, qtb = qr_pieces(A, a, ipvt, rdiag, b)
    diag = np.where(acnorm > 0, acnorm, 1.0)
    x, sdiag, wa1, wa2 = (np.empty(n) for _ in range(4))
    work, vec = kernels.qrsolv_work(n)
    par = kernels.lmpar(r, ipvt.astype(np.uintp), diag, qtb, delta, 0.0, x, sdiag, wa1, wa2,
                        work, vec)
    assert par >= 0.0
    ref = damped_reference(A, ipvt, np.sqrt(par) * diag, b)
    np.testing.assert_allclose(x, ref, rtol=1e-7, atol=1e-9 * max(1.0, np.abs(ref).max()))
    dxnorm = np.linalg.norm(diag * x)
    if par == 0.0:
        assert dxnorm <= 1.1 * delta * (1 + 1e-12)


# --- lmder against scipy's leastsq ---------------------------------------------------


@settings(max_examples=12)
@given(st.integers(7, 8), st.integers(0, 2**32 - 1), st.integers(1, 30))
def test_isotropy_lmder_is_minpacks_bit_for_bit(n, seed, max_nfev):
    problem, s, x0 = isotropy_case(n, seed)
    ref_x, ref_f, _ = minpack_reference.lmder(
        lambda x: problem.residual(np.array(x), s).tolist(),
        lambda x: problem.jacobian_angles(np.array(x), s).tolist(), x0.tolist(), LM_TOL,
        max_nfev, LM_FACTOR)
    x, f = problem.fit(x0, s, LM_TOL, max_nfev, LM_FACTOR)
    assert np.array_equal(x, ref_x) and np.array_equal(f, ref_f)


@settings(max_examples=6)
@given(st.integers(0, 2**32 - 1), st.integers(1, 25))
def test_penalty_lmder_is_minpacks_bit_for_bit(seed, max_nfev):
    rng = np.random.default_rng(seed)
    prob = _PenaltyProblem(rng.dirichlet(np.ones(7)), int(rng.integers(7)))
    y = np.concatenate([rng.uniform(-np.pi, np.pi, prob.nx), rng.normal(scale=0.05, size=6)])
    mu = PENALTY_SCHEDULE[int(rng.integers(len(PENALTY_SCHEDULE)))]
    ref = minpack_reference.lmder(lambda v: prob.residual(np.array(v), mu).tolist(),
                                  lambda v: prob.jacobian(np.array(v), mu).tolist(),
                                  y.tolist(), LM_TOL, max_nfev, LM_FACTOR)[0]
    assert np.array_equal(prob.fit(y, mu, max_nfev), ref)


@bitwise
@given(st.integers(0, 2**32 - 1))
def test_isotropy_lmder_is_scipys_bit_for_bit(seed):
    problem, s, x0 = isotropy_case(7, seed)
    max_nfev = LM_MAX_NFEV_PER_UNKNOWN * x0.size
    ref_x, ref_f = lm_fit(problem.residual, problem.jacobian_angles, x0, (s,), max_nfev)
    x, f = problem.fit(x0, s, LM_TOL, max_nfev, LM_FACTOR)
    assert np.array_equal(x, ref_x) and np.array_equal(f, ref_f)


def test_lmder_returns_minpacks_counts_and_stops_at_maxfev():
    problem, s, x0 = isotropy_case(7, 3)
    fvec = np.empty(21)
    for maxfev in (1, 5, 40):
        x = x0.copy()
        info, nfev, njev = kernels.fit_isotropy(x, s, *problem._consts, LM_TOL, maxfev,
                                                LM_FACTOR, fvec)
        assert 1 <= info <= 8 and nfev <= maxfev + 1 and njev >= 1
        np.testing.assert_array_equal(fvec, problem.residual(x, s))  # the end point's
    assert info != 5 or nfev >= 40


def test_penalty_kernels_are_the_reference_route():
    rng = np.random.default_rng(11)
    for _ in range(20):
        w = rng.dirichlet(np.ones(7))
        gauge = int(rng.integers(7))
        fast = _PenaltyProblem(w, gauge)
        with use_backend("numpy"):
            ref = _PenaltyProblem(w, gauge)
        y = np.concatenate([rng.uniform(-np.pi, np.pi, fast.nx), rng.normal(scale=0.1, size=6)])
        for mu in (1e-2, 0.0):
            np.testing.assert_allclose(fast.residual(y, mu), ref.residual(y, mu), rtol=0,
                                       atol=1e-14)
            J0 = ref.jacobian(y, mu)
            np.testing.assert_allclose(fast.jacobian(y, mu), J0, rtol=0,
                                       atol=1e-14 * max(1.0, np.abs(J0).max()))


# --- end to end: the designs of the compiled and the scipy-driven runs -------------


def scipy_driven(monkeypatch):
    """Make the compiled problems run scipy's lmder on their compiled residuals."""
    def iso_fit(self, x0, v_norms, tol, max_nfev, factor):
        return lm_fit(self.residual, self.jacobian_angles, x0, (v_norms,), max_nfev)

    def pen_fit(self, y, mu, max_nfev):
        return lm_fit(self.residual, self.jacobian, y, (mu,), max_nfev)[0]

    monkeypatch.setattr(IsotropyProblem, "fit", iso_fit)
    monkeypatch.setattr(_PenaltyProblem, "fit", pen_fit)


@bitwise
@pytest.mark.parametrize("weights, kwargs", [
    (EQ24_WEIGHTS, {}),  # Section III.C: exact after 72 starts
    (np.ones(7), {"starts": 24, "nearest_starts": 3}),  # no exact start, then nearest search
])
def test_designs_equal_the_scipy_driven_run(monkeypatch, weights, kwargs):
    fast = design_module.optimal_revolute_jacobian(weights, seed=0, **kwargs)
    with monkeypatch.context() as mp:
        scipy_driven(mp)
        ref = design_module.optimal_revolute_jacobian(weights, seed=0, **kwargs)
    assert (fast.exact, fast.starts, fast.solution.best_start) == (
        ref.exact, ref.starts, ref.solution.best_start)
    assert np.array_equal(fast.jacobian, ref.jacobian)
    assert np.array_equal(fast.weights, ref.weights) and fast.distance == ref.distance


@given(st.integers(7, 8), st.integers(0, 7), st.integers(0, 2**32 - 1))
def test_spatial7r_kernels_equal_the_numpy_reference(n, gauge, seed):
    from ftdesign.spatial7r._residual import IsotropyProblem

    gauge = gauge % n
    rng = np.random.default_rng(seed)
    fast = IsotropyProblem(n, gauge)
    with use_backend("numpy"):
        ref = IsotropyProblem(n, gauge)
    assert fast._kernels is not None and ref._kernels is None
    x = rng.uniform(-np.pi, np.pi, 3 * (n - 1))
    v = rng.uniform(0.0, 1.5, n)
    v[rng.integers(n)] = 0.0  # a joint without linear part
    for name in ("residual", "jacobian_angles", "jacobian_norms"):
        np.testing.assert_allclose(getattr(fast, name)(x, v), getattr(ref, name)(x, v),
                                   rtol=0, atol=1e-14)


@given(st.integers(0, 2**32 - 1))
def test_penalty_norms_kernel_equals_the_numpy_reference(seed):
    from ftdesign.spatial7r.nearest import _PenaltyProblem

    rng = np.random.default_rng(seed)
    w = rng.dirichlet(np.ones(7))
    z = rng.normal(scale=0.1, size=6)
    fast = _PenaltyProblem(w, int(rng.integers(7)))
    with use_backend("numpy"):
        ref = _PenaltyProblem(w, fast.iso.gauge)
    (s, ds), (s0, ds0) = fast.norms(z), ref.norms(z)
    # a small norm of entries of order one carries their rounding (seed 432: 47 eps)
    np.testing.assert_allclose(s, s0, rtol=1e-14,
                               atol=64 * np.finfo(float).eps * max(1.0, np.abs(s0).max()))
    np.testing.assert_allclose(ds, ds0, rtol=0, atol=1e-13 * max(1.0, np.abs(ds0).max()))
