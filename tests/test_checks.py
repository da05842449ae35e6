"""Every checker rejects bad input with a message naming argument, expectation and value."""

from __future__ import annotations

import numpy as np
import pytest

import ftdesign as ft
from ftdesign import checks


@pytest.mark.parametrize(
    "bad, exc, match",
    [
        ([[1.0, np.nan, 0.0]], ValueError, r"J must be finite, got NaN"),
        ([[1.0, np.inf, 0.0]], ValueError, r"J must be finite, got inf"),
        ([1.0, 2.0, 3.0], ValueError, r"J must have shape \(\.\.\., m, n\), got an array of shape \(3,\)"),
        ([[1.0, 0.0], [0.0, 1.0]], ValueError, r"fewer rows than columns.*got m=2, n=2"),
        ([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]], ValueError, r"got m=3, n=2"),
        ("abc", TypeError, r"J must be a numeric array, got a string"),
        ([[1.0, "x", 0.0]], TypeError, r"J must be a numeric array"),
        ([[1, 2], [3]], TypeError, r"J must be a numeric array"),
    ],
)
def test_check_jacobian_rejects(bad, exc, match):
    with pytest.raises(exc, match=match):
        checks.check_jacobian(bad)


@pytest.mark.parametrize(
    "bad, n, match",
    [
        ([0.1, -0.2, 0.3], 3, r"probabilities must be non-negative and not all zero, got \[0.1, -0.2, 0.3\]"),
        ([0.0, 0.0, 0.0], 3, r"non-negative and not all zero, got \[0, 0, 0\]"),
        ([0.1, 0.2], 3, r"must have one value per joint \(3\), got 2"),
        ([0.1, np.nan, 0.2], 3, r"probabilities must be finite, got NaN"),
        ([0.5, 1.5, 0.2], 3, r"probabilities must each be at most 1"),
        ([], None, r"non-empty 1-D"),
    ],
)
def test_check_probabilities_rejects(bad, n, match):
    with pytest.raises(ValueError, match=match):
        checks.check_probabilities(bad, n)


def test_check_sigma_and_failures_and_task_dim():
    with pytest.raises(ValueError, match="sigma must be a positive finite number, got 0.0"):
        checks.check_sigma(0)
    with pytest.raises(ValueError, match="sigma must be a positive finite number, got nan"):
        checks.check_sigma(float("nan"))
    with pytest.raises(TypeError, match="sigma must be a positive number, got 'a'"):
        checks.check_sigma("a")
    with pytest.raises(ValueError, match=r"failures must be between 1 and the degree of redundancy n - m = 1, got 2"):
        checks.check_failures(2, 3, 2)
    with pytest.raises(TypeError, match="failures must be an integer"):
        checks.check_failures(1.5, 3, 2)
    with pytest.raises(ValueError, match="task_dim must be at least 1, got 0"):
        checks.check_task_dim(0)
    with pytest.raises(TypeError, match="task_dim must be an integer"):
        checks.check_task_dim(2.0)


def test_check_transform_and_angles():
    with pytest.raises(ValueError, match=r"transform must be a 4x4 homogeneous transform, got shape \(3, 3\)"):
        checks.check_transform(np.eye(3))
    T = np.eye(4)
    T[0, 0] = 2
    with pytest.raises(ValueError, match="must have a rotation"):
        checks.check_transform(T)
    with pytest.raises(ValueError, match=r"q must have 3 joint values in its last axis, got shape \(2,\)"):
        checks.check_joint_angles([0.0, 1.0], 3)


def test_checks_reach_public_functions():
    with pytest.raises(ValueError, match="J must be finite"):
        ft.fault_tolerance([[1.0, np.nan, 0.0]])
    with pytest.raises(ValueError, match="probabilities must have one value per joint"):
        ft.analyze_jacobian([[1.0, 0.0, 1.0]], [0.5, 0.5])
    with pytest.raises(ValueError, match="failed must hold distinct joint indices"):
        ft.measures.reduced_jacobian([[1.0, 0.0, 1.0]], [3])
    with pytest.raises(ValueError, match="weights must be non-negative"):
        ft.nullspace.optimal_null_vector([0, 0])


@pytest.mark.parametrize("value, minimum, exc, match", [
    (0, 1, ValueError, "starts must be a positive integer, got 0"),
    (-1, 0, ValueError, "starts must be a non-negative integer, got -1"),
    (1, 2, ValueError, "starts must be an integer >= 2, got 1"),
    (2.0, 1, TypeError, "starts must be a positive integer, got 2.0"),
    (True, 1, TypeError, "got True"),
    ("3", 1, TypeError, "got '3'"),
])
def test_check_count_rejects(value, minimum, exc, match):
    with pytest.raises(exc, match=match):
        checks.check_count(value, "starts", minimum)


def test_check_count_accepts_numpy_integers():
    assert checks.check_count(np.int64(4), "samples") == 4
    assert type(checks.check_count(np.int64(4), "samples")) is int


@pytest.mark.parametrize("bad, match", [
    ([0.0, 1.0, 2.0], r"limits must give one \[lo, hi\] pair per joint \(2 pairs\), got \[0, 1, 2\]"),
    ([[0.0, np.nan], [0.0, 1.0]], r"limits must not contain NaN"),
    ([[0.0, 1.0], [1.0, -1.0]], r"limits of joint 1 must have lo <= hi, got \[ 1. -1.\]"),
])
def test_check_joint_limits_rejects(bad, match):
    with pytest.raises(ValueError, match=match):
        checks.check_joint_limits(bad, 2, "limits")


def test_check_joint_limits_accepts_flat_and_unlimited_pairs():
    out = checks.check_joint_limits([-1, 1, -np.inf, np.inf], 2)
    assert out.shape == (2, 2) and out.dtype == float
    assert out[1].tolist() == [-np.inf, np.inf]


def test_check_joint_limits_asks_for_finite_ranges_explicitly():
    """One checker of joint ranges: +-inf by default, finite (lo < hi) and at most a turn
    wide only when the caller asks (the family study samples inside every range)."""
    assert checks.check_joint_limits([-np.inf, np.inf], 1).tolist() == [[-np.inf, np.inf]]
    with pytest.raises(ValueError, match="needs finite ranges"):
        checks.check_joint_limits([-np.inf, np.inf], 1, finite=True)
    with pytest.raises(ValueError, match="needs finite ranges"):
        checks.check_joint_limits([0.5, 0.5], 1, finite=True)
    with pytest.raises(ValueError, match="at most 6.28319 wide"):
        checks.check_joint_limits([0.0, 7.0], 1, max_width=2 * np.pi)
    # a full turn typed in degrees comes back a few ulps wide of 2 pi: accepted
    full = np.radians([-180.0, 180.0]) * (1 + 1e-15)
    assert checks.check_joint_limits(full, 1, finite=True, max_width=2 * np.pi).shape == (1, 2)
