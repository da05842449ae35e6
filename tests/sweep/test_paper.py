"""Section IV of Xie & Maciejewski (2018) on a coarse grid: Figs. 4, 5, 6 and 7, and the
kinematics and closed forms under the sweep.

The coarse sweep (step 0.05, 600 workspace points, 2 degree manifold sampling) keeps the
Fig. 6 design [0.3, 0.3, 0.4] and the line l3 = 0.4 on the grid.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ftdesign.paper_data import (
    FIG4_OPTIMAL_L3,
    FIG6_CONFIG_EQUAL_AND_JOINT2_DEG,
    FIG6_CONFIG_JOINT1_AND_JOINT3_DEG,
    FIG6_LINK_LENGTHS,
    FIG7_LINK_LENGTHS,
)
from ftdesign.sweep import (
    SweepSpec,
    design_grid,
    evaluate_design,
    planar_jacobian,
    planar_joint_positions,
    run_sweep,
    sigma_min_from_gram,
    workspace_annulus,
    workspace_points,
)
from ftdesign.sweep.summaries import configuration_spread, fig5_dependences, level_set_spread
from ftdesign.tolerances import (
    ATOL_FIG6_CONFIG_DEG,
    ATOL_SWEEP_FAMILY,
    FIG6_MAX_SPREAD_DEG,
    FIG7_MIN_SPREAD_DEG,
    RTOL_DEPENDENCE,
    RTOL_DEPENDENCE_FIG5A,
)

SPEC = SweepSpec(step=0.05, points=600, manifold_samples=180, backend="numpy")


@pytest.fixture(scope="module")
def coarse():
    return run_sweep(SPEC)


def test_fig4_optimal_family_is_l3_equal_0_4(coarse):
    L, F = coarse.link_lengths, coarse.objective("same")
    family = F >= F.max() - ATOL_SWEEP_FAMILY
    assert np.allclose(L[family, 2], FIG4_OPTIMAL_L3, atol=1e-12)
    assert family.sum() >= 5
    off = ~np.isclose(L[:, 2], FIG4_OPTIMAL_L3)
    assert F.max() - F[off].max() > 5 * ATOL_SWEEP_FAMILY
    # Section IV: the same designs are optimal when each case may be anywhere
    assert np.max(coarse.objective("any")[family] - F[family]) <= ATOL_SWEEP_FAMILY
    assert np.all(coarse.objective("any") >= F - 1e-12)


def test_fig5_functional_dependencies(coarse):
    deps = fig5_dependences(coarse)
    assert [d.where for d in deps] == ["Fig. 5(a)", "Fig. 5(b)", "Fig. 5(b)", "Fig. 5(c)",
                                       "Fig. 5(d)"]
    assert [d.rtol for d in deps] == [RTOL_DEPENDENCE_FIG5A] + [RTOL_DEPENDENCE] * 4
    for d in deps:
        assert d.region.sum() >= 10 and d.holds, (d.claim, d.relative, d.rtol)
    # and not on the other variable: (d) varies strongly along l1 + l2 = const
    L = coarse.link_lengths
    assert level_set_spread(coarse.components("any")[:, 3], L[:, 0] + L[:, 1]) > 0.2


def _relative_to_end_effector(q_deg, lengths):
    phi = np.cumsum(np.radians(q_deg))
    psi = np.degrees(np.arctan2(np.sum(lengths * np.sin(phi)), np.sum(lengths * np.cos(phi))))
    out = np.array(q_deg, dtype=float)
    out[0] = (out[0] - psi + 180) % 360 - 180
    return out


def test_fig6_configurations_match_modulo_base_rotation(coarse):
    d = coarse.design(coarse.find(FIG6_LINK_LENGTHS), "same")
    lengths = np.asarray(FIG6_LINK_LENGTHS)
    wanted = [FIG6_CONFIG_EQUAL_AND_JOINT2_DEG, FIG6_CONFIG_JOINT1_AND_JOINT3_DEG,
              FIG6_CONFIG_EQUAL_AND_JOINT2_DEG, FIG6_CONFIG_JOINT1_AND_JOINT3_DEG]
    for c, paper in enumerate(wanted):
        # theta_1 only rotates the robot: compare it relative to the end-effector direction
        ours = _relative_to_end_effector(np.degrees(d.configurations[c]), lengths)
        theirs = _relative_to_end_effector(paper, lengths)
        gap = np.abs((ours - theirs + 180) % 360 - 180)
        assert np.all(gap <= ATOL_FIG6_CONFIG_DEG), (coarse.labels[c], ours, theirs)
    # all four at the same location, which reaches them
    pe = planar_joint_positions(lengths, d.configurations)[:, -1]
    np.testing.assert_allclose(pe, d.locations, atol=1e-12)
    assert np.ptp(d.locations, axis=0).max() == 0.0


def test_fig7_configurations_differ_widely():
    q = np.degrees(evaluate_design(FIG7_LINK_LENGTHS, SPEC)["same_configurations"])
    spread = np.abs((q[:, None] - q[None] + 180) % 360 - 180).max()
    q6 = np.degrees(evaluate_design(FIG6_LINK_LENGTHS, SPEC)["same_configurations"])
    spread6 = np.abs((q6[:, None] - q6[None] + 180) % 360 - 180).max()
    assert spread >= FIG7_MIN_SPREAD_DEG > FIG6_MAX_SPREAD_DEG >= spread6
    # the library's measure of the same spread
    assert np.degrees(configuration_spread(np.radians(q))) == pytest.approx(spread, abs=1e-9)


def test_design_grid_paper_resolution():
    grid = design_grid(3, 0.02)
    assert grid.shape == (1326, 3)
    np.testing.assert_allclose(grid.sum(axis=1), 1.0, atol=1e-12)
    assert len({tuple(np.round(r, 9)) for r in grid}) == 1326
    assert design_grid(4, 0.1).shape == (286, 4)


@pytest.mark.parametrize("call, match", [
    (lambda: design_grid(2, 0.1), "integer >= 3"),
    (lambda: design_grid(3, 0.03), "divide the total"),
    (lambda: design_grid(3, -1.0), r"step must be in"),
    (lambda: workspace_points([0.3, 0.3, 0.4], 0), "positive integer"),
    (lambda: workspace_points([0.3, 0.3, 0.4], 5, "grid"), "sampling must be one of"),
])
def test_grid_and_sampling_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_workspace_points_uniform_by_area_in_annulus():
    lengths = [0.7, 0.2, 0.1]
    lo, hi = workspace_annulus(lengths)
    assert (lo, hi) == pytest.approx((0.4, 1.0))
    for sampling in ("sunflower", "random"):
        p = workspace_points(lengths, 4000, sampling, seed=3)
        r = np.hypot(p[:, 0], p[:, 1])
        assert np.all((r >= lo) & (r <= hi)) and np.all(np.diff(r) >= 0)
        # uniform by area: r^2 is uniform on [lo^2, hi^2]
        u = (r**2 - lo**2) / (hi**2 - lo**2)
        assert abs(u.mean() - 0.5) < 0.02 and abs(np.mean(u < 0.25) - 0.25) < 0.02
    a = workspace_points(lengths, 50, "random", seed=1)
    np.testing.assert_array_equal(a, workspace_points(lengths, 50, "random", seed=1))


@given(st.lists(st.floats(0.05, 1.0), min_size=3, max_size=5),
       st.lists(st.floats(-np.pi, np.pi), min_size=5, max_size=5))
def test_planar_jacobian_finite_differences(lengths, theta):
    q = np.array(theta[:len(lengths)])
    J = planar_jacobian(lengths, q)
    eps = 1e-6
    fd = np.empty_like(J)
    for i in range(len(lengths)):
        dq = np.zeros_like(q)
        dq[i] = eps
        fd[:, i] = (planar_joint_positions(lengths, q + dq)[-1]
                    - planar_joint_positions(lengths, q - dq)[-1]) / (2 * eps)
    np.testing.assert_allclose(J, fd, atol=1e-8)


def test_planar_jacobian_against_roboticstoolbox():
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    lengths = [0.3, 0.3, 0.4]
    robot = rtb.DHRobot([rtb.RevoluteDH(a=a) for a in lengths])
    rng = np.random.default_rng(0)
    for q in rng.uniform(-np.pi, np.pi, (5, 3)):
        np.testing.assert_allclose(planar_jacobian(lengths, q), robot.jacob0(q)[:2],
                                   atol=1e-12)


@given(st.lists(st.floats(-1, 1), min_size=6, max_size=6))
def test_sigma_min_closed_form_matches_svd(values):
    J = np.array(values).reshape(2, 3)
    G = J @ J.T
    ours = sigma_min_from_gram(np.trace(G), np.linalg.det(G))
    # the closed form loses at most sqrt(eps * trace) near rank deficiency
    assert ours == pytest.approx(np.linalg.svd(J, compute_uv=False)[-1],
                                 abs=2e-8 * max(1.0, np.trace(G)))
