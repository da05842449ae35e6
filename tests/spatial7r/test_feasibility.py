"""The 7R feasibility study and its CLI (beyond the paper)."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.spatial7r.feasibility import feasibility_study


@pytest.fixture(scope="module")
def study():
    return feasibility_study(3, seed=2, starts=8, nearest_starts=1)


def test_study_shapes_and_consistency(study):
    assert study.weights.shape == (3, 7)
    assert np.allclose(study.weights.sum(axis=1), 1.0)
    assert np.all(study.distance[study.exact] == 0)
    assert np.all(study.distance[~study.exact] > 0)
    assert np.allclose(study.nearest.sum(axis=1), 1.0)
    c, P = study.principal_axes()
    assert np.allclose(P @ P.T, np.eye(2), atol=1e-12)
    assert np.allclose(P.sum(axis=1), 0, atol=1e-12)


def test_study_deterministic(study):
    again = feasibility_study(3, seed=2, starts=8, nearest_starts=1)
    assert np.array_equal(again.weights, study.weights)
    assert np.array_equal(again.exact, study.exact)


def test_plot(study):
    from ftdesign.plotting.spatial7r import plot_feasibility

    axes = plot_feasibility(study, reference={"x": np.arange(1, 8)})
    assert axes[0].get_xlabel() and axes[1].get_ylabel()


@pytest.mark.parametrize("kwargs, match", [
    ({"samples": 0}, "samples must be a positive integer"),
    ({"samples": 1, "n": 6}, "at least 7"),
    ({"samples": 1, "concentration": -1.0}, "concentration must be positive"),
])
def test_study_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        feasibility_study(**kwargs)
