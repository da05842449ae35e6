"""Evidence for a multiple-failure optimum: locally optimized random isotropic starts.

Where no proof covers a design (Fig. 3(a) with unequal column norms), the best one can do
is to optimize many random isotropic Jacobians locally and check that none ends above the
candidate. :func:`random_start_study` does this for every objective and records the
objective of each start before and after, in a :class:`RandomStartStudy`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_failures, check_probabilities, check_task_dim
from ..progress import ProgressCallback, no_progress
from ..tolerances import ATOL_EXACT_CONSTRUCTION, ATOL_OPTIMIZED_OBJECTIVE
from .design import objective_value, optimize_isotropic_jacobians
from .objective import OBJECTIVE_KINDS, check_objective_kind
from .stiefel import random_stiefel

__all__ = ["RandomStartStudy", "random_start_study"]


@dataclass(frozen=True)
class RandomStartStudy:
    """Objectives of random isotropic starts, before and after local optimization.

    Attributes
    ----------
    task_dim, n : int
        Jacobian shape ``m x n``.
    failures : int
        Number ``k`` of simultaneous failures.
    probabilities : ndarray, shape (n,) or None
        Joint failure probabilities (``None``: all equal).
    seed : int
        Seed of the Haar-random starts (``sigma = 1``).
    initial : mapping of str to ndarray, shape (starts,)
        Exact objective of each start, by objective kind.
    optimized : mapping of str to ndarray, shape (starts,)
        Exact objective after :func:`~ftdesign.multifailure.optimize_isotropic_jacobians`
        from that start, by objective kind.
    """

    task_dim: int
    n: int
    failures: int
    probabilities: NDArray[np.float64] | None
    seed: int
    initial: Mapping[str, NDArray[np.float64]]
    optimized: Mapping[str, NDArray[np.float64]]

    @property
    def starts(self) -> int:
        """Number of random starts."""
        return int(len(next(iter(self.initial.values()))))

    @property
    def objectives(self) -> tuple[str, ...]:
        """The objective kinds studied."""
        return tuple(self.initial)

    def excess(self, objective: str, value: float) -> float:
        """Best optimized objective minus ``value`` (``<= 0`` when no start beats it)."""
        return float(np.max(self.optimized[check_objective_kind(objective)]) - value)

    def reached(self, objective: str, value: float,
                atol: float = ATOL_OPTIMIZED_OBJECTIVE) -> int:
        """Number of starts that end within ``atol`` of ``value`` or above it."""
        return int(np.sum(self.optimized[check_objective_kind(objective)] >= value - atol))

    def exceeding(self, objective: str, value: float,
                  atol: float = ATOL_EXACT_CONSTRUCTION) -> int:
        """Number of starts that end more than ``atol`` above ``value``."""
        return int(np.sum(self.optimized[check_objective_kind(objective)] > value + atol))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary."""
        return {
            "task_dim": self.task_dim,
            "n": self.n,
            "failures": self.failures,
            "probabilities": None if self.probabilities is None else self.probabilities.tolist(),
            "seed": self.seed,
            "starts": self.starts,
            "initial": {k: v.tolist() for k, v in self.initial.items()},
            "optimized": {k: v.tolist() for k, v in self.optimized.items()},
        }


def random_start_study(
    task_dim: int,
    n: int,
    failures: int,
    starts: int,
    *,
    seed: int = 0,
    probabilities: ArrayLike | None = None,
    objectives: Sequence[str] = OBJECTIVE_KINDS,
    progress: ProgressCallback | None = None,
) -> RandomStartStudy:
    """Optimize ``starts`` Haar-random isotropic Jacobians locally, for each objective.

    The same starts (``numpy.random.default_rng(seed)``, one draw of
    :func:`~ftdesign.multifailure.random_stiefel`) are used for every objective.

    Parameters
    ----------
    task_dim : int
        ``m``.
    n : int
        Number of joints.
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - m``.
    starts : int
        Number of random starts.
    seed : int
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities; default all equal.
    objectives : sequence of {"weighted", "worst"}
    progress : callable, optional
        ``progress(done, total)`` after each objective.

    Returns
    -------
    RandomStartStudy

    Examples
    --------
    >>> from ftdesign.multifailure import RM4R_WEIGHTED
    >>> study = random_start_study(2, 4, 2, starts=3, seed=0, objectives=["weighted"])
    >>> study.starts, study.excess("weighted", RM4R_WEIGHTED) <= 1e-12
    (3, True)
    """
    m = check_task_dim(task_dim, n)
    k = check_failures(failures, n, m)
    if isinstance(starts, bool) or not isinstance(starts, (int, np.integer)) or starts < 1:
        raise ValueError(f"starts must be a positive integer, got {starts!r}")
    p = None if probabilities is None else check_probabilities(probabilities, n)
    kinds = [check_objective_kind(o) for o in objectives]
    if not kinds:
        raise ValueError("objectives must name at least one objective, got none")
    report = no_progress if progress is None else progress
    rng = np.random.default_rng(seed)
    J0 = random_stiefel(n, m, int(starts), rng).swapaxes(-1, -2)
    initial, optimized = {}, {}
    for i, kind in enumerate(kinds):
        _, optimized[kind] = optimize_isotropic_jacobians(J0, p, failures=k, objective=kind)
        initial[kind] = objective_value(J0, p, k, kind)
        report(i + 1, len(kinds))
    return RandomStartStudy(m, int(n), k, p, int(seed), initial, optimized)
