"""Compiled post-lock search of a planar 3R arm, by unit vectors (the ``fast`` extra).

The arm left when a joint of a 3R arm locks is a 2R arm, with at most two configurations
(its elbow branches) at a waypoint. :mod:`ftdesign._compiled.completion` walks them with
angles: an arc cosine and two arc tangents per waypoint, and a floored remainder per joint
for the held angle. This kernel makes the same decisions without any of them, on the unit
vectors ``e^{i q}`` of the free joints:

- the elbow's vector is ``(cos e, +-sin e)``, with ``sin e = sqrt(1 - cos^2 e)``; the first
  link's is the target's direction times the conjugate of ``(L0 + L1 cos e, L1 sin e)``,
  normalized; a joint's is its link's times ``e^{-i offset}``;
- a joint is inside its range ``[lo - tol, hi + tol]`` when its vector, turned by
  ``e^{-i mid}``, lies within the half-width ``H = (hi - lo) / 2 + tol`` of the axis:
  ``x >= 0, |y| <= sin H`` when ``H < pi / 2``, and not ``x < 0, |y| < sin H`` otherwise;
- a step is within ``s = max_step + tol`` when the relative vector
  ``e^{i q_new} conj(e^{i q_old})`` is within ``s`` of the axis, tested the same way. For a
  joint whose range is narrower than a turn the held angles' plain difference is the step
  (:mod:`ftdesign.completion.planar`); it equals the wrapped one whenever the gap outside
  the range is wider than ``s``, because a short arc of length at most ``s`` between two
  angles inside the range cannot then cross the gap. The caller uses this kernel only
  then (:func:`applies`).

A sine near zero is resolved to the rounding of its vector's components, so the decisions
are those of the angle route except within a few ulps of a boundary. One item is one
lock, as in :mod:`ftdesign._compiled.completion`, whose arguments and results it shares.

An item walks forwards (from the lock to the first waypoint no reachable configuration
leads to: the reasons and the first failed waypoint) or, for S alone, backwards (from the
last waypoint towards the lock, keeping the configurations from which the rest can be
finished); :func:`can_finish` picks the cheaper per part of the path.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from ._threads import kernel_threads
from .completion import _held

__all__ = ["applies", "can_finish", "track_after_lock"]

_TWO_PI = 2.0 * math.pi


@njit(cache=True, nogil=True, inline="always")
def _within(x, y, sin_h, wide):  # pragma: no cover - compiled
    """Whether the unit vector ``(x, y)`` lies within the half-angle ``H`` of the axis
    (``sin_h = sin H``; ``wide`` when ``H >= pi / 2``)."""
    if wide:
        return x >= 0.0 or abs(y) >= sin_h
    return x >= 0.0 and abs(y) <= sin_h


@njit(cache=True, nogil=True, inline="always")
def _step(x, y, px, py, sin_s, wide_s):  # pragma: no cover - compiled
    """Whether the joint turns at most ``s`` from ``(px, py)`` to ``(x, y)``."""
    return _within(x * px + y * py, y * px - x * py, sin_s, wide_s)


@njit(cache=True, nogil=True, inline="always")
def _setup(b, lengths, lower, upper, limited, mid, i, q0, step_tol):  # pragma: no cover
    """An item's constants: whether the locked joint is inside its range, its free joints,
    the 2R arm's links, the base (joint 0 locked), the free joints' turns and vectors at
    the lock."""
    c = q0[b, i]
    _, c_inside = _held(c, lower[i], upper[i], limited[i], step_tol)
    f0 = 1 if i == 0 else 0
    f1 = 1 if i == 2 else 2
    L0 = lengths[f0]
    L1 = lengths[f1]
    off0 = 0.0
    off1 = 0.0
    cc = math.cos(c)
    sc = math.sin(c)
    bx = 0.0
    by = 0.0
    if i == 0:
        bx = lengths[0] * cc
        by = lengths[0] * sc
    else:
        vx = lengths[i - 1] + lengths[i] * cc
        vy = lengths[i] * sc
        delta = math.atan2(vy, vx)
        if i == 1:
            L0 = math.hypot(vx, vy)
            off0 = delta
            off1 = c - delta
        else:
            L1 = math.hypot(vx, vy)
            off1 = delta
    # the free joints' vectors are their links' turned by -(offset + range centre)
    turns = (math.cos(off0 + mid[f0]), -math.sin(off0 + mid[f0]),
             math.cos(off1 + mid[f1]), -math.sin(off1 + mid[f1]))
    start = (math.cos(q0[b, f0] - mid[f0]), math.sin(q0[b, f0] - mid[f0]),
             math.cos(q0[b, f1] - mid[f1]), math.sin(q0[b, f1] - mid[f1]))
    return c_inside, f0, f1, L0, L1, cc, sc, bx, by, turns, start


@njit(cache=True, nogil=True, inline="always")
def _nodes(wp, i, points, r2, px_r2, py_r2, L0, L1, LL, inv, cc, sc, bx, by, turns,
           cos_tol):  # pragma: no cover - compiled
    """The locked arm's two configurations at waypoint ``wp`` (branch + then -, each as the
    turned vectors of its two free joints) and whether the waypoint is within reach."""
    if i == 0:
        wx0 = points[wp, 0] - bx
        wy0 = points[wp, 1] - by
        wx = cc * wx0 + sc * wy0
        wy = -sc * wx0 + cc * wy0
        rr = wx * wx + wy * wy
    else:
        wx = points[wp, 0]
        wy = points[wp, 1]
        rr = r2[wp]
    cos_e = (rr - LL) * inv
    exists = abs(cos_e) <= 1.0 + cos_tol
    ce = min(1.0, max(-1.0, cos_e))
    se = math.sqrt(max(0.0, 1.0 - ce * ce))
    gx = L0 + L1 * ce
    gy = L1 * se
    # |g| = |w| where the elbow's cosine is not clipped, so w conj(g) / |w|^2 is the
    # first link's unit vector with no square root
    if i > 0 and ce == cos_e:
        tx = px_r2[wp]
        ty = py_r2[wp]
    else:
        gg = rr if ce == cos_e else gx * gx + gy * gy
        if gg > 0.0:
            tx = wx / gg
            ty = wy / gg
        else:
            tx = 1.0
            ty = 0.0
            gx = 1.0
            gy = 0.0
    e0x, e0y, e1x, e1y = turns
    A = tx * gx
    B = ty * gy
    C = ty * gx
    D = tx * gy
    ux, uy = A + B, C - D       # the first link, branch +
    wx_, wy_ = A - B, C + D     # branch -
    ce1x = ce * e1x
    ce1y = ce * e1y
    se1x = se * e1x
    se1y = se * e1y
    return (exists,
            (ux * e0x - uy * e0y, ux * e0y + uy * e0x, ce1x - se1y, ce1y + se1x),
            (wx_ * e0x - wy_ * e0y, wx_ * e0y + wy_ * e0x, ce1x + se1y, ce1y - se1x))


@njit(cache=True, nogil=True, inline="always")
def _valid(v, lim0, lim1, sin_h0, wide_h0, sin_h1, wide_h1):  # pragma: no cover - compiled
    if lim0 and not _within(v[0], v[1], sin_h0, wide_h0):
        return False
    return not lim1 or _within(v[2], v[3], sin_h1, wide_h1)


@njit(cache=True, nogil=True, inline="always")
def _link(v, p, sin_s, wide_s):  # pragma: no cover - compiled
    """Whether both free joints step within the bound between configurations ``v``, ``p``."""
    return (_step(v[0], v[1], p[0], p[1], sin_s, wide_s)
            and _step(v[2], v[3], p[2], p[3], sin_s, wide_s))


@njit(cache=True, nogil=True)
def _item(b, lengths, lower, upper, limited, mid, sin_h, wide_h, sin_s, wide_s, bounded,
          points, r2, px_r2, py_r2, i, q0, k, horizon, backward, cos_tol, step_tol, status,
          first):  # pragma: no cover - compiled
    c_inside, f0, f1, L0, L1, cc, sc, bx, by, turns, start = _setup(
        b, lengths, lower, upper, limited, mid, i, q0, step_tol)
    lim0 = limited[f0]
    lim1 = limited[f1]
    sin_h0, wide_h0 = sin_h[f0], wide_h[f0]
    sin_h1, wide_h1 = sin_h[f1], wide_h[f1]
    inv = 1.0 / (2.0 * L0 * L1)
    LL = L0 * L0 + L1 * L1
    K = points.shape[0]
    if backward:
        # the configurations from which the rest of the path can be finished, from the last
        # waypoint back to k + 1; then whether the arm at the lock steps to one of them
        g1 = start
        g2 = start
        has1 = False
        has2 = False
        for wp in range(K - 1, k[b], -1):
            exists, u, w = _nodes(wp, i, points, r2, px_r2, py_r2, L0, L1, LL, inv, cc, sc,
                                  bx, by, turns, cos_tol)
            ok_u = exists and c_inside and _valid(u, lim0, lim1, sin_h0, wide_h0, sin_h1,
                                                   wide_h1)
            ok_w = exists and c_inside and _valid(w, lim0, lim1, sin_h0, wide_h0, sin_h1,
                                                   wide_h1)
            if bounded and wp < K - 1:
                ok_u = ok_u and ((has1 and _link(u, g1, sin_s, wide_s))
                                 or (has2 and _link(u, g2, sin_s, wide_s)))
                ok_w = ok_w and ((has1 and _link(w, g1, sin_s, wide_s))
                                 or (has2 and _link(w, g2, sin_s, wide_s)))
            if not (ok_u or ok_w):
                status[b] = 4
                first[b] = wp
                return
            g1, has1, g2, has2 = u, ok_u, w, ok_w
        if bounded and not ((has1 and _link(g1, start, sin_s, wide_s))
                            or (has2 and _link(g2, start, sin_s, wide_s))):
            status[b] = 3
            first[b] = k[b] + 1
        return
    p = start
    q = start
    two = False  # whether a second configuration (the other branch) is alive
    for wp in range(k[b] + 1, min(K, k[b] + 1 + horizon)):
        exists, u, w = _nodes(wp, i, points, r2, px_r2, py_r2, L0, L1, LL, inv, cc, sc, bx,
                              by, turns, cos_tol)
        if not exists:
            status[b] = 1
            first[b] = wp
            return
        if not c_inside:
            status[b] = 2
            first[b] = wp
            return
        ok_u = _valid(u, lim0, lim1, sin_h0, wide_h0, sin_h1, wide_h1)
        ok_w = _valid(w, lim0, lim1, sin_h0, wide_h0, sin_h1, wide_h1)
        link_u = ok_u
        link_w = ok_w
        if bounded:
            link_u = ok_u and (_link(u, p, sin_s, wide_s)
                               or (two and _link(u, q, sin_s, wide_s)))
            link_w = ok_w and (_link(w, p, sin_s, wide_s)
                               or (two and _link(w, q, sin_s, wide_s)))
        if not (link_u or link_w):
            status[b] = 2 if not (ok_u or ok_w) else 3
            first[b] = wp
            return
        if link_u:
            p, q, two = u, w, link_w
        else:
            p, q, two = w, w, False


@njit(cache=True, nogil=True)
def _serial(lengths, lower, upper, limited, mid, sin_h, wide_h, sin_s, wide_s, bounded,
            points, r2, px_r2, py_r2, i, q0, k, horizon, backward, cos_tol, step_tol, status,
            first):  # pragma: no cover - compiled
    for b in range(q0.shape[0]):
        _item(b, lengths, lower, upper, limited, mid, sin_h, wide_h, sin_s, wide_s,
              bounded, points, r2, px_r2, py_r2, i, q0, k, horizon, backward[b], cos_tol,
              step_tol, status, first)


@njit(cache=True, nogil=True, parallel=True)
def _parallel(lengths, lower, upper, limited, mid, sin_h, wide_h, sin_s, wide_s, bounded,
              points, r2, px_r2, py_r2, i, q0, k, horizon, backward, cos_tol, step_tol, status,
              first):  # pragma: no cover - compiled
    for b in prange(q0.shape[0]):
        _item(b, lengths, lower, upper, limited, mid, sin_h, wide_h, sin_s, wide_s,
              bounded, points, r2, px_r2, py_r2, i, q0, k, horizon, backward[b], cos_tol,
              step_tol, status, first)


def applies(lengths: NDArray[np.float64], lower: NDArray[np.float64],
            upper: NDArray[np.float64], max_step: float, step_tol: float) -> bool:
    """Whether this kernel decides as the angle route: a 3R arm whose every range narrower
    than a turn leaves a gap wider than a step (see the module notes)."""
    if lengths.shape[0] != 3:
        return False
    width = upper - lower
    limited = width < _TWO_PI
    if max_step >= math.pi:
        return True
    gap = _TWO_PI - width[limited] - 2.0 * step_tol
    return bool(np.all(gap > max_step + 2.0 * step_tol))


def _half_angle(h: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    return np.sin(np.minimum(h, math.pi)), h >= 0.5 * math.pi


def _arguments(lengths, lower, upper, max_step, points, i, q0, k, cos_tol, step_tol,
               horizon, backward, status, first):
    lower = np.ascontiguousarray(lower, dtype=np.float64)
    upper = np.ascontiguousarray(upper, dtype=np.float64)
    limited = (upper - lower) < _TWO_PI
    mid = 0.5 * (np.where(limited, lower, 0.0) + np.where(limited, upper, 0.0))
    sin_h, wide_h = _half_angle(np.where(limited, 0.5 * (upper - lower) + step_tol, math.pi))
    s = float(max_step) + float(step_tol)
    pts = np.ascontiguousarray(points, dtype=np.float64)
    r2 = pts[:, 0] * pts[:, 0] + pts[:, 1] * pts[:, 1]
    some = r2 > 0.0
    safe = np.where(some, r2, 1.0)
    return (np.ascontiguousarray(lengths, dtype=np.float64), lower, upper, limited, mid,
            sin_h, wide_h, math.sin(min(s, math.pi)), bool(s >= 0.5 * math.pi),
            bool(max_step < math.pi), pts, r2, np.where(some, pts[:, 0] / safe, 1.0),
            np.where(some, pts[:, 1] / safe, 0.0), int(i),
            np.ascontiguousarray(q0, dtype=np.float64), np.ascontiguousarray(k, dtype=np.intp),
            int(pts.shape[0] if horizon is None else horizon), backward, float(cos_tol),
            float(step_tol), status, first)


def _run(args, B):
    with kernel_threads(B) as parallel:
        (_parallel if parallel else _serial)(*args)


def track_after_lock(lengths: NDArray[np.float64], lower: NDArray[np.float64],
                     upper: NDArray[np.float64], max_step: float, points: NDArray[np.float64],
                     i: int, q0: NDArray[np.float64], k: NDArray[np.intp], cos_tol: float,
                     step_tol: float, horizon: int | None = None
                     ) -> tuple[NDArray[np.int8], NDArray[np.intp]]:
    """Status (0: finishes, 1: out of reach, 2: joint limit, 3: step) and first failed
    waypoint (-1) of each lock ``(q0[b], k[b])`` of joint ``i`` of a 3R arm, as
    :func:`ftdesign._compiled.completion.track_after_lock`; only where :func:`applies`."""
    B = q0.shape[0]
    status = np.zeros(B, dtype=np.int8)
    first = np.full(B, -1, dtype=np.intp)
    _run(_arguments(lengths, lower, upper, max_step, points, i, q0, k, cos_tol, step_tol,
                    horizon, np.zeros(B, dtype=np.bool_), status, first), B)
    return status, first


#: Locks per pilot item, and waypoint buckets, of :func:`can_finish`'s choice of direction.
PILOT_STRIDE = 64
PILOT_BUCKETS = 32


def can_finish(lengths: NDArray[np.float64], lower: NDArray[np.float64],
               upper: NDArray[np.float64], max_step: float, points: NDArray[np.float64],
               i: int, q0: NDArray[np.float64], k: NDArray[np.intp], cos_tol: float,
               step_tol: float) -> NDArray[np.bool_]:
    """Whether each lock ``(q0[b], k[b])`` of joint ``i`` can finish the path: S only, the
    same decisions as :func:`track_after_lock`, each found by the cheaper of two exact walks.

    A forward walk stops at the first waypoint the locked arm cannot reach; a backward walk,
    from the last waypoint towards the lock, keeps the configurations from which the rest
    can be finished and stops where none is left. Both decide S on the same graph (a step
    test is symmetric). Which one stops sooner depends on where along the path the locks
    fail, so a pilot of every ``PILOT_STRIDE``-th lock runs both, and each bucket of lock
    waypoints takes the direction that walked fewer waypoints there.
    """
    B = q0.shape[0]
    K = points.shape[0]
    q0 = np.ascontiguousarray(q0, dtype=np.float64)
    k = np.ascontiguousarray(k, dtype=np.intp)
    bucket = np.minimum(k * PILOT_BUCKETS // max(K - 1, 1), PILOT_BUCKETS - 1)
    pilot = np.arange(0, B, PILOT_STRIDE)
    cost = np.zeros((2, PILOT_BUCKETS))
    for d in (0, 1):
        st = np.zeros(pilot.size, dtype=np.int8)
        ff = np.full(pilot.size, -1, dtype=np.intp)
        _run(_arguments(lengths, lower, upper, max_step, points, i, q0[pilot], k[pilot],
                        cos_tol, step_tol, None, np.full(pilot.size, bool(d)), st, ff),
             pilot.size)
        walked = np.where(st == 0, K - 1 - k[pilot], (ff - k[pilot]) if d == 0 else K - ff)
        np.add.at(cost[d], bucket[pilot], walked)
    backward = (cost[1] < cost[0])[bucket]
    status = np.zeros(B, dtype=np.int8)
    first = np.full(B, -1, dtype=np.intp)
    _run(_arguments(lengths, lower, upper, max_step, points, i, q0, k, cos_tol, step_tol,
                    None, backward, status, first), B)
    return status == 0
