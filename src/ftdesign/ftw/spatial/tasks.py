"""Task points of a spatial arm, each decided by inverse kinematics."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ...kinematics.chain import KinematicChain
from ...probabilities import probabilities_or_equal, weights_from_probabilities
from ...tolerances import TASK_RTOL
from ..result import TaskEvaluation
from ._arm import DEFAULT_LOCK_SAMPLES, SpatialArm, check_spatial_arm, lock_values, moving_joints
from ._pointwise import memberships

__all__ = ["spatial_tasks"]


def spatial_tasks(
    chain: KinematicChain | SpatialArm,
    points: ArrayLike,
    probabilities: ArrayLike | None = None,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    lock_samples: int = DEFAULT_LOCK_SAMPLES,
    seed: int = 0,
    pool: int = 4096,
    starts: int = 8,
) -> TaskEvaluation:
    """rho, guarantees and P(X, A) for task points, each decided by inverse kinematics.

    Every point is tested itself (not the voxel holding it): in W(A) with all joints in A,
    and in T_i(A) at each of the lock angles :func:`~ftdesign.ftw.spatial.spatial_workspace`
    samples, the other joints in C. A point counts as reached within ``TASK_RTOL`` times
    the chain's size. As everywhere here, a reached point is certain and a point not
    reached was missed by ``starts`` local searches; the lock angles are sampled.

    Parameters
    ----------
    chain : KinematicChain or SpatialArm
    points : array_like, shape (k, 3)
    probabilities, physical_limits, artificial_limits, lock_samples, seed
        As for :func:`~ftdesign.ftw.spatial.spatial_workspace`.
    pool, starts : int
        Sobol configurations per lock angle, and how many of those nearest the point start
        a search.

    Returns
    -------
    TaskEvaluation

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.interop.dh import dh_chain
    >>> arm = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(0.5, 0.0, 0.0),
    ...                DHLink(0.4, 0.0, 0.0), DHLink(0.1, 0.0, 0.0)))
    >>> ev = spatial_tasks(dh_chain(arm), [[0.5, 0.0, 0.0], [0.9, 0.0, 0.0]], lock_samples=4,
    ...                    pool=512, starts=2)
    >>> ev.in_pre_failure.tolist(), ev.tolerant[3].tolist()  # T_4: 0.2 <= |x| <= 0.8
    ([True, True], [True, False])
    """
    arm = chain if isinstance(chain, SpatialArm) else check_spatial_arm(
        chain, physical_limits=physical_limits, artificial_limits=artificial_limits, seed=seed)
    n = arm.n
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
        raise ValueError(f"points must be finite, with 3 coordinates each (x y z), got shape "
                         f"{pts.shape}")
    w = weights_from_probabilities(probabilities_or_equal(probabilities, n), n)
    sc = arm.screw
    scale = float(sc.reach_radii()[sc.revolute].max(initial=0.0)) or 1.0
    tol = TASK_RTOL * scale
    moving = moving_joints(arm, seed)
    lams = [lock_values(arm, i, lock_samples, moving) for i in range(n)]
    in_w, tolerant = memberships(arm, pts, lams, pool, starts, seed, tol)
    return TaskEvaluation.from_membership(pts, in_w, tolerant, w)
