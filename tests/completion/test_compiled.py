"""The compiled task-completion kernels decide as the numpy route does."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ftdesign.completion import check_tracking
from ftdesign.completion.plan import _best_paths, _neighbours
from ftdesign.completion.planar import prefailure_samples, track_after_lock

pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")


def _case(seed, n, step_deg, limited):
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(0.3, 1.0, n)
    lim = (np.radians(np.tile([-150.0, 160.0], (n, 1))) if limited
           else np.tile([-np.inf, np.inf], (n, 1)))
    K = 30
    th = rng.uniform(-np.pi, np.pi) + np.linspace(0, rng.uniform(0.5, 2.5), K)
    X = rng.uniform(0.3, 0.6) * lengths.sum() * np.stack([np.cos(th), np.sin(th)], axis=1)
    t = check_tracking(lengths, physical_limits=lim, max_step=np.radians(step_deg),
                       samples=36 if n == 3 else 64, locked_samples=12)
    return t, X


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([3, 4]), st.sampled_from([6.0, 15.0, 180.0]),
       st.booleans(), st.sampled_from([None, 1, 5]))
def test_post_lock_search_compiled_equals_numpy(seed, n, step_deg, limited, horizon):
    t, X = _case(seed, n, step_deg, limited)
    rng = np.random.default_rng(seed)
    qs, ks = [], []
    for k in rng.choice(len(X) - 1, 6, replace=False):
        q, ok = prefailure_samples(t, X[k])
        qs.append(q[ok][:20])
        ks += [int(k)] * len(qs[-1])
    q0, ks = np.vstack(qs), np.array(ks)
    for i in range(n):
        a = track_after_lock(t, X, i, q0, ks, horizon=horizon, backend="numba")
        b = track_after_lock(t, X, i, q0, ks, horizon=horizon, backend="numpy")
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([5.0, 20.0]), st.booleans())
def test_layered_paths_compiled_equal_numpy(seed, step_deg, reverse):
    t, X = _case(seed, 3, step_deg, True)
    pairs = [prefailure_samples(t, x) for x in X]
    samples = np.stack([p[0] for p in pairs])
    valid = np.stack([p[1] for p in pairs])
    reward = np.random.default_rng(seed).random(valid.shape)
    nbr = _neighbours(t)
    Va, _ = _best_paths(t, samples, valid, reward, nbr, reverse=reverse, backend="numba")
    Vb, _ = _best_paths(t, samples, valid, reward, nbr, reverse=reverse, backend="numpy")
    np.testing.assert_array_equal(Va, Vb)


def _locks(t, X, seed, per=20):
    rng = np.random.default_rng(seed)
    qs, ks = [], []
    for k in rng.choice(len(X) - 1, 6, replace=False):
        q, ok = prefailure_samples(t, X[k])
        qs.append(q[ok][:per])
        ks += [int(k)] * len(qs[-1])
    return np.vstack(qs), np.array(ks, dtype=np.intp)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.sampled_from([1.0, 6.0, 15.0, 45.0, 180.0]),
       st.booleans())
def test_unit_vector_kernel_decides_as_the_angle_kernel(seed, step_deg, limited):
    """The 3R kernel of unit vectors (no arc cosines, no remainders) gives the statuses and
    first failed waypoints of the angle kernel; its backward walk and :func:`can_finish`
    give the same S."""
    from ftdesign._compiled import completion as angles
    from ftdesign._compiled import completion_3r as vectors
    from ftdesign.completion.planar import _locked_tails
    from ftdesign.tolerances import ATOL_COMPLETION_COS, ATOL_COMPLETION_STEP

    t, X = _case(seed, 3, step_deg, limited)
    assert vectors.applies(t.lengths, t.lower, t.upper, t.max_step, ATOL_COMPLETION_STEP)
    q0, ks = _locks(t, X, seed)
    tol = (ATOL_COMPLETION_COS, ATOL_COMPLETION_STEP)
    common = (t.lengths, t.lower, t.upper, t.max_step, X)
    for i in range(3):
        a = angles.track_after_lock(*common, i, q0, ks, _locked_tails(t), *tol)
        b = vectors.track_after_lock(*common, i, q0, ks, *tol)
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])
        for backward in (False, True):
            status = np.zeros(ks.size, dtype=np.int8)
            first = np.full(ks.size, -1, dtype=np.intp)
            vectors._run(vectors._arguments(*common, i, q0, ks, *tol, None,
                                            np.full(ks.size, backward), status, first),
                         ks.size)
            np.testing.assert_array_equal(status == 0, a[0] == 0)
        np.testing.assert_array_equal(vectors.can_finish(*common, i, q0, ks, *tol), a[0] == 0)


def test_unit_vector_kernel_only_where_a_step_cannot_cross_a_range_gap():
    """A range that leaves a gap narrower than a step: the plain difference of held angles
    is not the wrapped one there, so the angle kernel decides (and both routes agree)."""
    from ftdesign._compiled import completion_3r as vectors
    from ftdesign.completion.planar import can_finish
    from ftdesign.tolerances import ATOL_COMPLETION_STEP

    lim = np.radians([[-178.0, 178.0], [-150.0, 150.0], [-150.0, 150.0]])
    t = check_tracking([1.0, 0.8, 0.5], physical_limits=lim, max_step=np.radians(10.0),
                       samples=36)
    assert not vectors.applies(t.lengths, t.lower, t.upper, t.max_step, ATOL_COMPLETION_STEP)
    wide = check_tracking([1.0, 0.8, 0.5], physical_limits=lim, max_step=np.radians(3.0),
                          samples=36)
    assert vectors.applies(wide.lengths, wide.lower, wide.upper, wide.max_step,
                           ATOL_COMPLETION_STEP)
    th = np.linspace(-2.5, 2.5, 40)
    X = 1.4 * np.stack([np.cos(th), np.sin(th)], axis=1)
    q0, ks = _locks(t, X, 3)
    for i in range(3):
        a = track_after_lock(t, X, i, q0, ks, backend="numba")
        b = track_after_lock(t, X, i, q0, ks, backend="numpy")
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(can_finish(t, X, i, q0, ks, backend="numba"),
                                      b[0] == 0)
