"""Which failure-weight vectors admit an optimal 7R design? A sampled study (beyond the paper).

Section III.C leaves open for which weights an optimally fault-tolerant isotropic 7R
Jacobian exists. Counting shows the question is about an inequality, not an equation: with
``||v_i||`` fixed by eq. (23) the 21 unknown angles less the 3 of the rotational gauge
meet 21 isotropy equations of which 3 hold identically, an 18 x 18 system. For weights in
an open region it has real solutions; outside, none. :func:`feasibility_study` samples
weight vectors and, for each, runs the exact multi-start solve and, when it fails, the
nearest-weights search, recording whether the weights were found realizable and the
distance to the nearest realizable weights found otherwise.

Limits: "not realizable" means "no start converged"; the distance is an upper bound on
the true distance to the realizable set (local searches). Weights with some
``nu_i^2 > 1 - 3/n`` are certainly not realizable (closed form, eq. 23).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..checks import check_count
from ..limits import MAX_FEASIBILITY_SAMPLES, MAX_JOINTS_7R, MAX_STARTS, check_limit
from ..probabilities import DEFAULT_CONCENTRATION  # the CLI help reads it without scipy
from ..progress import ProgressCallback, no_progress
from ..tolerances import ATOL_EXACT_7R
from .design import optimal_revolute_jacobian
from .nearest import NearestSearchFailed
from .parameterization import TASK_DIM

__all__ = ["FeasibilityStudy", "feasibility_study", "DEFAULT_CONCENTRATION"]


@dataclass(frozen=True)
class FeasibilityStudy:
    """Result of :func:`feasibility_study`.

    Attributes
    ----------
    weights : ndarray, shape (samples, n)
        Sampled weights (rows sum to one).
    exact : ndarray of bool, shape (samples,)
        An exact optimal design was found for the sample.
    norm_bound_violated : ndarray of bool, shape (samples,)
        Some ``nu_i^2 > 1 - 3/n``: certainly not realizable (eq. 23).
    distance : ndarray, shape (samples,)
        Distance to the nearest realizable weights found (0 where ``exact``; NaN where
        neither search ended at an exact design).
    nearest : ndarray, shape (samples, n)
        Nearest realizable weights found (the sample itself where ``exact``).
    target_residual : ndarray, shape (samples,)
        Best defect of the exact solve for the sample.
    seed, starts, nearest_starts, concentration
        Parameters of the study.
    """

    weights: NDArray[np.float64]
    exact: NDArray[np.bool_]
    norm_bound_violated: NDArray[np.bool_]
    distance: NDArray[np.float64]
    nearest: NDArray[np.float64]
    target_residual: NDArray[np.float64]
    seed: int
    starts: int
    nearest_starts: int
    concentration: float

    @property
    def failed(self) -> NDArray[np.bool_]:
        """Samples where neither the exact solve nor the nearest search ended exact."""
        return np.isnan(self.distance)

    @property
    def fraction_exact(self) -> float:
        """Fraction of the samples found realizable."""
        return float(np.mean(self.exact))

    def to_dict(self) -> dict:
        """JSON-ready dictionary: ``samples`` (count), ``joints`` (``n``), ``seed``,
        ``starts``, ``nearest_starts``, ``concentration``, ``atol_exact``,
        ``fraction_exact``, and per sample ``weights``, ``exact``, ``distance`` (null
        where neither search ended exact), ``nearest_weights``, ``target_residual`` and
        ``norm_bound_violated``."""
        return {
            "samples": int(self.weights.shape[0]),
            "joints": int(self.weights.shape[1]),
            "seed": self.seed,
            "starts": self.starts,
            "nearest_starts": self.nearest_starts,
            "concentration": self.concentration,
            "atol_exact": ATOL_EXACT_7R,
            "fraction_exact": self.fraction_exact,
            "weights": self.weights.tolist(),
            "exact": self.exact.tolist(),
            "distance": self.distance.tolist(),
            "nearest_weights": self.nearest.tolist(),
            "target_residual": self.target_residual.tolist(),
            "norm_bound_violated": self.norm_bound_violated.tolist(),
        }

    def principal_axes(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Centre and the two leading principal directions of the sampled weights.

        Returns
        -------
        centre : ndarray, shape (n,)
        axes : ndarray, shape (2, n)
            Orthonormal, within the sum-zero plane; with fewer than three samples the
            directions the samples do not fix are completed within that plane.
        """
        c = self.weights.mean(axis=0)
        n = self.weights.shape[1]
        # orthonormal basis of the sum-zero plane: the complement of (1, ..., 1)
        plane = np.linalg.svd(np.ones((1, n)), full_matrices=True)[2][1:]  # (n - 1, n)
        _, _, vt = np.linalg.svd((self.weights - c) @ plane.T, full_matrices=True)
        return c, vt[:2] @ plane


