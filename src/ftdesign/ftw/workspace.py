"""One entry point per capability: the failure-tolerant workspace and task points of an arm.

:func:`failure_tolerant_workspace` and :func:`evaluate_tasks` take an
:class:`~ftdesign.arm.Arm` (checked once, by :func:`~ftdesign.arm.arm_from_links`,
:func:`~ftdesign.arm.arm_from_chain` or the command line's loader) and choose the route
themselves: a planar arm goes to :mod:`ftdesign.ftw.planar` (exact wherever the geometry
allows), a spatial one to :mod:`ftdesign.ftw.spatial` (voxels; the task is the
end-effector point).
"""

from __future__ import annotations

from typing import Any

from numpy.typing import ArrayLike

from ..arm import Arm
from ..progress import ProgressCallback, no_progress
from .planar import planar_ftw, planar_tasks
from .result import FailureTolerantWorkspace, TaskEvaluation
from .spatial import spatial_tasks, spatial_workspace

__all__ = ["PLANAR_RESOLUTION", "evaluate_tasks", "failure_tolerant_workspace"]

#: Default grid of planar arms (cells a side of the reach square).
PLANAR_RESOLUTION = 256


def _check_arm(arm: Arm) -> Arm:
    if not isinstance(arm, Arm):
        raise TypeError(f"arm must be an ftdesign.arm.Arm (arm_from_links, arm_from_chain), "
                        f"got {type(arm).__name__}")
    return arm


def _limits(arm: Arm) -> dict[str, Any]:
    return {"physical_limits": arm.physical_limits, "artificial_limits": arm.artificial_limits}


def failure_tolerant_workspace(
    arm: Arm,
    *,
    resolution: int | None = None,
    lock_samples: int | None = None,
    seed: int = 0,
    progress: ProgressCallback | None = None,
    workers: int = 1,
    scheduler: str | None = None,
    lock_refinement: int | None = None,
) -> FailureTolerantWorkspace:
    """W(A), every T_i(A), FTW(A), rho and R(A) of an arm, on a grid.

    Parameters
    ----------
    arm : Arm
        Its link lengths (planar) or chain (spatial), C, A and probabilities.
    resolution : int, optional
        Cells along the longest grid axis (default ``PLANAR_RESOLUTION`` for a planar arm,
        :data:`ftdesign.ftw.spatial.DEFAULT_RESOLUTION` for a spatial one).
    lock_samples : int, optional
        Lock angles per joint where lambda is sampled (each route's default).
    seed : int
        Seed of the spatial sampling (a planar arm samples nothing at random).
    progress : callable, optional
        ``progress(done, total)``.
    workers, scheduler
        Spatial arms: local worker processes, or a dask.distributed scheduler address
        (the same answer either way). A planar arm is computed in one process.
    lock_refinement : int, optional
        Spatial arms: bisection levels of the adaptive lock sampling (default 0, the
        ``lock_samples`` angles only); the record's ``budget.intervals`` give
        ``[inner, outer]`` of every volume either way.

    Returns
    -------
    FailureTolerantWorkspace

    Examples
    --------
    >>> import numpy as np
    >>> from ftdesign.arm import arm_from_links
    >>> arm = arm_from_links([1, 1, 1], artificial_limits=np.radians([[-60, 60]] * 3))
    >>> r = failure_tolerant_workspace(arm, resolution=64)
    >>> r.grid.dim, r.measure_name, bool(0 < r.ftw_measure < r.pre_failure_measure)
    (2, 'area', True)
    """
    arm = _check_arm(arm)
    progress = progress or no_progress
    if arm.is_planar:
        if workers != 1 or scheduler is not None or lock_refinement is not None:
            raise ValueError("workers, scheduler and lock_refinement are for spatial arms; a "
                             "planar arm is computed in one process")
        kw = {} if lock_samples is None else {"lock_samples": lock_samples}
        return planar_ftw(arm.link_lengths, arm.probabilities, **_limits(arm),
                          resolution=PLANAR_RESOLUTION if resolution is None else resolution,
                          progress=progress, **kw)
    kw = {k: v for k, v in (("resolution", resolution), ("lock_samples", lock_samples),
                            ("lock_refinement", lock_refinement)) if v is not None}
    return spatial_workspace(arm.chain, arm.probabilities, **_limits(arm), seed=seed,
                             progress=progress, scheduler=scheduler,
                             workers=workers, **kw)


def evaluate_tasks(
    arm: Arm,
    points: ArrayLike,
    *,
    lock_samples: int | None = None,
    seed: int = 0,
) -> TaskEvaluation:
    """rho, guarantees and P(X, A) for task points X, each decided at the point itself.

    Parameters
    ----------
    arm : Arm
    points : array_like, shape (k, 2) for a planar arm, (k, 3) for a spatial one
    lock_samples : int, optional
        Lock angles per joint where lambda is sampled (each route's default); give a
        spatial result's ``lock_samples`` to test the lock angles its voxels saw.
    seed : int
        Seed of the spatial inverse-kinematics starts.

    Returns
    -------
    TaskEvaluation

    Examples
    --------
    >>> import numpy as np
    >>> from ftdesign.arm import arm_from_links
    >>> arm = arm_from_links([1, 1, 1], artificial_limits=np.radians([[-60, 60], [-90, 90],
    ...                                                              [-90, 90]]))
    >>> evaluate_tasks(arm, [[2.0, 0.0], [2.9, 0.0]]).guaranteed.tolist()
    [True, False]
    """
    arm = _check_arm(arm)
    kw = {} if lock_samples is None else {"lock_samples": lock_samples}
    if arm.is_planar:
        return planar_tasks(arm.link_lengths, points, arm.probabilities, **_limits(arm), **kw)
    return spatial_tasks(arm.chain, points, arm.probabilities, **_limits(arm), seed=seed, **kw)
