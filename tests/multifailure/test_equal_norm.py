"""The equal-norm planar 4R family (Fig. 3(a)) and the random-start study.

The family's objectives are checked against the closed forms derived by hand in the
docstring of ``multifailure.closed_form``; the study against a direct call of the optimizer
on the same starts.
"""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ftdesign.measures import failure_sets, post_failure_sigma_min
from ftdesign.multifailure import (
    RM4R_WEIGHTED,
    RM4R_WORST,
    design_multiple_failures,
    objective_value,
    optimize_isotropic_jacobians,
    random_stiefel,
    roberts_maciejewski_4r,
)
from ftdesign.multifailure.equal_norm import (
    column_line_gaps,
    equal_norm_best_spacing,
    equal_norm_design,
    perpendicular_failure_pairs,
)
from ftdesign.multifailure.random_starts import RandomStartStudy, random_start_study
from ftdesign.tolerances import ATOL_EXACT_CONSTRUCTION, ATOL_OPTIMIZED_OBJECTIVE


def test_family_is_isotropic_with_equal_norms_and_lines_d_apart():
    d = np.linspace(0.0, np.pi / 2, 37)
    J = equal_norm_design(d, alpha=0.3, sigma=2.0)
    assert J.shape == (37, 2, 4)
    JJt = J @ np.swapaxes(J, -1, -2)
    assert np.max(np.abs(JJt - 4.0 * np.eye(2))) <= ATOL_EXACT_CONSTRUCTION
    assert np.max(np.abs(np.linalg.norm(J, axis=-2) - 2.0 / np.sqrt(2))) <= ATOL_EXACT_CONSTRUCTION
    # columns 1 and 2 perpendicular; the lines of columns 1 and 3 are d apart
    c1, c2, c3 = J[..., 0], J[..., 1], J[..., 2]
    assert np.max(np.abs(np.sum(c1 * c2, axis=-1))) <= ATOL_EXACT_CONSTRUCTION
    cos13 = np.abs(np.sum(c1 * c3, axis=-1)) / 2.0
    assert np.max(np.abs(cos13 - np.abs(np.cos(d)))) <= ATOL_EXACT_CONSTRUCTION


def test_family_objectives_match_the_closed_forms():
    """closed_form docstring: F(d) = (sqrt2/6)(1 + (sqrt2 - 1) sin(d/2) + cos(d/2)) and
    W(d) = sqrt((1 - max(|cos d|, |sin d|)) / 2), for d in [0, pi/2]."""
    d = np.linspace(0.0, np.pi / 2, 721)
    J = equal_norm_design(d, alpha=-1.1)
    F = objective_value(J, None, 2, "weighted")
    W = objective_value(J, None, 2, "worst")
    F_hand = np.sqrt(2) / 6 * (1 + (np.sqrt(2) - 1) * np.sin(d / 2) + np.cos(d / 2))
    W_hand = np.sqrt((1 - np.maximum(np.abs(np.cos(d)), np.abs(np.sin(d)))) / 2)
    assert np.max(np.abs(F - F_hand)) <= ATOL_EXACT_CONSTRUCTION
    assert np.max(np.abs(W - W_hand)) <= ATOL_EXACT_CONSTRUCTION


@pytest.mark.parametrize("kind, best", [("weighted", RM4R_WEIGHTED), ("worst", RM4R_WORST)])
def test_best_spacing_is_45_degrees(kind, best):
    d = equal_norm_best_spacing(kind)
    assert d == pytest.approx(np.pi / 4, abs=1e-12)
    value = objective_value(equal_norm_design(d), None, 2, kind)
    assert abs(float(value) - best) <= ATOL_EXACT_CONSTRUCTION
    # a grid without pi/4 lands on a neighbour
    assert abs(equal_norm_best_spacing(kind, 10) - np.pi / 4) <= np.pi / 18


@pytest.mark.parametrize("call, error, match", [
    (lambda: equal_norm_best_spacing("best"), ValueError, "objective"),
    (lambda: equal_norm_best_spacing("worst", 1), ValueError, "samples must be an integer"),
    (lambda: equal_norm_design(0.1, sigma=-1.0), ValueError, "sigma"),
    (lambda: column_line_gaps(np.eye(3)), ValueError, r"shape \(\.\.\., 2, n\)"),
])
def test_family_errors(call, error, match):
    with pytest.raises(error, match=match):
        call()


@given(st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=6), st.floats(-np.pi, np.pi),
       st.data())
