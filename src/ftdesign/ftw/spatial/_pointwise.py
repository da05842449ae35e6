"""Per-point membership by inverse kinematics (private).

Is a point x in W(A), in W_i(lambda) for each sampled lock angle lambda of joint i, and so in
the sampled T_i(A)? Each question is a bounded least-squares problem ``min |f(q) - x|``
solved by the damped least-squares iteration of :func:`._ik.solve` (active set at the
bounds, per-problem damping). A reached point is certain (the configuration is a witness);
"not reached" only means that no start converged, so the starts decide how often a
reachable point is missed. They are, in the order tried:

1. *continuation*: the witness found at the previous lock angle of the same joint, with the
   locked joint moved to the new angle (the solution branch moves continuously with lambda);
2. the witness of W(A), with the locked joint moved to the lock angle;
3. ``starts`` configurations of a fixed Sobol pool per lock angle, chosen among the
   ``NEAR_FACTOR * starts`` whose end-effector points lie nearest x so as to be far apart in
   joint space (greedy farthest-point selection): the nearest pool points often all lie on
   one branch of the inverse kinematics, a local minimum when x is reached on another;
4. for a point still unreached, ``ESCALATION_STARTS`` such starts from a pool
   ``ESCALATION_POOL_FACTOR`` times larger.

With these, a point whose margin (its distance to the boundary of the set) is larger than
the tolerance is reached whatever the seed; only points within the tolerance of a boundary,
or in pockets of the joint space no start comes near, depend on the seed.

Shared by the straightforward reference :func:`ftdesign.ftw.spatial.spatial_reference`
(every voxel centre) and by :func:`ftdesign.ftw.spatial.spatial_tasks` (task points).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree
from scipy.stats import qmc

from ...progress import ProgressCallback, no_progress
from ._arm import SpatialArm
from ._ik import solve
from ._kinematics import ScrewChain

__all__ = ["ESCALATION_POOL_FACTOR", "ESCALATION_STARTS", "NEAR_FACTOR", "PointMembership",
           "memberships", "point_memberships", "reach_locked"]

#: Iterations of the per-point damped least squares, per start.
POINT_ITERATIONS = 60

#: The diverse starts are chosen among this many times as many nearest pool points.
NEAR_FACTOR = 4

#: Starts of the last attempt at a point no earlier start reached...
ESCALATION_STARTS = 16

#: ... from a pool this many times larger.
ESCALATION_POOL_FACTOR = 4


@dataclass(frozen=True, eq=False)
class PointMembership:
    """Per-point answers with their witnesses.

    Attributes
    ----------
    in_pre_failure : ndarray of bool, shape (k,)
    tolerant : ndarray of bool, shape (n, k)
        In the sampled T_i(A): reached at every lock angle of joint i.
    reached : list of ndarray of bool, shape (K_i, k)
        Per joint, per lock angle, reached there (False also where the search stopped
        after an earlier lock angle failed, when ``stop_early``).
    witnesses : list of ndarray, shape (K_i, k, n)
        The configurations that reached the point (NaN where none).
    w_witness : ndarray, shape (k, n)
        The witnesses of W(A) (NaN where none).
    """

    in_pre_failure: NDArray[np.bool_]
    tolerant: NDArray[np.bool_]
    reached: list[NDArray[np.bool_]]
    witnesses: list[NDArray[np.float64]]
    w_witness: NDArray[np.float64]


class _Pool:
    """A fixed Sobol pool of configurations (free joints in ``bounds``, the others at
    ``fixed``) and a k-d tree of their end-effector points, built when first used."""

    def __init__(self, sc: ScrewChain, bounds: NDArray[np.float64], free: NDArray[np.bool_],
                 fixed: NDArray[np.float64], size: int, seed: int, stream: int):
        self._args = (sc, bounds, free, fixed, size, seed, stream)
        self.free = free
        self._built = False

    def _build(self) -> None:
        sc, bounds, free, fixed, size, seed, stream = self._args
        rng = np.random.default_rng(np.random.SeedSequence([seed, 7919, stream]))
        u = qmc.Sobol(int(free.sum()), scramble=True, seed=rng).random_base2(
            int(np.ceil(np.log2(max(size, 2)))))
        q = np.tile(fixed, (u.shape[0], 1))
        fb = bounds[free]
        q[:, free] = fb[:, 0] + u * (fb[:, 1] - fb[:, 0])
        self.q = q
        width = fb[:, 1] - fb[:, 0]
        self.inv_width = 1.0 / np.where(width > 0, width, 1.0)
        self.tree = cKDTree(sc.positions(q))
        self._built = True

    def starts(self, targets: NDArray[np.float64], count: int) -> NDArray[np.float64]:
        """``count`` starts per target, shape (k, count, n): among the pool points nearest
        the target, the nearest first, then each the farthest in joint space (range-scaled)
        from those already chosen."""
        if not self._built:
            self._build()
        near = min(NEAR_FACTOR * count, self.q.shape[0])
        _, idx = self.tree.query(targets, k=near)
        idx = np.asarray(idx).reshape(len(targets), near)
        cand = self.q[idx][:, :, self.free] * self.inv_width  # (k, near, f)
        k = len(targets)
        chosen = np.zeros((k, count), np.intp)
        dmin = np.linalg.norm(cand - cand[:, :1], axis=2)
        rows = np.arange(k)
        for s in range(1, count):
            pick = np.argmax(dmin, axis=1)
            chosen[:, s] = pick
            dmin = np.minimum(dmin, np.linalg.norm(cand - cand[rows, pick][:, None], axis=2))
        return self.q[np.take_along_axis(idx, chosen, axis=1)]


def _moved(q: NDArray[np.float64], i: int, value: float) -> NDArray[np.float64]:
    out = q.copy()
    out[:, i] = value
    return out


def _reach(sc: ScrewChain, targets: NDArray[np.float64], first: list[NDArray[np.float64]],
           pools: tuple[_Pool, _Pool], starts: int, free: NDArray[np.bool_],
           lo: NDArray[np.float64], hi: NDArray[np.float64], tol: float
           ) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """Reach each target from the ``first`` starts (each (k, n), NaN rows skipped), then the
    pool's diverse starts, then the larger pool's."""
    k, n = targets.shape[0], sc.n
    ok = np.zeros(k, bool)
    q = np.full((k, n), np.nan)
    stages = [np.stack(first, axis=1)] if first else []
    for stage in range(len(stages) + 2):
        todo = np.flatnonzero(~ok)
        if todo.size == 0:
            break
        if stage < len(stages):
            st = stages[stage][todo]
        elif stage == len(stages):
            st = pools[0].starts(targets[todo], starts)
        else:
            st = pools[1].starts(targets[todo], ESCALATION_STARTS)
        good, qs, _ = solve(sc, targets[todo], st, free, lo, hi, tol,
                            iterations=POINT_ITERATIONS)
        ok[todo] = good
        q[todo[good]] = qs[good]
    return ok, q


def point_memberships(arm: SpatialArm, targets: NDArray[np.float64],
                      lams: list[NDArray[np.float64]], pool: int, starts: int, seed: int,
                      tol: float, *, stop_early: bool = True,
                      progress: ProgressCallback = no_progress) -> PointMembership:
    """Each target's membership of W(A) and of every W_i(lambda), with witnesses.

    W(A): every joint free in A. W_i(lambda): joint i locked at each of its lock angles
    ``lams[i]`` (in order, so that each witness starts the next angle's search) and the
    others free in C (pool starts drawn in the sampling limits). With ``stop_early`` a
    target's search at joint i stops once a lock angle fails (it is out of T_i).
    ``progress(done, total)`` counts W(A), then each lock angle.

    Returns
    -------
    PointMembership
    """
    n = arm.n
    sc = arm.screw
    targets = np.asarray(targets, float)
    k = len(targets)
    A = np.asarray(arm.artificial_limits)
    C = np.asarray(arm.physical_limits)
    S = np.asarray(arm.sampling_limits)
    total = 1 + sum(v.size for v in lams)
    every = np.ones(n, bool)
    w_pools = (_Pool(sc, A, every, np.zeros(n), pool, seed, 0),
               _Pool(sc, A, every, np.zeros(n), ESCALATION_POOL_FACTOR * pool, seed, 1))
    in_w, w_q = _reach(sc, targets, [], w_pools, starts, every, A[:, 0], A[:, 1], tol)
    done = 1
    progress(done, total)
    tolerant = np.ones((n, k), bool)
    reached, witnesses = [], []
    for i in range(n):
        free = every.copy()
        free[i] = False
        lo = np.where(free, C[:, 0], -np.inf)
        hi = np.where(free, C[:, 1], np.inf)
        r_i = np.zeros((lams[i].size, k), bool)
        q_i = np.full((lams[i].size, k, n), np.nan)
        prev = np.full((k, n), np.nan)
        for j, lam in enumerate(lams[i]):
            alive = np.flatnonzero(tolerant[i]) if stop_early else np.arange(k)
            if alive.size:
                fixed = np.zeros(n)
                fixed[i] = lam
                stream = 2 + 2 * (1000 * i + j)
                pools = (_Pool(sc, S, free, fixed, pool, seed, stream),
                         _Pool(sc, S, free, fixed, ESCALATION_POOL_FACTOR * pool, seed,
                               stream + 1))
                first = [_moved(prev[alive], i, lam), _moved(w_q[alive], i, lam)]
                ok, q = _reach(sc, targets[alive], first, pools, starts, free, lo, hi, tol)
                r_i[j, alive] = ok
                q_i[j, alive] = q
                prev[alive[ok]] = q[ok]
                tolerant[i, alive] &= ok
            done += 1
            progress(done, total)
        reached.append(r_i)
        witnesses.append(q_i)
    return PointMembership(in_w, tolerant, reached, witnesses, w_q)


def memberships(arm: SpatialArm, targets: NDArray[np.float64],
                lams: list[NDArray[np.float64]], pool: int, starts: int, seed: int, tol: float,
                progress: ProgressCallback = no_progress,
                ) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Each target's membership of W(A) and of every sampled T_i(A)
    (:func:`point_memberships`, stopping a target's joint once a lock angle fails).

    Returns
    -------
    in_w : ndarray of bool, shape (k,)
    tolerant : ndarray of bool, shape (n, k)
    """
    m = point_memberships(arm, targets, lams, pool, starts, seed, tol, progress=progress)
    return m.in_pre_failure, m.tolerant


def _reach_flat(sc: ScrewChain, targets: NDArray[np.float64], starts: NDArray[np.float64],
                free: NDArray[np.bool_], lo: NDArray[np.float64], hi: NDArray[np.float64],
                tol: float) -> NDArray[np.bool_]:
    """Every (target, start) pair as its own problem, in one batch: reached from any."""
    k, s, n = starts.shape
    ok = solve(sc, np.repeat(targets, s, axis=0), starts.reshape(k * s, 1, n), free, lo, hi,
               tol)[0]
    return ok.reshape(k, s).any(axis=1)


def reach_locked(arm: SpatialArm, targets: NDArray[np.float64], joint: int,
                 values: NDArray[np.float64], pool: int, starts: int, seed: int, tol: float
                 ) -> NDArray[np.bool_]:
    """Whether each target is reached with joint ``joint`` locked at its own ``values[j]``
    and the others free in C (``joint = -1``: every joint free in A), from the starts of
    :func:`point_memberships`' pools (``starts`` spread in joint space, then twice as
    many from a larger pool), all problems in one batch. What the voxel
    route's inverse-kinematics misses are audited with."""
    n = arm.n
    sc = arm.screw
    targets = np.asarray(targets, float)
    k = len(targets)
    free = np.ones(n, bool)
    if joint < 0:
        A = np.asarray(arm.artificial_limits)
        groups = [(np.arange(k), _Pool(sc, A, free, np.zeros(n), pool, seed, 11),
                   _Pool(sc, A, free, np.zeros(n), ESCALATION_POOL_FACTOR * pool, seed, 12))]
        lo, hi = A[:, 0], A[:, 1]
    else:
        free[joint] = False
        C = np.asarray(arm.physical_limits)
        S = np.asarray(arm.sampling_limits)
        lo = np.where(free, C[:, 0], -np.inf)
        hi = np.where(free, C[:, 1], np.inf)
        values = np.asarray(values, float)
        groups = []
        for j, lam in enumerate(np.unique(values)):
            fixed = np.zeros(n)
            fixed[joint] = lam
            stream = 10 ** 6 + 2 * (1000 * joint + j)
            groups.append((np.flatnonzero(values == lam),
                           _Pool(sc, S, free, fixed, pool, seed, stream),
                           _Pool(sc, S, free, fixed, ESCALATION_POOL_FACTOR * pool, seed,
                                 stream + 1)))
    more = 2 * starts
    st = np.full((k, starts + more, n), np.nan)
    for rows, small, large in groups:
        if rows.size:
            st[rows, :starts] = small.starts(targets[rows], starts)
            st[rows, starts:] = large.starts(targets[rows], more)
    return _reach_flat(sc, targets, st, free, lo, hi, tol)
