"""Planar failure-tolerant workspace: closed forms derived by hand, the straightforward
reference, the two backends, the sampled route, tasks and the checkers."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from ftdesign.arm import arm_from_links
from ftdesign.ftw import WorkspaceGrid, evaluate_tasks, failure_tolerant_workspace
from ftdesign.ftw.planar import (
    check_planar_arm,
    planar_ftw,
    planar_membership,
    planar_tasks,
    reference_membership,
)
from ftdesign.ftw.planar.closed_form import annuli_area, full_turn_annuli, tolerant_annulus

HAVE_NUMBA = importlib.util.find_spec("numba") is not None
D = np.radians

#: Fig. 1 of Xie & Maciejewski (2018) scaled to total length 1, and the Section IV family.
DESIGNS = {
    "equal": [np.sqrt(2), np.sqrt(2), np.sqrt(2 / 3)],
    "joint 1": [1, np.sqrt(2), 1],
    "joint 2": [1, 1, 1],
    "joint 3": [np.sqrt(2), 1, 0],
    "x = 0.1": [0.1, 0.5, 0.4],
    "x = 0.5": [0.5, 0.1, 0.4],
}

CASES = [
    ([1, 1, 1], D([[-60, 60], [-90, 90], [-90, 90]]), None),
    ([1, 0.8, 0.6], D([[-40, 70], [-100, 30], [20, 150]]), None),
    ([1, 0.8, 0.6], D([[-40, 70], [-100, 30], [20, 150]]), D([[-180, 180], [-150, 150],
                                                              [-10, 170]])),
    ([1, 0.8, 0.6], D([[-40, 70], [-100, 30], [20, 150]]), D([[-90, 120], [-150, 150],
                                                              [-10, 170]])),
    ([np.sqrt(2), 1, 0], D([[-60, 60], [-90, 90], [-90, 90]]), None),
    ([0, 0.6, 0.4], D([[-60, 60], [-90, 90], [-90, 90]]), None),
]


@pytest.mark.parametrize("name", list(DESIGNS))
def test_full_turns_match_the_closed_form(name):
    ln = np.array(DESIGNS[name], float)
    ln /= ln.sum()
    exact = full_turn_annuli(ln)
    r = planar_ftw(ln, resolution=256)
    # a zero link leaves joint 1 a curve to lock onto: sampled, but empty either way
    assert r.estimate_direction == ("outer" if min(ln) == 0 else "exact")
    assert r.pre_failure_measure == pytest.approx(annuli_area(exact["W"]), abs=r.error_estimate)
    for i in range(3):
        assert r.tolerant_measure[i] == pytest.approx(annuli_area(exact["T"][i]),
                                                   abs=max(r.error_estimate, 1e-12))
    assert r.ftw_measure == pytest.approx(annuli_area(exact["FTW"]), abs=r.error_estimate)


@pytest.mark.parametrize("ln", [[1, 1, 1], [0.3, 0.3, 0.4], [0.5, 0.1, 0.4], [0.1, 0.5, 0.4],
                                [0.2, 0.5, 0.3], [0.7, 0.1, 0.2], [0.45, 0.3, 0.25]])
def test_which_full_turn_sets_collapse(ln):
    # T_2 has area iff l1 != l2 and l3 > min(l1, l2); T_3 iff l2 != l3 and l1 > min(l2, l3);
    # the FTW never has area: T_1 lies inside r <= l2 + l3 - l1 and T_3 outside it
    T = full_turn_annuli(ln)["T"]
    l1, l2, l3 = ln
    eps = 1e-12
    assert (annuli_area(T[1]) > eps) == (abs(l1 - l2) > eps and l3 > min(l1, l2) + eps)
    assert (annuli_area(T[2]) > eps) == (abs(l2 - l3) > eps and l1 > min(l2, l3) + eps)
    assert annuli_area(full_turn_annuli(ln)["FTW"]) <= eps
    assert full_turn_annuli([1, 1, 1])["T"][1] == [(1.0, 1.0)]


@pytest.mark.parametrize("joint,lo,hi", [(1, -0.5, 1.2), (2, 0.3, 2.0), (2, -3.0, -2.0)])
def test_limited_lock_interval_annulus(joint, lo, hi):
    ln = [0.45, 0.3, 0.25]
    A = np.tile([-np.pi, np.pi], (3, 1))
    A[joint] = (lo, hi)
    r = planar_ftw(ln, artificial_limits=A, resolution=256)
    exact = annuli_area(tolerant_annulus(ln, joint, lo, hi))
    assert r.tolerant_measure[joint] == pytest.approx(exact, abs=r.error_estimate)
    assert exact > 0.05


@pytest.mark.parametrize("ln,A,C", CASES)
def test_fast_path_agrees_with_the_reference(ln, A, C):
    res = 32
    pts = WorkspaceGrid.covering_disc(float(np.sum(ln)), res).centers().reshape(-1, 2)
    lim = {"physical_limits": C, "artificial_limits": A}
    W, T = planar_membership(ln, pts, **lim, lock_samples=90)
    Wr, Tr = reference_membership(ln, pts, **lim, lock_samples=90, samples=360)
    # the reference samples joint 3 for W (inner) and lambda for T_i (outer)
    assert not np.any(Wr & ~W)
    assert (W & ~Wr).sum() <= 2
    assert np.array_equal(T, Tr) or (T != Tr).sum() <= 2


def test_four_links_agree_with_the_reference():
    ln = [0.5, 0.4, 0.3, 0.3]
    A = D([[-60, 60], [-90, 90], [-90, 90], [-45, 45]])
    C = D([[-120, 120], [-150, 150], [-150, 150], [-150, 150]])
    pts = WorkspaceGrid.covering_disc(float(np.sum(ln)), 16).centers().reshape(-1, 2)
    for lims in (None, C):
        lim = {"physical_limits": lims, "artificial_limits": A}
        W, T = planar_membership(ln, pts, **lim, lock_samples=32)
        Wr, Tr = reference_membership(ln, pts, **lim, lock_samples=32, samples=32)
        assert (W != Wr).sum() <= 2
        assert (T != Tr).sum() <= 4


@pytest.mark.skipif(not HAVE_NUMBA, reason="needs the fast extra (numba)")
@pytest.mark.parametrize("ln,A,C", CASES + [([0.5, 0.4, 0.3, 0.3],
                                             D([[-60, 60], [-90, 90], [-90, 90], [-45, 45]]),
                                             D([[-120, 120], [-150, 150], [-150, 150],
                                                [-150, 150]]))])
@pytest.mark.parametrize("lock_method", ["auto", "sampled"])
def test_numba_and_numpy_give_identical_masks(ln, A, C, lock_method):
    kw = dict(resolution=24, lock_samples=40, lock_method=lock_method)
    kw.update(physical_limits=C, artificial_limits=A)
    a = planar_ftw(ln, backend="numpy", **kw)
    b = planar_ftw(ln, backend="numba", **kw)
    assert np.array_equal(a.pre_failure, b.pre_failure)
    assert np.array_equal(a.tolerant, b.tolerant)
    assert a.expected_tolerant_measure == b.expected_tolerant_measure


def test_sampled_lock_angles_give_an_outer_estimate_that_converges():
    ln, A = [1, 0.8, 0.6], D([[-40, 70], [-100, 30], [20, 150]])
    exact = planar_ftw(ln, artificial_limits=A, resolution=96)
    previous = None
    for m in (4, 16, 64, 256):
        s = planar_ftw(ln, artificial_limits=A, resolution=96, lock_samples=m,
                       lock_method="sampled")
        assert s.estimate_direction == "outer"
        assert not np.any(exact.tolerant & ~s.tolerant)  # sampled contains exact
        extra = int((s.tolerant & ~exact.tolerant).sum())
        if previous is not None:
            assert extra <= previous
        previous = extra
    assert previous <= 2


def test_tasks_rho_guarantee_and_probability():
    ln, A = [1, 1, 1], D([[-60, 60], [-90, 90], [-90, 90]])
    pts = [[2.0, 0.0], [2.2, 0.5]]
    ev = planar_tasks(ln, pts, [0.2, 0.3, 0.5], artificial_limits=A)
    W, T = planar_membership(ln, pts, artificial_limits=A)
    assert ev.guaranteed.tolist() == [True, False]
    w = np.array([0.2, 0.3, 0.5])
    assert ev.rho.tolist() == pytest.approx((w @ T.astype(float)).tolist())
    assert ev.task_probability == pytest.approx(float(w @ T.all(axis=1)))
    # a task outside W(A) is lost before any failure
    out = planar_tasks(ln, [[2.0, 0.0], [-2.9, 0.0]], artificial_limits=A)
    assert out.task_probability == 0.0 and not out.in_pre_failure[1]
    # the entry point picks this route for a planar arm
    arm = arm_from_links(ln, artificial_limits=A, probabilities=[0.2, 0.3, 0.5])
    assert evaluate_tasks(arm, pts).rho.tolist() == ev.rho.tolist()


def test_record_dict_and_consistency():
    r = planar_ftw([1, 0.8, 0.6], [0.1, 0.2, 0.3], resolution=48,
                   artificial_limits=D([[-40, 70], [-100, 30], [20, 150]]))
    d = r.to_dict()
    assert d["joints"] == [1, 2, 3]
    assert d["artificial_limits"][0] == pytest.approx([-40.0, 70.0])
    assert d["joint_limits"][0] == [None, None]
    assert "masks" not in d
    masks = r.masks_dict()
    assert np.array_equal(np.array(masks["ftw"], dtype=bool), r.ftw)
    assert set(masks) == {"pre_failure", "tolerant", "ftw", "reliability"}
    assert r.expected_tolerant_measure == pytest.approx(float(r.weights @ r.tolerant_measure))
    assert r.expected_fraction == pytest.approx(r.expected_tolerant_measure / r.pre_failure_measure)
    assert np.allclose(r.weights, [1 / 6, 2 / 6, 3 / 6])
    rho = np.tensordot(r.weights, r.tolerant.astype(float), axes=1)
    assert np.allclose(r.reliability[r.pre_failure], rho[r.pre_failure])
    assert not r.reliability[~r.pre_failure].any()


def test_checkers_name_the_argument():
    with pytest.raises(ValueError, match="links must give 3 or 4"):
        check_planar_arm([1, 1])
    with pytest.raises(ValueError, match="non-negative"):
        check_planar_arm([1, -1, 1])
    with pytest.raises(ValueError, match="one \\[lo, hi\\] pair per joint"):
        check_planar_arm([1, 1, 1], artificial_limits=[[0, 1]])
    with pytest.raises(ValueError, match="lo <= hi"):
        check_planar_arm([1, 1, 1], artificial_limits=[[1, 0], [0, 1], [0, 1]])
    with pytest.raises(ValueError, match="inside its physical_limits"):
        check_planar_arm([1, 1, 1], physical_limits=[[-0.5, 0.5]] * 3,
                         artificial_limits=[[-1, 1]] * 3)
    with pytest.raises(ValueError, match="resolution"):
        planar_ftw([1, 1, 1], resolution=1)
    with pytest.raises(ValueError, match="lock_samples"):
        planar_ftw([1, 1, 1], lock_samples=1)
    with pytest.raises(ValueError, match="lock_method"):
        planar_ftw([1, 1, 1], resolution=8, lock_method="exact")
    with pytest.raises(ValueError, match="task points"):
        planar_tasks([1, 1, 1], [1.0, 2.0, 3.0])
    with pytest.raises(TypeError, match="ftdesign.arm.Arm"):
        failure_tolerant_workspace([1, 1, 1])
