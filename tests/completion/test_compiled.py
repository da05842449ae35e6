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
