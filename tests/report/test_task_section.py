"""The report section "Beyond the paper: finishing the task after a failure" (V.C): its rows
pass on the real computation and fail when a value they check is wrong. Its figures are
drawn and linted by the quick report (tests/cli/test_reproduce_quick.py); here they are
stubbed to keep the tests fast."""

from __future__ import annotations

from dataclasses import replace

import pytest

from ftdesign.report.core import ReportContext
from ftdesign.report.sections import s7_task

#: Cheaper than quick mode: the rows are the same checks.
TINY = {"waypoints": 40, "samples": 60, "starts": 0, "convergence": (60,),
        "map_resolution": None}


@pytest.fixture
def tiny(monkeypatch):
    monkeypatch.setitem(s7_task.SETTINGS, "quick", TINY)
    monkeypatch.setattr(s7_task, "_figures", lambda *a, **k: [])
    return ReportContext(out_dir=None, mode="quick", seed=0)


def _failed(res):
    return [r.item for r in res.rows if not r.passed]


def test_rows_pass(tiny):
    res = s7_task.run(tiny)
    assert res.section == "V.C" and s7_task.ORDER > 80
    assert not _failed(res), [(r.item, r.computed) for r in res.rows if not r.passed]
    assert len(res.rows) == 6 and all(r.where == "beyond the paper" for r in res.rows)
    assert "7R part of this section" in res.text and "pending" in res.text
    assert res.parameters["waypoints"] == 40 and res.parameters["samples"] == 60


def test_a_plan_value_that_is_not_its_evaluation_fails(tiny, monkeypatch):
    real = s7_task.evaluate_trajectory
    calls = []

    def shifted(track, path, q, w, **kw):
        out = real(track, path, q, w, **kw)
        calls.append(out)
        return replace(out, probability=out.probability * 0.5) if len(calls) == 2 else out

    monkeypatch.setattr(s7_task, "evaluate_trajectory", shifted)
    bad = _failed(s7_task.run(tiny))
    assert len(bad) == 1 and bad[0].startswith("the plan's P(complete) equals")


def test_a_worse_placement_fails(tiny, monkeypatch):
    real = s7_task.task_completion

    def worse(*a, **kw):
        out = real(*a, **kw)
        if not kw.get("place"):
            return out
        return replace(out, probability=out.placement.baseline - 0.01)  # below the plan

    monkeypatch.setattr(s7_task, "task_completion", worse)
    bad = _failed(s7_task.run(tiny))
    assert len(bad) == 1 and bad[0].startswith("the best placement")


def test_a_recovery_that_misses_the_path_fails(tiny, monkeypatch):
    real = s7_task.recovery_trajectory

    def off(*a, **kw):
        rec = real(*a, **kw)
        return None if rec is None else rec + 1e-3

    monkeypatch.setattr(s7_task, "recovery_trajectory", off)
    bad = _failed(s7_task.run(tiny))
    assert any(b.startswith("plan: every lock counted") for b in bad)
