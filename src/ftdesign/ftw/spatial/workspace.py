"""The failure-tolerant workspace of spatial arms on a voxel grid (position task).

For a :class:`~ftdesign.kinematics.chain.KinematicChain` (a DH table, a URDF chain, a
design) with physical ranges C and artificial limits A, :func:`spatial_workspace` samples
on a voxel grid over the reachable box

- W(A), the end-effector points reachable with q in A;
- T_i(A), the intersection over the sampled lock angles lambda in [a_i^lo, a_i^hi] of
  W_i(lambda), the points reachable with joint i locked at lambda and the others in C;
- FTW(A), rho and R(A) (:class:`~ftdesign.ftw.result.FailureTolerantWorkspace`).

How a voxel is decided (``docs/workspace.md``, "Spatial arms", has the analysis):

1. *Forward kinematics.* Every set is sampled by dense batched forward kinematics
   (:mod:`._spatial_marking`): scrambled Sobol samples of the free joints, as products of
   proximal rigid motions and a thinned distal point cloud, ``POINTS_PER_VOXEL`` points
   per voxel and lock angle. A voxel hit by a sample certainly meets the set.
2. *Classification.* Per lock angle, a voxel whose 26 neighbours were all hit is taken as
   inside, a voxel with no hit in its neighbourhood as outside; the rest (a band two to
   three voxels thick along every sampled boundary) is *uncertain*.
3. *Refinement.* For every uncertain voxel that can still belong to T_i (no lock angle
   puts it outside), its centre is tested by numerical inverse kinematics at each lock
   angle where it is uncertain (:mod:`._spatial_ik`: damped least squares from the
   samples that hit the voxel or its neighbours, four starts for a hit voxel and two
   otherwise, the locked joint fixed, the others inside C), in phases that skip a voxel's
   remaining lock angles once one fails. W(A) is refined the same way with all joints
   inside A.

The estimate is two-sided. Lock angles are sampled, so T_i is an outer estimate in lambda;
a failed inverse kinematics or a hole left by sparse sampling deep inside a set makes it
an inner one there. The record's ``error_estimate`` is the grid counting error
(:func:`~ftdesign.ftw.result.grid_error_estimate`) plus the volume that the lock angles of
odd index remove from T_i decided on the even ones alone (a halving estimate of the
lock-sampling error, which misses the error at a critical lock angle that neither half
approaches). ``extra["volume_error_bound"]`` is the pessimistic counterpart: the boundary
voxels of each set plus, for each T_i, the layer of voxels less deep than
``speed_i * step_i / 2`` (how far the end effector moves between two lock angles), which
a set that does not tear between lock angles cannot lose. ``extra`` (``details`` in the
dict) itemizes every term, in voxels and volumes, and what the inverse kinematics decided.

The answer depends only on the chain, the limits, the resolution, the sample counts and
the seed: lock angles are processed in independent units (locally, or through a
dask.distributed cluster with ``scheduler``) whose results are combined by AND.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from concurrent.futures import Executor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage

from ...executor import make_executor
from ...kinematics.chain import KinematicChain
from ...probabilities import probabilities_or_equal, weights_from_probabilities
from ...progress import ProgressCallback, no_progress
from ...tolerances import ATOL_FTW_ANGLE, RTOL_IK_MEMBERSHIP
from ..budget import (
    LockRefinement,
    SpatialErrorBudget,
    SpatialRun,
    VolumeIntervals,
    VoxelCounts,
)
from ..grid import WorkspaceGrid, boundary_cells, grid_error_estimate
from ..result import FailureTolerantWorkspace
from ._arm import (
    DEFAULT_LOCK_SAMPLES,
    DEFAULT_RESOLUTION,
    SpatialArm,
    check_spatial_arm,
    joint_speeds,
    lock_values,
    moving_joints,
    spatial_grid,
)
from ._bounds import doubtful_gaps, margins, member_mask, set_terms
from ._ik import reachable
from ._kinematics import ScrewChain
from ._marking import STARTS, SetPlan, UnitResult, choose_split, mark_unit
from ._pointwise import reach_locked

__all__ = ["IK_CHUNK", "POINTS_PER_VOXEL", "spatial_workspace"]

#: Marked points per lock angle, per voxel of the grid.
POINTS_PER_VOXEL = 16

#: Joint samples of a one-joint distal cloud before thinning (four times more per further
#: free distal joint).
DISTAL_SAMPLES = 1 << 14

#: (voxel, lock angle) inverse-kinematics problems per unit of work.
IK_CHUNK = 8192

#: Inverse-kinematics failures per set re-checked by the per-point search (the audit that
#: sizes the outer side of the intervals)...
AUDIT_PAIRS = 32

#: ... each from a pool of this many configurations per lock angle, with this many starts
#: spread in joint space (and twice as many from a pool four times larger).
AUDIT_POOL = 2048
AUDIT_STARTS = 4


def _with_split(sc: ScrewChain, grid, plan: SetPlan, moving: NDArray[np.bool_],
                n_points: int) -> SetPlan:
    s = choose_split(sc, grid, plan, moving)
    free = sum(1 for j in range(s, sc.n) if j != plan.locked)
    # without proximal motions the distal samples are all the samples
    distal = n_points if s == 0 else min(n_points, DISTAL_SAMPLES * 4 ** max(free - 1, 0))
    return SetPlan(plan.locked, plan.lock_values, s, plan.bounds, plan.points, distal,
                   plan.seed)


def _run(executor: Executor | None, fn: Callable[..., Any], jobs: list[tuple],
         progress: Callable[[], None]) -> list[Any]:
    if executor is None:
        out = []
        for job in jobs:
            out.append(fn(*job))
            progress()
        return out
    futures = [executor.submit(fn, *job) for job in jobs]
    out = []
    for f in futures:  # in submission order: the combination does not depend on timing
        out.append(f.result())
        progress()
    return out


def _combine(units: Iterable[UnitResult]) -> dict[str, Any]:
    units = list(units)
    sure = np.logical_and.reduce([u.sure for u in units])
    cand = np.logical_and.reduce([u.candidate for u in units])
    cand_even = np.logical_and.reduce([u.candidate_even for u in units])
    hit_all = np.logical_and.reduce([u.hit_all for u in units])
    hit_even = np.logical_and.reduce([u.hit_even for u in units])
    cells = np.concatenate([u.pair_cell for u in units])
    ks = np.concatenate([u.pair_k for u in units])
    hit = np.concatenate([u.pair_hit for u in units])
    starts = np.concatenate([u.pair_starts for u in units])
    keep = np.flatnonzero(cand_even[cells] & (cand[cells] | (ks % 2 == 0)))
    # per voxel, the pairs most likely to fail first: lock angles where it was not hit
    keep = keep[np.lexsort((ks[keep], hit[keep], cells[keep]))]
    return {"sure": sure, "candidate": cand, "candidate_even": cand_even, "hit_all": hit_all,
            "hit_even": hit_even,
            "cells": cells[keep], "k": ks[keep], "starts": starts[keep], "hit": hit[keep],
            "hits": np.concatenate([u.hits for u in units]),
            "points": sum(u.stats["points"] for u in units),
            "outside": sum(u.stats["outside"] for u in units)}


def _refine(ex: Executor | None, arm: SpatialArm, grid, plans: list[SetPlan],
            sets: dict[int, dict[str, Any]], tick: Callable[[], None], total: list[int],
            halving: bool = True) -> tuple[dict[int, NDArray], dict[int, NDArray], int]:
    """Decide the uncertain (voxel, lock angle) pairs by inverse kinematics.

    A voxel is in T_i when every one of its pairs is reachable, so the pairs are tried in
    phases and a voxel's remaining pairs are skipped once one fails (the answer does not
    depend on the order): (1) each voxel's first pair (one where it was not hit, if any),
    (2) the other pairs of the survivors, (3) for voxels of W(A) out of T_i but possibly in
    T_i decided on the even lock angles alone, their unevaluated even pairs.

    Returns the masks ``{locked: T}``, ``{locked: T on even lock angles}`` and the number
    of inverse-kinematics problems solved; each set's ``sets[locked]["result"]`` receives
    its pairs' answers (1 reached, 0 not, -1 not tried). Without ``halving`` phase (3) is
    skipped (lock angles added by the adaptive refinement).
    """
    sc = arm.screw
    n = arm.n
    centers = grid.centers().reshape(-1, 3)
    tol = RTOL_IK_MEMBERSHIP * grid.cell_size
    state = {}
    for plan in plans:
        st = sets[plan.locked]
        free = np.ones(n, bool)
        if plan.locked >= 0:
            free[plan.locked] = False
        bounds = np.asarray(arm.artificial_limits if plan.locked < 0 else arm.physical_limits)
        state[plan.locked] = {
            "res": np.full(st["cells"].size, -1, np.int8), "free": free, "bounds": bounds,
            "first": np.r_[True, st["cells"][1:] != st["cells"][:-1]] if st["cells"].size
            else np.zeros(0, bool),
            "even": st["k"] % 2 == 0,
        }
    evaluated = 0

    def failed(locked: int, even_only: bool = False) -> NDArray[np.bool_]:
        st, sg = sets[locked], state[locked]
        bad = sg["res"] == 0
        if even_only:
            bad &= sg["even"]
        out = np.zeros(grid.n_cells, bool)
        out[st["cells"][bad]] = True
        return out

    def phase(select: Callable[[int], NDArray[np.intp]]) -> None:
        nonlocal evaluated
        jobs, index = [], []
        for plan in plans:
            st, sg = sets[plan.locked], state[plan.locked]
            rows = select(plan.locked)
            for a in range(0, rows.size, IK_CHUNK):
                r = rows[a:a + IK_CHUNK]
                jobs.append((sc, centers[st["cells"][r]], st["starts"][r], sg["free"],
                             sg["bounds"][:, 0], sg["bounds"][:, 1], tol))
                index.append((plan.locked, r))
        total[0] += len(jobs)
        for (locked, r), ok in zip(index, _run(ex, _ik_unit, jobs, tick), strict=True):
            state[locked]["res"][r] = ok
            evaluated += r.size

    def primary(locked: int) -> NDArray[np.bool_]:
        return sets[locked]["candidate"][sets[locked]["cells"]]

    phase(lambda lk: np.flatnonzero(state[lk]["first"] & primary(lk)))
    phase(lambda lk: np.flatnonzero(primary(lk) & (state[lk]["res"] < 0)
                                    & ~failed(lk)[sets[lk]["cells"]]))
    masks = {p.locked: sets[p.locked]["candidate"] & ~failed(p.locked) for p in plans}
    W = masks.get(-1)

    def secondary(locked: int) -> NDArray[np.intp]:
        if locked < 0:
            return np.zeros(0, np.intp)
        st, sg = sets[locked], state[locked]
        want = W & st["candidate_even"] & ~masks[locked] & ~failed(locked, True)
        return np.flatnonzero(sg["even"] & (sg["res"] < 0) & want[st["cells"]])

    if halving:
        phase(secondary)
    for plan in plans:
        sets[plan.locked]["result"] = state[plan.locked]["res"]
    masks_even = {p.locked: sets[p.locked]["candidate_even"] & ~failed(p.locked, True)
                  for p in plans}
    return masks, masks_even, evaluated


@dataclass(frozen=True, eq=False)
class _Adapted:
    """What the adaptive lock sampling did (:func:`_adapt`).

    Attributes
    ----------
    lock_values : tuple of ndarray
        Every lock angle sampled per joint, sorted.
    undecided : tuple of ndarray of bool, shape (n_cells,)
        Per joint, the voxels of W(A) ∩ T_i(A) still doubtful at the minimum gap.
    min_gap : tuple of float
        The smallest gap bisected to, per joint.
    levels : int
        Bisection levels run.
    max_levels : int
        The ``lock_refinement`` asked for.
    added : tuple of int
        Lock angles added per joint.
    ik_problems : int
        Inverse-kinematics problems solved at the added angles.
    """

    lock_values: tuple[NDArray[np.float64], ...]
    undecided: tuple[NDArray[np.bool_], ...]
    min_gap: tuple[float, ...]
    levels: int
    max_levels: int
    added: tuple[int, ...]
    ik_problems: int


def _period(arm: SpatialArm, i: int) -> float | None:
    lo, hi = arm.artificial_limits[i]
    full = arm.screw.revolute[i] and hi - lo >= 2 * np.pi - ATOL_FTW_ANGLE
    return 2 * np.pi if full else None


def _adapt(ex: Executor | None, arm: SpatialArm, grid: WorkspaceGrid, plans: list[SetPlan],
           sets: dict[int, dict[str, Any]], masks: dict[int, NDArray[np.bool_]],
           depth_levels: int, refine: bool, seed: int, chunk: int, tick: Callable[[], None],
           total: list[int]) -> _Adapted:
    """Bisect the doubtful lock-angle gaps (:func:`._bounds.doubtful_gaps`)
    ``depth_levels`` levels deep, narrowing ``masks`` (the T_i, in place) by each added angle's set.

    Only the doubtful voxels are tested at an added angle: a voxel deeper than
    ``speed_i * gap / 2`` at both ends of its gap lies in every set between them. So the
    added angles narrow T_i inside W(A) only (the reported measures are of W ∩ T_i)."""
    n = arm.n
    shape, nc, h = grid.shape, grid.n_cells, grid.cell_size
    speeds = joint_speeds(arm, seed)
    W = masks[-1]
    lams = [np.asarray(plans[i + 1].lock_values, float) for i in range(n)]
    first = [_lock_step(arm, lams[i], i) for i in range(n)]
    pad = int(np.ceil(max([speeds[i] * first[i] / 2 for i in range(n)] + [0.0]) / h)) + 2
    region = [np.flatnonzero(W & masks[i]) for i in range(n)]

    def depth(st: dict[str, Any], i: int, k: int, member: NDArray[np.bool_] | None = None
              ) -> NDArray[np.float32]:
        m = member_mask(st["hits"][k], nc, st["cells"], st["k"], st["result"], k)
        return margins(m if member is None else m | member, region[i], shape, h, pad)

    # the first angles' depths, one unit of work per joint (the answer is the same)
    jobs = [(sets[i]["hits"], nc, sets[i]["cells"], sets[i]["k"], sets[i]["result"],
             region[i], shape, h, pad) for i in range(n)]
    total[0] += len(jobs)
    deep = _run(ex, _depths_unit, jobs, tick)
    min_gap = tuple(first[i] / 2 ** depth_levels for i in range(n))
    undecided = [np.zeros(nc, bool) for _ in range(n)]
    added = [0] * n
    ik = 0
    levels = 0
    for level in range(depth_levels + 1):
        new: list[list[tuple[float, int, int, float, NDArray[np.bool_]]]] = [[] for _ in
                                                                             range(n)]
        tested = [np.zeros(nc, bool) for _ in range(n)]
        for i in range(n):
            undecided[i] = np.zeros(nc, bool)
            if lams[i].size < 2:
                continue
            und = np.zeros(region[i].size, bool)
            period = _period(arm, i)
            for a, b, la, lb, doubt in doubtful_gaps(lams[i], deep[i], masks[i][region[i]],
                                                     float(speeds[i]), period):
                if level < depth_levels and lb - la > min_gap[i] * (1 + 1e-9):
                    mid = (la + lb) / 2
                    lo = float(arm.artificial_limits[i, 0])
                    mid = mid - period if period and mid >= lo + period else mid
                    new[i].append((mid, a, b, float(speeds[i]) * (lb - la) / 2, doubt))
                    tested[i][region[i][doubt]] = True
                else:
                    und |= doubt
            undecided[i][region[i][und]] = True
        if not any(new):
            break
        levels = level + 1
        todo = [replace(plans[i + 1], lock_values=np.array([m[0] for m in new[i]]))
                for i in range(n) if new[i]]
        more = _mark(ex, arm, grid, todo, chunk, tick, total, {})
        for p in todo:  # only doubtful voxels can leave T_i at the new angles
            more[p.locked]["candidate"] &= tested[p.locked]
        if refine:
            got, _, solved = _refine(ex, arm, grid, todo, more, tick, total, halving=False)
            ik += solved
            for p in todo:
                ik += _second_chance(arm, grid, p, more[p.locked], seed)
                got[p.locked] = more[p.locked]["candidate"] & ~_failed_cells(
                    more[p.locked], nc)
        else:
            got = {p.locked: more[p.locked]["hit_all"] for p in todo}
            for p in todo:
                more[p.locked]["result"] = np.full(more[p.locked]["cells"].size, -1, np.int8)
        for p in todo:
            i = p.locked
            masks[i] = masks[i] & (got[i] | ~tested[i])
            for j, (_, a, b, half, doubt) in enumerate(new[i]):
                # a voxel deep enough at both ends is in the set at the middle, at least
                # (its depth at an end - the point's travel over half the gap) deep
                sure = np.zeros(nc, bool)
                sure[region[i][~doubt]] = True
                est = depth(more[i], i, j, sure)
                deep[i].append(np.maximum(est, np.maximum(deep[i][a], deep[i][b]) - half))
            lams[i] = np.append(lams[i], p.lock_values)
            added[i] += int(p.lock_values.size)
    return _Adapted(tuple(np.sort(v) for v in lams), tuple(undecided), min_gap, levels,
                    depth_levels, tuple(added), ik)


def _depths_unit(hits: NDArray[np.uint8], n_cells: int, cells: NDArray[np.intp],
                 ks: NDArray[np.intp], result: NDArray[np.int8], region: NDArray[np.intp],
                 shape: tuple[int, ...], cell: float, pad: int) -> list[NDArray[np.float32]]:
    """The depths of ``region`` at every lock angle of one set (:func:`._bounds.margins`)."""
    return [margins(member_mask(hits[k], n_cells, cells, ks, result, k), region, shape, cell,
                    pad) for k in range(hits.shape[0])]


def _failed_cells(st: dict[str, Any], n_cells: int) -> NDArray[np.bool_]:
    out = np.zeros(n_cells, bool)
    out[st["cells"][st["result"] == 0]] = True
    return out


def _second_chance(arm: SpatialArm, grid: WorkspaceGrid, plan: SetPlan,
                   st: dict[str, Any], seed: int) -> int:
    """Re-check every failed pair of an added lock angle by the per-point search
    (:func:`._pointwise.reach_locked`), then try the pairs a flipped voxel had skipped, until
    nothing changes; ``st["result"]`` is updated in place. Returns the problems solved.

    A bisected gap multiplies the lock angles a doubtful voxel must pass, and with them the
    chances that a search from the samples' witnesses misses a reachable centre."""
    centres = grid.centers().reshape(-1, 3)
    tol = RTOL_IK_MEMBERSHIP * grid.cell_size
    res, cells = st["result"], st["cells"]
    cand = st["candidate"][cells]
    retried = np.zeros(cells.size, bool)
    free = np.ones(arm.n, bool)
    free[plan.locked] = False
    C = np.asarray(arm.physical_limits)
    solved = 0
    while True:
        bad = np.flatnonzero(cand & (res == 0) & ~retried)
        if bad.size == 0:
            return solved
        retried[bad] = True
        ok = reach_locked(arm, centres[cells[bad]], plan.locked,
                          plan.lock_values[st["k"][bad]], AUDIT_POOL, AUDIT_STARTS, seed, tol)
        solved += bad.size
        res[bad[ok]] = 1
        todo = np.flatnonzero(cand & (res < 0) & ~_failed_cells(st, grid.n_cells)[cells])
        if todo.size:
            res[todo] = reachable(arm.screw, centres[cells[todo]],
                                  st["starts"][todo].astype(float), free, C[:, 0], C[:, 1],
                                  tol)
            solved += todo.size


