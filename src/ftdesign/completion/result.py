"""The record of a task-completion study: P(complete), S_i(k), and the trajectory."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..display import displayed
from .planar import REASONS

__all__ = ["TaskCompletion"]


@displayed("task_completion")
@dataclass(frozen=True, eq=False)
class TaskCompletion:
    """Whether a task can still be finished after one joint locks, and how likely.

    ``P(complete) = sum_i w_i sum_k tau_k S_i(k)`` (``docs/task.md``).

    Attributes
    ----------
    mode : str
        ``"evaluate"`` (a given trajectory) or ``"plan"`` (the trajectory maximizing P on
        the self-motion samples).
    probability : float
        P(complete). For planar 3R arms it is exact on the waypoints; for sampled
        post-lock motion (planar 4R) it is the value on the samples.
    trajectory : ndarray, shape (K, n)
        One configuration per waypoint, radians.
    recoverable : ndarray of bool, shape (K, n)
        ``S_i(k)``; the last row (no segment left) is all true.
    first_failed : ndarray of intp, shape (K, n)
        The first waypoint the locked arm cannot reach, ``-1`` where it can finish.
    reasons : ndarray of int8, shape (K, n)
        Index into :data:`~ftdesign.completion.planar.REASONS`.
    weights : ndarray, shape (n,)
        ``w_i``, eq. (4).
    segment_weights : ndarray, shape (K - 1,)
        ``tau_k``.
    max_step : float
        Radians.
    samples : int
        Self-motion samples per waypoint (the plan's grid; 0 when evaluating).
    locked_samples : int or None
        Samples of a locked arm's self-motion (4R), None when exact (3R).
    settings : dict
        Further inputs for the JSON record (limits, seed, ...).
    probability_upper : float or None
        Spatial arms: an upper bound of P(complete), from S_i(k) that is 0 only where a
        later waypoint is proven out of the locked arm's reach; :attr:`probability` is then
        the lower bound (S_i(k) = 1 only for a recovery found and verified). None for
        planar arms, whose P is exact on the waypoints (3R) or on the samples (4R).
    recoverable_upper : ndarray of bool, shape (K, n), or None
        Spatial arms: the S_i(k) of the upper bound.
    recoveries : dict or None
        Spatial arms: ``{(i, k): ndarray (K - k, n)}``, the verified recovery of each
        (joint, waypoint) counted in the lower bound, from ``q_k`` to the last waypoint.
    """

    mode: str
    probability: float
    trajectory: NDArray[np.float64]
    recoverable: NDArray[np.bool_]
    first_failed: NDArray[np.intp]
    reasons: NDArray[np.int8]
    weights: NDArray[np.float64]
    segment_weights: NDArray[np.float64]
    max_step: float
    samples: int = 0
    locked_samples: int | None = None
    settings: dict[str, Any] = field(default_factory=dict)
    path: Any = None
    placement: Any = None
    probability_upper: float | None = None
    recoverable_upper: NDArray[np.bool_] | None = None
    recoveries: dict[tuple[int, int], NDArray[np.float64]] | None = field(default=None,
                                                                            repr=False)

    @property
    def per_joint(self) -> NDArray[np.float64]:
        """Completion fraction of each joint, ``sum_k tau_k S_i(k)``, shape (n,)."""
        if self.segment_weights.size == 0:
            return np.ones(self.weights.size)
        # a sum of tau_k: clipped, so that rounding never puts it above one
        return np.clip(self.segment_weights @ self.recoverable[:-1].astype(float), 0.0, 1.0)

    @property
    def per_waypoint(self) -> NDArray[np.float64]:
        """``sum_i w_i S_i(k)`` per waypoint, shape (K,): the colour of the path figure."""
        return self.recoverable.astype(float) @ self.weights

    def failures(self) -> list[dict[str, Any]]:
        """Each (joint, waypoint) whose lock ends the task, 1-based as in the JSON."""
        out = []
        for k, i in np.argwhere(~self.recoverable):
            row = {"joint": int(i) + 1, "waypoint": int(k) + 1,
                   "first_unreachable": int(self.first_failed[k, i]) + 1,
                   "reason": REASONS[int(self.reasons[k, i])]}
            if self.recoverable_upper is not None:
                row["proven"] = not bool(self.recoverable_upper[k, i])
            out.append(row)
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields of the ``ftdesign/task/1`` document (waypoints 1-based)."""
        return {
            "mode": self.mode,
            "probability_of_completion": float(self.probability),
            "per_joint": [{"joint": i + 1, "weight": float(w), "completion": float(f)}
                          for i, (w, f) in enumerate(zip(self.weights, self.per_joint,
                                                         strict=True))],
            "recoverable": self.recoverable.astype(int).tolist(),
            "trajectory": self.trajectory.tolist(),
            "max_step": float(np.degrees(self.max_step)),
            "samples": int(self.samples),
            "locked_samples": self.locked_samples,
            "failures": self.failures(),
            **self._bounds(),
            **self.settings,
            **({} if self.placement is None else {"placement": self.placement.to_dict()}),
        }

    def _bounds(self) -> dict[str, Any]:
        """The spatial keys: both bounds, and ``recoverable`` as lower/upper."""
        if self.probability_upper is None or self.recoverable_upper is None:
            return {}
        return {"probability_lower": float(self.probability),
                "probability_upper": float(self.probability_upper),
                "recoverable": {"lower": self.recoverable.astype(int).tolist(),
                                "upper": self.recoverable_upper.astype(int).tolist()}}

