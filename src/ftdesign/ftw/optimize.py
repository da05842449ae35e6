"""Optimal artificial limits A of an arm: the entry point.

:func:`optimize_limits` takes an :class:`~ftdesign.arm.Arm` and chooses the route itself.
Planar arms go to :func:`ftdesign.ftw.planar.optimize_planar_limits` (seeded multi-start
differential evolution and Nelder-Mead, coarse to fine), spatial arms to
:func:`ftdesign.ftw.spatial.optimize_spatial_limits` (seeded multi-start differential
evolution over lock-lattice indices on a coarse voxel grid, a polish on a finer one, the
final evaluation with inverse-kinematics refinement and intervals).

Three objectives, for the arm's failure probabilities (weights w of eq. 4):

- ``"expected"``: R(A) = sum_i w_i |W(A) ∩ T_i(A)|;
- ``"ftw"``: |FTW(A)|, the area (volume) guaranteed whichever joint fails;
- ``"tasks"``: P(X, A), with R(A) as the tie-break.
"""

from __future__ import annotations

from dataclasses import replace

from numpy.typing import ArrayLike

from ..arm import Arm
from ..progress import ProgressCallback, no_progress
from .planar import OBJECTIVES, optimize_planar_limits
from .result import LimitOptimization, LimitSearch
from .spatial.optimize import SpatialLimitSearch, optimize_spatial_limits
from .workspace import _check_arm

__all__ = ["OBJECTIVES", "optimize_limits"]


def optimize_limits(
    arm: Arm,
    *,
    objective: str = "expected",
    tasks: ArrayLike | None = None,
    optimize_links: bool = False,
    min_width: float = 0.0,
    initial: tuple[ArrayLike, ArrayLike] | None = None,
    search: LimitSearch | SpatialLimitSearch | None = None,
    resolution: int | None = None,
    starts: int | None = None,
    seed: int | None = None,
    backend: str = "auto",
    progress: ProgressCallback | None = None,
    joints: tuple[int, ...] | None = None,
    require: ArrayLike | None = None,
    workers: int = 1,
    scheduler: str | None = None,
) -> LimitOptimization:
    """Artificial limits A inside the arm's C (and, with ``optimize_links``, link lengths at
    the same total length) that maximize ``objective``.

    Parameters
    ----------
    arm : Arm
        A planar arm (its link lengths, C and probabilities; its A is not used) or a
        spatial one (its chain, C and probabilities; its A seeds the first start and fixes
        the joints outside ``joints``).
    objective : {"expected", "ftw", "tasks"}
    tasks : array_like, shape (k, 2) or (k, 3), optional
        Task points X; required for ``"tasks"``.
    optimize_links : bool
        Planar arms only.
    min_width : float
        Smallest width of every A_i, radians (default 0).
    initial : (lengths, A), optional
        A known design placed in the first start's population.
    search : LimitSearch or SpatialLimitSearch, optional
        Grids, starts, search sizes and seed (default ``LimitSearch()`` for a planar arm,
        ``SpatialLimitSearch()`` for a spatial one).
    resolution, starts, seed : int, optional
        Shorthands that replace those fields of ``search``.
    backend : {"auto", "numba", "numpy"}
        Planar arms.
    progress : callable, optional
        ``progress(done, total)``.
    joints : tuple of int, optional
        Spatial arms: the joints whose A varies (0-based; default all).
    require : array_like, shape (k, 3), optional
        Spatial arms: points that must lie in FTW(A) (guaranteed at every lock angle).
    workers, scheduler
        Spatial arms: run the starts on local processes or a dask.distributed scheduler.

    Returns
    -------
    LimitOptimization

    Examples
    --------
    >>> from ftdesign.arm import arm_from_links
    >>> opt = optimize_limits(arm_from_links([1, 1, 1]), objective="ftw", search=LimitSearch(
    ...     resolution=48, search_resolution=24, refine_resolution=32, starts=2, maxiter=8,
    ...     refine_iterations=20))
    >>> bool(opt.value > 0), opt.start_values.size
    (True, 2)
    """
    arm = _check_arm(arm)
    progress = progress or no_progress
    if not arm.is_planar:
        if optimize_links:
            raise ValueError("optimize_links is for planar arms; a spatial arm is its chain")
        search = SpatialLimitSearch() if search is None else search
        if not isinstance(search, SpatialLimitSearch):
            raise TypeError("a spatial arm's search is a SpatialLimitSearch")
        changes = {k: v for k, v in (("resolution", resolution), ("starts", starts),
                                     ("seed", seed)) if v is not None}
        search = replace(search, **changes) if changes else search
        return optimize_spatial_limits(
            arm.chain, arm.probabilities, physical_limits=arm.physical_limits,
            artificial_limits=arm.artificial_limits, objective=objective, tasks=tasks,
            joints=joints, min_width=min_width, require=require, search=search,
            progress=progress, workers=workers, scheduler=scheduler)
    if joints is not None or require is not None or workers != 1 or scheduler is not None:
        raise ValueError("joints, require, workers and scheduler are for spatial arms")
    search = LimitSearch() if search is None else search
    if not isinstance(search, LimitSearch):
        raise TypeError("a planar arm's search is a LimitSearch")
    changes = {k: v for k, v in (("resolution", resolution), ("starts", starts),
                                 ("seed", seed)) if v is not None}
    search = replace(search, **changes) if changes else search
    return optimize_planar_limits(
        arm.link_lengths, arm.probabilities, physical_limits=arm.physical_limits,
        objective=objective, tasks=tasks, optimize_links=optimize_links, min_width=min_width,
        initial=initial, search=search, backend=backend, progress=progress)
