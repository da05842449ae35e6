"""Fault tolerance of a robot across its workspace (beyond the paper).

At each configuration the task Jacobian (:mod:`ftdesign.kinematics.task`) is analysed as in
Section II of Xie & Maciejewski (2018): the smallest singular value after each single
joint locks, the fault tolerance ``F`` of eq. (3) and the worst case over the joints.

Each value is compared with the optimum of Section III.A. For any ``m x n`` Jacobian with
largest singular value ``sigma_1`` and null-space basis rows ``n_i``,
``det(^iJ ^iJ^T) = det(J J^T) ||n_i||^2`` and the interlacing inequality (7) give
``^i sigma_m <= sigma_1 ||n_i||``, hence::

    F <= sigma_1 * sum_i w_i ||n_i|| <= sigma_1 * F*(w, r)

where ``F*(w, 1) = ||w||`` (eq. 15) and ``F*(w, r)`` is the water-filling optimum of
eq. (29) for ``r = n - m`` degrees of redundancy
(:func:`ftdesign.nullspace.optimal_fault_tolerance`). Equality needs an isotropic
Jacobian with the optimal null space. This is the paper's "bound on sigma_1" form of
problem (5): ``bound = sigma_1 F*(w, r)`` is the best fault tolerance any arm with the same
pre-failure ``sigma_1`` could have at that configuration, and ``efficiency = F / bound`` lies
in [0, 1].

With ``failures = k > 1`` the same measures are taken over the ``C(n, k)`` sets of ``k``
joints that lock at once (:func:`ftdesign.probabilities.failure_sets`), with the set
weights of :func:`ftdesign.probabilities.failure_set_weights`. The optimum
``sigma_1 F*(w, r)`` above is proved for single failures only, so for ``k > 1`` ``bound``
and ``efficiency`` are NaN: no bound is claimed.

Jacobians are evaluated one configuration at a time by the chain (a loop of C++ calls for
URDF chains); the measures are :func:`ftdesign.measures.analyze_jacobian` of the whole
stack at once (its ``bound`` is the optimum above).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import resolve_backend, use_backend
from ..checks import check_count, check_failures
from ..display import html_for
from ..kinematics.chain import KinematicChain, check_configurations
from ..kinematics.task import TaskSpace, task_jacobian, task_space
from ..limits import MAX_CONFIGURATIONS, check_limit, check_memory
from ..measures import FaultToleranceAnalysis, analyze_jacobian, min_over_possible_sets
from ..nullspace import optimal_fault_tolerance
from ..probabilities import failure_set_weights, failure_sets, probabilities_or_equal
from ..progress import ProgressCallback, no_progress

__all__ = [
    "MeasureStats",
    "WorkspaceAnalysis",
    "WorkspaceSummary",
    "analyze_workspace",
    "binned_maximum",
    "check_workspace_size",
    "sampling_limits",
    "sample_configurations",
]

#: Configurations whose Jacobians are evaluated between two progress reports: enough for the
#: compiled kinematics of URDF chains to run on numba's threads (twice
#: ``ftdesign._compiled._threads.PARALLEL_MIN_BATCH``).
CHUNK_CONFIGURATIONS = 8192


def sampling_limits(chain: KinematicChain) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Finite sampling ranges: the joint limits, ``[-pi, pi]`` for unlimited revolute joints.

    Raises
    ------
    ValueError
        If a prismatic joint has no finite limits.
    """
    lo = np.array(chain.lower, dtype=float)
    hi = np.array(chain.upper, dtype=float)
    for i, kind in enumerate(chain.joint_types):
        if np.isfinite(lo[i]) and np.isfinite(hi[i]):
            continue
        if kind != "revolute":
            raise ValueError(
                f"joint {i + 1} ({chain.joint_names[i]}) is prismatic without finite limits; "
                f"give the configurations to analyse instead of sampling"
            )
        lo[i], hi[i] = -np.pi, np.pi
    return lo, hi


