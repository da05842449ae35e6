"""Per-point membership by inverse kinematics (private).

Per point, per lock angle, a plain damped least-squares iteration with the joints clipped to
their bounds, from the ``starts`` configurations of a fixed Sobol pool (per lock angle)
whose end-effector points lie nearest the point. It uses the chain's screw form (verified
against the chain's own forward kinematics when the arm is checked) for speed.

Shared by the straightforward reference :func:`ftdesign.ftw.spatial.spatial_reference`
(every voxel centre) and by :func:`ftdesign.ftw.spatial.spatial_tasks` (task points).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree
from scipy.stats import qmc

from ...progress import ProgressCallback, no_progress
from ._arm import SpatialArm
from ._kinematics import ScrewChain

__all__ = ["memberships"]

#: Iterations of the reference's damped least squares.
REFERENCE_ITERATIONS = 100

#: Damping of the reference's least squares, relative to the chain's size.
REFERENCE_DAMPING = 1e-2


def _dls(sc: ScrewChain, x: NDArray[np.float64], q: NDArray[np.float64],
         free: NDArray[np.bool_], lo: NDArray[np.float64], hi: NDArray[np.float64],
         tol: float) -> NDArray[np.bool_]:
    """Plain damped least squares with clipping; True where ``|f(q) - x| <= tol``."""
    scale = float(sc.reach_radii()[sc.revolute].max(initial=0.0)) or 1.0
    mu2 = (REFERENCE_DAMPING * scale) ** 2
    q = np.clip(q, lo, hi)
    done = np.zeros(len(q), bool)
    for _ in range(REFERENCE_ITERATIONS):
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        p, J = sc.positions_and_jacobians(q[act])
        J[:, :, ~free] = 0.0
        e = x[act] - p
        done[act] = np.linalg.norm(e, axis=1) <= tol
        A = J @ np.swapaxes(J, 1, 2) + mu2 * np.eye(3)
        step = np.einsum("kan,ka->kn", J, np.linalg.solve(A, e[..., None])[..., 0])
        q[act] = np.clip(q[act] + step, lo, hi)
    return done | (np.linalg.norm(x - sc.positions(q), axis=1) <= tol)


def _member(sc: ScrewChain, targets: NDArray[np.float64], bounds: NDArray[np.float64],
            pool_bounds: NDArray[np.float64], free: NDArray[np.bool_],
            fixed: NDArray[np.float64], pool: int, starts: int, seed: int, stream: int,
            tol: float) -> NDArray[np.bool_]:
    """Reachability of each target with the free joints in ``bounds`` and the others at
    ``fixed``, from the nearest points of a Sobol pool inside ``pool_bounds``."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, 7919, stream]))
    u = qmc.Sobol(int(free.sum()), scramble=True, seed=rng).random_base2(
        int(np.ceil(np.log2(pool))))
    q = np.tile(fixed, (u.shape[0], 1))
    fb = pool_bounds[free]
    q[:, free] = fb[:, 0] + u * (fb[:, 1] - fb[:, 0])
    tree = cKDTree(sc.positions(q))
    _, near = tree.query(targets, k=starts)
    near = np.asarray(near).reshape(len(targets), starts)
    out = np.zeros(len(targets), bool)
    lo = np.where(free, bounds[:, 0], -np.inf)
    hi = np.where(free, bounds[:, 1], np.inf)
    for j in range(starts):
        todo = np.flatnonzero(~out)
        if todo.size == 0:
            break
        out[todo] = _dls(sc, targets[todo], q[near[todo, j]].copy(), free, lo, hi, tol)
    return out


def memberships(arm: SpatialArm, targets: NDArray[np.float64],
                 lams: list[NDArray[np.float64]], pool: int, starts: int, seed: int, tol: float,
                 progress: ProgressCallback = no_progress,
                 ) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Each target's membership of W(A) and of every T_i(A), by :func:`_member`.

    W(A): every joint free in A. T_i(A): joint i locked at each of its lock angles
    ``lams[i]`` and the others free in C (starts drawn in the sampling limits); a target
    stays in T_i(A) only while every lock angle reaches it, so the searches stop for the
    targets already lost. ``progress(done, total)`` counts W(A), then each lock angle.

    Returns
    -------
    in_w : ndarray of bool, shape (k,)
    tolerant : ndarray of bool, shape (n, k)
    """
    n = arm.n
    sc = arm.screw
    A = np.asarray(arm.artificial_limits)
    C = np.asarray(arm.physical_limits)
    S = np.asarray(arm.sampling_limits)
    total = 1 + sum(v.size for v in lams)
    in_w = _member(sc, targets, A, A, np.ones(n, bool), np.zeros(n), pool, starts, seed, 0, tol)
    done = 1
    progress(done, total)
    tolerant = np.ones((n, len(targets)), bool)
    for i in range(n):
        free = np.ones(n, bool)
        free[i] = False
        for k, lam in enumerate(lams[i]):
            fixed = np.zeros(n)
            fixed[i] = lam
            alive = np.flatnonzero(tolerant[i])
            if alive.size:
                tolerant[i, alive] = _member(sc, targets[alive], C, S, free, fixed, pool,
                                             starts, seed, 1 + 1000 * i + k, tol)
            done += 1
            progress(done, total)
    return in_w, tolerant
