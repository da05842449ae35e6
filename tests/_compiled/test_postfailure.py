"""The compiled (numba) post-failure kernels: against SVD references, and on threads.

Every value the kernels return is compared with ``numpy.linalg.svd`` of the reduced
Jacobian, on hypothesis-generated stacks that include rank-deficient, near-singular, badly
scaled, repeated-column and integer (repeated-eigenvalue) Jacobians. The tolerance is
``1e-10`` relative plus the SVD's own absolute accuracy, a few ``eps * sigma_1(J)``: below
that level no reference can tell two answers apart.

The threaded kernels give the serial kernels' values to the last bit:
:func:`ftdesign._compiled.postfailure.evaluate` with numba's threads forced on and refused
(:func:`~ftdesign._compiled._threads.kernel_threads`), on stacks that mix those kinds in
one stack, so that neighbouring Jacobians of a block differ; both kernels (single failures
by the secular equation, failure sets) and every output. Also: the analysis of the Panda's
configurations on threads equals the serial route bit for bit, one numba thread runs the
serial kernels, and a worker process forked after the parent ran a threaded kernel
computes the same values instead of terminating.
"""

from __future__ import annotations

import contextlib
import itertools
import multiprocessing
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

numba = pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")

from ftdesign._compiled import _kernels as kernels  # noqa: E402
from ftdesign._compiled import _threads  # noqa: E402
from ftdesign._compiled import postfailure as pf  # noqa: E402
from ftdesign._compiled._kernels import PARALLEL_BLOCK  # noqa: E402
from ftdesign.tolerances import RTOL_GRAM_REFINE  # noqa: E402

RTOL = 1e-10
EPS = np.finfo(float).eps


def failure_sets(n: int, k: int) -> np.ndarray:
    return np.array(list(itertools.combinations(range(n), k)), dtype=np.intp)


def svd_reference(J: np.ndarray, sets: np.ndarray) -> np.ndarray:
    """Descending singular values of every reduced Jacobian, one SVD each, zero-padded."""
    B, m, n = J.shape
    out = np.zeros((B, len(sets), m))
    for b in range(B):
        for j, S in enumerate(sets):
            sv = np.linalg.svd(np.delete(J[b], S, axis=1), compute_uv=False)
            out[b, j, : len(sv)] = sv
    return out


def assert_close(got: np.ndarray, ref: np.ndarray, J: np.ndarray) -> None:
    sigma_1 = np.linalg.svd(J, compute_uv=False)[:, 0]
    atol = 8 * EPS * J.shape[-1] * sigma_1.reshape((-1,) + (1,) * (ref.ndim - 1))
    err = np.abs(got - ref) - RTOL * np.abs(ref) - atol
    assert np.all(err <= 0), f"worst excess {err.max():.3g} at {np.unravel_index(err.argmax(), err.shape)}"


KINDS = ("gaussian", "rank_deficient", "near_singular", "clustered", "scaled_rows", "scaled_columns",
         "repeated_column", "zero_column", "integers", "isotropic", "huge", "tiny")