def _lock_step(arm: SpatialArm, lams: NDArray[np.float64], i: int) -> float:
    """Largest gap between neighbouring lock angles of joint i (0 for one angle); a full
    turn wraps around."""
    if lams.size < 2:
        return 0.0
    gaps = np.diff(lams)
    lo, hi = arm.artificial_limits[i]
    if arm.screw.revolute[i] and hi - lo >= 2 * np.pi - ATOL_FTW_ANGLE:
        gaps = np.append(gaps, lams[0] + 2 * np.pi - lams[-1])
    return float(gaps.max())


def _ik_unit(sc: ScrewChain, targets: NDArray, starts: NDArray, free: NDArray,
             lower: NDArray, upper: NDArray, tol: float) -> NDArray[np.bool_]:
    return reachable(sc, targets, starts.astype(float), free, lower, upper, tol)


def spatial_workspace(
    chain: KinematicChain,
    probabilities: ArrayLike | None = None,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    resolution: int = DEFAULT_RESOLUTION,
    lock_samples: int = DEFAULT_LOCK_SAMPLES,
    seed: int = 0,
    progress: ProgressCallback | None = None,
    scheduler: str | None = None,
    points: int | None = None,
    workers: int = 1,
    lock_chunk: int | None = None,
    refine: bool = True,
    lock_refinement: int = 0,
) -> FailureTolerantWorkspace:
    """W(A), every T_i(A), FTW(A), rho and R(A) of a spatial arm on a voxel grid.

    Parameters
    ----------
    chain : KinematicChain
        Revolute and prismatic joints; the task is the end-effector point (3-D).
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities (default equal); weights ``w_i = p_i / sum p``.
    physical_limits, artificial_limits : array_like, shape (n, 2), optional
        C and A in radians (metres for prismatic joints), see :func:`check_spatial_arm`.
    resolution : int
        Voxels along the longest edge of the grid box (the box of W(C), estimated from
        forward kinematics and padded by one voxel).
    lock_samples : int
        Lock angles per joint over ``[a_i^lo, a_i^hi]`` (ends included; a full turn is
        sampled without repeating its end). A joint that does not move the end-effector
        point gets one.
    seed : int
        Seed of every joint sample.
    progress : callable, optional
        ``progress(done, total)`` over units of work (``total`` grows once the number of
        inverse-kinematics units is known).
    scheduler : str, optional
        Address of a dask.distributed scheduler; units then run on its workers, with the
        same answer as locally.
    points : int, optional
        Marked points per lock angle (default ``POINTS_PER_VOXEL`` per grid voxel).
    workers : int
        Local worker processes when no scheduler is given (1: in this process).
    lock_chunk : int, optional
        Lock angles per unit of work (default all of a joint's in one unit; smaller
        chunks spread one joint over several workers). Does not change the answer.
    refine : bool
        Decide uncertain voxels by inverse kinematics (default). Without it, an uncertain
        voxel counts as inside when it was hit.
    lock_refinement : int
        Bisection levels of the adaptive lock sampling (0: the ``lock_samples`` angles
        only). A gap between neighbouring lock angles of joint i is bisected while a voxel
        counted in W(A) ∩ T_i(A) lies less deep than ``speed_i * gap / 2`` in the set of
        either end, down to the first gap divided by ``2 ** lock_refinement``; voxels still
        doubtful then count only on the outer side of the intervals (``budget.intervals``).

    Returns
    -------
    FailureTolerantWorkspace
        3-D masks ``(nx, ny, nz)``; ``budget`` (:class:`~ftdesign.ftw.budget.SpatialErrorBudget`)
        holds the error terms, ``run`` (:class:`~ftdesign.ftw.budget.SpatialRun`) the
        counts and timings.

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.interop.dh import dh_chain
    >>> arm = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(0.5, 0.0, 0.0),
    ...                DHLink(0.5, 0.0, 0.0), DHLink(0.5, 0.0, 0.0)))
    >>> r = spatial_workspace(dh_chain(arm), resolution=8, lock_samples=3, points=4096)
    >>> r.grid.dim, r.tolerant.shape[0], bool(r.ftw_measure <= r.pre_failure_measure)
    (3, 4, True)
    """
    t0 = time.perf_counter()
    progress = progress or no_progress
    arm = check_spatial_arm(chain, physical_limits=physical_limits,
                            artificial_limits=artificial_limits, seed=seed)
    w = weights_from_probabilities(probabilities_or_equal(probabilities, arm.n), arm.n)
    if isinstance(lock_samples, bool) or int(lock_samples) != lock_samples or lock_samples < 2:
        raise ValueError(f"lock_samples must be an integer of at least 2, got {lock_samples!r}")
    grid = spatial_grid(arm, resolution, seed)
    n_points = int(points) if points is not None else POINTS_PER_VOXEL * grid.n_cells
    if n_points < 1:
        raise ValueError(f"points must be positive, got {points!r}")
    moving = moving_joints(arm, seed)
    plans = _plans(arm, grid, int(lock_samples), n_points, moving, seed)
    done = [0]
    total = [0]

    def tick() -> None:
        done[0] += 1
        progress(done[0], total[0])

    timings: dict[str, float] = {}
    with make_executor(workers=None if scheduler else workers, scheduler=scheduler) as ex:
        sets = _mark(ex, arm, grid, plans, int(lock_samples) if lock_chunk is None
                     else max(1, int(lock_chunk)), tick, total, timings)
        t1 = time.perf_counter()
        if refine:
            masks, masks_even, evaluated = _refine(ex, arm, grid, plans, sets, tick, total)
        else:  # a voxel is in when it was hit at every lock angle
            masks = {p.locked: sets[p.locked]["hit_all"] for p in plans}
            masks_even = {p.locked: sets[p.locked]["hit_even"] for p in plans}
            evaluated = 0
            for p in plans:
                sets[p.locked]["result"] = np.full(sets[p.locked]["cells"].size, -1, np.int8)
        timings["inverse_kinematics_s"] = time.perf_counter() - t1
        t2 = time.perf_counter()
        adapt = _adapt(ex, arm, grid, plans, sets, masks, int(lock_refinement), refine, seed,
                       int(lock_samples) if lock_chunk is None else max(1, int(lock_chunk)),
                       tick, total)
        evaluated += adapt.ik_problems
        timings["lock_refinement_s"] = time.perf_counter() - t2
    W = masks[-1].reshape(grid.shape)
    T = np.stack([masks[i].reshape(grid.shape) for i in range(arm.n)])
    misses = _ik_misses(arm, grid, plans, sets, masks, seed) if refine else \
        [(0, 0, 0)] * (arm.n + 1)
    intervals = _intervals(grid, W, T, w, adapt, misses)
    budget = _budget(arm, grid, plans, masks, masks_even, W, T, seed, adapt, intervals)
    timings["total_s"] = time.perf_counter() - t0
    run = SpatialRun(
        ik_decided_voxels=VoxelCounts(
            _decided(sets[-1]), 0, tuple(_decided(sets[i]) for i in range(arm.n))),
        ik_problems=evaluated,
        ik_pairs=int(sum(sets[k]["cells"].size for k in sets)),
        ik_tolerance=RTOL_IK_MEMBERSHIP * grid.cell_size,
        forward_kinematics_points=int(sum(sets[k]["points"] for k in sets)),
        points_outside_grid=int(sum(sets[k]["outside"] for k in sets)),
        lock_angles=tuple(int(v.size) for v in adapt.lock_values),
        idle_joints=tuple(int(i) + 1 for i in np.flatnonzero(~moving)),
        timings={k: round(v, 3) for k, v in timings.items()},
        seed=int(seed),
        starts_per_voxel=STARTS,
    )
    shape = grid.shape
    method = (f"voxel grid {shape[0]}x{shape[1]}x{shape[2]}, batched forward kinematics "
              f"({n_points} points per lock angle), "
              + ("boundary voxels refined by inverse kinematics at their centres"
                 if refine else "no refinement"))
    return FailureTolerantWorkspace.from_masks(
        grid, W, T, w, physical_limits=arm.physical_limits,
        artificial_limits=arm.artificial_limits, lock_samples=int(lock_samples),
        estimate_direction="two-sided", method=method, error_estimate=budget.total,
        budget=budget, run=run, joint_types=tuple(arm.chain.joint_types))


