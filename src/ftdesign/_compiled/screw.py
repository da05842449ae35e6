"""Compiled (numba) kinematics of a chain in screw form: positions, rigid motions and
position Jacobians.

The chain is that of :class:`ftdesign.ftw.spatial._kinematics.ScrewChain`: joint ``j``
moves points by the screw motion ``g_j(q)`` about the unit direction ``w_j`` through the
point ``a_j`` (revolute, ``x -> a_j + c r + s (w_j x r) + (1 - c)(w_j . r) w_j`` with
``r = x - a_j``) or along ``w_j`` (prismatic, ``x -> x + q w_j``).

Each kernel is the per-configuration loop of the numpy route with the same expressions in
the same order (no fastmath), so the two agree to rounding: the numpy route's dot
products go through BLAS, which may fuse or reorder them. Large batches run on numba's
threads (:func:`ftdesign._compiled._threads.kernel_threads`); serial and parallel kernels
share their per-configuration code, so the choice never changes a value.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from ._threads import kernel_threads

__all__ = ["screw_mark", "screw_motions", "screw_positions", "screw_positions_jacobians",
           "screw_solve"]


@njit(cache=True, nogil=True, inline="always")  # inlined: no reference counting per call
def _position(q, b, joints, directions, points, revolute, start, out):  # pragma: no cover
    sb = b * min(start.shape[0] - 1, 1)  # one start point for all, or one each
    x0, x1, x2 = start[sb, 0], start[sb, 1], start[sb, 2]
    for col in range(joints.size - 1, -1, -1):
        j = joints[col]
        qj = q[b, col]
        w0, w1, w2 = directions[j, 0], directions[j, 1], directions[j, 2]
        if not revolute[j]:
            x0, x1, x2 = x0 + qj * w0, x1 + qj * w1, x2 + qj * w2
            continue
        a0, a1, a2 = points[j, 0], points[j, 1], points[j, 2]
        r0, r1, r2 = x0 - a0, x1 - a1, x2 - a2
        c = math.cos(qj)
        s = math.sin(qj)
        k = (1.0 - c) * (r0 * w0 + r1 * w1 + r2 * w2)
        x0 = a0 + c * r0 + s * (w1 * r2 - w2 * r1) + k * w0
        x1 = a1 + c * r1 + s * (w2 * r0 - w0 * r2) + k * w1
        x2 = a2 + c * r2 + s * (w0 * r1 - w1 * r0) + k * w2
    out[b, 0] = x0
    out[b, 1] = x1
    out[b, 2] = x2


@njit(cache=True, nogil=True)
def _positions_serial(q, joints, directions, points, revolute, start,
                      out):  # pragma: no cover - compiled
    for b in range(q.shape[0]):
        _position(q, b, joints, directions, points, revolute, start, out)


@njit(cache=True, nogil=True, parallel=True)
def _positions_parallel(q, joints, directions, points, revolute, start,
                        out):  # pragma: no cover - compiled
    for b in prange(q.shape[0]):
        _position(q, b, joints, directions, points, revolute, start, out)


@njit(cache=True, nogil=True, inline="always")
def _motion(q, b, joints, directions, points, revolute, K, KK, Rout,
            tout):  # pragma: no cover - compiled
    r00, r01, r02 = 1.0, 0.0, 0.0
    r10, r11, r12 = 0.0, 1.0, 0.0
    r20, r21, r22 = 0.0, 0.0, 1.0
    t0, t1, t2 = 0.0, 0.0, 0.0
    for col in range(joints.size):
        j = joints[col]
        qj = q[b, col]
        if not revolute[j]:  # (I, q w): only the translation moves
            u0, u1, u2 = qj * directions[j, 0], qj * directions[j, 1], qj * directions[j, 2]
            t0 = t0 + (r00 * u0 + r01 * u1 + r02 * u2)
            t1 = t1 + (r10 * u0 + r11 * u1 + r12 * u2)
            t2 = t2 + (r20 * u0 + r21 * u1 + r22 * u2)
            continue
        c = math.cos(qj)
        s = math.sin(qj)
        v = 1.0 - c
        # R_j = I + s K + (1 - c) K K, t_j = a - R_j a
        m00 = 1.0 + s * K[j, 0, 0] + v * KK[j, 0, 0]
        m01 = 0.0 + s * K[j, 0, 1] + v * KK[j, 0, 1]
        m02 = 0.0 + s * K[j, 0, 2] + v * KK[j, 0, 2]
        m10 = 0.0 + s * K[j, 1, 0] + v * KK[j, 1, 0]
        m11 = 1.0 + s * K[j, 1, 1] + v * KK[j, 1, 1]
        m12 = 0.0 + s * K[j, 1, 2] + v * KK[j, 1, 2]
        m20 = 0.0 + s * K[j, 2, 0] + v * KK[j, 2, 0]
        m21 = 0.0 + s * K[j, 2, 1] + v * KK[j, 2, 1]
        m22 = 1.0 + s * K[j, 2, 2] + v * KK[j, 2, 2]
        a0, a1, a2 = points[j, 0], points[j, 1], points[j, 2]
        u0 = a0 - (m00 * a0 + m01 * a1 + m02 * a2)
        u1 = a1 - (m10 * a0 + m11 * a1 + m12 * a2)
        u2 = a2 - (m20 * a0 + m21 * a1 + m22 * a2)
        t0 = t0 + (r00 * u0 + r01 * u1 + r02 * u2)
        t1 = t1 + (r10 * u0 + r11 * u1 + r12 * u2)
        t2 = t2 + (r20 * u0 + r21 * u1 + r22 * u2)
        r00, r01, r02 = (r00 * m00 + r01 * m10 + r02 * m20, r00 * m01 + r01 * m11 + r02 * m21,
                         r00 * m02 + r01 * m12 + r02 * m22)
        r10, r11, r12 = (r10 * m00 + r11 * m10 + r12 * m20, r10 * m01 + r11 * m11 + r12 * m21,
                         r10 * m02 + r11 * m12 + r12 * m22)
        r20, r21, r22 = (r20 * m00 + r21 * m10 + r22 * m20, r20 * m01 + r21 * m11 + r22 * m21,
                         r20 * m02 + r21 * m12 + r22 * m22)
    Rout[b, 0, 0], Rout[b, 0, 1], Rout[b, 0, 2] = r00, r01, r02
    Rout[b, 1, 0], Rout[b, 1, 1], Rout[b, 1, 2] = r10, r11, r12
    Rout[b, 2, 0], Rout[b, 2, 1], Rout[b, 2, 2] = r20, r21, r22
    tout[b, 0], tout[b, 1], tout[b, 2] = t0, t1, t2


@njit(cache=True, nogil=True)
def _motions_serial(q, joints, directions, points, revolute, K, KK, Rout,
                    tout):  # pragma: no cover - compiled
    for b in range(q.shape[0]):
        _motion(q, b, joints, directions, points, revolute, K, KK, Rout, tout)


@njit(cache=True, nogil=True, parallel=True)
def _motions_parallel(q, joints, directions, points, revolute, K, KK, Rout,
                      tout):  # pragma: no cover - compiled
    for b in prange(q.shape[0]):
        _motion(q, b, joints, directions, points, revolute, K, KK, Rout, tout)


def _arrays(q: NDArray[np.float64], joints: NDArray[np.intp], directions: NDArray[np.float64],
            points: NDArray[np.float64], revolute: NDArray[np.bool_]) -> tuple:
    q = np.ascontiguousarray(q, dtype=np.float64)
    joints = np.ascontiguousarray(joints, dtype=np.intp)
    if q.ndim != 2 or q.shape[1] != joints.size:
        raise ValueError(f"q must have shape (B, {joints.size}), got {q.shape}")
    return (q, joints, np.ascontiguousarray(directions, dtype=np.float64),
            np.ascontiguousarray(points, dtype=np.float64),
            np.ascontiguousarray(revolute, dtype=np.bool_))


def screw_positions(
    q: NDArray[np.float64], joints: NDArray[np.intp], directions: NDArray[np.float64],
    points: NDArray[np.float64], revolute: NDArray[np.bool_], start: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Points ``g_j1(q_1) ... g_jm(q_m) x`` for a batch of configurations.

    Parameters
    ----------
    q : ndarray, shape (B, m)
        Values of the joints ``joints``.
    joints : ndarray of int, shape (m,)
    directions, points : ndarray, shape (n, 3)
        Unit axis directions and a point on each revolute axis.
    revolute : ndarray of bool, shape (n,)
    start : ndarray, shape (3,) or (B, 3)
        The point moved, one for all configurations or one each.

    Returns
    -------
    ndarray, shape (B, 3)

    Examples
    --------
    >>> screw_positions(np.array([[np.pi / 2]]), np.array([0]), np.array([[0.0, 0, 1]]),
    ...                 np.zeros((1, 3)), np.array([True]), np.array([1.0, 0, 0])).round(12)
    array([[0., 1., 0.]])
    """
    q, joints, directions, points, revolute = _arrays(q, joints, directions, points, revolute)
    start = np.ascontiguousarray(np.atleast_2d(start), dtype=np.float64)
    if start.shape not in ((1, 3), (q.shape[0], 3)):
        raise ValueError(f"start must have shape (3,) or ({q.shape[0]}, 3), got {start.shape}")
    out = np.empty((q.shape[0], 3))
    with kernel_threads(q.shape[0]) as parallel:
        (_positions_parallel if parallel else _positions_serial)(
            q, joints, directions, points, revolute, start, out)
    return out


