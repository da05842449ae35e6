"""Fault tolerance of a robot at many configurations (beyond the paper).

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
stack at once (its ``bound`` is the optimum above), held by the result as its field
``analysis``.

"Workspace" in ftdesign means the failure-tolerant workspace of :mod:`ftdesign.ftw`; this
module analyses the configurations it is given or samples (``ftdesign analyze``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import resolve_backend, use_backend
from ..arm import Arm
from ..checks import check_count, check_failures
from ..display import displayed
from ..kinematics.chain import KinematicChain, check_configurations
from ..kinematics.task import TaskSpace, task_jacobian, task_space
from ..limits import MAX_CONFIGURATIONS, check_limit, check_memory
from ..measures import FaultToleranceAnalysis, analyze_jacobian, per_row, take_rows
from ..nullspace import optimal_fault_tolerance
from ..probabilities import failure_set_weights, probabilities_or_equal
from ..progress import ProgressCallback, no_progress

__all__ = [
    "MeasureStats",
    "WorkspaceAnalysis",
    "WorkspaceSummary",
    "analyze_configurations",
    "binned_maximum",
    "check_workspace_size",
    "sampling_limits",
    "sample_configurations",
    "summarize",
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


def check_workspace_size(count: int, n: int, m: int, *, failures: int = 1,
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
    >>> check_workspace_size(10**6, 12, 2, failures=3, name="--samples")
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


@dataclass(frozen=True, eq=False)
class WorkspaceSummary:
    """Summary of a :class:`WorkspaceAnalysis` (:func:`summarize`).

    Attributes
    ----------
    samples : int
    fault_tolerance, worst_case, worst_case_possible, efficiency : MeasureStats
        Distributions of ``F``, of the worst case over all failure sets, of the worst case
        over the failure sets that can occur and of ``F / bound``.
    best : tuple of int
        0-based indices of the samples with the largest ``F``, best first.
    best_samples : WorkspaceAnalysis
        The analysis of those samples alone, row ``r`` for ``best[r]``.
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
        ``failure_sets`` (for ``k = 1``: each joint, all ``n`` joints).
    tolerant_fraction_stderr : float or None
        Monte-Carlo standard error ``sqrt(f (1 - f) / N)`` of ``tolerant_fraction``.
    failures : int
        Number ``k`` of simultaneous failures.
    failure_sets : ndarray of int, shape (s, k)
        0-based joints of each failure set.
    sets_considered : tuple of int
        0-based indices of the failure sets with non-zero weight (for ``k = 1`` the same as
        ``joints_considered``).
    """

    samples: int
    fault_tolerance: MeasureStats
    worst_case: MeasureStats
    worst_case_possible: MeasureStats
    efficiency: MeasureStats
    best: tuple[int, ...]
    best_samples: WorkspaceAnalysis
    threshold: float | None
    joints_considered: tuple[int, ...]
    tolerant_fraction: float | None
    tolerant_fraction_per_joint: tuple[float, ...] | None
    tolerant_fraction_stderr: float | None
    failures: int
    failure_sets: NDArray[np.intp]
    sets_considered: tuple[int, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary; joints numbered from 1.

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
                       for S, f in zip(self.failure_sets, self.tolerant_fraction_per_joint,
                                       strict=True)]
        rows = self.best_samples
        return {
            "samples": self.samples,
            "fault_tolerance": self.fault_tolerance.to_dict(),
            "worst_case": self.worst_case.to_dict(),
            "worst_case_possible": self.worst_case_possible.to_dict(),
            "efficiency": self.efficiency.to_dict(),
            "threshold": self.threshold,
            "joints_considered": [j + 1 for j in self.joints_considered],
            "tolerant_fraction": self.tolerant_fraction,
            "tolerant_fraction_stderr": self.tolerant_fraction_stderr,
            "tolerant_fraction_per_joint": per_joint,
            "tolerant_fraction_per_set": per_set,
            "best": [{"sample_index": int(i), **rows.sample_dict(r),
                      "efficiency": float(rows.analysis.efficiency[r])}
                     for r, i in enumerate(self.best)],
        }


@displayed("workspace_analysis")
@dataclass(frozen=True, eq=False)
class WorkspaceAnalysis:
    """Fault tolerance of a chain at a set of configurations, for ``k`` simultaneous failures.

    ``configurations``, ``poses`` and the per-configuration fields of ``analysis`` (and of
    ``velocity``) follow the rows: :func:`ftdesign.measures.take_rows` and
    :func:`ftdesign.measures.concatenate_rows` select and join configurations.

    Attributes
    ----------
    analysis : FaultToleranceAnalysis
        :func:`ftdesign.measures.analyze_jacobian` of the ``(N, m, n)`` task Jacobians:
        probabilities, weights, failure sets and their weights, and per configuration the
        singular values, the post-failure ``sigma_min`` of each failure set, ``F``, the
        worst case, the bound ``sigma_1 F*(w, r)`` (NaN for ``k > 1``: no optimum is
        proved) and the efficiency ``F / bound``.
    configurations : ndarray, shape (N, n)
        In input order.
    poses : ndarray, shape (N, 4, 4)
        End-effector world poses.
    task : TaskSpace
    joint_names : tuple of str
    velocity : VelocityAnalysis or None
        The velocity measures of the same task Jacobians under joint velocity limits
        (:func:`ftdesign.velocity.analyze_velocity`), when they were asked for.
    """

    analysis: FaultToleranceAnalysis
    configurations: NDArray[np.float64] = per_row()
    poses: NDArray[np.float64] = per_row()
    task: TaskSpace
    joint_names: tuple[str, ...]
    velocity: Any = None  # VelocityAnalysis | None

    def __len__(self) -> int:
        """Number ``N`` of configurations."""
        return len(self.configurations)

    @property
    def optimal_fault_tolerance_per_sigma(self) -> float | None:
        """``F*(w, n - m)``: ``bound / sigma_1`` (eq. 15 / 29); None for ``k > 1``."""
        if self.analysis.failures > 1:
            return None
        w = self.analysis.weights
        return float(optimal_fault_tolerance(w, 1.0, len(w) - self.task.m))

    @property
    def positions(self) -> NDArray[np.float64]:
        """End-effector positions, shape (N, 3)."""
        return self.poses[:, :3, 3]

    def sample_dict(self, i: int) -> dict[str, Any]:
        """Sample ``i`` (0-based): ``q``, ``fault_tolerance``, ``worst_case``,
        ``worst_case_possible``, ``post_failure_sigma_min`` (in the order of
        ``failure_sets``), ``bound`` and ``position``; with :attr:`velocity`, also
        ``guaranteed_speed``, ``fault_tolerance_velocity``, ``worst_case_velocity`` and
        ``limiting_direction``."""
        a = self.analysis
        out = {"q": self.configurations[i].tolist(),
               "fault_tolerance": float(a.fault_tolerance[i]),
               "worst_case": float(a.worst_case[i]),
               "worst_case_possible": float(a.worst_case_possible[i]),
               "post_failure_sigma_min": a.post_failure_sigma_min[i].tolist(),
               "bound": float(a.bound[i]),
               "position": self.positions[i].tolist()}
        if self.velocity is not None:
            out.update(self.velocity.sample_dict(i))
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary; joints numbered from 1.

        Keys: ``task`` (:meth:`~ftdesign.kinematics.TaskSpace.to_dict` with ``m`` and
        ``redundancy``), ``probabilities``, ``weights``, ``failures`` (``k``),
        ``failure_sets`` (``[{"joints", "weight"}]``), ``optimal_fault_tolerance_per_sigma``
        (null for ``k > 1``), ``summary`` (:meth:`WorkspaceSummary.to_dict` of
        :func:`summarize` with its defaults: no threshold, five best samples; replace it by
        the summary you need) and ``samples`` (:meth:`sample_dict` of every sample, in
        input order).
        """
        a = self.analysis
        n = len(a.weights)
        return {
            "task": {**self.task.to_dict(), "m": self.task.m, "redundancy": n - self.task.m},
            "probabilities": a.probabilities.tolist(),
            "weights": a.weights.tolist(),
            "failures": a.failures,
            "failure_sets": [{"joints": [int(j) + 1 for j in S], "weight": float(w)}
                             for S, w in zip(a.failure_sets, a.set_weights, strict=True)],
            "optimal_fault_tolerance_per_sigma": self.optimal_fault_tolerance_per_sigma,
            "summary": summarize(self).to_dict(),
            "samples": [self.sample_dict(i) for i in range(len(self))],
        }

    def best(self, count: int = 1) -> NDArray[np.intp]:
        """0-based indices of the ``count`` samples with the largest ``F``, best first."""
        order = np.argsort(-self.analysis.fault_tolerance, kind="stable")
        return order[: max(int(count), 0)]

    def tolerant(self, threshold: float) -> NDArray[np.bool_]:
        """Samples whose post-failure ``sigma_min`` is at least ``threshold`` for every
        failure set that can occur (non-zero weight; for ``k = 1`` the joints with
        ``p_i > 0``); shape (N,)."""
        can_fail = self.analysis.set_weights > 0
        return np.all(self.analysis.post_failure_sigma_min[:, can_fail] >= threshold, axis=-1)


