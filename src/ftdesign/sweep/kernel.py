"""Vectorized evaluation of the Section IV components along self-motion manifolds.

For one design, a set of end-effector points and the samples of
:mod:`ftdesign.sweep.manifold`, :func:`point_maxima` returns, for every failure case and
every point, the largest value of the case's component over the manifold samples that
reach the point. The work is a grid (point x sample x elbow branch) evaluated in blocks:

- with ``x = alpha V + s beta V_perp`` (``alpha = 1 + h / rho^2``, ``beta = g / rho^2``),
  the Gram matrix left after joint ``f`` fails is ``m_f x x^T + Q_f``, where ``m_f`` counts
  the remaining columns equal to ``x`` and ``Q_f = sum_{i > a, i != f} V_i V_i^T`` depends
  on the sample only; its trace is ``m_f r^2 + tr Q_f`` and its determinant
  ``det Q_f + m_f (alpha^2 e1 + 2 s alpha beta e2 + beta^2 e3)`` with ``e1 = V^T P V``,
  ``e2 = V^T P V_perp``, ``e3 = V_perp^T P V_perp``, ``P = adj Q_f``, all per sample.
  sigma_min then has the closed form of :func:`ftdesign.sweep.planar.sigma_min_from_gram`;
  no SVD is taken. When ``e2`` vanishes for every sample the value does not depend on the
  branch and is computed once (for the planar 3R: joint 3 failing).
- samples are sorted by ``rho``; a point at radius ``r`` is reachable exactly by the samples
  with ``|r - l_a| <= rho <= r + l_a``, so each block of radius-sorted points only visits
  the contiguous band of samples that can reach one of them (exact: the others are
  infeasible).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import load_kernels, resolve_backend
from ..tolerances import ATOL_JOINT_LIMIT, RTOL_BRANCHLESS, RTOL_REACH_PAD
from .cases import FailureCases
from .manifold import ManifoldSamples, configurations_from_samples

__all__ = ["point_maxima", "design_maxima", "DesignMaxima", "weighted_total",
           "sample_values", "points_sample_values", "one_link_reach", "BLOCK_ELEMENTS"]

#: How sigma_min after a failure is computed from the sample constants: a constant of the
#: sample (no column equals x), a quadratic form for det G, or (one column left besides
#: x) the linear cross product x x v; each with or without dependence on the branch.
FIXED, QUADRATIC, QUADRATIC_BRANCHLESS, LINEAR, LINEAR_BRANCHLESS = range(5)

#: Points x samples evaluated at once; bounds the working memory of a block to a few MB.
BLOCK_ELEMENTS = 1 << 15


class _Prepared:
    """Per-sample constants of the Gram route, shared by all points of a design."""

    def __init__(self, ms: ManifoldSamples):
        a, n = ms.first, ms.n
        self.la = float(ms.link_lengths[a])
        V = ms.columns[:, 0]
        self.rho2 = ms.rho2
        self.inv_rho2 = 1.0 / ms.rho2
        self.rho = np.sqrt(ms.rho2)
        Vp = np.stack([-V[:, 1], V[:, 0]], -1)
        outer = np.einsum("jia,jib->jiab", ms.columns, ms.columns)  # (J, n-a-1, 2, 2)
        total = outer.sum(axis=1)
        self.failures = []
        cols = n - a - 1  # columns V_i that are not x
        for f in range(n):
            if f <= a:
                m = a  # a + 1 columns equal x, one of them removed
                Q = total
                left = list(range(cols))
            else:
                m = a + 1
                Q = total - outer[:, f - a - 1]
                left = [i for i in range(cols) if i != f - a - 1]
            trQ = Q[:, 0, 0] + Q[:, 1, 1]
            if m > 0 and len(left) == 1:
                # rank-one Q = v v^T: det G = m (x x v)^2, linear in (alpha, s beta)
                v = ms.columns[:, left[0]]
                c1 = V[:, 0] * v[:, 1] - V[:, 1] * v[:, 0]
                c2 = Vp[:, 0] * v[:, 1] - Vp[:, 1] * v[:, 0]
                branchless = bool(np.all(c1 == 0.0) or np.all(c2 == 0.0))
                self.failures.append((LINEAR_BRANCHLESS if branchless else LINEAR, m, trQ,
                                      np.zeros_like(trQ), c1, c2, np.zeros_like(trQ)))
                continue
            detQ = Q[:, 0, 0] * Q[:, 1, 1] - Q[:, 0, 1] ** 2
            if m == 0:
                self.failures.append((FIXED, m, trQ, detQ, detQ, detQ, detQ))
                continue
            P = np.stack([np.stack([Q[:, 1, 1], -Q[:, 0, 1]], -1),
                          np.stack([-Q[:, 0, 1], Q[:, 0, 0]], -1)], -2)
            e1 = np.einsum("ja,jab,jb->j", V, P, V)
            e2 = np.einsum("ja,jab,jb->j", V, P, Vp)
            e3 = np.einsum("ja,jab,jb->j", Vp, P, Vp)
            scale = np.abs(e1).max(initial=0.0) + np.abs(e3).max(initial=0.0)
            branchless = bool(np.all(np.abs(e2) <= RTOL_BRANCHLESS * max(scale, 1e-300)))
            self.failures.append((QUADRATIC_BRANCHLESS if branchless else QUADRATIC, m, trQ,
                                  detQ, e1, e2, e3))

    def stacked(self):
        """The per-failure constants as (n, J) arrays for the compiled loops (cached)."""
        if getattr(self, "_stacked", None) is not None:
            return self._stacked
        fs = self.failures
        mode = np.array([f[0] for f in fs], dtype=np.int64)
        mult = np.array([f[1] for f in fs], dtype=np.int64)
        fixed = np.stack([_sigma2(f[2], f[3]) if f[0] == FIXED else np.zeros_like(f[2])
                          for f in fs])
        arrays = [np.ascontiguousarray(np.stack([f[i] for f in fs])) for i in range(2, 7)]
        self._stacked = (mode, mult, fixed, arrays)
        return self._stacked


def _radius2(points: NDArray) -> NDArray:
    """Squared radius ``x^2 + y^2``, computed the same way everywhere (feasibility at the
    boundary of a manifold must not depend on how the radius was rounded)."""
    return points[..., 0] * points[..., 0] + points[..., 1] * points[..., 1]


def _sigma2(t, det):
    """Twice sigma_min from trace and determinant of a 2x2 Gram (see planar.py)."""
    return _sigma2_from_s(t, 2.0 * np.sqrt(np.maximum(det, 0.0)))


def _sigma2_from_s(t, s):
    """Twice sigma_min from the trace and ``s = 2 sqrt(det)`` (``s = 2 |a x b|``)."""
    return np.sqrt(t + s) - np.sqrt(np.maximum(t - s, 0.0))


def _block_values(prep: _Prepared, r2: NDArray, sl: slice):
    """sigma_min of every failure (times 2) on the block (branch, point, sample)."""
    rho2 = prep.rho2[sl]
    la = prep.la
    h = 0.5 * (r2[:, None] - (la * la + rho2))
    g2 = (la * la) * rho2 - h * h
    feasible = g2 >= 0.0
    g = np.sqrt(np.maximum(g2, 0.0))
    inv = prep.inv_rho2[sl]
    alpha = 1.0 + h * inv
    beta = g * inv
    aa, bb, ab2 = alpha * alpha, beta * beta, 2.0 * alpha * beta
    sig = []
    for mode, m, trQ, detQ, e1, e2, e3 in prep.failures:
        if mode == FIXED:
            sig.append(np.broadcast_to(_sigma2(trQ[sl], detQ[sl]), (1, 1, rho2.size)))
            continue
        t = m * r2[:, None] + trQ[sl]
        if mode in (LINEAR, LINEAR_BRANCHLESS):
            u, w = alpha * e1[sl], beta * e2[sl]
            root = np.sqrt(m)
            if mode == LINEAR_BRANCHLESS:
                sig.append(_sigma2_from_s(t, (2.0 * root) * np.abs(u + w))[None])
            else:
                s = (2.0 * root) * np.abs(np.stack([u + w, u - w]))
                sig.append(_sigma2_from_s(t[None], s))
            continue
        common = aa * e1[sl] + bb * e3[sl]
        if mode == QUADRATIC_BRANCHLESS:
            sig.append(_sigma2(t, detQ[sl] + m * common)[None])
        else:
            cross = ab2 * e2[sl]
            det = detQ[sl] + m * np.stack([common + cross, common - cross])
            sig.append(_sigma2(t[None], det))
    return sig, feasible


def _components(sig, cases: FailureCases):
    out = []
    for w, single in zip(cases.weights, cases.single_joint(), strict=True):
        if single is not None:
            out.append(sig[single])
            continue
        acc = None
        for f in np.flatnonzero(w):
            term = w[f] * sig[f]
            acc = term if acc is None else acc + term
        out.append(acc)
    return out


def _limits_mask(ms: ManifoldSamples, pts: NDArray, sl: slice, limits: NDArray):
    """Feasibility of joints 1 and a+2 (1-based) under the limits, shape (2, K, J)."""
    j = np.arange(sl.start, sl.stop)
    K, J = len(pts), j.size
    ok = np.ones((2, K, J), dtype=bool)
    for b in (0, 1):
        q = configurations_from_samples(ms, pts[:, None, :], j[None, :], np.full((K, J), b))
        inside = (np.mod(q - limits[:, 0], 2 * np.pi)
                  <= (limits[:, 1] - limits[:, 0]) + ATOL_JOINT_LIMIT)
        ok[b] = np.all(inside, axis=-1) & np.all(np.isfinite(q), axis=-1)
    return ok


def one_link_reach(ms: ManifoldSamples, points: ArrayLike, limits: ArrayLike) -> NDArray[np.bool_]:
    """Which points a design with one link (``ms.degenerate``) reaches under joint limits.

    Joints ``1 .. a + 1`` turn that link (link ``a + 1``, 1-based) and the others turn
    links of length zero, so the link's direction is the sum of the first ``a + 1`` joint
    angles: a point of its circle is reached when its polar angle lies in the sum of their
    ranges.

    Parameters
    ----------
    ms : ManifoldSamples
        Of a design with one link (``ms.degenerate``).
    points : array_like, shape (K, 2)
        Points on the link's circle.
    limits : array_like, shape (n, 2)
        Joint limits in radians.

    Returns
    -------
    ndarray of bool, shape (K,)

    Examples
    --------
    >>> from ftdesign.sweep.manifold import manifold_samples
    >>> ms = manifold_samples([1.0, 0.0, 0.0], samples=36)
    >>> one_link_reach(ms, [[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]])
    array([ True, False])
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    turning = np.asarray(limits, dtype=float)[: ms.first + 1]
    width = min(float(np.sum(turning[:, 1] - turning[:, 0])), 2 * np.pi)
    direction = np.arctan2(pts[:, 1], pts[:, 0])
    return (np.mod(direction - float(np.sum(turning[:, 0])), 2 * np.pi)
            <= width + ATOL_JOINT_LIMIT)


