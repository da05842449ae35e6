"""Compiled (numba) loops of :func:`ftdesign.sweep.kernel.point_maxima` (the table of
point maxima) and :func:`ftdesign.sweep.kernel.design_maxima` (only the objectives' maxima,
:func:`objective_loop`).

The arithmetic is that of the numpy route in :mod:`ftdesign.sweep.kernel`, in loops whose
innermost index is the point, so that LLVM can vectorize them. For every manifold sample
only the points it reaches are visited: they form one contiguous run of the radius-sorted
points (found from the ends of the padded band), so no feasibility mask is carried. Each
case keeps a running maximum per point, and a sample is skipped for a block of points and
a case when a Lipschitz bound proves it cannot raise that case's maxima there (see
:func:`maxima_loop`). Compiled without ``fastmath``, so the IEEE semantics (and the
answer, to the last bit) are those of the numpy route.

When at most one failure depends on the elbow branch (every planar 3R), the better branch
of that failure is the better branch of every case, because the weights are non-negative
and sigma_min grows with ``|x x v|`` (or ``det G``) at fixed trace; only that branch is
evaluated, which gives the numpy route's maximum over both branches to the last bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["maxima_loop", "objective_loop", "sample_values_loop"]


@njit(cache=True, nogil=True)
def _feasible_range(r2, lo, hi, la2, rj):  # pragma: no cover - compiled
    """The points ``lo <= i < hi`` of a band that sample ``rj`` reaches (``g^2 >= 0``).

    ``g^2 = l_a^2 rho^2 - h^2`` with ``h = (r^2 - l_a^2 - rho^2) / 2`` is, in floating
    point too, non-decreasing and then non-increasing along radius-sorted points (every
    operation is monotone in its argument), so the reachable points are one contiguous run;
    only its ends are searched.
    """
    while lo < hi:
        h = 0.5 * (r2[lo] - (la2 + rj))
        if la2 * rj - h * h >= 0.0:
            break
        lo += 1
    while hi > lo:
        h = 0.5 * (r2[hi - 1] - (la2 + rj))
        if la2 * rj - h * h >= 0.0:
            break
        hi -= 1
    return lo, hi


@njit(cache=True, nogil=True)
def _max_into(ov, base, size):  # pragma: no cover - compiled
    """``ov[:size] = max(ov, base)`` for a constant ``base``."""
    for i in range(size):
        ov[i] = base if base > ov[i] else ov[i]


@njit(cache=True, nogil=True)
def _max_into_1(ov, base, w, s, size):  # pragma: no cover - compiled
    """``ov = max(ov, base + w s)``, the sum in the order of the numpy route."""
    if w == 1.0 and base == 0.0:
        for i in range(size):
            v = s[i]
            ov[i] = v if v > ov[i] else ov[i]
    else:
        for i in range(size):
            v = base + w * s[i]
            ov[i] = v if v > ov[i] else ov[i]


@njit(cache=True, nogil=True)
def _max_into_2(ov, base, w1, s1, w2, s2, size):  # pragma: no cover - compiled
    """``ov = max(ov, (base + w1 s1) + w2 s2)``."""
    for i in range(size):
        v = (base + w1 * s1[i]) + w2 * s2[i]
        ov[i] = v if v > ov[i] else ov[i]


@njit(cache=True, nogil=True)
def _accumulate(acc, base, wc, sig, row, size):  # pragma: no cover - compiled
    """``acc[:size] = base + sum_f wc[f] sig[row[f], f]`` over the failures with
    ``row[f] >= 0`` (those whose values depend on the point), in the numpy route's order."""
    for i in range(size):
        acc[i] = base
    for f in range(wc.size):
        w = wc[f]
        if w == 0.0 or row[f] < 0:
            continue
        s = sig[row[f], f]
        for i in range(size):
            acc[i] = acc[i] + w * s[i]


