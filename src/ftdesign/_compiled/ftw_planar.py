"""Compiled (numba) loops of the planar membership tests of :mod:`ftdesign.ftw` (``_chain``).

The arithmetic is that of the numpy route, written out per point (same expressions, same
order, no ``fastmath``), so both routes classify every point alike: they can differ only
where a quantity lies within a rounding error of a tolerance threshold (the math
libraries of numpy and LLVM may differ in the last bit of ``acos`` or ``atan2``). The
tests compare the two routes cell by cell. Imported only when the ``numba`` backend is
requested (the ``fast`` extra).

A chain is packed (``pack_chain`` of the ftw dispatcher, ``ftw._kernels``) as 14 numbers
``[k, bx, by, cos h, sin h, l1, l2, l3, lo1, hi1, lo2, hi2, lo3, hi3]`` plus, for three
links, the boundary circles of the set its links 2-3 reach.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..tolerances import ATOL_FTW_ANGLE, ATOL_FTW_LENGTH
from ._sort import sort_by_key
from ._threads import kernel_threads

TWO_PI = 2.0 * np.pi

__all__ = ["PARALLEL_MIN_POINTS", "and_2r_shared", "and_chains", "arc_points", "or_chains",
           "reach_points"]

#: Below this many points the serial loops are used (starting threads costs more).
PARALLEL_MIN_POINTS = 16384


@njit(cache=True, inline="always")
def _full(lo, hi):  # pragma: no cover - compiled
    return hi - lo >= TWO_PI - ATOL_FTW_ANGLE


@njit(cache=True, inline="always")
def _mod2pi(a):  # pragma: no cover - compiled
    # numpy's np.mod for floats: fmod, then moved to the sign of the divisor
    m = np.fmod(a, TWO_PI)
    if m != 0.0 and m < 0.0:
        m += TWO_PI
    return m


@njit(cache=True, inline="always")
def _in_arc(a, lo, hi):  # pragma: no cover - compiled
    if _full(lo, hi):
        return True
    t = _mod2pi(a - lo)
    return (t <= (hi - lo) + ATOL_FTW_ANGLE) or (t >= TWO_PI - ATOL_FTW_ANGLE)


@njit(cache=True)
def _member_1r(x, y, l1, lo1, hi1):  # pragma: no cover - compiled
    r = math.hypot(x, y)
    if not abs(r - l1) <= ATOL_FTW_LENGTH * l1:
        return False
    return _in_arc(math.atan2(y, x), lo1, hi1)


@njit(cache=True)
def _member_2r(x, y, l1, l2, lo1, hi1, lo2, hi2):  # pragma: no cover - compiled
    d2 = x * x + y * y
    c = (d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if not ((c >= -1.0 - ATOL_FTW_LENGTH) and (c <= 1.0 + ATOL_FTW_LENGTH)):
        return False
    cc = min(max(c, -1.0), 1.0)
    t2 = math.acos(cc)
    s2 = math.sin(t2)
    heading = math.atan2(y, x)
    k = l1 + l2 * cc
    full1 = _full(lo1, hi1)
    full2 = _full(lo2, hi2)
    for sgn in (1.0, -1.0):
        th2 = sgn * t2
        good = True
        if not full2:
            good = _in_arc(th2, lo2, hi2)
        if good and not full1:
            th1 = heading - math.atan2(l2 * sgn * s2, k)
            good = _in_arc(th1, lo1, hi1)
        if good:
            return True
    return False


@njit(cache=True)
def _arc(x, y, bx, by, l2, l3, lo2, hi2, lo3, hi3, circ, nc, lo, hi, erode):
    # pragma: no cover - compiled
    r = math.hypot(x, y)
    if r <= ATOL_FTW_LENGTH * ((l2 + l3) + math.hypot(bx, by)):
        return _member_2r(0.0 - bx, 0.0 - by, l2, l3, lo2, hi2, lo3, hi3)
    phi = math.atan2(y, x)
    full = _full(lo, hi)
    width = TWO_PI if full else hi - lo
    start = phi - (0.0 if full else hi)
    t = np.empty(2 * nc)
    nb = 0
    for j in range(nc):
        cx = circ[j, 0]
        cy = circ[j, 1]
        rho = circ[j, 2]
        dist = math.hypot(cx, cy)
        if not dist > 0.0:
            continue
        cosd = (r * r + dist * dist - rho * rho) / (2.0 * r * dist)
        if not abs(cosd) < 1.0:
            continue
        delta = math.acos(cosd)
        dr = math.atan2(cy, cx)
        t[nb] = _mod2pi(dr + delta - start)
        t[nb + 1] = _mod2pi(dr - delta - start)
        nb += 2
    sort_by_key(t, t, nb)  # the nb breakpoints
    nseg = nb if nb > 0 else 1
    for k in range(nseg):
        if nb == 0:
            a = 0.0
            b = TWO_PI
        else:
            a = t[k]
            b = t[k + 1] if k + 1 < nb else t[0] + TWO_PI
        if not (b - a) > ATOL_FTW_ANGLE:
            continue
        mid = 0.5 * (a + b) + start
        qx = r * math.cos(mid) - bx
        qy = r * math.sin(mid) - by
        member = _member_2r(qx, qy, l2, l3, lo2, hi2, lo3, hi3)
        if full:
            overlap = True
        elif erode:
            overlap = (a < width - ATOL_FTW_ANGLE) or (b > TWO_PI + ATOL_FTW_ANGLE)
        else:
            overlap = (a <= width + ATOL_FTW_ANGLE) or (b >= TWO_PI - ATOL_FTW_ANGLE)
        if erode:
            if overlap and not member:
                return False
        elif overlap and member:
            return True
    return erode


@njit(cache=True)
def _reach(x, y, rec, circ, nc):  # pragma: no cover - compiled
    k = int(rec[0])
    px = x - rec[1]
    py = y - rec[2]
    if rec[4] != 0.0 or rec[3] != 1.0:
        c = rec[3]
        s = rec[4]
        px, py = c * px + s * py, -s * px + c * py
    if k == 0:
        return math.hypot(px, py) <= ATOL_FTW_LENGTH
    if k == 1:
        return _member_1r(px, py, rec[5], rec[8], rec[9])
    if k == 2:
        return _member_2r(px, py, rec[5], rec[6], rec[8], rec[9], rec[10], rec[11])
    return _arc(px, py, rec[5], 0.0, rec[6], rec[7], rec[10], rec[11], rec[12], rec[13],
                circ, nc, rec[8], rec[9], False)


@njit(cache=True)
def _and_one(x, y, recs, circs, ncs, order, half):  # pragma: no cover - compiled
    ok_half = True
    ok = True
    for q in range(order.size):
        s = order[q]
        if not half[s] and not ok:
            continue
        if not _reach(x, y, recs[s], circs[s], ncs[s]):
            ok = False
            if half[s]:
                ok_half = False
                break
    return ok, ok_half


@njit(cache=True)
def _or_one(x, y, recs, circs, ncs):  # pragma: no cover - compiled
    for s in range(recs.shape[0]):
        if _reach(x, y, recs[s], circs[s], ncs[s]):
            return True
    return False


# Each loop over points twice: serial (small inputs; starting threads costs more) and
# parallel. They are separate functions on purpose: numba's cache keys a compiled function
# by its source, so one function compiled both ways would share a cache entry.

@njit(cache=True)
def _reach_points_serial(px, py, rec, circ, nc, out):  # pragma: no cover - compiled
    for j in range(px.size):
        out[j] = _reach(px[j], py[j], rec, circ, nc)


@njit(cache=True, parallel=True)
def _reach_points_parallel(px, py, rec, circ, nc, out):  # pragma: no cover - compiled
    for j in prange(px.size):
        out[j] = _reach(px[j], py[j], rec, circ, nc)


@njit(cache=True)
def _arc_points_serial(px, py, sub, circ, nc, lo, hi, erode, out):  # pragma: no cover
    for j in range(px.size):
        out[j] = _arc(px[j], py[j], sub[1], sub[2], sub[5], sub[6], sub[8], sub[9], sub[10],
                      sub[11], circ, nc, lo, hi, erode)


@njit(cache=True, parallel=True)
def _arc_points_parallel(px, py, sub, circ, nc, lo, hi, erode, out):  # pragma: no cover
    for j in prange(px.size):
        out[j] = _arc(px[j], py[j], sub[1], sub[2], sub[5], sub[6], sub[8], sub[9], sub[10],
                      sub[11], circ, nc, lo, hi, erode)


@njit(cache=True)
def _and_chains_serial(px, py, recs, circs, ncs, order, half, acc, acc_half):
    # pragma: no cover - compiled
    for j in range(px.size):
        acc[j], acc_half[j] = _and_one(px[j], py[j], recs, circs, ncs, order, half)


@njit(cache=True, parallel=True)
def _and_chains_parallel(px, py, recs, circs, ncs, order, half, acc, acc_half):
    # pragma: no cover - compiled
    for j in prange(px.size):
        acc[j], acc_half[j] = _and_one(px[j], py[j], recs, circs, ncs, order, half)


@njit(cache=True)
def _or_chains_serial(px, py, recs, circs, ncs, out):  # pragma: no cover - compiled
    for j in range(px.size):
        out[j] = _or_one(px[j], py[j], recs, circs, ncs)


@njit(cache=True, parallel=True)
def _or_chains_parallel(px, py, recs, circs, ncs, out):  # pragma: no cover - compiled
    for j in prange(px.size):
        out[j] = _or_one(px[j], py[j], recs, circs, ncs)


#: Most arcs a group's feasible set of headings may hold (it is one or two in practice; a
#: group that needs more falls back to the per-point loop).
MAX_ARCS = 32


@njit(cache=True)
def _cut(fa, fw, nf, ca, cw, nc, oa, ow):  # pragma: no cover - compiled
    """Intersect the arcs (fa, fw) [start, width] with the arcs (ca, cw); the result goes to
    (oa, ow). Returns its count, or -1 when it would hold more than MAX_ARCS arcs."""
    no = 0
    for i in range(nf):
        for j in range(nc):
            if fw[i] >= TWO_PI:
                pieces_a0, pieces_w0, n_p = ca[j], cw[j], 1
                pieces_a1, pieces_w1 = 0.0, -1.0
            elif cw[j] >= TWO_PI:
                pieces_a0, pieces_w0, n_p = fa[i], fw[i], 1
                pieces_a1, pieces_w1 = 0.0, -1.0
            else:
                c = fa[i] + _mod2pi(ca[j] - fa[i])
                end = fa[i] + fw[i]
                pieces_a0 = c
                pieces_w0 = min(end, c + cw[j]) - c
                pieces_a1 = fa[i]
                pieces_w1 = min(end, c - TWO_PI + cw[j]) - fa[i]
                n_p = 2
            for q in range(n_p):
                pa = pieces_a0 if q == 0 else pieces_a1
                pw = pieces_w0 if q == 0 else pieces_w1
                if pw < 0.0:
                    continue
                if no >= MAX_ARCS:
                    return -1
                oa[no] = _mod2pi(pa)
                ow[no] = pw
                no += 1
    return no


@njit(cache=True)
def _merge(a, w, n):  # pragma: no cover - compiled
    """Sort the arcs [a, a + w] (a in [0, 2 pi)) by start and merge overlapping ones, in
    place; a full turn becomes the single arc [0, 2 pi]. Returns the new count."""
    if n <= 1:
        return n
    sort_by_key(a, w, n)  # by start
    k = 0
    for i in range(1, n):
        if a[i] <= a[k] + w[k]:
            w[k] = max(w[k], a[i] + w[i] - a[k])
        else:
            k += 1
            a[k] = a[i]
            w[k] = w[i]
    k += 1
    # the last arc may run past 2 pi over the first ones
    while k > 1 and a[k - 1] + w[k - 1] >= a[0] + TWO_PI:
        w[k - 1] = max(w[k - 1], a[0] + TWO_PI + w[0] - a[k - 1])
        for i in range(k - 1):
            a[i] = a[i + 1]
            w[i] = w[i + 1]
        k -= 1
    for i in range(k):
        if w[i] >= TWO_PI:
            a[0] = 0.0
            w[0] = TWO_PI
            return 1
    return k


@njit(cache=True)
def _in_arcs(h, fa, fw, nf):  # pragma: no cover - compiled
    for i in range(nf):
        if fw[i] >= TWO_PI or _mod2pi(h - fa[i]) <= fw[i]:
            return True
    return False


@njit(cache=True)
def _and_2r_group(d2, cells, px, py, two, order, half, acc, acc_half):
    # pragma: no cover - compiled
    """One group of points with the same x*x + y*y, against every two-link chain at the
    origin (rows of ``two``: l1, l2, lo1, hi1, lo2, hi2).

    The elbow (acos, sin) and the offset atan2 depend on the radius only. So per lock angle
    the headings atan2(y, x) for which the group's circle is reachable form at most two
    arcs (one per elbow branch, joint 1's range turned by the offset and widened by the
    range tolerance), and the group keeps their intersection over the lock angles; each
    point then tests its heading once. This is the arithmetic of ``_member_2r`` (a point
    is in when, for every lock angle, its heading lies in one branch's arc), rearranged;
    the two can differ only for a heading within rounding of an arc's end.
    """
    m = cells.size
    fa = np.empty(MAX_ARCS)
    fw = np.empty(MAX_ARCS)
    ha = np.empty(MAX_ARCS)
    hw = np.empty(MAX_ARCS)
    ta = np.empty(MAX_ARCS)
    tw = np.empty(MAX_ARCS)
    ca = np.empty(2)
    cw = np.empty(2)
    fa[0], fw[0], nf = 0.0, TWO_PI, 1
    ha[0], hw[0], nh = 0.0, TWO_PI, 1
    for q in range(order.size):
        s = order[q]
        if nh == 0 or (not half[s] and nf == 0):
            break  # nothing left to lose (the half set contains the full one)
        l1 = two[s, 0]
        l2 = two[s, 1]
        lo1 = two[s, 2]
        hi1 = two[s, 3]
        lo2 = two[s, 4]
        hi2 = two[s, 5]
        cs = (d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        reach = (cs >= -1.0 - ATOL_FTW_LENGTH) and (cs <= 1.0 + ATOL_FTW_LENGTH)
        cc = min(max(cs, -1.0), 1.0)
        t2 = math.acos(cc)
        s2 = math.sin(t2)
        k = l1 + l2 * cc
        full1 = _full(lo1, hi1)
        full2 = _full(lo2, hi2)
        nc = 0
        off_plus = np.nan
        for sgn in (1.0, -1.0):
            if not (reach and (full2 or _in_arc(sgn * t2, lo2, hi2))):
                continue
            if full1:
                ca[0], cw[0], nc = 0.0, TWO_PI, 1
                break
            # atan2 is odd in its first argument, exactly (atan2(-y, x) == -atan2(y, x))
            if np.isnan(off_plus):
                off_plus = math.atan2(l2 * s2, k)
            off = sgn * off_plus
            ca[nc] = lo1 + off - ATOL_FTW_ANGLE
            cw[nc] = (hi1 - lo1) + 2.0 * ATOL_FTW_ANGLE
            nc += 1
        if half[s]:
            nh = _cut(ha, hw, nh, ca, cw, nc, ta, tw)
            if nh < 0:
                return False
            nh = _merge(ta, tw, nh)
            ha[:nh] = ta[:nh]
            hw[:nh] = tw[:nh]
        nf = _cut(fa, fw, nf, ca, cw, nc, ta, tw)
        if nf < 0:
            return False
        nf = _merge(ta, tw, nf)
        fa[:nf] = ta[:nf]
        fw[:nf] = tw[:nf]
    for c in range(m):
        h = math.atan2(py[cells[c]], px[cells[c]])
        acc[cells[c]] = _in_arcs(h, fa, fw, nf)
        acc_half[cells[c]] = _in_arcs(h, ha, hw, nh)
    return True


@njit(cache=True)
def _and_2r_one(d2, cells, px, py, two, order, half, acc, acc_half):
    # pragma: no cover - compiled
    if not _and_2r_group(d2, cells, px, py, two, order, half, acc, acc_half):
        # too many arcs: the per-point loop of _member_2r
        for c in range(cells.size):
            j = cells[c]
            ok = True
            okh = True
            for q in range(order.size):
                s = order[q]
                if not half[s] and not ok:
                    break
                if not _member_2r(px[j], py[j], two[s, 0], two[s, 1], two[s, 2], two[s, 3],
                                  two[s, 4], two[s, 5]):
                    ok = False
                    if half[s]:
                        okh = False
                        break
            acc[j] = ok
            acc_half[j] = okh


@njit(cache=True)
def _and_2r_shared_serial(d2u, starts, cells, px, py, two, order, half, acc, acc_half):
    # pragma: no cover - compiled
    for g in range(d2u.size):
        _and_2r_one(d2u[g], cells[starts[g]:starts[g + 1]], px, py, two, order, half, acc,
                    acc_half)


@njit(cache=True, parallel=True)
def _and_2r_shared_parallel(d2u, starts, cells, px, py, two, order, half, acc, acc_half):
    # pragma: no cover - compiled
    for g in prange(d2u.size):
        _and_2r_one(d2u[g], cells[starts[g]:starts[g + 1]], px, py, two, order, half, acc,
                    acc_half)


def _pick(serial, parallel, doc: str):
    def run(px, *args):
        # threads only where they are safe (not in a worker process forked after its parent
        # started them, not while another thread's kernel holds them): kernel_threads
        with kernel_threads(px.size if px.size >= PARALLEL_MIN_POINTS else 0) as threads:
            return (parallel if threads else serial)(px, *args)

    run.__doc__ = doc
    return run


reach_points = _pick(_reach_points_serial, _reach_points_parallel,
                     "out[j] = point j is in the reach of the packed chain.")
arc_points = _pick(_arc_points_serial, _arc_points_parallel,
                   "Dilation (erode=False) or erosion of the reach of the two-link chain "
                   "``sub`` (packed, base (sub[1], sub[2]), no heading) by the rotations "
                   "[lo, hi].")
and_chains = _pick(_and_chains_serial, _and_chains_parallel,
                   "For every point: is it in the reach of every packed chain (acc), and of "
                   "every chain flagged in ``half`` (acc_half)? Chains are visited in "
                   "``order``, flagged ones first.")
and_2r_shared = _pick(_and_2r_shared_serial, _and_2r_shared_parallel,
                      "``and_chains`` for two-link chains at the origin, points grouped by "
                      "their x*x + y*y (``d2u`` sorted unique values, group g holds "
                      "``cells[starts[g]:starts[g + 1]]``).")
or_chains = _pick(_or_chains_serial, _or_chains_parallel,
                  "out[j] = point j is in the reach of some packed chain.")