def jacobians(kind: str, B: int, m: int, n: int, rng: np.random.Generator) -> np.ndarray:
    J = rng.standard_normal((B, m, n))
    if kind == "rank_deficient":
        r = max(1, m - 1 - int(rng.integers(0, 2)))
        J = rng.standard_normal((B, m, r)) @ rng.standard_normal((B, r, n))
    elif kind == "near_singular":
        U, _, Vt = np.linalg.svd(J, full_matrices=False)
        J = U @ (np.geomspace(1.0, 10.0 ** rng.uniform(-9, -2), m)[:, None] * Vt)
    elif kind == "clustered":  # the two smallest singular values close and small
        U, _, Vt = np.linalg.svd(J, full_matrices=False)
        sv = np.geomspace(1.0, 1e-3, m)
        sv[-1] = sv[-2] * (1 + 10.0 ** rng.uniform(-12, -2)) if m > 1 else sv[-1]
        J = U @ (sv[:, None] * Vt)
    elif kind == "scaled_rows":
        J *= 10.0 ** rng.uniform(-150, 150, (B, m, 1))
    elif kind == "scaled_columns":
        J *= 10.0 ** rng.uniform(-8, 8, (B, 1, n))
    elif kind == "repeated_column":
        J[:, :, -1] = J[:, :, 0]
    elif kind == "zero_column":
        J[:, :, int(rng.integers(n))] = 0.0
    elif kind == "integers":
        J = rng.integers(-1, 2, (B, m, n)).astype(float)
    elif kind == "isotropic":
        Q = np.linalg.qr(rng.standard_normal((B, n, n)))[0]
        J = np.swapaxes(Q[:, :, :m], -1, -2) * 3.0
    elif kind == "huge":
        J *= 1e300
    elif kind == "tiny":
        J *= 1e-300
    return np.ascontiguousarray(J)


@st.composite
def stacks(draw):
    m = draw(st.integers(1, 6))
    n = m + draw(st.integers(1, 3))
    k = draw(st.integers(1, n - m))
    kind = draw(st.sampled_from(KINDS))
    seed = draw(st.integers(0, 2**32 - 1))
    J = jacobians(kind, 6, m, n, np.random.default_rng(seed))
    return J, failure_sets(n, k)


@given(stacks())
def test_all_values_match_svd(case):
    J, sets = case
    sv, vals = pf.evaluate(J, sets, RTOL_GRAM_REFINE, all_values=True, singular_values=True)
    assert_close(vals, svd_reference(J, sets), J)
    assert_close(sv, np.linalg.svd(J, compute_uv=False), J)


@given(stacks())
def test_sigma_min_matches_svd_and_all_values(case):
    J, sets = case
    _, smin = pf.evaluate(J, sets, RTOL_GRAM_REFINE, all_values=False)
    ref = svd_reference(J, sets)[..., -1]
    assert_close(smin, ref, J)
    _, vals = pf.evaluate(J, sets, RTOL_GRAM_REFINE, all_values=True)
    assert_close(smin, vals[..., -1], J)


@given(stacks())
def test_matches_the_numpy_route(case):
    from ftdesign.measures import _post_failure_sv_flat

    J, sets = case
    _, vals = pf.evaluate(J, sets, RTOL_GRAM_REFINE, all_values=True)
    assert_close(vals, _post_failure_sv_flat(J, sets)[..., ::-1], J)


@pytest.mark.parametrize("k", [1, 2])
def test_single_failures_by_the_secular_route_and_by_sets_agree(k):
    # k = 1 in the lexicographic order takes the secular route; any other order (or k = 2)
    # the per-set route: both must give the same values.
    rng = np.random.default_rng(3)
    J = jacobians("gaussian", 200, 3, 7, rng)
    sets = failure_sets(7, k)
    _, a = pf.evaluate(J, sets, RTOL_GRAM_REFINE, all_values=True)
    _, b = pf.evaluate(J, sets[::-1].copy(), RTOL_GRAM_REFINE, all_values=True)
    assert_close(a, b[:, ::-1], J)


def test_scaling_by_powers_of_two_is_exact_and_other_scales_relative():
    rng = np.random.default_rng(4)
    J = jacobians("gaussian", 50, 6, 7, rng)
    sets = failure_sets(7, 1)
    sv, v = pf.evaluate(J, sets, RTOL_GRAM_REFINE, singular_values=True)
    for c in (2.0**-900, 2.0**700):
        sv_c, v_c = pf.evaluate(c * J, sets, RTOL_GRAM_REFINE, singular_values=True)
        np.testing.assert_array_equal(v_c, c * v)
        np.testing.assert_array_equal(sv_c, c * sv)
    for c in (3e-290, 1 / 3, 7e290):
        _, v_c = pf.evaluate(c * J, sets, RTOL_GRAM_REFINE)
        assert_close(v_c, c * v, c * J)


