"""Optimally fault-tolerant isotropic revolute Jacobians for given weights (Section III.C).

For weights ``w`` the optimal ``6 x n`` Jacobian is isotropic with ``sigma = sqrt(n / 3)``
(eq. 21) and has an orthonormal null-space basis with row norms ``nu = sqrt(r) w / ||w||``
(eq. 15; ``r = n - 6``). With revolute columns parameterized by eq. (22) and their linear
velocity norms fixed by eq. (23), the unknowns are ``3 (n - 1)`` angles (one joint fixes
the rotational gauge) and the equations are ``J J^T = sigma^2 I``: 21 entries of which 18
are independent. For ``n = 7`` the system is square (18 x 18): for given weights it has
finitely many solutions modulo the gauge, and real ones exist only for some weights (see
:mod:`ftdesign.spatial7r.nearest` and ``docs/7r.md``).

The solver is Levenberg-Marquardt (MINPACK ``lmder``, analytic Jacobian) from seeded random
starts; it stops at the first start whose residual is below :data:`ATOL_EXACT_7R`. With
the compiled residuals (numba, the ``fast`` extra) ``lmder`` itself is compiled too
(:func:`ftdesign._compiled.spatial7r.lmder`, MINPACK's iterates; for 7 joints scipy's bit
for bit); otherwise it runs through :func:`scipy.optimize.leastsq` (:func:`lm_fit`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import leastsq

from ..checks import check_count
from ..exceptions import warn_not_converged
from ..limits import MAX_JOINTS_7R
from ..probabilities import normalized_weights
from ..progress import ProgressCallback, no_progress
from ..tolerances import ATOL_EXACT_7R, LM_TOL
from ._residual import IsotropyProblem, row_norms_from_weights
from .parameterization import (
    TASK_DIM,
    angles_from_columns,
    columns_from_angles,
    linear_velocity_norms,
    revolute_defect,
    spatial_sigma,
)

__all__ = [
    "ATOL_EXACT_7R",
    "DEFAULT_STARTS",
    "RevoluteIsotropicSolution",
    "solve_revolute_isotropic",
    "isotropy_defect",
    "achieved_weights",
    "check_spatial_weights",
]

#: Default number of random starts of the exact solve (for the Section III.C weights about
#: one start in 70 converges; the solve stops at the first that does).
DEFAULT_STARTS = 256

#: Largest number of residual evaluations per Levenberg-Marquardt run, per unknown
#: (converging runs of the 7R problem need fewer than 7 per unknown; the cap bounds the
#: time lost on starts that stall in a local minimum).
LM_MAX_NFEV_PER_UNKNOWN = 12

#: Number of the best non-exact starts kept as starting points of the nearest search.
CANDIDATES_KEPT = 4

#: MINPACK's step bound factor (the initial trust region is this times the scaled norm of
#: the start), scipy's default.
LM_FACTOR = 100.0


@dataclass(frozen=True)
class RevoluteIsotropicSolution:
    """Result of :func:`solve_revolute_isotropic`.

    Attributes
    ----------
    jacobian : ndarray, shape (6, n)
        Rows ``[v; omega]``. When ``exact`` it is isotropic with ``sigma``, its columns
        are revolute and its null space has the target row norms. Otherwise it is the best
        least-squares point found, which is none of these exactly.
    angles : ndarray, shape (n, 3)
        ``(alpha_i, beta_i, gamma_i)`` of eq. (22), radians.
    sigma : float
        ``sqrt(n / 3)``.
    weights_target : ndarray, shape (n,)
        Requested weights, normalized to sum to one (eq. 4).
    weights : ndarray, shape (n,)
        Weights for which ``jacobian`` is optimal: the null-space row norms of
        ``jacobian``, normalized to sum to one.
    row_norms_target, row_norms : ndarray, shape (n,)
        Target and achieved row norms of the orthonormal null-space basis.
    residual : float
        :func:`isotropy_defect` of ``jacobian`` with respect to ``row_norms_target``.
    exact : bool
        ``residual <= ATOL_EXACT_7R``.
    starts : int
        Random starts run (the solve stops at the first exact one).
    best_start : int
        0-based index of the start that produced the result.
    """

    jacobian: NDArray[np.float64]
    angles: NDArray[np.float64]
    sigma: float
    weights_target: NDArray[np.float64]
    weights: NDArray[np.float64]
    row_norms_target: NDArray[np.float64]
    row_norms: NDArray[np.float64]
    residual: float
    exact: bool
    starts: int
    best_start: int


def check_spatial_weights(weights: ArrayLike, name: str = "weights") -> NDArray[np.float64]:
    """Validate the failure weights of a redundant spatial robot (``n >= 7``).

    Parameters
    ----------
    weights : array_like, shape (n,)
        Non-negative, any scale, not all zero (for probabilities ``p``:
        :func:`ftdesign.probabilities.weights_from_probabilities`).
    name : str
        Argument name used in error messages.

    Returns
    -------
    ndarray, shape (n,)
        The weights of eq. (4), summing to one
        (:func:`ftdesign.probabilities.normalized_weights`).

    Examples
    --------
    >>> check_spatial_weights([1, 1, 1, 1, 1, 1, 2]).round(3).tolist()
    [0.125, 0.125, 0.125, 0.125, 0.125, 0.125, 0.25]
    """
    w = normalized_weights(weights, name=name)
    if w.size <= TASK_DIM:
        raise ValueError(
            f"{name} must have one value per joint of a redundant spatial robot "
            f"(at least 7), got {w.size}"
        )
    if w.size > MAX_JOINTS_7R:
        raise ValueError(f"{name}: the spatial revolute solver handles 7 to {MAX_JOINTS_7R} "
                         f"joints, got {w.size}")
    return w


def isotropy_defect(J: ArrayLike, row_norms: ArrayLike) -> float:
    """Largest violation of the conditions of an optimal isotropic revolute Jacobian.

    The maximum of ``|J J^T / sigma^2 - I|`` (``sigma^2 = n / 3``), of
    :func:`revolute_defect`, and of ``| ||j_i||^2 / sigma^2 - (1 - nu_i^2) |`` (the column
    norms that make ``nu`` the null-space row norms, eq. 17 and 23).

    Parameters
    ----------
    J : array_like, shape (6, n)
    row_norms : array_like, shape (n,)

    Returns
    -------
    float

    Examples
    --------
    >>> J = columns_from_angles(np.zeros((7, 3)), np.ones(7))
    >>> isotropy_defect(J, np.full(7, 7 ** -0.5)) > 1
    True
    """
    A = np.asarray(J, dtype=float)
    nu = np.asarray(row_norms, dtype=float)
    s2 = A.shape[1] / 3.0
    iso = np.max(np.abs(A @ A.T / s2 - np.eye(A.shape[0])))
    cols = np.max(np.abs(np.sum(A**2, axis=0) / s2 - (1.0 - nu**2)))
    return float(max(iso, cols, revolute_defect(A)))


def achieved_weights(J: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Null-space row norms of ``J`` and the weights they are optimal for.

    Parameters
    ----------
    J : array_like, shape (6, n)

    Returns
    -------
    row_norms : ndarray, shape (n,)
        Row norms of an orthonormal basis of the null space (from the SVD).
    weights : ndarray, shape (n,)
        ``row_norms / sum(row_norms)``: for an isotropic ``J`` the weights whose optimal
        null space (eq. 15 and 29, unclamped) ``J`` has.
    """
    A = np.asarray(J, dtype=float)
    _, _, vt = np.linalg.svd(A)
    nu = np.linalg.norm(vt[TASK_DIM:], axis=0)
    return nu, normalized_weights(nu, name="null-space row norms")