def feasibility_study(
    samples: int,
    *,
    n: int = 7,
    seed: int = 0,
    starts: int = 32,
    nearest_starts: int = 2,
    concentration: float = DEFAULT_CONCENTRATION,
    progress: ProgressCallback | None = None,
) -> FeasibilityStudy:
    """Sample weight vectors and test each for an exact optimal spatial design.

    Parameters
    ----------
    samples : int
        Number of weight vectors, drawn from a symmetric Dirichlet distribution.
    n : int
        Number of joints (``n >= 7``).
    seed : int
        Seed of the samples and of every solve (deterministic).
    starts, nearest_starts : int
        Random starts of the exact solve and of the nearest search, per sample.
    concentration : float
        Dirichlet concentration (1: uniform on the simplex).
    progress : callable, optional
        ``progress(done, samples)`` after each sample.

    Returns
    -------
    FeasibilityStudy

    Examples
    --------
    >>> st = feasibility_study(1, seed=0, starts=2, nearest_starts=1)
    >>> st.weights.shape, bool(st.distance[0] >= 0)
    ((1, 7), True)
    """
    for name, val in (("samples", samples), ("n", n), ("starts", starts),
                      ("nearest_starts", nearest_starts)):
        check_count(val, name)
    if n <= TASK_DIM:
        raise ValueError(f"n must be at least 7 for a redundant spatial robot, got {n}")
    check_limit(n, MAX_JOINTS_7R, "n", "joints (the spatial solver's limit)")
    check_limit(samples, MAX_FEASIBILITY_SAMPLES, "samples", "weight vectors")
    check_limit(starts, MAX_STARTS, "starts", "solver starts per sample")
    check_limit(nearest_starts, MAX_STARTS, "nearest_starts", "solver starts per sample")
    if not np.isfinite(concentration) or concentration <= 0:
        raise ValueError(f"concentration must be positive, got {concentration!r}")
    progress = progress or no_progress
    rng = np.random.default_rng(seed)
    W = rng.dirichlet(np.full(n, float(concentration)), size=samples)
    seeds = rng.integers(2**31, size=samples)
    exact = np.zeros(samples, dtype=bool)
    dist = np.zeros(samples)
    near = W.copy()
    tres = np.zeros(samples)
    bound = 1.0 - 3.0 / n
    nu2 = (n - TASK_DIM) * W**2 / np.sum(W**2, axis=1, keepdims=True)
    viol = np.max(nu2, axis=1) > bound
    for k in range(samples):
        try:
            d = optimal_revolute_jacobian(W[k], seed=int(seeds[k]), starts=starts,
                                          nearest_starts=nearest_starts)
        except NearestSearchFailed:
            dist[k], near[k], tres[k] = np.nan, np.nan, np.nan
            progress(k + 1, samples)
            continue
        exact[k] = d.exact
        dist[k] = d.distance
        near[k] = d.weights
        tres[k] = d.target_residual
        progress(k + 1, samples)
    return FeasibilityStudy(W, exact, viol, dist, near, tres, int(seed), int(starts),
                            int(nearest_starts), float(concentration))
