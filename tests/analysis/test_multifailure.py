"""k simultaneous failures in the robot analysis (``analyze --urdf/--dh --failures K``)."""

from __future__ import annotations

import warnings
from itertools import combinations
from math import comb

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal

from ftdesign.analysis import analyze_configurations, sample_configurations, summarize
from ftdesign.analysis.optimize import optimize_at_pose
from ftdesign.interop import load_urdf
from ftdesign.measures import analyze_jacobian, fault_tolerance, worst_case
from ftdesign.plotting.analysis import analysis_figures

EE = "panda_hand_tcp"
P = np.array([0.05, 0.1, 0.02, 0.2, 0.08, 0.04, 0.12])


@pytest.fixture(scope="module")
def panda(panda_urdf):
    return load_urdf(panda_urdf, EE)


@pytest.fixture(scope="module")
def k2(panda):
    q = sample_configurations(panda, 40, seed=3)
    return analyze_configurations(panda, q, task="position", probabilities=P, failures=2)


def test_k2_equals_svd_of_each_reduced_jacobian(panda, k2):
    # Oracle: the task Jacobian straight from the chain, one SVD per reduced Jacobian.
    J = panda.jacobian(k2.configurations)[:, :3]
    sets = list(combinations(range(7), 2))
    assert k2.analysis.failure_sets.tolist() == [list(S) for S in sets]
    smin = np.array([[np.linalg.svd(np.delete(Ji, S, axis=1), compute_uv=False)[-1]
                      for S in sets] for Ji in J])
    assert_allclose(k2.analysis.post_failure_sigma_min, smin, rtol=1e-12, atol=1e-14)
    w = np.array([P[i] * P[j] for i, j in sets])
    assert_allclose(k2.analysis.set_weights, w / w.sum(), rtol=1e-14)
    assert_allclose(k2.analysis.fault_tolerance, smin @ (w / w.sum()), rtol=1e-12)
    # the Gram route's contract: 1e-10 relative (tiny values carry eps * sigma_1^2 / sigma)
    assert_allclose(k2.analysis.worst_case, smin.min(axis=1), rtol=1e-10, atol=1e-14)
    # ... and the library's own k-failure measures on the same Jacobians
    assert_allclose(k2.analysis.fault_tolerance, fault_tolerance(J, P, 2), rtol=1e-12)
    assert_allclose(k2.analysis.worst_case, worst_case(J, 2), rtol=1e-12)


def test_k2_tolerant_and_summary_per_set(k2):
    t = float(np.median(k2.analysis.worst_case))
    direct = np.all(k2.analysis.post_failure_sigma_min >= t, axis=1)
    assert_array_equal(k2.tolerant(t), direct)
    assert 0 < direct.mean() < 1  # the threshold splits the samples: the test can fail
    s = summarize(k2, threshold=t)
    assert s.failures == 2 and s.sets_considered == tuple(range(21))
    assert s.tolerant_fraction == pytest.approx(direct.mean())
    assert_allclose(s.tolerant_fraction_per_joint,
                    np.mean(k2.analysis.post_failure_sigma_min >= t, axis=0))
    assert k2.analysis.set_labels()[7] == "2+4"


def test_zero_weight_sets_are_not_required_tolerant(panda):
    p = P.copy()
    p[0] = 0.0  # joint 1 never fails: sets with joint 1 have zero weight
    a = analyze_configurations(panda, sample_configurations(panda, 20, seed=1),
                               task="position", probabilities=p, failures=2)
    with_1 = np.array([0 in S for S in a.analysis.failure_sets])
    assert_allclose(a.analysis.set_weights[with_1], 0.0)
    t = float(np.median(a.analysis.post_failure_sigma_min[:, ~with_1].min(axis=1)))
    assert_array_equal(a.tolerant(t), np.all(a.analysis.post_failure_sigma_min[:, ~with_1] >= t, axis=1))
    assert summarize(a, threshold=t).sets_considered == tuple(np.flatnonzero(~with_1))


