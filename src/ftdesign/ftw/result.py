"""Result records of the failure-tolerant workspace (planar and spatial alike).

On the grid of :class:`~ftdesign.ftw.grid.WorkspaceGrid` (pixels in 2-D, voxels in 3-D), a
:class:`FailureTolerantWorkspace` holds the sampled sets

- ``pre_failure``: W(A), the points reachable inside the artificial limits A;
- ``tolerant[i]``: T_i(A), the points still reachable after joint i locks anywhere in
  [a_i^lo, a_i^hi] (the healthy joints then use their whole physical range C);
- ``ftw``: FTW(A) = W(A) intersected with every T_i(A);
- ``reliability``: rho(x) = sum_i w_i [x in T_i(A)] on W(A) (zero outside W(A));

together with their measures (areas in 2-D, volumes in 3-D) and the terms of their error
estimate (:mod:`ftdesign.ftw.budget`). A :class:`TaskEvaluation` holds rho, the guarantee
``x in FTW(A)`` and P(X, A) for a task set X. Both planar and spatial back ends build these
records through :meth:`FailureTolerantWorkspace.from_masks` and
:meth:`TaskEvaluation.from_membership`, so the measures are counted one way everywhere.
:class:`LimitOptimization` is the result of :func:`ftdesign.ftw.optimize_limits`, with its
search settings :class:`LimitSearch`.

Angles are radians in the records and degrees in :meth:`~FailureTolerantWorkspace.to_dict`
(as the CLI shows them; a prismatic joint's limits are metres in both); joints are
numbered from 0 in the API and from 1 in the dict.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arm import JOINT_UNITS, limits_to_user
from ..checks import check_weights
from ..display import displayed
from .budget import PlanarErrorBudget, ReferenceRun, SpatialErrorBudget, SpatialRun
from .grid import WorkspaceGrid, boundary_cells, grid_error_estimate

__all__ = [
    "ESTIMATE_DIRECTIONS",
    "FailureTolerantWorkspace",
    "LimitOptimization",
    "LimitSearch",
    "TaskEvaluation",
    "check_search_counts",
    "limits_to_degrees",
]

#: Allowed values of :attr:`FailureTolerantWorkspace.estimate_direction`:
#: ``"exact"`` (every sample point classified exactly), ``"outer"`` (the sampled T_i(A)
#: contain the true ones at the sample points: lock angles were sampled),
#: ``"inner"`` (the sampled sets are contained in the true ones), ``"two-sided"``.
ESTIMATE_DIRECTIONS = ("exact", "outer", "inner", "two-sided")


def limits_to_degrees(limits: NDArray[np.float64], joint_types: tuple[str, ...] = ()
                      ) -> list[list[float | None]]:
    """``[lo, hi]`` pairs in the user's units: degrees for revolute joints, metres for
    prismatic ones (``joint_types``; empty: every joint revolute); an infinite bound
    (unlimited) becomes ``None``.

    Examples
    --------
    >>> limits_to_degrees(np.array([[-np.pi, np.inf], [-0.1, 0.1]]), ("revolute", "prismatic"))
    [[-180.0, None], [-0.1, 0.1]]
    """
    limits = np.asarray(limits, float)
    types = tuple(joint_types) or ("revolute",) * len(limits)
    out: list[list[float | None]] = []
    # rounded to 10 decimals: degrees -> radians -> degrees should read as typed
    for lo, hi in limits_to_user(limits, types):
        out.append([None if not np.isfinite(v) else round(float(v), 10) for v in (lo, hi)])
    return out


@displayed("task_evaluation")
@dataclass(frozen=True)
class TaskEvaluation:
    """rho, guarantees and P(X, A) for a task set X of points.

    Attributes
    ----------
    points : ndarray, shape (k, dim)
    in_pre_failure : ndarray of bool, shape (k,)
        Whether each point is in W(A).
    tolerant : ndarray of bool, shape (n, k)
        Whether point j is in T_i(A).
    weights : ndarray, shape (n,)
    rho : ndarray, shape (k,)
        sum_i w_i [x_j in T_i(A)] for points in W(A), 0 for points outside W(A).
    guaranteed : ndarray of bool, shape (k,)
        x_j in FTW(A).
    task_probability : float
        P(X, A) = sum_i w_i [X in T_i(A)], taken over X inside W(A) (a task outside W(A)
        cannot be done before a failure either, so P = 0 then).
    """

    points: NDArray[np.float64]
    in_pre_failure: NDArray[np.bool_]
    tolerant: NDArray[np.bool_]
    weights: NDArray[np.float64]
    rho: NDArray[np.float64]
    guaranteed: NDArray[np.bool_]
    task_probability: float

    @classmethod
    def from_membership(
        cls, points: ArrayLike, in_pre_failure: ArrayLike, tolerant: ArrayLike, weights: ArrayLike
    ) -> TaskEvaluation:
        """Assemble from membership flags; rho, the guarantees and P(X, A) follow.

        Examples
        --------
        >>> ev = TaskEvaluation.from_membership(
        ...     [[0.5, 0.0], [1.0, 0.0]], [True, True], [[True, True], [True, False]], [0.5, 0.5])
        >>> ev.rho.tolist(), ev.guaranteed.tolist(), ev.task_probability
        ([1.0, 0.5], [True, False], 0.5)
        """
        p = np.atleast_2d(np.asarray(points, float))
        inw = np.asarray(in_pre_failure, bool).reshape(-1)
        tol = np.asarray(tolerant, bool)
        w = check_weights(weights, tol.shape[0])
        if tol.shape != (w.size, p.shape[0]) or inw.shape != (p.shape[0],):
            raise ValueError(
                f"tolerant must have shape (n, k) = ({w.size}, {p.shape[0]}) and in_pre_failure"
                f" ({p.shape[0]},), got {tol.shape} and {inw.shape}"
            )
        rho = np.where(inw, w @ tol.astype(float), 0.0)
        guaranteed = inw & tol.all(axis=0)
        prob = float(w @ tol.all(axis=1).astype(float)) if inw.all() and p.shape[0] else 0.0
        return cls(p, inw, tol, w, rho, guaranteed, prob)

    def to_dict(self) -> dict[str, Any]:
        return {
            "task_probability": self.task_probability,
            "all_guaranteed": bool(self.guaranteed.all()),
            "points": [
                {
                    "point": self.points[j].tolist(),
                    "in_pre_failure": bool(self.in_pre_failure[j]),
                    "rho": float(self.rho[j]),
                    "guaranteed": bool(self.guaranteed[j]),
                    "tolerant_joints": [int(i) + 1 for i in np.flatnonzero(self.tolerant[:, j])],
                }
                for j in range(self.points.shape[0])
            ],
        }


@displayed("failure_tolerant_workspace")
@dataclass(frozen=True)
class FailureTolerantWorkspace:
    """The sampled failure-tolerant workspace of one robot for one choice of A.

    Build it with :meth:`from_masks`, which counts every measure from the masks. A measure
    is an area for a planar arm (``grid.dim == 2``) and a volume for a spatial one
    (:attr:`measure_name`); the JSON document keeps the keys ``*_area`` for both
    (``docs/json.md``).

    Attributes
    ----------
    grid : WorkspaceGrid
    pre_failure : ndarray of bool, shape grid.shape
        W(A) at the cell centres.
    tolerant : ndarray of bool, shape (n, *grid.shape)
        T_i(A) at the cell centres (not intersected with W(A)).
    ftw : ndarray of bool, shape grid.shape
        FTW(A) = W(A) and every T_i(A).
    reliability : ndarray, shape grid.shape
        rho(x) = sum_i w_i [x in T_i(A)] on W(A); 0 outside W(A).
    weights : ndarray, shape (n,)
        w_i = p_i / sum p (eq. 4).
    physical_limits : ndarray, shape (n, 2)
        C, radians (metres for prismatic joints); ``-inf``/``inf`` for an unlimited joint.
    artificial_limits : ndarray, shape (n, 2)
        A, radians (metres for prismatic joints).
    pre_failure_measure : float
        |W(A)|.
    tolerant_measure : ndarray, shape (n,)
        |W(A) ∩ T_i(A)| per joint, so that R(A) = w @ tolerant_measure.
    ftw_measure : float
        |FTW(A)|.
    expected_tolerant_measure : float
        R(A) = sum_i w_i |W(A) ∩ T_i(A)|.
    expected_fraction : float
        R(A) / |W(A)| (0 when W(A) is empty).
    resolution : int
        Grid cells along the longest grid axis.
    lock_samples : int
        Lock angles sampled per joint (0 where the lock interval was treated exactly).
    error_estimate : float
        Estimated absolute error of the reported measures (the back end's
        :attr:`budget` itemizes it).
    estimate_direction : str
        One of :data:`ESTIMATE_DIRECTIONS`: how the sampled T_i(A) relate to the true ones
        at the sample points.
    grid_error_bound : float
        The cell measure times the largest number of boundary cells
        (:func:`~ftdesign.ftw.grid.boundary_cells`) of the counted sets: a bound on the
        counting error whenever the grid resolves the boundary.
    method : str
        A short description of how membership was decided.
    link_lengths : ndarray, shape (n,), or None
        A planar arm's link lengths (None for a spatial arm).
    budget : PlanarErrorBudget or SpatialErrorBudget or None
        The terms of ``error_estimate``.
    run : SpatialRun or ReferenceRun or None
        How the sampled route went (counts, timings).
    warnings : tuple of str
        What the caller should know about the estimate (for example a set thinner than a
        grid cell); the command line prints each on one line.
    joint_types : tuple of str
        ``"revolute"`` or ``"prismatic"`` per joint (empty: every joint revolute, as a
        planar arm's); :meth:`to_dict` gives limits in degrees or metres accordingly.
    """

    grid: WorkspaceGrid
    pre_failure: NDArray[np.bool_]
    tolerant: NDArray[np.bool_]
    ftw: NDArray[np.bool_]
    reliability: NDArray[np.float64]
    weights: NDArray[np.float64]
    physical_limits: NDArray[np.float64]
    artificial_limits: NDArray[np.float64]
    pre_failure_measure: float
    tolerant_measure: NDArray[np.float64]
    ftw_measure: float
    expected_tolerant_measure: float
    expected_fraction: float
    resolution: int
    lock_samples: int
    error_estimate: float
    estimate_direction: str
    grid_error_bound: float
    method: str = ""
    link_lengths: NDArray[np.float64] | None = None
    budget: PlanarErrorBudget | SpatialErrorBudget | None = None
    run: SpatialRun | ReferenceRun | None = None
    warnings: tuple[str, ...] = ()
    joint_types: tuple[str, ...] = ()

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.weights.size)

    @property
    def joint_units(self) -> tuple[str, ...]:
        """Each joint's unit in :meth:`to_dict` (``"deg"`` revolute, ``"m"`` prismatic)."""
        return tuple(JOINT_UNITS[t] for t in (self.joint_types or ("revolute",) * self.n))

    @property
    def measure_name(self) -> str:
        """``"area"`` (planar grid) or ``"volume"`` (voxel grid): what the measures are."""
        return "area" if self.grid.dim == 2 else "volume"

    @property
    def counted_sets(self) -> list[NDArray[np.bool_]]:
        """The masks whose measures are reported: W(A), FTW(A), then each W(A) ∩ T_i(A)."""
        return [self.pre_failure, self.ftw] + [self.pre_failure & t for t in self.tolerant]

    @classmethod
    def from_masks(
        cls,
        grid: WorkspaceGrid,
        pre_failure: ArrayLike,
        tolerant: ArrayLike,
        weights: ArrayLike,
        *,
        physical_limits: ArrayLike,
        artificial_limits: ArrayLike,
        lock_samples: int,
        estimate_direction: str,
        method: str = "",
        error_estimate: float | None = None,
        link_lengths: ArrayLike | None = None,
        budget: PlanarErrorBudget | SpatialErrorBudget | None = None,
        run: SpatialRun | ReferenceRun | None = None,
        warnings: tuple[str, ...] = (),
        joint_types: tuple[str, ...] = (),
    ) -> FailureTolerantWorkspace:
        """Count measures, FTW(A) and rho from the masks W(A) and T_i(A).

        ``error_estimate`` defaults to :func:`~ftdesign.ftw.grid.grid_error_estimate` of
        W(A), of every W(A) ∩ T_i(A) and of FTW(A); a back end that samples lock angles
        adds its own sampling term.

        Examples
        --------
        >>> g = WorkspaceGrid(2, (0.0, 0.0), 1.0, (2, 2))
        >>> W = np.ones((2, 2), bool)
        >>> T = np.array([[[1, 1], [0, 0]], [[1, 1], [1, 1]]], bool)
        >>> r = FailureTolerantWorkspace.from_masks(
        ...     g, W, T, [0.25, 0.75], physical_limits=[[-4, 4], [-4, 4]],
        ...     artificial_limits=[[-1, 1], [-1, 1]], lock_samples=0,
        ...     estimate_direction="exact")
        >>> r.pre_failure_measure, r.tolerant_measure.tolist(), r.ftw_measure
        (4.0, [2.0, 4.0], 2.0)
        >>> r.expected_tolerant_measure, r.measure_name
        (3.5, 'area')
        """
        W = np.asarray(pre_failure, bool)
        T = np.asarray(tolerant, bool)
        if W.shape != grid.shape or T.ndim != W.ndim + 1 or T.shape[1:] != grid.shape:
            raise ValueError(
                f"pre_failure must have shape {grid.shape} and tolerant (n, *{grid.shape}), "
                f"got {W.shape} and {T.shape}"
            )
        n = T.shape[0]
        w = check_weights(weights, n)
        A = np.asarray(artificial_limits, float).reshape(n, 2)
        C = np.asarray(physical_limits, float).reshape(n, 2)
        if estimate_direction not in ESTIMATE_DIRECTIONS:
            raise ValueError(
                f"estimate_direction must be one of {ESTIMATE_DIRECTIONS}, "
                f"got {estimate_direction!r}"
            )
        WT = T & W
        ftw = W & T.all(axis=0)
        rho = np.where(W, np.tensordot(w, T.astype(float), axes=1), 0.0)
        cm = grid.cell_measure
        w_measure = float(W.sum()) * cm
        t_measure = WT.reshape(n, -1).sum(axis=1).astype(float) * cm
        r = float(w @ t_measure)
        counted = [W, ftw] + [WT[i] for i in range(n)]
        if error_estimate is None:
            error_estimate = grid_error_estimate(counted, cm)
        return cls(
            grid=grid,
            pre_failure=W,
            tolerant=T,
            ftw=ftw,
            reliability=rho,
            weights=w,
            physical_limits=C,
            artificial_limits=A,
            pre_failure_measure=w_measure,
            tolerant_measure=t_measure,
            ftw_measure=float(ftw.sum()) * cm,
            expected_tolerant_measure=r,
            expected_fraction=r / w_measure if w_measure > 0 else 0.0,
            resolution=int(max(grid.shape)),
            lock_samples=int(lock_samples),
            error_estimate=float(error_estimate),
            estimate_direction=estimate_direction,
            grid_error_bound=max(boundary_cells(m) for m in counted) * cm,
            method=method,
            link_lengths=None if link_lengths is None else np.asarray(link_lengths, float),
            budget=budget,
            run=run,
            warnings=tuple(warnings),
            joint_types=tuple(joint_types),
        )

    def details(self) -> dict[str, Any]:
        """The ``details`` of the JSON document: the link lengths (planar), the budget's
        terms, the run's counts and ``grid_error_bound``, with the warnings if any."""
        doc: dict[str, Any] = {}
        if self.link_lengths is not None:
            doc["links"] = self.link_lengths.tolist()
        if self.budget is not None:
            doc.update(self.budget.to_dict())
        if self.run is not None:
            doc.update(self.run.to_dict())
        doc["grid_error_bound"] = self.grid_error_bound
        if self.warnings:
            doc["warnings"] = list(self.warnings)
        return doc

    def evaluate_points(self, points: ArrayLike) -> TaskEvaluation:
        """rho, guarantees and P(X, A) for task points, read from the cells that hold them.

        A back end that decides points exactly (:func:`ftdesign.ftw.planar_tasks`) is
        better; this lookup carries the grid's resolution. Points outside the grid are in
        no set.

        Examples
        --------
        >>> g = WorkspaceGrid(2, (0.0, 0.0), 1.0, (2, 1))
        >>> r = FailureTolerantWorkspace.from_masks(
        ...     g, [[True], [True]], [[[True], [False]]], [1.0], physical_limits=[[-4, 4]],
        ...     artificial_limits=[[-1, 1]], lock_samples=0, estimate_direction="exact")
        >>> r.evaluate_points([[0.5, 0.5], [1.5, 0.5]]).rho.tolist()
        [1.0, 0.0]
        """
        p = np.atleast_2d(np.asarray(points, float))
        idx, inside = self.grid.index_of(p)
        key = tuple(idx.T)
        in_w = self.pre_failure[key] & inside
        tol = self.tolerant[(slice(None), *key)] & inside[None, :]
        return TaskEvaluation.from_membership(p, in_w, tol, self.weights)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict: joints numbered from 1, angles in degrees (the masks themselves
        are in :meth:`masks_dict`)."""
        doc: dict[str, Any] = {
            "dimension": self.grid.dim,
            "joints": list(range(1, self.n + 1)),
            "weights": self.weights.tolist(),
            "pre_failure_area": self.pre_failure_measure,
            "tolerant_area": self.tolerant_measure.tolist(),
            "ftw_area": self.ftw_measure,
            "expected_tolerant_area": self.expected_tolerant_measure,
            "expected_fraction": self.expected_fraction,
            "artificial_limits": limits_to_degrees(self.artificial_limits, self.joint_types),
            "joint_limits": limits_to_degrees(self.physical_limits, self.joint_types),
            "joint_units": list(self.joint_units),
            "resolution": self.resolution,
            "lock_samples": self.lock_samples,
            "error_estimate": self.error_estimate,
            "estimate_direction": self.estimate_direction,
            "method": self.method,
            "grid": self.grid.to_dict(),
            "details": self.details(),
        }
        intervals = getattr(self.budget, "intervals", None)
        if intervals is not None:  # spatial results: [inner, outer] of every measure
            doc.update(intervals.keys())
        return doc

    def masks_dict(self) -> dict[str, Any]:
        """The masks as nested lists of 0/1 (``pre_failure``, ``tolerant``, ``ftw``) and the
        reliability map, for a file of its own: a grid's worth of numbers per set."""
        return {
            "pre_failure": self.pre_failure.astype(np.uint8).tolist(),
            "tolerant": self.tolerant.astype(np.uint8).tolist(),
            "ftw": self.ftw.astype(np.uint8).tolist(),
            "reliability": self.reliability.tolist(),
        }


def check_search_counts(record: Any, least: dict[str, int]) -> None:
    """Check that each field of a frozen search record named in ``least`` is an integer of
    at least its value, and store it as a plain int (the one checker of the search
    records :class:`LimitSearch` and :class:`~ftdesign.ftw.spatial.SpatialLimitSearch`)."""
    for name, low in least.items():
        v = getattr(record, name)
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
            raise ValueError(f"{name} must be an integer >= {low}, got {v!r}")
        object.__setattr__(record, name, int(v))


@dataclass(frozen=True)
class LimitSearch:
    """How :func:`~ftdesign.ftw.optimize_limits` searches: grids, starts and search sizes.

    Attributes
    ----------
    resolution : int
        Final grid (the reported workspace and each start's value).
    search_resolution, refine_resolution : int
        Grids of the global search and of the Nelder-Mead polish.
    starts : int
        Independent seeded global searches.
    popsize, maxiter : int
        Differential-evolution population factor and generations per start.
    refine_iterations : int
        Nelder-Mead iterations per start (0: no polish).
    lock_samples : int
        Lock angles where lambda must be sampled (see
        :func:`~ftdesign.ftw.planar.planar_ftw`).
    seed : int

    Examples
    --------
    >>> LimitSearch(starts=2).starts
    2
    >>> LimitSearch(maxiter=0)
    Traceback (most recent call last):
    ...
    ValueError: maxiter must be an integer >= 1, got 0
    """

    resolution: int = 128
    search_resolution: int = 40
    refine_resolution: int = 80
    starts: int = 4
    popsize: int = 8
    maxiter: int = 40
    refine_iterations: int = 150
    lock_samples: int = 180
    seed: int = 0

    def __post_init__(self) -> None:
        check_search_counts(self, {"resolution": 2, "search_resolution": 2,
                                   "refine_resolution": 2, "starts": 1, "popsize": 1,
                                   "maxiter": 1, "refine_iterations": 0, "lock_samples": 2,
                                   "seed": 0})

    def to_dict(self) -> dict[str, int]:
        return {"seed": self.seed, "starts": self.starts, "popsize": self.popsize,
                "maxiter": self.maxiter, "refine_iterations": self.refine_iterations,
                "search_resolution": self.search_resolution,
                "refine_resolution": self.refine_resolution, "resolution": self.resolution,
                "lock_samples": self.lock_samples}


@displayed("limit_optimization")
@dataclass(frozen=True)
class LimitOptimization:
    """The best artificial limits found, with the spread over the starts.

    Attributes
    ----------
    objective : str
    value : float
        The objective of the best start on the final grid (R, |FTW| or P(X, A)).
    lengths : ndarray, shape (n,)
    artificial_limits : ndarray, shape (n, 2)
        Radians.
    start_values : ndarray, shape (starts,)
        Each start's result on the final grid.
    start_lengths : ndarray, shape (starts, n)
    start_limits : ndarray, shape (starts, n, 2)
    workspace : FailureTolerantWorkspace
        The best design on the final grid.
    tasks : TaskEvaluation or None
    evaluations : int
        Objective evaluations over all starts.
    settings : dict
        Seed, starts, grids and search sizes.
    """

    objective: str
    value: float
    lengths: NDArray[np.float64]
    artificial_limits: NDArray[np.float64]
    start_values: NDArray[np.float64]
    start_lengths: NDArray[np.float64]
    start_limits: NDArray[np.float64]
    workspace: FailureTolerantWorkspace
    tasks: TaskEvaluation | None
    evaluations: int
    settings: dict[str, Any] = field(default_factory=dict)

    def spread(self) -> dict[str, float]:
        """Best, median, worst and standard deviation of the starts' values."""
        v = self.start_values
        return {"best": float(v.max()), "median": float(np.median(v)),
                "worst": float(v.min()), "std": float(v.std())}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (limits in degrees for revolute joints and metres for prismatic
        ones, as the CLI shows them)."""
        types = self.workspace.joint_types
        return {
            "objective": self.objective,
            "value": self.value,
            "links": self.lengths.tolist(),
            "artificial_limits": limits_to_degrees(self.artificial_limits, types),
            "joint_units": list(self.workspace.joint_units),
            "starts": [
                {"value": float(v), "links": ln.tolist(),
                 "artificial_limits": limits_to_degrees(a, types)}
                for v, ln, a in zip(self.start_values, self.start_lengths, self.start_limits,
                                    strict=True)
            ],
            "spread": self.spread(),
            "evaluations": self.evaluations,
            "settings": dict(self.settings),
        }