def check_workspace_size(count: int, n: int, m: int, failures: int = 1,
                         name: str = "configurations") -> None:
    """Refuse, before anything is computed, an analysis too large to hold in memory.

    The analysis of ``count`` configurations holds per configuration the 6 x n Jacobian,
    the pose, the task Jacobian and, per failure set, the ``m`` post-failure singular
    values and three measures. ``count`` must not exceed
    :data:`~ftdesign.limits.MAX_CONFIGURATIONS`, nor the total
    :data:`~ftdesign.limits.MAX_BYTES`.

    Raises
    ------
    ValueError
        One line naming ``name``, the size or the estimated memory, and the limit.

    Examples
    --------
    >>> check_workspace_size(2000, 7, 6)
    >>> check_workspace_size(10**6, 12, 2, 3, "--samples")
    Traceback (most recent call last):
    ...
    ValueError: --samples: the analysis of 1,000,000 configurations would take about 9.81 GB; ...
    """
    check_limit(count, MAX_CONFIGURATIONS, name, "configurations")
    sets = math.comb(int(n), int(failures))
    per = 7 * n + 16 + m * n + sets * (m + 3) + m
    check_memory(float(count) * per, name, f"the analysis of {count:,} configurations")


def sample_configurations(
    chain: KinematicChain, count: int, seed: int | np.random.Generator | None = 0
) -> NDArray[np.float64]:
    """Configurations drawn uniformly within the joint limits (see :func:`sampling_limits`).

    Parameters
    ----------
    chain : KinematicChain
    count : int
        Number of configurations, >= 1.
    seed : int or numpy.random.Generator
        Seed or generator of the random draws.

    Returns
    -------
    ndarray, shape (count, n)
    """
    count = check_count(count, "samples", maximum=MAX_CONFIGURATIONS)
    lo, hi = sampling_limits(chain)
    rng = np.random.default_rng(seed)
    return lo + (hi - lo) * rng.random((count, chain.n))


@dataclass(frozen=True)
class MeasureStats:
    """Distribution of one measure over the samples (``nan`` when there are none)."""

    min: float
    p05: float
    p25: float
    median: float
    p75: float
    p95: float
    max: float
    mean: float

    @classmethod
    def of(cls, values: ArrayLike) -> MeasureStats:
        """Statistics of ``values`` (NaN entries ignored)."""
        v = np.asarray(values, dtype=float).ravel()
        v = v[np.isfinite(v)]
        if v.size == 0:
            return cls(*([float("nan")] * 8))
        q = np.percentile(v, [0, 5, 25, 50, 75, 95, 100])
        return cls(*(float(x) for x in q[:7]), float(v.mean()))

    def to_dict(self) -> dict[str, float]:
        """``{"min", "p05", "p25", "median", "p75", "p95", "max", "mean"}``."""
        return {k: getattr(self, k) for k in ("min", "p05", "p25", "median", "p75", "p95",
                                              "max", "mean")}