def _plans(arm: SpatialArm, grid: WorkspaceGrid, lock_samples: int, n_points: int,
           moving: NDArray[np.bool_], seed: int) -> list[SetPlan]:
    """The sets to mark: W(A) (``locked = -1``, every joint in A), then each T_i (joint i
    at its lock angles, the others in C), each with its proximal/distal split."""
    distal_samples = min(n_points, DISTAL_SAMPLES)
    C = np.asarray(arm.sampling_limits)
    A = np.asarray(arm.artificial_limits)
    plans = [SetPlan(-1, np.zeros(1), 0, A, n_points, distal_samples, seed)]
    plans += [SetPlan(i, lock_values(arm, i, lock_samples, moving), 0, C, n_points,
                      distal_samples, seed) for i in range(arm.n)]
    return [_with_split(arm.screw, grid, plan, moving, n_points) for plan in plans]


def _mark(ex: Executor | None, arm: SpatialArm, grid: WorkspaceGrid, plans: list[SetPlan],
          chunk: int, tick: Callable[[], None], total: list[int],
          timings: dict[str, float]) -> dict[int, dict[str, Any]]:
    """Forward-kinematics marking of every plan, ``chunk`` lock angles per unit of work,
    combined per set (:func:`_combine`)."""
    jobs = []
    for plan in plans:
        K = plan.lock_values.size
        for a in range(0, K, chunk):
            jobs.append((arm.screw, grid, plan, np.arange(a, min(K, a + chunk))))
    total[0] += len(jobs)
    t1 = time.perf_counter()
    units = _run(ex, mark_unit, jobs, tick)
    timings["forward_kinematics_s"] = time.perf_counter() - t1
    return {plan.locked: _combine(u for u in units if u.locked == plan.locked)
            for plan in plans}


