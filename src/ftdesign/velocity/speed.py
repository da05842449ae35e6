"""The guaranteed speed after a failure: the largest ball about the origin in a velocity
polytope, batched over stacks of Jacobians.

After the joints of a failure set ``S`` lock, the end effector can move with the velocities
of the zonotope ``P_S = {J_{-S} qdot : qdot_min <= qdot <= qdot_max}`` (the limits of the
remaining joints). With centre ``c = J_{-S} (qdot_max + qdot_min) / 2``, half-widths
``h = (qdot_max - qdot_min) / 2`` and generators ``g_j = h_j J_j``, the support function of
``P_S`` in a unit direction ``u`` is

    h_P(u) = u . c + sum_{j not in S} |u . g_j|
           = sum_{j not in S} max(u . J_j qdot_max,j, u . J_j qdot_min,j).

Because ``qdot_min <= 0 <= qdot_max``, the origin lies in ``P_S``, and the radius of the
largest ball about the origin inside ``P_S`` (the *guaranteed speed*, reachable in every
direction) is the least support over unit directions, attained at a facet normal
(hyperplane shifting, after Gouttefarde and Krut 2010). The facet normals of a zonotope are
the unit normals of the hyperplanes spanned by ``m - 1`` of its generators, taken with both
signs. They are computed once for all ``(m - 1)``-subsets of the ``n`` columns
(:mod:`ftdesign.velocity._normals`) and shared by every failure set that leaves the subset
intact, so a failure costs one small matrix product. When ``n - k = m`` the remaining
columns form a square matrix ``M`` and the normals are the rows of ``M^{-1}``: then
``r = min_l min(qdot_max,l, -qdot_min,l) / ||row_l(M^{-1})||``.

``r = 0`` when the remaining columns lose rank (in particular when ``n - k < m``): a value
below ``RTOL_SPEED_ZERO`` times the polytope's extent is reported as exactly 0.

The *limiting direction* is the unit ``u`` of the minimizing facet, so that ``r u`` lies on
the boundary of ``P_S``; where ``P_S`` is flat it is a unit vector orthogonal to it.

References
----------
M. Gouttefarde and S. Krut, "Characterization of parallel manipulator available wrench set
facets", Advances in Robot Kinematics, Springer, 2010.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_failures, check_jacobian, check_velocity_limits
from ..probabilities import failure_sets
from ..tolerances import RTOL_RANK, RTOL_SPEED_ZERO
from ._normals import facet_normals, subsets

__all__ = ["guaranteed_speed", "speed_and_direction"]

#: Float64 values one chunk of the batched computation may hold at once (~64 MB).
_CHUNK_VALUES = 8_000_000


def _power_of_two(x: NDArray[np.float64], axes: tuple[int, ...]) -> NDArray[np.float64]:
    """The power of two at or above ``max |x|`` over ``axes`` (1 where that is 0): dividing
    by it is exact, so ``r(2^e J) = 2^e r(J)`` to the last bit and nothing overflows."""
    amax = np.max(np.abs(x), axis=axes, keepdims=True)
    return np.where(amax > 0, np.ldexp(1.0, np.frexp(amax)[1]), 1.0)


def _membership(n: int, sets: NDArray[np.intp]) -> NDArray[np.float64]:
    """``(n, s)`` indicator: 1 where joint ``j`` belongs to failure set ``s``."""
    ind = np.zeros((n, len(sets)))
    for s, S in enumerate(sets):
        ind[S, s] = 1.0
    return ind


def _general(J: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64],
             sets: NDArray[np.intp]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Least support over shared facet normals, ``(B, s)``, and its direction ``(B, s, m)``
    (inf where no normal of the remaining columns is valid).

    Works batch-last, ``(m, n, B)``, so that numpy runs over long contiguous rows."""
    B, m, n = J.shape
    Jt = np.ascontiguousarray(np.moveaxis(J, 0, -1))  # (m, n, B)
    half = 0.5 * (hi - lo)
    mid = 0.5 * (hi + lo)
    T = subsets(n, m - 1)  # (C, m - 1)
    U, valid = facet_normals(Jt * half[:, None], T)  # (m, C, B), (C, B)
    D = U[0][:, None] * Jt[0][None]  # (C, n, B): u . J_j
    for i in range(1, m):
        D += U[i][:, None] * Jt[i][None]
    ind = _membership(n, sets)
    single = sets.shape[1] == 1 and np.array_equal(sets[:, 0], np.arange(n))

    def without_sets(X: NDArray[np.float64]) -> NDArray[np.float64]:
        """``sum_{j not in S} X_j`` for every set: ``(C, n, B) -> (C, s, B)``."""
        total = X.sum(axis=1, keepdims=True)
        if single:
            return total - X
        C_, _, B_ = X.shape  # one matrix product (numpy's stacked matmul is slow here)
        inside = (ind.T @ np.moveaxis(X, 1, 0).reshape(n, -1)).reshape(-1, C_, B_)
        return total - np.moveaxis(inside, 0, 1)

    A = np.abs(D)
    A *= half[:, None]
    support = without_sets(A)
    symmetric = not np.any(mid)
    if not symmetric:
        c = without_sets(D * mid[:, None])
        support -= np.abs(c)  # the smaller of h(u) and h(-u)
    intact = ind[T].sum(axis=1) == 0  # (C, s): the subset avoids the failure set
    support += np.where(valid, 0.0, np.inf)[:, None]
    support += np.where(intact, 0.0, np.inf)[..., None]
    best = np.argmin(support, axis=0)  # (s, B)
    r = np.take_along_axis(support, best[None], axis=0)[0]  # (s, B)
    u = np.moveaxis(U, 0, -1)[best, np.arange(B)]  # (s, B, m)
    if not symmetric:
        cb = np.take_along_axis(c, best[None], axis=0)[0]
        u *= np.where(cb > 0, -1.0, 1.0)[..., None]
    return r.T, np.moveaxis(u, 1, 0)