@dataclass(frozen=True)
class WorkspaceSummary:
    """Summary of a :class:`WorkspaceAnalysis`.

    Attributes
    ----------
    samples : int
    fault_tolerance, worst_case, efficiency : MeasureStats
        Distributions of ``F``, of the worst case over all failure sets and of
        ``F / bound``.
    best : tuple of int
        0-based indices of the samples with the largest ``F``, best first.
    threshold : float or None
        Threshold on the post-failure ``sigma_min`` (task-row units).
    joints_considered : tuple of int
        0-based joints whose failure counts for the fractions: those with ``p_i > 0``.
    tolerant_fraction : float or None
        Fraction of samples whose post-failure ``sigma_min`` is at least ``threshold`` for
        every failure set that can occur (non-zero weight): a failure-tolerant workspace
        estimate.
    tolerant_fraction_per_joint : tuple of float or None
        The same fraction for each failure set on its own, in the order of
        ``WorkspaceAnalysis.failure_sets`` (for ``k = 1``: each joint, all ``n`` joints).
    tolerant_fraction_stderr : float or None
        Monte-Carlo standard error ``sqrt(f (1 - f) / N)`` of ``tolerant_fraction``.
    failures : int
        Number ``k`` of simultaneous failures.
    sets_considered : tuple of int
        0-based indices of the failure sets with non-zero weight (for ``k = 1`` the same as
        ``joints_considered``).
    worst_case_possible : MeasureStats or None
        Distribution of the worst case over the failure sets that can occur.
    """

    samples: int
    fault_tolerance: MeasureStats
    worst_case: MeasureStats
    efficiency: MeasureStats
    best: tuple[int, ...]
    threshold: float | None
    joints_considered: tuple[int, ...]
    tolerant_fraction: float | None
    tolerant_fraction_per_joint: tuple[float, ...] | None
    tolerant_fraction_stderr: float | None = None
    failures: int = 1
    sets_considered: tuple[int, ...] | None = None
    worst_case_possible: MeasureStats | None = None

    def to_dict(self, analysis: WorkspaceAnalysis) -> dict[str, Any]:
        """JSON-ready summary; joints numbered from 1.

        The summary holds indices into ``analysis``, the analysis it was made from: the
        rows of the best samples and the joints of each failure set are read from it.

        Keys: ``samples``, ``fault_tolerance``, ``worst_case``, ``worst_case_possible`` and
        ``efficiency`` (:meth:`MeasureStats.to_dict` each), ``threshold``,
        ``joints_considered``, ``tolerant_fraction``, ``tolerant_fraction_stderr``,
        ``tolerant_fraction_per_joint`` (``[{"joint", "fraction"}]``, single failures
        only), ``tolerant_fraction_per_set`` (``[{"joints", "fraction"}]``) and ``best``
        (:meth:`WorkspaceAnalysis.sample_dict` of each best sample, with its
        ``sample_index`` (0-based) and ``efficiency``).
        """
        per_joint = per_set = None
        if self.tolerant_fraction_per_joint is not None:
            if self.failures == 1:
                per_joint = [{"joint": j + 1, "fraction": f}
                             for j, f in enumerate(self.tolerant_fraction_per_joint)]
            per_set = [{"joints": [int(j) + 1 for j in S], "fraction": f}
                       for S, f in zip(analysis.failure_sets, self.tolerant_fraction_per_joint,
                                       strict=True)]
        possible = self.worst_case_possible or MeasureStats.of(analysis.worst_case_possible)
        return {
            "samples": self.samples,
            "fault_tolerance": self.fault_tolerance.to_dict(),
            "worst_case": self.worst_case.to_dict(),
            "worst_case_possible": possible.to_dict(),
            "efficiency": self.efficiency.to_dict(),
            "threshold": self.threshold,
            "joints_considered": [j + 1 for j in self.joints_considered],
            "tolerant_fraction": self.tolerant_fraction,
            "tolerant_fraction_stderr": self.tolerant_fraction_stderr,
            "tolerant_fraction_per_joint": per_joint,
            "tolerant_fraction_per_set": per_set,
            "best": [{"sample_index": i, **analysis.sample_dict(i),
                      "efficiency": float(analysis.efficiency[i])} for i in self.best],
        }


