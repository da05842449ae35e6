"""Optimal artificial limits A of an arm: the entry point.

:func:`optimize_limits` takes an :class:`~ftdesign.arm.Arm` and chooses the route itself.
Planar arms go to :func:`ftdesign.ftw.planar.optimize_planar_limits` (seeded multi-start
differential evolution and Nelder-Mead, coarse to fine); spatial arms have no optimizer yet
and are refused with a message.

Three objectives, for the arm's failure probabilities (weights w of eq. 4):

- ``"expected"``: R(A) = sum_i w_i |W(A) ∩ T_i(A)|;
- ``"ftw"``: |FTW(A)|, the area guaranteed whichever joint fails;
- ``"tasks"``: P(X, A), with R(A) as the tie-break.
"""

from __future__ import annotations

from dataclasses import replace

from numpy.typing import ArrayLike

from ..arm import Arm
from ..progress import ProgressCallback, no_progress
from .planar import OBJECTIVES, optimize_planar_limits
from .result import LimitOptimization, LimitSearch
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
    search: LimitSearch | None = None,
    resolution: int | None = None,
    starts: int | None = None,
    seed: int | None = None,
    backend: str = "auto",
    progress: ProgressCallback | None = None,
) -> LimitOptimization:
    """Artificial limits A inside the arm's C (and, with ``optimize_links``, link lengths at
    the same total length) that maximize ``objective``.

    Parameters
    ----------
    arm : Arm
        A planar arm (its link lengths, C and probabilities; its A is not used).
    objective : {"expected", "ftw", "tasks"}
    tasks : array_like, shape (k, 2), optional
        Task points X; required for ``"tasks"``.
    optimize_links : bool
    min_width : float
        Smallest width of every A_i, radians (default 0).
    initial : (lengths, A), optional
        A known design placed in the first start's population.
    search : LimitSearch, optional
        Grids, starts, search sizes and seed (default ``LimitSearch()``).
    resolution, starts, seed : int, optional
        Shorthands that replace those fields of ``search``.
    backend : {"auto", "numba", "numpy"}
    progress : callable, optional
        ``progress(done, total)``.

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
    search = LimitSearch() if search is None else search
    changes = {k: v for k, v in (("resolution", resolution), ("starts", starts),
                                 ("seed", seed)) if v is not None}
    search = replace(search, **changes) if changes else search
    if not arm.is_planar:
        raise ValueError("optimize_limits is for planar arms (link lengths); a spatial arm "
                         "has no limit optimizer yet")
    return optimize_planar_limits(
        arm.link_lengths, arm.probabilities, physical_limits=arm.physical_limits,
        objective=objective, tasks=tasks, optimize_links=optimize_links, min_width=min_width,
        initial=initial, search=search, backend=backend, progress=progress or no_progress)
