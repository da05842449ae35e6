"""Evaluate a trajectory's P(complete), and plan the one that maximizes it (planar arms).

The plan is exact on its discretization: the healthy arm's self-motion samples at every
waypoint form the layers of a graph whose edges join samples of consecutive waypoints
within the step bound. A sample ``s`` of waypoint ``k`` earns ``tau_k sum_i w_i S_i(k, s)``,
and dynamic programming finds the path through the layers with the largest sum, which is
P(complete) of the trajectory it spells.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import resolve_backend
from ..checks import check_joint_limits, short_repr
from ..progress import no_progress
from ..tolerances import ATOL_COMPLETION_STEP, RTOL_COMPLETION_TRACK
from .path import TaskPath
from .planar import (
    TWO_PI,
    PlanarTracking,
    _grid_counts,
    _represent,
    _steps_ok,
    _wrap,
    can_finish,
    forward_points,
    prefailure_samples,
    track_after_lock,
)
from .result import TaskCompletion

__all__ = ["check_tracking", "evaluate_trajectory", "plan_trajectory"]

Progress = Callable[[int, int], None]


def check_tracking(lengths: ArrayLike, *, physical_limits: ArrayLike | None = None,
                   artificial_limits: ArrayLike | None = None, max_step: float = np.pi,
                   samples: int = 720, locked_samples: int = 72) -> PlanarTracking:
    """Validate a planar arm and its motion bounds for task completion.

    Parameters
    ----------
    lengths : array_like, shape (n,)
        Link lengths, metres; ``n`` is 3 or 4, all positive.
    physical_limits : array_like, shape (n, 2), optional
        C, radians; unlimited when not given.
    artificial_limits : array_like, shape (n, 2), optional
        A, radians, inside C: the pre-failure trajectory stays inside them.
    max_step : float
        Largest joint step between waypoints, radians, positive; pi or more is no bound.
    samples, locked_samples : int
        Self-motion samples per waypoint of the healthy arm and of a locked 4R arm.

    Returns
    -------
    PlanarTracking

    Examples
    --------
    >>> t = check_tracking([1, 1, 1], max_step=np.radians(10))
    >>> t.n, t.bounded_steps
    (3, True)
    """
    lens = np.asarray(lengths, dtype=float).reshape(-1)
    if lens.size not in (3, 4) or not np.all(np.isfinite(lens)) or np.any(lens <= 0):
        raise ValueError("lengths must be 3 or 4 finite positive link lengths, got "
                         f"{short_repr(lens)}")
    n = lens.size
    C = (np.tile([-np.inf, np.inf], (n, 1)) if physical_limits is None
         else check_joint_limits(physical_limits, n, "physical_limits"))
    A = C if artificial_limits is None else check_joint_limits(artificial_limits, n,
                                                               "artificial_limits")
    if np.any(A[:, 0] < C[:, 0] - ATOL_COMPLETION_STEP) or np.any(
            A[:, 1] > C[:, 1] + ATOL_COMPLETION_STEP):
        raise ValueError("artificial_limits must lie inside physical_limits")
    if not np.isfinite(max_step) or max_step <= 0:
        raise ValueError(f"max_step must be a positive angle, got {max_step!r}")
    for name, value in (("samples", samples), ("locked_samples", locked_samples)):
        if int(value) != value or value < 2:
            raise ValueError(f"{name} must be an integer >= 2, got {value!r}")
    return PlanarTracking(lens, C[:, 0].copy(), C[:, 1].copy(), A[:, 0].copy(), A[:, 1].copy(),
                          float(max_step), int(samples), int(locked_samples))


def _recoverable(track: PlanarTracking, path: TaskPath, q: NDArray[np.float64],
                 backend: str = "auto"):
    """S_i(k), first failed waypoints and reasons ``(K, n)`` along a trajectory."""
    K, n = q.shape
    S = np.ones((K, n), dtype=bool)
    first = np.full((K, n), -1, dtype=np.intp)
    why = np.zeros((K, n), dtype=np.int8)
    ks = np.arange(K - 1)
    for i in range(n):
        st, ff = track_after_lock(track, path.waypoints, i, q[:-1], ks, backend=backend)
        S[:-1, i] = st == 0
        first[:-1, i] = ff
        why[:-1, i] = st
    return S, first, why


def _probability(S: NDArray[np.bool_], path: TaskPath, weights: NDArray[np.float64]) -> float:
    if path.size == 1:
        return 1.0
    return float(np.clip(path.segment_weights @ S[:-1].astype(float) @ weights, 0.0, 1.0))


def evaluate_trajectory(track: PlanarTracking, path: TaskPath, trajectory: ArrayLike,
                        weights: ArrayLike, *, backend: str = "auto") -> TaskCompletion:
    """P(complete) of a given trajectory, with S_i(k) and why each lost lock fails.

    Parameters
    ----------
    track : PlanarTracking
    path : TaskPath
        Planar waypoints.
    trajectory : array_like, shape (K, n)
        One configuration per waypoint, radians: it must reach its waypoint, stay inside
        the pre-failure limits and step at most ``max_step``.
    weights : array_like, shape (n,)
        ``w_i``, normalized.
    backend : {"auto", "numba", "numpy"}
        Route of the post-lock searches (same decisions either way).

    Returns
    -------
    TaskCompletion
    """
    q = np.asarray(trajectory, dtype=float)
    K, n = path.size, track.n
    if q.shape != (K, n) or not np.all(np.isfinite(q)):
        raise ValueError(f"trajectory must hold one finite configuration of {n} joints per "
                         f"waypoint ({K}), got shape {q.shape}")
    err = np.linalg.norm(forward_points(track.lengths, q) - path.waypoints, axis=1)
    tol = RTOL_COMPLETION_TRACK * track.lengths.sum()
    if np.any(err > tol):
        k = int(np.argmax(err > tol))
        raise ValueError(f"trajectory row {k + 1} misses its waypoint by {err[k]:.3g} m "
                         "(configurations are in radians)")
    rep, inside = _represent(q, track.lower_pre, track.upper_pre)
    if not inside.all():
        k, j = (int(v) for v in np.argwhere(~inside)[0])
        raise ValueError(f"trajectory row {k + 1} puts joint {j + 1} at "
                         f"{np.degrees(q[k, j]):.4g} deg, outside its limits")
    limited = (track.upper_pre - track.lower_pre) < TWO_PI
    if track.bounded_steps and K > 1:
        d = np.diff(rep, axis=0)
        d = np.abs(np.where(limited, d, _wrap(d)))
        if np.any(d > track.max_step + ATOL_COMPLETION_STEP):
            k, j = (int(v) for v in np.argwhere(d > track.max_step + ATOL_COMPLETION_STEP)[0])
            raise ValueError(f"trajectory steps joint {j + 1} by {np.degrees(d[k, j]):.4g} deg "
                             f"from row {k + 1} to {k + 2}, over the maximum step of "
                             f"{np.degrees(track.max_step):.4g} deg")
    w = np.asarray(weights, dtype=float)
    S, first, why = _recoverable(track, path, rep, backend)
    return TaskCompletion("evaluate", _probability(S, path, w), _continuous(rep, limited),
                          S, first, why, w, path.segment_weights, track.max_step)


def _continuous(rep: NDArray[np.float64], limited: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Held angles made continuous along the rows (unlimited joints unwrapped)."""
    if rep.shape[0] < 2:
        return rep.copy()
    d = np.diff(rep, axis=0)
    d = np.where(limited, d, _wrap(d))
    return np.vstack([rep[:1], rep[:1] + np.cumsum(d, axis=0)])


