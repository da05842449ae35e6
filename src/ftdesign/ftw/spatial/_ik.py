"""Batched inverse-kinematics membership test: is a point reachable inside joint bounds?

The test solves ``min |f(q) - x|`` over the free joints (each inside its bounds, the other
joints held at given values) by a damped least-squares (Levenberg-Marquardt) iteration on
many problems at once, with an active set for joints at a bound (a joint at its bound is
dropped from the step when the step would push it further out). A point is declared
reachable when a configuration inside the bounds puts the end effector within ``tol`` of
it; that answer is certain (the configuration is a witness). "Not reachable" only means
that no start converged, so the test can miss reachable points but never invents one.

Every problem is iterated on its own (damping, acceptance and stopping are per problem), so
a problem's answer does not depend on which other problems share its batch. Batches of at
least ``AUTO_MIN_BATCH`` problems run the compiled twin
(:func:`ftdesign._compiled.screw.screw_solve`) when numba is installed: the same rules, the
3x3 system solved by its adjugate instead of LAPACK, so the two agree to rounding.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..._compiled import resolve_backend
from ._kinematics import ScrewChain

__all__ = ["IK_ITERATIONS", "reachable", "solve"]

#: Levenberg-Marquardt iterations per start.
IK_ITERATIONS = 30

#: Initial damping, as a fraction of the chain's size (the damping has units of length).
_DAMPING0 = 1e-2

#: Damping never falls below this fraction of the chain's size: its square stays far above
#: the rounding error of ``J J^T`` (about 1e-16 of the size squared), so the 3x3 solve
#: never meets an exactly singular matrix, even when the active joints cannot move the
#: point in some direction.
_DAMPING_MIN = 1e-5

#: An iteration that lowers the error by less than this fraction of itself is a stall...
_STALL = 1e-3

#: ... and a problem that stalls this many iterations in a row is abandoned (unreached).
_STALL_ITERATIONS = 4

#: Stationarity threshold: ``|J^T e| < _STATIONARY |J|_F |e|`` ends a problem as unreached.
_STATIONARY = 0.03

#: A joint this close to a bound (rad or m) counts as at the bound.
_AT_BOUND = 1e-12

#: Problems evaluated per block (small blocks stay in the CPU cache).
_BLOCK = 2048

#: The constants above in the order of the compiled twin
#: (:func:`ftdesign._compiled.screw.screw_solve`).
_PARAMS = np.array([_DAMPING0, _DAMPING_MIN, _STALL, _STALL_ITERATIONS, _STATIONARY,
                    _AT_BOUND])


def _dls_step(J: NDArray[np.float64], e: NDArray[np.float64],
              mu: NDArray[np.float64]) -> NDArray[np.float64]:
    """``J^T (J J^T + mu^2 I)^-1 e`` for stacks ``J (k, 3, n)``, ``e (k, 3)``, ``mu (k,)``."""
    A = J @ np.swapaxes(J, 1, 2)
    A[:, [0, 1, 2], [0, 1, 2]] += (mu * mu)[:, None]
    y = np.linalg.solve(A, e[..., None])[..., 0]
    return np.einsum("kan,ka->kn", J, y)


def _solve_block(sc: ScrewChain, x: NDArray[np.float64], q: NDArray[np.float64],
                 free: NDArray[np.bool_], lo: NDArray[np.float64], hi: NDArray[np.float64],
                 tol: float, scale: float, iterations: int
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    q = np.clip(q, lo, hi)
    p, J = sc.positions_and_jacobians(q)
    J[:, :, ~free] = 0.0
    err = np.linalg.norm(x - p, axis=1)
    mu = np.full(len(q), _DAMPING0 * scale)
    live = np.ones(len(q), bool)
    slow = np.zeros(len(q), np.intp)
    for _ in range(iterations):
        act = np.flatnonzero(live & (err > tol))
        if act.size == 0:
            break
        qa, Ja = q[act], J[act]
        e = x[act] - p[act]
        step = _dls_step(Ja, e, mu[act])
        blocked = ((qa <= lo + _AT_BOUND) & (step < 0)) | ((qa >= hi - _AT_BOUND) & (step > 0))
        if blocked.any():
            Ja = Ja * ~blocked[:, None, :]
            step = _dls_step(Ja, e, mu[act])
        # stationary: the residual is nearly orthogonal to every feasible motion, so the
        # iteration has reached a local minimum of the distance (the target is unreached)
        g = np.linalg.norm(np.einsum("kan,ka->kn", Ja, e), axis=1)
        jn = np.sqrt(np.einsum("kan,kan->k", Ja, Ja))
        stationary = g < _STATIONARY * jn * err[act]
        qn = np.clip(qa + step, lo, hi)
        pn, Jn = sc.positions_and_jacobians(qn)
        Jn[:, :, ~free] = 0.0
        en = np.linalg.norm(x[act] - pn, axis=1)
        better = en < err[act]
        # a stall: the error fell by less than _STALL of itself (or rose)
        slow[act] = np.where(en > (1.0 - _STALL) * err[act], slow[act] + 1, 0)
        good = act[better]
        q[good], p[good], J[good], err[good] = qn[better], pn[better], Jn[better], en[better]
        mu[good] = np.maximum(mu[good] * 0.5, _DAMPING_MIN * scale)
        bad = act[~better]
        mu[bad] = mu[bad] * 4.0
        live[act] = (slow[act] < _STALL_ITERATIONS) & ~stationary
    return q, err


def solve(sc: ScrewChain, targets: NDArray[np.float64], starts: NDArray[np.float64],
          free: NDArray[np.bool_], lower: NDArray[np.float64], upper: NDArray[np.float64],
          tol: float, *, iterations: int = IK_ITERATIONS
          ) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.float64]]:
    """Like :func:`reachable`, with the configurations found.

    Returns
    -------
    ok : ndarray of bool, shape (k,)
    q : ndarray, shape (k, n)
        A witness inside the bounds where ``ok`` (its end effector within ``tol`` of the
        target); elsewhere the best configuration of the last start tried (NaN if none).
    err : ndarray, shape (k,)
        ``|f(q) - x|`` (inf where no start was tried).
    """
    targets = np.asarray(targets, float)
    starts = np.asarray(starts, float)
    k, s, n = starts.shape
    lo = np.where(free, lower, -np.inf)
    hi = np.where(free, upper, np.inf)
    scale = float(sc.reach_radii()[sc.revolute].max(initial=0.0)) or 1.0
    ok = np.zeros(k, bool)
    q = np.full((k, n), np.nan)
    err = np.full(k, np.inf)
    compiled = resolve_backend("auto", batch=k) == "numba"
    for j in range(s):
        todo = np.flatnonzero(~ok & np.all(np.isfinite(starts[:, j]), axis=1))
        if compiled and todo.size:
            from ..._compiled.screw import screw_solve

            qb, eb = screw_solve(targets[todo], starts[todo, j], free, lo, hi, tol, scale,
                                 iterations, _PARAMS, sc.directions, sc.points, sc.revolute,
                                 sc.tip)
            q[todo], err[todo] = qb, eb
            ok[todo] = eb <= tol
            continue
        for a in range(0, todo.size, _BLOCK):
            rows = todo[a:a + _BLOCK]
            qb, eb = _solve_block(sc, targets[rows], starts[rows, j].copy(), free, lo, hi,
                                  tol, scale, iterations)
            q[rows], err[rows] = qb, eb
            ok[rows] = eb <= tol
    return ok, q, err


def reachable(sc: ScrewChain, targets: NDArray[np.float64], starts: NDArray[np.float64],
              free: NDArray[np.bool_], lower: NDArray[np.float64], upper: NDArray[np.float64],
              tol: float, *, iterations: int = IK_ITERATIONS) -> NDArray[np.bool_]:
    """Whether each target is reachable from one of its starts, joints inside bounds.

    Parameters
    ----------
    sc : ScrewChain
    targets : ndarray, shape (k, 3)
    starts : ndarray, shape (k, s, n)
        Start configurations, tried in order until one converges; a row of NaN is skipped.
        The joints that are not ``free`` keep their start values.
    free : ndarray of bool, shape (n,)
    lower, upper : ndarray, shape (n,)
        Bounds of the free joints (``-inf`` / ``inf`` allowed).
    tol : float
        Distance under which a target counts as reached.
    iterations : int

    Returns
    -------
    ndarray of bool, shape (k,)

    Examples
    --------
    >>> sc = ScrewChain(np.array([[0.0, 0.0, 1.0]] * 2), np.array([[0.0, 0, 0], [1.0, 0, 0]]),
    ...                 np.array([True, True]), np.array([2.0, 0.0, 0.0]))
    >>> x = np.array([[0.0, 1.5, 0.0], [0.0, 3.0, 0.0]])  # inside and beyond the reach
    >>> reachable(sc, x, np.zeros((2, 1, 2)), np.array([True, True]),
    ...           np.full(2, -np.inf), np.full(2, np.inf), 1e-9).tolist()
    [True, False]
    """
    return solve(sc, targets, starts, free, lower, upper, tol, iterations=iterations)[0]