def _masked_components(prep: _Prepared, ms: ManifoldSamples, pts: NDArray, r2: NDArray,
                       sl: slice, cases: FailureCases, limits: NDArray | None):
    """Each case's component (times 2) on the block (branch, point, sample) of the points
    ``pts`` (squared radii ``r2``) and the samples ``sl``, one case at a time; ``-inf``
    where the sample does not reach the point or leaves the joint limits."""
    sig, feasible = _block_values(prep, r2, sl)
    mask = feasible[None]
    if limits is not None:
        mask = mask & _limits_mask(ms, pts, sl, limits)
    for comp in _components(sig, cases):
        yield np.where(mask, comp, -np.inf)


def _prepared(ms: ManifoldSamples) -> _Prepared:
    """The per-sample constants of ``ms``, computed once and cached on it."""
    prep = getattr(ms, "_prepared_cache", None)
    if prep is None:
        prep = _Prepared(ms)
        object.__setattr__(ms, "_prepared_cache", prep)
    return prep


def _distinct_samples(rho2: NDArray, *constants: NDArray) -> NDArray[np.intp] | None:
    """The first of each group of samples whose constants are equal to the bit, or ``None``
    when the samples' distances differ (then no two samples are the same).

    A zero last link (or second link) makes every sample the same arm, up to rounding; its
    360 samples are then a handful of distinct ones. The largest value over a group is the
    value of any of its members, so the maxima are those of all samples, to the bit.
    """
    if rho2.size < 2 or rho2[0] != rho2[-1]:
        return None
    rows = np.ascontiguousarray(np.column_stack([rho2, *(c.T for c in constants)]))
    keys = rows.view(np.dtype((np.void, rows.itemsize * rows.shape[1]))).ravel()
    first = np.sort(np.unique(keys, return_index=True)[1])
    return first if first.size < rho2.size else None