def _neighbours(track: PlanarTracking) -> NDArray[np.intp] | None:
    """Per sample, the samples of the previous waypoint a step may come from, ``(S, W)``:
    the absolute angle of link ``j`` changes by at most ``(j + 1) max_step``. None when
    steps are unbounded (every sample may follow every sample)."""
    if not track.bounded_steps:
        return None
    counts = _grid_counts(track.samples, track.n - 2)
    offsets = []
    for d, N in enumerate(counts):
        w = int(np.floor((3 + d) * track.max_step / (TWO_PI / N) + 1e-9))
        offsets.append(np.arange(N) if 2 * w + 1 >= N else np.arange(-w, w + 1))
    grids = np.meshgrid(*[np.arange(N) for N in counts], indexing="ij")
    flat = np.stack([g.reshape(-1) for g in grids], axis=-1)          # (T, dims)
    mesh = np.meshgrid(*offsets, indexing="ij")
    off = np.stack([m.reshape(-1) for m in mesh], axis=-1)           # (W, dims)
    idx = np.mod(flat[:, None, :] + off[None, :, :], np.array(counts))
    strides = np.cumprod((1,) + counts[::-1])[:-1][::-1]
    t = idx @ strides                                                # (T, W)
    nodes = np.stack([2 * t, 2 * t + 1], axis=-1).reshape(t.shape[0], -1)
    return np.repeat(nodes, 2, axis=0)                               # (2T, 2W)


def _best_paths(track, samples, valid, reward, nbr, reverse=False, backend="auto"):
    """Largest reward sums through the layers: values ``(K, S)`` (``-inf`` unreachable)
    and each node's best predecessor ``(K, S)``."""
    K, S, _ = samples.shape
    limited = (track.upper_pre - track.lower_pre) < TWO_PI
    if nbr is not None and resolve_backend(backend, batch=K * S) == "numba":
        from .._compiled import completion as compiled

        masks = compiled.edge_masks(samples, valid, nbr, limited, track.max_step,
                                    ATOL_COMPLETION_STEP)
        return compiled.masked_paths(valid, reward, nbr, masks, reverse)
    order = range(K - 1, -1, -1) if reverse else range(K)
    V = np.full((K, S), -np.inf)
    parent = np.full((K, S), -1, dtype=np.intp)
    prev = None
    for k in order:
        if prev is None:
            V[k] = np.where(valid[k], reward[k], -np.inf)
        elif nbr is None:
            b = int(np.argmax(V[prev]))
            V[k] = np.where(valid[k], reward[k] + V[prev, b], -np.inf)
            parent[k] = b
        else:
            cand = V[prev][nbr]
            ok = _steps_ok(samples[prev][nbr], samples[k][:, None, :], limited,
                           track.max_step)[:, :, 0]
            cand = np.where(ok, cand, -np.inf)
            b = np.argmax(cand, axis=1)
            best = cand[np.arange(S), b]
            V[k] = np.where(valid[k], reward[k] + best, -np.inf)
            parent[k] = nbr[np.arange(S), b]
        prev = k
    return V, parent


