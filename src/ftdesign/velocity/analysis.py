"""The velocity-limited fault tolerance of a Jacobian, or of a stack of them.

With the guaranteed speed ``r_S`` of each failure set (:mod:`ftdesign.velocity.speed`) and
the failure-set weights ``w_S`` of :func:`ftdesign.probabilities.failure_set_weights`,

    F_v = sum_S w_S r_S,        worst case  min_S r_S,

in the same way as eq. (3) builds ``F`` from the post-failure ``sigma_min``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_failures, check_jacobian, check_velocity_limits
from ..display import displayed
from ..measures import min_over_possible_sets, per_row
from ..probabilities import failure_set_weights, failure_sets, probabilities_or_equal
from .speed import speed_and_direction

__all__ = ["SAMPLE_KEYS", "VelocityAnalysis", "analyze_velocity"]

#: The keys of one sample of a stack (:meth:`VelocityAnalysis.sample_dict`), in order.
SAMPLE_KEYS = ("guaranteed_speed", "fault_tolerance_velocity", "worst_case_velocity",
               "limiting_direction")


@displayed("velocity_analysis")
@dataclass(frozen=True)
class VelocityAnalysis:
    """Velocity-limited fault tolerance of one Jacobian or of a stack of them.

    The guaranteed speed of the intact arm (:attr:`speed_before_failure`) is computed when
    first read. The per-Jacobian fields follow the rows of a flat stack
    (:func:`ftdesign.measures.take_rows` and :func:`ftdesign.measures.concatenate_rows`
    select and join them, also when the record is a field of another, as in
    :class:`ftdesign.analysis.WorkspaceAnalysis`).

    Attributes
    ----------
    jacobian : ndarray, shape (..., m, n)
        Task Jacobian(s).
    lower : ndarray, shape (n,)
        Smallest joint velocities (rad/s, m/s), ``<= 0``.
    upper : ndarray, shape (n,)
        Largest joint velocities, ``>= 0``.
    probabilities : ndarray, shape (n,)
        Joint failure probabilities (all equal when none were given).
    failures : int
        Number ``k`` of simultaneous failures.
    failure_sets : ndarray of int, shape (s, k)
        0-based joints of each failure set, in the order of
        :func:`ftdesign.probabilities.failure_sets`.
    set_weights : ndarray, shape (s,)
        Weight ``w_S`` of each set (sums to one).
    guaranteed_speed : ndarray, shape (..., s)
        ``r_S``: radius of the largest ball about the origin in each post-failure polytope.
    limiting_directions : ndarray, shape (..., s, m)
        Unit direction of each set in which ``r_S`` is reached.
    fault_tolerance_velocity : ndarray, shape (...)
        ``F_v = sum_S w_S r_S``.
    worst_case_velocity : ndarray, shape (...)
        ``min_S r_S`` over all failure sets.

    """

    jacobian: NDArray[np.float64] = per_row()
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    probabilities: NDArray[np.float64]
    failures: int
    failure_sets: NDArray[np.intp]
    set_weights: NDArray[np.float64]
    guaranteed_speed: NDArray[np.float64] = per_row()
    limiting_directions: NDArray[np.float64] = per_row()
    fault_tolerance_velocity: NDArray[np.float64] = per_row()
    worst_case_velocity: NDArray[np.float64] = per_row()

    @cached_property
    def speed_before_failure(self) -> NDArray[np.float64]:
        """The guaranteed speed of the intact arm, shape (...): an upper bound of every
        ``r_S``."""
        r, _ = speed_and_direction(self.jacobian, self.upper, self.lower,
                                   sets=np.zeros((1, 0), dtype=np.intp))
        return r[..., 0]

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the stack (``()`` for one Jacobian)."""
        return tuple(self.jacobian.shape[:-2])

    @property
    def worst_case_velocity_possible(self) -> NDArray[np.float64]:
        """``min_S r_S`` over the sets that can occur (weight > 0), shape (...)."""
        return min_over_possible_sets(self.guaranteed_speed, self.set_weights)

    @property
    def limiting_set(self) -> NDArray[np.intp]:
        """Index of the failure set with the smallest ``r_S``, shape (...)."""
        return np.argmin(self.guaranteed_speed, axis=-1)

    @property
    def limiting_direction(self) -> NDArray[np.float64]:
        """Limiting direction of the worst failure set, shape (..., m): the direction in
        which the end effector is slowest after the worst failure."""
        idx = self.limiting_set[..., None, None]
        return np.take_along_axis(self.limiting_directions, idx, axis=-2)[..., 0, :]

    def sample(self, index: int | tuple[int, ...]) -> VelocityAnalysis:
        """The analysis of one Jacobian of the stack."""
        if not self.shape:
            raise ValueError("sample needs the analysis of a stack of Jacobians")

        def pick(x: NDArray) -> NDArray:
            return np.asarray(x[index])

        return VelocityAnalysis(
            jacobian=pick(self.jacobian), lower=self.lower, upper=self.upper,
            probabilities=self.probabilities, failures=self.failures,
            failure_sets=self.failure_sets, set_weights=self.set_weights,
            guaranteed_speed=pick(self.guaranteed_speed),
            limiting_directions=pick(self.limiting_directions),
            fault_tolerance_velocity=pick(self.fault_tolerance_velocity),
            worst_case_velocity=pick(self.worst_case_velocity),
        )

    def sample_columns(self) -> dict[str, NDArray[np.float64]]:
        """The columns of :data:`SAMPLE_KEYS` over a flat stack, one row per Jacobian:
        ``guaranteed_speed`` (N, s), ``fault_tolerance_velocity`` (N,),
        ``worst_case_velocity`` (N,), ``limiting_direction`` (N, m)."""
        if len(self.shape) != 1:
            raise ValueError(f"sample_columns needs a flat stack of Jacobians, got shape "
                             f"{self.shape}")
        return {"guaranteed_speed": self.guaranteed_speed,
                "fault_tolerance_velocity": self.fault_tolerance_velocity,
                "worst_case_velocity": self.worst_case_velocity,
                "limiting_direction": self.limiting_direction}

    def sample_dict(self, i: int) -> dict:
        """Sample ``i`` (0-based) of a flat stack: the keys of :data:`SAMPLE_KEYS`, as in
        the ``samples`` of ``ftdesign analyze --velocity-limits``.

        Examples
        --------
        >>> a = analyze_velocity(np.stack([np.eye(2, 3), 2 * np.eye(2, 3)]), 1.0)
        >>> a.sample_dict(1)["guaranteed_speed"]
        [0.0, 0.0, 2.0]
        """
        return {k: np.asarray(v[i]).tolist() for k, v in self.sample_columns().items()}

    def to_dict(self) -> dict:
        """JSON-ready dictionary for a single Jacobian; joints numbered from 1.

        Keys: ``velocity_limits`` (``{"lower", "upper"}``), ``guaranteed_speed`` (one per
        failure set, in the order of ``failure_sets``), ``fault_tolerance_velocity``,
        ``worst_case_velocity``, ``worst_case_velocity_possible``, ``limiting_direction``
        (of the worst set), ``limiting_failure_set`` (its joints), ``limiting_directions``
        (one per set) and ``speed_before_failure``.

        Examples
        --------
        >>> d = analyze_velocity([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]], 1.0).to_dict()
        >>> [round(r, 6) for r in d["guaranteed_speed"]], d["limiting_failure_set"]
        ([0.707107, 0.707107, 1.0], [1])
        """
        if self.shape:
            raise ValueError("to_dict needs the analysis of a single Jacobian (see sample)")
        return {
            "velocity_limits": {"lower": self.lower.tolist(), "upper": self.upper.tolist()},
            "guaranteed_speed": self.guaranteed_speed.tolist(),
            "fault_tolerance_velocity": float(self.fault_tolerance_velocity),
            "worst_case_velocity": float(self.worst_case_velocity),
            "worst_case_velocity_possible": float(self.worst_case_velocity_possible),
            "limiting_direction": self.limiting_direction.tolist(),
            "limiting_failure_set": [int(j) + 1 for j in self.failure_sets[self.limiting_set]],
            "limiting_directions": self.limiting_directions.tolist(),
            "speed_before_failure": float(self.speed_before_failure),
        }


