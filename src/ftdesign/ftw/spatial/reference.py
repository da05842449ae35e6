"""The straightforward reference of the spatial failure-tolerant workspace.

Per voxel centre, per lock angle, an inverse-kinematics check (:mod:`._pointwise`): no
forward-kinematics marking, no classification, no band. It decides the same sets on the same
grid and lock angles as :func:`ftdesign.ftw.spatial.spatial_workspace`, so the two agree up
to the fast path's stated error; it is what the tests and the benchmark compare against.
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import ArrayLike

from ...kinematics.chain import KinematicChain
from ...probabilities import probabilities_or_equal, weights_from_probabilities
from ...progress import ProgressCallback, no_progress
from ...tolerances import RTOL_IK_MEMBERSHIP
from ..budget import ReferenceRun
from ..grid import WorkspaceGrid, grid_error_estimate
from ..result import FailureTolerantWorkspace
from ._arm import (
    DEFAULT_LOCK_SAMPLES,
    DEFAULT_RESOLUTION,
    SpatialArm,
    check_spatial_arm,
    lock_values,
    moving_joints,
    spatial_grid,
)
from ._pointwise import memberships

__all__ = ["spatial_reference"]


def spatial_reference(
    chain: KinematicChain | SpatialArm,
    probabilities: ArrayLike | None = None,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    resolution: int = DEFAULT_RESOLUTION,
    lock_samples: int = DEFAULT_LOCK_SAMPLES,
    progress: ProgressCallback | None = None,
    seed: int = 0,
    grid: WorkspaceGrid | None = None,
    pool: int = 4096,
    starts: int = 4,
) -> FailureTolerantWorkspace:
    """The straightforward reference: every voxel centre, every lock angle, an IK check.

    Parameters
    ----------
    chain, probabilities, physical_limits, artificial_limits, resolution, lock_samples, seed
        As for :func:`~ftdesign.ftw.spatial.spatial_workspace` (same grid and lock angles).
    progress : callable, optional
        ``progress(done, total)`` over the sets (W(A), then each (joint, lock angle)).
    grid : WorkspaceGrid, optional
        Use this grid instead (for example a fast result's ``grid``).
    pool : int
        Sobol configurations per lock angle from which the starts are taken.
    starts : int
        Starts per check: the pool configurations whose points lie nearest the centre.

    Returns
    -------
    FailureTolerantWorkspace
        ``estimate_direction`` is ``"two-sided"`` (lock angles sampled; a failed check is
        not a proof); ``run.timings["total_s"]`` is the run time.
    """
    t0 = time.perf_counter()
    progress = progress or no_progress
    arm = chain if isinstance(chain, SpatialArm) else check_spatial_arm(
        chain, physical_limits=physical_limits, artificial_limits=artificial_limits, seed=seed)
    n = arm.n
    w = weights_from_probabilities(probabilities_or_equal(probabilities, n), n)
    grid = grid if grid is not None else spatial_grid(arm, resolution, seed)
    centers = grid.centers().reshape(-1, 3)
    tol = RTOL_IK_MEMBERSHIP * grid.cell_size
    moving = moving_joints(arm, seed)
    lams = [lock_values(arm, i, lock_samples, moving) for i in range(n)]
    A = np.asarray(arm.artificial_limits)
    C = np.asarray(arm.physical_limits)
    W, T = memberships(arm, centers, lams, pool, starts, seed, tol, progress)
    shape = grid.shape
    Wm = W.reshape(shape)
    Tm = T.reshape(n, *shape)
    cm = grid.cell_measure
    counted = [Wm, Wm & Tm.all(axis=0)] + [Wm & Tm[i] for i in range(n)]
    return FailureTolerantWorkspace.from_masks(
        grid, Wm, Tm, w, physical_limits=C, artificial_limits=A,
        lock_samples=int(lock_samples), estimate_direction="two-sided",
        joint_types=tuple(arm.chain.joint_types),
        method=f"reference: inverse kinematics at every voxel centre and lock angle "
               f"({starts} starts from a pool of {pool})",
        error_estimate=grid_error_estimate(counted, cm),
        run=ReferenceRun({"total_s": round(time.perf_counter() - t0, 3)},
                         tuple(int(v.size) for v in lams)))
