"""Issue 23 item 3: adaptive lock sampling and an honest [inner, outer] per spatial volume.

The interval at resolution r with m lock angles must hold the value at 2r with the next
nested count 2m - 1 (same refinement), on a 4R arm with closed forms (8^3 with 5 angles
against 16^3 with 9) and on the Panda (slow: 16^3 with 9 against 32^3 with 17).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign.ftw.spatial import spatial_workspace
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.schemas import load_schema

L2, L3, L4 = 0.5, 0.4, 0.1
ARM_4R = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(L2, 0.0, 0.0), DHLink(L3, 0.0, 0.0),
                  DHLink(L4, 0.0, 0.0)), name="4R")

# joint 4 locked anywhere in [1, 4] rad: the merged link |L3 + L4 e^{i lambda}| is shortest
# (0.3) at lambda = pi, inside the range and not a sampled angle
A_4R = [[-np.pi, np.pi]] * 3 + [[1.0, 4.0]]


@pytest.fixture(scope="module")
def chain_4r():
    return dh_chain(ARM_4R)


def _closed_forms() -> tuple[float, float]:
    """|W(A)| and |T_4(A)| of the 4R with A_4 = [1, 4]: W is the shell |L2 - L| <= |x| <=
    L2 + L over L in [L(pi), L(1)] (joints 1-3 free), T_4 the intersection of the shells of
    every lock angle, [L2 - L(pi), L2 + L(pi)]."""
    L = np.abs(L3 + L4 * np.exp(1j * np.linspace(1.0, 4.0, 200001)))
    w = 4 / 3 * np.pi * ((L2 + L.max()) ** 3 - max(L2 - L.max(), 0.0) ** 3)
    t4 = 4 / 3 * np.pi * ((L2 + L.min()) ** 3 - (L2 - L.min()) ** 3)
    return w, t4


def _values(r):
    return [r.pre_failure_measure, r.ftw_measure, *r.tolerant_measure,
            r.expected_tolerant_measure]


def _intervals(r):
    iv = r.budget.intervals
    return [iv.pre_failure, iv.ftw, *iv.tolerant, iv.expected_tolerant]


@pytest.fixture(scope="module")
def coarse_and_fine(chain_4r):
    kw = {"artificial_limits": A_4R, "lock_refinement": 2, "seed": 1}
    return (spatial_workspace(chain_4r, resolution=8, lock_samples=5, **kw),
            spatial_workspace(chain_4r, resolution=16, lock_samples=9, **kw))


def test_the_interval_holds_the_value_at_twice_the_resolution_4r(coarse_and_fine):
    coarse, fine = coarse_and_fine
    for (lo, hi), v, name in zip(_intervals(coarse), _values(fine),
                                 ["W", "FTW", "T1", "T2", "T3", "T4", "R"], strict=True):
        assert lo <= v <= hi, (name, lo, v, hi)
    w, t4 = _closed_forms()
    lo, hi = coarse.budget.intervals.pre_failure
    assert lo <= w <= hi
    lo, hi = coarse.budget.intervals.tolerant[3]
    assert lo <= t4 <= hi


def test_intervals_are_ordered_around_the_value_and_in_the_document(coarse_and_fine):
    coarse, _ = coarse_and_fine
    for (lo, hi), v in zip(_intervals(coarse), _values(coarse), strict=True):
        assert 0 <= lo <= v <= hi
    doc = coarse.to_dict()
    assert doc["tolerant_area_interval"][3] == list(coarse.budget.intervals.tolerant[3])
    assert doc["ftw_area_interval"] == list(coarse.budget.intervals.ftw)
    lr = doc["details"]["lock_refinement"]
    assert lr["max_levels"] == 2 and 0 <= lr["levels"] <= 2
    assert doc["details"]["lock_angles"] == lr["lock_angles"]
    jsonschema = pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")
    schema = load_schema("workspace")
    for key in ("pre_failure_area_interval", "tolerant_area_interval", "ftw_area_interval",
                "expected_tolerant_area_interval"):
        jsonschema.validate(doc[key], schema["properties"][key] | {"$defs": schema["$defs"]})


def test_bisection_only_narrows_and_keeps_the_first_angles(chain_4r):
    """The lock angles of the plain run are among the refined run's, the refined T_i inside
    W(A) are subsets of the plain ones, and bisection leaves fewer voxels undecided."""
    A = [[-np.pi, np.pi], [-1.0, 1.0], [-np.pi, np.pi], [1.0, 4.0]]
    kw = {"artificial_limits": A, "resolution": 10, "lock_samples": 5}
    plain = spatial_workspace(chain_4r, **kw)
    refined = spatial_workspace(chain_4r, lock_refinement=2, **kw)
    W = plain.pre_failure
    assert np.array_equal(W, refined.pre_failure)
    assert np.all((refined.tolerant & W) <= (plain.tolerant & W))
    lr = refined.budget.lock_refinement
    assert sum(lr.added) > 0
    assert lr.lock_angles == tuple(5 + a for a in lr.added)
    assert plain.budget.lock_refinement.added == (0, 0, 0, 0)
    for a, b in zip(refined.budget.intervals.lock_excess, plain.budget.intervals.lock_excess,
                    strict=True):
        assert a <= b + 1e-12


@settings(max_examples=3, deadline=None)
@given(lo=st.floats(-2.5, 0.0), width=st.floats(0.2, 2.5), cut=st.floats(0.1, 0.9))
def test_bounds_are_monotone_in_the_lock_range(chain_4r, lo, width, cut):
    """For B inside A: inner(T_i(A)) <= outer(T_i(B)) (the true T_i(A) lies in the true
    T_i(B)); R(A) <= |W(A)|; FTW inside every T_i."""
    A = [[-2.0, 2.0], [-1.5, 1.5], [-2.5, 2.5], [lo, lo + width]]
    B = [row[:] for row in A]
    B[3] = [lo + cut * width / 2, lo + width - cut * width / 2]
    kw = {"resolution": 8, "lock_samples": 3, "lock_refinement": 1}
    ra = spatial_workspace(chain_4r, artificial_limits=A, **kw)
    rb = spatial_workspace(chain_4r, artificial_limits=B, **kw)
    assert ra.budget.intervals.tolerant[3][0] <= rb.budget.intervals.tolerant[3][1] + 1e-12
    for r in (ra, rb):
        assert r.expected_tolerant_measure <= r.pre_failure_measure + 1e-12
        assert np.all(r.ftw <= r.tolerant)
        for (a, b), v in zip(_intervals(r), _values(r), strict=True):
            assert a <= v <= b


@pytest.mark.slow
def test_the_panda_interval_holds_the_finer_value():
    """The Panda at A = C (the issue's T_3 case: the lock angles near +-90 deg of joint 3
    lower T_3, which 17 angles miss): the intervals at 16^3 with 9 lock angles hold the
    volumes at 32^3 with 17."""
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign.interop import load_urdf
    from tests._extras import example_urdf

    try:
        chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    except FileNotFoundError:
        pytest.skip("example-robot-data is not installed")
    coarse = spatial_workspace(chain, resolution=16, lock_samples=9, lock_refinement=3,
                               workers=2)
    fine = spatial_workspace(chain, resolution=32, lock_samples=17, lock_refinement=3,
                             workers=2)
    for (lo, hi), v in zip(_intervals(coarse), _values(fine), strict=True):
        assert lo <= v <= hi, (lo, v, hi)
