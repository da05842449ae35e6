"""Spatial arms tracking a path after a joint locks: a verified lower bound of S_i(k) and a
proven upper bound (``docs/task.md``, "Spatial arms").

A spatial arm is a :class:`~ftdesign.kinematics.chain.KinematicChain`; its task is the
end-effector position (``x y z``) or pose (``x y z`` and a rotation vector, radians).

**Lower bound.** With joint ``i`` frozen at ``q_i(k)``, the other joints are moved from
``q_k`` through waypoints ``k + 1 ... K - 1`` by damped least squares on the reduced
Jacobian (the free joints' columns, the task rows), each Newton step projected onto the
box of the step bound around the previous waypoint's configuration and the physical
limits C (a joint that the step would push out of the box is clamped there and its column
dropped for the rest of that step). Each step starts from a move along the null space
toward the middle of C (:func:`centring_moves`: only joints near a limit pull), so the
greedy search keeps room for the waypoints after. Where the direct solve fails, the same
box is kept and the target is approached in substeps. Every configuration of a recovery
is then checked again by the chain's own forward kinematics (to
:data:`ATOL_COMPLETION_FK`), the step bound and C; ``S_i(k) = 1`` only for a recovery
that passes. A miss of the search proves nothing, so P from these S is a lower bound.

**Upper bound.** :mod:`ftdesign.completion.reach`: a later waypoint outside the locked
arm's reach shell is proven lost.

**Steps.** A revolute joint whose range C covers a whole turn steps by the wrapped
difference; limited and prismatic joints by the plain difference. A revolute step bound
of pi or more is no bound.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import numba_available, resolve_backend, use_backend
from ..kinematics.chain import KinematicChain
from ..progress import no_progress
from ..tolerances import ATOL_COMPLETION_FK, ATOL_COMPLETION_IK, ATOL_COMPLETION_STEP
from .reach import ReachBound, locked_reach, outside_shell

__all__ = [
    "NOT_FOUND",
    "SpatialTracking",
    "search_recoveries",
    "targets_from_path",
    "verify_recovery",
]

TWO_PI = 2.0 * np.pi

Progress = Callable[[int, int], None]

#: Status code of a lock whose recovery the search did not find (nothing is proven).
NOT_FOUND = 4

#: Largest change of any joint in one Newton step (radians or metres): a trust region.
_MAX_NEWTON_STEP = 0.5

#: Damping of the least-squares steps (squared, in the units of ``J J^T``).
_DAMPING = 1e-8

#: The centring move of a post-lock step is at most this fraction of the step bound.
CENTRING = 0.5

#: A solve counts as converged below this task error; the verification is looser.
_ACCEPT = 1e-8


@dataclass(frozen=True, eq=False)
class SpatialTracking:
    """A spatial arm and how it may move along a path (checked by the caller).

    Attributes
    ----------
    chain : KinematicChain
    full : bool
        Whether the task is the pose (6 rows) rather than the position (3 rows).
    revolute : ndarray of bool, shape (n,)
    lower, upper : ndarray, shape (n,)
        Physical limits C (``-inf``/``inf`` where unlimited), radians or metres.
    lower_pre, upper_pre : ndarray, shape (n,)
        The limits before a failure: A where given, else C.
    max_step : ndarray, shape (n,)
        Largest step of each joint between consecutive waypoints (``inf``: no bound).
    samples : int
        Self-motion samples per waypoint of the plan.
    seed : int
        Seed of the plan's random choices.
    iterations : int
        Newton iterations of one solve.
    substeps : int
        Substeps of a waypoint the direct solve missed.
    retries : int
        Further passes of the post-lock search over the locks still lost (and not proven
        lost), each with null-space moves of its own.
    """

    chain: KinematicChain
    full: bool
    revolute: NDArray[np.bool_]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    lower_pre: NDArray[np.float64]
    upper_pre: NDArray[np.float64]
    max_step: NDArray[np.float64]
    samples: int = 32
    seed: int = 0
    iterations: int = 10
    substeps: int = 4
    retries: int = 1

    @property
    def n(self) -> int:
        return int(self.revolute.size)

    @property
    def rows(self) -> NDArray[np.intp]:
        """The task rows of ``[v; omega]``."""
        return np.arange(6 if self.full else 3)

    def wrapped(self, lower: NDArray[np.float64], upper: NDArray[np.float64]
                ) -> NDArray[np.bool_]:
        """Joints whose steps are wrapped: revolute ones whose range covers a turn."""
        return self.revolute & ((upper - lower) >= TWO_PI)


# --- kinematics ------------------------------------------------------------------------------

def kinematics(chain: KinematicChain, q: NDArray[np.float64]
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Jacobians ``(B, 6, n)`` and end-effector poses ``(B, 4, 4)`` of ``q (B, n)``."""
    both = getattr(chain, "jacobians_and_poses", None)
    if both is not None:
        J, T = both(q)
    else:
        J, T = chain.jacobian(q), chain.forward_kinematics(q)
    return np.asarray(J, dtype=float), np.asarray(T, dtype=float)


