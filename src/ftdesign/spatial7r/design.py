"""The optimal 7R (or nR) Jacobian for given weights, exact or nearest (Section III.C).

:func:`optimal_revolute_jacobian` runs the exact multi-start solve
(:func:`~ftdesign.spatial7r.solve_revolute_isotropic`); when no start is exact it runs the
nearest-weights search (:func:`~ftdesign.spatial7r.nearest_realizable`), seeded first with
the solve's best near-misses. The result always carries a Jacobian that is exact for the
weights it reports (``weights``); ``exact`` says whether those are the requested weights.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..display import displayed
from ..measures import post_failure_sigma_min
from ..progress import ProgressCallback, no_progress
from ..tolerances import ATOL_DISTANCE_REACHED
from ._residual import IsotropyProblem, row_norms_from_weights
from .nearest import (
    DEFAULT_NEAREST_STARTS,
    NearestRealizable,
    NearestSearchFailed,
    inside_norm_bound,
    nearest_realizable,
    regauge,
)
from .parameterization import TASK_DIM, columns_from_angles, linear_velocity_norms
from .solver import (
    ATOL_EXACT_7R,
    CANDIDATES_KEPT,
    DEFAULT_STARTS,
    RevoluteIsotropicSolution,
    check_spatial_weights,
    finish_solution,
    multistart_exact,
    solve_angles,
)

__all__ = ["OptimalRevoluteJacobian", "optimal_revolute_jacobian", "solve_dict",
           "ATOL_DISTANCE_REACHED"]

#: When no start of the nearest search ends exact, it is rerun once with this many times
#: the starts (and another seed) before giving up.
NEAREST_RETRY_FACTOR = 4


@displayed("optimal_revolute_jacobian")
@dataclass(frozen=True)
class OptimalRevoluteJacobian:
    """Result of :func:`optimal_revolute_jacobian`.

    Attributes
    ----------
    solution : RevoluteIsotropicSolution
        The returned design: exact (to :data:`ATOL_EXACT_7R`) for ``solution.weights``.
    weights_target : ndarray, shape (n,)
        Requested weights (sum one).
    weights : ndarray, shape (n,)
        Weights the design is optimal for (sum one).
    exact : bool
        The design is exact for the requested weights.
    residual : float
        Defect of the returned design for ``weights`` (:func:`isotropy_defect`).
    target_residual : float
        Smallest defect reached for the requested weights by the exact solve (0 to
        rounding when ``exact``).
    distance : float
        ``||weights - weights_target||``; 0 when ``exact``.
    starts : int
        Starts of the exact solve that were run.
    nearest : NearestRealizable or None
        The nearest-weights search, when it ran.
    """

    solution: RevoluteIsotropicSolution
    weights_target: NDArray[np.float64]
    weights: NDArray[np.float64]
    exact: bool
    residual: float
    target_residual: float
    distance: float
    starts: int
    nearest: NearestRealizable | None

    @property
    def jacobian(self) -> NDArray[np.float64]:
        """The 6 x n Jacobian, rows ``[v; omega]``."""
        return self.solution.jacobian

    @property
    def post_failure_sigma_min(self) -> NDArray[np.float64]:
        """Smallest singular value after each single joint failure, shape (n,)."""
        return post_failure_sigma_min(self.solution.jacobian)

    @property
    def fault_tolerance(self) -> float:
        """Eq. (3) for the requested weights."""
        return float(self.weights_target @ self.post_failure_sigma_min)

    @property
    def method(self) -> str:
        """``"exact solve"`` or ``"nearest realizable weights"``."""
        return "exact solve" if self.exact else "nearest realizable weights"

    def to_dict(self) -> dict:
        """The solve's keys of a design document (:func:`solve_dict` in joint order)."""
        return solve_dict(self)


def solve_dict(result: OptimalRevoluteJacobian, *, order: ArrayLike | None = None) -> dict:
    """The solve's keys of a design document; joints numbered from 1.

    ``weights`` (the requested weights, normalized), ``weights_realized`` (the weights
    the Jacobian is exact for; equal to ``weights`` when ``exact``), ``exact``,
    ``method``, ``residual``, ``target_residual``, ``distance``, ``starts`` and
    ``atol_exact``. The Jacobian and its measures are the keys of the realized robot
    and of its design record.

    Parameters
    ----------
    result : OptimalRevoluteJacobian
    order : array_like of int, shape (n,), optional
        0-based joint order of a family member (new joint ``k`` is joint ``order[k]``,
        as in :func:`ftdesign.realize.apply_signs_and_order`); the per-joint lists
        follow it.
    """
    idx = np.arange(result.weights.size) if order is None else np.asarray(order, dtype=int)
    return {
        "weights": result.weights_target[idx].tolist(),
        "weights_realized": result.weights[idx].tolist(),
        "exact": bool(result.exact),
        "method": result.method,
        "residual": float(result.residual),
        "target_residual": float(result.target_residual),
        "distance": float(result.distance),
        "starts": int(result.starts),
        "atol_exact": ATOL_EXACT_7R,
    }


