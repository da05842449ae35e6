"""Batched workspace analysis (ftdesign.analysis.workspace) and its measures.

Layers: agreement with the foundation measures, the optimal bound F <= sigma_1 F*(w, r)
(hypothesis property, attained by the paper's isotropic Jacobians and by the Fig. 1(a)
planar 3R robot), invariance under a base rotation, sampling, summaries and binning
against straightforward loops.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.optimize import minimize

from ftdesign.analysis import (
    MeasureStats,
    analyze_configurations,
    binned_maximum,
    sample_configurations,
    sampling_limits,
    summarize,
)
from ftdesign.interop.dh import dh_chain
from ftdesign.isotropic import isotropic_jacobian
from ftdesign.kinematics import DHLink, DHRobot, task_space
from ftdesign.measures import analyze_jacobian, fault_tolerance, post_failure_sigma_min, worst_case
from ftdesign.nullspace import optimal_fault_tolerance
from ftdesign.paper_data import FIG1_LINK_LENGTHS
from tests.strategies import probabilities

#: Agreement of two computations of the same singular values.
ATOL = 1e-12


def planar(lengths, lower=None, upper=None):
    return dh_chain(DHRobot(tuple(DHLink(float(a), 0.0, 0.0) for a in lengths), name="planar"),
                    lower, upper)


@given(st.integers(0, 2**32 - 1), st.integers(1, 5), st.integers(1, 3), st.data())
def test_bound_holds_for_any_jacobian(seed, m, r, data):
    """F <= sigma_1 F*(w, r): interlacing (7) and det(^iJ ^iJ^T) = det(J J^T) ||n_i||^2."""
    n = m + r
    p = data.draw(probabilities(n))
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(20, m, n)) * rng.uniform(0.01, 3.0, (20, m, 1))
    out = analyze_jacobian(J, p)
    assert np.all(out.fault_tolerance <= out.bound * (1 + 1e-12))
    assert_allclose(out.fault_tolerance, fault_tolerance(J, p), atol=ATOL)
    assert_allclose(out.worst_case, worst_case(J), atol=ATOL)
    assert_allclose(out.post_failure_sigma_min, post_failure_sigma_min(J), atol=ATOL)
    # the per-joint form of the bound: ^i sigma_m <= sigma_1 ||n_i||
    _, _, vh = np.linalg.svd(J)
    norms = np.linalg.norm(vh[:, m:, :], axis=1)
    assert np.all(out.post_failure_sigma_min
                  <= out.singular_values[:, :1] * norms * (1 + 1e-9) + 1e-12)


@given(st.integers(1, 5), st.integers(1, 3), st.data())
def test_bound_attained_by_optimal_isotropic_jacobians(m, r, data):
    """Section III.A: the isotropic Jacobian with the optimal null space reaches the bound."""
    p = data.draw(probabilities(m + r, allow_zero=False))
    sigma = data.draw(st.floats(0.1, 5.0))
    out = analyze_jacobian(isotropic_jacobian(m, p, sigma), p)
    assert_allclose(out.fault_tolerance, out.bound, rtol=1e-10)
    assert_allclose(out.bound, optimal_fault_tolerance(p, sigma, r), rtol=1e-12)


def test_fig1a_planar_robot_reaches_the_bound():
    """Fig. 1(a): the planar 3R with l = [sqrt2, sqrt2, sqrt(2/3)] is optimally fault
    tolerant for equal probabilities at its design configuration, so the largest
    efficiency over its configurations is 1 (found here by maximizing over q)."""
    chain = planar(FIG1_LINK_LENGTHS["equal"])
    task = task_space("planar")

    def neg_eff(q):
        a = analyze_configurations(chain, np.atleast_2d(q), task=task)
        return -float(a.analysis.efficiency[0])

    best = min((minimize(neg_eff, q0, method="Nelder-Mead",
                         options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000})
                for q0 in sample_configurations(chain, 6, seed=1)), key=lambda r: r.fun)
    assert -best.fun == pytest.approx(1.0, abs=1e-6)
    a = analyze_configurations(chain, best.x[None], task=task)
    assert_allclose(a.analysis.singular_values[0], [1.0, 1.0], atol=1e-4)  # isotropic, sigma = 1
    assert_allclose(a.analysis.fault_tolerance[0], 1 / np.sqrt(3), atol=1e-6)  # sigma ||w||


def test_base_rotation_invariance():
    rng = np.random.default_rng(3)
    links = tuple(DHLink(*rng.uniform(-1, 1, 2) * (1, np.pi), rng.uniform(-1, 1))
                  for _ in range(7))
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    R *= np.linalg.det(R)
    base = np.eye(4)
    base[:3, :3], base[:3, 3] = R, rng.normal(size=3)
    a = dh_chain(DHRobot(links))
    b = dh_chain(DHRobot(links, base=base))
    q = rng.uniform(-3, 3, (30, 7))
    for task in ("position", "full"):
        ra, rb = analyze_configurations(a, q, task=task), analyze_configurations(b, q, task=task)
        assert_allclose(rb.analysis.fault_tolerance, ra.analysis.fault_tolerance, atol=1e-12)
        assert_allclose(rb.analysis.post_failure_sigma_min, ra.analysis.post_failure_sigma_min, atol=1e-12)


def test_analysis_fields_and_order():
    chain = planar([0.3, 0.3, 0.4])
    q = sample_configurations(chain, 50, seed=2)
    p = [0.2, 0.5, 0.3]
    seen = []
    a = analyze_configurations(chain, q, task="planar", probabilities=p, progress=lambda d, t: seen.append((d, t)))
    assert seen[0] == (0, 50) and seen[-1] == (50, 50)
    J = chain.jacobian(q)[:, :2]
    assert_allclose(a.analysis.fault_tolerance, fault_tolerance(J, p), atol=ATOL)
    assert_allclose(a.configurations, q, atol=0)
    assert_allclose(a.positions, chain.forward_kinematics(q)[:, :3, 3], atol=0)
    assert_allclose(a.analysis.weights, np.array(p) / 1.0, atol=1e-15)
    assert np.all(a.analysis.efficiency <= 1 + 1e-12) and np.all(a.analysis.efficiency >= 0)
    order = a.best(50)
    assert np.all(np.diff(a.analysis.fault_tolerance[order]) <= 0)


def test_summary_against_loops():
    chain = planar([0.3, 0.3, 0.4])
    q = sample_configurations(chain, 400, seed=5)
    a = analyze_configurations(chain, q, task="planar", probabilities=[0.0, 0.6, 0.4])
    t = 0.05
    s = summarize(a, threshold=t, top=3)
    ok = [all(a.analysis.post_failure_sigma_min[k, i] >= t for i in (1, 2)) for k in range(400)]
    assert s.tolerant_fraction == pytest.approx(np.mean(ok))
    assert s.tolerant_fraction_stderr == pytest.approx(np.sqrt(np.mean(ok) * (1 - np.mean(ok))
                                                               / 400))
    assert s.joints_considered == (1, 2)  # joint 1 cannot fail (p = 0)
    per = [np.mean([a.analysis.post_failure_sigma_min[k, i] >= t for k in range(400)]) for i in range(3)]
    assert_allclose(s.tolerant_fraction_per_joint, per)
    assert s.best == tuple(int(i) for i in np.argsort(-a.analysis.fault_tolerance)[:3])
    assert s.fault_tolerance.median == pytest.approx(np.median(a.analysis.fault_tolerance))
    assert s.worst_case.p95 == pytest.approx(np.percentile(a.analysis.worst_case, 95))
    assert summarize(a).tolerant_fraction is None
    assert summarize(a, threshold=0.0).tolerant_fraction == 1.0
    with pytest.raises(ValueError, match="threshold must be a non-negative number"):
        summarize(a, threshold=-1.0)


def test_measure_stats_empty_and_nan():
    s = MeasureStats.of([np.nan, 1.0, 3.0])
    assert (s.min, s.max, s.mean) == (1.0, 3.0, 2.0)
    assert np.isnan(MeasureStats.of([]).median)


def test_sampling_within_limits_and_seeded():
    lo, hi = [-1.0, -np.inf, 0.0], [1.0, np.inf, 0.5]
    chain = planar([1, 1, 1], lo, hi)
    q = sample_configurations(chain, 1000, seed=7)
    assert q.shape == (1000, 3)
    assert np.all(q >= [-1, -np.pi, 0]) and np.all(q <= [1, np.pi, 0.5])
    assert_allclose(sample_configurations(chain, 10, seed=7), q[:10], atol=0)
    assert not np.allclose(sample_configurations(chain, 10, seed=8), q[:10])
    g = np.random.default_rng(7)
    assert_allclose(sample_configurations(chain, 10, seed=g), q[:10], atol=0)
    assert_allclose(sampling_limits(chain)[0], [-1, -np.pi, 0])
    with pytest.raises(ValueError, match="samples must be a positive integer"):
        sample_configurations(chain, 0)


def test_prismatic_without_limits_cannot_be_sampled():
    class Slider:
        name, n = "slider", 2
        joint_names, joint_types = ("a", "b"), ("revolute", "prismatic")
        lower, upper = np.array([-1.0, -np.inf]), np.array([1.0, np.inf])

    with pytest.raises(ValueError, match=r"joint 2 \(b\) is prismatic without finite limits"):
        sample_configurations(Slider(), 3)


def test_workspace_errors():
    chain = planar([1, 1, 1])
    with pytest.raises(ValueError, match=r"task 'position' has 3 rows .* but planar has 3 "
                                         r"joints; fault tolerance needs a redundant task"):
        analyze_configurations(chain, np.zeros((2, 3)), task="position")
    with pytest.raises(ValueError, match=r"configurations must have one value per joint of "
                                         r"planar \(3\), got 2"):
        analyze_configurations(chain, np.zeros((2, 2)), task="planar")
    with pytest.raises(ValueError, match=r"shape \(N, 3\) with N >= 1"):
        analyze_configurations(chain, np.zeros(3), task="planar")
    with pytest.raises(ValueError, match=r"one value per joint \(3\), got 2"):
        analyze_configurations(chain, np.zeros((2, 3)), task="planar", probabilities=[0.5, 0.5])


@given(st.integers(0, 2**32 - 1), st.integers(1, 6))
def test_binned_maximum_against_loop(seed, bins):
    rng = np.random.default_rng(seed)
    P = rng.uniform(-1, 1, (60, 2))
    v = rng.normal(size=60)
    grid, xe, ye = binned_maximum(P, v, bins)
    assert grid.shape == (bins, bins) and len(xe) == len(ye) == bins + 1
    for iy in range(bins):
        for ix in range(bins):
            inx = (P[:, 0] >= xe[ix]) & ((P[:, 0] < xe[ix + 1]) | (ix == bins - 1))
            iny = (P[:, 1] >= ye[iy]) & ((P[:, 1] < ye[iy + 1]) | (iy == bins - 1))
            sel = v[inx & iny]
            if sel.size:
                assert grid[iy, ix] == sel.max()
            else:
                assert np.isnan(grid[iy, ix])


def test_binned_maximum_errors_and_degenerate_extent():
    g, xe, _ = binned_maximum([[0.0, 0.0], [0.0, 0.0]], [1.0, 2.0], bins=2)
    assert np.nanmax(g) == 2.0 and xe[0] < 0 < xe[-1]
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\)"):
        binned_maximum(np.zeros((3, 3)), np.zeros(3))


def test_an_arm_carries_its_task_and_probabilities():
    """analyze_configurations(arm, q): the Arm's task rows and probabilities, the same
    numbers as the bare chain with them; an Arm with a second task or set of probabilities
    is refused, and so is a planar arm that has no chain."""
    from ftdesign.arm import arm_from_chain, arm_from_links

    chain = planar([0.3, 0.3, 0.4])
    q = sample_configurations(chain, 30, seed=4)
    p = [0.2, 0.5, 0.3]
    arm = arm_from_chain(chain, task="planar", probabilities=p)
    via_arm = analyze_configurations(arm, q)
    via_chain = analyze_configurations(chain, q, task="planar", probabilities=p)
    assert via_arm.task == via_chain.task
    for name in ("fault_tolerance", "post_failure_sigma_min", "bound", "weights"):
        assert_allclose(getattr(via_arm.analysis, name), getattr(via_chain.analysis, name),
                        atol=0)
    with pytest.raises(TypeError, match="an Arm carries its task rows and probabilities"):
        analyze_configurations(arm, q, task="planar")
    with pytest.raises(TypeError, match="an Arm carries"):
        analyze_configurations(arm, q, probabilities=p)
    with pytest.raises(ValueError, match="needs a kinematic chain"):
        analyze_configurations(arm_from_links([0.3, 0.3, 0.4]), q)


def test_rows_and_concatenation_are_field_generic():
    """take_rows / concatenate_rows follow every per-row field of the record and of the
    FaultToleranceAnalysis it holds, and keep the rest."""
    from ftdesign.measures import concatenate_rows, take_rows

    chain = planar([0.3, 0.3, 0.4])
    q = sample_configurations(chain, 12, seed=6)
    a = analyze_configurations(chain, q, task="planar", probabilities=[0.2, 0.5, 0.3])
    idx = np.array([7, 2, 9])
    r = take_rows(a, idx)
    assert_allclose(r.configurations, q[idx], atol=0)
    assert_allclose(r.poses, a.poses[idx], atol=0)
    assert_allclose(r.analysis.jacobian, a.analysis.jacobian[idx], atol=0)
    assert_allclose(r.analysis.bound, a.analysis.bound[idx], atol=0)  # recomputed, same
    assert r.analysis.probabilities is a.analysis.probabilities and r.task is a.task
    whole = concatenate_rows([take_rows(a, np.arange(5)), take_rows(a, np.arange(5, 12))])
    for name in ("fault_tolerance", "worst_case", "singular_values", "post_failure_sigma_min",
                 "worst_case_possible", "efficiency"):
        assert_allclose(getattr(whole.analysis, name), getattr(a.analysis, name), atol=0)
    assert_allclose(whole.configurations, q, atol=0)
