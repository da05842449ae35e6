"""A straightforward reference for the planar failure-tolerant workspace.

Per point and per lock-angle sample, an inverse-kinematics check, written without the
geometric shortcuts of :mod:`ftdesign.ftw.planar` and independently of its kernels. It is
slow (every lock angle of every joint, every sample of the sampled joint) and exists to
check the fast path in the tests and the benchmarks.

- W(A): the last joint sampled at ``samples`` angles over A_n; for each, closed-form
  inverse kinematics of the two links before it (4R: the last two joints sampled).
  An inner estimate.
- T_i(A): ``lock_samples`` lock angles over A_i; for each, the point must be reachable by
  the remaining joints within C (the same sampled inverse kinematics). An outer estimate
  in lambda (and an inner one in the sampled joints).

Examples
--------
>>> W, T = reference_membership([1, 1, 1], [[2.0, 0.0]], lock_samples=90, samples=90,
...                             artificial_limits=np.radians([[-60, 60], [-90, 90], [-90, 90]]))
>>> bool(W[0]), T[:, 0].tolist()
(True, [True, True, True])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...probabilities import probabilities_or_equal, weights_from_probabilities
from ...tolerances import ATOL_FTW_ANGLE
from ..grid import WorkspaceGrid
from ..result import FailureTolerantWorkspace

__all__ = ["reference_ftw", "reference_membership"]

_TOL = 1e-9


def _within(angle: NDArray[np.float64], lo: float, hi: float) -> NDArray[np.bool_]:
    if hi - lo >= 2 * np.pi - ATOL_FTW_ANGLE:
        return np.ones(np.shape(angle), bool)
    # bring the angle to the branch [lo, lo + 2 pi)
    a = lo + np.mod(angle - lo, 2 * np.pi)
    return (a <= hi + _TOL) | (a >= lo + 2 * np.pi - _TOL)


def _ik_two_links(x, y, a, b, heading, lim_first, lim_second):
    """Is (x, y) = a e(heading + t1) + b e(heading + t1 + t2) for t1, t2 in the ranges?"""
    if a == 0 or b == 0:
        length = a + b
        r = np.hypot(x, y)
        on = np.abs(r - length) <= _TOL * max(length, 1.0)
        ang = np.arctan2(y, x) - heading
        if a == 0:  # the second joint's angle adds to the first
            lim = (lim_first[0] + lim_second[0], lim_first[1] + lim_second[1])
        else:
            lim = lim_first
        return on & _within(ang, *lim)
    r2 = x * x + y * y
    cos_elbow = (r2 - a * a - b * b) / (2 * a * b)
    reach = np.abs(cos_elbow) <= 1 + _TOL
    elbow = np.arccos(np.clip(cos_elbow, -1, 1))
    found = np.zeros(np.shape(x), bool)
    for t2 in (elbow, -elbow):
        t1 = np.arctan2(y, x) - np.arctan2(b * np.sin(t2), a + b * np.cos(t2)) - heading
        found |= reach & _within(t2, *lim_second) & _within(t1, *lim_first)
    return found


def _reachable(x, y, lengths, limits, heading, samples):
    """Membership by sampling every joint after the second (in order, last first)."""
    lengths = list(lengths)
    limits = [tuple(v) for v in limits]
    for j in range(len(lengths) - 1, -1, -1):
        if lengths[j] == 0 and len(lengths) > 1:
            # a zero link: its joint angle adds to the next joint's (or nothing follows)
            if j + 1 < len(lengths):
                nxt = limits[j + 1]
                limits[j + 1] = (limits[j][0] + nxt[0], limits[j][1] + nxt[1])
            del lengths[j], limits[j]
    if len(lengths) == 1:
        r = np.hypot(x, y)
        return (np.abs(r - lengths[0]) <= _TOL * max(lengths[0], 1.0)) & _within(
            np.arctan2(y, x) - heading, *limits[0])
    if len(lengths) == 2:
        return _ik_two_links(x, y, lengths[0], lengths[1], heading, limits[0], limits[1])
    lo, hi = limits[-1]
    if hi - lo >= 2 * np.pi - ATOL_FTW_ANGLE:
        ts = np.linspace(-np.pi, np.pi, samples, endpoint=False)
    else:
        ts = np.linspace(lo, hi, samples)
    found = np.zeros(np.shape(x), bool)
    a, b = lengths[-2], lengths[-1]
    for t in ts:
        # the last two links as one rigid link: a e(0) + b e(t) = L e(g) in link n-1's frame
        L = np.hypot(a + b * np.cos(t), b * np.sin(t))
        g = np.arctan2(b * np.sin(t), a + b * np.cos(t))
        lim = list(limits[:-1])
        if lim[-1][1] - lim[-1][0] < 2 * np.pi - ATOL_FTW_ANGLE:
            lim[-1] = (lim[-1][0] + g, lim[-1][1] + g)
        found |= _reachable(x, y, lengths[:-2] + [L], lim, heading, samples)
    return found


def reference_membership(
    lengths: ArrayLike, points: ArrayLike, *, physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None, lock_samples: int = 720, samples: int = 720,
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Membership of ``points`` (shape (k, 2)) in W(A) and in each T_i(A), by the
    straightforward per-point, per-lock-angle check. Limits in radians (``None``: unlimited
    C; A = C)."""
    ln = [float(v) for v in np.asarray(lengths, float).reshape(-1)]
    n = len(ln)
    full = np.tile([-np.pi, np.pi], (n, 1))
    C = full if physical_limits is None else np.asarray(physical_limits, float).reshape(n, 2)
    C = np.where(np.isfinite(C), C, full)
    A = C if artificial_limits is None else np.asarray(artificial_limits, float).reshape(n, 2)
    p = np.asarray(points, float).reshape(-1, 2)
    x, y = p[:, 0], p[:, 1]
    W = _reachable(x, y, ln, A, 0.0, samples)
    T = np.ones((n, p.shape[0]), bool)
    for i in range(n):
        lo, hi = A[i]
        lams = (np.linspace(-np.pi, np.pi, lock_samples, endpoint=False)
                if hi - lo >= 2 * np.pi - ATOL_FTW_ANGLE else np.linspace(lo, hi, lock_samples))
        for lam in lams:
            if i == 0:
                # the rest starts at the tip of link 1, heading lam
                bx, by = ln[0] * np.cos(lam), ln[0] * np.sin(lam)
                T[i] &= _reachable(x - bx, y - by, ln[1:], C[1:], lam, samples)
                continue
            a, b = ln[i - 1], ln[i]
            L = np.hypot(a + b * np.cos(lam), b * np.sin(lam))
            g = np.arctan2(b * np.sin(lam), a + b * np.cos(lam))
            lengths_i = ln[: i - 1] + [L] + ln[i + 1:]
            lim = [tuple(v) for v in C[: i - 1]]
            prev = C[i - 1]
            lim.append(tuple(prev) if prev[1] - prev[0] >= 2 * np.pi - ATOL_FTW_ANGLE
                       else (prev[0] + g, prev[1] + g))
            if i + 1 < n:
                nxt = C[i + 1]
                lim.append(tuple(nxt) if nxt[1] - nxt[0] >= 2 * np.pi - ATOL_FTW_ANGLE
                           else (nxt[0] + lam - g, nxt[1] + lam - g))
                lim += [tuple(v) for v in C[i + 2:]]
            T[i] &= _reachable(x, y, lengths_i, lim, 0.0, samples)
    return W, T


