"""Issue 23 item 0: a spatial task point is decided at the point, right, whatever the seed.

The case of the issue: the positioning design of ``design --robot positioning
--probabilities 1 1 1 1``, C = q* +- 120 deg, A = q* +- 20 deg, and one task point that
inverse kinematics reaches at every lock angle of joint 1 (the nearest pool configurations
all lie on another branch, a local minimum, so the old search missed it at one lock angle
for seed 0 and not for seeds 1 and 2).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import least_squares

from ftdesign.cli.main import main
from ftdesign.ftw import evaluate_tasks, failure_tolerant_workspace
from ftdesign.ftw.spatial import check_spatial_arm
from ftdesign.ftw.spatial._arm import lock_values, moving_joints
from ftdesign.ftw.spatial._pointwise import point_memberships
from ftdesign.interop.arm import RobotInput, load_arm
from ftdesign.tolerances import TASK_RTOL

C_DEG = [-10.529, 229.471, -52.208, 187.792, -263.191, -23.191, -171.887, 68.113]
A_DEG = [89.471, 129.471, 47.792, 87.792, -163.191, -123.191, -71.887, -31.887]
POINT = np.array([[-0.45326968908364895, 0.8257395248559396, -0.3199986710583098]])


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    path = tmp_path_factory.mktemp("design") / "positioning.json"
    from contextlib import redirect_stdout
    from io import StringIO

    buf = StringIO()
    with redirect_stdout(buf):
        code = main(["design", "--robot", "positioning", "--probabilities", "1", "1", "1", "1",
                     "--json"])
    assert code == 0
    path.write_text(buf.getvalue())
    return load_arm(RobotInput(design=str(path)), joint_limits=C_DEG, artificial_limits=A_DEG)


def _independent_residual(arm, x, joint, lam, starts, rng):
    """Smallest |f(q) - x| over ``starts`` bounded trust-region solves (scipy), joint
    ``joint`` locked at ``lam``, the others inside C: an IK independent of the package's."""
    sa = check_spatial_arm(arm.chain, physical_limits=arm.physical_limits,
                           artificial_limits=arm.artificial_limits)
    C = np.asarray(sa.physical_limits)
    free = [j for j in range(arm.n) if j != joint]
    lo, hi = C[free, 0], C[free, 1]

    def f(z):
        q = np.empty(arm.n)
        q[free], q[joint] = z, lam
        return arm.chain.forward_kinematics(q)[:3, 3] - x

    best = np.inf
    for _ in range(starts):
        z0 = lo + rng.random(len(free)) * (hi - lo)
        best = min(best, float(np.linalg.norm(least_squares(f, z0, bounds=(lo, hi)).fun)))
        if best < 1e-8:
            break
    return best


def test_the_issue_point_is_tolerant_to_joints_1_3_4_whatever_the_seed(arm):
    for seed in (0, 1, 2):
        ev = evaluate_tasks(arm, POINT, lock_samples=17, seed=seed)
        assert bool(ev.in_pre_failure[0])
        assert ev.tolerant[:, 0].tolist() == [True, False, True, True], seed


def test_the_per_point_decision_agrees_with_an_independent_ik(arm):
    """Joint 1: scipy reaches the point at every one of the 17 lock angles (as does the
    package); joint 2: at its lowest lock angle the point stays over 0.1 m away."""
    rng = np.random.default_rng(3)
    sa = check_spatial_arm(arm.chain, physical_limits=arm.physical_limits,
                           artificial_limits=arm.artificial_limits)
    lams = lock_values(sa, 0, 17, moving_joints(sa))
    res = [_independent_residual(arm, POINT[0], 0, lam, 64, rng) for lam in lams]
    assert max(res) < 1e-7
    lam2 = lock_values(sa, 1, 17, moving_joints(sa))[0]
    assert _independent_residual(arm, POINT[0], 1, lam2, 16, rng) > 0.1
    ev = evaluate_tasks(arm, POINT, lock_samples=17, seed=0)
    assert ev.tolerant[0, 0] and not ev.tolerant[1, 0]


def test_voxel_centres_agree_with_the_voxel_mask_within_its_error(arm):
    r = failure_tolerant_workspace(arm, resolution=12, lock_samples=9, seed=0)
    W = r.pre_failure.reshape(-1)
    centres = r.grid.centers().reshape(-1, 3)[W]
    sa = check_spatial_arm(arm.chain, physical_limits=arm.physical_limits,
                           artificial_limits=arm.artificial_limits)
    lams = [lock_values(sa, i, 9, moving_joints(sa)) for i in range(arm.n)]
    scale = float(np.max(sa.screw.reach_radii()))
    m = point_memberships(sa, centres, lams, 2048, 8, 0, TASK_RTOL * scale)
    assert m.in_pre_failure.all()
    for i in range(arm.n):
        mask = r.tolerant[i].reshape(-1)[W]
        differ = int((mask != m.tolerant[i]).sum())
        assert differ * r.grid.cell_measure <= r.error_estimate, (i, differ)
        # the witnesses are witnesses: inside C, the locked joint at its angle, on the point
        ok = m.reached[i].all(axis=0)
        q = m.witnesses[i][:, ok]
        assert np.all(q[..., i] == lams[i][:, None])
        C = np.asarray(sa.physical_limits)
        assert np.all((q >= C[:, 0] - 1e-12) & (q <= C[:, 1] + 1e-12))
        err = np.linalg.norm(sa.screw.positions(q.reshape(-1, arm.n))
                             - np.repeat(centres[ok][None], len(lams[i]), 0).reshape(-1, 3),
                             axis=1)
        assert err.max() <= TASK_RTOL * scale
