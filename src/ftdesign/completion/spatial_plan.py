"""Evaluate a spatial arm's trajectory (both bounds), and plan the one that maximizes the
lower bound over sampled self-motions (``docs/task.md``, "Spatial arms").

**Samples.** At the first waypoint, inverse kinematics from random seeds (a seeded
generator, uniform in A where A is finite) gives up to ``samples`` configurations inside A.
Each is continued to the next waypoint, waypoint after waypoint: a random move along the
null space of the task Jacobian (at most half the step bound, none for the first sample,
which so follows the least motion), then the step solve inside A and within the step bound
of where it came from (:func:`~ftdesign.completion.spatial.advance`). A sample that cannot
continue starts again, with a new random move, from a random lower-numbered sample (so the
samples of a run with N are the first N of any larger run: the planned optimum never
decreases with more samples). The samples of each waypoint so cover its self-motion
manifold near where the arm can come from.

**Plan.** Sample ``s`` of waypoint ``k`` earns ``tau_k sum_i w_i S_i(k, s)`` with the lower
bound's S (a verified recovery); edges join samples of consecutive waypoints whose every
joint steps within the bound (all pairs are tested), and dynamic programming finds the
path through the layers with the largest sum. Its trajectory is then evaluated again,
which gives both bounds and the recoveries. Everything is deterministic given the seed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..kinematics.chain import KinematicChain
from ..progress import no_progress
from ..tolerances import ATOL_COMPLETION_FK, ATOL_COMPLETION_STEP, RTOL_COMPLETION_TRACK
from .path import TaskPath
from .plan import _probability as probability_from
from .reach import reach_bound, upper_recoverable
from .result import TaskCompletion
from .spatial import (
    NOT_FOUND,
    TWO_PI,
    SpatialTracking,
    _pose_distance,
    _solve,
    _step_box,
    advance,
    kinematics,
    kinematics_backend,
    search_recoveries,
    targets_from_path,
    use_backend,
)

__all__ = ["DEFAULT_SPATIAL_SAMPLES", "check_spatial_arm", "check_spatial_tracking",
           "evaluate_spatial", "plan_spatial", "self_motion_samples",
           "spatial_task_completion"]

Progress = Callable[[int, int], None]

#: The null-space move of a continued sample is at most this fraction of the step bound.
JITTER = 0.5

#: Seeds tried per sample at the first waypoint.
SEEDS_PER_SAMPLE = 4

#: Newton iterations of a first-waypoint solve from a random seed.
SEED_ITERATIONS = 60

#: Rounds of replacing the samples that could not continue.
REFILL_ROUNDS = 2


def check_spatial_tracking(chain: KinematicChain, *, task: str, physical_limits: ArrayLike,
                           artificial_limits: ArrayLike, max_step: float | ArrayLike,
                           samples: int = 32, seed: int = 0) -> SpatialTracking:
    """Validate a spatial arm's motion bounds for task completion.

    Parameters
    ----------
    chain : KinematicChain
    task : {"position", "full"}
    physical_limits, artificial_limits : array_like, shape (n, 2)
        C and A (A inside C, checked by the arm's builder), radians or metres.
    max_step : float or array_like, shape (n,)
        Largest step between waypoints: one value for every joint (radians for revolute
        joints, metres for prismatic ones) or one per joint. A revolute bound of pi or more
        is no bound.
    samples : int
        Self-motion samples per waypoint of the plan, at least 1.
    seed : int

    Returns
    -------
    SpatialTracking

    Raises
    ------
    ValueError
        For another task, a step bound that is not positive, or samples below 1.
    """
    if task not in ("position", "full"):
        raise ValueError(f"spatial task completion tracks the position or the full pose, "
                         f"got task {task!r}")
    n = chain.n
    revolute = np.array([t == "revolute" for t in chain.joint_types])
    step = np.broadcast_to(np.asarray(max_step, dtype=float), (n,)).copy()
    if np.any(np.isnan(step)) or np.any(step <= 0):
        raise ValueError(f"max_step must be positive, got {step.tolist()}")
    step[revolute & (step >= np.pi)] = np.inf
    if int(samples) != samples or samples < 1:
        raise ValueError(f"samples must be an integer >= 1, got {samples!r}")
    C = np.asarray(physical_limits, dtype=float)
    A = np.asarray(artificial_limits, dtype=float)
    return SpatialTracking(chain, task == "full", revolute, C[:, 0].copy(), C[:, 1].copy(),
                           A[:, 0].copy(), A[:, 1].copy(), step, int(samples), int(seed))


def _held(track: SpatialTracking, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Joint values as the arm holds them before a failure: a revolute joint narrower than
    a turn in ``[lo, lo + 2 pi)``; others as given."""
    lo, hi = track.lower_pre, track.upper_pre
    limited = track.revolute & ((hi - lo) < TWO_PI)
    base = np.where(limited, lo, 0.0)
    shifted = base + np.mod(q - base + ATOL_COMPLETION_STEP, TWO_PI) - ATOL_COMPLETION_STEP
    inside = (q >= lo - ATOL_COMPLETION_STEP) & (q <= hi + ATOL_COMPLETION_STEP)
    return np.where(limited & ~inside, shifted, q)


def _pre_steps(track: SpatialTracking, d: NDArray[np.float64]) -> NDArray[np.float64]:
    """Absolute pre-failure steps of differences ``d`` (wrapped where A covers a turn)."""
    wrapped = track.wrapped(track.lower_pre, track.upper_pre)
    return np.abs(np.where(wrapped, (d + np.pi) % TWO_PI - np.pi, d))


def _check_trajectory(track: SpatialTracking, targets: NDArray[np.float64], q: ArrayLike,
                      scale: float) -> NDArray[np.float64]:
    q = np.asarray(q, dtype=float)
    K, n = targets.shape[0], track.n
    if q.shape != (K, n) or not np.all(np.isfinite(q)):
        raise ValueError(f"trajectory must hold one finite configuration of {n} joints per "
                         f"waypoint ({K}), got shape {q.shape}")
    q = _held(track, q)
    T = np.asarray(track.chain.forward_kinematics(q), dtype=float)
    err = _pose_distance(T, targets, track.full)
    tol = RTOL_COMPLETION_TRACK * scale
    if np.any(err > tol):
        k = int(np.argmax(err > tol))
        raise ValueError(f"trajectory row {k + 1} misses its waypoint by {err[k]:.3g} "
                         "(configurations are in radians and metres)")
    wrapped = track.wrapped(track.lower_pre, track.upper_pre)
    inside = wrapped | ((q >= track.lower_pre - ATOL_COMPLETION_STEP)
                        & (q <= track.upper_pre + ATOL_COMPLETION_STEP))
    if not inside.all():
        k, j = (int(v) for v in np.argwhere(~inside)[0])
        raise ValueError(f"trajectory row {k + 1} puts joint {j + 1} at {q[k, j]:.6g}, "
                         "outside its limits")
    if K > 1:
        d = _pre_steps(track, np.diff(q, axis=0))
        over = d > track.max_step + ATOL_COMPLETION_STEP
        if over.any():
            k, j = (int(v) for v in np.argwhere(over)[0])
            raise ValueError(f"trajectory steps joint {j + 1} by {d[k, j]:.4g} from row "
                             f"{k + 1} to {k + 2}, over the maximum step of "
                             f"{track.max_step[j]:.4g}")
    return q


def _continuous(track: SpatialTracking, q: NDArray[np.float64]) -> NDArray[np.float64]:
    if q.shape[0] < 2:
        return q.copy()
    wrapped = track.wrapped(track.lower_pre, track.upper_pre)
    d = np.diff(q, axis=0)
    d = (d + np.pi) % TWO_PI - np.pi
    unwrapped = np.vstack([q[:1], q[:1] + np.cumsum(d, axis=0)])
    return np.where(wrapped, unwrapped, q)  # other joints exactly as held


def evaluate_spatial(track: SpatialTracking, path: TaskPath, trajectory: ArrayLike,
                     weights: ArrayLike, *, backend: str = "auto",
                     progress: Progress = no_progress) -> TaskCompletion:
    """Both bounds of P(complete) of a given trajectory of a spatial arm.

    Parameters
    ----------
    track : SpatialTracking
    path : TaskPath
        Positions ``(K, 3)`` or poses ``(K, 6)`` (``x y z`` and a rotation vector).
    trajectory : array_like, shape (K, n)
        Radians / metres; it must reach its waypoints, stay inside A and step at most the
        bound.
    weights : array_like, shape (n,)
    backend : {"auto", "numba", "numpy"}
        Route of the chain's kinematics.
    progress : callable, optional

    Returns
    -------
    TaskCompletion
        ``probability`` is the lower bound (S_i(k) = 1 only for a recovery found and
        verified by forward kinematics); ``probability_upper`` the upper bound (S_i(k) = 0
        only where a later waypoint is proven out of the locked arm's reach);
        ``recoveries`` holds every recovery counted.
    """
    targets = targets_from_path(path.waypoints, full=track.full)
    bound = reach_bound(track.chain, track.lower, track.upper)
    scale = 1.0 + (bound.radius if np.isfinite(bound.radius) else 0.0)
    q = _check_trajectory(track, targets, trajectory, scale)
    K, n = q.shape
    w = np.asarray(weights, dtype=float)
    ii, kk = (a.reshape(-1) for a in np.meshgrid(np.arange(n), np.arange(K - 1),
                                                 indexing="ij"))
    status, first_failed, rec = search_recoveries(track, targets, q[kk], ii, kk, bound=bound,
                                                  backend=backend, progress=progress)
    bad, where = _reverified(track, targets, rec, kk, status == 0)
    status[bad], first_failed[bad] = NOT_FOUND, where[bad]
    S = np.ones((K, n), dtype=bool)
    first = np.full((K, n), -1, dtype=np.intp)
    why = np.zeros((K, n), dtype=np.int8)
    S[kk, ii] = status == 0
    first[kk, ii] = first_failed
    why[kk, ii] = status
    recoveries = {(int(i), int(k)): rec[b, k:].copy()
                  for b, (i, k) in enumerate(zip(ii, kk, strict=True)) if status[b] == 0}
    S_up, _ = upper_recoverable(track.chain, bound, targets, q)
    return TaskCompletion("evaluate", probability_from(S, path, w), _continuous(track, q), S,
                          first, why, w, path.segment_weights, _step_value(track),
                          probability_upper=probability_from(S_up, path, w),
                          recoverable_upper=S_up, recoveries=recoveries,
                          settings={"reach_radius": bound.radius
                                    if np.isfinite(bound.radius) else None})


def _reverified(track: SpatialTracking, targets: NDArray[np.float64],
                rec: NDArray[np.float64], k: NDArray[np.intp], found: NDArray[np.bool_]
                ) -> tuple[NDArray[np.bool_], NDArray[np.intp]]:
    """Check every found recovery once more with the chain's reference kinematics (the
    ``numpy`` route, e.g. pinocchio for a URDF, not the compiled kernels the search used):
    which fail, and at which waypoint."""
    bad = np.zeros(found.size, dtype=bool)
    where = np.full(found.size, -1, dtype=np.intp)
    items = np.flatnonzero(found)
    if items.size == 0:
        return bad, where
    K = targets.shape[0]
    b, j = np.nonzero(np.arange(K)[None, :] > k[items, None])
    if b.size == 0:
        return bad, where
    with use_backend("numpy"):
        T = np.asarray(track.chain.forward_kinematics(rec[items[b], j]), dtype=float)
    miss = _pose_distance(T, targets[j], track.full) > ATOL_COMPLETION_FK
    for bb, jj in zip(items[b[miss]], j[miss], strict=True):
        if not bad[bb]:
            bad[bb], where[bb] = True, jj
    return bad, where


def _step_value(track: SpatialTracking) -> float:
    """The step bound as one number for the record: its revolute value (pi when unbounded)."""
    rev = track.max_step[track.revolute]
    value = float(rev[0]) if rev.size else float(track.max_step[0])
    return value if np.isfinite(value) else float(np.pi)


def _uniform_in_limits(track: SpatialTracking, u: NDArray[np.float64]) -> NDArray[np.float64]:
    """Configurations from uniform numbers ``u (..., n)`` in [0, 1): uniform in A where it is
    finite, else in [-pi, pi) (revolute) or [-1, 1) metres (prismatic), clipped to A."""
    lo, hi = track.lower_pre, track.upper_pre
    finite = np.isfinite(lo) & np.isfinite(hi)
    span = np.where(track.revolute, np.pi, 1.0)
    inside = np.where(finite, lo, 0.0) + u * np.where(finite, hi - lo, 0.0)
    return np.where(finite, inside, np.clip((2.0 * u - 1.0) * span, lo, hi))


def _first_layer(track: SpatialTracking, target: NDArray[np.float64],
                 rngs: list[np.random.Generator]) -> tuple[NDArray[np.float64],
                                                             NDArray[np.bool_]]:
    """Each sample's configuration at the first waypoint: the first of its own
    ``SEEDS_PER_SAMPLE`` random seeds whose inverse kinematics converges inside A."""
    N, n = len(rngs), track.n
    u = np.stack([r.uniform(0.0, 1.0, (SEEDS_PER_SAMPLE, n)) for r in rngs])
    seeds = _uniform_in_limits(track, u).reshape(-1, n)
    wrapped = track.wrapped(track.lower_pre, track.upper_pre)
    lo = np.where(wrapped, -np.inf, track.lower_pre) + np.zeros_like(seeds)
    hi = np.where(wrapped, np.inf, track.upper_pre) + np.zeros_like(seeds)
    goal = np.broadcast_to(target, (seeds.shape[0], 4, 4))
    q, ok = _solve(track, seeds, lo, hi, goal, SEED_ITERATIONS)
    T = np.asarray(track.chain.forward_kinematics(q), dtype=float)
    ok &= _pose_distance(T, goal, track.full) <= ATOL_COMPLETION_FK
    q, ok = q.reshape(N, SEEDS_PER_SAMPLE, n), ok.reshape(N, SEEDS_PER_SAMPLE)
    pick = np.argmax(ok, axis=1)
    return q[np.arange(N), pick], ok.any(axis=1)


def _null_moves(track: SpatialTracking, q: NDArray[np.float64], xi: NDArray[np.float64],
                u: NDArray[np.float64]) -> NDArray[np.float64]:
    """Moves along the null space of the task Jacobian at ``q (B, n)``: the projection of
    ``xi (B, n)``, scaled so that its largest joint change is ``JITTER u`` times the step
    bound (``u (B,)`` in [0, 1])."""
    J, _ = kinematics(track.chain, q)
    J = J[:, track.rows, :]
    y = np.linalg.solve(J @ np.swapaxes(J, 1, 2) + 1e-12 * np.eye(J.shape[1]),
                        np.einsum("bmn,bn->bm", J, xi)[..., None])[..., 0]
    d = xi - np.einsum("bmn,bm->bn", J, y)
    bound = np.where(np.isfinite(track.max_step), track.max_step, np.pi)
    ratio = (np.abs(d) / bound).max(axis=1)
    return d * (JITTER * u / np.maximum(ratio, 1e-300))[:, None]


def self_motion_samples(track: SpatialTracking, targets: NDArray[np.float64], *,
                        extra: NDArray[np.float64] | None = None,
                        progress: Progress = no_progress
                        ) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.intp]]:
    """Samples of every waypoint's self-motion, continued waypoint after waypoint (see
    the module notes).

    Sample ``p`` draws from its own generator (seeded by ``(seed, p)``) and, when it cannot
    continue, starts again from a lower-numbered sample of the previous waypoint: the
    first ``N`` samples of a larger run are those of a run with ``N``, so the plan's
    optimum never decreases as samples are added.

    Parameters
    ----------
    track : SpatialTracking
    targets : ndarray, shape (K, 4, 4)
    extra : ndarray, shape (K, n), optional
        A trajectory added as one more sample per waypoint (a given trajectory, so that
        the plan is at least as good).
    progress : callable, optional

    Returns
    -------
    samples : ndarray, shape (K, S, n)
    valid : ndarray of bool, shape (K, S)
    parent : ndarray of intp, shape (K, S)
        The sample of the previous waypoint each was continued from (``-1`` on the first
        waypoint, for ``extra`` and for lost samples).

    Raises
    ------
    ValueError
        If no seed reaches the first waypoint inside A, or every sample is lost.
    """
    K, N, n = targets.shape[0], track.samples, track.n
    rngs = [np.random.default_rng([track.seed, p]) for p in range(N)]
    S = N + (extra is not None)
    samples = np.zeros((K, S, n))
    valid = np.zeros((K, S), dtype=bool)
    parent = np.full((K, S), -1, dtype=np.intp)
    samples[0, :N], valid[0, :N] = _first_layer(track, targets[0], rngs)
    if not valid[0].any():
        raise ValueError(f"no inverse kinematics from {SEEDS_PER_SAMPLE * N} seeds reaches "
                         "waypoint 1 inside the limits")
    none = np.full(N, -1, dtype=np.intp)
    for k in range(1, K):
        progress(k - 1, K - 1)
        src = np.where(valid[k - 1, :N], np.arange(N), -1)
        done = np.zeros(N, dtype=bool)
        for _ in range(REFILL_ROUNDS + 1):
            todo = np.flatnonzero(~done & (src >= 0))
            if todo.size == 0:
                break
            draws = [rngs[p] for p in todo]
            xi = np.stack([r.normal(size=n) for r in draws])
            u = np.array([r.uniform() for r in draws])
            u[todo == 0] = 0.0  # sample 0 follows the least motion
            q_from = samples[k - 1, src[todo]]
            lo, hi = _step_box(track, q_from, none[todo], track.lower_pre, track.upper_pre)
            start = np.clip(q_from + _null_moves(track, q_from, xi, u), lo, hi)
            new, ok = advance(track, q_from, none[todo], targets[k], track.lower_pre,
                              track.upper_pre, start=start)
            T = np.asarray(track.chain.forward_kinematics(new), dtype=float)
            ok &= _pose_distance(T, targets[k], track.full) <= ATOL_COMPLETION_FK
            samples[k, todo[ok]] = new[ok]
            parent[k, todo[ok]] = src[todo[ok]]
            done[todo[ok]] = True
            for p in todo[~ok]:  # take over a lower-numbered sample that continues
                lower = np.flatnonzero(valid[k - 1, :p])
                src[p] = rngs[p].choice(lower) if lower.size else -1
        valid[k, :N] = done
        if not done.any():
            raise ValueError(f"no self-motion sample of {N} continues to waypoint {k + 1} "
                             "inside the limits within the step bound")
    progress(K - 1, K - 1)
    if extra is not None:
        samples[:, N], valid[:, N] = extra, True
    return samples, valid, parent