def reference_ftw(
    lengths: ArrayLike, probabilities: ArrayLike | None = None, *,
    physical_limits: ArrayLike | None = None, artificial_limits: ArrayLike | None = None,
    resolution: int = 64, lock_samples: int = 720, samples: int = 720,
) -> FailureTolerantWorkspace:
    """:func:`reference_membership` on the grid of :func:`ftdesign.ftw.planar_ftw`."""
    ln = np.asarray(lengths, float).reshape(-1)
    n = ln.size
    grid = WorkspaceGrid.covering_disc(float(ln.sum()), int(resolution))
    W, T = reference_membership(ln, grid.centers().reshape(-1, 2),
                                physical_limits=physical_limits,
                                artificial_limits=artificial_limits,
                                lock_samples=lock_samples, samples=samples)
    w = weights_from_probabilities(probabilities_or_equal(probabilities, n))
    full = np.tile([-np.inf, np.inf], (n, 1))
    C = full if physical_limits is None else np.asarray(physical_limits, float).reshape(n, 2)
    A = np.tile([-np.pi, np.pi], (n, 1)) if artificial_limits is None else np.asarray(
        artificial_limits, float).reshape(n, 2)
    return FailureTolerantWorkspace.from_masks(
        grid, W.reshape(grid.shape), T.reshape((n, *grid.shape)), w, physical_limits=C,
        artificial_limits=A, lock_samples=lock_samples, link_lengths=ln,
        estimate_direction="two-sided",
        method="reference: per point, per lock angle, inverse kinematics",
    )