def _square(J: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64],
            sets: NDArray[np.intp]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``n - k = m``: the normals are the rows of the inverse of the remaining columns
    (inf where that matrix is singular)."""
    B, m, n = J.shape
    r = np.empty((B, len(sets)))
    u = np.empty((B, len(sets), m))
    for s, S in enumerate(sets):
        keep = np.setdiff1d(np.arange(n), S)
        M = J[:, :, keep]
        inv, ok = _inverse(M)
        rho = np.linalg.norm(inv, axis=-1)  # (B, m)
        rho = np.where(rho > 0, rho, 1.0)
        up = hi[keep] / rho
        down = -lo[keep] / rho
        cand = np.concatenate([up, down], axis=-1)  # (B, 2m)
        best = np.argmin(cand, axis=-1)
        row = best % m
        sign = np.where(best < m, 1.0, -1.0)
        r[:, s] = np.where(ok, np.take_along_axis(cand, best[:, None], axis=-1)[:, 0], np.inf)
        dirs = np.take_along_axis(inv, row[:, None, None], axis=1)[:, 0]
        u[:, s] = dirs / np.linalg.norm(dirs, axis=-1, keepdims=True) * sign[:, None]
    return r, u


def _square_single(J: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64],
                   sets: NDArray[np.intp]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`_square` for single failures of ``n = m + 1`` joints, from one factorization.

    With the pseudo-inverse ``P = J^+`` (rows ``p_l``) and the unit null vector ``z`` of
    ``J``, the inverse of ``J_{-i}`` has the rows ``p_l - (z_l / z_i) p_i``, ``l != i``
    (``J_{-i}`` is singular where ``z_i = 0``). One complete QR factorization
    ``J^T = Q R`` gives both (``z`` is the last column of ``Q``, ``P^T = R^{-1} Q^T``), in
    place of ``n`` inverses; Jacobians that lose rank go to :func:`_square`.
    """
    B, m, n = J.shape
    Qc, R = np.linalg.qr(np.swapaxes(J, -1, -2), mode="complete")  # (B, n, n), (B, n, m)
    diag = np.abs(np.diagonal(R[:, :m, :], axis1=-2, axis2=-1))
    good = diag.min(axis=-1) > RTOL_RANK * diag.max(axis=-1)
    r = np.empty((B, n))
    u = np.empty((B, n, m))
    if not np.all(good):
        r[~good], u[~good] = _square(J[~good], lo, hi, sets)
    if not np.any(good):
        return r, u
    idx = np.flatnonzero(good)
    Pt = np.linalg.solve(R[idx, :m, :], np.swapaxes(Qc[idx, :, :m], -1, -2))  # (b, m, n)
    Pt = np.ascontiguousarray(np.moveaxis(Pt, 0, -1))  # (m, n, b): batch last
    z = np.ascontiguousarray(Qc[idx, :, -1].T)  # (n, b)
    cols = np.arange(len(idx))
    for i in range(n):
        with np.errstate(divide="ignore", invalid="ignore"):
            rows = Pt - (z / z[i])[None] * Pt[:, i][:, None]  # (m, n, b): rows of J_{-i}^{-1}
            rho = np.sqrt(np.einsum("mnb,mnb->nb", rows, rows))
            cand = np.concatenate([hi[:, None] / rho, -lo[:, None] / rho])  # (2n, b)
        cand[[i, n + i]] = np.inf
        cand[:, z[i] == 0] = np.inf
        best = np.argmin(cand, axis=0)
        r[idx, i] = cand[best, cols]
        d = rows[:, best % n, cols]  # (m, b)
        with np.errstate(invalid="ignore"):
            u[idx, i] = (d / np.linalg.norm(d, axis=0) * np.where(best < n, 1.0, -1.0)).T
    return r, u