def test_line_gaps_sum_to_pi_and_ignore_signs_and_rotation(angles, rot, data):
    t = np.array(angles)
    J = np.vstack([np.cos(t), np.sin(t)]) * np.linspace(0.5, 2.0, t.size)
    gaps = column_line_gaps(J)
    assert gaps.sum() == pytest.approx(np.pi, abs=1e-12) and np.all(gaps >= 0)
    signs = np.array(data.draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=t.size,
                                        max_size=t.size)))
    R = np.array([[np.cos(rot), -np.sin(rot)], [np.sin(rot), np.cos(rot)]])
    other = column_line_gaps(R @ J * signs)
    # the same multiset of gaps, up to a cyclic shift
    assert np.allclose(np.sort(gaps), np.sort(other), atol=1e-9)


def test_line_gaps_batched():
    J = np.stack([roberts_maciejewski_4r(), equal_norm_design(0.2)])
    gaps = column_line_gaps(J)
    assert gaps.shape == (2, 4)
    np.testing.assert_allclose(gaps[0], np.pi / 4, atol=1e-12)
    np.testing.assert_allclose(np.sort(gaps[1]), np.sort([0.2, np.pi / 2 - 0.2] * 2), atol=1e-12)


def test_perpendicular_pairs_of_the_fig3a_design():
    d = design_multiple_failures(2, [0.1] * 4, failures=2, starts=4, seed=0)
    pairs = perpendicular_failure_pairs(d)
    assert pairs.shape == (2, 2)
    # the two pairs are disjoint and their remaining columns are perpendicular
    assert set(pairs[0]).isdisjoint(pairs[1])
    for S in pairs:
        rest = np.delete(d.jacobian, S, axis=1)
        assert abs(rest[:, 0] @ rest[:, 1]) <= 1e-6
    # scaled by sigma
    J = roberts_maciejewski_4r(3.0)
    fake = SimpleNamespace(failure_sets=failure_sets(4, 2), sigma=3.0,
                           post_failure_sigma_min=post_failure_sigma_min(J, 2))
    assert perpendicular_failure_pairs(fake).tolist() == [[0, 2], [1, 3]]


def test_perpendicular_pairs_needs_two_failures():
    d = design_multiple_failures(2, [0.2, 0.3, 0.5], failures=1)
    with pytest.raises(ValueError, match="two simultaneous failures"):
        perpendicular_failure_pairs(d)


def test_random_start_study_matches_the_optimizer_on_the_same_starts():
    calls = []
    study = random_start_study(2, 4, 2, starts=6, seed=5,
                               progress=lambda done, total: calls.append((done, total)))
    assert isinstance(study, RandomStartStudy)
    assert study.starts == 6 and study.objectives == ("weighted", "worst")
    assert calls == [(1, 2), (2, 2)]
    J0 = random_stiefel(4, 2, 6, np.random.default_rng(5)).swapaxes(-1, -2)
    for kind in ("weighted", "worst"):
        _, values = optimize_isotropic_jacobians(J0, None, failures=2, objective=kind)
        np.testing.assert_array_equal(study.optimized[kind], values)
        np.testing.assert_array_equal(study.initial[kind], objective_value(J0, None, 2, kind))
        assert np.all(study.optimized[kind] >= study.initial[kind] - 1e-12)
    best = study.optimized["weighted"].max()
    assert study.excess("weighted", best) == 0.0
    assert study.reached("weighted", best) == int(np.sum(
        study.optimized["weighted"] >= best - ATOL_OPTIMIZED_OBJECTIVE))
    assert study.reached("weighted", best + 1.0) == 0
    assert study.exceeding("weighted", best) == 0
    assert study.exceeding("weighted", best - 1.0) == 6
    doc = json.loads(json.dumps(study.to_dict()))
    assert doc["starts"] == 6 and doc["probabilities"] is None
    assert len(doc["optimized"]["worst"]) == 6


def test_random_start_study_with_probabilities_and_errors():
    study = random_start_study(2, 4, 2, starts=2, seed=0, probabilities=[0.1, 0.2, 0.3, 0.4],
                               objectives=["worst"])
    assert study.objectives == ("worst",)
    assert study.to_dict()["probabilities"] == [0.1, 0.2, 0.3, 0.4]
    with pytest.raises(ValueError, match="starts must be a positive integer"):
        random_start_study(2, 4, 2, starts=0)
    with pytest.raises(ValueError, match="failures must be between"):
        random_start_study(2, 4, 3, starts=2)
    with pytest.raises(ValueError, match="at least one objective"):
        random_start_study(2, 4, 2, starts=2, objectives=[])
    with pytest.raises(ValueError, match="objective"):
        study.reached("best", 0.0)
