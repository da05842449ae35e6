"""One entry point: the task completion of an arm along a path (planar or spatial route)."""

from __future__ import annotations

from collections.abc import Callable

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
        For a spatial arm, or a planar arm of other than 3 or 4 joints.
    """
    if not arm.is_planar:
        raise ValueError("task completion is computed for planar 3R and 4R arms (--links or "
                         "a planar --design); spatial arms are not supported yet")
    if arm.n not in (3, 4):
        raise ValueError(f"task completion needs a planar arm of 3 or 4 joints, got {arm.n}")
    return arm


def task_completion(arm: Arm, path: TaskPath, *, trajectory: ArrayLike | None = None,
                    max_step: float = np.radians(DEFAULT_MAX_STEP_DEG), samples: int = 720,
                    locked_samples: int = 72, backend: str = "auto",
                    progress: Callable[[int, int], None] = no_progress) -> TaskCompletion:
    """P(complete) of ``arm`` along ``path``: of ``trajectory`` when given, else of the plan
    that maximizes it on the self-motion samples.

    Parameters
    ----------
    arm : Arm
        A planar 3R or 4R arm (link lengths, C, A, probabilities).
    path : TaskPath
        Planar waypoints in the arm's base frame.
    trajectory : array_like, shape (K, n), optional
        Radians, one configuration per waypoint; when given it is evaluated.
    max_step : float
        Largest joint step between waypoints, radians; pi or more is no bound.
    samples, locked_samples : int
        Self-motion samples per waypoint of the healthy arm, and of a locked 4R arm.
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
    if path.dim != 2:
        raise ValueError(f"a planar arm tracks planar points (x y), got {path.dim} coordinates")
    track = check_tracking(arm.link_lengths, physical_limits=arm.physical_limits,
                           artificial_limits=arm.artificial_limits, max_step=max_step,
                           samples=samples, locked_samples=locked_samples)
    w = arm.weights
    if trajectory is None:
        return plan_trajectory(track, path, w, progress=progress, backend=backend)
    result = evaluate_trajectory(track, path, trajectory, w, backend=backend)
    plan = plan_trajectory(track, path, w, progress=progress, backend=backend)
    gain = plan.probability - result.probability
    settings = {**result.settings, "plan_probability": plan.probability, "plan_gain": gain}
    return TaskCompletion(result.mode, result.probability, result.trajectory,
                          result.recoverable, result.first_failed, result.reasons, result.weights,
                          result.segment_weights, result.max_step, samples=plan.samples,
                          locked_samples=plan.locked_samples, settings=settings)
