"""Issue 23 item 1: optimized artificial limits for spatial arms.

The check of the issue's "Checks": on the 4R arm with closed forms, only A_4 varies (the
other joints keep C, whole turns) and only joint 4 can fail (p = e_4), so R(A) = |W(A) ∩
T_4(A)|. Joint 4 locked at lambda leaves joints 2-3 a rigid link of length L(lambda) =
|L3 + L4 e^{i lambda}| after L2, so T_4(A) is the shell |L2 - L| <= |x| <= L2 + L with L the
shortest merged link over A_4, and W(A) is the unit ball whenever A_4 holds 0. L is largest
at 0 and falls with |lambda|, so among the A_4 at least w wide the best is [-w/2, w/2], with
R = 4/3 pi ((L2 + L(w/2))^3 - (L2 - L(w/2))^3).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.arm import arm_from_chain
from ftdesign.ftw import SpatialLimitSearch, optimize_limits
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot

L2, L3, L4 = 0.5, 0.4, 0.1
ARM_4R = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(L2, 0.0, 0.0), DHLink(L3, 0.0, 0.0),
                  DHLink(L4, 0.0, 0.0)), name="4R")

# lattice of 9 lock angles over [-pi, pi]: 45 degree steps, so the best 90-degree-wide A_4,
# [-45, 45] deg, is a candidate
SMALL = SpatialLimitSearch(search_resolution=8, refine_resolution=10, resolution=12,
                           lattice=9, starts=2, popsize=4, maxiter=5, sweeps=1,
                           lock_samples=5, points_per_voxel=8)


@pytest.fixture(scope="module")
def arm_4r():
    return arm_from_chain(dh_chain(ARM_4R), probabilities=[0.0, 0.0, 0.0, 1.0])


def _closed_form(width: float) -> float:
    L = abs(L3 + L4 * np.exp(0.5j * width))
    return 4 / 3 * np.pi * ((L2 + L) ** 3 - (L2 - L) ** 3)


def test_restricted_family_reaches_the_closed_form_optimum(arm_4r):
    seen = []
    opt = optimize_limits(arm_4r, objective="expected", joints=(3,),
                          min_width=np.radians(90), search=SMALL,
                          progress=lambda d, t: seen.append((d, t)))
    assert np.degrees(opt.artificial_limits[3]) == pytest.approx([-45.0, 45.0])
    # the other joints keep C (unlimited: the whole turn [-pi, pi])
    np.testing.assert_allclose(opt.artificial_limits[:3], [[-np.pi, np.pi]] * 3)
    lo, hi = opt.workspace.budget.intervals.expected_tolerant
    assert lo <= _closed_form(np.radians(90)) <= hi
    assert opt.value == opt.workspace.expected_tolerant_measure
    assert opt.start_values.shape == (2,) and opt.spread()["best"] >= opt.spread()["worst"]
    assert seen[-1][0] == seen[-1][1]
    assert json.dumps(opt.to_dict())


def test_tasks_objective_reaches_a_point_of_every_shell(arm_4r):
    """|x| = 0.5 lies in T_4 for every A_4 (L2 - L <= 0.5 <= L2 + L), so P(X, A) = 1."""
    opt = optimize_limits(arm_4r, objective="tasks", tasks=[[0.5, 0.0, 0.0]], joints=(3,),
                          search=SMALL)
    assert opt.value == 1.0
    assert opt.tasks.tolerant[3].tolist() == [True]
    assert opt.tasks.in_pre_failure.tolist() == [True]


def test_spatial_refusals_name_the_problem(arm_4r):
    with pytest.raises(ValueError, match="optimize_links is for planar arms"):
        optimize_limits(arm_4r, optimize_links=True)
    with pytest.raises(ValueError, match="needs task points"):
        optimize_limits(arm_4r, objective="tasks", search=SMALL)
    with pytest.raises(ValueError, match="joints must be distinct"):
        optimize_limits(arm_4r, joints=(4,), search=SMALL)


def test_starts_on_worker_processes_give_the_same_answer(arm_4r):
    kw = {"objective": "expected", "joints": (3,), "min_width": np.radians(90),
          "search": SMALL}
    local = optimize_limits(arm_4r, **kw)
    spread = optimize_limits(arm_4r, workers=2, **kw)
    np.testing.assert_array_equal(local.artificial_limits, spread.artificial_limits)
    np.testing.assert_array_equal(local.start_values, spread.start_values)
    assert local.value == spread.value


def test_required_points_the_4r_cannot_guarantee_are_reported_missed(arm_4r):
    """Joint 1 locked leaves the 4R one vertical plane (T_1 has no interior), so no A
    guarantees a point off the axis: the result says so and names the joint."""
    opt = optimize_limits(arm_4r, objective="expected", require=[[0.6, 0.0, 0.2]],
                          search=SMALL)
    req = opt.settings["require"]
    assert req["all_guaranteed"] is False
    assert req["points"][0]["guaranteed"] is False and req["points"][0]["failed_joint"] == 1
    assert json.dumps(opt.to_dict())
    with pytest.raises(ValueError, match="require must be finite"):
        optimize_limits(arm_4r, require=[[0.6, 0.0]], search=SMALL)


@pytest.mark.slow
def test_starts_on_a_dask_scheduler_give_the_same_answer(arm_4r):
    distributed = pytest.importorskip("distributed", reason="needs pip install ftdesign[dask]")
    kw = {"objective": "expected", "joints": (3,), "min_width": np.radians(90),
          "search": SMALL}
    local = optimize_limits(arm_4r, **kw)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = optimize_limits(arm_4r, scheduler=cluster.scheduler_address, **kw)
    np.testing.assert_array_equal(local.artificial_limits, remote.artificial_limits)
    np.testing.assert_array_equal(local.start_values, remote.start_values)
    assert local.value == remote.value
