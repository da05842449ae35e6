"""Optimization of the artificial limits, the literature comparison, the convergence
tables and the planar figures."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.arm import arm_from_chain, arm_from_links
from ftdesign.ftw import LimitSearch, optimize_limits
from ftdesign.ftw.literature import LOCAL_DESIGNS, compare_with_literature
from ftdesign.ftw.planar import optimize_planar_limits, planar_ftw, planar_tasks
from ftdesign.ftw.planar.convergence import area_convergence, lock_convergence
from ftdesign.ftw.planar.optimize import _Problem
from ftdesign.plotting.ftw import (
    planar_workspace_figures,
    plot_design_comparison,
    plot_reliability_map,
    plot_workspace_sets,
)
from ftdesign.report.figure_lint import lint_figure

SMALL = dict(resolution=32, search_resolution=20, refine_resolution=24, starts=2, maxiter=6,
             refine_iterations=15, popsize=5)


def small(**kw):
    return LimitSearch(**{**SMALL, **kw})


def test_seeded_and_better_than_full_turns():
    a = optimize_limits(arm_from_links([1, 1, 1]), objective="ftw", search=small(seed=5))
    b = optimize_planar_limits([1, 1, 1], objective="ftw", search=small(seed=5))
    assert a.value == b.value and np.array_equal(a.artificial_limits, b.artificial_limits)
    assert a.value > 0.0 == planar_ftw([1, 1, 1], resolution=32).ftw_measure
    assert a.value == a.start_values.max() == a.spread()["best"]
    assert a.workspace.ftw_measure == a.value
    d = a.to_dict()
    assert len(d["starts"]) == 2 and d["settings"]["seed"] == 5


def test_min_width_and_links_at_fixed_total():
    w = np.radians(40.0)
    opt = optimize_planar_limits([0.5, 0.3, 0.2], objective="expected", optimize_links=True,
                                 min_width=w, search=small())
    widths = opt.artificial_limits[:, 1] - opt.artificial_limits[:, 0]
    assert np.all(widths >= w - 1e-12)
    assert opt.lengths.sum() == pytest.approx(1.0)
    assert np.all(opt.lengths >= 0)


def test_limited_joints_stay_inside_c():
    C = np.radians([[-90, 90], [-120, 60], [-150, 150]])
    opt = optimize_limits(arm_from_links([1, 1, 1], physical_limits=C),
                          search=small(lock_samples=12))
    A = opt.artificial_limits
    assert np.all(A[:, 0] >= C[:, 0] - 1e-12) and np.all(A[:, 1] <= C[:, 1] + 1e-12)


def test_tasks_objective_guarantees_feasible_tasks():
    tasks = [[2.0, 0.5], [0.9, 1.05]]
    opt = optimize_planar_limits([1, 1, 1], objective="tasks", tasks=tasks,
                                 search=small(maxiter=25))
    assert opt.value == 1.0 and opt.tasks.guaranteed.all()
    ev = planar_tasks([1, 1, 1], tasks, artificial_limits=opt.artificial_limits)
    assert ev.task_probability == 1.0


def test_encode_decode_round_trip():
    prob = _Problem([0.4, 0.35, 0.25], np.radians([[-180, 180], [-100, 150], [-170, 170]]),
                    np.ones(3) / 3, "ftw", None, True, 90, "numpy")
    x = np.array([1.0, 0.2, 0.7, 0.1, 0.8, 0.3, 0.6])
    lengths, A = prob.decode(x)
    assert np.allclose(prob.decode(prob.encode(lengths, A))[1], A)
    assert np.allclose(prob.decode(prob.encode(lengths, A))[0], lengths)


def test_initial_design_is_never_lost():
    base = optimize_planar_limits([1, 1, 1], objective="ftw", search=small())
    seeded = optimize_planar_limits([1, 1, 1], objective="ftw", initial=([1, 1, 1],
                                    base.artificial_limits), search=small(starts=1, maxiter=2))
    assert seeded.value >= base.value - seeded.workspace.error_estimate


@pytest.mark.parametrize("kw,message", [
    ({"objective": "area"}, "objective must be one of"),
    ({"objective": "tasks"}, "needs task points"),
    ({"objective": "tasks", "tasks": [1, 2, 3]}, "tasks must be a"),
    ({"starts": 0}, "starts must be an integer"),
    ({"min_width": -1.0}, "min_width"),
])
def test_optimizer_checks(kw, message):
    with pytest.raises(ValueError, match=message):
        optimize_limits(arm_from_links([1, 1, 1]), **kw)


def test_optimize_limits_refuses_planar_options_for_spatial_arms_and_plain_lengths():
    from ftdesign.interop.dh import dh_chain
    from tests.ftw.test_spatial import ARM_4R

    with pytest.raises(ValueError, match="planar arms"):
        optimize_limits(arm_from_chain(dh_chain(ARM_4R)), optimize_links=True)
    with pytest.raises(TypeError, match="ftdesign.arm.Arm"):
        optimize_limits([1, 1, 1])


def test_search_settings_are_checked():
    with pytest.raises(ValueError, match="popsize must be an integer >= 1"):
        LimitSearch(popsize=0)
    assert LimitSearch(seed=3).to_dict()["seed"] == 3


def test_literature_designs_and_comparison():
    for name, ln in LOCAL_DESIGNS.items():
        assert sum(ln) == pytest.approx(1.0), name
    assert LOCAL_DESIGNS["Section IV, x = 0.3"] == pytest.approx((0.3, 0.3, 0.4))
    designs = {k: LOCAL_DESIGNS[k] for k in ("Fig. 1, joint 2", "Fig. 1, joint 3")}
    cmp = compare_with_literature(designs=designs, joint_starts=1, **SMALL)
    assert cmp.local["Fig. 1, joint 3"].value == 0.0  # a zero link: a 2R arm
    assert cmp.ratios()["Fig. 1, joint 3"] == float("inf")
    best, area = cmp.best_local()
    assert best == "Fig. 1, joint 2" and cmp.joint.value >= area - cmp.joint.workspace.error_estimate
    assert set(cmp.to_dict()) >= {"local", "joint", "ratio_to_best_local"}


def test_convergence_tables():
    rows = area_convergence([1, 1, 1], [16, 32], exact={"pre_failure_area": 9 * np.pi})
    assert [r["resolution"] for r in rows] == [16, 32] and rows[1]["error"] < 0.5
    locks = lock_convergence([1, 1, 1], [4, 32], resolution=32,
                             artificial_limits=np.radians([[-20, 20], [-100, 100], [-100, 100]]))
    assert all(r["missing_cells"] == 0 for r in locks)
    assert locks[0]["extra_cells"] >= locks[1]["extra_cells"]


def test_planar_figures(tmp_path):
    r = planar_ftw([1, 1, 1], [0.5, 0.25, 0.25], resolution=48,
                   artificial_limits=np.radians([[-20, 20], [-105, 105], [-108, 108]]))
    for ax in (plot_workspace_sets(r), plot_reliability_map(r),
               plot_design_comparison(["a", "b"], [0.1, 0.2], highlight=1, title="areas")):
        assert lint_figure(ax.figure) == []
    paths = planar_workspace_figures(r, tmp_path / "figs", prefix="w")
    assert [p.name for p in paths] == ["w_sets.png", "w_reliability.png"]
    assert all(p.stat().st_size > 1000 for p in paths)
    with pytest.raises(TypeError, match="planar FailureTolerantWorkspace"):
        plot_workspace_sets(object())
    with pytest.raises(ValueError, match="one value per name"):
        plot_design_comparison(["a"], [1.0, 2.0])