class _LoopArguments(NamedTuple):
    """What the compiled loops take of one design and its radius-sorted points."""

    k_lo: NDArray[np.intp]
    k_hi: NDArray[np.intp]
    lo_key: NDArray[np.float64]  # the radii bounding each sample's reach, padded
    hi_key: NDArray[np.float64]
    samples: tuple  # la, rho2, inv_rho2, mode, mult, fixed, trQ, detQ, e1, e2, e3
    weights: NDArray[np.float64]
    one_branch: bool


def _loop_arguments(prep: _Prepared, r2: NDArray, r: NDArray,
                    cases: FailureCases) -> _LoopArguments:
    """The samples' constants (equal samples once) and each sample's band of points."""
    mode, mult, fixed, (trQ, detQ, e1, e2, e3) = prep.stacked()
    rho, rho2, inv_rho2 = prep.rho, prep.rho2, prep.inv_rho2
    keep = _distinct_samples(rho2, fixed, trQ, detQ, e1, e2, e3)
    if keep is not None:
        rho, rho2, inv_rho2 = rho[keep], rho2[keep], inv_rho2[keep]
        fixed, trQ, detQ, e1, e2, e3 = (np.ascontiguousarray(x[:, keep])
                                        for x in (fixed, trQ, detQ, e1, e2, e3))
    pad = RTOL_REACH_PAD * (prep.la + prep.rho[0])
    lo_key = np.abs(prep.la - rho) - pad
    hi_key = prep.la + rho + pad
    k_lo = np.searchsorted(r, lo_key, side="left")
    k_hi = np.searchsorted(r, hi_key, side="right")
    one_branch = int(np.sum((mode == QUADRATIC) | (mode == LINEAR))) <= 1
    return _LoopArguments(k_lo, k_hi, lo_key, hi_key,
                          (prep.la, rho2, inv_rho2, mode, mult, fixed, trQ, detQ, e1, e2, e3),
                          np.ascontiguousarray(cases.weights), one_branch)