def _inverse(M: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Inverses of a stack of square matrices; singular ones flagged (identity put there)."""
    try:
        return np.linalg.inv(M), np.ones(len(M), dtype=bool)
    except np.linalg.LinAlgError:
        inv = np.empty_like(M)
        ok = np.ones(len(M), dtype=bool)
        for b, Mb in enumerate(M):
            try:
                inv[b] = np.linalg.inv(Mb)
            except np.linalg.LinAlgError:
                inv[b] = np.eye(M.shape[-1])
                ok[b] = False
        return inv, ok


def _flat_direction(J: NDArray[np.float64], half: NDArray[np.float64], keep: NDArray[np.intp]
                    ) -> NDArray[np.float64]:
    """A unit vector orthogonal to the generators ``J_j h_j`` of ``keep``, ``(B, m)``."""
    G = J[:, :, keep] * half[keep]
    Uf, _, _ = np.linalg.svd(G, full_matrices=True)
    return _canonical(Uf[..., -1])


def _canonical(u: NDArray[np.float64]) -> NDArray[np.float64]:
    """``u`` or ``-u``, whichever has its largest-magnitude component positive (the sign of
    a direction that is limiting both ways: a symmetric polytope, a flat one)."""
    idx = np.argmax(np.abs(u), axis=-1)[..., None]
    sign = np.where(np.take_along_axis(u, idx, axis=-1) < 0, -1.0, 1.0)
    return u * sign + 0.0  # no negative zeros


def _flat_speed_and_direction(J: NDArray[np.float64], lo: NDArray[np.float64],
                              hi: NDArray[np.float64], sets: NDArray[np.intp]
                              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The unscaled kernel for a flat stack: ``(B, s)`` speeds and ``(B, s, m)`` directions."""
    B, m, n = J.shape
    k = sets.shape[1]
    if n - k < m:
        r = np.zeros((B, len(sets)))
        u = np.empty((B, len(sets), m))
        for s, S in enumerate(sets):
            u[:, s] = _flat_direction(J, 0.5 * (hi - lo), np.setdiff1d(np.arange(n), S))
        return r, u
    if n - k == m and m >= 4:
        kernel = _square_single if k == 1 else _square
    else:
        kernel = _general
    r, u = kernel(J, lo, hi, sets)
    if not np.any(hi + lo):  # symmetric limits: -u is limiting as well
        u = _canonical(u)
    extent = (np.linalg.norm(J, axis=1) * np.maximum(-lo, hi)) @ (1.0 - _membership(n, sets))
    none = ~np.isfinite(r)
    for s in np.flatnonzero(none.any(axis=0)):
        rows = np.flatnonzero(none[:, s])
        keep = np.setdiff1d(np.arange(n), sets[s])
        u[rows, s] = _flat_direction(J[rows], 0.5 * (hi - lo), keep)
    r = np.where(none | (r <= RTOL_SPEED_ZERO * extent), 0.0, r)
    return r, u


def speed_and_direction(
    J: ArrayLike, upper: ArrayLike, lower: ArrayLike | None = None, *,
    sets: ArrayLike | None = None, failures: int = 1,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Guaranteed speed and limiting direction after each failure set.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Task Jacobian(s) (any ``m``, ``n``; the rows as the task chose them, for the
        ``full`` task with the linear rows divided by the length scale).
    upper : float or array_like, shape (n,)
        Joint velocity limits ``qdot_max >= 0`` (rad/s, m/s).
    lower : float or array_like, shape (n,), optional
        ``qdot_min <= 0``; default ``-upper``.
    sets : array_like of int, shape (s, k), optional
        0-based failure sets; default :func:`ftdesign.probabilities.failure_sets` of size
        ``failures``. An empty set (shape ``(1, 0)``) gives the speed of the intact arm.
    failures : int
        Size ``k`` of the failure sets when ``sets`` is not given, ``1 <= k <= n - 1``.

    Returns
    -------
    speed : ndarray, shape (..., s)
        Radius of the largest ball about the origin in each post-failure polytope.
    direction : ndarray, shape (..., s, m)
        Unit limiting direction: ``speed * direction`` is on the polytope's boundary.

    Examples
    --------
    >>> r, u = speed_and_direction(np.eye(2, 3), [1.0, 2.0, 3.0])
    >>> r.tolist()  # joint 1 locks: nothing moves x; joint 3 locks: a 1 x 2 box
    [0.0, 0.0, 1.0]
    >>> u[2].round(12).tolist()
    [1.0, 0.0]
    """
    J = check_jacobian(J, redundant=False)
    m, n = J.shape[-2:]
    lo, hi = check_velocity_limits(upper, lower, n)
    if sets is None:
        S = failure_sets(n, check_failures(failures, n))
    else:
        S = np.asarray(sets, dtype=np.intp).reshape(len(sets), -1)
    flat = J.reshape(-1, m, n)
    B = len(flat)
    scale = _power_of_two(flat, (1, 2))[:, 0, 0]  # (B,)
    vscale = float(_power_of_two(np.concatenate([lo, hi]), (0,))[0])
    r = np.empty((B, len(S)))
    u = np.empty((B, len(S), m))
    C = max(1, len(subsets(n, m - 1)))
    step = max(1, _CHUNK_VALUES // (C * (2 * n + 4 * len(S)) + m * n))
    for start in range(0, B, step):
        sl = slice(start, start + step)
        r[sl], u[sl] = _flat_speed_and_direction(flat[sl] / scale[sl, None, None],
                                                 lo / vscale, hi / vscale, S)
    r *= scale[:, None] * vscale
    return r.reshape(*J.shape[:-2], len(S)), u.reshape(*J.shape[:-2], len(S), m)


def guaranteed_speed(J: ArrayLike, upper: ArrayLike, lower: ArrayLike | None = None, *,
                     failures: int = 1) -> NDArray[np.float64]:
    """Guaranteed end-effector speed after each failure set (:func:`speed_and_direction`).

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    upper, lower : float or array_like, shape (n,)
        Joint velocity limits, ``lower <= 0 <= upper`` (``lower`` defaults to ``-upper``).
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - 1``.

    Returns
    -------
    ndarray, shape (..., C(n, k))
        One speed per failure set, in the order of
        :func:`ftdesign.probabilities.failure_sets`.

    Examples
    --------
    >>> guaranteed_speed(np.eye(2, 3), 1.0).tolist()
    [0.0, 0.0, 1.0]
    >>> guaranteed_speed([[1.0, 1.0, 0.0], [0.0, 0.0, 1.0]], 1.0).tolist()
    [1.0, 1.0, 0.0]
    """
    return speed_and_direction(J, upper, lower, failures=failures)[0]