def test_zero_and_rank_one_jacobians():
    J = np.zeros((2, 2, 4))
    J[1, 0, 0] = 5.0
    sv, v = pf.evaluate(J, failure_sets(4, 1), RTOL_GRAM_REFINE, singular_values=True)
    np.testing.assert_array_equal(sv, [[0.0, 0.0], [5.0, 0.0]])
    np.testing.assert_array_equal(v[0], 0.0)
    np.testing.assert_array_equal(v[1], [[0.0, 0.0], [5.0, 0.0], [5.0, 0.0], [5.0, 0.0]])


def test_refined_values_are_the_svd_values_themselves():
    # rank 4 in 5 x 7: every post-failure sigma_min is (numerically) zero and comes from SVD
    rng = np.random.default_rng(5)
    J = rng.standard_normal((20, 5, 4)) @ rng.standard_normal((20, 4, 7))
    sets = failure_sets(7, 1)
    _, smin = pf.evaluate(J, sets, RTOL_GRAM_REFINE, all_values=False)
    np.testing.assert_array_equal(smin, svd_reference(J, sets)[..., -1])


@pytest.mark.parametrize("kind", ["gaussian", "diagonal", "zero", "repeated"])
def test_eigh_kernel(kind):
    rng = np.random.default_rng(6)
    for m in range(1, 7):
        X = rng.standard_normal((m, m + 1))
        A = X @ X.T
        if kind == "diagonal":
            A = np.diag(rng.integers(0, 3, m).astype(float))
        elif kind == "zero":
            A = np.zeros((m, m))
        elif kind == "repeated":
            Q = np.linalg.qr(rng.standard_normal((m, m)))[0]
            A = Q @ np.diag(np.repeat([1.0, 2.0], m)[:m]) @ Q.T
        V, d, e = np.empty((m, m)), np.empty(m), np.empty(m)
        kernels.eigh(A.copy(), V, d, e)
        scale = max(np.linalg.norm(A), 1e-300)
        assert np.all(np.diff(d) >= 0)
        np.testing.assert_allclose(d, np.linalg.eigvalsh(A), atol=8 * EPS * scale)
        np.testing.assert_allclose(V.T @ V, np.eye(m), atol=16 * EPS)
        np.testing.assert_allclose(A @ V, V * d, atol=16 * EPS * scale)



@contextlib.contextmanager
def threads(on: bool) -> Iterator[None]:
    """Force the threaded kernels (any batch) or refuse them, for the block."""
    old = _threads.PARALLEL_MIN_BATCH
    _threads.PARALLEL_MIN_BATCH = 1 if on else 10**12
    try:
        if on:
            with _threads.kernel_threads(1) as parallel:
                assert parallel
        yield
    finally:
        _threads.PARALLEL_MIN_BATCH = old


def evaluate_both(J, sets, all_values, singular_values):
    runs = []
    for on in (False, True):
        with threads(on):
            runs.append(pf.evaluate(J, sets, RTOL_GRAM_REFINE, all_values=all_values,
                                    singular_values=singular_values))
    return runs


def assert_bitwise(serial, threaded) -> None:
    for a, b in zip(serial, threaded, strict=True):
        if a is None:
            assert b is None
            continue
        assert a.dtype == b.dtype and a.shape == b.shape
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64))  # signed zeros too


