"""The report section "Beyond the paper: finishing the task after a failure" (V.C): its rows
pass on the real computation and fail when a value they check is wrong. Its figures are
drawn and linted by the quick report (tests/cli/test_reproduce_quick.py); here they are
stubbed to keep the tests fast."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from ftdesign.report.core import ReportContext
from ftdesign.report.sections import s7_task

#: Cheaper than quick mode: the rows are the same checks.
TINY = {"waypoints": 40, "samples": 60, "starts": 0, "convergence": (60,),
        "map_resolution": None, "spatial": (16, 8), "spatial_place": (0, 3)}


@pytest.fixture
def tiny(monkeypatch):
    """The planar part at TINY settings, figures and the 7R part stubbed."""
    monkeypatch.setitem(s7_task.SETTINGS, "quick", TINY)
    monkeypatch.setattr(s7_task, "_figures", lambda *a, **k: [])
    monkeypatch.setattr(s7_task, "_spatial_part", lambda *a, **k: ([], [], "", {}))
    return ReportContext(out_dir=None, mode="quick", seed=0)


def _failed(rows):
    return [r.item for r in rows if not r.passed]


def test_planar_rows_pass(tiny):
    res = s7_task.run(tiny)
    assert res.section == "V.C" and s7_task.ORDER > 80
    assert not _failed(res.rows), [(r.item, r.computed) for r in res.rows if not r.passed]
    assert len(res.rows) == 6 and all(r.where == "beyond the paper" for r in res.rows)
    assert res.parameters["waypoints"] == 40 and res.parameters["samples"] == 60


def test_a_plan_value_that_is_not_its_evaluation_fails(tiny, monkeypatch):
    real = s7_task.evaluate_trajectory
    calls = []

    def shifted(track, path, q, w, **kw):
        out = real(track, path, q, w, **kw)
        calls.append(out)
        return replace(out, probability=out.probability * 0.5) if len(calls) == 2 else out

    monkeypatch.setattr(s7_task, "evaluate_trajectory", shifted)
    bad = _failed(s7_task.run(tiny).rows)
    assert len(bad) == 1 and bad[0].startswith("the plan's P(complete) equals")


def test_a_worse_placement_fails(tiny, monkeypatch):
    real = s7_task.task_completion

    def worse(*a, **kw):
        out = real(*a, **kw)
        if not kw.get("place"):
            return out
        return replace(out, probability=out.placement.baseline - 0.01)  # below the plan

    monkeypatch.setattr(s7_task, "task_completion", worse)
    bad = _failed(s7_task.run(tiny).rows)
    assert len(bad) == 1 and bad[0].startswith("the best placement")


def test_a_recovery_that_misses_the_path_fails(tiny, monkeypatch):
    real = s7_task.recovery_trajectory

    def off(*a, **kw):
        rec = real(*a, **kw)
        return None if rec is None else rec + 1e-3

    monkeypatch.setattr(s7_task, "recovery_trajectory", off)
    bad = _failed(s7_task.run(tiny).rows)
    assert any(b.startswith("plan: every lock counted") for b in bad)


@pytest.fixture(scope="module")
def spatial():
    """The 7R part at quick settings, run once: its inputs and results."""
    arm = s7_task.srs_arm()
    K, samples = TINY["spatial"]
    path = s7_task.check_path(s7_task.pose_seam(arm.chain, K), dim=6)
    track = s7_task.check_spatial_tracking(
        arm.chain, task="full", physical_limits=arm.physical_limits,
        artificial_limits=arm.limits_A, max_step=np.radians(s7_task.SRS_MAX_STEP_DEG),
        samples=samples, seed=0)
    first = s7_task.plan_spatial(track, path, np.zeros(arm.n))
    naive = s7_task.evaluate_spatial(track, path, first.trajectory, arm.weights)
    plan = s7_task.plan_spatial(track, path, arm.weights)
    again = s7_task.evaluate_spatial(track, path, plan.trajectory, arm.weights)
    return track, path, naive, plan, again


def test_spatial_rows_pass_and_fail_on_wrong_values(spatial):
    track, path, naive, plan, again = spatial
    rows = s7_task.spatial_rows(track, path, naive, plan, again)
    assert len(rows) == 4 and not _failed(rows), [(r.item, r.computed) for r in rows]
    assert plan.recoveries and plan.probability < 1.0  # some locks are lost, some recovered
    bad = _failed(s7_task.spatial_rows(track, path, naive, plan,
                                       replace(again, probability=again.probability - 0.1)))
    assert len(bad) == 1 and "evaluated afresh" in bad[0]
    moved = {key: rec + 1e-3 for key, rec in plan.recoveries.items()}
    bad = _failed(s7_task.spatial_rows(track, path, naive, replace(plan, recoveries=moved),
                                       again))
    assert len(bad) == 1 and "verifies" in bad[0]
    upside = replace(naive, probability_upper=naive.probability - 0.1)
    bad = _failed(s7_task.spatial_rows(track, path, upside, plan, again))
    assert len(bad) == 1 and "lower <= upper" in bad[0]


def test_spatial_placement_rows_pass_and_fail_on_wrong_values(spatial):
    track, path, naive, plan, again = spatial
    arm = s7_task.srs_arm()
    placed = s7_task.place_spatial(arm, path, max_step=np.radians(s7_task.SRS_MAX_STEP_DEG),
                                   samples=TINY["spatial"][1], starts=0, budget=2, seed=0)
    rows = s7_task.placement_rows(path, plan, placed)
    assert len(rows) == 3 and not _failed(rows), [(r.item, r.computed) for r in rows]
    pl = placed.placement
    worse = replace(placed, probability=plan.probability - 0.05)
    assert _failed(s7_task.placement_rows(path, plan, worse)) == [rows[1].item]
    other = replace(placed, placement=replace(pl, baseline=pl.baseline + 0.1))
    assert _failed(s7_task.placement_rows(path, plan, other)) == [rows[0].item]
    X = placed.path.waypoints.copy()
    X[3, 0] += 1e-3  # one waypoint moved off the rigid motion
    bent = replace(placed, path=replace(placed.path, waypoints=X))
    assert _failed(s7_task.placement_rows(path, plan, bent)) == [rows[2].item]
    turned = replace(placed, placement=replace(pl, rotation=pl.rotation + 0.01))
    assert _failed(s7_task.placement_rows(path, plan, turned)) == [rows[2].item]
