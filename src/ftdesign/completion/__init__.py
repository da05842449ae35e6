"""Will the task finish? The probability of completing a path after a locked joint.

After Xie & Maciejewski, "Maximizing the probability of task completion for redundant
robots experiencing locked joint failures", IEEE T-RO 38(1), 2022. See ``docs/task.md``
for the definitions: waypoints ``x_k``, a trajectory ``q_k``, one joint ``i`` locking
during segment ``k -> k+1`` with weight ``w_i tau_k``, ``S_i(k)`` whether the rest of the
path can still be tracked continuously with joint ``i`` frozen, and
``P(complete) = sum_i w_i sum_k tau_k S_i(k)``.

Modules
-------
path
    :class:`TaskPath` and :func:`check_path`: the waypoints and the segment weights.
planar
    Planar arms before and after a lock: self-motion samples, the locked arm's
    configurations (closed form for 3R), the post-lock search and recovery motions.
plan
    :func:`evaluate_trajectory` and :func:`plan_trajectory` (dynamic programming over the
    layered graph of self-motion samples).
result
    :class:`TaskCompletion`, the record both return.
mission
    :func:`success_probability`: P(success) from constant failure rates.
entry
    :func:`task_completion`, the one entry point, taking an :class:`~ftdesign.arm.Arm`.
"""

from .entry import DEFAULT_MAX_STEP_DEG, check_task_arm, task_completion
from .mission import success_probability
from .path import TaskPath, check_path
from .plan import check_tracking, evaluate_trajectory, plan_trajectory
from .planar import REASONS, PlanarTracking, forward_points, recovery_trajectory
from .result import TaskCompletion

__all__ = [
    "DEFAULT_MAX_STEP_DEG",
    "REASONS",
    "PlanarTracking",
    "TaskCompletion",
    "TaskPath",
    "check_path",
    "check_task_arm",
    "check_tracking",
    "evaluate_trajectory",
    "forward_points",
    "plan_trajectory",
    "recovery_trajectory",
    "success_probability",
    "task_completion",
]
