"""The planar chain kernels: ranges, locking, exact membership against sampled forward and
inverse kinematics."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.ftw.planar._chain import (
    Chain,
    after_first_joint,
    arc_cos_range,
    arc_test,
    drop_zero_links,
    in_arc,
    is_full,
    lock_joint,
    radial_range,
    reach_member,
)

FULL = (-np.inf, np.inf)


def forward(chain: Chain, thetas: np.ndarray) -> np.ndarray:
    """End effector of ``chain`` at joint angles ``thetas`` (shape (m, k))."""
    cum = chain.heading + np.cumsum(thetas, axis=1)
    p = np.array(chain.base, float) + np.stack(
        [(np.asarray(chain.lengths) * np.cos(cum)).sum(1),
         (np.asarray(chain.lengths) * np.sin(cum)).sum(1)], axis=1)
    return p


def sample_in(limits, m, rng):
    out = []
    for lo, hi in limits:
        if is_full(lo, hi):
            out.append(rng.uniform(-np.pi, np.pi, m))
        else:
            out.append(rng.uniform(lo, hi, m))
    return np.stack(out, axis=1)


def test_in_arc_wraps_and_includes_ends():
    a = np.array([-1.0, 1.0, 1.0 + 2 * np.pi, 1.0001, -np.pi])
    assert in_arc(a, -1.0, 1.0).tolist() == [True, True, True, False, False]
    assert in_arc(a, -np.inf, np.inf).all()


@pytest.mark.parametrize("lo,hi", [(-0.5, 0.5), (2.0, 4.0), (-4.0, -2.5), (0.1, 6.2), (3.0, 3.0)])
def test_arc_cos_range_against_dense_samples(lo, hi):
    c = np.cos(np.linspace(lo, hi, 200001))
    cmin, cmax = arc_cos_range(lo, hi)
    assert cmin == pytest.approx(c.min(), abs=1e-9)
    assert cmax == pytest.approx(c.max(), abs=1e-9)


def test_lock_joint_keeps_the_forward_kinematics():
    rng = np.random.default_rng(3)
    lims = ((-1.0, 2.0), (-2.5, 0.5), (0.2, 2.0), (-1.0, 1.0))
    c = Chain((0.5, 0.4, 0.3, 0.2), lims, (0.1, -0.2), 0.3)
    th = sample_in(lims, 50, rng)
    for i in range(4):
        for k in range(5):
            lam = th[k, i]
            locked = lock_joint(c, i, lam)
            assert locked.k == 3
            # the point with joint i at lam (the others anywhere in range) is in its reach
            p = forward(c, th[k:k + 1])
            assert reach_member(locked, p)[0], (i, k)


def test_drop_zero_links_merges_ranges():
    c = drop_zero_links(Chain((0.0, 1.0, 0.0), ((0.0, 0.5), (0.0, 0.25), (-1.0, 1.0))))
    assert c.lengths == (1.0,)
    assert c.limits == ((0.0, 0.75),)


@pytest.mark.parametrize("lims", [
    (FULL, FULL, FULL),
    ((-1.0, 1.2), (-2.0, 0.5), (0.3, 2.5)),
    (FULL, (-2.0, 0.5), (0.3, 2.5)),
    ((-0.4, 0.4), FULL, (-0.5, 0.5)),
    ((2.0, 4.5), (-3.0, -1.0), FULL),
])
def test_reach_member_three_links_forward_and_sampled_inverse(lims):
    rng = np.random.default_rng(0)
    c = Chain((1.0, 0.8, 0.6), lims)
    # every forward-kinematics point is reachable
    p = forward(c, sample_in(lims, 2000, rng))
    assert reach_member(c, p).all()
    # random points: against the union over 2000 samples of joint 3 (an inner estimate)
    q = rng.uniform(-2.5, 2.5, (2000, 2))
    exact = reach_member(c, q)
    inner = np.zeros(len(q), bool)
    lo, hi = lims[2]
    for t in (np.linspace(-np.pi, np.pi, 600) if is_full(lo, hi) else np.linspace(lo, hi, 600)):
        inner |= reach_member(lock_joint(c, 2, t), q)
    assert not np.any(inner & ~exact)  # the inner estimate lies inside the exact set
    assert (exact & ~inner).sum() <= 3  # and misses only points at the boundary


def test_erosion_against_dense_lock_samples():
    rng = np.random.default_rng(1)
    c = Chain((1.0, 0.8, 0.6), (FULL, (-2.6, 2.6), (-2.0, 2.0)))
    q = rng.uniform(-2.5, 2.5, (2000, 2))
    lo, hi = -0.7, 0.4
    eroded = arc_test(q, after_first_joint(c), lo, hi, "erode")
    outer = np.ones(len(q), bool)
    for lam in np.linspace(lo, hi, 600):
        outer &= reach_member(lock_joint(c, 0, lam), q)
    assert not np.any(eroded & ~outer)
    assert (outer & ~eroded).sum() <= 3
    assert eroded.sum() > 25


def test_arc_test_refuses_bad_input():
    with pytest.raises(ValueError, match="two-link chain"):
        arc_test(np.zeros((1, 2)), Chain((1.0,), (FULL,)), 0.0, 1.0, "erode")
    with pytest.raises(ValueError, match="mode must be"):
        arc_test(np.zeros((1, 2)), Chain((1.0, 1.0), (FULL, FULL)), 0.0, 1.0, "open")


def test_radial_range_sampled_and_exact():
    exact = radial_range(Chain((1.0, 0.5, 0.2), (FULL, FULL, FULL)))
    assert exact == pytest.approx((0.3, 1.7), abs=1e-15)
    c = Chain((1.0, 0.5, 0.2), (FULL, (-1.0, 1.0), (0.0, 0.5)))
    rl, rh = radial_range(c, 360)
    t2, t3 = np.meshgrid(np.linspace(-1.0, 1.0, 801), np.linspace(0.0, 0.5, 201))
    th = np.stack([np.zeros(t2.size), t2.ravel(), t3.ravel()], axis=1)
    r = np.hypot(*forward(c, th).T)
    assert rl == pytest.approx(r.min(), abs=1e-6) and rh == pytest.approx(r.max(), abs=1e-6)