def _decided(st: dict[str, Any]) -> int:
    """Voxels of one set that inverse kinematics decided."""
    return int(np.unique(st["cells"]).size)


def _ik_misses(arm: SpatialArm, grid: WorkspaceGrid, plans: list[SetPlan],
               sets: dict[int, dict[str, Any]], masks: dict[int, NDArray[np.bool_]],
               seed: int) -> list[tuple[int, int, int]]:
    """Per set (W(A), then each T_i), the voxels that an inverse-kinematics failure at a
    hit voxel put outside it (W(A) ∩ ~T_i for a T_i), and an audit of those failures:
    ``(voxels, re-checked, reached)``, the re-check by the per-point search
    (:func:`._pointwise.reach_locked`) at ``AUDIT_PAIRS`` seeded pairs."""
    centres = grid.centers().reshape(-1, 3)
    tol = RTOL_IK_MEMBERSHIP * grid.cell_size
    W = masks[-1]
    rng = np.random.default_rng(np.random.SeedSequence([seed, 4243]))
    out = []
    for plan in plans:
        st = sets[plan.locked]
        res = st.get("result")
        if res is None or res.size == 0:
            out.append((0, 0, 0))
            continue
        outside = ~W if plan.locked < 0 else W & ~masks[plan.locked]
        bad = np.flatnonzero((res == 0) & st["hit"] & outside[st["cells"]])
        voxels = int(np.unique(st["cells"][bad]).size)
        pick = np.sort(rng.choice(bad, size=min(AUDIT_PAIRS, bad.size), replace=False))
        ok = reach_locked(arm, centres[st["cells"][pick]], plan.locked,
                          plan.lock_values[st["k"][pick]], AUDIT_POOL, AUDIT_STARTS, seed,
                          tol) \
            if pick.size else np.zeros(0, bool)
        out.append((voxels, int(pick.size), int(ok.sum())))
    return out