@njit(cache=True, nogil=True)
def _linear(rv, al, be, m, tq, a1, a2, sign, both, s0, size):  # pragma: no cover
    """Twice sigma_min when one column besides ``x`` is left: ``s = 2 sqrt(m) |x x v|``;
    ``both`` takes the better branch, ``|u| + |w|``, else the branch of ``sign``."""
    root2 = 2.0 * np.sqrt(m)
    for i in range(size):
        t = m * rv[i] + tq
        u = al[i] * a1
        w = be[i] * a2
        if both:
            s = root2 * (abs(u) + abs(w))
        else:
            s = root2 * abs(u + sign * w)
        d = t - s
        s0[i] = np.sqrt(t + s) - np.sqrt(d if d > 0.0 else 0.0)


@njit(cache=True, nogil=True)
def _quadratic(rv, al, be, m, tq, dq, a1, a2, a3, sign, both, s0, size):  # pragma: no cover
    """Twice sigma_min from ``det G = det Q + m (alpha^2 e1 + 2 s alpha beta e2 +
    beta^2 e3)``; ``both`` takes the better branch (``+ |2 alpha beta e2|``)."""
    for i in range(size):
        t = m * rv[i] + tq
        alpha = al[i]
        beta = be[i]
        common = alpha * alpha * a1 + beta * beta * a3
        cross = 2.0 * alpha * beta * a2
        if both:
            det = dq + m * (common + abs(cross))
        else:
            det = dq + m * (common + sign * cross)
        s = 2.0 * np.sqrt(det if det > 0.0 else 0.0)
        d = t - s
        s0[i] = np.sqrt(t + s) - np.sqrt(d if d > 0.0 else 0.0)


@njit(cache=True, nogil=True)
def _values(rv, size, la2, rj, ij, j, mode, mult, used, one_branch, trQ, detQ, e1, e2, e3,
            al, be, sig):  # pragma: no cover - compiled
    """Twice sigma_min of every used, point-dependent failure at the points ``rv[:size]``
    (squared radii) reached by sample ``j``: ``sig[0, f]`` (branch +1, or the better branch
    when at most one failure depends on the branch) and ``sig[1, f]`` (branch -1)."""
    for i in range(size):
        h = 0.5 * (rv[i] - (la2 + rj))
        g2 = la2 * rj - h * h
        g = np.sqrt(g2 if g2 > 0.0 else 0.0)
        al[i] = 1.0 + h * ij
        be[i] = g * ij
    for f in range(mult.size):
        kind = mode[f]
        if kind == 0 or not used[f]:
            continue
        m = mult[f]
        if kind == 3 or kind == 4:  # LINEAR (_BRANCHLESS)
            # the one branch-dependent failure: with non-negative weights its better branch
            # is the better branch of every case, max(|u+w|, |u-w|) = |u| + |w|
            both = one_branch and kind == 3
            _linear(rv, al, be, m, trQ[f, j], e1[f, j], e2[f, j], 1.0, both, sig[0, f], size)
            if kind == 3 and not one_branch:
                _linear(rv, al, be, m, trQ[f, j], e1[f, j], e2[f, j], -1.0, False, sig[1, f],
                        size)
        else:  # QUADRATIC (_BRANCHLESS): kind 1 (2)
            both = one_branch and kind == 1
            a2 = e2[f, j] if kind == 1 else 0.0
            _quadratic(rv, al, be, m, trQ[f, j], detQ[f, j], e1[f, j], a2, e3[f, j], 1.0, both,
                       sig[0, f], size)
            if kind == 1 and not one_branch:
                _quadratic(rv, al, be, m, trQ[f, j], detQ[f, j], e1[f, j], a2, e3[f, j], -1.0,
                           False, sig[1, f], size)


@njit(cache=True, nogil=True)
def _fixed_base(wc, mode, sig_fixed, j):  # pragma: no cover - compiled
    """A case's terms of the failures that do not depend on the point, summed first as in
    the numpy route (only joint 0 can be such a failure, so the order of the sum is kept)."""
    base = 0.0
    for f in range(wc.size):
        if wc[f] != 0.0 and mode[f] == 0:
            base = base + wc[f] * sig_fixed[f, j]
    return base