def summarize(analysis: WorkspaceAnalysis, *, threshold: float | None = None,
              top: int = 5) -> WorkspaceSummary:
    """Distributions, best samples and failure-tolerant fractions of an analysis.

    Parameters
    ----------
    analysis : WorkspaceAnalysis
    threshold : float, optional
        Threshold on the post-failure ``sigma_min``; without it the fractions are None.
    top : int
        Number of best samples listed.

    Returns
    -------
    WorkspaceSummary

    Raises
    ------
    ValueError
        If ``threshold`` is negative or not finite.
    """
    a = analysis.analysis
    can_fail = tuple(int(i) for i in np.flatnonzero(a.probabilities > 0))
    N = len(a.fault_tolerance)
    frac = per_joint = stderr = None
    if threshold is not None:
        t = float(threshold)
        if not np.isfinite(t) or t < 0:
            raise ValueError(f"threshold must be a non-negative number, got {threshold!r}")
        frac = float(np.mean(analysis.tolerant(t))) if N else float("nan")
        per_joint = tuple(float(x) for x in np.mean(a.post_failure_sigma_min >= t, axis=0))
        threshold = t
        stderr = float(np.sqrt(frac * (1 - frac) / N)) if N else float("nan")
    best = analysis.best(top)
    return WorkspaceSummary(
        samples=N,
        fault_tolerance=MeasureStats.of(a.fault_tolerance),
        worst_case=MeasureStats.of(a.worst_case),
        worst_case_possible=MeasureStats.of(a.worst_case_possible),
        efficiency=MeasureStats.of(a.efficiency),
        best=tuple(int(i) for i in best),
        best_samples=take_rows(analysis, best),
        threshold=threshold,
        joints_considered=can_fail,
        tolerant_fraction=frac,
        tolerant_fraction_per_joint=per_joint,
        tolerant_fraction_stderr=stderr,
        failures=a.failures,
        failure_sets=a.failure_sets,
        sets_considered=tuple(int(i) for i in np.flatnonzero(a.set_weights > 0)),
    )