def plan_trajectory(track: PlanarTracking, path: TaskPath, weights: ArrayLike, *,
                    progress: Progress = no_progress, backend: str = "auto") -> TaskCompletion:
    """The trajectory through the self-motion samples that maximizes P(complete).

    Parameters
    ----------
    track : PlanarTracking
    path : TaskPath
    weights : array_like, shape (n,)
    progress : callable, optional
        ``progress(done, total)`` over the joints' post-lock searches.
    backend : {"auto", "numba", "numpy"}
        Route of the post-lock searches (same decisions either way).

    Returns
    -------
    TaskCompletion
        ``mode="plan"``; its probability is the exact optimum over the samples (for a 3R
        arm, with S_i exact at every sample).

    Raises
    ------
    ValueError
        If no trajectory through the samples reaches every waypoint inside the
        pre-failure limits within the step bound.
    """
    w = np.asarray(weights, dtype=float)
    X = path.waypoints
    K, n = path.size, track.n
    samples, valid = prefailure_samples(track, X)
    graph = _Layers(track, samples, valid, backend)
    zero = np.zeros(valid.shape)
    fwd, _ = graph.paths(zero, valid)
    bwd, _ = graph.paths(zero, valid, reverse=True)
    alive = np.isfinite(fwd) & np.isfinite(bwd)
    if not alive[-1].any():
        broken = int(np.argmax(~np.isfinite(fwd).any(axis=1)))
        raise ValueError(f"no trajectory through {track.samples} self-motion samples reaches "
                         f"waypoint {broken + 1} from the start inside the limits within a "
                         f"step of {np.degrees(track.max_step):.4g} deg")
    if K == 1:
        chosen, value = np.array([int(np.argmax(alive[0]))]), 1.0
    else:
        reward = _exact_rewards(track, path, samples, alive, w, progress, backend)
        V, parent = graph.paths(reward, alive)
        chosen, value = _backtrack(V, parent), V[-1].max()
    rep = samples[np.arange(K), chosen]
    limited = (track.upper_pre - track.lower_pre) < TWO_PI
    S, first, why = _recoverable(track, path, rep, backend)
    P = _probability(S, path, w)
    return TaskCompletion("plan", P, _continuous(rep, limited), S, first, why, w,
                          path.segment_weights, track.max_step, samples=track.samples,
                          locked_samples=None if n == 3 else track.locked_samples,
                          settings={"plan_value": float(np.clip(value, 0.0, 1.0)) if K > 1
                                    else 1.0,
                                    "scored_samples": int(alive[:-1].sum())})


class _Layers:
    """The layered graph of the samples: best paths forwards and backwards (the step tests
    done once when the compiled route runs)."""

    def __init__(self, track, samples, valid, backend):
        self.track, self.samples, self.backend = track, samples, backend
        self.nbr = _neighbours(track)
        K, S, _ = samples.shape
        self.masks = None
        if self.nbr is not None and resolve_backend(backend, batch=K * S) == "numba":
            from .._compiled import completion as compiled

            limited = (track.upper_pre - track.lower_pre) < TWO_PI
            self.masks = compiled.edge_masks(samples, valid, self.nbr, limited,
                                             track.max_step, ATOL_COMPLETION_STEP)

    def paths(self, reward, valid, reverse=False):
        if self.masks is None:
            return _best_paths(self.track, self.samples, valid, reward, self.nbr,
                               reverse=reverse, backend=self.backend)
        from .._compiled import completion as compiled

        return compiled.masked_paths(valid, reward, self.nbr, self.masks, reverse)


def _backtrack(V, parent):
    K = V.shape[0]
    node = int(np.argmax(V[-1]))
    chosen = np.empty(K, dtype=np.intp)
    for k in range(K - 1, -1, -1):
        chosen[k] = node
        node = int(parent[k, node])
    return chosen


def _exact_rewards(track, path, samples, alive, w, progress, backend):
    """Every live sample's reward ``tau_k sum_i w_i S_i(k, s)``, ``(K, S)``, with S_i from
    a search to the end of the path (exact for a 3R arm)."""
    X, tau = path.waypoints, path.segment_weights
    kk, ss = np.nonzero(alive[:-1])
    todo = [i for i in range(track.n) if w[i] > 0]
    q0 = samples[kk, ss]
    score = np.zeros(kk.size)
    for done, i in enumerate(todo):
        progress(done, len(todo))
        score += w[i] * can_finish(track, X, i, q0, kk, backend=backend)
    progress(len(todo), len(todo))
    reward = np.zeros(alive.shape)
    reward[kk, ss] = tau[kk] * score
    return reward