def weighted_total(lam: NDArray[np.float64], G: NDArray[np.float64]) -> NDArray[np.float64]:
    """``sum_c lam[c] G[c]``, summed case by case in order (one rounding order for every
    route, so that they agree to the bit).

    Parameters
    ----------
    lam : ndarray, shape (c,)
    G : ndarray, shape (c, ...)

    Examples
    --------
    >>> float(weighted_total(np.array([1.0, 2.0]), np.array([0.5, 0.25])))
    1.0
    """
    total = lam[0] * G[0]
    for c in range(1, len(lam)):
        total = total + lam[c] * G[c]
    return total


class DesignMaxima(NamedTuple):
    """The largest values of Section IV's two objectives over one design's points.

    ``same_*``: the first point of the largest ``sum_c lambda_c G[c, k]`` over the points
    every case reaches, and ``G[:, k]`` there; ``any_*``: per case, the first point of its
    largest value and that value.
    """

    same_point: int
    same_values: NDArray[np.float64]  # (c,)
    any_points: NDArray[np.intp]  # (c,)
    any_values: NDArray[np.float64]  # (c,)


def design_maxima(ms: ManifoldSamples, points: ArrayLike, cases: FailureCases, *,
                  limits: ArrayLike | None = None,
                  backend: str = "auto") -> DesignMaxima | None:
    """The maxima of both objectives, as :func:`point_maxima`'s table gives them.

    The compiled route finds them without the whole table (see
    :func:`ftdesign._compiled.sweep.objective_loop`), to the bit; the numpy route (and any
    route under limits) reduces the table.

    Parameters
    ----------
    ms, points, cases, limits, backend
        As for :func:`point_maxima`.

    Returns
    -------
    DesignMaxima or None
        ``None`` when no point is reached by every case.

    Examples
    --------
    >>> from ftdesign.sweep.cases import eq30_cases
    >>> from ftdesign.sweep.manifold import manifold_samples
    >>> from ftdesign.sweep.planar import workspace_points
    >>> ms = manifold_samples([0.3, 0.3, 0.4], samples=90)
    >>> m = design_maxima(ms, workspace_points([0.3, 0.3, 0.4], 200), eq30_cases(3))
    >>> m.same_values.shape, m.any_points.shape
    ((4,), (4,))
    """
    pts = np.asarray(points, dtype=float)
    K, C = len(pts), len(cases)
    lam = np.asarray(cases.case_weights, dtype=float)
    compiled = (limits is None and not ms.degenerate and len(ms) > 0 and K > 0
                and bool(np.all(lam >= 0.0))
                and resolve_backend(backend, batch=K * len(ms)) == "numba")
    if not compiled:
        G = point_maxima(ms, pts, cases, limits=limits, backend=backend)
        reachable = np.all(np.isfinite(G), axis=0)
        if not np.any(reachable):
            return None
        total = np.where(reachable, weighted_total(lam, np.where(reachable, G, 0.0)),
                         -np.inf)
        k = int(np.argmax(total))
        ks = np.array([int(np.argmax(G[c])) for c in range(C)], dtype=np.intp)
        return DesignMaxima(k, G[:, k].copy(), ks, G[np.arange(C), ks])
    r2 = _radius2(pts)
    r = np.sqrt(r2)
    if np.any(np.diff(r2) < 0):
        raise ValueError("points must be sorted by increasing radius")
    a = _loop_arguments(_prepared(ms), r2, r, cases)
    any_k = np.empty(C, dtype=np.int64)
    any_v = np.empty(C)
    same_v = np.empty(C)
    k = load_kernels("sweep").objective_loop(
        r2, r, a.k_lo, a.k_hi, a.lo_key, a.hi_key, *a.samples, a.weights, a.one_branch,
        lam, any_k, any_v, same_v)
    if k < 0:
        return None
    return DesignMaxima(int(k), same_v, any_k.astype(np.intp), any_v)


