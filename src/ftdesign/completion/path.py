"""A task path: ordered waypoints and the weights of the segments a joint may lock in.

See ``docs/task.md``. The path is ``x_0 ... x_{K-1}``; an optional time column gives, on
row ``k``, the duration of segment ``k -> k+1`` (the last row's time is ignored). A joint
locks during segment ``k`` with weight ``tau_k``: uniform by default, proportional to the
segment's duration when times are given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import short_repr

__all__ = ["TaskPath", "check_path"]


@dataclass(frozen=True, eq=False)
class TaskPath:
    """Checked waypoints of a task, in order (built by :func:`check_path`).

    Attributes
    ----------
    waypoints : ndarray, shape (K, d)
        Planar points (``d = 2``) or positions (``d = 3``), metres, in the base frame.
    segment_weights : ndarray, shape (K - 1,)
        ``tau_k``: the probability that the lock falls in segment ``k -> k+1``, given that
        one joint locks during the task; sums to one (empty for ``K = 1``).
    durations : ndarray, shape (K - 1,) or None
        Segment durations when the path had a time column.
    """

    waypoints: NDArray[np.float64]
    segment_weights: NDArray[np.float64]
    durations: NDArray[np.float64] | None = None

    @property
    def size(self) -> int:
        """Number of waypoints ``K``."""
        return int(self.waypoints.shape[0])

    @property
    def dim(self) -> int:
        """Coordinates per waypoint."""
        return int(self.waypoints.shape[1])


def check_path(waypoints: ArrayLike, *, dim: int, times: ArrayLike | None = None,
               name: str = "path") -> TaskPath:
    """Validate a path of ``dim`` coordinates per waypoint, with optional segment times.

    Parameters
    ----------
    waypoints : array_like, shape (K, dim) or (K, dim + 1)
        One waypoint per row. With ``dim + 1`` columns and ``times`` not given, the last
        column is the duration of segment ``k -> k+1`` (its last row is ignored).
    dim : int
        2 for planar points, 3 for positions.
    times : array_like, shape (K,), optional
        Segment durations, as the time column would give them.
    name : str
        Argument name for error messages.

    Returns
    -------
    TaskPath

    Raises
    ------
    ValueError
        If the array is not two-dimensional with ``dim`` (or ``dim + 1``) columns, has no
        row, holds NaN or infinity, or a duration is negative or all are zero.

    Examples
    --------
    >>> p = check_path([[1.0, 0.0], [1.5, 0.0], [2.0, 0.0]], dim=2)
    >>> p.size, p.segment_weights.tolist()
    (3, [0.5, 0.5])
    >>> check_path([[1, 0, 1.0], [2, 0, 3.0], [3, 0, 0.0]], dim=2).segment_weights.tolist()
    [0.25, 0.75]
    """
    arr = np.asarray(waypoints, dtype=float)
    if arr.ndim != 2 or arr.shape[0] == 0 or arr.shape[1] not in (dim, dim + 1):
        raise ValueError(f"{name} must hold one waypoint per row with {dim} coordinates "
                         f"(and optionally a time column), got shape {arr.shape}")
    if arr.shape[1] == dim + 1:
        if times is not None:
            raise ValueError(f"{name} has a time column and times were given too")
        times, arr = arr[:, dim], arr[:, :dim]
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise ValueError(f"{name} must be finite, got {short_repr(arr[bad])} on waypoint {bad}")
    K = arr.shape[0]
    durations = None
    if times is not None:
        t = np.asarray(times, dtype=float).reshape(-1)
        if t.shape != (K,):
            raise ValueError(f"{name} times must have one value per waypoint ({K}), got "
                             f"{t.size}")
        durations = t[:-1].copy()
        if not np.all(np.isfinite(durations)) or np.any(durations < 0):
            raise ValueError(f"{name} segment durations must be finite and >= 0, got "
                             f"{short_repr(durations)}")
        if K > 1 and durations.sum() <= 0:
            raise ValueError(f"{name} segment durations must not all be zero")
    if K == 1:
        tau = np.zeros(0)
    elif durations is None:
        tau = np.full(K - 1, 1.0 / (K - 1))
    else:
        tau = durations / durations.sum()
    return TaskPath(arr.copy(), tau, durations)
