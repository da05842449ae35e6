"""Membership over many points and many chains, by numpy or by the compiled loops.

Each function takes ``backend`` (``"numpy"`` or ``"numba"``, already resolved by
:func:`ftdesign._compiled.resolve_backend`) and gives the same answer either way (see
:mod:`ftdesign._compiled.ftw_planar`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ._chain import (
    Chain,
    _boundary_circles,
    after_first_joint,
    arc_test,
    reach_member,
    simplify,
)

__all__ = ["and_over", "erode_points", "or_over", "pack_chain", "reach_points"]

_MAX_CIRCLES = 6


def pack_chain(chain: Chain) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """A chain of at most three links as the 14 numbers of :mod:`ftdesign._compiled.ftw_planar`,
    the boundary circles of its links 2-3 (three links) and their count."""
    c = simplify(chain)
    if c.k > 3:
        raise ValueError(f"packed chains have at most 3 links, got {c.k}")
    rec = np.zeros(14)
    rec[0] = c.k
    rec[1], rec[2] = c.base
    if c.heading != 0.0:
        rec[3], rec[4] = np.cos(c.heading), np.sin(c.heading)
    else:
        rec[3], rec[4] = 1.0, 0.0
    for j in range(c.k):
        rec[5 + j] = c.lengths[j]
        rec[8 + 2 * j], rec[9 + 2 * j] = c.limits[j]
    if c.k == 0:
        rec[5] = max(sum(chain.lengths), 1.0)
    circ = np.zeros((_MAX_CIRCLES, 3))
    nc = 0
    if c.k == 3:
        cs = _boundary_circles(after_first_joint(c))
        nc = len(cs)
        circ[:nc] = cs
    return rec, circ, nc


def _xy(pts: NDArray[np.float64]):
    p = np.ascontiguousarray(pts, dtype=float).reshape(-1, 2)
    return np.ascontiguousarray(p[:, 0]), np.ascontiguousarray(p[:, 1])


def reach_points(chain: Chain, pts: NDArray[np.float64], backend: str) -> NDArray[np.bool_]:
    """Exact membership in the reach of a chain of at most three links."""
    if backend == "numpy":
        return reach_member(chain, pts)
    from ..._compiled import ftw_planar as _compiled

    x, y = _xy(pts)
    rec, circ, nc = pack_chain(chain)
    out = np.empty(x.size, bool)
    _compiled.reach_points(x, y, rec, circ, nc, out)
    return out


def erode_points(
    sub: Chain, lo: float, hi: float, pts: NDArray[np.float64], backend: str
) -> NDArray[np.bool_]:
    """Erosion of the reach of the two-link chain ``sub`` by the rotations [lo, hi]."""
    if backend == "numpy":
        return arc_test(np.asarray(pts, float).reshape(-1, 2), sub, lo, hi, "erode")
    from ..._compiled import ftw_planar as _compiled

    if sub.k != 2 or min(sub.lengths) <= 0 or sub.heading != 0.0:
        raise ValueError(f"erosion needs a two-link chain of positive lengths, got {sub}")
    x, y = _xy(pts)
    rec, _, _ = pack_chain(sub)
    cs = _boundary_circles(sub)
    circ = np.zeros((_MAX_CIRCLES, 3))
    circ[: len(cs)] = cs
    out = np.empty(x.size, bool)
    _compiled.arc_points(x, y, rec, circ, len(cs), float(lo), float(hi), True, out)
    return out


def _packed(chains: Sequence[Chain]):
    packs = [pack_chain(c) for c in chains]
    recs = np.ascontiguousarray([p[0] for p in packs])
    circs = np.ascontiguousarray([p[1] for p in packs])
    ncs = np.array([p[2] for p in packs], dtype=np.int64)
    return recs, circs, ncs


def _coarse_to_fine(count: int) -> NDArray[np.intp]:
    """0, count-1, then bisection order: failures between samples are found early."""
    order = [0, count - 1] if count > 1 else [0]
    seen = set(order)
    step = count
    while len(order) < count:
        step = max(1, step // 2)
        for k in range(0, count, step):
            if k not in seen:
                seen.add(k)
                order.append(k)
    return np.array(order, dtype=np.intp)


def and_over(
    chains: Sequence[Chain], half: NDArray[np.bool_], pts: NDArray[np.float64], backend: str
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Is each point in the reach of every chain, and of every chain flagged in ``half``?"""
    p = np.asarray(pts, float).reshape(-1, 2)
    half = np.asarray(half, bool)
    if backend == "numpy":
        acc = np.ones(p.shape[0], bool)
        acc_half = np.ones(p.shape[0], bool)
        for s in _coarse_to_fine(len(chains)):
            todo = (acc_half if half[s] else acc).copy()
            if not todo.any():
                continue
            m = reach_member(chains[s], p[todo])
            if half[s]:
                sub = acc_half[todo]
                acc_half[todo] = sub & m
            sub = acc[todo]
            acc[todo] = sub & m
        return acc & acc_half, acc_half
    from ..._compiled import ftw_planar as _compiled

    x, y = _xy(p)
    recs, circs, ncs = _packed(chains)
    ctf = _coarse_to_fine(len(chains))
    order = np.concatenate([ctf[half[ctf]], ctf[~half[ctf]]]).astype(np.int64)
    acc = np.empty(x.size, bool)
    acc_half = np.empty(x.size, bool)
    at_origin = (np.all(recs[:, 0] == 2) and not np.any(recs[:, 1:3]) and np.all(recs[:, 3] == 1)
                 and not np.any(recs[:, 4]))
    if at_origin and x.size:
        # two links at the origin (joint 2 or 3 of a 3R locked): points on one circle share
        # the elbow, so they are grouped by x*x + y*y (the kernel's own radius)
        d2 = x * x + y * y
        d2u, inverse = np.unique(d2, return_inverse=True)
        cells = np.argsort(inverse, kind="stable").astype(np.int64)
        starts = np.searchsorted(inverse[cells], np.arange(d2u.size + 1)).astype(np.int64)
        two = np.ascontiguousarray(recs[:, [5, 6, 8, 9, 10, 11]])
        _compiled.and_2r_shared(d2u, starts, cells, x, y, two, order, half, acc, acc_half)
        return acc, acc_half
    _compiled.and_chains(x, y, recs, circs, ncs, order, half, acc, acc_half)
    return acc, acc_half


def or_over(chains: Sequence[Chain], pts: NDArray[np.float64], backend: str) -> NDArray[np.bool_]:
    """Is each point in the reach of some chain?"""
    p = np.asarray(pts, float).reshape(-1, 2)
    if backend == "numpy":
        out = np.zeros(p.shape[0], bool)
        for c in chains:
            todo = ~out
            if not todo.any():
                break
            out[todo] = reach_member(c, p[todo])
        return out
    from ..._compiled import ftw_planar as _compiled

    x, y = _xy(p)
    recs, circs, ncs = _packed(chains)
    out = np.empty(x.size, bool)
    _compiled.or_chains(x, y, recs, circs, ncs, out)
    return out
