"""VelocityAnalysis: F_v = sum_S w_S r_S, the worst cases, limiting directions, the record."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.measures import concatenate_rows, take_rows
from ftdesign.probabilities import failure_set_weights
from ftdesign.velocity import VelocityAnalysis, analyze_velocity, guaranteed_speed


def test_weighted_like_eq3():
    rng = np.random.default_rng(2)
    J = rng.normal(size=(5, 3, 7))
    hi = rng.uniform(0.5, 2.0, 7)
    p = rng.uniform(0.0, 0.1, 7)
    a = analyze_velocity(J, hi, probabilities=p, failures=2)
    r = guaranteed_speed(J, hi, failures=2)
    np.testing.assert_array_equal(a.guaranteed_speed, r)
    w = failure_set_weights(p, 7, 2)
    np.testing.assert_allclose(a.fault_tolerance_velocity, r @ w, rtol=1e-14)
    np.testing.assert_array_equal(a.worst_case_velocity, r.min(axis=-1))
    assert a.shape == (5,) and a.limiting_direction.shape == (5, 3)
    # the worst set's direction: r_min * u is on the boundary of its polytope
    np.testing.assert_allclose(np.linalg.norm(a.limiting_direction, axis=-1), 1.0)


def test_speed_before_failure_bounds_every_set():
    rng = np.random.default_rng(3)
    J = rng.normal(size=(10, 3, 6))
    a = analyze_velocity(J, 1.0)
    assert np.all(a.guaranteed_speed <= a.speed_before_failure[:, None] + 1e-12)


def test_possible_worst_case_ignores_joints_that_never_fail():
    J = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
    a = analyze_velocity(J, 1.0, probabilities=[0.1, 0.1, 0.0])
    assert a.worst_case_velocity == pytest.approx(np.sqrt(0.5))
    assert a.worst_case_velocity_possible == pytest.approx(np.sqrt(0.5))
    b = analyze_velocity(J, 1.0, probabilities=[0.0, 0.0, 0.1])
    assert b.fault_tolerance_velocity == pytest.approx(1.0)
    assert b.worst_case_velocity_possible == pytest.approx(1.0)


def test_record():
    J = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
    a = analyze_velocity(np.stack([J, 2 * J]), [1.0, 1.0, 2.0], [-1.0, -0.5, -2.0])
    one = a.sample(1)
    assert isinstance(one, VelocityAnalysis) and one.shape == ()
    d = one.to_dict()
    json.dumps(d)
    assert set(d) >= {"guaranteed_speed", "fault_tolerance_velocity", "worst_case_velocity",
                      "limiting_direction", "velocity_limits"}
    assert d["velocity_limits"]["lower"] == [-1.0, -0.5, -2.0]
    np.testing.assert_allclose(d["guaranteed_speed"], 2 * a.guaranteed_speed[0], rtol=1e-14)
    assert "fault_tolerance_velocity=" in repr(one) and "2 Jacobians" in repr(a) and "<table>" in a._repr_html_()
    with pytest.raises(ValueError, match="single Jacobian"):
        a.to_dict()
    with pytest.raises(ValueError, match="stack"):
        one.sample(0)


def test_full_task_length_scale():
    from ftdesign.kinematics.task import task_jacobian, task_space

    rng = np.random.default_rng(4)
    J6 = rng.normal(size=(6, 8))
    hi = rng.uniform(1.0, 2.0, 8)
    r1 = analyze_velocity(task_jacobian(J6, task_space("full")), hi).guaranteed_speed
    rL = analyze_velocity(task_jacobian(J6, task_space("full", length_scale=0.5)),
                          hi).guaranteed_speed
    assert not np.allclose(r1, rL)  # mixing metres and radians: L changes the answer
    # the linear rows alone scale exactly by 1 / L
    rp1 = guaranteed_speed(J6[:3], hi)
    rpL = guaranteed_speed(task_jacobian(J6, task_space("position", length_scale=0.5)), hi)
    np.testing.assert_allclose(rpL, rp1 / 0.5, rtol=1e-12)


def test_samples_and_chunks():
    rng = np.random.default_rng(6)
    J = rng.normal(size=(9, 3, 6))
    whole = analyze_velocity(J, 1.5, probabilities=np.arange(1.0, 7.0) / 10)
    parts = [analyze_velocity(J[a:b], 1.5, probabilities=np.arange(1.0, 7.0) / 10)
             for a, b in ((0, 4), (4, 5), (5, 9))]
    joined = concatenate_rows(parts)
    for name in ("guaranteed_speed", "limiting_directions", "fault_tolerance_velocity",
                 "worst_case_velocity", "jacobian"):
        np.testing.assert_array_equal(getattr(joined, name), getattr(whole, name))
    d = whole.sample_dict(7)
    assert list(d) == ["guaranteed_speed", "fault_tolerance_velocity", "worst_case_velocity",
                       "limiting_direction"]
    one = whole.sample(7).to_dict()
    assert all(d[k] == one[k] for k in d)
    picked = take_rows(whole, [2, 7])
    np.testing.assert_array_equal(picked.guaranteed_speed, whole.guaranteed_speed[[2, 7]])
    np.testing.assert_array_equal(picked.jacobian, J[[2, 7]])
    with pytest.raises(ValueError, match="flat stack"):
        whole.sample(0).sample_columns()
