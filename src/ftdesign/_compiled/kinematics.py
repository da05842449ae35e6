"""Compiled (numba) forward kinematics and Jacobians of a serial chain of 1-DOF joints.

A chain is described by fixed transforms and joint motion axes, as a URDF (or pinocchio's
model of one) holds them: the pose of joint ``j``'s frame is
``T_j = T_{j-1} P_j M_j(q_j)``, with ``P_j`` the joint placement in its parent's frame and
``M_j`` a rotation by ``q_j`` about the unit axis ``a_j`` (revolute) or a translation by
``q_j a_j`` (prismatic), both in joint ``j``'s frame; the end-effector pose is
``T_n T_tool``. The Jacobian has rows ``[v; omega]`` of the end-effector origin in world
axes (pinocchio's ``LOCAL_WORLD_ALIGNED``): column ``j`` is ``[w_j x (p - o_j); w_j]``
for a revolute joint and ``[w_j; 0]`` for a prismatic one, where ``w_j`` is the world
axis after ``P_j`` and ``o_j`` the origin of that frame.

Each configuration is one pass over the joints with 3 x 3 rotations and 3-vectors; the
loop over configurations is compiled (no fastmath) and, for large stacks, runs on numba's
threads with the same per-configuration arithmetic (the same values to the last bit).
:mod:`ftdesign.interop.urdf` builds the description from the pinocchio model and checks it
against pinocchio.

Poses alone (:func:`serial_poses`) take a cheaper pass. Each joint frame is turned once,
outside the loop, so that its axis becomes ``z``: with ``Q_j`` a rotation taking ``z`` to
``a_j``, ``M_j(q) = Q_j Z(q) Q_j^T`` for ``Z`` the rotation about (or translation along)
``z``, and the chain is ``P'_1 Z(q_1) P'_2 Z(q_2) ... Z(q_n) T'_tool`` with
``P'_j = Q_{j-1}^T P_j Q_j`` (``Q_0 = I``) and ``T'_tool = Q_n^T T_tool``. A joint then
costs one product with its fixed placement and, if revolute, a sine, a cosine and the
update of two rotation columns; positions alone move the tool point back through the
joints with 3-vectors only. The loop over configurations runs on numba's threads for
large stacks
(:func:`ftdesign._compiled._threads.kernel_threads`); the values equal those of
:func:`serial_kinematics` to rounding (a few ``eps`` times the chain's size: the turned
placements are rounded once).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from ._threads import kernel_threads

__all__ = ["aligned_description", "serial_kinematics", "serial_poses"]

#: Configurations per block of the threaded Jacobian loop (each block allocates its own
#: work arrays: a fraction of a microsecond per configuration at most).
_BLOCK = 512


@njit(cache=True, nogil=True, error_model="numpy")
def _serial_range(q, lo, hi, placements, axes, prismatic, tool, want_jac, want_pose, Jout,
                  Tout):  # pragma: no cover - compiled
    # configurations lo to hi - 1, with work arrays of their own (each written before read)
    n = q.shape[1]
    R = np.empty((3, 3))
    Rn = np.empty((3, 3))
    M = np.empty((3, 3))
    p = np.empty(3)
    w = np.empty((n, 3))
    o = np.empty((n, 3))
    for b in range(lo, hi):
        for r in range(3):
            for c in range(3):
                R[r, c] = 1.0 if r == c else 0.0
            p[r] = 0.0
        for j in range(n):
            P = placements[j]
            # T <- T P_j
            for r in range(3):
                p[r] = p[r] + R[r, 0] * P[0, 3] + R[r, 1] * P[1, 3] + R[r, 2] * P[2, 3]
            for r in range(3):
                for c in range(3):
                    Rn[r, c] = R[r, 0] * P[0, c] + R[r, 1] * P[1, c] + R[r, 2] * P[2, c]
            ax = axes[j, 0]
            ay = axes[j, 1]
            az = axes[j, 2]
            for r in range(3):
                R[r, 0] = Rn[r, 0]
                R[r, 1] = Rn[r, 1]
                R[r, 2] = Rn[r, 2]
                w[j, r] = Rn[r, 0] * ax + Rn[r, 1] * ay + Rn[r, 2] * az
                o[j, r] = p[r]
            qj = q[b, j]
            if prismatic[j]:
                for r in range(3):
                    p[r] += w[j, r] * qj
                continue
            # T <- T M_j: Rodrigues rotation by qj about (ax, ay, az)
            c_ = math.cos(qj)
            s_ = math.sin(qj)
            t_ = 1.0 - c_
            M[0, 0] = c_ + t_ * ax * ax
            M[0, 1] = t_ * ax * ay - s_ * az
            M[0, 2] = t_ * ax * az + s_ * ay
            M[1, 0] = t_ * ax * ay + s_ * az
            M[1, 1] = c_ + t_ * ay * ay
            M[1, 2] = t_ * ay * az - s_ * ax
            M[2, 0] = t_ * ax * az - s_ * ay
            M[2, 1] = t_ * ay * az + s_ * ax
            M[2, 2] = c_ + t_ * az * az
            for r in range(3):
                for c in range(3):
                    Rn[r, c] = R[r, 0] * M[0, c] + R[r, 1] * M[1, c] + R[r, 2] * M[2, c]
            for r in range(3):
                R[r, 0] = Rn[r, 0]
                R[r, 1] = Rn[r, 1]
                R[r, 2] = Rn[r, 2]
        # end effector: T <- T T_tool
        pe0 = p[0] + R[0, 0] * tool[0, 3] + R[0, 1] * tool[1, 3] + R[0, 2] * tool[2, 3]
        pe1 = p[1] + R[1, 0] * tool[0, 3] + R[1, 1] * tool[1, 3] + R[1, 2] * tool[2, 3]
        pe2 = p[2] + R[2, 0] * tool[0, 3] + R[2, 1] * tool[1, 3] + R[2, 2] * tool[2, 3]
        if want_pose:
            for r in range(3):
                for c in range(3):
                    Tout[b, r, c] = R[r, 0] * tool[0, c] + R[r, 1] * tool[1, c] \
                        + R[r, 2] * tool[2, c]
                Tout[b, 3, r] = 0.0
            Tout[b, 0, 3] = pe0
            Tout[b, 1, 3] = pe1
            Tout[b, 2, 3] = pe2
            Tout[b, 3, 3] = 1.0
        if want_jac:
            for j in range(n):
                w0 = w[j, 0]
                w1 = w[j, 1]
                w2 = w[j, 2]
                if prismatic[j]:
                    Jout[b, 0, j] = w0
                    Jout[b, 1, j] = w1
                    Jout[b, 2, j] = w2
                    Jout[b, 3, j] = 0.0
                    Jout[b, 4, j] = 0.0
                    Jout[b, 5, j] = 0.0
                else:
                    d0 = pe0 - o[j, 0]
                    d1 = pe1 - o[j, 1]
                    d2 = pe2 - o[j, 2]
                    Jout[b, 0, j] = w1 * d2 - w2 * d1
                    Jout[b, 1, j] = w2 * d0 - w0 * d2
                    Jout[b, 2, j] = w0 * d1 - w1 * d0
                    Jout[b, 3, j] = w0
                    Jout[b, 4, j] = w1
                    Jout[b, 5, j] = w2


@njit(cache=True, nogil=True, error_model="numpy")
def _serial_kernel(q, placements, axes, prismatic, tool, want_jac, want_pose, Jout,
                   Tout):  # pragma: no cover - compiled
    _serial_range(q, 0, q.shape[0], placements, axes, prismatic, tool, want_jac, want_pose,
                  Jout, Tout)


@njit(cache=True, nogil=True, error_model="numpy", parallel=True)
def _serial_parallel(q, placements, axes, prismatic, tool, want_jac, want_pose, Jout,
                     Tout):  # pragma: no cover - compiled
    # the same loop on numba's threads, _BLOCK configurations at a time
    B = q.shape[0]
    for k in prange((B + _BLOCK - 1) // _BLOCK):
        _serial_range(q, k * _BLOCK, min(B, (k + 1) * _BLOCK), placements, axes, prismatic,
                      tool, want_jac, want_pose, Jout, Tout)


def serial_kinematics(
    q: NDArray[np.float64], placements: NDArray[np.float64], axes: NDArray[np.float64],
    prismatic: NDArray[np.bool_], tool: NDArray[np.float64], *, jacobian: bool = True,
    poses: bool = True,
) -> tuple[NDArray[np.float64] | None, NDArray[np.float64] | None]:
    """Jacobians and end-effector poses of a serial chain at a stack of configurations.

    Parameters
    ----------
    q : ndarray, shape (B, n)
        Joint values (rad or m).
    placements : ndarray, shape (n, 4, 4)
        Joint placements ``P_j`` in the parent joint's frame (the first in the world).
    axes : ndarray, shape (n, 3)
        Unit joint axes in each joint's own frame.
    prismatic : ndarray of bool, shape (n,)
    tool : ndarray, shape (4, 4)
        End-effector frame in the last joint's frame.
    jacobian, poses : bool
        Which outputs to compute.

    Returns
    -------
    J : ndarray, shape (B, 6, n), or None
        Rows ``[v; omega]`` in world axes.
    T : ndarray, shape (B, 4, 4), or None
        End-effector poses.

    Examples
    --------
    >>> P = np.stack([np.eye(4), np.eye(4)])
    >>> P[1, 0, 3] = 1.0  # planar 2R with a unit first link, tool 1 further along x
    >>> tool = np.eye(4)
    >>> tool[0, 3] = 1.0
    >>> J, T = serial_kinematics(np.array([[0.0, np.pi / 2]]), P, np.tile([0.0, 0, 1], (2, 1)),
    ...                          np.zeros(2, dtype=bool), tool)
    >>> T[0, :2, 3].round(12).tolist(), J[0, :2].round(12).tolist()
    ([1.0, 1.0], [[-1.0, -1.0], [1.0, 0.0]])
    """
    q = np.ascontiguousarray(q, dtype=np.float64)
    B, n = q.shape
    Jout = np.empty((B, 6, n) if jacobian else (0, 6, n))
    Tout = np.empty((B, 4, 4) if poses else (0, 4, 4))
    with kernel_threads(B) as parallel:
        (_serial_parallel if parallel else _serial_kernel)(
            q, np.ascontiguousarray(placements, dtype=np.float64),
            np.ascontiguousarray(axes, dtype=np.float64),
            np.ascontiguousarray(prismatic, dtype=np.bool_),
            np.ascontiguousarray(tool, dtype=np.float64), jacobian, poses, Jout, Tout)
    return (Jout if jacobian else None), (Tout if poses else None)


def _rotation_to_axis(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """A rotation ``Q`` with ``Q z = a`` (identity for ``a = z``; exact for a signed
    coordinate axis)."""
    if a[0] == 0.0 and a[1] == 0.0 and a[2] == 1.0:
        return np.eye(3)
    e = np.zeros(3)
    e[int(np.argmin(np.abs(a)))] = 1.0
    u = np.cross(a, e)
    u = u / np.linalg.norm(u)
    return np.column_stack([u, np.cross(a, u), a])


def aligned_description(
    placements: NDArray[np.float64], axes: NDArray[np.float64], tool: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
           NDArray[np.float64]]:
    """The chain with every joint axis turned to ``z`` (see the module docstring).

    Parameters
    ----------
    placements : ndarray, shape (n, 4, 4)
    axes : ndarray, shape (n, 3)
        Unit joint axes in each joint's own frame.
    tool : ndarray, shape (4, 4)

    Returns
    -------
    rotations : ndarray, shape (n, 3, 3)
        Rotations of ``P'_j``.
    translations : ndarray, shape (n, 3)
        Translations of ``P'_j``.
    tool_rotation : ndarray, shape (3, 3)
    tool_translation : ndarray, shape (3,)
    """
    placements = np.asarray(placements, dtype=np.float64)
    tool = np.asarray(tool, dtype=np.float64)
    n = placements.shape[0]
    rot = np.empty((n, 3, 3))
    trans = np.empty((n, 3))
    prev = np.eye(3)
    for j in range(n):
        Q = _rotation_to_axis(np.asarray(axes[j], dtype=np.float64))
        rot[j] = prev.T @ placements[j, :3, :3] @ Q
        trans[j] = prev.T @ placements[j, :3, 3]
        prev = Q
    return (rot, trans, np.ascontiguousarray(prev.T @ tool[:3, :3]),
            np.ascontiguousarray(prev.T @ tool[:3, 3]))


@njit(cache=True, nogil=True, inline="always")  # inlined: no reference counting per call
def _aligned_position(q, b, rot, trans, prismatic, tool_t, P):  # pragma: no cover - compiled
    # the tool point moved back to the world: x <- P'_j Z(q_j) x from the last joint on
    x0, x1, x2 = tool_t[0], tool_t[1], tool_t[2]
    for j in range(q.shape[1] - 1, -1, -1):
        qj = q[b, j]
        if prismatic[j]:
            x2 = x2 + qj
        else:
            c = math.cos(qj)
            s = math.sin(qj)
            x0, x1 = c * x0 - s * x1, s * x0 + c * x1
        x0, x1, x2 = (trans[j, 0] + (rot[j, 0, 0] * x0 + rot[j, 0, 1] * x1 + rot[j, 0, 2] * x2),
                      trans[j, 1] + (rot[j, 1, 0] * x0 + rot[j, 1, 1] * x1 + rot[j, 1, 2] * x2),
                      trans[j, 2] + (rot[j, 2, 0] * x0 + rot[j, 2, 1] * x1 + rot[j, 2, 2] * x2))
    P[b, 0] = x0
    P[b, 1] = x1
    P[b, 2] = x2


@njit(cache=True, nogil=True, inline="always")
def _aligned_pose(q, b, rot, trans, prismatic, tool_r, tool_t, T):  # pragma: no cover - compiled
    n = q.shape[1]
    r00, r01, r02 = rot[0, 0, 0], rot[0, 0, 1], rot[0, 0, 2]
    r10, r11, r12 = rot[0, 1, 0], rot[0, 1, 1], rot[0, 1, 2]
    r20, r21, r22 = rot[0, 2, 0], rot[0, 2, 1], rot[0, 2, 2]
    p0, p1, p2 = trans[0, 0], trans[0, 1], trans[0, 2]
    for j in range(n):
        if j > 0:  # T <- T P'_j
            tx, ty, tz = trans[j, 0], trans[j, 1], trans[j, 2]
            p0 = p0 + (r00 * tx + r01 * ty + r02 * tz)
            p1 = p1 + (r10 * tx + r11 * ty + r12 * tz)
            p2 = p2 + (r20 * tx + r21 * ty + r22 * tz)
            a00, a01, a02 = rot[j, 0, 0], rot[j, 0, 1], rot[j, 0, 2]
            a10, a11, a12 = rot[j, 1, 0], rot[j, 1, 1], rot[j, 1, 2]
            a20, a21, a22 = rot[j, 2, 0], rot[j, 2, 1], rot[j, 2, 2]
            r00, r01, r02 = (r00 * a00 + r01 * a10 + r02 * a20,
                             r00 * a01 + r01 * a11 + r02 * a21,
                             r00 * a02 + r01 * a12 + r02 * a22)
            r10, r11, r12 = (r10 * a00 + r11 * a10 + r12 * a20,
                             r10 * a01 + r11 * a11 + r12 * a21,
                             r10 * a02 + r11 * a12 + r12 * a22)
            r20, r21, r22 = (r20 * a00 + r21 * a10 + r22 * a20,
                             r20 * a01 + r21 * a11 + r22 * a21,
                             r20 * a02 + r21 * a12 + r22 * a22)
        qj = q[b, j]
        if prismatic[j]:  # T <- T Tz(q_j)
            p0 = p0 + qj * r02
            p1 = p1 + qj * r12
            p2 = p2 + qj * r22
        else:  # T <- T Rz(q_j): only the first two columns turn
            c = math.cos(qj)
            s = math.sin(qj)
            r00, r01 = c * r00 + s * r01, c * r01 - s * r00
            r10, r11 = c * r10 + s * r11, c * r11 - s * r10
            r20, r21 = c * r20 + s * r21, c * r21 - s * r20
    tx, ty, tz = tool_t[0], tool_t[1], tool_t[2]
    e0 = p0 + (r00 * tx + r01 * ty + r02 * tz)
    e1 = p1 + (r10 * tx + r11 * ty + r12 * tz)
    e2 = p2 + (r20 * tx + r21 * ty + r22 * tz)
    for c in range(3):
        T[b, 0, c] = r00 * tool_r[0, c] + r01 * tool_r[1, c] + r02 * tool_r[2, c]
        T[b, 1, c] = r10 * tool_r[0, c] + r11 * tool_r[1, c] + r12 * tool_r[2, c]
        T[b, 2, c] = r20 * tool_r[0, c] + r21 * tool_r[1, c] + r22 * tool_r[2, c]
        T[b, 3, c] = 0.0
    T[b, 0, 3] = e0
    T[b, 1, 3] = e1
    T[b, 2, 3] = e2
    T[b, 3, 3] = 1.0


@njit(cache=True, nogil=True)
def _aligned_serial(q, rot, trans, prismatic, tool_r, tool_t, want_pose, P,
                    T):  # pragma: no cover - compiled
    if want_pose:
        for b in range(q.shape[0]):
            _aligned_pose(q, b, rot, trans, prismatic, tool_r, tool_t, T)
    else:
        for b in range(q.shape[0]):
            _aligned_position(q, b, rot, trans, prismatic, tool_t, P)


@njit(cache=True, nogil=True, parallel=True)
def _aligned_parallel(q, rot, trans, prismatic, tool_r, tool_t, want_pose, P,
                      T):  # pragma: no cover - compiled
    if want_pose:
        for b in prange(q.shape[0]):
            _aligned_pose(q, b, rot, trans, prismatic, tool_r, tool_t, T)
    else:
        for b in prange(q.shape[0]):
            _aligned_position(q, b, rot, trans, prismatic, tool_t, P)


def serial_poses(
    q: NDArray[np.float64], placements: NDArray[np.float64], axes: NDArray[np.float64],
    prismatic: NDArray[np.bool_], tool: NDArray[np.float64], *, poses: bool = True,
) -> NDArray[np.float64]:
    """End-effector poses (or positions) of a serial chain at a stack of configurations.

    The chain is described as for :func:`serial_kinematics`; the values equal its poses to
    rounding. Large stacks run on numba's threads.

    Parameters
    ----------
    q : ndarray, shape (B, n)
        Joint values (rad or m), ``n >= 1``.
    placements : ndarray, shape (n, 4, 4)
    axes : ndarray, shape (n, 3)
    prismatic : ndarray of bool, shape (n,)
    tool : ndarray, shape (4, 4)
    poses : bool
        Full poses (default) or end-effector positions only.

    Returns
    -------
    ndarray, shape (B, 4, 4) or (B, 3)

    Examples
    --------
    >>> P = np.stack([np.eye(4), np.eye(4)])
    >>> P[1, 0, 3] = 1.0  # planar 2R with a unit first link, tool 1 further along x
    >>> tool = np.eye(4)
    >>> tool[0, 3] = 1.0
    >>> serial_poses(np.array([[0.0, np.pi / 2]]), P, np.tile([0.0, 0, 1], (2, 1)),
    ...              np.zeros(2, dtype=bool), tool, poses=False).round(12).tolist()
    [[1.0, 1.0, 0.0]]
    """
    q = np.ascontiguousarray(q, dtype=np.float64)
    B, n = q.shape
    if n < 1:
        raise ValueError(f"q must hold at least one joint value per configuration, got shape "
                         f"{q.shape}")
    rot, trans, tool_r, tool_t = aligned_description(placements, axes, tool)
    P = np.empty((0, 3) if poses else (B, 3))
    T = np.empty((B, 4, 4) if poses else (0, 4, 4))
    with kernel_threads(B) as parallel:
        (_aligned_parallel if parallel else _aligned_serial)(
            q, rot, trans, np.ascontiguousarray(prismatic, dtype=np.bool_), tool_r, tool_t,
            poses, P, T)
    return T if poses else P