@njit(cache=True, nogil=True)
def _case_values(acc0, acc1, base, wc, sig, row0, row1, one_branch,
                 size):  # pragma: no cover - compiled
    """A case's value ``base + sum_f w_f sig_f`` at ``size`` points, into ``acc0`` (the
    better branch)."""
    _accumulate(acc0, base, wc, sig, row0, size)
    if not one_branch:
        _accumulate(acc1, base, wc, sig, row1, size)
        for i in range(size):
            acc0[i] = acc0[i] if acc0[i] > acc1[i] else acc1[i]


@njit(cache=True, nogil=True)
def _sample_order(J, stride):  # pragma: no cover - compiled
    """Every ``stride``-th sample first, then the rest: early samples spread over the
    manifold give good running maxima, which lets later samples be skipped by the bound."""
    order = np.empty(J, dtype=np.int64)
    k = 0
    for j in range(0, J, stride):
        order[k] = j
        k += 1
    for j in range(J):
        if j % stride != 0:
            order[k] = j
            k += 1
    return order


@njit(cache=True, nogil=True)
def _need_where_unbounded(need, bit, bound, m, lip, bm, acc0, acc1, base, wc, sigb, row0,
                          row1, one_branch, nvar, fa, fb, zeros, thr,
                          ub):  # pragma: no cover - compiled
    """``need[t] |= bit`` unless (value at block ``t``'s middle + ``lip * bound[t]``) is at
    most ``bm[t]``, the smallest running maximum of the case in block ``t``, or below
    ``thr``; a bound below ``thr`` (and above ``bm[t]``) raises ``ub[t]`` to it.

    A bound, not an answer: the order of the sum does not matter (a margin covers
    rounding), so one branch-free loop serves every case of at most two terms. The test
    is written out in both loops: as a helper (inlined or not) it doubled the sweep's
    kernel time."""
    if one_branch and nvar <= 2:
        wa = wc[fa] if nvar >= 1 else 0.0
        wb = wc[fb] if nvar == 2 else 0.0
        sa = sigb[0, fa] if nvar >= 1 else zeros
        sb = sigb[0, fb] if nvar == 2 else zeros
        for t in range(m):
            v = base + wa * sa[t] + wb * sb[t] + lip * bound[t] + 1e-12
            if v <= bm[t]:
                continue
            if v < thr:
                ub[t] = v if v > ub[t] else ub[t]
                continue
            need[t] = need[t] | bit
        return
    _case_values(acc0, acc1, base, wc, sigb, row0, row1, one_branch, m)
    for t in range(m):
        v = acc0[t] + lip * bound[t] + 1e-12
        if v <= bm[t]:
            continue
        if v < thr:
            ub[t] = v if v > ub[t] else ub[t]
            continue
        need[t] = need[t] | bit


#: Points per block of the bound that skips a sample for a whole block (see maxima_loop).
BLOCK = 16

#: Every FIRST_PASS-th sample is evaluated at every point it reaches before any is skipped
#: (the running maxima the bounds are compared with); 32 measured about 5% faster than 16
#: and 64 on the paper-resolution sweep.
FIRST_PASS = 32