def optimal_revolute_jacobian(
    weights: ArrayLike,
    *,
    seed: int = 0,
    starts: int = DEFAULT_STARTS,
    nearest_starts: int = DEFAULT_NEAREST_STARTS,
    progress: ProgressCallback | None = None,
    initial: Sequence[ArrayLike] = (),
    candidates: int = CANDIDATES_KEPT,
) -> OptimalRevoluteJacobian:
    """Optimal isotropic revolute ``6 x n`` Jacobian, or the nearest realizable one.

    Parameters
    ----------
    weights : array_like, shape (n,)
        Failure weights of the ``n >= 7`` joints: any non-negative scale, normalized to
        sum to one here. Joint failure probabilities ``p`` give the weights ``p / sum p``
        of eq. (4), so ``p`` itself may be passed; the record's ``weights_target`` are
        always the normalized weights, never probabilities.
    seed : int
        Seed of all random starts (deterministic).
    starts : int
        Random starts of the exact solve.
    nearest_starts : int
        Random starts of the nearest search (added to the solve's near-misses).
    progress : callable, optional
        ``progress(done, total)``; the total grows when the nearest search runs.
    initial : sequence of array_like, shape (6, n) each
        Revolute Jacobians whose angles (rotated into the gauge) are tried before the
        random starts, e.g. a design for nearby weights.
    candidates : int
        Best non-exact end points of the exact solve handed to the nearest search as its
        first starts.

    Returns
    -------
    OptimalRevoluteJacobian

    Raises
    ------
    ValueError
        If the weights are invalid.
    NearestSearchFailed
        If no exact design was found, and the nearest search found none either, even
        after a retry with :data:`NEAREST_RETRY_FACTOR` times the starts.

    Examples
    --------
    >>> d = optimal_revolute_jacobian([1, 1, 1, 1, 2, 2, 2], seed=0)
    >>> d.exact, d.distance
    (True, 0.0)
    """
    w = check_spatial_weights(weights)
    progress = progress or no_progress
    rng = np.random.default_rng(seed)
    n = w.size
    nu = row_norms_from_weights(w, n - TASK_DIM)
    total = starts + nearest_starts
    try:
        s = linear_velocity_norms(nu)
    except ValueError:
        s = None  # a weight is too large for any revolute column (closed-form bound)
    x0s = rng.uniform(-np.pi, np.pi, size=(starts, 3 * (n - 1)))
    if s is not None and len(initial):
        g = int(np.argmax(s))
        free = [i for i in range(n) if i != g]
        first = [regauge(np.asarray(J0, dtype=float), g)[0][free].ravel() for J0 in initial]
        x0s = np.vstack([np.reshape(first, (-1, 3 * (n - 1))), x0s])
        starts = len(x0s)
        total = starts + nearest_starts
    if starts < 1:
        raise ValueError("starts must be at least 1 when no initial designs are given")
    near_seed = int(rng.integers(2**31))
    initial: list[NDArray[np.float64]] = []
    done, target_residual = 0, np.inf
    if s is not None:
        problem = IsotropyProblem(n, gauge=int(np.argmax(s)))
        run = multistart_exact(problem, x0s, s, lambda k, _: progress(k, total), candidates)
        done, target_residual = run.done, run.residual
        if run.residual <= ATOL_EXACT_7R:
            J = columns_from_angles(problem.angles(run.x), s)
            sol = finish_solution(J, w, nu, run.done, run.best_start)
            progress(total, total)
            return OptimalRevoluteJacobian(sol, w, sol.weights, sol.exact, sol.residual,
                                           sol.residual, 0.0, run.done, None)
        initial = [columns_from_angles(problem.angles(x), s) for x in run.candidates]
    else:
        # Start the nearest search from designs for weights inside the norm bound.
        w_in = inside_norm_bound(w, n - TASK_DIM)
        s_in = linear_velocity_norms(row_norms_from_weights(w_in, n - TASK_DIM))
        problem_in = IsotropyProblem(n, gauge=int(np.argmax(s_in)))
        run = multistart_exact(problem_in, x0s, s_in, lambda k, _: progress(k, total),
                               candidates)
        done = run.done
        xs = ((run.x,) if run.residual <= ATOL_EXACT_7R else ()) + run.candidates
        initial = [columns_from_angles(problem_in.angles(x), s_in) for x in xs]

    def search(k_starts: int, k_seed: int) -> NearestRealizable:
        return nearest_realizable(
            w, seed=k_seed, starts=k_starts, initial=initial,
            progress=lambda k, tot: progress(starts + k * nearest_starts // max(tot, 1), total),
        )

    try:
        near = search(nearest_starts, near_seed)
    except NearestSearchFailed:
        near = search(NEAREST_RETRY_FACTOR * nearest_starts, near_seed + 1)
    sol = near.solution
    if s is not None and near.distance <= ATOL_DISTANCE_REACHED:
        # The search reached the target itself: solve there from its angles.
        th, _ = regauge(sol.jacobian, problem.gauge)
        x, res = solve_angles(problem, th[problem.free].ravel(), s)
        if res <= ATOL_EXACT_7R:
            exact_sol = finish_solution(columns_from_angles(problem.angles(x), s), w, nu,
                                        done, -1)
            if exact_sol.exact:
                progress(total, total)
                return OptimalRevoluteJacobian(exact_sol, w, exact_sol.weights, True,
                                               exact_sol.residual, exact_sol.residual, 0.0,
                                               done, near)
    progress(total, total)
    return OptimalRevoluteJacobian(
        solution=sol,
        weights_target=w,
        weights=sol.weights,
        exact=False,
        residual=sol.residual,
        target_residual=float(target_residual),
        distance=near.distance,
        starts=done,
        nearest=near,
    )
