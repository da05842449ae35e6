"""The most fault-tolerant configuration at a given end-effector pose.

A redundant arm can hold one end-effector pose with a whole set of configurations, its
self-motion manifold (of dimension ``n - 6`` for a full pose, ``n - 3`` for a position).
:func:`optimize_at_pose` moves along it to maximize the fault tolerance ``F`` of eq. (3)
of the task Jacobian, within the joint limits:

1. inverse kinematics (damped least squares, clamped to the limits) from a start
   configuration and from seeded random ones, to land on the manifold;
2. from each landing point, sequential quadratic programming (``scipy.optimize`` SLSQP) of
   ``max F(q)`` subject to ``pose(q) = target`` and the joint limits, with a central
   finite-difference gradient of ``F`` evaluated as one batched stack;
3. a final projection back onto the pose.

``F`` is a weighted sum of smallest singular values, smooth wherever those are simple; the
result is a local optimum on the manifold, the best of all starts. The gain is reported
against the first landing point, the configuration closest to the given start.

With ``failures = k > 1`` the objective is the ``k``-failure ``F`` (weighted over the
``C(n, k)`` failure sets), maximized along the same path; its ``bound`` is NaN (see
:mod:`ftdesign.analysis.workspace`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import (
    check_count,
    check_failures,
    check_transform,
    check_vector,
    check_velocity_limits,
)
from ..exceptions import warn_not_converged
from ..kinematics.chain import KinematicChain, check_configurations
from ..kinematics.task import TaskSpace, task_jacobian, task_space
from ..limits import MAX_STARTS
from ..measures import FaultToleranceAnalysis, analyze_jacobian, fault_tolerance
from ..probabilities import probabilities_or_equal
from ..tolerances import ATOL_POSE

__all__ = [
    "PoseOptimization",
    "closest_configuration",
    "optimize_at_pose",
    "pose_target",
    "pose_error",
]

#: Joint step (rad or m) of the central differences of F.
STEP_GRADIENT = 1e-6

#: Damping of the damped least-squares inverse kinematics.
DAMPING_IK = 1e-3

#: Largest joint step (rad or m) of one inverse-kinematics iteration.
MAX_STEP_IK = 0.3

#: Inverse kinematics gives up after this many iterations without a 1 % improvement.
STALL_IK = 25

#: Configurations probed for directions the chain cannot move (dropped constraints).
PROBE_CONFIGURATIONS = 8

#: Range (m) of random starts around the start for a prismatic joint without limits.
SPAN_PRISMATIC = 1.0

#: Iterations of inverse kinematics and of SLSQP.
MAX_ITER_IK = 300
MAX_ITER_SLSQP = 200


@dataclass(frozen=True)
class PoseOptimization:
    """Result of :func:`optimize_at_pose`.

    Attributes
    ----------
    target : ndarray, shape (4, 4)
        Target pose (only its position counts when ``constraint == "position"``).
    constraint : str
        ``"position"`` or ``"pose"``.
    configuration : ndarray, shape (n,)
        Optimized configuration.
    start : ndarray, shape (n,)
        First configuration found at the target, closest to the given start.
    fault_tolerance, start_fault_tolerance : float
        ``F`` at ``configuration`` and at ``start``.
    worst_case, worst_case_possible : float
        At ``configuration``: the minimum post-failure ``sigma_min`` over all failure sets,
        and over the sets that can occur (weight > 0; NaN when not computed).
    post_failure_sigma_min : ndarray, shape (s,)
        At ``configuration``, one value per failure set (``s = n`` for ``k = 1``).
    bound : float
        ``sigma_1 F*(w, r)`` at ``configuration`` (see :mod:`ftdesign.analysis.workspace`);
        NaN for ``k > 1``.
    position_error, orientation_error : float
        Residual distance (m) and rotation angle (rad) from the target.
    starts_at_target : int
        How many starts reached the target and were optimized.
    failures : int
        Number ``k`` of simultaneous failures.
    fault_tolerance_velocity, start_fault_tolerance_velocity : float or None
        With ``velocity_limits``: the velocity-limited ``F_v`` (:mod:`ftdesign.velocity`)
        that was maximized, at ``configuration`` and at ``start``; None otherwise.
    """

    target: NDArray[np.float64]
    constraint: str
    configuration: NDArray[np.float64]
    start: NDArray[np.float64]
    fault_tolerance: float
    start_fault_tolerance: float
    worst_case: float
    post_failure_sigma_min: NDArray[np.float64]
    bound: float
    position_error: float
    orientation_error: float
    starts_at_target: int
    failures: int = 1
    worst_case_possible: float = float("nan")
    fault_tolerance_velocity: float | None = None
    start_fault_tolerance_velocity: float | None = None

    @property
    def gain(self) -> float:
        """``F(configuration) - F(start)``, >= 0."""
        return self.fault_tolerance - self.start_fault_tolerance

    @property
    def efficiency(self) -> float | None:
        """``F / bound`` at ``configuration``; None without a positive bound (``k > 1``)."""
        return self.fault_tolerance / self.bound if self.bound > 0 else None

    def to_dict(self) -> dict:
        """JSON-ready dictionary: ``target`` (the 4 x 4 pose), ``constraint``, ``failures``,
        ``configuration``, ``fault_tolerance``, ``start_configuration``,
        ``start_fault_tolerance``, ``gain``, ``worst_case``, ``worst_case_possible``,
        ``post_failure_sigma_min``, ``bound``, ``efficiency``, ``position_error``,
        ``orientation_error`` and ``starts_at_target``; when ``F_v`` was maximized also
        ``objective`` (``"fault_tolerance_velocity"``), ``fault_tolerance_velocity`` and
        ``start_fault_tolerance_velocity``."""
        velocity = {} if self.fault_tolerance_velocity is None else {
            "objective": "fault_tolerance_velocity",
            "fault_tolerance_velocity": self.fault_tolerance_velocity,
            "start_fault_tolerance_velocity": self.start_fault_tolerance_velocity}
        return {
            "target": np.asarray(self.target, dtype=float).tolist(),
            "constraint": self.constraint,
            "failures": self.failures,
            "configuration": np.asarray(self.configuration, dtype=float).tolist(),
            "fault_tolerance": self.fault_tolerance,
            "start_configuration": np.asarray(self.start, dtype=float).tolist(),
            "start_fault_tolerance": self.start_fault_tolerance,
            "gain": self.gain,
            "worst_case": self.worst_case,
            "worst_case_possible": self.worst_case_possible,
            "post_failure_sigma_min": np.asarray(self.post_failure_sigma_min).tolist(),
            "bound": self.bound,
            "efficiency": self.efficiency,
            "position_error": self.position_error,
            "orientation_error": self.orientation_error,
            "starts_at_target": self.starts_at_target,
            **velocity,
        }


def closest_configuration(
    configurations: ArrayLike, positions: ArrayLike, target: ArrayLike
) -> NDArray[np.float64] | None:
    """The configuration whose end effector is closest to the target position.

    A good start for :func:`optimize_at_pose` when configurations were already evaluated
    (for example the samples of a :class:`~ftdesign.analysis.WorkspaceAnalysis`): it is
    usually near the target's self-motion manifold. Orientation is not compared.

    Parameters
    ----------
    configurations : array_like, shape (N, n)
    positions : array_like, shape (N, 3)
        End-effector position of each configuration.
    target : array_like
        Anything :func:`pose_target` reads; only its position counts.

    Returns
    -------
    ndarray, shape (n,), or None
        The first of the closest configurations; None when ``N = 0``.

    Examples
    --------
    >>> closest_configuration([[0.0, 0.0], [1.0, 2.0]], [[1, 0, 0], [0, 1, 0]], [0, 0.9, 0])
    array([1., 2.])
    """
    q = np.asarray(configurations, dtype=float)
    P = np.asarray(positions, dtype=float)
    if len(q) == 0:
        return None
    if P.shape != (len(q), 3):
        raise ValueError(f"positions must have shape ({len(q)}, 3), got {P.shape}")
    goal = pose_target(target)[0][:3, 3]
    return q[int(np.argmin(np.linalg.norm(P - goal, axis=1)))]


def pose_target(target: ArrayLike) -> tuple[NDArray[np.float64], str]:
    """Read a target: ``(x, y, z)``, ``(x, y, z, roll, pitch, yaw)`` or a 4x4 pose.

    Roll, pitch and yaw are in radians with the URDF convention
    ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Returns
    -------
    pose : ndarray, shape (4, 4)
    constraint : str
        ``"position"`` for three values, ``"pose"`` otherwise.

    Examples
    --------
    >>> T, kind = pose_target([0.5, 0.0, 0.3])
    >>> kind, T[:3, 3].tolist()
    ('position', [0.5, 0.0, 0.3])
    """
    arr = np.asarray(target, dtype=float)
    if arr.shape == (4, 4):
        return check_transform(arr, "target pose"), "pose"
    v = check_vector(arr.ravel(), None, "target pose")
    T = np.eye(4)
    if v.size == 3:
        T[:3, 3] = v
        return T, "position"
    if v.size == 6:
        from scipy.spatial.transform import Rotation  # scipy: not at import (CLI start-up)

        T[:3, 3] = v[:3]
        T[:3, :3] = Rotation.from_euler("xyz", v[3:]).as_matrix()
        return T, "pose"
    raise ValueError(f"target pose must be X Y Z or X Y Z ROLL PITCH YAW (3 or 6 values), "
                     f"got {v.size}")


def _target_text(T: NDArray[np.float64], constraint: str) -> str:
    """The target as the user gave it: X Y Z, and roll, pitch, yaw when the pose is held."""
    text = str(np.round(T[:3, 3], 6).tolist())
    if constraint != "pose":
        return text
    from scipy.spatial.transform import Rotation  # scipy: not at import (CLI start-up)

    rpy = Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
    return f"{text} with roll, pitch, yaw {np.round(rpy, 6).tolist()} rad"


def pose_error(T: ArrayLike, target: ArrayLike, constraint: str = "pose") -> NDArray[np.float64]:
    """Residual of poses ``T`` from ``target``: position difference, then rotation vector.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
    target : array_like, shape (4, 4)
    constraint : str
        ``"position"`` (3 values) or ``"pose"`` (6 values: the rotation vector of
        ``R R_target^T``, in world axes, follows).

    Returns
    -------
    ndarray, shape (..., 3) or (..., 6)
    """
    T = np.asarray(T, dtype=float)
    e = T[..., :3, 3] - np.asarray(target)[:3, 3]
    if constraint == "position":
        return e
    from scipy.spatial.transform import Rotation  # scipy: not at import (CLI start-up)

    R = T[..., :3, :3] @ np.asarray(target)[:3, :3].T
    rv = Rotation.from_matrix(R.reshape(-1, 3, 3)).as_rotvec().reshape(*R.shape[:-2], 3)
    return np.concatenate([e, rv], axis=-1)


class _Problem:
    """F, its gradient and the pose constraint of one chain, task and target."""

    def __init__(self, chain: KinematicChain, task: TaskSpace, p: NDArray[np.float64],
                 target: NDArray[np.float64], constraint: str,
                 lo: NDArray[np.float64], hi: NDArray[np.float64],
                 probe: NDArray[np.float64], failures: int = 1,
                 velocity_limits: NDArray[np.float64] | None = None):
        self.chain, self.task, self.p, self.k = chain, task, p, failures
        self.velocity_limits = velocity_limits
        self.target, self.constraint = target, constraint
        self.lo, self.hi = lo, hi
        rows = 3 if constraint == "position" else 6
        # Directions the chain can never move (z of a planar arm) would make the equality
        # constraints rank deficient: keep only rows that vary at some probe configuration.
        moving = np.max(np.abs(chain.jacobian(probe)[:, :rows]), axis=(0, 2)) > ATOL_POSE
        self.active = np.flatnonzero(moving)
        self.rows = len(self.active)

    def task_jacobians(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return task_jacobian(self.chain.jacobian(q), self.task)

    def measures(self, q: NDArray[np.float64]) -> FaultToleranceAnalysis:
        return analyze_jacobian(self.task_jacobians(q), self.p, self.k)

    def fault_tolerance(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return fault_tolerance(self.task_jacobians(q), self.p, self.k)

    def velocity_fault_tolerance(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        from ..velocity import analyze_velocity

        return analyze_velocity(self.task_jacobians(q), self.velocity_limits,
                                probabilities=self.p, failures=self.k).fault_tolerance_velocity

    def goal(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """What is maximized: ``F``, or ``F_v`` with velocity limits."""
        if self.velocity_limits is None:
            return self.fault_tolerance(q)
        return self.velocity_fault_tolerance(q)

    def objective(self, q: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        n = len(q)
        h = STEP_GRADIENT
        stack = np.concatenate([q[None], q + h * np.eye(n), q - h * np.eye(n)])
        F = self.goal(stack)
        return -float(F[0]), -(F[1 : n + 1] - F[n + 1 :]) / (2 * h)

    def full_residual(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return pose_error(self.chain.forward_kinematics(q), self.target, self.constraint)

    def residual(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.full_residual(q)[self.active]

    def residual_jacobian(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.chain.jacobian(q)[self.active]

    def project(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Damped least-squares inverse kinematics from ``q``, clamped to the limits."""
        q = np.clip(q, self.lo, self.hi)
        eye = np.eye(self.rows)
        best, since = np.inf, 0
        for _ in range(MAX_ITER_IK):
            e = self.residual(q)
            err = float(np.max(np.abs(e)))
            if err < ATOL_POSE:
                break
            best, since = (err, 0) if err < 0.99 * best else (best, since + 1)
            if since > STALL_IK:  # stuck at a joint limit or a local minimum
                break
            A = self.residual_jacobian(q)
            lam = DAMPING_IK * min(1.0, float(np.linalg.norm(e)))
            dq = A.T @ np.linalg.solve(A @ A.T + lam**2 * eye, -e)
            big = float(np.max(np.abs(dq)))
            if big > MAX_STEP_IK:
                dq *= MAX_STEP_IK / big
            q = np.clip(q + dq, self.lo, self.hi)
        return q

    def at_target(self, q: NDArray[np.float64], factor: float = 1.0) -> bool:
        return bool(np.max(np.abs(self.full_residual(q))) < factor * ATOL_POSE)

    def optimize(self, q0: NDArray[np.float64]) -> tuple[NDArray[np.float64], bool]:
        """The optimized configuration from the landed start ``q0`` (``q0`` itself when the
        optimum found is worse or off the target), and whether SLSQP converged."""
        from scipy.optimize import minimize  # scipy: not at import (CLI start-up)

        bounds = [(None if not np.isfinite(a) else a, None if not np.isfinite(b) else b)
                  for a, b in zip(self.lo, self.hi, strict=True)]
        res = minimize(
            self.objective, q0, jac=True, method="SLSQP", bounds=bounds,
            constraints=[{"type": "eq", "fun": self.residual, "jac": self.residual_jacobian}],
            options={"maxiter": MAX_ITER_SLSQP, "ftol": 1e-12},
        )
        q = self.project(np.asarray(res.x, dtype=float))
        if not self.at_target(q, 10.0):
            return q0, bool(res.success)
        F = self.goal(np.array([q, q0]))
        return (q if F[0] >= F[1] else q0), bool(res.success)