def _positive_null_vector(J: NDArray[np.float64]) -> NDArray[np.float64]:
    """Flip columns so that a one-dimensional null space is spanned by a vector >= 0."""
    _, _, vt = np.linalg.svd(J)
    if J.shape[1] - TASK_DIM != 1:
        return J
    nvec = vt[-1]
    signs = np.where(nvec < 0, -1.0, 1.0)
    return J * signs


def finish_solution(
    J: NDArray[np.float64],
    w: NDArray[np.float64],
    nu_target: NDArray[np.float64],
    starts: int,
    best_start: int,
) -> RevoluteIsotropicSolution:
    """Canonical signs, achieved weights and the independent residual of a solution."""
    J = _positive_null_vector(J)
    angles, _ = angles_from_columns(J)
    nu, w_achieved = achieved_weights(J)
    res = isotropy_defect(J, nu_target)
    return RevoluteIsotropicSolution(
        jacobian=J,
        angles=angles,
        sigma=spatial_sigma(J.shape[1]),
        weights_target=w,
        weights=w_achieved,
        row_norms_target=nu_target,
        row_norms=nu,
        residual=res,
        exact=bool(res <= ATOL_EXACT_7R),
        starts=starts,
        best_start=best_start,
    )


def multistart_setup(
    starts: int, seed: int | np.random.Generator, progress: ProgressCallback | None
) -> tuple[int, ProgressCallback, np.random.Generator]:
    """Checked number of starts, the progress callback and the generator of a multi-start
    search (shared by :func:`solve_revolute_isotropic` and
    :func:`~ftdesign.spatial7r.nearest_realizable`)."""
    from ..limits import MAX_STARTS

    return (check_count(starts, "starts", maximum=MAX_STARTS), progress or no_progress,
            np.random.default_rng(seed))