def _best_path(track: SpatialTracking, samples: NDArray[np.float64],
               valid: NDArray[np.bool_], reward: NDArray[np.float64]
               ) -> tuple[NDArray[np.intp], float]:
    """The path through the layers with the largest reward sum (edges: every joint steps
    within the bound), as sample indices ``(K,)``, and that sum."""
    K, S, _ = samples.shape
    V = np.where(valid[0], reward[0], -np.inf)
    parent = np.full((K, S), -1, dtype=np.intp)
    for k in range(1, K):
        d = _pre_steps(track, samples[k][None, :, :] - samples[k - 1][:, None, :])
        edge = np.all(d <= track.max_step + ATOL_COMPLETION_STEP, axis=-1)
        cand = np.where(edge, V[:, None], -np.inf)
        parent[k] = np.argmax(cand, axis=0)
        best = cand[parent[k], np.arange(S)]
        V = np.where(valid[k], reward[k] + best, -np.inf)
    if not np.isfinite(V).any():
        raise ValueError("no trajectory through the self-motion samples reaches the last "
                         "waypoint within the step bound")
    node = int(np.argmax(V))
    value = float(V[node])
    chosen = np.empty(K, dtype=np.intp)
    for k in range(K - 1, -1, -1):
        chosen[k] = node
        node = int(parent[k, node])
    return chosen, value