def screw_motions(
    q: NDArray[np.float64], joints: NDArray[np.intp], directions: NDArray[np.float64],
    points: NDArray[np.float64], revolute: NDArray[np.bool_],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rigid motions ``g_j1(q_1) ... g_jm(q_m)`` as rotations and translations.

    Parameters
    ----------
    q : ndarray, shape (B, m)
    joints : ndarray of int, shape (m,)
    directions, points : ndarray, shape (n, 3)
    revolute : ndarray of bool, shape (n,)

    Returns
    -------
    R : ndarray, shape (B, 3, 3)
    t : ndarray, shape (B, 3)
        The motion maps ``x`` to ``R x + t``.

    Examples
    --------
    >>> R, t = screw_motions(np.array([[np.pi]]), np.array([0]), np.array([[0.0, 0, 1]]),
    ...                      np.array([[1.0, 0, 0]]), np.array([True]))
    >>> (t.round(12) + 0.0).tolist()
    [[2.0, 0.0, 0.0]]
    """
    q, joints, directions, points, revolute = _arrays(q, joints, directions, points, revolute)
    w = directions
    zero = np.zeros(len(w))
    K = np.stack([np.stack([zero, -w[:, 2], w[:, 1]], axis=1),
                  np.stack([w[:, 2], zero, -w[:, 0]], axis=1),
                  np.stack([-w[:, 1], w[:, 0], zero], axis=1)], axis=1)  # (n, 3, 3)
    KK = np.ascontiguousarray(K @ K)
    B = q.shape[0]
    R = np.empty((B, 3, 3))
    t = np.empty((B, 3))
    with kernel_threads(B) as parallel:
        (_motions_parallel if parallel else _motions_serial)(
            q, joints, directions, points, revolute, np.ascontiguousarray(K), KK, R, t)
    return R, t


@njit(cache=True, nogil=True, inline="always")
def _position_jacobian(q, b, directions, points, revolute, tip, p_out,
                       j_out):  # pragma: no cover - compiled
    n = q.shape[1]
    x0, x1, x2 = tip[0], tip[1], tip[2]
    for j in range(n - 1, -1, -1):  # backward: y_j = g_j(q_j) y_(j+1), column in frame 0
        qj = q[b, j]
        w0, w1, w2 = directions[j, 0], directions[j, 1], directions[j, 2]
        if not revolute[j]:
            x0, x1, x2 = x0 + qj * w0, x1 + qj * w1, x2 + qj * w2
            j_out[b, 0, j], j_out[b, 1, j], j_out[b, 2, j] = w0, w1, w2
            continue
        a0, a1, a2 = points[j, 0], points[j, 1], points[j, 2]
        r0, r1, r2 = x0 - a0, x1 - a1, x2 - a2
        c = math.cos(qj)
        s = math.sin(qj)
        k = (1.0 - c) * (r0 * w0 + r1 * w1 + r2 * w2)
        x0 = a0 + c * r0 + s * (w1 * r2 - w2 * r1) + k * w0
        x1 = a1 + c * r1 + s * (w2 * r0 - w0 * r2) + k * w1
        x2 = a2 + c * r2 + s * (w0 * r1 - w1 * r0) + k * w2
        y0, y1, y2 = x0 - a0, x1 - a1, x2 - a2
        j_out[b, 0, j] = w1 * y2 - w2 * y1
        j_out[b, 1, j] = w2 * y0 - w0 * y2
        j_out[b, 2, j] = w0 * y1 - w1 * y0
    p_out[b, 0], p_out[b, 1], p_out[b, 2] = x0, x1, x2
    # forward: column j is turned by R_<j = R_0 ... R_(j-1)
    m00, m01, m02 = 1.0, 0.0, 0.0
    m10, m11, m12 = 0.0, 1.0, 0.0
    m20, m21, m22 = 0.0, 0.0, 1.0
    for j in range(1, n):
        i = j - 1
        if revolute[i]:
            w0, w1, w2 = directions[i, 0], directions[i, 1], directions[i, 2]
            c = math.cos(q[b, i])
            s = math.sin(q[b, i])
            v = 1.0 - c
            e00, e01, e02 = c + v * (w0 * w0), v * (w0 * w1) - s * w2, v * (w0 * w2) + s * w1
            e10, e11, e12 = v * (w1 * w0) + s * w2, c + v * (w1 * w1), v * (w1 * w2) - s * w0
            e20, e21, e22 = v * (w2 * w0) - s * w1, v * (w2 * w1) + s * w0, c + v * (w2 * w2)
            m00, m01, m02 = (m00 * e00 + m01 * e10 + m02 * e20, m00 * e01 + m01 * e11
                             + m02 * e21, m00 * e02 + m01 * e12 + m02 * e22)
            m10, m11, m12 = (m10 * e00 + m11 * e10 + m12 * e20, m10 * e01 + m11 * e11
                             + m12 * e21, m10 * e02 + m11 * e12 + m12 * e22)
            m20, m21, m22 = (m20 * e00 + m21 * e10 + m22 * e20, m20 * e01 + m21 * e11
                             + m22 * e21, m20 * e02 + m21 * e12 + m22 * e22)
        c0, c1, c2 = j_out[b, 0, j], j_out[b, 1, j], j_out[b, 2, j]
        j_out[b, 0, j] = m00 * c0 + m01 * c1 + m02 * c2
        j_out[b, 1, j] = m10 * c0 + m11 * c1 + m12 * c2
        j_out[b, 2, j] = m20 * c0 + m21 * c1 + m22 * c2


@njit(cache=True, nogil=True)
def _positions_jacobians_serial(q, directions, points, revolute, tip, p_out,
                                j_out):  # pragma: no cover - compiled
    for b in range(q.shape[0]):
        _position_jacobian(q, b, directions, points, revolute, tip, p_out, j_out)


@njit(cache=True, nogil=True, parallel=True)
def _positions_jacobians_parallel(q, directions, points, revolute, tip, p_out,
                                  j_out):  # pragma: no cover - compiled
    for b in prange(q.shape[0]):
        _position_jacobian(q, b, directions, points, revolute, tip, p_out, j_out)


def screw_positions_jacobians(
    q: NDArray[np.float64], directions: NDArray[np.float64], points: NDArray[np.float64],
    revolute: NDArray[np.bool_], tip: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """End-effector positions and position Jacobians of every joint, for a batch.

    The loop of :meth:`ftdesign.ftw.spatial._kinematics.ScrewChain.positions_and_jacobians`
    per configuration: a backward pass moving the tip and forming each column in the frame
    of its joint, then a forward pass turning column j by the rotations of joints 0..j-1.

    Parameters
    ----------
    q : ndarray, shape (B, n)
    directions, points : ndarray, shape (n, 3)
    revolute : ndarray of bool, shape (n,)
    tip : ndarray, shape (3,)

    Returns
    -------
    p : ndarray, shape (B, 3)
    J : ndarray, shape (B, 3, n)

    Examples
    --------
    >>> p, J = screw_positions_jacobians(np.array([[0.0]]), np.array([[0.0, 0, 1]]),
    ...                                  np.zeros((1, 3)), np.array([True]),
    ...                                  np.array([1.0, 0, 0]))
    >>> J[0, :, 0].tolist()
    [0.0, 1.0, 0.0]
    """
    q = np.ascontiguousarray(q, dtype=np.float64)
    n = directions.shape[0]
    if q.ndim != 2 or q.shape[1] != n:
        raise ValueError(f"q must have shape (B, {n}), got {q.shape}")
    p = np.empty((q.shape[0], 3))
    J = np.empty((q.shape[0], 3, n))
    with kernel_threads(q.shape[0]) as parallel:
        (_positions_jacobians_parallel if parallel else _positions_jacobians_serial)(
            q, np.ascontiguousarray(directions, dtype=np.float64),
            np.ascontiguousarray(points, dtype=np.float64),
            np.ascontiguousarray(revolute, dtype=np.bool_),
            np.ascontiguousarray(tip, dtype=np.float64), p, J)
    return p, J


@njit(cache=True, nogil=True, inline="always")
def _dls(J, e0, e1, e2, mu, cols, out):  # pragma: no cover - compiled
    """``out = J^T (J J^T + mu^2 I)^-1 e`` over the columns flagged in ``cols``."""
    n = J.shape[1]
    a00 = a01 = a02 = a11 = a12 = a22 = 0.0
    for j in range(n):
        if cols[j]:
            u0, u1, u2 = J[0, j], J[1, j], J[2, j]
            a00 += u0 * u0
            a01 += u0 * u1
            a02 += u0 * u2
            a11 += u1 * u1
            a12 += u1 * u2
            a22 += u2 * u2
    m = mu * mu
    a00 += m
    a11 += m
    a22 += m
    c00 = a11 * a22 - a12 * a12
    c01 = a02 * a12 - a01 * a22
    c02 = a01 * a12 - a02 * a11
    det = a00 * c00 + a01 * c01 + a02 * c02
    c11 = a00 * a22 - a02 * a02
    c12 = a01 * a02 - a00 * a12
    c22 = a00 * a11 - a01 * a01
    y0 = (c00 * e0 + c01 * e1 + c02 * e2) / det
    y1 = (c01 * e0 + c11 * e1 + c12 * e2) / det
    y2 = (c02 * e0 + c12 * e1 + c22 * e2) / det
    for j in range(n):
        out[j] = (J[0, j] * y0 + J[1, j] * y1 + J[2, j] * y2) if cols[j] else 0.0


@njit(cache=True, nogil=True, inline="always")
def _solve_one(b, x, q0, free, lo, hi, tol, scale, iterations, params, directions, points,
               revolute, tip, q_out, err_out, qb, pb, Jb, qn, pn, Jn, step, cols
               ):  # pragma: no cover - compiled
    n = q0.shape[1]
    damping0, damping_min, stall, stall_iterations, stationary_tol, at_bound = (
        params[0], params[1], params[2], params[3], params[4], params[5])
    for j in range(n):
        qb[b, j] = min(max(q0[b, j], lo[j]), hi[j])
    _position_jacobian(qb, b, directions, points, revolute, tip, pb, Jb)
    for j in range(n):
        if not free[j]:
            Jb[b, 0, j] = Jb[b, 1, j] = Jb[b, 2, j] = 0.0
    e0, e1, e2 = x[b, 0] - pb[b, 0], x[b, 1] - pb[b, 1], x[b, 2] - pb[b, 2]
    err = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    mu = damping0 * scale
    slow = 0
    for _ in range(iterations):
        if err <= tol:
            break
        e0, e1, e2 = x[b, 0] - pb[b, 0], x[b, 1] - pb[b, 1], x[b, 2] - pb[b, 2]
        for j in range(n):
            cols[b, j] = True
        _dls(Jb[b], e0, e1, e2, mu, cols[b], step[b])
        blocked = False
        for j in range(n):
            if ((qb[b, j] <= lo[j] + at_bound and step[b, j] < 0)
                    or (qb[b, j] >= hi[j] - at_bound and step[b, j] > 0)):
                cols[b, j] = False
                blocked = True
        if blocked:
            _dls(Jb[b], e0, e1, e2, mu, cols[b], step[b])
        g = 0.0
        jn = 0.0
        for j in range(n):
            if cols[b, j]:
                gj = Jb[b, 0, j] * e0 + Jb[b, 1, j] * e1 + Jb[b, 2, j] * e2
                g += gj * gj
                jn += Jb[b, 0, j] ** 2 + Jb[b, 1, j] ** 2 + Jb[b, 2, j] ** 2
        stationary = math.sqrt(g) < stationary_tol * math.sqrt(jn) * err
        for j in range(n):
            qn[b, j] = min(max(qb[b, j] + step[b, j], lo[j]), hi[j])
        _position_jacobian(qn, b, directions, points, revolute, tip, pn, Jn)
        for j in range(n):
            if not free[j]:
                Jn[b, 0, j] = Jn[b, 1, j] = Jn[b, 2, j] = 0.0
        d0, d1, d2 = x[b, 0] - pn[b, 0], x[b, 1] - pn[b, 1], x[b, 2] - pn[b, 2]
        en = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        slow = slow + 1 if en > (1.0 - stall) * err else 0
        if en < err:
            for j in range(n):
                qb[b, j] = qn[b, j]
                for a in range(3):
                    Jb[b, a, j] = Jn[b, a, j]
            for a in range(3):
                pb[b, a] = pn[b, a]
            err = en
            mu = max(mu * 0.5, damping_min * scale)
        else:
            mu = mu * 4.0
        if slow >= stall_iterations or stationary:
            break
    for j in range(n):
        q_out[b, j] = qb[b, j]
    err_out[b] = err


@njit(cache=True, nogil=True)
def _solve_serial(x, q0, free, lo, hi, tol, scale, iterations, params, directions, points,
                  revolute, tip, q_out, err_out, qb, pb, Jb, qn, pn, Jn, step,
                  cols):  # pragma: no cover - compiled
    for b in range(x.shape[0]):
        _solve_one(b, x, q0, free, lo, hi, tol, scale, iterations, params, directions,
                   points, revolute, tip, q_out, err_out, qb, pb, Jb, qn, pn, Jn, step, cols)


@njit(cache=True, nogil=True, parallel=True)
def _solve_parallel(x, q0, free, lo, hi, tol, scale, iterations, params, directions, points,
                    revolute, tip, q_out, err_out, qb, pb, Jb, qn, pn, Jn, step,
                    cols):  # pragma: no cover - compiled
    for b in prange(x.shape[0]):
        _solve_one(b, x, q0, free, lo, hi, tol, scale, iterations, params, directions,
                   points, revolute, tip, q_out, err_out, qb, pb, Jb, qn, pn, Jn, step, cols)


def screw_solve(
    x: NDArray[np.float64], q0: NDArray[np.float64], free: NDArray[np.bool_],
    lo: NDArray[np.float64], hi: NDArray[np.float64], tol: float, scale: float,
    iterations: int, params: NDArray[np.float64], directions: NDArray[np.float64],
    points: NDArray[np.float64], revolute: NDArray[np.bool_], tip: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Damped least squares toward each target from one start, inside joint bounds.

    The per-problem loop of :func:`ftdesign.ftw.spatial._ik.solve` (its ``_solve_block``)
    compiled: the same step (``J^T (J J^T + mu^2 I)^-1 e``, the 3x3 system solved by its
    adjugate), the same active set at the bounds, acceptance, damping and stopping rules.

    Parameters
    ----------
    x : ndarray, shape (B, 3)
    q0 : ndarray, shape (B, n)
    free : ndarray of bool, shape (n,)
    lo, hi : ndarray, shape (n,)
        Bounds (the joints that are not free get -inf / inf and keep their start values).
    tol, scale : float
    iterations : int
    params : ndarray, shape (6,)
        Initial damping, damping floor (fractions of ``scale``), stall fraction, stall
        iterations, stationarity threshold, the at-bound distance.
    directions, points, revolute, tip
        The screw chain.

    Returns
    -------
    q : ndarray, shape (B, n)
    err : ndarray, shape (B,)
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    q0 = np.ascontiguousarray(q0, dtype=np.float64)
    B, n = q0.shape
    q_out = np.empty((B, n))
    err_out = np.empty(B)
    work = (np.empty((B, n)), np.empty((B, 3)), np.empty((B, 3, n)), np.empty((B, n)),
            np.empty((B, 3)), np.empty((B, 3, n)), np.empty((B, n)), np.empty((B, n), np.bool_))
    with kernel_threads(B) as parallel:
        (_solve_parallel if parallel else _solve_serial)(
            x, q0, np.ascontiguousarray(free, dtype=np.bool_),
            np.ascontiguousarray(lo, dtype=np.float64),
            np.ascontiguousarray(hi, dtype=np.float64), float(tol), float(scale),
            int(iterations), np.ascontiguousarray(params, dtype=np.float64),
            np.ascontiguousarray(directions, dtype=np.float64),
            np.ascontiguousarray(points, dtype=np.float64),
            np.ascontiguousarray(revolute, dtype=np.bool_),
            np.ascontiguousarray(tip, dtype=np.float64), q_out, err_out, *work)
    return q_out, err_out


@njit(cache=True, nogil=True)
def _mark(Rs, shift, X, nx, ny, nz, hit, wit):  # pragma: no cover - compiled
    m = X.shape[0]
    outside = 0
    for a in range(Rs.shape[0]):
        r00, r01, r02 = Rs[a, 0, 0], Rs[a, 0, 1], Rs[a, 0, 2]
        r10, r11, r12 = Rs[a, 1, 0], Rs[a, 1, 1], Rs[a, 1, 2]
        r20, r21, r22 = Rs[a, 2, 0], Rs[a, 2, 1], Rs[a, 2, 2]
        s0, s1, s2 = shift[a, 0], shift[a, 1], shift[a, 2]
        base = a * m
        for b in range(m):
            x0, x1, x2 = X[b, 0], X[b, 1], X[b, 2]
            i = math.floor(r00 * x0 + r01 * x1 + r02 * x2 + s0)
            j = math.floor(r10 * x0 + r11 * x1 + r12 * x2 + s1)
            k = math.floor(r20 * x0 + r21 * x1 + r22 * x2 + s2)
            if i < 0 or i >= nx or j < 0 or j >= ny or k < 0 or k >= nz:
                outside += 1
                continue
            flat = (i * ny + j) * nz + k
            hit[flat] = True
            wit[flat] = base + b
    return outside


def screw_mark(Rs: NDArray[np.float64], shift: NDArray[np.float64], X: NDArray[np.float64],
               shape: tuple[int, int, int]) -> tuple[NDArray[np.bool_], NDArray[np.int64], int]:
    """Mark the voxels hit by the points ``Rs[a] X[b] + shift[a]`` (voxel units).

    The loop of :class:`ftdesign.ftw.spatial._marking._Marker` compiled: every motion a
    (outer) and cloud point b (inner) marks its voxel, and a voxel's witness is the code
    ``a * len(X) + b`` of the last point that hit it, in that order (as the numpy route).
    Serial: a unit of work marks one set, and units run on separate workers.

    Returns
    -------
    hit : ndarray of bool, shape (nx * ny * nz,)
    wit : ndarray of int64, same shape (-1 where not hit)
    outside : int
        Points beyond the grid (dropped).

    Examples
    --------
    >>> hit, wit, out = screw_mark(np.eye(3)[None], np.zeros((1, 3)),
    ...                            np.array([[0.5, 0.5, 0.5], [5.0, 0.0, 0.0]]), (2, 2, 2))
    >>> int(hit.sum()), int(wit[0]), out
    (1, 0, 1)
    """
    nx, ny, nz = (int(v) for v in shape)
    hit = np.zeros(nx * ny * nz, np.bool_)
    wit = np.full(nx * ny * nz, -1, np.int64)
    outside = _mark(np.ascontiguousarray(Rs, dtype=np.float64),
                    np.ascontiguousarray(shift, dtype=np.float64),
                    np.ascontiguousarray(X, dtype=np.float64), nx, ny, nz, hit, wit)
    return hit, wit, int(outside)