def lm_fit(fun: Any, jac: Any, x0: NDArray[np.float64], args: tuple,
           max_nfev: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Levenberg-Marquardt with an analytic Jacobian; returns the end point and its residual.

    MINPACK ``lmder`` with the tolerances :data:`~ftdesign.tolerances.LM_TOL`, step bound
    factor :data:`LM_FACTOR` and scaling by the Jacobian's column norms: the very call
    ``scipy.optimize.least_squares(method="lm")`` makes (scipy >= 1.16), without the
    wrappers it runs around every evaluation, which cost more than the 7R residual itself.
    The reference of the compiled ``lmder`` (:func:`ftdesign._compiled.spatial7r.lmder`).
    """
    x, _, info, _, _ = leastsq(fun, x0, args=args, Dfun=jac, full_output=True, col_deriv=0,
                               ftol=LM_TOL, xtol=LM_TOL, gtol=LM_TOL, maxfev=int(max_nfev),
                               factor=LM_FACTOR, diag=None)
    return x, info["fvec"]


def solve_angles(
    problem: IsotropyProblem, x0: NDArray[np.float64], v_norms: NDArray[np.float64]
) -> tuple[NDArray[np.float64], float]:
    """One Levenberg-Marquardt solve from ``x0``; returns the angles and max |residual|.

    Compiled when ``problem`` has the compiled residuals, through scipy otherwise: for 7
    joints the same iterates either way (``tests/_compiled/test_spatial7r.py``).
    """
    max_nfev = LM_MAX_NFEV_PER_UNKNOWN * x0.size
    if problem._kernels is not None:
        x, fun = problem.fit(x0, v_norms, LM_TOL, max_nfev, LM_FACTOR)
    else:
        x, fun = lm_fit(problem.residual, problem.jacobian_angles, x0, (v_norms,), max_nfev)
    return x, float(np.max(np.abs(fun)))


def solve_revolute_isotropic(
    weights: ArrayLike,
    *,
    seed: int | np.random.Generator = 0,
    starts: int = DEFAULT_STARTS,
    progress: ProgressCallback | None = None,
) -> RevoluteIsotropicSolution:
    """Optimally fault-tolerant isotropic revolute ``6 x n`` Jacobian for given weights.

    Parameters
    ----------
    weights : array_like, shape (n,)
        Failure weights of the ``n >= 7`` joints: any non-negative scale, normalized to
        sum to one (for probabilities: ``weights_from_probabilities``, eq. 4).
    seed : int or numpy.random.Generator
        Seed of the random starts; the result is deterministic for a given seed.
    starts : int
        Largest number of random starts.
    progress : callable, optional
        ``progress(done, total)`` after each start.

    Returns
    -------
    RevoluteIsotropicSolution
        ``exact`` tells whether a solution was found; if not, the best least-squares
        point is returned (use :func:`ftdesign.spatial7r.nearest_realizable` for the
        nearest weights that are realizable).

    Raises
    ------
    ValueError
        If the weights are invalid or fewer than 7, or ``starts < 1``.

    Warns
    -----
    ConvergenceWarning
        If no start converged to an exact design (weights outside the closed-form norm
        bound return without a warning: no start is run).

    Examples
    --------
    >>> s = solve_revolute_isotropic([1, 2, 3, 4, 5, 6, 7], seed=0)
    >>> s.exact, round(s.sigma ** 2, 9)
    (True, 2.333333333)
    """
    w = check_spatial_weights(weights)
    starts, progress, rng = multistart_setup(starts, seed, progress)
    n = w.size
    r = n - TASK_DIM
    nu = row_norms_from_weights(w, r)
    try:
        s = linear_velocity_norms(nu)
    except ValueError:
        # Some joint needs ||v_i||^2 < 0: no revolute column exists (closed form).
        progress(starts, starts)
        return _infeasible_by_norm(w, nu, rng)
    problem = IsotropyProblem(n, gauge=int(np.argmax(s)))
    x0s = rng.uniform(-np.pi, np.pi, size=(starts, 3 * (n - 1)))
    run = multistart_exact(problem, x0s, s, progress)
    if run.residual > ATOL_EXACT_7R:
        warn_not_converged("solve_revolute_isotropic", f"no start of {run.done} reached an "
                           f"exact design (smallest residual {run.residual:.3g} > "
                           f"{ATOL_EXACT_7R:g}); the best least-squares point is returned "
                           f"(nearest_realizable finds the nearest realizable weights)")
    J = columns_from_angles(problem.angles(run.x), s)
    return finish_solution(J, w, nu, run.done, run.best_start)


@dataclass(frozen=True)
class MultistartRun:
    """Outcome of :func:`multistart_exact` (internal record)."""

    x: NDArray[np.float64]
    residual: float
    best_start: int
    done: int
    candidates: tuple[NDArray[np.float64], ...]


def multistart_exact(
    problem: IsotropyProblem,
    x0s: NDArray[np.float64],
    v_norms: NDArray[np.float64],
    progress: ProgressCallback,
    keep: int = CANDIDATES_KEPT,
) -> MultistartRun:
    """Levenberg-Marquardt from each row of ``x0s`` until one start is exact.

    Keeps the ``keep`` (default :data:`CANDIDATES_KEPT`) best non-exact end points
    (smallest residual) as starting points for :func:`ftdesign.spatial7r.nearest_realizable`.
    """
    ends: list[tuple[float, int, NDArray[np.float64]]] = []
    done = 0
    for k, x0 in enumerate(x0s):
        x, res = solve_angles(problem, x0, v_norms)
        ends.append((res, k, x))
        done = k + 1
        progress(done, len(x0s))
        if res <= ATOL_EXACT_7R:
            break
    ends.sort(key=lambda e: (e[0], e[1]))
    res, k, x = ends[0]
    cands = tuple(e[2] for e in ends[:keep] if e[0] > ATOL_EXACT_7R)
    return MultistartRun(x=x, residual=res, best_start=k, done=done, candidates=cands)


def _infeasible_by_norm(
    w: NDArray[np.float64], nu: NDArray[np.float64], rng: np.random.Generator
) -> RevoluteIsotropicSolution:
    """A non-exact result for weights that violate the bound ``nu_i^2 <= 1 - 3/n``."""
    n = w.size
    s = np.sqrt(np.maximum(n / 3.0 * (1.0 - nu**2) - 1.0, 0.0))
    J = columns_from_angles(rng.uniform(-np.pi, np.pi, size=(n, 3)), s)
    return finish_solution(J, w, nu, 0, 0)