def _intervals(grid: WorkspaceGrid, W: NDArray[np.bool_], T: NDArray[np.bool_],
               weights: NDArray[np.float64], adapt: _Adapted,
               misses: list[tuple[int, int, int]]) -> VolumeIntervals:
    """``[inner, outer]`` of |W|, |FTW| and each |W ∩ T_i| (and R), with their terms."""
    n = T.shape[0]
    cm = grid.cell_measure
    ftw = W & T.all(axis=0)
    WT = [W & T[i] for i in range(n)]
    und = [u.reshape(grid.shape) & WT[i] for i, u in enumerate(adapt.undecided)]
    und_ftw = ftw & np.logical_or.reduce(und) if n else np.zeros_like(W)
    allow = [v * (r + 1) / (s + 1) if v else 0.0 for v, s, r in misses]  # voxels
    allow_ftw = min(float(W.sum() - ftw.sum()), sum(allow))
    counted = [W, ftw, *WT]
    excess, gridterm = set_terms(counted, [np.zeros_like(W), und_ftw, *und], cm)
    ik = [allow[0] * cm, allow_ftw * cm, *[a * cm for a in allow[1:]]]
    iv = [(max(0.0, float(c.sum()) * cm - e - g), float(c.sum()) * cm + a + g)
          for c, e, a, g in zip(counted, excess, ik, gridterm, strict=True)]
    w = np.asarray(weights, float)
    r_in = float(sum(w[i] * iv[2 + i][0] for i in range(n)))
    r_out = float(sum(w[i] * iv[2 + i][1] for i in range(n)))
    return VolumeIntervals(iv[0], iv[1], tuple(iv[2:]), (r_in, r_out), tuple(excess),
                           tuple(ik), tuple(gridterm),
                           tuple((s, r) for _, s, r in misses))


