"""Optimal isotropic Jacobians for ``k`` simultaneous joint failures (Section III.D.2).

With two or more simultaneous failures the post-failure ``sigma_min`` depends on the
angles between the null-space rows of the failed joints, not only on their norms, so eq.
(15) has no counterpart. :func:`design_multiple_failures` maximizes the objective of
:class:`~ftdesign.multifailure.objective.FailureObjective` over isotropic Jacobians
``J = sigma Q`` (``Q`` with orthonormal rows: a point of a Stiefel manifold, so there is
no penalty on ``J J^T - I``) by Riemannian BFGS
(:func:`~ftdesign.multifailure.stiefel.maximize_on_stiefel`) from seeded random starts,
following the smoothing width ``mu`` down to :data:`MU_FINAL`. The closed-form cases of
:mod:`ftdesign.multifailure.closed_form` are returned directly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import (
    check_count,
    check_failures,
    check_jacobian,
    check_probabilities,
    check_sigma,
)
from ..display import displayed
from ..limits import MAX_STARTS
from ..measures import (
    fault_tolerance,
    min_over_possible_sets,
    post_failure_sigma_min,
    worst_case_possible,
)
from ..probabilities import failure_set_weights, failure_sets, probabilities_or_equal
from ..progress import ProgressCallback, no_progress
from ..realize import apply_signs_and_order
from ..tolerances import ATOL_ISOTROPY
from .bounds import objective_upper_bound
from .closed_form import closed_form_design
from .objective import FailureObjective, check_failure_problem, check_objective_kind
from .stiefel import maximize_on_stiefel, random_stiefel

__all__ = [
    "MU_SCHEDULE",
    "MU_FINAL",
    "DEFAULT_STARTS",
    "MultiFailureDesign",
    "design_multiple_failures",
    "optimize_isotropic_jacobians",
    "objective_value",
]

#: Smoothing widths followed by the optimizer, each stage warm-started from the last.
MU_SCHEDULE = tuple(10.0 ** -e for e in range(2, 10))
#: The last smoothing width: the smoothed objective is within ``MU_FINAL log(count)``.
MU_FINAL = MU_SCHEDULE[-1]
#: Random starts when none are asked for.
DEFAULT_STARTS = 32
#: BFGS iterations allowed per smoothing stage.
MAXITER_STAGE = 1000
#: Starts optimized together in one batch (bounds the memory of the batched arrays).
BATCH = 64


@displayed("multifailure_design")
@dataclass(frozen=True)
class MultiFailureDesign:
    """An isotropic Jacobian designed for ``k`` simultaneous joint failures.

    Attributes
    ----------
    jacobian : ndarray, shape (m, n)
        ``J J^T = sigma^2 I``.
    sigma : float
    probabilities : ndarray, shape (n,)
        Joint failure probabilities (all equal when none were given).
    failures : int
        Number ``k`` of simultaneous failures.
    failure_sets : ndarray of int, shape (C(n, k), k)
        0-based joints of every failure set (:func:`ftdesign.probabilities.failure_sets`).
    set_weights : ndarray, shape (C(n, k),)
        Weight of each set (:func:`ftdesign.probabilities.failure_set_weights`).
    post_failure_sigma_min : ndarray, shape (C(n, k),)
        Smallest singular value after each set, from
        :func:`ftdesign.measures.post_failure_sigma_min` (not from the optimizer's formula).
    objective_kind : {"weighted", "worst"}
    objective : float
        ``sum_S w_S sigma_min(S)`` or ``min_{S: w_S > 0} sigma_min(S)``.
    weighted, worst : float
        Both objectives of ``jacobian``, whichever was optimized: ``F`` and the worst case
        over the sets that can occur (:func:`ftdesign.measures.worst_case_possible`).
    upper_bound : float
        :func:`~ftdesign.multifailure.bounds.objective_upper_bound` of the optimized
        objective: no isotropic Jacobian does better (tight for ``k = 1`` without clamping
        and for certain failures, loose otherwise).
    method : str
        ``"closed form: <rule>"`` or ``"optimized"``.
    starts : int
        Random starts (0 for a closed form).
    seed : int or None
    start_objectives : ndarray, shape (starts,)
        Exact objective reached from each start, in start order.
    """

    jacobian: NDArray[np.float64]
    sigma: float
    probabilities: NDArray[np.float64]
    failures: int
    failure_sets: NDArray[np.intp]
    set_weights: NDArray[np.float64]
    post_failure_sigma_min: NDArray[np.float64]
    objective_kind: str
    objective: float
    weighted: float
    worst: float
    upper_bound: float
    method: str
    starts: int
    seed: int | None
    start_objectives: NDArray[np.float64]

    def family_member(
        self, signs: ArrayLike | None = None, order: ArrayLike | None = None
    ) -> MultiFailureDesign:
        """The same design with column signs flipped and joints reordered.

        Follows :func:`ftdesign.realize.apply_signs_and_order`: ``J' = (J diag(s))[:,
        order]``, and new joint ``k`` is original joint ``order[k]`` (0-based) with its
        failure probability, so every post-failure ``sigma_min`` and the objective are
        unchanged; the failure sets are renumbered.

        Parameters
        ----------
        signs : array_like, shape (n,), optional
            +1 or -1 per original column.
        order : array_like of int, shape (n,), optional

        Returns
        -------
        MultiFailureDesign
        """
        J2, p2 = apply_signs_and_order(self.jacobian, self.probabilities, signs, order)
        return _design(J2, self.sigma, p2, self.failures, self.objective_kind, self.method,
                       self.starts, self.seed, self.start_objectives)

    @classmethod
    def from_jacobian(
        cls,
        jacobian: ArrayLike,
        probabilities: ArrayLike | None = None,
        failures: int = 1,
        objective: str = "weighted",
        *,
        method: str,
        sigma: float | None = None,
        starts: int = 0,
        seed: int | None = None,
    ) -> MultiFailureDesign:
        """The record of a given isotropic Jacobian as a design for ``k`` failures.

        For designs made elsewhere (a closed form, the 7R solve): the failure sets, their
        weights and ``sigma_min``, both objectives and the bound are computed as
        :func:`design_multiple_failures` computes them.

        Parameters
        ----------
        jacobian : array_like, shape (m, n)
            Isotropic (``J J^T = sigma^2 I``, checked to ``ATOL_ISOTROPY``).
        probabilities : array_like, shape (n,), optional
            Joint failure probabilities; default all equal.
        failures : int
        objective : {"weighted", "worst"}
            The objective the design was made for.
        method : str
            How it was made, e.g. ``"closed form: single failure (eq. 15/29)"``.
        sigma : float, optional
            The singular value the design was made with; default the mean singular value
            of ``jacobian``.
        starts : int
        seed : int or None

        Returns
        -------
        MultiFailureDesign

        Examples
        --------
        >>> from ftdesign.multifailure import roberts_maciejewski_4r
        >>> d = MultiFailureDesign.from_jacobian(roberts_maciejewski_4r(), None, 2,
        ...                                      method="Fig. 3(a)")
        >>> round(d.objective, 4), round(d.worst, 4)
        (0.4908, 0.3827)
        """
        J = check_jacobian(jacobian, batched=False)
        m, n = J.shape
        sv = np.linalg.svd(J, compute_uv=False)
        sigma = float(sv.mean()) if sigma is None else check_sigma(sigma)
        if np.any(np.abs(sv - sigma) > ATOL_ISOTROPY * max(1.0, sigma)):
            raise ValueError(f"jacobian must be isotropic (all singular values equal), got "
                             f"singular values {np.round(sv, 12).tolist()}")
        p = probabilities_or_equal(probabilities, n)
        k = check_failures(failures, n, m)
        kind = check_objective_kind(objective)
        return _design(J, check_sigma(sigma), p, k, kind, str(method), int(starts), seed,
                       np.empty(0))

    def to_dict(self) -> dict:
        """JSON-ready dictionary; joints numbered from 1.

        Keys: ``jacobian``, ``sigma``, ``probabilities``, ``weights`` (``p / sum p``),
        ``failures`` (``k``), ``failure_sets`` (one ``{"joints", "weight", "sigma_min"}``
        per set), ``post_failure_sigma_min`` (in the order of ``failure_sets``),
        ``fault_tolerance`` (the weighted objective), ``worst_case`` (minimum over all
        sets), ``worst_case_possible`` (over the sets with weight > 0, the worst-case
        objective) and ``objective``: ``{"kind", "failures", "value", "upper_bound",
        "method", "starts", "seed", "start_values"}``.
        """
        return {
            "jacobian": self.jacobian.tolist(),
            "sigma": self.sigma,
            "probabilities": self.probabilities.tolist(),
            "weights": (self.probabilities / self.probabilities.sum()).tolist(),
            "failures": self.failures,
            "failure_sets": [
                {"joints": [int(j) + 1 for j in s], "weight": float(w), "sigma_min": float(v)}
                for s, w, v in zip(self.failure_sets, self.set_weights,
                                   self.post_failure_sigma_min, strict=True)
            ],
            "post_failure_sigma_min": self.post_failure_sigma_min.tolist(),
            "fault_tolerance": self.weighted,
            "worst_case": float(np.min(self.post_failure_sigma_min)),
            "worst_case_possible": self.worst,
            "objective": {
                "kind": self.objective_kind,
                "failures": self.failures,
                "value": self.objective,
                "upper_bound": self.upper_bound,
                "method": self.method,
                "starts": self.starts,
                "seed": self.seed,
                "start_values": self.start_objectives.tolist(),
            },
        }


def objective_value(
    J: ArrayLike, probabilities: ArrayLike | None = None, failures: int = 2,
    objective: str = "weighted",
) -> NDArray[np.float64]:
    """The ``k``-failure objective of any Jacobian(s), from the post-failure ``sigma_min``.

    Parameters
    ----------
    J, probabilities, failures
        As for :func:`ftdesign.measures.fault_tolerance` (here ``failures`` defaults to 2).
    objective : {"weighted", "worst"}
        ``"weighted"``: :func:`~ftdesign.measures.fault_tolerance`, the weighted sum over
        the failure sets; ``"worst"``: :func:`~ftdesign.measures.worst_case_possible`, the
        minimum over the sets with ``w_S > 0``.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> from ftdesign.multifailure import roberts_maciejewski_4r
    >>> round(float(objective_value(roberts_maciejewski_4r(), None, 2, "worst")), 6)
    0.382683
    """
    if check_objective_kind(objective) == "weighted":
        return fault_tolerance(J, probabilities, failures)
    return worst_case_possible(J, probabilities, failures)


def _optimize_frames(obj: FailureObjective, X0: NDArray[np.float64],
                     progress: ProgressCallback, done: int, total: int) -> NDArray[np.float64]:
    """Follow the smoothing schedule from ``X0``, keeping each start's best exact point."""
    X = X0
    best_X, best_f = X0.copy(), obj.value(X0)
    schedule = (MU_SCHEDULE[0],) if obj.kind == "weighted" and obj.failures == 1 else MU_SCHEDULE
    for mu in schedule:
        X = maximize_on_stiefel(lambda Y, mu=mu: obj.smoothed(Y, mu), X,
                                maxiter=MAXITER_STAGE).X
        f = obj.value(X)
        better = f > best_f
        best_X[better], best_f[better] = X[better], f[better]
        done += 1
        progress(done, total)
    return best_X


