"""One entry point: the task completion of an arm along a path (planar or spatial route)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike

from ..arm import Arm
from ..progress import no_progress
from .path import TaskPath
from .plan import check_tracking, evaluate_trajectory, plan_trajectory
from .result import TaskCompletion

__all__ = ["DEFAULT_MAX_STEP_DEG", "check_task_arm", "task_completion"]

#: Default largest joint step between consecutive waypoints, degrees.
DEFAULT_MAX_STEP_DEG = 10.0


def check_task_arm(arm: Arm) -> Arm:
    """Refuse an arm that task completion does not handle yet (it returns the arm).

    Raises
    ------
    ValueError
        For a spatial arm whose task is neither the position nor the full pose, or a
        planar arm of other than 3 or 4 joints.
    """
    if not arm.is_planar:
        from .spatial_plan import check_spatial_arm

        return check_spatial_arm(arm)
    if arm.n not in (3, 4):
        raise ValueError(f"task completion needs a planar arm of 3 or 4 joints, got {arm.n}")
    return arm


def task_completion(arm: Arm, path: TaskPath, *, trajectory: ArrayLike | None = None,
                    max_step: float = np.radians(DEFAULT_MAX_STEP_DEG),
                    samples: int | None = None,
                    locked_samples: int = 72, place: bool = False, starts: int | None = None,
                    place_budget: int | None = None, seed: int = 0, backend: str = "auto",
                    progress: Callable[[int, int], None] = no_progress) -> TaskCompletion:
    """P(complete) of ``arm`` along ``path``: of ``trajectory`` when given, else of the plan
    that maximizes it on the self-motion samples.

    Parameters
    ----------
    arm : Arm
        A planar 3R or 4R arm (link lengths, C, A, probabilities), or a spatial arm with
        the position or full task (the spatial route,
        :func:`~ftdesign.completion.spatial_plan.spatial_task_completion`: both bounds).
    path : TaskPath
        Waypoints in the arm's base frame: planar points, positions, or positions and
        rotation vectors (full task).
    trajectory : array_like, shape (K, n), optional
        Radians (metres for prismatic joints), one configuration per waypoint; when given
        it is evaluated.
    max_step : float
        Largest joint step between waypoints, radians (metres for a prismatic joint); pi
        or more is no bound for a revolute joint.
    samples, locked_samples : int
        Self-motion samples per waypoint of the healthy arm (default 720 planar, 32
        spatial), and of a locked 4R arm.
    place : bool
        Search the rigid placement of the path that maximizes the planned P (planar: turn
        and move in the plane, :func:`~ftdesign.completion.placement.place_path`; spatial:
        translation and yaw about the base z axis maximizing the planned lower bound,
        :func:`~ftdesign.completion.placement.place_spatial_path`); the result is the plan
        at the best placement (give no trajectory with ``place``).
    starts, seed : int
        Random starts of the placement search (default 8 planar, 4 spatial) and their seed
        (the seed also draws a spatial arm's self-motion samples).
    place_budget : int, optional
        The most coarse plans of the placement search (default: none planar, 24 spatial).
    backend : {"auto", "numba", "numpy"}
    progress : callable, optional

    Returns
    -------
    TaskCompletion
        When evaluating, its ``settings`` hold ``plan_probability`` and ``plan_gain``: what
        the plan on the same inputs reaches, and how much more that is.

    Raises
    ------
    ValueError
        For a spatial arm (not supported yet), an arm of other than 3 or 4 joints, a path
        that is not planar, or a trajectory that does not track the path.

    Examples
    --------
    >>> from ftdesign.arm import arm_from_links
    >>> from ftdesign.completion import check_path
    >>> arm = arm_from_links([1.0, 1.0, 1.0])
    >>> path = check_path([[2.0, 0.5], [1.9, 0.7], [1.8, 0.9]], dim=2)
    >>> round(task_completion(arm, path, samples=90).probability, 6)
    1.0
    """
    check_task_arm(arm)
    if place and trajectory is not None:
        raise ValueError("a placement search moves the path, so it plans: give no "
                         "trajectory with place")
    if not arm.is_planar:
        if place:
            from .placement import place_spatial

            return place_spatial(arm, path, max_step=max_step, samples=samples,
                                 starts=starts, budget=place_budget, seed=seed,
                                 backend=backend, progress=progress)
        from .spatial_plan import spatial_task_completion

        return spatial_task_completion(arm, path, trajectory=trajectory, max_step=max_step,
                                       samples=samples, seed=seed, backend=backend,
                                       progress=progress)
    samples = 720 if samples is None else samples
    if path.dim != 2:
        raise ValueError(f"a planar arm tracks planar points (x y), got {path.dim} coordinates")
    track = check_tracking(arm.link_lengths, physical_limits=arm.physical_limits,
                           artificial_limits=arm.artificial_limits, max_step=max_step,
                           samples=samples, locked_samples=locked_samples)
    w = arm.weights
    if place:
        from .placement import PLACEMENT_STARTS

        return _placed(arm, path, track, w,
                       starts=PLACEMENT_STARTS if starts is None else starts, seed=seed,
                       budget=place_budget, backend=backend, progress=progress)
    if trajectory is None:
        return replace(plan_trajectory(track, path, w, progress=progress, backend=backend),
                       path=path)
    result = evaluate_trajectory(track, path, trajectory, w, backend=backend)
    plan = plan_trajectory(track, path, w, progress=progress, backend=backend)
    gain = plan.probability - result.probability
    settings = {**result.settings, "plan_probability": plan.probability, "plan_gain": gain}
    return TaskCompletion(result.mode, result.probability, result.trajectory,
                          result.recoverable, result.first_failed, result.reasons, result.weights,
                          result.segment_weights, result.max_step, samples=plan.samples,
                          locked_samples=plan.locked_samples, settings=settings, path=path)


def _placed(arm, path, track, w, *, starts, seed, budget, backend, progress):
    from .placement import place_path, placed_path

    def solve(p: TaskPath, samples: int) -> float:
        try:
            return plan_trajectory(replace(track, samples=samples), p, w,
                                   backend=backend).probability
        except ValueError:  # no trajectory tracks the path at this placement
            return 0.0

    found = place_path(arm, path, solve=solve, samples=track.samples, starts=starts,
                       seed=seed, budget=budget, progress=progress)
    moved = placed_path(path, found.centre, found.rotation)
    return replace(plan_trajectory(track, moved, w, backend=backend), path=moved,
                   placement=found)
