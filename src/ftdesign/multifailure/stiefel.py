"""Batched Riemannian BFGS and L-BFGS on the Stiefel manifold of orthonormal frames.

A point is an ``n x p`` matrix ``X`` with ``X^T X = I`` (a stack of them, shape
``(B, n, p)``, is optimized at once, each member independently). The metric is the one
inherited from the Euclidean space of matrices; the Riemannian gradient is the tangent
projection ``G - X sym(X^T G)`` of the Euclidean gradient ``G``, the retraction is the
orthonormal factor of a QR decomposition with the signs fixed so that ``R`` has a
positive diagonal, and vectors are transported by projecting them onto the new tangent
space. With these the limited-memory BFGS method of Nocedal and Wright (Algorithm 7.4,
with a backtracking Armijo line search) carries over to the manifold (Absil, Mahony and
Sepulchre, "Optimization Algorithms on Matrix Manifolds", 2008, Ch. 4 and 8; Huang,
Gallivan and Absil, SIAM J. Optim. 25(3), 2015). Small problems keep a dense
inverse-Hessian approximation (Riemannian BFGS), transported by projecting it from both
sides; large ones use the limited-memory two-loop recursion.

The fault-tolerance objectives of :mod:`ftdesign.multifailure.objective` are invariant
under ``X -> X R`` for orthogonal ``R``; for such functions ``X^T G`` is symmetric and
the tangent projection is the horizontal projection ``G - X X^T G`` of the Grassmann
quotient, so nothing is wasted on the gauge directions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..exceptions import warn_not_converged
from ..tolerances import RTOL_CURVATURE

__all__ = [
    "StiefelResult",
    "random_stiefel",
    "project_tangent",
    "retract_qr",
    "maximize_on_stiefel",
]

#: Armijo sufficient-increase constant of the backtracking line search.
ARMIJO_C1 = 1e-4
#: Halvings of the step tried before a member's line search gives up.
MAX_BACKTRACKS = 40
#: Largest ``n p`` for which a dense inverse-Hessian approximation is kept per member.
DENSE_MAX_DIM = 400

#: ``fun(X) -> (values (B,), euclidean_gradients (B, n, p))``; maximized.
ValueAndGradient = Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.float64]]]


@dataclass(frozen=True)
class StiefelResult:
    """Result of :func:`maximize_on_stiefel` for a stack of ``B`` starts.

    Attributes
    ----------
    X : ndarray, shape (B, n, p)
        Final points (orthonormal columns).
    value : ndarray, shape (B,)
        Objective at ``X``.
    gradient_norm : ndarray, shape (B,)
        Norm of the Riemannian gradient at ``X``.
    iterations : ndarray of int, shape (B,)
        Accepted steps of each member.
    converged : ndarray of bool, shape (B,)
        True where a stopping test (gradient or progress) held, false where the iteration
        limit was reached.
    """

    X: NDArray[np.float64]
    value: NDArray[np.float64]
    gradient_norm: NDArray[np.float64]
    iterations: NDArray[np.intp]
    converged: NDArray[np.bool_]


def random_stiefel(n: int, p: int, size: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """Haar-distributed random points of the Stiefel manifold ``St(n, p)``.

    Parameters
    ----------
    n, p : int
        Frame shape, ``1 <= p <= n``.
    size : int
        Number of points.
    rng : numpy.random.Generator

    Returns
    -------
    ndarray, shape (size, n, p)

    Examples
    --------
    >>> X = random_stiefel(4, 2, 3, np.random.default_rng(0))
    >>> bool(np.allclose(np.swapaxes(X, -1, -2) @ X, np.eye(2)))
    True
    """
    return _qf(rng.standard_normal((size, n, p)))


def _qf(A: NDArray[np.float64]) -> NDArray[np.float64]:
    """Orthonormal QR factor with the signs making ``diag(R)`` non-negative."""
    Q, R = np.linalg.qr(A)
    d = np.sign(np.diagonal(R, axis1=-2, axis2=-1))
    d[d == 0] = 1.0
    return Q * d[..., None, :]


def project_tangent(X: NDArray[np.float64], Z: NDArray[np.float64]) -> NDArray[np.float64]:
    """Orthogonal projection of ``Z`` onto the tangent space of the Stiefel manifold at ``X``.

    Parameters
    ----------
    X : ndarray, shape (..., n, p)
        Points with orthonormal columns.
    Z : ndarray, shape (..., n, p)

    Returns
    -------
    ndarray, shape (..., n, p)
        ``Z - X sym(X^T Z)``.

    Examples
    --------
    >>> X = np.eye(3)[:, :1]
    >>> project_tangent(X, np.ones((3, 1))).ravel().tolist()
    [0.0, 1.0, 1.0]
    """
    XtZ = np.swapaxes(X, -1, -2) @ Z
    return Z - X @ (0.5 * (XtZ + np.swapaxes(XtZ, -1, -2)))


def retract_qr(X: NDArray[np.float64], D: NDArray[np.float64]) -> NDArray[np.float64]:
    """QR retraction ``qf(X + D)`` (signs fixed so that ``R`` has a positive diagonal).

    Parameters
    ----------
    X : ndarray, shape (..., n, p)
    D : ndarray, shape (..., n, p)
        Tangent vectors at ``X``.

    Returns
    -------
    ndarray, shape (..., n, p)
    """
    return _qf(X + D)


def _inner(A: NDArray[np.float64], B: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.einsum("...ij,...ij->...", A, B)


def maximize_on_stiefel(
    fun: ValueAndGradient,
    X0: NDArray[np.float64],
    *,
    maxiter: int = 500,
    gtol: float = 1e-10,
    ftol: float = 1e-15,
    memory: int | None = None,
) -> StiefelResult:
    """Maximize ``fun`` from each start of a stack with Riemannian (L-)BFGS.

    Parameters
    ----------
    fun : callable
        ``fun(X) -> (f, G)`` with ``X`` of shape ``(b, n, p)``, ``f`` of shape ``(b,)`` and
        the Euclidean gradient ``G`` of shape ``(b, n, p)``; it is called on subsets of the
        stack, so it must treat every member independently.
    X0 : ndarray, shape (B, n, p)
        Starting points (orthonormal columns).
    maxiter : int
        Largest number of iterations.
    gtol : float
        A member stops when the norm of its Riemannian gradient falls to ``gtol``.
    ftol : float
        A member stops when a step increases ``f`` by at most ``ftol * max(1, |f|)``, or
        when its line search finds no increase.
    memory : int, optional
        Number of stored curvature pairs of limited-memory BFGS. ``None`` (default) keeps
        a dense inverse-Hessian approximation of size ``(n p)^2`` per member when
        ``n p <= DENSE_MAX_DIM``, and uses ``memory = 10`` otherwise. The dense
        approximation is transported by projecting it from both sides.

    Returns
    -------
    StiefelResult

    Warns
    -----
    ConvergenceWarning
        If no start met ``gtol`` or ``ftol`` within ``maxiter`` iterations.

    Examples
    --------
    The largest eigenvector of a symmetric matrix maximizes ``x^T A x`` on the sphere:

    >>> A = np.diag([1.0, 3.0, 2.0])
    >>> f = lambda X: (np.einsum("bip,ij,bjp->b", X, A, X), 2 * A @ X)
    >>> res = maximize_on_stiefel(f, random_stiefel(3, 1, 2, np.random.default_rng(1)))
    >>> res.value.round(10).tolist()
    [3.0, 3.0]
    """
    X = np.array(X0, dtype=float)
    B, n, p = X.shape
    dim = n * p
    if memory is None and dim > DENSE_MAX_DIM:
        memory = 10
    f, G = fun(X)
    g = project_tangent(X, G)
    if memory is None:
        H = np.broadcast_to(np.eye(dim), (B, dim, dim)).copy()
        state = None
    else:
        H = None
        state = _LbfgsMemory(B, memory, n, p)
    updated = np.zeros(B, dtype=bool)  # has the approximation been scaled yet?
    iters = np.zeros(B, dtype=np.intp)
    active = np.ones(B, dtype=bool)
    converged = np.zeros(B, dtype=bool)
    for _ in range(maxiter):
        gnorm = np.sqrt(_inner(g, g))
        done = active & (gnorm <= gtol)
        converged |= done
        active &= ~done
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        if H is not None:
            d = (H[idx] @ g[idx].reshape(-1, dim, 1)).reshape(-1, n, p)
        else:
            d = state.direction(idx, g[idx])
        slope = _inner(g[idx], d)
        bad = ~(slope > 0)
        d[bad] = g[idx][bad]
        slope[bad] = _inner(g[idx][bad], g[idx][bad])
        # Backtracking Armijo line search, every member with its own step.
        t = np.ones(idx.size)
        accepted = np.zeros(idx.size, dtype=bool)
        Xn = X[idx].copy()
        fn = f[idx].copy()
        Gn = G[idx].copy()
        for _ in range(MAX_BACKTRACKS):
            todo = np.flatnonzero(~accepted)
            if todo.size == 0:
                break
            Xt = retract_qr(X[idx[todo]], t[todo, None, None] * d[todo])
            ft, Gt = fun(Xt)
            ok = ft >= f[idx[todo]] + ARMIJO_C1 * t[todo] * slope[todo]
            acc = todo[ok]
            Xn[acc], fn[acc], Gn[acc] = Xt[ok], ft[ok], Gt[ok]
            accepted[acc] = True
            t[todo[~ok]] *= 0.5
        stalled = idx[~accepted]
        converged[stalled] = True
        active[stalled] = False
        acc = np.flatnonzero(accepted)
        if acc.size == 0:
            continue
        ia = idx[acc]
        Xa = Xn[acc]
        gain = fn[acc] - f[ia]
        gn = project_tangent(Xa, Gn[acc])
        s = project_tangent(Xa, t[acc, None, None] * d[acc])
        # Curvature pair of -f: (s, y) with y = -(g_new - transported g_old).
        y = project_tangent(Xa, g[ia]) - gn
        sy = _inner(s, y)
        keep = sy > RTOL_CURVATURE * np.sqrt(_inner(s, s) * _inner(y, y))
        if H is not None:
            H[ia] = _transport_dense(Xa, H[ia])
            H[ia[keep]] = _bfgs_update(H[ia[keep]], s[keep].reshape(-1, dim),
                                       y[keep].reshape(-1, dim), sy[keep],
                                       first=~updated[ia[keep]])
        else:
            state.transport(ia, Xa)
            state.push(ia[keep], s[keep], y[keep], sy[keep])
        updated[ia[keep]] = True
        X[ia], f[ia], G[ia], g[ia] = Xa, fn[acc], Gn[acc], gn
        iters[ia] += 1
        small = gain <= ftol * np.maximum(1.0, np.abs(fn[acc]))
        converged[ia[small]] = True
        active[ia[small]] = False
    gnorm = np.sqrt(_inner(g, g))
    if B and not np.any(converged):
        warn_not_converged("maximize_on_stiefel", f"none of the {B} starts met gtol={gtol:g} "
                           f"or ftol={ftol:g} within maxiter={maxiter} iterations (smallest "
                           f"Riemannian gradient norm {float(np.min(gnorm)):.3g}); the last "
                           f"iterates are returned")
    return StiefelResult(X=X, value=f, gradient_norm=gnorm, iterations=iters,
                         converged=converged)


def _transport_dense(X: NDArray[np.float64], H: NDArray[np.float64]) -> NDArray[np.float64]:
    """``P H P`` with ``P`` the tangent projection at ``X`` (as a ``(n p) x (n p)`` matrix)."""
    b, n, p = X.shape
    dim = n * p
    cols = project_tangent(X[:, None], H.reshape(b, dim, n, p))  # P applied to rows of H
    HP = cols.reshape(b, dim, dim)  # H symmetric: rows of H P = P applied to rows of H
    rows = project_tangent(X[:, None], np.swapaxes(HP, -1, -2).reshape(b, dim, n, p))
    return rows.reshape(b, dim, dim)


def _bfgs_update(H, s, y, sy, first):
    """Inverse BFGS update ``(I - r s y^T) H (I - r y s^T) + r s s^T``, ``r = 1 / <s, y>``.

    Where ``first`` is true the approximation is first rescaled to ``<s, y> / <y, y>``
    times itself (Nocedal and Wright, eq. 6.20).
    """
    if H.shape[0] == 0:
        return H
    yy = np.einsum("bi,bi->b", y, y)
    scale = np.where(first, sy / yy, 1.0)
    H = H * scale[:, None, None]
    r = 1.0 / sy
    Hy = np.einsum("bij,bj->bi", H, y)
    yHy = np.einsum("bi,bi->b", y, Hy)
    # Expanded form of the update, symmetric by construction.
    H = (H - r[:, None, None] * (s[:, :, None] * Hy[:, None, :] + Hy[:, :, None] * s[:, None, :])
         + ((r + r * r * yHy)[:, None, None]) * s[:, :, None] * s[:, None, :])
    return H


class _LbfgsMemory:
    """Ring buffers of curvature pairs of ``-f`` for a stack of L-BFGS members."""

    def __init__(self, B: int, memory: int, n: int, p: int):
        self.S = np.zeros((B, memory, n, p))
        self.Y = np.zeros((B, memory, n, p))
        self.rho = np.zeros((B, memory))
        self.count = np.zeros(B, dtype=np.intp)
        self.head = np.zeros(B, dtype=np.intp)
        self.memory = memory

    def direction(self, idx, g):
        return _two_loop(g, self.S[idx], self.Y[idx], self.rho[idx], self.count[idx],
                         self.head[idx])

    def transport(self, idx, X):
        self.S[idx] = project_tangent(X[:, None], self.S[idx])
        self.Y[idx] = project_tangent(X[:, None], self.Y[idx])

    def push(self, idx, s, y, sy):
        h = self.head[idx]
        self.S[idx, h], self.Y[idx, h], self.rho[idx, h] = s, y, 1.0 / sy
        self.head[idx] = (h + 1) % self.memory
        self.count[idx] = np.minimum(self.count[idx] + 1, self.memory)


def _two_loop(g, S, Y, rho, count, head):
    """L-BFGS two-loop recursion for the ascent direction ``H g`` of each member.

    ``S`` and ``Y`` hold curvature pairs of ``-f`` (so ``<s, y> > 0``); the direction
    returned is ``H g`` with ``H`` the inverse-Hessian approximation of ``-f``, an ascent
    direction of ``f``.
    """
    q = g.copy()
    b, memory = rho.shape
    alpha = np.zeros((b, memory))
    rows = np.arange(b)
    for j in range(memory):  # newest to oldest
        slot = (head - 1 - j) % memory
        use = j < count
        a = np.where(use, rho[rows, slot] * _inner(S[rows, slot], q), 0.0)
        alpha[rows, slot] = a
        q -= a[:, None, None] * Y[rows, slot]
    newest = (head - 1) % memory
    yy = _inner(Y[rows, newest], Y[rows, newest])
    sy = np.where(count > 0, 1.0 / np.where(rho[rows, newest] > 0, rho[rows, newest], 1.0), 0.0)
    gamma = np.where((count > 0) & (yy > 0), sy / np.where(yy > 0, yy, 1.0), 1.0)
    r = gamma[:, None, None] * q
    for j in range(memory - 1, -1, -1):  # oldest to newest
        slot = (head - 1 - j) % memory
        use = j < count
        beta = np.where(use, rho[rows, slot] * _inner(Y[rows, slot], r), 0.0)
        r += (np.where(use, alpha[rows, slot] - beta, 0.0))[:, None, None] * S[rows, slot]
    return r
