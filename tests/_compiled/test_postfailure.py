"""The threaded post-failure kernels give the serial kernels' values to the last bit.

:func:`ftdesign._compiled.postfailure.evaluate` with numba's threads forced on and refused
(:func:`~ftdesign._compiled._threads.kernel_threads`), on hypothesis-generated stacks that
mix the kinds of ``tests/test_compiled.py`` (rank-deficient, near-singular, badly scaled,
zero columns, ...) in one stack, so that neighbouring Jacobians of a block differ; both
kernels (single failures by the secular equation, failure sets) and every output. Also:
the workspace analysis of the Panda on threads equals the serial route bit for bit, one
numba thread runs the serial kernels, and a worker process forked after the parent ran a
threaded kernel computes the same values instead of terminating.
"""

from __future__ import annotations

import contextlib
import multiprocessing
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

numba = pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")

from ftdesign._compiled import _threads  # noqa: E402
from ftdesign._compiled import postfailure as pf  # noqa: E402
from ftdesign._compiled._kernels import PARALLEL_BLOCK  # noqa: E402
from ftdesign.tolerances import RTOL_GRAM_REFINE  # noqa: E402
from tests.test_compiled import KINDS, failure_sets, jacobians  # noqa: E402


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
    from ftdesign.interop.examples import example_urdf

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