@dataclass(frozen=True, eq=False)
class WorkspaceAnalysis:
    """Fault tolerance of a chain at a set of configurations, for ``k`` simultaneous failures.

    Attributes
    ----------
    configurations : ndarray, shape (N, n)
        In input order.
    poses : ndarray, shape (N, 4, 4)
        End-effector world poses.
    task : TaskSpace
    probabilities, weights : ndarray, shape (n,)
        Joint failure probabilities and the weights ``w = p / sum p`` of eq. (4).
    singular_values : ndarray, shape (N, m)
        Pre-failure singular values of the task Jacobian, descending.
    post_failure_sigma_min : ndarray, shape (N, s)
        Smallest singular value after the joints of failure set ``j`` lock (column ``j``);
        ``s = n`` for ``k = 1`` (column ``i``: joint ``i`` locks).
    fault_tolerance, worst_case, bound : ndarray, shape (N,)
        ``F`` of eq. (3), the minimum over all failure sets, and ``sigma_1 F*(w, r)`` (NaN for
        ``k > 1``: no optimum is proved).
    joint_names : tuple of str
    failures : int
        Number ``k`` of simultaneous failures.
    failure_sets : ndarray of int, shape (s, k), optional
        0-based joints of each failure set (:func:`ftdesign.probabilities.failure_sets`); default
        the single joints.
    set_weights : ndarray, shape (s,), optional
        Weight of each failure set (:func:`ftdesign.probabilities.failure_set_weights`); default
        ``weights``.
    """

    configurations: NDArray[np.float64]
    poses: NDArray[np.float64]
    task: TaskSpace
    probabilities: NDArray[np.float64]
    weights: NDArray[np.float64]
    singular_values: NDArray[np.float64]
    post_failure_sigma_min: NDArray[np.float64]
    fault_tolerance: NDArray[np.float64]
    worst_case: NDArray[np.float64]
    bound: NDArray[np.float64]
    joint_names: tuple[str, ...]
    failures: int = 1
    failure_sets: NDArray[np.intp] | None = None
    set_weights: NDArray[np.float64] | None = None

    @classmethod
    def from_measures(
        cls, measures: FaultToleranceAnalysis, configurations: ArrayLike, poses: ArrayLike,
        task: TaskSpace, joint_names: tuple[str, ...],
    ) -> WorkspaceAnalysis:
        """The analysis record of the stacked task Jacobians at ``configurations``.

        Parameters
        ----------
        measures : FaultToleranceAnalysis
            :func:`ftdesign.measures.analyze_jacobian` of the ``(N, m, n)`` task Jacobians.
        configurations : array_like, shape (N, n)
        poses : array_like, shape (N, 4, 4)
        task : TaskSpace
        joint_names : tuple of str
        """
        return cls(
            configurations=np.asarray(configurations, dtype=float),
            poses=np.asarray(poses, dtype=float), task=task,
            probabilities=measures.probabilities, weights=measures.weights,
            singular_values=measures.singular_values,
            post_failure_sigma_min=measures.post_failure_sigma_min,
            fault_tolerance=measures.fault_tolerance, worst_case=measures.worst_case,
            bound=measures.bound, joint_names=tuple(joint_names), failures=measures.failures,
            failure_sets=measures.failure_sets, set_weights=measures.set_weights,
        )

    def __post_init__(self) -> None:
        if self.failure_sets is None:
            object.__setattr__(self, "failure_sets", failure_sets(len(self.weights), 1))
        if self.set_weights is None:
            object.__setattr__(self, "set_weights", self.weights)

    @cached_property  # sample_dict reads one row of it per sample
    def worst_case_possible(self) -> NDArray[np.float64]:
        """Minimum post-failure ``sigma_min`` over the failure sets that can occur (weight
        > 0), shape (N,) (:func:`ftdesign.measures.worst_case_possible`)."""
        return min_over_possible_sets(self.post_failure_sigma_min, self.set_weights)

    @property
    def optimal_fault_tolerance_per_sigma(self) -> float | None:
        """``F*(w, n - m)``: ``bound / sigma_1`` (eq. 15 / 29); None for ``k > 1``."""
        if self.failures > 1:
            return None
        return float(optimal_fault_tolerance(self.weights, 1.0,
                                             len(self.weights) - self.task.m))

    def sample_dict(self, i: int) -> dict[str, Any]:
        """Sample ``i`` (0-based): ``q``, ``fault_tolerance``, ``worst_case``,
        ``worst_case_possible``, ``post_failure_sigma_min`` (in the order of
        ``failure_sets``), ``bound`` and ``position``."""
        return {"q": self.configurations[i].tolist(),
                "fault_tolerance": float(self.fault_tolerance[i]),
                "worst_case": float(self.worst_case[i]),
                "worst_case_possible": float(self.worst_case_possible[i]),
                "post_failure_sigma_min": self.post_failure_sigma_min[i].tolist(),
                "bound": float(self.bound[i]),
                "position": self.positions[i].tolist()}

    def _repr_html_(self) -> str | None:
        """Jupyter display: summary table and histogram (:mod:`ftdesign.viewer.notebook`)."""
        return html_for(self, "workspace_analysis")

    def to_dict(self, threshold: float | None = None, top: int = 5) -> dict[str, Any]:
        """JSON-ready dictionary; joints numbered from 1.

        Keys: ``task`` (:meth:`~ftdesign.kinematics.TaskSpace.to_dict` with ``m`` and
        ``redundancy``), ``probabilities``, ``weights``, ``failures`` (``k``),
        ``failure_sets`` (``[{"joints", "weight"}]``), ``optimal_fault_tolerance_per_sigma``
        (null for ``k > 1``), ``summary`` (:meth:`WorkspaceSummary.to_dict` of
        :meth:`summary`) and ``samples`` (:meth:`sample_dict` of every sample, in input
        order).

        Parameters
        ----------
        threshold, top
            As for :meth:`summary`.
        """
        n = len(self.weights)
        return {
            "task": {**self.task.to_dict(), "m": self.task.m, "redundancy": n - self.task.m},
            "probabilities": self.probabilities.tolist(),
            "weights": self.weights.tolist(),
            "failures": self.failures,
            "failure_sets": [{"joints": [int(j) + 1 for j in S], "weight": float(w)}
                             for S, w in zip(self.failure_sets, self.set_weights, strict=True)],
            "optimal_fault_tolerance_per_sigma": self.optimal_fault_tolerance_per_sigma,
            "summary": self.summary(threshold, top).to_dict(self),
            "samples": [self.sample_dict(i) for i in range(len(self.configurations))],
        }

    def set_labels(self) -> tuple[str, ...]:
        """1-based labels of the failure sets, such as ``"2+4"``."""
        return tuple("+".join(str(int(j) + 1) for j in S) for S in self.failure_sets)

    @property
    def positions(self) -> NDArray[np.float64]:
        """End-effector positions, shape (N, 3)."""
        return self.poses[:, :3, 3]

    @property
    def efficiency(self) -> NDArray[np.float64]:
        """``F / bound`` in [0, 1], ``nan`` where the Jacobian is zero or there is no bound
        (``k > 1``); shape (N,)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.bound > 0, self.fault_tolerance / self.bound, np.nan)

    @property
    def has_bound(self) -> bool:
        """Whether ``bound`` holds the proved optimum (single failures only)."""
        return bool(np.any(np.isfinite(self.bound)))

    def best(self, count: int = 1) -> NDArray[np.intp]:
        """0-based indices of the ``count`` samples with the largest ``F``, best first."""
        order = np.argsort(-self.fault_tolerance, kind="stable")
        return order[: max(int(count), 0)]

    def tolerant(self, threshold: float) -> NDArray[np.bool_]:
        """Samples whose post-failure ``sigma_min`` is at least ``threshold`` for every
        failure set that can occur (non-zero weight; for ``k = 1`` the joints with
        ``p_i > 0``); shape (N,)."""
        can_fail = self.set_weights > 0
        return np.all(self.post_failure_sigma_min[:, can_fail] >= threshold, axis=-1)

    def summary(self, threshold: float | None = None, top: int = 5) -> WorkspaceSummary:
        """Distributions, best samples and failure-tolerant fractions.

        Parameters
        ----------
        threshold : float, optional
            Threshold on the post-failure ``sigma_min``; without it the fractions are None.
        top : int
            Number of best samples listed.
        """
        can_fail = tuple(int(i) for i in np.flatnonzero(self.probabilities > 0))
        N = len(self.fault_tolerance)
        frac = per_joint = stderr = None
        if threshold is not None:
            t = float(threshold)
            if not np.isfinite(t) or t < 0:
                raise ValueError(f"threshold must be a non-negative number, got {threshold!r}")
            frac = float(np.mean(self.tolerant(t))) if N else float("nan")
            per_joint = tuple(float(x) for x in np.mean(self.post_failure_sigma_min >= t, axis=0))
            threshold = t
            stderr = float(np.sqrt(frac * (1 - frac) / N)) if N else float("nan")
        return WorkspaceSummary(
            samples=N,
            fault_tolerance=MeasureStats.of(self.fault_tolerance),
            worst_case=MeasureStats.of(self.worst_case),
            efficiency=MeasureStats.of(self.efficiency),
            best=tuple(int(i) for i in self.best(top)),
            threshold=threshold,
            joints_considered=can_fail,
            tolerant_fraction=frac,
            tolerant_fraction_per_joint=per_joint,
            tolerant_fraction_stderr=stderr,
            failures=self.failures,
            sets_considered=tuple(int(i) for i in np.flatnonzero(self.set_weights > 0)),
            worst_case_possible=MeasureStats.of(self.worst_case_possible),
        )


def analyze_workspace(
    chain: KinematicChain,
    configurations: ArrayLike,
    task: TaskSpace | str = "full",
    probabilities: ArrayLike | None = None,
    progress: ProgressCallback | None = None,
    failures: int = 1,
    backend: str = "auto",
) -> WorkspaceAnalysis:
    """Fault tolerance of ``chain`` at each configuration.

    Parameters
    ----------
    chain : KinematicChain
        For example from :func:`ftdesign.interop.load_urdf`.
    configurations : array_like, shape (N, n)
        One configuration per row (radians for revolute joints, metres for prismatic).
    task : TaskSpace or str
        Task rows (:func:`ftdesign.kinematics.task_space`); needs fewer rows than joints.
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities (default all equal).
    progress : callable, optional
        ``progress(done, total)``, called as the Jacobians are evaluated.
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - m``; for ``k > 1`` the bound
        is NaN (see the module docstring).
    backend : {"auto", "numba", "numpy"}
        Kernels of the kinematics and the measures (:mod:`ftdesign.measures`), resolved
        once for all ``N`` configurations.

    Returns
    -------
    WorkspaceAnalysis

    Examples
    --------
    >>> from ftdesign.interop import load_urdf
    >>> urdf = '''<robot name="3r"><link name="b"/><link name="l1"/><link name="l2"/>
    ... <link name="l3"/><link name="tip"/>
    ... <joint name="j1" type="continuous"><parent link="b"/><child link="l1"/>
    ...   <axis xyz="0 0 1"/></joint>
    ... <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    ...   <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
    ... <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
    ...   <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
    ... <joint name="t" type="fixed"><parent link="l3"/><child link="tip"/>
    ...   <origin xyz="1 0 0"/></joint></robot>'''
    >>> chain = load_urdf(urdf, "tip", text=True)
    >>> a = analyze_workspace(chain, [[0.0, 1.0, 1.0]], "planar")
    >>> bool(a.fault_tolerance[0] <= a.bound[0])
    True
    """
    task = task_space(task) if not isinstance(task, TaskSpace) else task
    q = check_configurations(configurations, chain, "configurations")
    if q.ndim != 2 or len(q) == 0:
        raise ValueError(f"configurations must have shape (N, {chain.n}) with N >= 1, "
                         f"got shape {q.shape}")
    if task.m >= chain.n:
        raise ValueError(
            f"task {task.name!r} has {task.m} rows ({', '.join(task.row_names)}) but "
            f"{chain.name or 'the chain'} has {chain.n} joints; fault tolerance needs a "
            f"redundant task (fewer rows than joints): choose fewer task rows"
        )
    p = probabilities_or_equal(probabilities, chain.n)
    k = check_failures(failures, chain.n, task.m)
    if k > 1:
        failure_set_weights(p, chain.n, k)  # fails now if fewer than k joints can fail
    check_workspace_size(len(q), chain.n, task.m, k)
    report = progress or no_progress
    N = len(q)
    J = np.empty((N, 6, chain.n))
    poses = np.empty((N, 4, 4))
    report(0, N)
    both = getattr(chain, "jacobians_and_poses", None)  # optional: one pass for both
    with use_backend(resolve_backend(backend, batch=N)):  # one route for every chunk
        for start in range(0, N, CHUNK_CONFIGURATIONS):
            stop = min(start + CHUNK_CONFIGURATIONS, N)
            if both is not None:
                J[start:stop], poses[start:stop] = both(q[start:stop])
            else:
                J[start:stop] = chain.jacobian(q[start:stop])
                poses[start:stop] = chain.forward_kinematics(q[start:stop])
            report(stop, N)
        measures = analyze_jacobian(task_jacobian(J, task), p, k)
    return WorkspaceAnalysis.from_measures(measures, q, poses, task, chain.joint_names)


def binned_maximum(
    points: ArrayLike, values: ArrayLike, bins: int | tuple[int, int] = 40,
    extent: tuple[float, float, float, float] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Largest value in each cell of a 2-D grid: a map of the best measure per position.

    Parameters
    ----------
    points : array_like, shape (N, 2)
        Planar coordinates (e.g. x, y; or radius and height).
    values : array_like, shape (N,)
    bins : int or (int, int)
        Cells along each axis.
    extent : (xmin, xmax, ymin, ymax), optional
        Grid extent; default the bounding box of ``points``.

    Returns
    -------
    grid : ndarray, shape (bins_y, bins_x)
        Maximum of ``values`` in each cell, ``nan`` where no point falls.
    x_edges : ndarray, shape (bins_x + 1,)
    y_edges : ndarray, shape (bins_y + 1,)

    Examples
    --------
    >>> g, _, _ = binned_maximum([[0, 0], [0.1, 0.1], [1, 1]], [1.0, 3.0, 2.0], bins=2)
    >>> g.tolist()
    [[3.0, nan], [nan, 2.0]]
    """
    P = np.asarray(points, dtype=float)
    v = np.asarray(values, dtype=float)
    if P.ndim != 2 or P.shape[1] != 2 or len(P) != len(v):
        raise ValueError(f"points must have shape (N, 2) matching values (N,), got "
                         f"{P.shape} and {v.shape}")
    bx, by = (bins, bins) if np.ndim(bins) == 0 else bins
    if extent is None:
        lo, hi = P.min(axis=0), P.max(axis=0)
        pad = np.where(hi > lo, 0.0, 0.5)
        extent = (lo[0] - pad[0], hi[0] + pad[0], lo[1] - pad[1], hi[1] + pad[1])
    xe = np.linspace(extent[0], extent[1], int(bx) + 1)
    ye = np.linspace(extent[2], extent[3], int(by) + 1)
    ix = np.clip(np.searchsorted(xe, P[:, 0], side="right") - 1, 0, int(bx) - 1)
    iy = np.clip(np.searchsorted(ye, P[:, 1], side="right") - 1, 0, int(by) - 1)
    grid = np.full((int(by), int(bx)), -np.inf)
    ok = np.isfinite(v)
    np.maximum.at(grid, (iy[ok], ix[ok]), v[ok])
    grid[np.isneginf(grid)] = np.nan
    return grid, xe, ye