def plan_spatial(track: SpatialTracking, path: TaskPath, weights: ArrayLike, *,
                 extra: ArrayLike | None = None, backend: str = "auto",
                 progress: Progress = no_progress) -> TaskCompletion:
    """The trajectory through the sampled self-motions that maximizes the lower bound.

    Parameters
    ----------
    track : SpatialTracking
    path : TaskPath
    weights : array_like, shape (n,)
    extra : array_like, shape (K, n), optional
        A trajectory added to the samples (checked as :func:`evaluate_spatial` does).
    backend : {"auto", "numba", "numpy"}
    progress : callable, optional

    Returns
    -------
    TaskCompletion
        ``mode="plan"``, both bounds and the recoveries of the planned trajectory;
        ``settings["plan_value"]`` is the optimum of the dynamic programme (the same
        lower bound, computed on the samples).
    """
    w = np.asarray(weights, dtype=float)
    targets = targets_from_path(path.waypoints, full=track.full)
    K = targets.shape[0]
    bound = reach_bound(track.chain, track.lower, track.upper)
    with use_backend(kinematics_backend(backend)):
        if extra is not None:
            scale = 1.0 + (bound.radius if np.isfinite(bound.radius) else 0.0)
            extra = _check_trajectory(track, targets, extra, scale)
        samples, valid, _ = self_motion_samples(track, targets, extra=extra)
    reward = np.zeros(valid.shape)
    kk, ss = np.nonzero(valid[:-1])
    todo = np.flatnonzero(w > 0)
    if kk.size and todo.size:
        locked = np.repeat(todo, kk.size)
        k_all = np.tile(kk, todo.size)
        s_all = np.tile(ss, todo.size)
        status, _, _ = search_recoveries(track, targets, samples[k_all, s_all], locked,
                                         k_all, keep=False, diagnose=False, bound=bound,
                                         backend=backend, progress=progress)
        np.add.at(reward, (k_all, s_all),
                  w[locked] * path.segment_weights[k_all] * (status == 0))
    chosen, value = _best_path(track, samples, valid, reward)
    q = samples[np.arange(K), chosen]
    res = evaluate_spatial(track, path, q, w, backend=backend)
    return TaskCompletion("plan", res.probability, res.trajectory, res.recoverable,
                          res.first_failed, res.reasons, res.weights, res.segment_weights,
                          res.max_step, samples=track.samples, locked_samples=None,
                          settings={**res.settings, "seed": track.seed,
                                    "plan_value": float(np.clip(value, 0.0, 1.0))
                                    if K > 1 else 1.0},
                          probability_upper=res.probability_upper,
                          recoverable_upper=res.recoverable_upper,
                          recoveries=res.recoveries)