def _rotvec_matrices(r: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation matrices ``(B, 3, 3)`` of rotation vectors ``(B, 3)`` (Rodrigues)."""
    theta = np.linalg.norm(r, axis=-1)
    safe = np.where(theta > 0, theta, 1.0)
    k = r / safe[:, None]
    K = np.zeros(r.shape[:-1] + (3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    K = K - np.swapaxes(K, -1, -2)
    s, c = np.sin(theta)[:, None, None], np.cos(theta)[:, None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def targets_from_path(waypoints: ArrayLike, *, full: bool) -> NDArray[np.float64]:
    """Target poses ``(K, 4, 4)`` of waypoints ``(K, 3)`` (positions; the rotation is unused)
    or ``(K, 6)`` (``x y z`` and a rotation vector, radians)."""
    X = np.asarray(waypoints, dtype=float)
    T = np.tile(np.eye(4), (X.shape[0], 1, 1))
    T[:, :3, 3] = X[:, :3]
    if full:
        T[:, :3, :3] = _rotvec_matrices(X[:, 3:6])
    return T


def _task_error(T: NDArray[np.float64], target: NDArray[np.float64], full: bool
                ) -> NDArray[np.float64]:
    """Error rows ``(B, m)``: target minus reached position, and for poses the world-frame
    rotation ``1/2 sum_c r_c x t_c`` that takes the reached frame toward the target."""
    e = target[..., :3, 3] - T[..., :3, 3]
    if not full:
        return e
    w = 0.5 * np.cross(T[..., :3, :3], target[..., :3, :3], axis=-2).sum(axis=-1)
    return np.concatenate([e, w], axis=-1)


def _pose_distance(T: NDArray[np.float64], target: NDArray[np.float64], full: bool
                   ) -> NDArray[np.float64]:
    """Position error (metres), and for poses the larger of it and the rotation angle."""
    d = np.linalg.norm(T[..., :3, 3] - target[..., :3, 3], axis=-1)
    if not full:
        return d
    f = np.linalg.norm(T[..., :3, :3] - target[..., :3, :3], axis=(-2, -1))
    angle = 2.0 * np.arcsin(np.clip(f / (2.0 * np.sqrt(2.0)), 0.0, 1.0))
    return np.maximum(d, angle)


def _solve(track: SpatialTracking, q0: NDArray[np.float64], lo: NDArray[np.float64],
           hi: NDArray[np.float64], target: NDArray[np.float64], iterations: int
           ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Projected damped least squares from ``q0 (B, n)`` toward ``target (B, 4, 4)``
    inside the boxes ``[lo, hi] (B, n)`` (a frozen joint has ``lo = hi``).

    Returns the configurations and whether each converged (task error below
    ``_ACCEPT``)."""
    q = np.clip(q0, lo, hi)
    B, n = q.shape
    done = np.zeros(B, dtype=bool)
    rows = track.rows
    eye = np.eye(rows.size)
    compiled = resolve_backend("auto", batch=B) == "numba"
    if compiled:
        from .._compiled.completion_spatial import dls_steps
    for it in range(iterations + 1):
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        J, T = kinematics(track.chain, q[act])
        if compiled:
            stepped, err = dls_steps(J, T, target[act], q[act], lo[act], hi[act], track.full,
                                     _DAMPING, _MAX_NEWTON_STEP)
        else:
            e = _task_error(T, target[act], track.full)
            err = np.abs(e).max(axis=1)
        conv = err <= ATOL_COMPLETION_IK
        done[act[conv]] = True
        keep = ~conv
        if it == iterations or not keep.any():
            done[act[keep & (err <= _ACCEPT)]] = True
            break
        if compiled:
            q[act[keep]] = stepped[keep]
            continue
        act, J, e = act[keep], J[keep][:, rows, :], e[keep]
        qa, la, ha = q[act], lo[act], hi[act]
        free = ha > la
        dq = np.zeros_like(qa)
        for _pass in range(3):  # clamp joints the step pushes out of the box, re-solve
            Jf = J * free[:, None, :]
            resid = e - np.einsum("bmn,bn->bm", J, np.where(free, 0.0, dq))
            A = Jf @ np.swapaxes(Jf, 1, 2) + _DAMPING * eye
            y = np.linalg.solve(A, resid[..., None])[..., 0]
            step = np.einsum("bmn,bm->bn", Jf, y)
            dq = np.where(free, step, dq)
            new = qa + dq
            out = free & ((new < la) | (new > ha))
            if not out.any():
                break
            dq = np.where(out, np.clip(new, la, ha) - qa, dq)
            free = free & ~out
        big = np.abs(dq).max(axis=1, keepdims=True)
        dq = dq * np.minimum(1.0, _MAX_NEWTON_STEP / np.maximum(big, 1e-300))
        q[act] = np.clip(qa + dq, la, ha)
    return q, done


def _step_box(track: SpatialTracking, q: NDArray[np.float64], locked: NDArray[np.intp],
              lower: NDArray[np.float64], upper: NDArray[np.float64]
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The box a step from ``q (B, n)`` may reach: the step bound around ``q``, inside the
    limits (wrapped joints are not held by them); joint ``locked[b]`` frozen (``-1``:
    none)."""
    wrapped = track.wrapped(lower, upper)
    lo = np.where(wrapped, q - track.max_step, np.maximum(lower, q - track.max_step))
    hi = np.where(wrapped, q + track.max_step, np.minimum(upper, q + track.max_step))
    b = np.flatnonzero(locked >= 0)
    lo[b, locked[b]] = q[b, locked[b]]
    hi[b, locked[b]] = q[b, locked[b]]
    return lo, hi


def _interpolated(start: NDArray[np.float64], end: NDArray[np.float64], s: float,
                  full: bool) -> NDArray[np.float64]:
    """Poses a fraction ``s`` of the way from ``start (B, 4, 4)`` to ``end (B, 4, 4)``."""
    out = end.copy()
    out[:, :3, 3] = (1.0 - s) * start[:, :3, 3] + s * end[:, :3, 3]
    if full:
        rel = np.swapaxes(start[:, :3, :3], 1, 2) @ end[:, :3, :3]
        out[:, :3, :3] = start[:, :3, :3] @ _rotvec_matrices(s * _log_rotations(rel))
    return out


def _log_rotations(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation vectors ``(B, 3)`` of rotations ``(B, 3, 3)`` (angles below pi)."""
    c = np.clip((np.trace(R, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    theta = np.arccos(c)
    axis = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0],
                     R[:, 1, 0] - R[:, 0, 1]], axis=-1)
    s = np.sin(theta)
    scale = np.where(s > 1e-12, theta / (2.0 * np.where(s > 1e-12, s, 1.0)), 0.5)
    return axis * scale[:, None]


def centring_moves(track: SpatialTracking, q: NDArray[np.float64],
                   locked: NDArray[np.intp], *, attempt: int = 0,
                   keys: tuple[NDArray[np.intp], int] | None = None) -> NDArray[np.float64]:
    """Moves of ``q (B, n)`` along the null space of the reduced task Jacobian (joint
    ``locked[b]`` frozen) toward the middle of C: each free joint with a finite range is
    pulled by ``(mid - q) s^2``, ``s`` its distance from the middle as a fraction of the
    half range, so only joints near a limit pull; the move is at most ``CENTRING`` times
    the step bound. The task point stays put to first order.

    ``attempt > 0`` adds a pseudo-random direction of its own, a fixed function of the
    attempt, the lock (``keys``: its waypoints ``k (B,)`` and the waypoint sought) and the
    joint, so that a lock's search never depends on which other locks share its batch."""
    lo, hi = track.lower, track.upper
    finite = np.isfinite(lo) & np.isfinite(hi) & ((hi - lo) < TWO_PI)
    lo_f, hi_f = np.where(finite, lo, -1.0), np.where(finite, hi, 1.0)
    mid, half = 0.5 * (lo_f + hi_f), 0.5 * (hi_f - lo_f)
    mid, half = np.where(finite, mid, 0.0), np.where(finite & (half > 0), half, 1.0)
    frac = (q - mid) / half
    z = np.where(finite, -(q - mid) * frac * frac, 0.0)
    B = q.shape[0]
    if attempt > 0:
        kk, j = keys if keys is not None else (np.zeros(B, dtype=np.intp), 0)
        z = z + _hash_noise(attempt, locked, kk, j, track.n) * np.where(
            np.isfinite(track.max_step), track.max_step, np.pi)
    free = np.ones_like(q, dtype=bool)
    has = locked >= 0
    free[np.flatnonzero(has), locked[has]] = False
    z = np.where(free, z, 0.0)
    if not np.any(z):
        return np.zeros_like(q)
    J, _ = kinematics(track.chain, q)
    J = J[:, track.rows, :] * free[:, None, :]
    y = np.linalg.solve(J @ np.swapaxes(J, 1, 2) + _DAMPING * np.eye(track.rows.size),
                        np.einsum("bmn,bn->bm", J, z)[..., None])[..., 0]
    d = (z - np.einsum("bmn,bm->bn", J, y)) * free
    bound = np.where(np.isfinite(track.max_step), track.max_step, np.pi)
    ratio = (np.abs(d) / (CENTRING * bound)).max(axis=1, initial=0.0)
    scale = np.minimum(1.0, 1.0 / np.maximum(ratio, 1e-300))
    return d * scale[:B, None]


def _hash_noise(attempt: int, locked: NDArray[np.intp], k: NDArray[np.intp], j: int,
                n: int) -> NDArray[np.float64]:
    """Deterministic numbers in [-1, 1), ``(B, n)``, from (attempt, lock, waypoint, joint):
    the fractional part of a large multiple of a sine, a common shader hash."""
    a = (attempt * 12.9898 + locked[:, None] * 78.233 + k[:, None] * 37.719
         + j * 4.581 + np.arange(n)[None, :] * 93.989)
    return 2.0 * np.modf(np.abs(np.sin(a) * 43758.5453))[0] - 1.0


def advance(track: SpatialTracking, q: NDArray[np.float64], locked: NDArray[np.intp],
            target: NDArray[np.float64], lower: NDArray[np.float64],
            upper: NDArray[np.float64], *, start: NDArray[np.float64] | None = None
            ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """One waypoint further: configurations within the step bound of ``q (B, n)`` and the
    limits, joint ``locked[b]`` frozen (``-1``: none), reaching ``target (4, 4)`` or
    ``(B, 4, 4)``; and which were found.

    The solve starts at ``start (B, n)`` (default ``q``): a direct solve first; where it
    misses, the target is approached in :attr:`SpatialTracking.substeps` substeps from the
    start, inside the same box."""
    lo, hi = _step_box(track, q, locked, lower, upper)
    goal = np.broadcast_to(target, (q.shape[0], 4, 4))
    first = q if start is None else start
    new, ok = _solve(track, first, lo, hi, goal, track.iterations)
    miss = np.flatnonzero(~ok)
    if miss.size:
        cur = np.clip(first[miss], lo[miss], hi[miss])
        _, start = kinematics(track.chain, cur)
        for s in range(1, track.substeps + 1):
            sub = _interpolated(start, goal[miss], s / track.substeps, track.full)
            cur, got = _solve(track, cur, lo[miss], hi[miss], sub, track.iterations)
        new[miss], ok[miss] = cur, got
    return new, ok


# --- the post-lock search (lower bound) ------------------------------------------------------

def search_recoveries(track: SpatialTracking, targets: NDArray[np.float64],
                      q0: ArrayLike, locked: ArrayLike, k: ArrayLike, *, keep: bool = True,
                      diagnose: bool = True, bound: ReachBound | None = None,
                      backend: str = "auto", progress: Progress = no_progress
                      ) -> tuple[NDArray[np.int8], NDArray[np.intp],
                                 NDArray[np.float64] | None]:
    """For each lock (joint ``locked[b]`` at ``q0[b]`` on waypoint ``k[b]``), search and
    verify a recovery through the later waypoints.

    Parameters
    ----------
    track : SpatialTracking
    targets : ndarray, shape (K, 4, 4)
        The waypoints as poses (:func:`targets_from_path`).
    q0 : array_like, shape (B, n)
        Configurations when the joint locks (inside C).
    locked : array_like of int, shape (B,)
    k : array_like of int, shape (B,)
        Waypoints, each in ``0 .. K - 2``.
    keep : bool
        Return the recoveries. Either way every step of a recovery is verified as it is
        found (:func:`verify_recovery`'s checks): a step that fails ends the search.
    diagnose : bool
        Say why each failed lock failed (more solves); else every failure is
        :data:`NOT_FOUND`.
    bound : ReachBound, optional
        Names a failure ``"out of reach"`` where the reach bound proves it.
    backend : {"auto", "numba", "numpy"}
        Route of the chain's kinematics (``"auto"``: compiled where the chain has it).
    progress : callable, optional
        ``progress(done, total)`` over the waypoints.

    Returns
    -------
    status : ndarray of int8, shape (B,)
        0 where a verified recovery exists; else 1 (out of reach, proven), 2 (a solution
        only outside C was found), 3 (a solution inside C, but beyond the step bound) or
        :data:`NOT_FOUND`.
    first_failed : ndarray of intp, shape (B,)
        The first waypoint the search could not reach, ``-1`` where it finished.
    recoveries : ndarray, shape (B, K, n), or None
        Row ``j`` of item ``b`` is its configuration at waypoint ``j >= k[b]`` (NaN before).
    """
    q0 = np.asarray(q0, dtype=float).reshape(-1, track.n)
    locked = np.asarray(locked, dtype=np.intp).reshape(-1)
    k = np.asarray(k, dtype=np.intp).reshape(-1)
    B, K = q0.shape[0], targets.shape[0]
    status = np.zeros(B, dtype=np.int8)
    rec = np.full((B, K, track.n), np.nan) if keep else None
    if B == 0:
        return status, np.full(B, -1, dtype=np.intp), rec
    if keep:
        rec[np.arange(B), k] = q0
    with use_backend(kinematics_backend(backend)):
        alive, first, cur = _walk(track, targets, q0, locked, k, rec, 0, progress)
        for attempt in range(1, track.retries + 1):  # lost locks, with other null moves
            lost = np.flatnonzero(~alive)
            if bound is not None and lost.size:
                lost = lost[~_proven_at(track, bound, cur[lost], locked[lost],
                                        targets[first[lost]])]
            if lost.size == 0:
                break
            sub = None if rec is None else np.full((lost.size, K, track.n), np.nan)
            if sub is not None:
                sub[np.arange(lost.size), k[lost]] = q0[lost]
            a2, f2, c2 = _walk(track, targets, q0[lost], locked[lost], k[lost], sub,
                               attempt, no_progress)
            won = lost[a2]
            alive[won], first[won] = True, -1
            if rec is not None:
                rec[won] = sub[a2]
            later = ~a2 & (f2 > first[lost])  # report the farthest the search got
            first[lost[later]], cur[lost[later]] = f2[later], c2[later]
        status[~alive] = NOT_FOUND
        lost = np.flatnonzero(~alive)
        if diagnose and lost.size:
            status[lost] = _diagnose(track, cur[lost], locked[lost], targets[first[lost]],
                                     bound)
    return status, first, rec


def _walk(track, targets, q0, locked, k, rec, attempt, progress):
    """One pass of the post-lock search over every lock, waypoint by waypoint: which
    finished, where each stopped, and the configuration it stopped at. ``attempt > 0``
    adds its own null-space moves (:func:`centring_moves`)."""
    B, K = q0.shape[0], targets.shape[0]
    cur = q0.copy()
    first = np.full(B, -1, dtype=np.intp)
    alive = np.ones(B, dtype=bool)
    j0 = int(k.min()) + 1
    for j in range(j0, K):
        progress(j - j0, K - j0)
        act = np.flatnonzero(alive & (k < j))
        if act.size == 0:
            continue
        start = cur[act] + centring_moves(track, cur[act], locked[act], attempt=attempt,
                                          keys=(k[act], j))
        new, ok = advance(track, cur[act], locked[act], targets[j], track.lower,
                          track.upper, start=start)
        ok[ok] = _verified_steps(track, cur[act[ok]], new[ok], locked[act[ok]], targets[j])
        if rec is not None:
            rec[act[ok], j] = new[ok]
        cur[act[ok]] = new[ok]
        dead = act[~ok]
        first[dead] = j
        alive[dead] = False
    return alive, first, cur


def _proven_at(track, bound, q, locked, target):
    """Whether ``target (B, 4, 4)`` is proven out of reach of each lock ``(q, locked)``."""
    out = np.zeros(q.shape[0], dtype=bool)
    for i in np.unique(locked):
        at = np.flatnonzero(locked == i)
        centre, r_out, r_in = locked_reach(bound, track.chain, int(i), q[at, i])
        out[at] = outside_shell(np.linalg.norm(target[at, :3, 3] - centre, axis=1), r_out,
                                r_in)
    return out


def _diagnose(track, q, locked, target, bound):
    """Why the search stopped at ``target (B, 4, 4)``, for locks at ``q (B, n)``: proven
    out of reach (1), a solution only outside C (2), one inside C beyond the step bound
    (3), or none found (:data:`NOT_FOUND`)."""
    B = q.shape[0]
    why = np.full(B, NOT_FOUND, dtype=np.int8)
    if bound is not None:
        why[_proven_at(track, bound, q, locked, target)] = 1
    rest = np.flatnonzero(why == NOT_FOUND)
    if rest.size == 0:
        return why
    inf = np.full(track.n, np.inf)
    unbounded = replace(track, max_step=inf)
    for code, (lo_lim, hi_lim) in ((3, (track.lower, track.upper)), (2, (-inf, inf))):
        _, ok = advance(unbounded, q[rest], locked[rest], target[rest], lo_lim, hi_lim)
        why[rest[ok]] = code
        rest = rest[~ok]
        if rest.size == 0:
            break
    return why


def _held_steps(track: SpatialTracking, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Absolute steps between consecutive rows ``(..., R, n) -> (..., R - 1, n)``."""
    d = np.diff(q, axis=-2)
    wrapped = track.wrapped(track.lower, track.upper)
    return np.abs(np.where(wrapped, (d + np.pi) % TWO_PI - np.pi, d))


def verify_recovery(track: SpatialTracking, targets: NDArray[np.float64], q0: ArrayLike,
                    i: int, k: int, recovery: ArrayLike) -> int:
    """Check a recovery by the chain's own forward kinematics; the first failing waypoint.

    Parameters
    ----------
    recovery : array_like, shape (K - k, n)
        Configurations from the lock (row 0, equal to ``q0``) to the last waypoint.

    Returns
    -------
    int
        ``-1`` when every row reaches its waypoint to :data:`ATOL_COMPLETION_FK`, keeps
        joint ``i`` at ``q0[i]``, lies inside C and steps at most the bound; else the first
        waypoint that fails.
    """
    q = np.asarray(recovery, dtype=float)
    q0 = np.asarray(q0, dtype=float)
    K = targets.shape[0]
    if q.shape != (K - k, track.n) or not np.all(np.isfinite(q)):
        return k + 1
    T = np.asarray(track.chain.forward_kinematics(q), dtype=float)
    ok = _pose_distance(T, targets[k:], track.full) <= ATOL_COMPLETION_FK
    ok[0] = bool(np.all(q[0] == q0))
    ok &= q[:, i] == q0[i]
    wrapped = track.wrapped(track.lower, track.upper)
    inside = (q >= track.lower - ATOL_COMPLETION_STEP) & (q <= track.upper + ATOL_COMPLETION_STEP)
    ok &= np.all(inside | wrapped, axis=1)
    steps = _held_steps(track, q) <= track.max_step + ATOL_COMPLETION_STEP
    ok[1:] &= steps.all(axis=1)
    bad = np.flatnonzero(~ok)
    return -1 if bad.size == 0 else k + int(bad[0])


def _verified_steps(track: SpatialTracking, prev: NDArray[np.float64],
                    new: NDArray[np.float64], locked: NDArray[np.intp],
                    target: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Whether each step ``prev -> new (B, n)`` of a recovery passes the checks of
    :func:`verify_recovery`: the chain's own forward kinematics puts ``new`` on ``target``
    to :data:`ATOL_COMPLETION_FK`, the locked joint has not moved, ``new`` lies inside C and
    every joint steps within the bound."""
    if new.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    T = np.asarray(track.chain.forward_kinematics(new), dtype=float)
    ok = _pose_distance(T, target, track.full) <= ATOL_COMPLETION_FK
    b = np.arange(new.shape[0])
    ok &= new[b, locked] == prev[b, locked]
    wrapped = track.wrapped(track.lower, track.upper)
    inside = (new >= track.lower - ATOL_COMPLETION_STEP) & (
        new <= track.upper + ATOL_COMPLETION_STEP)
    ok &= np.all(inside | wrapped, axis=1)
    steps = _held_steps(track, np.stack([prev, new], axis=1))[:, 0]
    return ok & np.all(steps <= track.max_step + ATOL_COMPLETION_STEP, axis=1)


def kinematics_backend(backend: str = "auto") -> str:
    """The kinematics route of the searches: ``"auto"`` takes the compiled one for every
    batch size where numba is installed (the searches evaluate many small batches)."""
    if backend == "auto":
        return "numba" if numba_available() else "numpy"
    return backend