def _budget(arm: SpatialArm, grid: WorkspaceGrid, plans: list[SetPlan],
            masks: dict[int, NDArray], masks_even: dict[int, NDArray], W: NDArray[np.bool_],
            T: NDArray[np.bool_], seed: int, adapt: _Adapted,
            intervals: VolumeIntervals) -> SpatialErrorBudget:
    """The error terms: the grid estimate, the halving estimate of the lock sampling, and
    the pessimistic bound (boundary voxels and the lock-sampling layer)."""
    n = arm.n
    shape = grid.shape
    cm = grid.cell_measure
    # lock-sampling term: what the lock angles of odd index remove, inside W(A), from T_i
    # decided on the even ones alone
    Wf = W.reshape(-1)
    removed = np.stack([Wf & masks_even[i] & ~masks[i] for i in range(n)])
    lam_voxels = tuple(int(v) for v in removed.sum(axis=1))
    lam_ftw = int(removed.any(axis=0).sum())
    ftw = W & T.all(axis=0)
    counted = [W, ftw] + [W & T[i] for i in range(n)]
    # first-order lock-sampling bound: between two lock angles delta apart the point moves
    # at most speed * delta / 2, so (for sets that do not tear) the voxels deeper than that
    # in the sampled T_i stay in the true T_i; only the layer above them is in doubt
    speeds = joint_speeds(arm, seed)
    steps = tuple(_lock_step(arm, plans[i + 1].lock_values, i) for i in range(n))
    layer = np.zeros((n, *shape), bool)
    for i in range(n):
        depth = speeds[i] * steps[i] / 2
        if depth > 0 and T[i].any():
            # a centre lies about (distance to the nearest outside centre - h/2) inside
            inner = (ndimage.distance_transform_edt(T[i]) - 0.5) * grid.cell_size > depth
            layer[i] = W & T[i] & ~inner
    lam_bound = tuple(int(v) for v in layer.reshape(n, -1).sum(axis=1))
    lam_bound_ftw = int((layer & ftw[None]).any(axis=0).sum())
    bound_voxels = VoxelCounts(
        boundary_cells(W), boundary_cells(ftw) + lam_bound_ftw,
        tuple(boundary_cells(W & T[i]) + lam_bound[i] for i in range(n)))
    return SpatialErrorBudget(
        grid_error=grid_error_estimate(counted, cm),
        lock_sampling_error=max((lam_ftw, *lam_voxels)) * cm,
        lock_sampling_voxels=lam_voxels,
        lock_sampling_voxels_ftw=lam_ftw,
        lock_step=steps,
        lock_speed=tuple(float(v) for v in speeds),
        lock_sampling_bound_voxels=lam_bound,
        lock_sampling_bound=max((lam_bound_ftw, *lam_bound)) * cm,
        error_bound_voxels=bound_voxels,
        volume_error_bound=bound_voxels.largest() * cm,
        intervals=intervals,
        lock_refinement=LockRefinement(
            adapt.levels, adapt.max_levels, tuple(int(v.size) for v in adapt.lock_values),
            adapt.added, adapt.min_gap, VoxelCounts(
                0, int((ftw & np.logical_or.reduce(
                    [u.reshape(shape) for u in adapt.undecided])).sum()),
                tuple(int((u.reshape(shape) & W & T[i]).sum())
                      for i, u in enumerate(adapt.undecided)))),
    )