def optimize_at_pose(
    chain: KinematicChain,
    target: ArrayLike,
    *,
    task: TaskSpace | str = "full",
    probabilities: ArrayLike | None = None,
    q0: ArrayLike | None = None,
    starts: int = 16,
    seed: int | np.random.Generator | None = 0,
    failures: int = 1,
    velocity_limits: ArrayLike | None = None,
) -> PoseOptimization:
    """Maximize the fault tolerance along the self-motion manifold at a pose.

    Parameters
    ----------
    chain : KinematicChain
    target : array_like
        ``(x, y, z)`` (position held, orientation free), ``(x, y, z, roll, pitch, yaw)`` or
        a 4x4 pose (full pose held); see :func:`pose_target`.
    task : TaskSpace or str
        Task rows whose fault tolerance is maximized (independent of what is held).
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities (default all equal).
    q0 : array_like, shape (n,), optional
        Start configuration; default the middle of the joint ranges.
    starts : int
        Additional seeded random starts within the joint limits.
    seed : int or numpy.random.Generator
    failures : int
        Number ``k`` of simultaneous failures whose ``F`` is maximized, ``1 <= k <= n - m``.
    velocity_limits : float or array_like, shape (n,), optional
        Joint velocity limits ``+-V_j`` (rad/s, m/s): maximize the velocity-limited
        ``F_v`` of :func:`ftdesign.velocity.analyze_velocity` instead of ``F``.

    Returns
    -------
    PoseOptimization

    Raises
    ------
    ValueError
        If no start reaches the target within the joint limits (unreachable pose), or the
        task is not redundant.

    Warns
    -----
    ConvergenceWarning
        If SLSQP converged from none of the starts that reached the target; the best
        configuration found is returned.
    """
    task = task_space(task) if not isinstance(task, TaskSpace) else task
    if task.m >= chain.n:
        raise ValueError(f"task {task.name!r} has {task.m} rows but the chain has {chain.n} "
                         f"joints; fault tolerance needs fewer task rows than joints")
    p = probabilities_or_equal(probabilities, chain.n)
    k = check_failures(failures, chain.n, task.m)
    v = None if velocity_limits is None else check_velocity_limits(
        velocity_limits, None, chain.n, name="velocity_limits")[1]
    T, constraint = pose_target(target)
    rng = np.random.default_rng(seed)
    lo = np.asarray(chain.lower, dtype=float)
    hi = np.asarray(chain.upper, dtype=float)
    finite = np.isfinite(lo) & np.isfinite(hi)
    mid = np.where(finite, 0.5 * (np.where(finite, lo, 0.0) + np.where(finite, hi, 0.0)), 0.0)
    first = mid if q0 is None else check_configurations(q0, chain, "q0")
    if first.ndim != 1:
        raise ValueError(f"q0 must have shape ({chain.n},), got {first.shape}")
    starts = check_count(starts, "starts", minimum=0, maximum=MAX_STARTS)
    # Random starts and probes within the limits; an unlimited revolute joint spans
    # [-pi, pi], an unlimited prismatic joint SPAN_PRISMATIC around the start.
    s_lo, s_hi = lo.copy(), hi.copy()
    for i, kind in enumerate(chain.joint_types):
        if not (np.isfinite(lo[i]) and np.isfinite(hi[i])):
            half = np.pi if kind == "revolute" else SPAN_PRISMATIC
            s_lo[i], s_hi[i] = first[i] - half, first[i] + half
    draws = s_lo + (s_hi - s_lo) * rng.random((starts + PROBE_CONFIGURATIONS, chain.n))
    candidates = [first, *draws[: starts]]
    prob = _Problem(chain, task, p, T, constraint, lo, hi, draws[starts:], k, v)
    landed = [q for q in (prob.project(c) for c in candidates) if prob.at_target(q)]
    if not landed:
        best_err = min(float(np.linalg.norm(prob.full_residual(prob.project(c))[:3]))
                       for c in candidates[:3])
        raise ValueError(
            f"target pose {_target_text(T, constraint)} ({constraint}) is not reachable "
            f"within the joint limits from {len(candidates)} starts (smallest position "
            f"error {best_err:.3g} m)"
        )
    runs = [prob.optimize(q) for q in landed]
    optimized = [q for q, _ in runs]
    if not any(ok for _, ok in runs):
        warn_not_converged("optimize_at_pose", f"SLSQP converged from none of the "
                           f"{len(landed)} starts at the target (at most {MAX_ITER_SLSQP} "
                           f"iterations each); the best configuration found is returned")
    F_all = prob.goal(np.array(optimized))
    q_best = optimized[int(np.argmax(F_all))]
    start = landed[0]
    out = prob.measures(np.array([q_best, start]))
    e = prob.full_residual(q_best)
    return PoseOptimization(
        target=T, constraint=constraint, configuration=q_best, start=start,
        fault_tolerance=float(out.fault_tolerance[0]),
        start_fault_tolerance=float(out.fault_tolerance[1]),
        worst_case=float(out.worst_case[0]),
        post_failure_sigma_min=out.post_failure_sigma_min[0],
        bound=float(out.bound[0]),
        position_error=float(np.linalg.norm(e[:3])),
        orientation_error=float(np.linalg.norm(e[3:])) if constraint == "pose" else 0.0,
        starts_at_target=len(landed), failures=k,
        worst_case_possible=float(out.worst_case_possible[0]),
        **({} if v is None else dict(zip(
            ("fault_tolerance_velocity", "start_fault_tolerance_velocity"),
            prob.velocity_fault_tolerance(np.array([q_best, start])).tolist(), strict=True))),
    )