def _stages(obj: FailureObjective) -> int:
    return 1 if obj.kind == "weighted" and obj.failures == 1 else len(MU_SCHEDULE)


def optimize_isotropic_jacobians(
    J0: ArrayLike,
    probabilities: ArrayLike | None = None,
    *,
    failures: int = 2,
    objective: str = "weighted",
    progress: ProgressCallback | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Locally optimize a stack of isotropic Jacobians for ``k`` simultaneous failures.

    Each start is improved independently (batched Riemannian BFGS with smoothing
    continuation; the best exact point of the stages is kept); the singular value
    ``sigma`` of each start is kept.

    Parameters
    ----------
    J0 : array_like, shape (B, m, n)
        Starting isotropic Jacobians (``J J^T = sigma^2 I`` for one ``sigma`` per start).
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities; default all equal.
    failures : int
    objective : {"weighted", "worst"}
    progress : callable, optional
        ``progress(done, total)`` after every smoothing stage of every batch.

    Returns
    -------
    J : ndarray, shape (B, m, n)
        Locally optimal isotropic Jacobians (task frame fixed as in
        :meth:`FailureObjective.jacobian`).
    values : ndarray, shape (B,)
        Their exact objectives.

    Raises
    ------
    ValueError
        If a start is not isotropic.
    """
    J0 = check_jacobian(J0)
    if J0.ndim != 3:
        raise ValueError(f"J0 must have shape (B, m, n), got {J0.shape}")
    m, n = J0.shape[-2:]
    sig = np.linalg.svd(J0, compute_uv=False)
    sigma = sig.mean(axis=-1)
    if np.any(np.abs(sig - sigma[:, None]) > ATOL_ISOTROPY * np.maximum(1.0, sigma[:, None])):
        raise ValueError("J0 must hold isotropic Jacobians (all singular values equal)")
    if np.any(sigma <= 0):
        raise ValueError("J0 must hold non-zero Jacobians")
    obj = FailureObjective.from_problem(m, probabilities, failures, objective, n=n)
    X0 = obj.frame_of(J0)
    X = _run_batches(obj, X0, progress or no_progress)
    J = sigma[:, None, None] * obj.jacobian(X)
    return J, objective_value(J, probabilities, obj.failures, obj.kind)


def _run_batches(obj: FailureObjective, X0: NDArray[np.float64],
                 progress: ProgressCallback) -> NDArray[np.float64]:
    B = X0.shape[0]
    nb = -(-B // BATCH)
    total = nb * _stages(obj)
    out = np.empty_like(X0)
    for i in range(nb):
        sl = slice(i * BATCH, min(B, (i + 1) * BATCH))
        out[sl] = _optimize_frames(obj, X0[sl], progress, i * _stages(obj), total)
    return out


def design_multiple_failures(
    task_dim: int,
    probabilities: ArrayLike | None = None,
    *,
    failures: int = 2,
    objective: str = "weighted",
    sigma: float = 1.0,
    n: int | None = None,
    starts: int | None = None,
    seed: int | np.random.Generator = 0,
    closed_form: bool = True,
    progress: ProgressCallback | None = None,
) -> MultiFailureDesign:
    """Isotropic Jacobian maximizing the ``k``-failure fault tolerance.

    Parameters
    ----------
    task_dim : int
        Task dimension ``m`` (2 planar positioning, 3 spatial positioning, 6 spatial).
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities; default all equal (then give ``n``). Failure set
        ``S`` has weight ``prod_{i in S} p_i`` normalized over the ``k``-sets
        (:func:`ftdesign.probabilities.failure_set_weights`).
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - m``.
    objective : {"weighted", "worst"}
        ``"weighted"``: maximize ``sum_S w_S sigma_min(S)`` (eq. 3 over ``k``-sets);
        ``"worst"``: maximize ``min_S sigma_min(S)`` over the sets with ``w_S > 0``.
    sigma : float
        Singular value of the isotropic Jacobian.
    n : int, optional
        Number of joints, needed only when ``probabilities`` is None.
    starts : int, optional
        Random starts of the optimizer (default :data:`DEFAULT_STARTS`).
    seed : int or numpy.random.Generator
        Seed of the random starts; the result is deterministic for a given seed.
    closed_form : bool
        Return the exact optimum when a closed form applies (default). ``False`` always
        runs the optimizer, e.g. to check it against the closed forms.
    progress : callable, optional
        ``progress(done, total)`` after every smoothing stage.

    Returns
    -------
    MultiFailureDesign

    Examples
    --------
    >>> d = design_multiple_failures(2, [1, 1, 1, 1], failures=2, starts=4)
    >>> round(d.objective, 6), d.method
    (0.490825, 'optimized')
    >>> d = design_multiple_failures(2, [1, 0, 1, 0], failures=2)
    >>> float(d.post_failure_sigma_min[1]), d.method
    (1.0, 'closed form: certain failures')
    """
    if probabilities is None:
        if n is None:
            raise ValueError("give n (the number of joints) when probabilities is None")
        p = probabilities_or_equal(None, n)
    else:
        p = check_probabilities(probabilities)
        if n is not None and n != p.size:
            raise ValueError(f"n must equal len(probabilities) = {p.size}, got {n}")
    p, m, k, kind, s = check_failure_problem(task_dim, p, failures, objective=objective,
                                             sigma=sigma)
    n = p.size
    nstarts = check_count(DEFAULT_STARTS if starts is None else starts, "starts",
                          maximum=MAX_STARTS)
    progress = progress or no_progress
    cf = closed_form_design(m, p, k, objective=kind, sigma=s) if closed_form else None
    if cf is not None:
        progress(1, 1)
        return _design(cf.jacobian, s, p, k, kind, f"closed form: {cf.rule}", 0, None,
                       np.empty(0))
    if isinstance(seed, np.random.Generator):
        rng, seed_out = seed, None
    else:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise TypeError(f"seed must be an integer or a numpy Generator, got {seed!r}")
        rng, seed_out = np.random.default_rng(int(seed)), int(seed)
    obj = FailureObjective.from_problem(m, p, k, kind)
    X0 = random_stiefel(n, obj.frame_dim, int(nstarts), rng)
    X = _run_batches(obj, X0, progress)
    values = obj.value(X)
    best = int(np.argmax(values))  # first of the best: deterministic
    J = s * obj.jacobian(X[best : best + 1])[0]
    return _design(J, s, p, k, kind, "optimized", int(nstarts), seed_out, s * values)


def _design(J, sigma, p, k, kind, method, starts, seed, start_values) -> MultiFailureDesign:
    n = J.shape[-1]
    w = failure_set_weights(p, n, k)
    smin = post_failure_sigma_min(J, k)
    weighted = float(smin @ w)
    worst = float(min_over_possible_sets(smin, w))
    return MultiFailureDesign(
        jacobian=J,
        sigma=sigma,
        probabilities=p,
        failures=k,
        failure_sets=failure_sets(n, k),
        set_weights=w,
        post_failure_sigma_min=smin,
        objective_kind=kind,
        objective=weighted if kind == "weighted" else worst,
        weighted=weighted,
        worst=worst,
        upper_bound=objective_upper_bound(J.shape[0], p, k, objective=kind, sigma=sigma),
        method=method,
        starts=starts,
        seed=seed,
        start_objectives=np.asarray(start_values, dtype=float),
    )