def test_k1_defaults_unchanged(panda):
    q = sample_configurations(panda, 10, seed=0)
    a = analyze_configurations(panda, q, task="position", probabilities=P)
    b = analyze_configurations(panda, q, task="position", probabilities=P, failures=1)
    assert a.analysis.failures == 1 and a.analysis.failure_sets.tolist() == [[i] for i in range(7)]
    assert_array_equal(a.analysis.set_weights, a.analysis.weights)
    for name in ("post_failure_sigma_min", "fault_tolerance", "worst_case", "bound"):
        assert_array_equal(getattr(a.analysis, name), getattr(b.analysis, name))
    assert np.all(np.isfinite(a.analysis.bound)) and a.analysis.has_bound


def test_k2_bound_and_efficiency_are_nan_without_warnings(k2):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.all(np.isnan(k2.analysis.bound)) and not k2.analysis.has_bound
        assert np.all(np.isnan(k2.analysis.efficiency))
        s = summarize(k2, threshold=0.05)
        assert np.isnan(s.efficiency.median)
        figs = analysis_figures(k2, threshold=0.05, along=True)
    assert set(figs) == {"measure_histogram", "workspace_map", "post_failure_sigma_min",
                         "along_configurations"}
    texts = [t.get_text() for t in figs["measure_histogram"].axes[1].texts]
    assert any("no proved optimal bound for k = 2" in t for t in texts)
    bars = figs["post_failure_sigma_min"].axes[0]
    assert len(bars.get_yticklabels()) == 21  # horizontal: one labelled row per set
    assert bars.get_yticklabels()[7].get_text().startswith("joints 2+4")


def test_analyze_jacobian_k2_rejects_too_many_failures():
    J = np.array([[1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0]])
    out = analyze_jacobian(J, failures=2)
    assert_allclose(out.fault_tolerance, fault_tolerance(J, None, 2))
    assert np.isnan(out.bound)
    with pytest.raises(ValueError, match="between 1 and the degree of redundancy n - m = 2"):
        analyze_jacobian(J, failures=3)


def test_analyze_configurations_rejects_bad_failures(panda):
    q = np.zeros((1, 7))
    with pytest.raises(ValueError, match="n - m = 4, got 5"):
        analyze_configurations(panda, q, task="position", failures=5)
    with pytest.raises(ValueError, match="at least 2 joints with a non-zero failure"):
        analyze_configurations(panda, q, task="position", probabilities=[0, 0, 0, 0, 0, 0, 1.0], failures=2)


def test_optimize_at_pose_k2(panda):
    o = optimize_at_pose(panda, [0.5, 0.0, 0.4], task="position", probabilities=P, starts=2, failures=2)
    assert o.failures == 2 and o.post_failure_sigma_min.shape == (21,)
    assert np.isnan(o.bound)
    assert o.fault_tolerance >= o.start_fault_tolerance - 1e-12
    J = panda.jacobian(o.configuration[None])[:, :3]
    assert o.fault_tolerance == pytest.approx(float(fault_tolerance(J, P, 2)[0]), rel=1e-12)
    assert o.position_error < 1e-8


def test_efficiency_map_rejected_without_bound(k2):
    from ftdesign.plotting.analysis import plot_workspace_map

    with pytest.raises(ValueError, match="efficiency is not defined for 2 simultaneous"):
        plot_workspace_map(k2, measure="efficiency")


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 3), st.integers(1, 3), st.integers(0, 2**32 - 1))
def test_batched_analysis_matches_library_measures(m, r, seed):
    rng = np.random.default_rng(seed)
    n = m + r
    k = int(rng.integers(1, r + 1))
    J = rng.normal(size=(4, m, n))
    p = rng.uniform(0.01, 1.0, n)
    out = analyze_jacobian(J, p, k)
    assert out.post_failure_sigma_min.shape == (4, comb(n, k))
    assert_allclose(out.fault_tolerance, fault_tolerance(J, p, k), rtol=1e-12)
    assert_allclose(out.worst_case, worst_case(J, k), rtol=1e-12)
    assert_allclose(out.set_weights.sum(), 1.0)
    if k == 1:
        assert np.all(out.fault_tolerance <= out.bound * (1 + 1e-12))
    else:
        assert np.all(np.isnan(out.bound))
