"""Issue 23 item 2 (Python part): a point is guaranteed only when margins cover every gap.

The 4R arm cannot guarantee any point off its vertical axis: with joint 1 locked the arm
stays in one vertical plane, so T_1 has no interior. On the Panda, a point reported as
guaranteed is checked by an independent inverse kinematics (scipy on pinocchio's forward
kinematics) at 33 lock angles per joint.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import least_squares

from ftdesign.ftw.spatial import check_spatial_arm, guarantee_points
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot

ARM_4R = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(0.5, 0.0, 0.0), DHLink(0.4, 0.0, 0.0),
                  DHLink(0.1, 0.0, 0.0)), name="4R")


def test_4r_points_fail_at_joint_1_or_outside_w():
    A = [[-0.5, 0.5], [-0.5, 1.0], [-1.0, 1.0], [-0.6, 0.6]]
    g = guarantee_points(dh_chain(ARM_4R), [[0.9, 0.0, 0.2], [3.0, 0.0, 0.0]],
                         artificial_limits=A, lock_samples=3, levels=1)
    assert g.guaranteed.tolist() == [False, False]
    assert g.failed_joint.tolist() == [0, 4]  # T_1 has no interior; 3 m is beyond reach
    assert g.in_pre_failure.tolist() == [True, False]
    doc = g.to_dict()
    assert doc["points"][0]["failed_joint"] == 1 and doc["points"][1]["failed_joint"] is None
    with pytest.raises(ValueError, match="3 coordinates"):
        guarantee_points(dh_chain(ARM_4R), [[0.5, 0.0]])


def _independent(chain, C, x, joint, lams, rng, starts=24):
    """Largest IK residual over the lock angles ``lams`` of ``joint`` (scipy, own loop).

    Each angle starts from the previous angle's solution (continuation along the lock
    grid), then from random configurations inside C until one reaches ``x``.
    """
    free = [j for j in range(chain.n) if j != joint]
    lo, hi = C[free, 0], C[free, 1]
    worst, warm = 0.0, None
    for lam in lams:
        def full(z, lam=lam):
            q = np.empty(chain.n)
            q[free], q[joint] = z, lam
            return q

        def f(z):
            return chain.forward_kinematics(full(z))[:3, 3] - x

        def jac(z):  # the chain's own (pinocchio) Jacobian, linear rows, free columns
            return chain.jacobian(full(z))[:3, free]

        best, seeds = np.inf, ([] if warm is None else [warm])
        seeds += [lo + rng.random(len(free)) * (hi - lo) for _ in range(starts)]
        for z in seeds:
            sol = least_squares(f, z, jac=jac, bounds=(lo, hi))
            if float(np.linalg.norm(sol.fun)) < best:
                best, warm = float(np.linalg.norm(sol.fun)), sol.x
            if best < 1e-7:
                break
        worst = max(worst, best)
    return worst


@pytest.mark.slow
def test_panda_guaranteed_points_pass_an_independent_check():
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign.interop import load_urdf
    from tests._extras import example_urdf

    try:
        chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    except FileNotFoundError:
        pytest.skip("example-robot-data is not installed")
    # the optimized A of the 'ftw' objective (docs/workspace.md), in degrees
    A = np.radians([[-83.0, 145.3], [-75.8, -69.4], [-145.3, 134.9], [-106.1, -106.1],
                    [-20.8, 20.8], [53.0, 188.0], [-166.0, 166.0]])
    sa = check_spatial_arm(chain, artificial_limits=A)
    C = np.asarray(sa.physical_limits)
    # points of FTW(A): the tool points at a few configurations inside A
    q = A[:, 0] + np.array([[0.5], [0.3], [0.7]]) * (A[:, 1] - A[:, 0])
    x = np.stack([chain.forward_kinematics(v)[:3, 3] for v in q])
    g = guarantee_points(chain, x, artificial_limits=A, lock_samples=9, levels=3)
    assert g.guaranteed.any(), g.failed_joint
    rng = np.random.default_rng(0)
    for j in np.flatnonzero(g.guaranteed):
        for i in range(chain.n):
            lams = np.linspace(A[i, 0], A[i, 1], 33 if A[i, 1] > A[i, 0] else 1)
            worst = _independent(chain, C, g.points[j], i, lams, rng)
            assert worst < 1e-6, (j, i, worst)
    assert g.margin[g.guaranteed].min() > 0