@njit(cache=True, nogil=True, error_model="numpy")
def maxima_loop(r2, k_lo, k_hi, la, rho2, inv_rho2, mode, mult, sig_fixed, trQ, detQ, e1, e2,
                e3, weights, one_branch, out, prune, thr, ubb):  # pragma: no cover - compiled
    """``out[c, k]``: the largest value of case ``c`` over the samples reaching point ``k``.

    Exact skipping: in the frame of link ``a + 1`` a sample's configurations are the angle
    ``psi`` between link ``a`` and ``V`` (``h = l_a rho cos psi``), and only the ``m_f``
    columns equal to ``x`` move with it, at speed ``l_a``; by Weyl's inequality each
    post-failure sigma_min is ``sqrt(m_f) l_a``-Lipschitz in ``psi``. For a block of
    radius-sorted points inside a sample's reach, the value at the block's middle point
    plus that constant times the largest ``|psi - psi_mid|`` (from ``dpsi/dh = -1/g`` and
    the concavity of ``g``) bounds every value of the block. When the bound does not
    exceed the smallest running maximum of a case in the block, the sample cannot change
    that case's maxima there; the block is evaluated only for the other cases and their
    failures, and skipped when none is left. Maxima are exact, so the answer is the
    one of evaluating every pair, to the last bit, whatever the order of the samples.

    With ``prune``, only the largest value of each case over all points is asked for
    (:func:`objective_loop`): ``thr[c]`` (``(C,)``, written; ``-inf`` without ``prune``)
    keeps the largest value of case ``c`` met so far, and a sample is also skipped for a
    block where its bound is below it. ``out[c, k]`` is then exact at every point where
    the case takes its largest value, and a lower bound elsewhere; ``ubb[c, b]``
    (``(C, max(K // BLOCK, 1))``, written) bounds the values skipped that way in full
    block ``b``, so that ``max(out[c, k], ubb[c, k // BLOCK])`` is at least the exact
    value at every point of a full block.
    """
    K = r2.size
    J = rho2.size
    n = mult.size
    C = weights.shape[0]
    la2 = la * la
    B = BLOCK
    nb = K // B  # full blocks; a last partial block is never skipped
    sig = np.empty((2, n, K))
    al = np.empty(K)
    be = np.empty(K)
    acc0 = np.empty(K)
    acc1 = np.empty(K)
    sigb = np.empty((2, n, max(nb, 1)))
    alb = np.empty(max(nb, 1))
    beb = np.empty(max(nb, 1))
    bound = np.empty(max(nb, 1))
    need = np.zeros(max(nb, 1), dtype=np.int64)
    zeros = np.zeros(max(nb, 1))
    blockmin = np.full((C, max(nb, 1)), -np.inf)
    r2mid = np.empty(max(nb, 1))
    r2edge = np.empty(nb + 1)  # first point of each block, and a point past the last
    hedge = np.empty(nb + 1)
    gedge = np.empty(nb + 1)
    for b in range(nb):
        r2mid[b] = r2[b * B + B // 2]
        r2edge[b] = r2[b * B]
    r2edge[nb] = r2[min(nb * B, K - 1)]
    # which failures are used, which depend on the branch
    used = np.zeros(n, dtype=np.bool_)
    for c in range(C):
        for f in range(n):
            if weights[c, f] != 0.0:
                used[f] = True
    branchy = (mode == 1) | (mode == 3)
    row0 = np.where(mode != 0, 0, -1)  # branch +1 (or the better branch): sig[0]
    row1 = np.where(branchy, 1, row0)  # branch -1: sig[1] where the branch matters
    # per case: the point-dependent failures (up to two take a fused loop) and the
    # Lipschitz constant of its value (twice sigma_min) in psi
    nvar = np.zeros(C, dtype=np.int64)
    fa = np.zeros(C, dtype=np.int64)
    fb = np.zeros(C, dtype=np.int64)
    lip = np.zeros(C)
    for c in range(C):
        for f in range(n):
            if weights[c, f] != 0.0 and mode[f] != 0:
                if nvar[c] == 0:
                    fa[c] = f
                elif nvar[c] == 1:
                    fb[c] = f
                nvar[c] += 1
                lip[c] += weights[c, f] * 2.0 * la * np.sqrt(mult[f])
    out[:, :] = -np.inf
    thr[:] = -np.inf  # without prune it stays so, and no bound is ever below it
    ubb[:, :] = -np.inf
    order = _sample_order(J, FIRST_PASS)
    # cases as bits of a mask (one bit for all of them when there are too many)
    percase = C <= 62
    every = (1 << C) - 1 if percase else 1
    run_used = np.zeros(n, dtype=np.bool_)
    first_pass = (J + FIRST_PASS - 1) // FIRST_PASS
    for jj in range(J):
        j = order[jj]
        rj = rho2[j]
        lo, hi = _feasible_range(r2, k_lo[j], k_hi[j], la2, rj)
        if hi <= lo:
            continue
        ij = inv_rho2[j]
        lr = la2 * rj
        # the full blocks inside [lo, hi) and their bounds (none during the first pass,
        # before every block has running maxima)
        b0 = (lo + B - 1) // B
        b1 = hi // B  # blocks b0 .. b1-1
        m = b1 - b0 if jj >= first_pass else 0
        if m > 0:
            _values(r2mid[b0:b1], m, la2, rj, ij, j, mode, mult, used, one_branch, trQ, detQ,
                    e1, e2, e3, alb, beb, sigb)
            # |psi - psi_mid| <= |h - h_mid| / min g over the interval (g is concave in h);
            # block b lies between the first points of blocks b and b + 1
            for t in range(m + 1):
                h = 0.5 * (r2edge[b0 + t] - (la2 + rj))
                hedge[t] = h
                gedge[t] = np.sqrt(max(lr - h * h, 0.0))
            for t in range(m):
                h_md = alb[t] * rj - rj  # h at the middle point, (alpha - 1) rho^2
                g_md = beb[t] * rj
                ga = gedge[t]
                gb = gedge[t + 1]
                d1 = (h_md - hedge[t]) / (ga if ga < g_md else g_md)
                d2 = (hedge[t + 1] - h_md) / (gb if gb < g_md else g_md)
                bound[t] = (d1 if d1 > d2 else d2) * (1.0 + 1e-6)
                need[t] = 0
            for c in range(C):
                _need_where_unbounded(need, (1 << c) if percase else 1, bound, m, lip[c],
                                      blockmin[c, b0:b1], acc0, acc1,
                                      _fixed_base(weights[c], mode, sig_fixed, j),
                                      weights[c], sigb, row0, row1, one_branch, nvar[c],
                                      fa[c], fb[c], zeros, thr[c], ubb[c, b0:b1])
        # evaluate runs of points with the same cases left to update (partial blocks and
        # blocks without a bound: every case), each for those cases' failures only
        s = lo
        while s < hi:
            t = s // B - b0
            mask = need[t] if (s % B == 0 and 0 <= t < m) else every
            e = min(hi, (s // B + 1) * B)
            if mask == 0:
                s = e
                continue
            while e < hi:
                t = e // B - b0
                if (need[t] if (e % B == 0 and 0 <= t < m) else every) != mask:
                    break
                e = min(hi, (e // B + 1) * B)
            size = e - s
            rv = r2[s:e]
            for f in range(n):
                run_used[f] = False
            for c in range(C):
                if mask == every or (percase and (mask >> c) & 1):
                    for f in range(n):
                        if weights[c, f] != 0.0:
                            run_used[f] = True
            _values(rv, size, la2, rj, ij, j, mode, mult, run_used, one_branch, trQ, detQ, e1,
                    e2, e3, al, be, sig)
            for c in range(C):
                if not (mask == every or (percase and (mask >> c) & 1)):
                    continue
                wc = weights[c]
                base = _fixed_base(wc, mode, sig_fixed, j)
                ov = out[c, s:e]
                if nvar[c] == 0:
                    _max_into(ov, base, size)
                elif one_branch and nvar[c] == 1:
                    _max_into_1(ov, base, wc[fa[c]], sig[0, fa[c]], size)
                elif one_branch and nvar[c] == 2:
                    _max_into_2(ov, base, wc[fa[c]], sig[0, fa[c]], wc[fb[c]], sig[0, fb[c]],
                                size)
                else:
                    _case_values(acc0, acc1, base, wc, sig, row0, row1, one_branch, size)
                    for i in range(size):
                        v = acc0[i]
                        ov[i] = v if v > ov[i] else ov[i]
                if prune:  # the case's largest value so far
                    top = thr[c]
                    for i in range(size):
                        top = ov[i] if ov[i] > top else top
                    thr[c] = top
                # the running minima of the full blocks this run touched
                bm = blockmin[c]
                oc = out[c]
                for b in range(s // B, min((e + B - 1) // B, nb)):
                    low = oc[b * B]
                    for i in range(b * B + 1, b * B + B):
                        low = oc[i] if oc[i] < low else low
                    bm[b] = low
            s = e
    for c in range(C):
        for k in range(K):
            out[c, k] = 0.5 * out[c, k]
        if prune:
            thr[c] = 0.5 * thr[c]
            for b in range(ubb.shape[1]):
                ubb[c, b] = 0.5 * ubb[c, b]


@njit(cache=True, nogil=True, error_model="numpy")
def sample_values_loop(r2, la, rho2, inv_rho2, mode, mult, sig_fixed, trQ, detQ, e1, e2, e3,
                       weights, single, out):  # pragma: no cover - compiled
    """Every case's value at every (point, branch, sample), the numpy route's
    :func:`~ftdesign.sweep.kernel.points_sample_values` to the last bit.

    Both branches are evaluated explicitly (the configuration of a maximum needs its
    branch); ``single[c]`` is the one failure of a case with one non-zero weight (its value
    is that failure's, unweighted, as in the numpy route) or -1. ``out`` has shape
    ``(C, P, 2, J)`` and holds half the sums of twice sigma_min, ``-inf`` out of reach.
    """
    P = r2.size
    J = rho2.size
    n = mult.size
    C = weights.shape[0]
    la2 = la * la
    sig = np.empty((2, n))
    for p in range(P):
        for j in range(J):
            rj = rho2[j]
            h = 0.5 * (r2[p] - (la2 + rj))
            g2 = la2 * rj - h * h
            if not g2 >= 0.0:
                for c in range(C):
                    out[c, p, 0, j] = -np.inf
                    out[c, p, 1, j] = -np.inf
                continue
            g = np.sqrt(g2 if g2 > 0.0 else 0.0)
            alpha = 1.0 + h * inv_rho2[j]
            beta = g * inv_rho2[j]
            for f in range(n):
                kind = mode[f]
                m = mult[f]
                if kind == 0:
                    sig[0, f] = sig_fixed[f, j]
                    sig[1, f] = sig_fixed[f, j]
                    continue
                t = m * r2[p] + trQ[f, j]
                for b in range(2):
                    if kind == 3 or kind == 4:
                        u = alpha * e1[f, j]
                        w = beta * e2[f, j]
                        x = u + w if (b == 0 or kind == 4) else u - w
                        s = (2.0 * np.sqrt(m)) * abs(x)
                    else:
                        common = alpha * alpha * e1[f, j] + beta * beta * e3[f, j]
                        if kind == 2:
                            det = detQ[f, j] + m * common
                        else:
                            cross = 2.0 * alpha * beta * e2[f, j]
                            det = detQ[f, j] + m * (common + cross if b == 0
                                                    else common - cross)
                        s = 2.0 * np.sqrt(det if det > 0.0 else 0.0)
                    d = t - s
                    sig[b, f] = np.sqrt(t + s) - np.sqrt(d if d > 0.0 else 0.0)
            for c in range(C):
                for b in range(2):
                    if single[c] >= 0:
                        v = sig[b, single[c]]
                    else:
                        v = 0.0
                        first = True
                        for f in range(n):
                            w = weights[c, f]
                            if w == 0.0:
                                continue
                            v = w * sig[b, f] if first else v + w * sig[b, f]
                            first = False
                    out[c, p, b, j] = 0.5 * v


@njit(cache=True, nogil=True, error_model="numpy")
def _total(lam, G, k):  # pragma: no cover - compiled
    """``sum_c lam[c] G[c, k]``, summed in the order of
    :func:`ftdesign.sweep.kernel.weighted_total`."""
    t = lam[0] * G[0, k]
    for c in range(1, lam.size):
        t = t + lam[c] * G[c, k]
    return t


@njit(cache=True, nogil=True, error_model="numpy")
def _exact_at(idx, count, r2, r, lo_key, hi_key, la, rho2, inv_rho2, mode, mult, sig_fixed,
              trQ, detQ, e1, e2, e3, weights, one_branch):  # pragma: no cover - compiled
    """:func:`maxima_loop` at the points ``idx[:count]`` (ascending) only: ``(C, count)``.

    A point's maxima do not depend on the other points: the same samples reach it (the
    same test of ``g^2``) and give it the same values."""
    sub = idx[:count]
    r2s = r2[sub]
    rs = r[sub]
    k_lo = np.searchsorted(rs, lo_key)
    k_hi = np.searchsorted(rs, hi_key, side="right")
    C = weights.shape[0]
    G = np.empty((C, count))
    thr = np.empty(C)
    ubb = np.empty((C, max(count // BLOCK, 1)))
    maxima_loop(r2s, k_lo, k_hi, la, rho2, inv_rho2, mode, mult, sig_fixed, trQ, detQ, e1,
                e2, e3, weights, one_branch, G, False, thr, ubb)
    return G


@njit(cache=True, nogil=True, error_model="numpy")
def objective_loop(r2, r, k_lo, k_hi, lo_key, hi_key, la, rho2, inv_rho2, mode, mult,
                   sig_fixed, trQ, detQ, e1, e2, e3, weights, one_branch, lam, any_k, any_v,
                   same_v):  # pragma: no cover - compiled
    """The two objectives' maxima of Section IV without the whole table ``G[c, k]``.

    ``any_k[c]``, ``any_v[c]``: the first point of case ``c``'s largest value and that
    value (``argmax`` and ``max`` of ``G[c]``); ``same_v``: ``G[:, k]`` at the returned
    ``k``, the first point of the largest ``sum_c lam[c] G[c, k]`` over the points every
    case reaches; ``-1`` when none does. The answers are those of the whole table, to
    the bit (``lam >= 0``, and the weights, as in :func:`maxima_loop`).

    One pruned pass (:func:`maxima_loop` with ``prune``) gives each case's largest value
    and, at every point, an upper bound ``U[c, k]`` of ``G[c, k]``. The weighted sum of the
    bounds bounds the sum at every point (rounding is monotone). The point of the largest
    bound is evaluated exactly; its sum ``S`` is reached, so only the points whose bound
    is at least ``S`` can hold the largest sum, and those are evaluated exactly.
    """
    K = r2.size
    C = weights.shape[0]
    B = BLOCK
    nb = K // B
    out = np.empty((C, K))
    thr = np.empty(C)
    ubb = np.empty((C, max(nb, 1)))
    maxima_loop(r2, k_lo, k_hi, la, rho2, inv_rho2, mode, mult, sig_fixed, trQ, detQ, e1,
                e2, e3, weights, one_branch, out, True, thr, ubb)
    for c in range(C):
        best = 0
        for k in range(1, K):
            if out[c, k] > out[c, best]:
                best = k
        any_k[c] = best
        any_v[c] = out[c, best]
    if not any_v[0] > -np.inf:
        return -1
    # upper bounds of every case at every point, and of the weighted sum
    for c in range(C):
        for k in range(nb * B):
            u = ubb[c, k // B]
            out[c, k] = u if u > out[c, k] else out[c, k]
    top = -1
    bound = np.full(K, -np.inf)
    for k in range(K):
        if out[0, k] > -np.inf:  # reached: then every case's bound is finite
            bound[k] = _total(lam, out, k)
            if top < 0 or bound[k] > bound[top]:
                top = k
    idx = np.empty(K, dtype=np.int64)
    idx[0] = top
    G = _exact_at(idx, 1, r2, r, lo_key, hi_key, la, rho2, inv_rho2, mode, mult, sig_fixed,
                  trQ, detQ, e1, e2, e3, weights, one_branch)
    floor = _total(lam, G, 0)
    count = 0
    for k in range(K):
        if bound[k] >= floor:
            idx[count] = k
            count += 1
    G = _exact_at(idx, count, r2, r, lo_key, hi_key, la, rho2, inv_rho2, mode, mult,
                  sig_fixed, trQ, detQ, e1, e2, e3, weights, one_branch)
    best = 0
    value = _total(lam, G, 0)
    for i in range(1, count):
        t = _total(lam, G, i)
        if t > value:
            best = i
            value = t
    for c in range(C):
        same_v[c] = G[c, best]
    return idx[best]