#: Self-motion samples per waypoint of a spatial plan when none are given.
DEFAULT_SPATIAL_SAMPLES = 32


def check_spatial_arm(arm: Any) -> Any:
    """Refuse a spatial arm whose task is neither the position nor the full pose.

    Raises
    ------
    ValueError
        For another task (custom rows).
    """
    if tuple(arm.task.rows) not in ((0, 1, 2), (0, 1, 2, 3, 4, 5)):
        raise ValueError("task completion of a spatial arm tracks the position (--task "
                         "position) or the full pose (--task full), got the rows "
                         f"{', '.join(arm.task.row_names)}")
    return arm


def spatial_task_completion(arm: Any, path: TaskPath, *, trajectory: ArrayLike | None,
                            max_step: float | ArrayLike, samples: int | None = None,
                            seed: int = 0, plan_gain: bool = True, backend: str = "auto",
                            progress: Progress = no_progress) -> TaskCompletion:
    """The spatial route of :func:`~ftdesign.completion.task_completion`.

    Parameters
    ----------
    arm : Arm
        A spatial arm (position or full task).
    path : TaskPath
        Positions ``(K, 3)`` for the position task, ``x y z`` and a rotation vector
        ``(K, 6)`` for the full task, in the base frame.
    trajectory : array_like, shape (K, n), optional
        Evaluated when given (and, with ``plan_gain``, compared with the plan, which
        samples it too); else the command plans.
    max_step : float or array_like, shape (n,)
        Radians for revolute joints, metres for prismatic ones.
    samples : int, optional
        Self-motion samples per waypoint (default :data:`DEFAULT_SPATIAL_SAMPLES`).
    seed : int
    plan_gain : bool
        When evaluating, plan too and report ``plan_probability`` and ``plan_gain``.
    backend : {"auto", "numba", "numpy"}
    progress : callable, optional

    Returns
    -------
    TaskCompletion
        With both bounds (``probability`` is the lower one) and the recoveries.
    """
    check_spatial_arm(arm)
    full = len(arm.task.rows) == 6
    dim = 6 if full else 3
    if path.dim != dim:
        what = "x y z and a rotation vector (6 values)" if full else "positions (x y z)"
        raise ValueError(f"the {'full' if full else 'position'} task of a spatial arm tracks "
                         f"{what}, got {path.dim} coordinates")
    track = check_spatial_tracking(arm.chain, task="full" if full else "position",
                                   physical_limits=arm.physical_limits,
                                   artificial_limits=arm.limits_A, max_step=max_step,
                                   samples=DEFAULT_SPATIAL_SAMPLES if samples is None
                                   else samples, seed=seed)
    w = arm.weights
    if trajectory is None:
        return plan_spatial(track, path, w, backend=backend, progress=progress)
    result = evaluate_spatial(track, path, trajectory, w, backend=backend)
    if not plan_gain:
        return result
    plan = plan_spatial(track, path, w, extra=trajectory, backend=backend, progress=progress)
    settings = {**result.settings, "seed": seed, "plan_probability": plan.probability,
                "plan_gain": plan.probability - result.probability}
    return replace(result, samples=plan.samples, settings=settings)
