"""The report section "Beyond the paper: the Panda's artificial limits" (V.A).

Layers: the closed form behind its first row (the shoulder-wrist distance of the Panda's
elbow, derived by hand), its quick-mode rows passing on the real computation (computed
once, figures not drawn: the quick report draws and lints them), and each row failing when
the value it checks is wrong.
"""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ftdesign.ftw.spatial import box_lattice
from ftdesign.interop.examples import panda_dh
from ftdesign.report.sections import s5_ftw, s5a_panda, s6_family


@pytest.fixture(scope="module")
def runs():
    """The quick mode's computations (about 6 CPU seconds)."""
    return s5a_panda.compute(s5a_panda.SETTINGS["quick"], seed=0)


def _failed(rows):
    return [r.item for r in rows if not r.passed]


def test_elbow_shells_match_the_hand_derivation():
    # in frame 3 the shoulder-wrist vector is a + Rz(q4) b, a = (a3, d3), b = (a4, d5)
    q = np.linspace(-3.0718, -0.0698, 20001)
    a, b = np.array([0.0825, 0.316]), np.array([-0.0825, 0.384])
    c, s = np.cos(q), np.sin(q)
    D = np.hypot(a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1])
    d_lo, d_hi, r = s5a_panda.elbow_shells(panda_dh())
    assert d_lo == pytest.approx(D.min(), abs=1e-6)
    assert d_hi == pytest.approx(D.max(), abs=1e-6)
    assert r == pytest.approx(np.hypot(0.088, 0.2104), abs=1e-12)  # a6 and d7
    assert d_hi - d_lo > 2 * r  # so T_4(C) is empty


def test_middle_of_ranges_and_box_lattice():
    C = np.array([[-1.0, 1.0], [0.0, 2.0]])
    assert_allclose(s5a_panda.middle_of_ranges(C, 0.3), [[-0.3, 0.3], [0.7, 1.3]], atol=1e-15)
    pts, spacing = box_lattice((0, 1, 0, 2, 0, 4), 3)
    assert pts.shape == (27, 3) and spacing == [0.5, 1.0, 2.0]
    assert pts.min(axis=0).tolist() == [0, 0, 0] and pts.max(axis=0).tolist() == [1, 2, 4]
    with pytest.raises(ValueError, match="lo <= hi"):
        box_lattice((1, 0, 0, 1, 0, 1), 3)


def test_section_sits_between_v_and_v_b():
    assert s5_ftw.ORDER < s5a_panda.ORDER < s6_family.ORDER
    assert s5a_panda.SECTION_ID.startswith(s5_ftw.SECTION_ID + ".")




def _ws_mutations(runs):
    C, H = runs.C, runs.heuristic
    t = C.tolerant_measure.copy()
    t[s5a_panda.ELBOW] = 0.1
    return {
        "A = C: T_4": replace(runs, C=replace(C, tolerant_measure=t)),
        "A = C: T_4 ": replace(runs, shells=(0.3, 0.5, 0.2281)),  # the shells would meet
        "middle 30 %": replace(runs, heuristic=replace(
            H, expected_tolerant_measure=H.budget.intervals.expected_tolerant[0] - 0.1)),
        "the `ftw` optimum": replace(runs, ftw=replace(runs.ftw, value=0.9 * H.ftw_measure)),
        "the `expected` optimum": replace(runs, expected=replace(
            runs.expected, value=0.9 * H.expected_tolerant_measure)),
    }


@pytest.mark.slow
def test_quick_rows_pass_and_a_wrong_value_fails_its_row(runs):
    # one test on the one computation (under pytest-xdist a second test could compute the
    # module fixture again on the other worker)
    rows = s5a_panda.rows(runs, "quick")
    assert not _failed(rows), [(r.item, r.computed) for r in rows if not r.passed]
    assert len(rows) == 4 and all(r.section == "V.A" for r in rows)
    assert runs.C.ftw_measure == 0 and runs.tasks is None  # the box: default and full
    for start, bad in _ws_mutations(runs).items():
        failed = _failed(s5a_panda.rows(bad, "quick"))
        assert failed and all(f.startswith(start.strip()) for f in failed), (start, failed)


def _box_runs(guaranteed, sampled, p_opt=0.9, p_heuristic=0.5):
    k = len(guaranteed)
    points = [{"guaranteed": g, "margin": 0.01 if g else 0.0,
               "failed_joint": None if g else 2} for g in guaranteed]
    tasks = SimpleNamespace(value=p_opt, tasks=SimpleNamespace(guaranteed=np.array(sampled)),
                            settings={"require": {"points": points, "smallest_margin": 0.01,
                                                  "all_guaranteed": all(guaranteed)}})
    return SimpleNamespace(tasks=tasks, heuristic_tasks=SimpleNamespace(
        task_probability=p_heuristic), spacing=[0.05] * 3, box=np.zeros((k, 3)))


def test_box_rows_pass_and_list_what_is_missed():
    rows = s5a_panda._box_rows(_box_runs([True, False, True], [True, True, True]))
    assert not _failed(rows)
    assert "2 of 3 guaranteed" in rows[1].computed and "missed: 1 at joint 2" in rows[1].computed


def test_box_rows_fail_on_wrong_values():
    # a guarantee outside the sampled FTW, and an optimum below the heuristic
    stray = _failed(s5a_panda._box_rows(_box_runs([True, True], [True, False])))
    assert len(stray) == 1 and stray[0].startswith("required box")
    worse = _failed(s5a_panda._box_rows(_box_runs([True], [True], p_opt=0.4)))
    assert len(worse) == 1 and worse[0].startswith("the `tasks` optimum")
