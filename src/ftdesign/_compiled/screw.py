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

__all__ = ["screw_motions", "screw_positions", "screw_positions_jacobians"]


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