def _chain_of(arm: Arm | KinematicChain, task: TaskSpace | str | None,
              probabilities: ArrayLike | None,
              ) -> tuple[KinematicChain, TaskSpace, ArrayLike | None]:
    """The chain, the task rows and the probabilities of an arm or of a bare chain."""
    if not isinstance(arm, Arm):
        task = "full" if task is None else task
        return arm, task if isinstance(task, TaskSpace) else task_space(task), probabilities
    if task is not None or probabilities is not None:
        raise TypeError("an Arm carries its task rows and probabilities; give them to "
                        "arm_from_chain, not to analyze_configurations")
    if arm.chain is None:
        raise ValueError("analyze_configurations needs a kinematic chain; this arm is a "
                         "planar arm given by its link lengths only: build it with "
                         "arm_from_chain (e.g. ftdesign.interop.dh.dh_chain of its DH table)")
    return arm.chain, arm.task, arm.probabilities


def analyze_configurations(
    arm: Arm | KinematicChain,
    configurations: ArrayLike,
    *,
    task: TaskSpace | str | None = None,
    probabilities: ArrayLike | None = None,
    failures: int = 1,
    backend: str = "auto",
    progress: ProgressCallback | None = None,
) -> WorkspaceAnalysis:
    """Fault tolerance of an arm at each of the given configurations.

    Parameters
    ----------
    arm : Arm or KinematicChain
        A checked arm with a chain (:func:`ftdesign.arm.arm_from_chain`), which carries
        the task rows and the probabilities; or a bare chain, for example from
        :func:`ftdesign.interop.load_urdf`.
    configurations : array_like, shape (N, n)
        One configuration per row (radians for revolute joints, metres for prismatic).
    task : TaskSpace or str, optional
        Task rows of a bare chain (:func:`ftdesign.kinematics.task_space`; default
        ``"full"``); needs fewer rows than joints. Not with an Arm.
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities of a bare chain (default all equal). Not with an Arm.
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - m``; for ``k > 1`` the bound
        is NaN (see the module docstring).
    backend : {"auto", "numba", "numpy"}
        Kernels of the kinematics and the measures (:mod:`ftdesign.measures`), resolved
        once for all ``N`` configurations.
    progress : callable, optional
        ``progress(done, total)``, called as the Jacobians are evaluated.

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
    >>> a = analyze_configurations(chain, [[0.0, 1.0, 1.0]], task="planar")
    >>> bool(a.analysis.fault_tolerance[0] <= a.analysis.bound[0])
    True
    >>> from ftdesign.arm import arm_from_chain
    >>> arm = arm_from_chain(chain, task="planar", probabilities=[0.1, 0.2, 0.3])
    >>> analyze_configurations(arm, [[0.0, 1.0, 1.0]]).analysis.weights.round(4).tolist()
    [0.1667, 0.3333, 0.5]
    """
    chain, task, probabilities = _chain_of(arm, task, probabilities)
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
    check_workspace_size(len(q), chain.n, task.m, failures=k)
    return measure_checked(chain, q, task, p, k, backend=backend, progress=progress)


def measure_checked(
    chain: KinematicChain, q: NDArray[np.float64], task: TaskSpace,
    probabilities: NDArray[np.float64], failures: int, *, backend: str = "auto",
    progress: ProgressCallback | None = None,
) -> WorkspaceAnalysis:
    """:func:`analyze_configurations` of inputs that are already checked (no check again).

    The core that :func:`analyze_configurations` runs after its checks, and that each
    chunk of :func:`ftdesign.analysis.large.analyze_request` runs: ``q`` of shape (N, n),
    N >= 1, finite; a redundant ``task``; ``probabilities`` of shape (n,); ``failures`` a
    valid k. See :func:`ftdesign.analysis.request.check_analysis_request`.
    """
    p, k = probabilities, failures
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
    return WorkspaceAnalysis(analysis=measures, configurations=q, poses=poses, task=task,
                             joint_names=tuple(chain.joint_names))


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
