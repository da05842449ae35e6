"""The end-effector velocity jump at the moment of a failure.

An arm moving with joint velocity ``qdot`` (within its limits) has end-effector velocity
``x = J qdot``. When the joints of a failure set ``S`` lock, their share ``J_S qdot_S`` is
lost at once: the *immediate jump* is ``||J_S qdot_S||``. The other joints can re-plan at
once to any ``qdot'`` within their limits; the *minimum jump* is

    min_{qdot_min,-S <= qdot' <= qdot_max,-S} ||J qdot - J_{-S} qdot'||,

a bounded least-squares problem (:func:`scipy.optimize.lsq_linear`, the exact active-set
method ``bvls``). It is 0 exactly when ``x`` lies in the post-failure polytope ``P_S``.

References
----------
H. Abdi, S. Nahavandi, Y. Frayman and A. A. Maciejewski, "Optimal mapping of joint faults
into healthy joint velocity space for fault-tolerant redundant manipulators", Robotica
30(4), 2012.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_failures, check_jacobian, check_vector, check_velocity_limits
from ..display import displayed
from ..probabilities import failure_sets
from ..tolerances import TOL_VELOCITY_JUMP

__all__ = ["VelocityJump", "velocity_jump"]


@displayed("velocity_jump")
@dataclass(frozen=True)
class VelocityJump:
    """Velocity jumps of one configuration and joint velocity, per failure set.

    Attributes
    ----------
    jacobian : ndarray, shape (m, n)
    joint_velocity : ndarray, shape (n,)
        ``qdot`` before the failure.
    lower : ndarray, shape (n,)
        Smallest joint velocities (``<= 0``).
    upper : ndarray, shape (n,)
        Largest joint velocities (``>= 0``).
    failure_sets : ndarray of int, shape (s, k)
        0-based joint indices of each failure set.
    immediate_jump : ndarray, shape (s,)
        ``||J_S qdot_S||``: the velocity lost when nothing re-plans.
    minimum_jump : ndarray, shape (s,)
        The least jump reachable by re-planning the other joints within their limits.
    replanned_velocity : ndarray, shape (s, n)
        The re-planned ``qdot'`` that reaches it (0 at the locked joints).
    """

    jacobian: NDArray[np.float64]
    joint_velocity: NDArray[np.float64]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    failure_sets: NDArray[np.intp]
    immediate_jump: NDArray[np.float64]
    minimum_jump: NDArray[np.float64]
    replanned_velocity: NDArray[np.float64]

    def to_dict(self) -> dict:
        """JSON-ready dictionary; joints numbered from 1.

        Keys: ``joint_velocity``, ``end_effector_velocity``, ``failure_sets`` (one
        ``{"joints", "immediate_jump", "minimum_jump", "replanned_velocity"}`` per set).
        """
        return {
            "joint_velocity": self.joint_velocity.tolist(),
            "end_effector_velocity": (self.jacobian @ self.joint_velocity).tolist(),
            "failure_sets": [
                {"joints": [int(j) + 1 for j in S], "immediate_jump": float(a),
                 "minimum_jump": float(b), "replanned_velocity": q.tolist()}
                for S, a, b, q in zip(self.failure_sets, self.immediate_jump,
                                      self.minimum_jump, self.replanned_velocity, strict=True)
            ],
        }


def velocity_jump(J: ArrayLike, qdot: ArrayLike, upper: ArrayLike,
                  lower: ArrayLike | None = None, *, failures: int = 1) -> VelocityJump:
    """Immediate and minimum end-effector velocity jumps when joints lock mid-motion.

    Parameters
    ----------
    J : array_like, shape (m, n)
        Task Jacobian at the configuration.
    qdot : array_like, shape (n,)
        Joint velocity when the failure happens, within the limits.
    upper, lower : float or array_like, shape (n,)
        Joint velocity limits ``lower <= 0 <= upper`` (``lower`` defaults to ``-upper``).
    failures : int
        Size ``k`` of the failure sets, ``1 <= k <= n - 1``.

    Returns
    -------
    VelocityJump

    Raises
    ------
    ValueError
        If ``qdot`` lies outside the limits.

    Examples
    --------
    >>> J = [[1.0, 0.0, 2.0], [0.0, 1.0, 2.0]]
    >>> jump = velocity_jump(J, [0.0, 0.0, 0.5], 1.0)  # moving along (1, 1) with joint 3
    >>> jump.immediate_jump.round(6).tolist()
    [0.0, 0.0, 1.414214]
    >>> jump.minimum_jump.round(6).tolist()  # joints 1 and 2 take over
    [0.0, 0.0, 0.0]
    >>> velocity_jump(J, [0.0, 0.0, 0.5], 0.5).minimum_jump.round(6).tolist()[2]  # too slow
    0.707107
    """
    from scipy.optimize import lsq_linear

    J = check_jacobian(J, redundant=False, batched=False)
    m, n = J.shape
    lo, hi = check_velocity_limits(upper, lower, n)
    q = check_vector(qdot, n, "qdot")
    slack = TOL_VELOCITY_JUMP * np.maximum(np.maximum(hi, -lo), 1.0)
    outside = np.flatnonzero((q > hi + slack) | (q < lo - slack))
    if outside.size:
        j = int(outside[0])
        raise ValueError(f"qdot must lie within the velocity limits, got {q[j]} for joint "
                         f"{j + 1} (limits [{lo[j]}, {hi[j]}])")
    sets = failure_sets(n, check_failures(failures, n))
    x = J @ q
    immediate = np.empty(len(sets))
    minimum = np.empty(len(sets))
    replanned = np.zeros((len(sets), n))
    for s, S in enumerate(sets):
        immediate[s] = np.linalg.norm(J[:, S] @ q[S])
        keep = np.setdiff1d(np.arange(n), S)
        free = keep[hi[keep] > lo[keep]]  # a joint with lower = upper = 0 cannot move
        if free.size:
            res = lsq_linear(J[:, free], x, bounds=(lo[free], hi[free]), method="bvls",
                             tol=TOL_VELOCITY_JUMP)
            replanned[s, free] = np.clip(res.x, lo[free], hi[free])
        minimum[s] = np.linalg.norm(x - J @ replanned[s])
    for arr in (J, q, lo, hi, immediate, minimum, replanned):
        arr.setflags(write=False)
    return VelocityJump(jacobian=J, joint_velocity=q, lower=lo, upper=hi, failure_sets=sets,
                        immediate_jump=immediate, minimum_jump=minimum,
                        replanned_velocity=replanned)