@st.composite
def mixed_stacks(draw):
    """A stack of Jacobians of several kinds, shuffled, spanning several blocks."""
    m = draw(st.integers(1, 6))
    n = m + draw(st.integers(1, 3))
    k = draw(st.integers(1, n - m))
    kinds = draw(st.lists(st.sampled_from(KINDS), min_size=1, max_size=4))
    seed = draw(st.integers(0, 2**32 - 1))
    B = draw(st.sampled_from([1, PARALLEL_BLOCK - 1, 2 * PARALLEL_BLOCK + 37]))
    rng = np.random.default_rng(seed)
    per_kind = -(-B // len(kinds))
    J = np.concatenate([jacobians(kind, per_kind, m, n, rng) for kind in kinds])
    return np.ascontiguousarray(J[rng.permutation(len(J))[:B]]), failure_sets(n, k)


@given(mixed_stacks(), st.booleans(), st.booleans())
def test_threaded_kernels_equal_the_serial_kernels_bit_for_bit(case, all_values,
                                                               singular_values):
    J, sets = case
    serial, threaded = evaluate_both(J, sets, all_values, singular_values)
    assert_bitwise(serial, threaded)


@pytest.mark.parametrize("m", [3, 6])
@pytest.mark.parametrize("k", [1, 2])
def test_both_routes_on_robot_sized_stacks(m, k):
    # m = 3, sigma_min: the characteristic polynomial (failure-set kernel, also for k = 1);
    # m = 6, k = 1: the secular equation
    rng = np.random.default_rng(10 * m + k)
    J = np.concatenate([jacobians(kind, 700, m, 7, rng) for kind in
                        ("gaussian", "rank_deficient", "near_singular", "scaled_columns")])
    sets = failure_sets(7, k)
    for all_values in (False, True):
        serial, threaded = evaluate_both(J, sets, all_values, True)
        assert_bitwise(serial, threaded)


def test_panda_analysis_on_threads_equals_the_serial_route_bit_for_bit():
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign.analysis import analyze_configurations, sample_configurations
    from ftdesign.interop import load_urdf
    from tests._extras import example_urdf

    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    q = sample_configurations(chain, 2 * _threads.PARALLEL_MIN_BATCH + 5, 1)
    p = np.array([0.05, 0.1, 0.02, 0.2, 0.08, 0.03, 0.12])
    for task, k in (("full", 1), ("position", 1), ("position", 2)):
        runs = []
        for on in (False, True):
            with threads(on):
                runs.append(analyze_configurations(chain, q, task=task, probabilities=p,
                                                   failures=k, backend="numba"))
        serial, threaded = runs
        for name in ("post_failure_sigma_min", "singular_values", "fault_tolerance",
                     "worst_case", "bound"):
            assert_bitwise([getattr(serial.analysis, name)], [getattr(threaded.analysis, name)])
        assert_bitwise([serial.poses], [threaded.poses])


def test_one_numba_thread_runs_the_serial_kernels():
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        with _threads.kernel_threads(_threads.PARALLEL_MIN_BATCH) as parallel:
            assert not parallel
    finally:
        numba.set_num_threads(before)
    if before > 1:
        with _threads.kernel_threads(_threads.PARALLEL_MIN_BATCH) as parallel:
            assert parallel


def _worker_values(seed: int) -> tuple[bool, np.ndarray, np.ndarray]:
    J = jacobians("gaussian", 2 * _threads.PARALLEL_MIN_BATCH, 6, 7,
                  np.random.default_rng(seed))
    with _threads.kernel_threads(len(J)) as parallel:
        pass
    sv, vals = pf.evaluate(J, failure_sets(7, 1), RTOL_GRAM_REFINE, singular_values=True)
    _, smin = pf.evaluate(J[:, :3], failure_sets(7, 2), RTOL_GRAM_REFINE, all_values=False)
    return parallel, np.concatenate([sv[:, None], vals], axis=1), smin


def test_forked_worker_after_threaded_kernels_runs_serially():
    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork start method")
    if numba.get_num_threads() < 2:
        pytest.skip("one numba thread: nothing runs on threads")
    here = _worker_values(12)  # the threaded kernels ran in this process
    assert here[0]
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as ex:
        there = ex.submit(_worker_values, 12).result(timeout=120)
    assert not there[0]
    for a, b in zip(here[1:], there[1:], strict=True):
        assert np.array_equal(a, b)