def point_maxima(
    ms: ManifoldSamples,
    points: ArrayLike,
    cases: FailureCases,
    *,
    limits: ArrayLike | None = None,
    backend: str = "auto",
) -> NDArray[np.float64]:
    """Best value of each case's component over the manifold samples reaching each point.

    Parameters
    ----------
    ms : ManifoldSamples
        Samples of one design (built with ``mirror=False`` when ``limits`` is given).
    points : array_like, shape (K, 2)
        End-effector points sorted by increasing radius. Without limits only the radius
        is used.
    cases : FailureCases
    limits : array_like, shape (n, 2), optional
        Joint limits in radians (joint angles relative, wrapped); configurations outside
        them are skipped.
    backend : {"auto", "numba", "numpy"}
        Resolved by :func:`ftdesign._compiled.resolve_backend`, with one Jacobian per
        (point, sample) pair as the batch; the numpy route is used whenever limits are
        given. Both routes give the same values to the last bit.

    Returns
    -------
    ndarray, shape (c, K)
        ``-inf`` where no sample reaches the point.

    Examples
    --------
    >>> from ftdesign.sweep.cases import eq30_cases
    >>> from ftdesign.sweep.manifold import manifold_samples
    >>> ms = manifold_samples([1 / 3, 1 / 3, 1 / 3], samples=360)
    >>> point_maxima(ms, [[0.5, 0.0]], eq30_cases(3)).shape
    (4, 1)
    """
    pts = np.asarray(points, dtype=float)
    K = len(pts)
    C = len(cases)
    out = np.full((C, K), -np.inf)
    lim = None if limits is None else np.asarray(limits, dtype=float)
    if ms.degenerate:  # one link: every post-failure sigma_min is zero where it reaches
        out[:] = 0.0 if lim is None else np.where(one_link_reach(ms, pts, lim), 0.0, -np.inf)
        return out
    if len(ms) == 0:
        return out
    prep = _prepared(ms)
    r2 = _radius2(pts)
    r = np.sqrt(r2)
    if np.any(np.diff(r2) < 0):
        raise ValueError("points must be sorted by increasing radius")
    if lim is None and resolve_backend(backend, batch=K * len(ms)) == "numba":
        kernels = load_kernels("sweep")
        a = _loop_arguments(prep, r2, r, cases)
        kernels.maxima_loop(r2, a.k_lo, a.k_hi, *a.samples, a.weights, a.one_branch, out,
                            False, np.empty(C), np.empty((C, max(K // kernels.BLOCK, 1))))
        return out
    la = prep.la
    neg_rho = -prep.rho  # ascending, for searchsorted
    J = len(ms)
    kb = max(8, min(K, BLOCK_ELEMENTS // max(J, 1)))
    slack = RTOL_REACH_PAD * (la + prep.rho[0])
    for k0 in range(0, K, kb):
        k1 = min(K, k0 + kb)
        lo_r, hi_r = r[k0], r[k1 - 1]
        rho_hi = hi_r + la + slack
        rho_lo = 0.0 if lo_r <= la <= hi_r else min(abs(lo_r - la), abs(hi_r - la))
        rho_lo = max(rho_lo - slack, 0.0)
        j0 = int(np.searchsorted(neg_rho, -rho_hi, side="left"))
        j1 = int(np.searchsorted(neg_rho, -rho_lo, side="right"))
        if j1 <= j0:
            continue
        block = _masked_components(prep, ms, pts[k0:k1], r2[k0:k1], slice(j0, j1), cases, lim)
        for c, vals in enumerate(block):
            out[c, k0:k1] = 0.5 * vals.max(axis=(0, 2))
    return out


def sample_values(
    ms: ManifoldSamples,
    point: ArrayLike,
    cases: FailureCases,
    *,
    limits: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """Every case's component at every (branch, sample) reaching one point.

    The same arithmetic as :func:`point_maxima`, kept per sample so that the maximizing
    configuration can be recovered.

    Returns
    -------
    ndarray, shape (c, 2, J)
        ``-inf`` where the sample does not reach the point (or violates the limits).

    Examples
    --------
    >>> from ftdesign.sweep.cases import eq30_cases
    >>> from ftdesign.sweep.manifold import manifold_samples
    >>> ms = manifold_samples([1 / 3, 1 / 3, 1 / 3], samples=36)
    >>> sample_values(ms, [0.5, 0.0], eq30_cases(3)).shape
    (4, 2, 18)
    """
    pts = np.asarray(point, dtype=float).reshape(1, 2)
    return points_sample_values(ms, pts, cases, limits=limits)[:, 0]


def points_sample_values(ms: ManifoldSamples, points: ArrayLike, cases: FailureCases, *,
                         limits: ArrayLike | None = None,
                         backend: str = "auto") -> NDArray[np.float64]:
    """:func:`sample_values` of several points at once (elementwise the same numbers).

    Parameters
    ----------
    points : array_like, shape (P, 2)
    backend : {"auto", "numba", "numpy"}
        The compiled loop gives the numpy route's values to the last bit (without limits).

    Returns
    -------
    ndarray, shape (c, P, 2, J)
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    C, P, J = len(cases), len(pts), len(ms)
    if ms.degenerate or J == 0:
        return np.full((C, P, 2, J), 0.0 if ms.degenerate else -np.inf)
    prep = _prepared(ms)
    r2 = _radius2(pts)
    if limits is None and resolve_backend(backend, batch=P * J) == "numba":
        sample_values_loop = load_kernels("sweep").sample_values_loop

        mode, mult, fixed, (trQ, detQ, e1, e2, e3) = prep.stacked()
        single = np.array([-1 if s is None else s for s in cases.single_joint()],
                          dtype=np.int64)
        out = np.empty((C, P, 2, J))
        sample_values_loop(r2, prep.la, prep.rho2, prep.inv_rho2, mode, mult, fixed, trQ,
                           detQ, e1, e2, e3, np.ascontiguousarray(cases.weights), single, out)
        return out
    lim = None if limits is None else np.asarray(limits, dtype=float)
    out = np.empty((C, 2, P, J))
    for c, vals in enumerate(_masked_components(prep, ms, pts, r2, slice(0, J), cases, lim)):
        out[c] = 0.5 * np.broadcast_to(vals, (2, P, J))
    return out.transpose(0, 2, 1, 3)
