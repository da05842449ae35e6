"""Spatial failure-tolerant workspace: closed forms, properties, the reference, Dask."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from ftdesign.ftw.spatial import (
    check_spatial_arm,
    spatial_reference,
    spatial_tasks,
    spatial_workspace,
)
from ftdesign.ftw.spatial._kinematics import screw_chain
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot, forward_kinematics, geometric_jacobian

# An anthropomorphic 4R positioning arm: joint 1 about the vertical axis through the
# shoulder, then a planar 3R (links L2, L3, L4) in the vertical plane it turns.
L2, L3, L4 = 0.5, 0.4, 0.1
ARM_4R = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(L2, 0.0, 0.0), DHLink(L3, 0.0, 0.0),
                  DHLink(L4, 0.0, 0.0)), name="4R")

FAST = {"resolution": 12, "lock_samples": 4}


@pytest.fixture(scope="module")
def chain_4r():
    return dh_chain(ARM_4R)


@pytest.fixture(scope="module")
def full_4r(chain_4r):
    return spatial_workspace(chain_4r, resolution=16, lock_samples=6)


def _shell_radii(lams: np.ndarray) -> tuple[float, float]:
    """T_4 of the 4R arm: with joint 4 locked at lambda, joints 2-3 carry a rigid link of
    length |L3 + L4 e^{i lambda}| after the link L2, so W_4(lambda) is the spherical shell
    |L2 - L| <= |x| <= L2 + L about the shoulder; T_4 is the intersection of the shells."""
    L = np.abs(L3 + L4 * np.exp(1j * lams))
    return float(np.max(np.abs(L2 - L))), float(np.min(L2 + L))


def _in_w2(centers: np.ndarray, lam: float) -> np.ndarray:
    """W_2(lambda) of the 4R arm: joint 2 locked puts the elbow at L2 (cos, sin)(lambda) in
    the vertical plane that joint 1 turns; links L3, L4 reach the annulus
    [L3 - L4, L3 + L4] about it; either side of the axis (u = +-rho) is reachable."""
    rho = np.hypot(centers[..., 0], centers[..., 1])
    z = centers[..., 2]
    ok = np.zeros(rho.shape, bool)
    for u in (rho, -rho):
        d = np.hypot(u - L2 * np.cos(lam), z - L2 * np.sin(lam))
        ok |= (d >= L3 - L4) & (d <= L3 + L4)
    return ok


def _assert_matches_near_boundary(mask, exact, limit=None):
    """The masks differ only in voxels within one voxel of the exact set's boundary (voxels
    are decided at their centres, so the boundary voxels are where sampling may err)."""
    cube = np.ones((3, 3, 3), bool)
    band = ndimage.binary_dilation(exact, cube) & ~ndimage.binary_erosion(exact, cube)
    bad = mask ^ exact
    assert not np.any(bad & ~band), f"{int((bad & ~band).sum())} mismatches off the boundary"
    if limit is not None:
        assert bad.sum() <= limit * max(exact.sum(), 1), (int(bad.sum()), int(exact.sum()))


# --- kinematics ---------------------------------------------------------------------------

def test_screw_form_reproduces_dh_kinematics_and_jacobian():
    rng = np.random.default_rng(3)
    robot = DHRobot(tuple(DHLink(*rng.uniform(-1, 1, 3), rng.uniform(-1, 1)) for _ in range(6)),
                    base=np.eye(4))
    sc = screw_chain(dh_chain(robot))
    q = rng.uniform(-np.pi, np.pi, (50, 6))
    p, J = sc.positions_and_jacobians(q)
    assert np.allclose(p, forward_kinematics(robot, q)[:, :3, 3], atol=1e-12)
    assert np.allclose(J, geometric_jacobian(robot, q)[:, :3], atol=1e-12)
    assert np.allclose(sc.positions(q), p, atol=1e-12)
    R, t = sc.motions(q[:, :3], [0, 1, 2])
    d = sc.positions(q[:, 3:], joints=[3, 4, 5])
    assert np.allclose(np.einsum("kab,kb->ka", R, d) + t, p, atol=1e-12)


def test_position_jacobian_matches_finite_differences():
    sc = screw_chain(dh_chain(ARM_4R))
    q = np.array([[0.3, -0.7, 1.1, 0.4]])
    _, J = sc.positions_and_jacobians(q)
    eps = 1e-6
    fd = np.stack([(sc.positions(q + eps * e) - sc.positions(q - eps * e))[0] / (2 * eps)
                   for e in np.eye(4)], axis=1)
    assert np.allclose(J[0], fd, atol=1e-8)


def test_reach_radii_bound_the_jacobian_columns():
    sc = screw_chain(dh_chain(ARM_4R))
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, (500, 4))
    _, J = sc.positions_and_jacobians(q)
    assert np.all(np.linalg.norm(J, axis=1) <= sc.reach_radii() + 1e-12)


def test_damped_step_stays_solvable_at_the_damping_floor():
    """Rows of J that are multiples of each other (two active joints moving the point in
    one direction) make J J^T singular; the damping floor must survive rounding against
    its entries (1e-9 of the arm's size squared does not: s + mu^2 == s)."""
    from ftdesign.ftw.spatial._ik import _DAMPING_MIN, _dls_step

    J = np.array([[[0.3, 0.2, 0.0], [0.6, 0.4, 0.0], [0.0, 0.0, 0.0]]])
    e = np.array([[0.01, 0.02, 0.0]])
    with pytest.raises(np.linalg.LinAlgError):
        _dls_step(J, e, np.array([1e-9 * 1.8]))
    step = _dls_step(J, e, np.array([_DAMPING_MIN * 1.8]))
    assert np.all(np.isfinite(step))


def test_screw_form_rejects_a_chain_that_is_not_a_product_of_screws():
    class Bent:
        name, n = "bent", 1
        joint_names, joint_types = ("j",), ("revolute",)
        lower, upper = np.array([-1.0]), np.array([1.0])

        def jacobian(self, q):
            return np.array([[0.0], [1.0], [0.0], [0.0], [0.0], [1.0]])

        def forward_kinematics(self, q):
            q = np.asarray(q, float)
            T = np.broadcast_to(np.eye(4), (*q.shape[:-1], 4, 4)).copy()
            T[..., 0, 3] = 1.0 + q[..., 0] ** 2  # moves radially: no fixed axis does that
            return T

    with pytest.raises(ValueError, match="not a product of fixed joint screws"):
        screw_chain(Bent())


# --- closed forms ---------------------------------------------------------------------------

def test_4r_unlimited_matches_closed_forms(full_4r):
    """W is the ball |x| <= L2 + L3 + L4 (inner radius 0 since L2 <= L3 + L4); T_1 is a
    vertical plane's worth of points (volume 0); T_2 reduces to the shoulder point and T_3
    is empty (the shells of the merged links do not overlap); T_4 is the shell
    0.2 <= |x| <= 0.8. Voxels are decided at their centres, so the masks must agree with
    the exact sets except in voxels whose centre lies within about a voxel of a boundary."""
    r = full_4r
    centers = r.grid.centers()
    rad = np.linalg.norm(centers, axis=-1)
    _assert_matches_near_boundary(r.pre_failure, rad <= L2 + L3 + L4, 0.03)
    lams = np.linspace(-np.pi, np.pi, 6, endpoint=False)  # the sampled lock angles
    assert r.tolerant[0].sum() == 0 and r.tolerant[2].sum() == 0
    # T_2 shrinks to the shoulder as lambda is sampled more finely; sampled, it is a small
    # region about it, the intersection of the sampled W_2(lambda)
    t2 = np.logical_and.reduce([_in_w2(centers, lam) for lam in lams])
    _assert_matches_near_boundary(r.tolerant[1], t2)
    lo, hi = _shell_radii(lams)
    assert (lo, hi) == pytest.approx((0.2, 0.8))  # lambda = 0 and pi are sampled
    shell = (rad >= lo) & (rad <= hi)
    _assert_matches_near_boundary(r.tolerant[3], shell, 0.05)
    exact = 4 / 3 * np.pi * (hi**3 - lo**3)
    assert abs(r.tolerant_measure[3] - exact) <= r.budget.volume_error_bound
    assert r.ftw_measure == 0.0
    assert r.estimate_direction == "two-sided"


def test_4r_artificial_limit_on_the_last_joint_matches_the_shell(chain_4r):
    """With A_4 = [0, pi/2] the merged link |L3 + L4 e^{i lambda}| is monotone, so the
    sampled ends give the exact shell of T_4 = [max |L2 - L|, min (L2 + L)]."""
    A = [[-np.pi, np.pi]] * 3 + [[0.0, np.pi / 2]]
    r = spatial_workspace(chain_4r, artificial_limits=A, **FAST)
    lo, hi = _shell_radii(np.array([0.0, np.pi / 2]))
    rad = np.linalg.norm(r.grid.centers(), axis=-1)
    _assert_matches_near_boundary(r.tolerant[3], (rad >= lo) & (rad <= hi), 0.05)
    assert np.degrees(r.artificial_limits[3]).tolist() == pytest.approx([0.0, 90.0])


def test_idle_joint_gets_one_lock_angle_and_keeps_the_workspace():
    """A fifth joint turning about the tool axis does not move the tool point: locking it
    leaves W_5(lambda) = W(C), so T_5 = W(C) = W(A) when A = C."""
    arm = DHRobot(ARM_4R.links + (DHLink(0.0, 0.0, 0.0),))
    r = spatial_workspace(dh_chain(arm), **FAST)
    assert r.run.idle_joints == (5,)
    assert r.run.lock_angles[4] == 1
    W, T5 = r.pre_failure, r.tolerant[4]
    assert (W ^ T5).sum() <= 0.02 * W.sum()


def test_task_points_are_decided_by_inverse_kinematics(chain_4r):
    """Points at radii 0.5 and 0.7 lie in the T_4 shell [0.2, 0.8], 0.9 outside it and 1.1
    outside W. T_3 holds no point; T_1 only the vertical axis, which lies in every plane
    that a locked joint 1 leaves to the arm (a set of zero volume, but points on it are
    reachable)."""
    pts = [[0.5, 0.0, 0.0], [0.0, 0.7, 0.0], [0.0, -0.9, 0.0], [1.1, 0.0, 0.0],
           [0.0, 0.0, -0.6]]
    p = [0.1, 0.2, 0.3, 0.4]
    ev = spatial_tasks(chain_4r, pts, probabilities=p, lock_samples=4, pool=1024, starts=4)
    assert ev.in_pre_failure.tolist() == [True, True, True, False, True]
    assert ev.tolerant[3].tolist() == [True, True, False, False, True]
    assert ev.tolerant[0].tolist() == [False, False, False, False, True]
    assert not ev.tolerant[2].any()
    assert ev.rho.tolist() == pytest.approx([0.4, 0.4, 0.0, 0.0, 0.5])
    assert ev.task_probability == 0.0  # a point outside W(A) cannot be done at all
    ev2 = spatial_tasks(chain_4r, pts[:2], probabilities=p, lock_samples=4, pool=1024)
    assert ev2.task_probability == pytest.approx(0.4) and not ev2.guaranteed.any()
    with pytest.raises(ValueError, match="3 coordinates each"):
        spatial_tasks(chain_4r, [[0.5, 0.0]])


# --- properties -------------------------------------------------------------------------------

@settings(max_examples=4)
@given(joint=st.integers(0, 3), seed=st.integers(0, 3))
def test_one_hot_probabilities_give_that_joints_tolerant_volume(chain_4r, joint, seed):
    p = np.zeros(4)
    p[joint] = 0.3
    A = [[-2.0, 2.0], [-1.5, 1.5], [-2.5, 2.5], [-1.0, 2.0]]
    r = spatial_workspace(chain_4r, probabilities=p, artificial_limits=A, seed=seed,
                          resolution=8, lock_samples=3)
    assert r.expected_tolerant_measure == pytest.approx(r.tolerant_measure[joint])
    assert r.expected_tolerant_measure <= r.pre_failure_measure + 1e-12
    assert np.all(r.ftw <= r.tolerant) and np.all(r.ftw <= r.pre_failure)
    assert r.ftw_measure <= r.tolerant_measure.min() + 1e-12
    assert np.all((r.reliability > 0) <= r.pre_failure)


@settings(max_examples=2)
@given(K=st.integers(4, 6), data=st.data())
def test_shrinking_A_never_shrinks_any_tolerant_set(chain_4r, K, data):
    """A' inside A, with the lock angles of A' among those of A (the ends of A' on A's
    samples): every sampled T_i(A') contains T_i(A)."""
    lo, hi = -1.2, 1.6
    a = data.draw(st.integers(0, K - 2))
    b = data.draw(st.integers(a + 1, K - 1))
    lams = np.linspace(lo, hi, K)
    big = [[-np.pi, np.pi]] * 3 + [[lo, hi]]
    small = [[-np.pi, np.pi]] * 3 + [[lams[a], lams[b]]]
    r_big = spatial_workspace(chain_4r, artificial_limits=big, resolution=10, lock_samples=K)
    r_small = spatial_workspace(chain_4r, artificial_limits=small, resolution=10,
                                lock_samples=b - a + 1)
    assert r_small.grid == r_big.grid
    assert np.all(r_big.tolerant <= r_small.tolerant)
    assert np.all(r_small.tolerant_measure >= r_big.tolerant_measure - 1e-12)


# --- the reference, determinism, distribution ------------------------------------------------

def test_fast_path_agrees_with_the_per_voxel_reference(chain_4r):
    """Every voxel centre and lock angle decided by inverse kinematics (the reference)
    against the sampled fast path, with physical limits and smaller artificial ones."""
    C = [[-2.5, 2.5], [-1.8, 1.8], [-2.6, 2.6], [-2.2, 2.2]]
    A = [[-1.5, 1.5], [-1.0, 1.2], [-2.0, 1.0], [-1.5, 1.5]]
    kw = {"artificial_limits": A, "physical_limits": C, "resolution": 10, "lock_samples": 3}
    fast = spatial_workspace(chain_4r, **kw)
    ref = spatial_reference(chain_4r, **kw, pool=1024, starts=3)
    assert ref.grid == fast.grid
    cm = fast.grid.cell_measure
    bound = fast.budget.volume_error_bound
    assert abs(fast.pre_failure_measure - ref.pre_failure_measure) <= bound
    assert np.all(np.abs(fast.tolerant_measure - ref.tolerant_measure) <= bound)
    # the two decide voxel centres the same way except near boundaries
    n_diff = int((fast.pre_failure ^ ref.pre_failure).sum())
    assert n_diff <= 0.05 * ref.pre_failure.sum() + 2
    for i in range(4):
        d = int((fast.tolerant[i] ^ ref.tolerant[i]).sum())
        assert d * cm <= bound, (i, d)


def test_same_answer_whatever_the_workers_and_chunks(chain_4r):
    a = spatial_workspace(chain_4r, **FAST)
    b = spatial_workspace(chain_4r, **FAST, workers=2, lock_chunk=1)
    assert np.array_equal(a.pre_failure, b.pre_failure)
    assert np.array_equal(a.tolerant, b.tolerant)
    assert a.to_dict()["tolerant_area"] == b.to_dict()["tolerant_area"]


def test_dask_path_gives_the_local_answer(chain_4r):
    distributed = pytest.importorskip("distributed", reason="needs pip install ftdesign[dask]")
    kw = {"resolution": 8, "lock_samples": 3}
    local = spatial_workspace(chain_4r, **kw)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = spatial_workspace(chain_4r, **kw, scheduler=cluster.scheduler_address,
                                   lock_chunk=2)
    assert np.array_equal(local.pre_failure, remote.pre_failure)
    assert np.array_equal(local.tolerant, remote.tolerant)


def test_progress_reaches_the_total_and_the_record_is_json(chain_4r):
    calls = []
    r = spatial_workspace(chain_4r, resolution=8, lock_samples=2,
                          progress=lambda d, t: calls.append((d, t)))
    assert calls and calls[-1][0] == calls[-1][1]
    assert [d for d, _ in calls] == list(range(1, len(calls) + 1))
    doc = json.loads(json.dumps(r.to_dict()))
    assert doc["dimension"] == 3 and len(doc["tolerant_area"]) == 4
    assert doc["details"]["volume_error_bound"] >= doc["details"]["grid_error_bound"]


def test_unrefined_sets_contain_only_hit_voxels(chain_4r):
    refined = spatial_workspace(chain_4r, **FAST)
    raw = spatial_workspace(chain_4r, **FAST, refine=False)
    assert raw.run.ik_problems == 0
    # the refinement only decides voxels in the band: far from it both agree
    assert (raw.pre_failure ^ refined.pre_failure).sum() <= refined.run.ik_decided_voxels.pre_failure


# --- checks -------------------------------------------------------------------------------

def test_checks_name_the_bad_argument(chain_4r):
    with pytest.raises(TypeError, match="KinematicChain"):
        spatial_workspace("4R")
    with pytest.raises(ValueError, match="one \\[lo, hi\\] pair per joint"):
        spatial_workspace(chain_4r, artificial_limits=[[0, 1]])
    with pytest.raises(ValueError, match="inside its physical limits"):
        spatial_workspace(chain_4r, artificial_limits=[[-1, 1]] * 3 + [[-2, 2]],
                          physical_limits=[[-1, 1]] * 4)
    with pytest.raises(ValueError, match="lo <= hi"):
        check_spatial_arm(chain_4r, artificial_limits=[[1, -1]] * 4)
    with pytest.raises(ValueError, match="lock_samples must be an integer of at least 2"):
        spatial_workspace(chain_4r, lock_samples=1)
    with pytest.raises(ValueError, match="resolution must be an integer of at least 4"):
        spatial_workspace(chain_4r, resolution=3)
    with pytest.raises(ValueError, match="probabilities must have one value per joint"):
        spatial_workspace(chain_4r, probabilities=[0.1, 0.2], resolution=8, lock_samples=2)


def test_panda_urdf_runs_and_finds_its_idle_flange_joint():
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign.interop import load_urdf
    from tests._extras import example_urdf

    try:
        chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    except FileNotFoundError:
        pytest.skip("example-robot-data is not installed")
    r = spatial_workspace(chain, resolution=8, lock_samples=2, points=1 << 15)
    assert r.run.idle_joints == (7,)
    assert r.pre_failure_measure > 0
    assert r.tolerant[3].sum() == 0  # the elbow fixes the shoulder-wrist distance


def test_the_entry_points_take_the_arm_record_and_pick_the_spatial_route(chain_4r):
    """failure_tolerant_workspace on an arm_from_chain record gives what the spatial route
    gives for the same chain, limits and probabilities (volumes; the budget's total is the
    estimate); evaluate_tasks decides a point on the vertical axis, reached inside A."""
    from ftdesign.arm import arm_from_chain
    from ftdesign.ftw import evaluate_tasks, failure_tolerant_workspace

    p = [0.1, 0.2, 0.3, 0.4]
    A = np.radians([[-90, 90]] * 4)
    arm = arm_from_chain(chain_4r, artificial_limits=A, probabilities=p)
    kw = dict(resolution=8, lock_samples=3, seed=1)
    r = failure_tolerant_workspace(arm, **kw)
    lib = spatial_workspace(chain_4r, p, artificial_limits=A, **kw)
    assert r.measure_name == "volume" and r.grid.dim == 3
    assert np.array_equal(r.tolerant, lib.tolerant) and r.ftw_measure == lib.ftw_measure
    assert r.error_estimate == pytest.approx(r.budget.total)
    d = r.to_dict()["details"]
    assert d["volume_error_bound"] == r.budget.volume_error_bound
    assert d["ik_decided_voxels"]["tolerant"] == list(r.run.ik_decided_voxels.tolerant)
    ev = evaluate_tasks(arm, [[0.0, 0.0, -0.6]], lock_samples=3, seed=1)
    assert ev.in_pre_failure.tolist() == [True] and ev.points.shape == (1, 3)