def analyze_velocity(J: ArrayLike, upper: ArrayLike, lower: ArrayLike | None = None, *,
                     probabilities: ArrayLike | None = None, failures: int = 1
                     ) -> VelocityAnalysis:
    """Velocity-limited fault tolerance ``F_v`` of ``J`` or of a stack of Jacobians.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Task Jacobian(s); for the ``full`` task the linear rows divided by the length scale
        (:func:`ftdesign.kinematics.task.task_jacobian`), as for ``sigma_min``.
    upper, lower : float or array_like, shape (n,)
        Joint velocity limits ``lower <= 0 <= upper`` (rad/s, m/s; ``lower`` defaults to
        ``-upper``).
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities; default all equal.
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - 1`` (``r_S = 0`` when
        ``n - k < m``).

    Returns
    -------
    VelocityAnalysis

    Examples
    --------
    >>> a = analyze_velocity([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]], [1.0, 1.0, 2.0])
    >>> a.guaranteed_speed.round(6).tolist(), round(float(a.fault_tolerance_velocity), 6)
    ([0.707107, 0.707107, 1.0], 0.804738)
    """
    J = check_jacobian(J, redundant=False)
    m, n = J.shape[-2:]
    lo, hi = check_velocity_limits(upper, lower, n)
    k = check_failures(failures, n)
    p = probabilities_or_equal(probabilities, n)
    w = failure_set_weights(p, n, k)
    sets = failure_sets(n, k)
    r, u = speed_and_direction(J, hi, lo, sets=sets)
    return VelocityAnalysis(
        jacobian=J, lower=lo, upper=hi, probabilities=p, failures=k, failure_sets=sets,
        set_weights=w, guaranteed_speed=r, limiting_directions=u,
        fault_tolerance_velocity=np.einsum("...s,s->...", r, w),
        worst_case_velocity=r.min(axis=-1),
    )


