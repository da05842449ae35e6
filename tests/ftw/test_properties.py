"""Hypothesis properties of the planar failure-tolerant workspace (issue 13):
R(A) <= |W(A)|; FTW(A) lies in every T_i(A); shrinking A never shrinks a T_i(A); weights
on one joint give R = |W ∩ T_i|; and membership agrees with forward kinematics."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign.ftw.planar import planar_ftw, planar_membership
from ftdesign.ftw.planar.closed_form import annuli_area, full_turn_annuli

RES = 24


@st.composite
def arms(draw, n=3):
    """Positive link lengths (total 1) and artificial limits A (radians)."""
    raw = np.array([draw(st.floats(0.05, 1.0)) for _ in range(n)])
    lengths = raw / raw.sum()
    A = []
    for _ in range(n):
        c = draw(st.floats(-np.pi, np.pi))
        h = draw(st.floats(0.05, np.pi))
        A.append((c - h, c + h))
    return lengths, np.array(A)


@st.composite
def probabilities(draw, n=3):
    p = np.array([draw(st.floats(0.0, 1.0)) for _ in range(n)])
    if p.sum() < 1e-3:
        p[draw(st.integers(0, n - 1))] = 0.5
    return p


@settings(max_examples=25)
@given(arms(), probabilities())
def test_expected_area_is_at_most_the_workspace(arm, p):
    lengths, A = arm
    r = planar_ftw(lengths, p, artificial_limits=A, resolution=RES)
    assert r.expected_tolerant_measure <= r.pre_failure_measure + 1e-12
    assert 0.0 <= r.expected_fraction <= 1.0
    assert r.ftw_measure <= r.tolerant_measure.min() + 1e-12


@settings(max_examples=25)
@given(arms())
def test_ftw_lies_in_every_tolerant_set(arm):
    lengths, A = arm
    r = planar_ftw(lengths, artificial_limits=A, resolution=RES)
    for i in range(3):
        assert not np.any(r.ftw & ~r.tolerant[i])
    assert not np.any(r.ftw & ~r.pre_failure)


@settings(max_examples=25)
@given(arms(), st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6))
def test_shrinking_a_never_shrinks_a_tolerant_set(arm, fractions):
    lengths, A = arm
    f = np.array(fractions).reshape(3, 2)
    # a sub-interval of each A_i
    width = A[:, 1] - A[:, 0]
    lo = A[:, 0] + width * np.minimum(f[:, 0], f[:, 1])
    hi = A[:, 0] + width * np.maximum(f[:, 0], f[:, 1])
    B = np.stack([lo, hi], axis=1)
    big = planar_ftw(lengths, artificial_limits=A, resolution=RES)
    small = planar_ftw(lengths, artificial_limits=B, resolution=RES)
    assert not np.any(big.tolerant & ~small.tolerant)  # T_i(B) contains T_i(A)
    assert not np.any(small.pre_failure & ~big.pre_failure)  # W(B) lies in W(A)


@settings(max_examples=20)
@given(arms(), st.integers(0, 2))
def test_weight_on_one_joint_gives_its_tolerant_area(arm, i):
    lengths, A = arm
    p = np.zeros(3)
    p[i] = 0.7
    r = planar_ftw(lengths, p, artificial_limits=A, resolution=RES)
    assert r.expected_tolerant_measure == r.tolerant_measure[i]
    assert r.expected_tolerant_measure == float((r.pre_failure & r.tolerant[i]).sum()) \
        * r.grid.cell_measure


@settings(max_examples=20)
@given(arms(), st.integers(0, 2**32 - 1))
def test_forward_kinematics_points_are_members(arm, seed):
    lengths, A = arm
    rng = np.random.default_rng(seed)
    th = rng.uniform(A[:, 0], A[:, 1], (50, 3))
    cum = np.cumsum(th, axis=1)
    pts = np.stack([(lengths * np.cos(cum)).sum(1), (lengths * np.sin(cum)).sum(1)], 1)
    W, T = planar_membership(lengths, pts, artificial_limits=A)
    assert W.all()
    # a point in T_i is reached with joint i locked at a random angle of A_i: check one
    # lock angle per point by the IK of the other two joints
    for i in range(3):
        for k in np.flatnonzero(T[i])[:5]:
            lam = rng.uniform(*A[i])
            lims = np.tile([-np.inf, np.inf], (3, 1))
            lims[i] = (lam, lam)
            w, _ = planar_membership(lengths, pts[k:k + 1], artificial_limits=np.where(
                np.isfinite(lims), lims, [[-np.pi, np.pi]] * 3))
            assert w[0]


@settings(max_examples=40)
@given(st.lists(st.floats(0.01, 1.0), min_size=3, max_size=3))
def test_full_turns_never_give_an_ftw_area(raw):
    assert annuli_area(full_turn_annuli(raw)["FTW"]) <= 1e-12
