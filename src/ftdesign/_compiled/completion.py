"""Compiled post-lock search of planar arms (the ``fast`` extra) for ``ftdesign.completion``.

One item is one lock: the arm at ``q0`` on waypoint ``k`` when joint ``i`` locks. The item
walks the later waypoints, keeping the locked arm's configurations reachable so far (at
most two per waypoint for a 3R arm, two per sample of the last link's angle for a 4R arm),
and stops at the first waypoint none reaches. The arithmetic is that of the numpy route of
:func:`ftdesign.completion.planar.track_after_lock` (the elbow cosine, held angles, wrapped
steps), one item at a time; the serial and the ``parallel=True`` kernel share it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from ._threads import kernel_threads

__all__ = ["track_after_lock"]

_TWO_PI = 2.0 * math.pi


@njit(cache=True, nogil=True, inline="always")
def _held(q, lo, hi, limited, tol):  # pragma: no cover - compiled
    base = lo if limited else -math.pi
    rep = base + (q - base + tol) % _TWO_PI - tol
    return rep, (not limited) or rep <= hi + tol


@njit(cache=True, nogil=True, inline="always")
def _step_fine(new, old, limited, max_step, tol):  # pragma: no cover - compiled
    """Whether every joint steps at most ``max_step`` from ``old`` to ``new`` (held
    angles; unlimited joints' steps wrapped)."""
    for f in range(new.shape[0]):
        dq = new[f] - old[f]
        if not limited[f]:
            dq = (dq + math.pi) % _TWO_PI - math.pi
        if abs(dq) > max_step + tol:
            return False
    return True


@njit(cache=True, nogil=True, inline="always")
def _item(b, lengths, lower, upper, limited, max_step, bounded, points, i, q0, k, tails,
          horizon, cos_tol, step_tol, status, first):  # pragma: no cover - compiled
    n = lengths.shape[0]
    m = n - 1
    T = tails.shape[0]
    P = 2 * T
    c = q0[b, i]
    free = np.empty(m, dtype=np.intp)
    L = np.empty(m)
    off = np.zeros(m)
    j = 0
    for f in range(n):
        if f != i:
            free[j] = f
            L[j] = lengths[f]
            j += 1
    bx = 0.0
    by = 0.0
    beta = 0.0
    if i == 0:
        bx = lengths[0] * math.cos(c)
        by = lengths[0] * math.sin(c)
        beta = c
    else:
        vx = lengths[i - 1] + lengths[i] * math.cos(c)
        vy = lengths[i] * math.sin(c)
        delta = math.atan2(vy, vx)
        L[i - 1] = math.hypot(vx, vy)
        off[i - 1] = delta
        if i < n - 1:
            off[i] = c - delta
    cb = math.cos(beta)
    sb = math.sin(beta)
    L0 = L[0]
    L1 = L[1]
    prev = np.empty((P, n))
    cur = np.empty((P, n))
    th = np.empty(m)
    q = np.empty(n)
    for f in range(n):
        prev[0, f], _ = _held(q0[b, f], lower[f], upper[f], limited[f], step_tol)
    n_prev = 1
    K = points.shape[0]
    for wp in range(k[b] + 1, min(K, k[b] + 1 + horizon)):
        n_cur = 0
        exists = False
        inside_any = False
        for t in range(T):
            wx0 = points[wp, 0] - bx
            wy0 = points[wp, 1] - by
            for d in range(m - 2):
                wx0 -= L[2 + d] * math.cos(tails[t, d])
                wy0 -= L[2 + d] * math.sin(tails[t, d])
            wx = cb * wx0 + sb * wy0
            wy = -sb * wx0 + cb * wy0
            cos_e = (wx * wx + wy * wy - L0 * L0 - L1 * L1) / (2.0 * L0 * L1)
            if not (abs(cos_e) <= 1.0 + cos_tol):
                continue
            exists = True
            elbow = math.acos(min(1.0, max(-1.0, cos_e)))
            for sign in (1.0, -1.0):
                e = sign * elbow
                th[1] = e
                th[0] = math.atan2(wy, wx) - math.atan2(L1 * math.sin(e), L0 + L1 * math.cos(e))
                if m > 2:
                    th[2] = tails[t, 0] - (beta + th[0] + e)
                    for d in range(1, m - 2):
                        th[2 + d] = tails[t, d] - tails[t, d - 1]
                for mm in range(m):
                    q[free[mm]] = th[mm] - off[mm]
                q[i] = c
                ok = True
                for f in range(n):
                    r, inside = _held(q[f], lower[f], upper[f], limited[f], step_tol)
                    cur[n_cur, f] = r
                    if not inside:
                        ok = False
                if not ok:
                    continue
                inside_any = True
                linked = not bounded
                if bounded:
                    for p in range(n_prev):
                        if _step_fine(cur[n_cur], prev[p], limited, max_step, step_tol):
                            linked = True
                            break
                if linked:
                    n_cur += 1
        if n_cur == 0:
            status[b] = 1 if not exists else (2 if not inside_any else 3)
            first[b] = wp
            return
        for p in range(n_cur):
            for f in range(n):
                prev[p, f] = cur[p, f]
        n_prev = n_cur


@njit(cache=True, nogil=True)
def _serial(lengths, lower, upper, limited, max_step, bounded, points, i, q0, k, tails,
            horizon, cos_tol, step_tol, status, first):  # pragma: no cover - compiled
    for b in range(q0.shape[0]):
        _item(b, lengths, lower, upper, limited, max_step, bounded, points, i, q0, k, tails,
              horizon, cos_tol, step_tol, status, first)


@njit(cache=True, nogil=True, parallel=True)
def _parallel(lengths, lower, upper, limited, max_step, bounded, points, i, q0, k, tails,
              horizon, cos_tol, step_tol, status, first):  # pragma: no cover - compiled
    for b in prange(q0.shape[0]):
        _item(b, lengths, lower, upper, limited, max_step, bounded, points, i, q0, k, tails,
              horizon, cos_tol, step_tol, status, first)


def track_after_lock(lengths: NDArray[np.float64], lower: NDArray[np.float64],
                     upper: NDArray[np.float64], max_step: float, points: NDArray[np.float64],
                     i: int, q0: NDArray[np.float64], k: NDArray[np.intp],
                     tails: NDArray[np.float64], cos_tol: float, step_tol: float,
                     horizon: int | None = None) -> tuple[NDArray[np.int8], NDArray[np.intp]]:
    """Status (0: finishes, 1: out of reach, 2: joint limit, 3: step) and first failed
    waypoint (-1) of each lock ``(q0[b], k[b])`` of joint ``i``; see the module notes.
    With a ``horizon``, a lock walks at most that many waypoints (0: it survived them)."""
    B = q0.shape[0]
    status = np.zeros(B, dtype=np.int8)
    first = np.full(B, -1, dtype=np.intp)
    limited = (upper - lower) < _TWO_PI
    args = (np.ascontiguousarray(lengths, dtype=np.float64),
            np.ascontiguousarray(lower, dtype=np.float64),
            np.ascontiguousarray(upper, dtype=np.float64), limited, float(max_step),
            bool(max_step < math.pi), np.ascontiguousarray(points, dtype=np.float64), int(i),
            np.ascontiguousarray(q0, dtype=np.float64),
            np.ascontiguousarray(k, dtype=np.intp),
            np.ascontiguousarray(tails, dtype=np.float64),
            int(points.shape[0] if horizon is None else horizon), float(cos_tol),
            float(step_tol), status, first)
    with kernel_threads(B) as parallel:
        (_parallel if parallel else _serial)(*args)
    return status, first


@njit(cache=True, nogil=True, inline="always")
def _edge_layer(k, samples, valid, nbr, limited, max_step, step_tol,
                into):  # pragma: no cover - compiled
    S = samples.shape[1]
    W = nbr.shape[1]
    for s in range(S):
        if not valid[k, s]:
            continue
        for w in range(W):
            p = nbr[s, w]
            if valid[k - 1, p] and _step_fine(samples[k, s], samples[k - 1, p], limited,
                                              max_step, step_tol):
                into[k, s, w] = True


@njit(cache=True, nogil=True)
def _edge_masks_serial(samples, valid, nbr, limited, max_step, step_tol,
                       into):  # pragma: no cover - compiled
    for k in range(1, samples.shape[0]):
        _edge_layer(k, samples, valid, nbr, limited, max_step, step_tol, into)


@njit(cache=True, nogil=True, parallel=True)
def _edge_masks_parallel(samples, valid, nbr, limited, max_step, step_tol,
                         into):  # pragma: no cover - compiled
    for k in prange(1, samples.shape[0]):
        _edge_layer(k, samples, valid, nbr, limited, max_step, step_tol, into)


def edge_masks(samples: NDArray[np.float64], valid: NDArray[np.bool_], nbr: NDArray[np.intp],
               limited: NDArray[np.bool_], max_step: float, step_tol: float
               ) -> NDArray[np.bool_]:
    """The step tests of the layered graph, once: ``into[k, s, w]`` when sample
    ``nbr[s, w]`` of waypoint ``k - 1`` may step to sample ``s`` of waypoint ``k`` (a step
    test is symmetric, so the same table serves the reverse pass)."""
    K, S, _ = samples.shape
    into = np.zeros((K, S, nbr.shape[1]), dtype=np.bool_)
    args = (np.ascontiguousarray(samples), np.ascontiguousarray(valid),
            np.ascontiguousarray(nbr), limited, float(max_step), float(step_tol), into)
    with kernel_threads(K * S) as parallel:
        (_edge_masks_parallel if parallel else _edge_masks_serial)(*args)
    return into


@njit(cache=True, nogil=True)
def _masked_paths_kernel(valid, reward, nbr, into, reverse, V, parent):  # pragma: no cover
    K, S = valid.shape
    W = nbr.shape[1]
    first = K - 1 if reverse else 0
    for s in range(S):
        V[first, s] = reward[first, s] if valid[first, s] else -np.inf
    if not reverse:
        for k in range(1, K):
            for s in range(S):
                if not valid[k, s]:
                    continue
                best = -np.inf
                arg = -1
                for w in range(W):
                    if into[k, s, w]:
                        p = nbr[s, w]
                        if V[k - 1, p] > best:
                            best = V[k - 1, p]
                            arg = p
                if arg >= 0:
                    V[k, s] = reward[k, s] + best
                    parent[k, s] = arg
        return
    best_next = np.empty(S)
    for k in range(K - 2, -1, -1):
        # push each sample's value at k + 1 back along its edges
        best_next[:] = -np.inf
        for p in range(S):
            v = V[k + 1, p]
            if v == -np.inf:
                continue
            for w in range(W):
                if into[k + 1, p, w]:
                    s = nbr[p, w]
                    if v > best_next[s]:
                        best_next[s] = v
                        parent[k, s] = p
        for s in range(S):
            if valid[k, s] and best_next[s] > -np.inf:
                V[k, s] = reward[k, s] + best_next[s]
            else:
                parent[k, s] = -1


def masked_paths(valid: NDArray[np.bool_], reward: NDArray[np.float64], nbr: NDArray[np.intp],
                 into: NDArray[np.bool_], reverse: bool
                 ) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Largest reward sums through the layers of samples on the edges of
    :func:`edge_masks`: ``(K, S)`` values (``-inf`` where no path arrives, or none leaves
    in reverse) and each sample's best predecessor (best successor in reverse), as the
    numpy route of :func:`ftdesign.completion.plan.plan_trajectory`."""
    K, S = valid.shape
    V = np.full((K, S), -np.inf)
    parent = np.full((K, S), -1, dtype=np.intp)
    _masked_paths_kernel(np.ascontiguousarray(valid), np.ascontiguousarray(reward,
                                                                            dtype=np.float64),
                         np.ascontiguousarray(nbr), into, bool(reverse), V, parent)
    return V, parent
