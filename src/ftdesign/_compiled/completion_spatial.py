"""Compiled damped-least-squares step of the spatial post-lock search (the ``fast`` extra).

One item is one configuration on its way to its target pose: from its Jacobian and pose
(computed by the chain), the task error, and the projected damped least-squares step inside
its box, with the joints the step would push out of the box clamped at it and their columns
dropped (at most three passes), and the step scaled into the trust region. The arithmetic is
that of the numpy route of :func:`ftdesign.completion.spatial._solve`, item by item; the
serial and the ``parallel=True`` kernel share it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from ._threads import kernel_threads

__all__ = ["dls_steps"]


@njit(cache=True, nogil=True, inline="always")
def _item(b, J, T, target, q, lo, hi, m, full, damping, trust, out_q, err
          ):  # pragma: no cover - compiled
    n = q.shape[1]
    e = np.empty(m)
    for r in range(3):
        e[r] = target[b, r, 3] - T[b, r, 3]
    if full:
        w0 = 0.0
        w1 = 0.0
        w2 = 0.0
        for c in range(3):
            ax, ay, az = T[b, 0, c], T[b, 1, c], T[b, 2, c]
            bx, by, bz = target[b, 0, c], target[b, 1, c], target[b, 2, c]
            w0 += ay * bz - az * by
            w1 += az * bx - ax * bz
            w2 += ax * by - ay * bx
        e[3] = 0.5 * w0
        e[4] = 0.5 * w1
        e[5] = 0.5 * w2
    big = 0.0
    for r in range(m):
        big = max(big, abs(e[r]))
    err[b] = big
    free = np.empty(n, dtype=np.bool_)
    dq = np.zeros(n)
    for j in range(n):
        free[j] = hi[b, j] > lo[b, j]
    A = np.empty((m, m))
    L = np.empty((m, m))
    y = np.empty(m)
    resid = np.empty(m)
    for _pass in range(3):
        for r in range(m):
            s = e[r]
            for j in range(n):
                if not free[j]:
                    s -= J[b, r, j] * dq[j]
            resid[r] = s
            for c in range(r + 1):
                s = 0.0
                for j in range(n):
                    if free[j]:
                        s += J[b, r, j] * J[b, c, j]
                A[r, c] = s
            A[r, r] += damping
        for r in range(m):  # Cholesky A = L L^T, then two triangular solves
            for c in range(r + 1):
                s = A[r, c]
                for t in range(c):
                    s -= L[r, t] * L[c, t]
                if r == c:
                    L[r, r] = math.sqrt(max(s, 1e-300))
                else:
                    L[r, c] = s / L[c, c]
        for r in range(m):
            s = resid[r]
            for t in range(r):
                s -= L[r, t] * y[t]
            y[r] = s / L[r, r]
        for r in range(m - 1, -1, -1):
            s = y[r]
            for t in range(r + 1, m):
                s -= L[t, r] * y[t]
            y[r] = s / L[r, r]
        out = False
        for j in range(n):
            if free[j]:
                s = 0.0
                for r in range(m):
                    s += J[b, r, j] * y[r]
                dq[j] = s
        for j in range(n):
            if free[j]:
                new = q[b, j] + dq[j]
                if new < lo[b, j] or new > hi[b, j]:
                    dq[j] = min(max(new, lo[b, j]), hi[b, j]) - q[b, j]
                    free[j] = False
                    out = True
        if not out:
            break
    top = 0.0
    for j in range(n):
        top = max(top, abs(dq[j]))
    scale = 1.0 if top <= trust else trust / top
    for j in range(n):
        out_q[b, j] = min(max(q[b, j] + dq[j] * scale, lo[b, j]), hi[b, j])


@njit(cache=True, nogil=True)
def _serial(J, T, target, q, lo, hi, m, full, damping, trust, out_q, err
            ):  # pragma: no cover - compiled
    for b in range(q.shape[0]):
        _item(b, J, T, target, q, lo, hi, m, full, damping, trust, out_q, err)


@njit(cache=True, nogil=True, parallel=True)
def _parallel(J, T, target, q, lo, hi, m, full, damping, trust, out_q, err
              ):  # pragma: no cover - compiled
    for b in prange(q.shape[0]):
        _item(b, J, T, target, q, lo, hi, m, full, damping, trust, out_q, err)


def dls_steps(J: NDArray[np.float64], T: NDArray[np.float64], target: NDArray[np.float64],
              q: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64],
              full: bool, damping: float, trust: float
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """One projected damped least-squares step of every item, and its task error before it.

    Parameters
    ----------
    J : ndarray, shape (B, 6, n)
        Jacobians, rows ``[v; omega]``.
    T, target : ndarray, shape (B, 4, 4)
        Reached and target poses.
    q, lo, hi : ndarray, shape (B, n)
        Configurations and their boxes (``lo = hi``: frozen).
    full : bool
        Pose (6 task rows) rather than position (3).
    damping, trust : float
        Added to the diagonal of ``J J^T``; the largest joint change of a step.

    Returns
    -------
    q_new : ndarray, shape (B, n)
    err : ndarray, shape (B,)
        Largest absolute task error at ``q``.
    """
    B = q.shape[0]
    out_q = np.empty_like(q)
    err = np.empty(B)
    args = (np.ascontiguousarray(J, dtype=np.float64), np.ascontiguousarray(T, dtype=np.float64),
            np.ascontiguousarray(target, dtype=np.float64),
            np.ascontiguousarray(q, dtype=np.float64), np.ascontiguousarray(lo, dtype=np.float64),
            np.ascontiguousarray(hi, dtype=np.float64), 6 if full else 3, bool(full),
            float(damping), float(trust), out_q, err)
    with kernel_threads(B) as parallel:
        (_parallel if parallel else _serial)(*args)
    return out_q, err
