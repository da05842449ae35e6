"""The nearest realizable weights when no exact 7R design exists (Section III.C, beyond).

For weights ``w`` (normalized to sum to one) the realizable weights ``w'`` are those for
which an isotropic revolute Jacobian with null-space row norms ``sqrt(r) w' / ||w'||``
exists. This module solves

    minimize ||w' - w||  subject to  J(theta, w') J(theta, w')^T = sigma^2 I,  sum w' = 1,

over the angles ``theta`` of eq. (22) and ``w'`` (which fixes ``||v_i||`` by eq. 23), by a
quadratic-penalty continuation followed by a projection:

1. ``w' = w + P z`` with ``P`` an orthonormal basis of the sum-zero plane, so ``||z||``
   is the distance;
2. Levenberg-Marquardt on ``[R(theta, z); mu z]`` for ``mu`` in :data:`PENALTY_SCHEDULE`,
   each warm-started at the previous one (as ``mu -> 0`` the minimizer tends to the
   nearest realizable point of the basin);
3. Gauss-Newton steps with minimum-norm updates on ``R(theta, z) = 0`` until the design
   is exact (:data:`ATOL_EXACT_7R`) for the weights it reaches.

The reported design is exact for the reported weights; the distance is that of the best
of several seeded starts, a local optimum that is not certified global (``docs/7r.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import null_space
from scipy.optimize import least_squares

from ..exceptions import NearestSearchFailed
from ..progress import ProgressCallback
from ..tolerances import ATOL_SAME_DISTANCE, FLOOR_V_SQUARED, NORM_BOUND_MARGIN, RCOND_PROJECTION
from ._residual import (
    RESIDUAL_SIZE,
    IsotropyProblem,
    row_norms_derivative,
    row_norms_from_weights,
)
from .parameterization import TASK_DIM, angles_from_columns, columns_from_angles
from .solver import (
    ATOL_EXACT_7R,
    LM_FACTOR,
    LM_TOL,
    RevoluteIsotropicSolution,
    achieved_weights,
    check_spatial_weights,
    finish_solution,
    lm_fit,
    multistart_setup,
)

__all__ = [
    "NearestRealizable",
    "NearestSearchFailed",
    "nearest_realizable",
    "DEFAULT_NEAREST_STARTS",
    "PENALTY_SCHEDULE",
    "ATOL_SAME_DISTANCE",
    "regauge",
    "closest_exact_design",
    "CLOSEST_SCHEDULE",
]

#: Default number of random starts of the nearest-weights search.
DEFAULT_NEAREST_STARTS = 8

#: Penalty weights ``mu`` of the continuation, largest first.
PENALTY_SCHEDULE = (1e-2, 1e-3, 1e-4)

#: Largest number of residual evaluations of one penalty stage (the penalized problem has
#: a non-zero residual, where Levenberg-Marquardt converges only linearly; the projection
#: that follows makes the design exact whatever the stage reached).
PENALTY_MAX_NFEV = 400

#: Largest number of Gauss-Newton projection steps.
PROJECTION_STEPS = 30


@dataclass(frozen=True)
class NearestRealizable:
    """Result of :func:`nearest_realizable`.

    Attributes
    ----------
    solution : RevoluteIsotropicSolution
        The design at the nearest weights found: ``solution.weights`` are the realizable
        weights, ``solution.residual`` its defect with respect to them and
        ``solution.exact`` whether it is below :data:`ATOL_EXACT_7R`.
    weights_target : ndarray, shape (n,)
        Requested weights, summing to one.
    weights : ndarray, shape (n,)
        Nearest realizable weights found, summing to one (``solution.weights``).
    distance : float
        ``||weights - weights_target||`` (Euclidean).
    distances : ndarray, shape (starts,)
        Distance reached by each start (``inf`` where a start did not end exact).
    hits : int
        Starts that reached the best distance to within :data:`ATOL_SAME_DISTANCE`.
    """

    solution: RevoluteIsotropicSolution
    weights_target: NDArray[np.float64]
    weights: NDArray[np.float64]
    distance: float
    distances: NDArray[np.float64]
    hits: int


class _PenaltyProblem:
    """Residual and Jacobian of ``[R(theta, z); mu z]``."""

    def __init__(self, w: NDArray[np.float64], gauge: int):
        self.w = w
        self.n = w.size
        self.r = self.n - TASK_DIM
        self.P = np.ascontiguousarray(null_space(np.ones((1, self.n))))  # (n, n-1), sum 0
        self.iso = IsotropyProblem(self.n, gauge)
        self.nx = 3 * (self.n - 1)

    def weights(self, z: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.w + self.P @ z

    def norms(self, z: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``||v_i||`` at ``w + P z`` and its derivative with respect to ``z``."""
        if self.iso._kernels is not None:  # compiled twin (the fast extra), same values
            s, ds = np.empty(self.n), np.empty((self.n, z.size))
            self.iso._kernels.penalty_norms(self.w, self.P, np.ascontiguousarray(z), self.r,
                                            FLOOR_V_SQUARED, s, ds)
            return s, ds
        wz = self.weights(z)
        nu = row_norms_from_weights(np.abs(wz), self.r)
        s2 = self.n / 3.0
        s = np.sqrt(np.maximum(s2 * (1.0 - nu**2) - 1.0, FLOOR_V_SQUARED))
        dnu_dw = row_norms_derivative(np.abs(wz), self.r) * np.sign(wz)[None, :]
        ds = (-s2 * nu / s)[:, None] * dnu_dw @ self.P
        return s, ds

    def _penalty(self, mu: float) -> NDArray[np.float64]:
        """``[r, floor, mu]``, the constants of the compiled penalty residual."""
        return np.array([self.r, FLOOR_V_SQUARED, mu], dtype=np.float64)

    def residual(self, y: NDArray[np.float64], mu: float) -> NDArray[np.float64]:
        if self.iso._kernels is not None:  # one compiled call, the same values
            out = np.empty(RESIDUAL_SIZE + self.n - 1)
            self.iso._kernels.penalty_residual(np.ascontiguousarray(y, dtype=np.float64),
                                               self.w, self.P, self._penalty(mu),
                                               *self.iso._consts, out)
            return out
        x, z = y[: self.nx], y[self.nx :]
        s, _ = self.norms(z)
        return np.concatenate([self.iso.residual(x, s), mu * z])

    def jacobian(self, y: NDArray[np.float64], mu: float) -> NDArray[np.float64]:
        if self.iso._kernels is not None:  # one compiled call, the same values to rounding
            out = np.empty((RESIDUAL_SIZE + self.n - 1, self.nx + self.n - 1))
            self.iso._kernels.penalty_jacobian(np.ascontiguousarray(y, dtype=np.float64),
                                               self.w, self.P, self._penalty(mu),
                                               *self.iso._consts, out)
            return out
        x, z = y[: self.nx], y[self.nx :]
        s, ds = self.norms(z)
        top = np.hstack([self.iso.jacobian_angles(x, s), self.iso.jacobian_norms(x, s) @ ds])
        bottom = np.hstack([np.zeros((z.size, self.nx)), mu * np.eye(z.size)])
        return np.vstack([top, bottom])

    def fit(self, y: NDArray[np.float64], mu: float, max_nfev: int) -> NDArray[np.float64]:
        """Levenberg-Marquardt on ``[R; mu z]`` from ``y``: compiled with the compiled
        residuals (MINPACK's iterates), through scipy (:func:`lm_fit`) otherwise."""
        if self.iso._kernels is None:
            return lm_fit(self.residual, self.jacobian, y, (mu,), max_nfev)[0]
        y = np.array(y, dtype=np.float64)
        fvec = np.empty(RESIDUAL_SIZE + self.n - 1)
        self.iso._kernels.fit_penalty(y, self.w, self.P, self._penalty(mu), *self.iso._consts,
                                      LM_TOL, int(max_nfev), LM_FACTOR, fvec)
        return y

    def solution(self, y: NDArray[np.float64], starts: int,
                 best_start: int) -> RevoluteIsotropicSolution:
        """The design at ``y`` (angles and weights), exact for the weights it reaches."""
        x, z = y[: self.nx], y[self.nx :]
        s, _ = self.norms(z)
        wz = self.weights(z)
        J = columns_from_angles(self.iso.angles(x), s)
        return finish_solution(J, wz / wz.sum(), row_norms_from_weights(wz, self.r), starts,
                               best_start)

    def project(self, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """Minimum-norm Gauss-Newton steps onto ``R(theta, z) = 0``."""
        m = RESIDUAL_SIZE
        for _ in range(PROJECTION_STEPS):
            r = self.residual(y, 0.0)[:m]
            if np.max(np.abs(r)) <= ATOL_EXACT_7R * 1e-3:
                break
            A = self.jacobian(y, 0.0)[:m]
            y = y - np.linalg.lstsq(A, r, rcond=RCOND_PROJECTION)[0]
        return y


def regauge(J: NDArray[np.float64], gauge: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rotate revolute columns so that joint ``gauge`` has ``omega = z`` and ``v || x``.

    Returns the angles and ``||v_i||`` of the rotated columns (:func:`angles_from_columns`).
    """
    omega = J[3:, gauge] / np.linalg.norm(J[3:, gauge])
    v = J[:3, gauge] - (J[:3, gauge] @ omega) * omega
    if np.linalg.norm(v) < 1e-12:  # no linear part: any direction orthogonal to omega
        v = np.cross(omega, np.eye(3)[np.argmin(np.abs(omega))])
    ex = v / np.linalg.norm(v)
    R = np.vstack([ex, np.cross(omega, ex), omega])
    return angles_from_columns(np.vstack([R @ J[:3], R @ J[3:]]))


def inside_norm_bound(w: NDArray[np.float64], r: int) -> NDArray[np.float64]:
    """Blend ``w`` with equal weights until every ``nu_i^2 <= 1 - 3/n - margin``."""
    n = w.size
    bound = 1.0 - 3.0 / n - NORM_BOUND_MARGIN
    flat = np.full(n, 1.0 / n)  # equal weights
    for lam in np.linspace(0.0, 1.0, 201):
        trial = (1 - lam) * w + lam * flat
        if np.max(row_norms_from_weights(trial, r) ** 2) <= bound:
            return trial
    return flat


def nearest_realizable(
    weights: ArrayLike,
    *,
    seed: int | np.random.Generator = 0,
    starts: int = DEFAULT_NEAREST_STARTS,
    progress: ProgressCallback | None = None,
    initial: Sequence[ArrayLike] = (),
) -> NearestRealizable:
    """Nearest weights (Euclidean, on the simplex) that admit an exact optimal design.

    Parameters
    ----------
    weights : array_like, shape (n,)
        Target failure weights of the ``n >= 7`` joints, any non-negative scale; the
        search runs on the simplex, so they are normalized to sum to one first (eq. 4).
    seed : int or numpy.random.Generator
        Seed of the random starts (deterministic for a given seed).
    starts : int
        Number of random starts; the best distance is kept.
    progress : callable, optional
        ``progress(done, total)`` after each start.
    initial : sequence of array_like, shape (6, n) each
        Revolute Jacobians to start from before the random starts, e.g. the best
        non-exact end points of :func:`~ftdesign.spatial7r.solve_revolute_isotropic`
        (near-misses often lie next to the nearest realizable point). Only their angles
        are used; they are rotated into the gauge first.

    Returns
    -------
    NearestRealizable

    Raises
    ------
    ValueError
        If the weights are invalid or fewer than 7, or ``starts < 1``.
    NearestSearchFailed
        If no start reached an exact design.

    Examples
    --------
    >>> res = nearest_realizable([1] * 7, seed=0, starts=2)
    >>> res.solution.exact, 0.08 < res.distance < 0.09
    (True, True)
    """
    w = check_spatial_weights(weights)
    starts, progress, rng = multistart_setup(starts, seed, progress)
    n = w.size
    r = n - TASK_DIM
    w_start = inside_norm_bound(w, r)
    nu_start = row_norms_from_weights(w_start, r)
    gauge = int(np.argmin(nu_start))  # the joint with the longest v
    prob = _PenaltyProblem(w, gauge)
    z0 = prob.P.T @ (w_start - w)
    seeds = [regauge(np.asarray(J0, dtype=float), gauge)[0][prob.iso.free].ravel()
             for J0 in initial]
    x0s = np.vstack([np.reshape(seeds, (-1, prob.nx)),
                     rng.uniform(-np.pi, np.pi, size=(starts, prob.nx))])
    starts = len(x0s)
    best: tuple[float, NDArray[np.float64] | None] = (np.inf, None)
    distances = np.full(starts, np.inf)
    for k, x0 in enumerate(x0s):
        y = np.concatenate([x0, z0])
        for mu in PENALTY_SCHEDULE:
            y = prob.fit(y, mu, PENALTY_MAX_NFEV)
        y = prob.project(y)
        wz = prob.weights(y[prob.nx :])
        s, _ = prob.norms(y[prob.nx :])
        if np.max(np.abs(prob.iso.residual(y[: prob.nx], s))) <= ATOL_EXACT_7R and np.all(wz >= 0):
            distances[k] = float(np.linalg.norm(wz - w))
            if distances[k] < best[0]:
                best = (distances[k], y)
        progress(k + 1, starts)
    if best[1] is None:
        raise NearestSearchFailed(
            f"no start of the nearest-weights search reached an exact design "
            f"(starts={starts}); try more starts"
        )
    sol = prob.solution(best[1], starts, int(np.argmin(distances)))
    distance = float(np.linalg.norm(sol.weights - w))
    hits = int(np.sum(np.abs(distances - best[0]) <= ATOL_SAME_DISTANCE))
    return NearestRealizable(
        solution=sol,
        weights_target=w,
        weights=sol.weights,
        distance=distance,
        distances=distances,
        hits=hits,
    )


#: Weights of the constraint residual in :func:`closest_exact_design`, largest first: the
#: penalized fit ``[R / mu; J - reference]`` tends to the exact design nearest the
#: reference as ``mu -> 0``.
CLOSEST_SCHEDULE = (1e-1, 1e-2, 1e-3, 1e-4, 1e-5)


def closest_exact_design(
    reference: ArrayLike, weights: ArrayLike | None = None
) -> RevoluteIsotropicSolution:
    """The exact optimal design nearest (entrywise) to a given, e.g. rounded, Jacobian.

    Starting from ``reference`` itself, minimizes ``||J - reference||_F`` over exact
    optimal isotropic revolute Jacobians ``J`` with free weights (penalty continuation on
    the constraints, then the projection of :func:`nearest_realizable`). ``reference`` is
    first rotated into the solver's gauge; compare the result with
    :func:`~ftdesign.spatial7r.alignment.align_jacobians`.

    Parameters
    ----------
    reference : array_like, shape (6, n)
        A (nearly) revolute Jacobian, e.g. the printed eq. (24).
    weights : array_like, shape (n,), optional
        Weights to start from (any non-negative scale); default: the weights implied by
        the null space of ``reference`` (:func:`~ftdesign.spatial7r.achieved_weights`).

    Returns
    -------
    RevoluteIsotropicSolution
        ``weights`` are the weights the design is exact for; ``residual`` its defect.
    """
    E = np.asarray(reference, dtype=float)
    if E.ndim != 2 or E.shape[0] != TASK_DIM or E.shape[1] <= TASK_DIM:
        raise ValueError(f"reference must have shape (6, n) with n >= 7, got {E.shape}")
    n = E.shape[1]
    w = achieved_weights(E)[1] if weights is None else check_spatial_weights(weights)
    r = n - TASK_DIM
    w = inside_norm_bound(w, r)
    prob = _PenaltyProblem(w, int(np.argmin(w)))
    th, norms = regauge(E, prob.iso.gauge)
    Eg = columns_from_angles(th, norms)
    y = np.concatenate([th[prob.iso.free].ravel(), np.zeros(n - 1)])

    def fit(y: NDArray[np.float64], mu: float) -> NDArray[np.float64]:
        x, z = y[: prob.nx], y[prob.nx :]
        s, _ = prob.norms(z)
        J = columns_from_angles(prob.iso.angles(x), s)
        return np.concatenate([prob.iso.residual(x, s) / mu, (J - Eg).ravel()])

    for mu in CLOSEST_SCHEDULE:
        y = least_squares(fit, y, args=(mu,), method="lm", xtol=LM_TOL, ftol=LM_TOL,
                          gtol=LM_TOL, max_nfev=PENALTY_MAX_NFEV * 4).x
    return prob.solution(prob.project(y), 1, 0)
