"""Optimal artificial limits A of a spatial arm (position task): global search, then finer.

A T_i(A) depends on A only through A_i (joint i locks somewhere in A_i, the others use C),
so on a fixed lattice of lock angles over C_i it is an AND of precomputed masks,
``T_i([lambda_p, lambda_q]) = AND_{p <= k <= q} W_i(lambda_k)``, answered in two ANDs by a
sparse table (:class:`_Model`). Only W(A) is marked again for every candidate A, by batched
forward kinematics inside A. So an objective costs one marking of W(A):

1. *global search*: for each of ``starts`` seeds, differential evolution over the 2m
   lattice indices ``(p_i, q_i)`` of the m joints that vary (integers, ``p_i <= q_i``, a
   width of at least ``min_width``), on the search grid with a ``lattice``-point lock
   lattice (the hit masks of the samples: voxels the sampled sets meet);
2. *finer*: each start's best, moved to the refine grid and the nested lattice of
   ``2 lattice - 1`` points, is polished by coordinate moves of one end by one or two
   lattice steps while the objective rises;
3. *final*: the best start's A is evaluated by :func:`~ftdesign.ftw.spatial.spatial_workspace`
   at ``resolution`` (inverse-kinematics refinement, intervals), and for ``"tasks"`` by
   :func:`~ftdesign.ftw.spatial.spatial_tasks` at the points.

The coarse values steer the search; the reported value is the final one, and the starts'
spread is given on the refine grid. A joint sampled over a whole turn is searched as the
range ``[-pi, pi]`` (an arc through ``pi`` is not a candidate).
"""

from __future__ import annotations

import time
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage
from scipy.optimize import differential_evolution

from ...executor import make_executor
from ...kinematics.chain import KinematicChain
from ...probabilities import probabilities_or_equal, weights_from_probabilities
from ...progress import ProgressCallback, no_progress
from ..result import LimitOptimization, check_search_counts
from ._arm import SpatialArm, check_spatial_arm, moving_joints, spatial_grid
from ._marking import SetPlan, _Marker, _Parts, mark_unit
from .guarantee import guarantee_points
from .tasks import spatial_tasks
from .workspace import _with_split, spatial_workspace

__all__ = ["SPATIAL_OBJECTIVES", "SpatialLimitSearch", "optimize_spatial_limits"]

#: What :func:`optimize_spatial_limits` maximizes.
SPATIAL_OBJECTIVES = ("expected", "ftw", "tasks")

#: Weight of R(A) / |W(C)| added to P(X, A) by the ``"tasks"`` objective (the tie-break).
TIE_BREAK = 1e-3


@dataclass(frozen=True)
class SpatialLimitSearch:
    """How :func:`optimize_spatial_limits` searches.

    Attributes
    ----------
    search_resolution, refine_resolution, resolution : int
        Voxels along the longest edge of the global search's grid, of the polish's, and of
        the final evaluation.
    lattice : int
        Lock angles per joint over C on the search grid (the polish uses
        ``2 lattice - 1``, nested).
    starts : int
        Independent seeded global searches.
    popsize, maxiter : int
        Differential evolution's population factor and generations per start.
    sweeps : int
        Passes of coordinate moves per start on the refine grid.
    points_per_voxel : int
        Marked points per voxel of W(A) and of each W_i(lambda_k) (search and polish).
    lock_samples, lock_refinement : int
        Of the final evaluation (:func:`~ftdesign.ftw.spatial.spatial_workspace`).
    seed : int

    Examples
    --------
    >>> s = SpatialLimitSearch(starts=3, lattice=9)
    >>> (s.starts, s.lattice, s.refine_resolution)
    (3, 9, 24)
    >>> SpatialLimitSearch(lattice=2)
    Traceback (most recent call last):
    ...
    ValueError: lattice must be an integer >= 3, got 2
    """

    search_resolution: int = 16
    refine_resolution: int = 24
    resolution: int = 32
    lattice: int = 17
    starts: int = 2
    popsize: int = 5
    maxiter: int = 20
    sweeps: int = 2
    points_per_voxel: int = 8
    lock_samples: int = 17
    lock_refinement: int = 0
    seed: int = 0

    def __post_init__(self) -> None:
        check_search_counts(self, {
            "search_resolution": 4, "refine_resolution": 4, "resolution": 4, "lattice": 3,
            "starts": 1, "popsize": 1, "maxiter": 1, "sweeps": 0, "points_per_voxel": 1,
            "lock_samples": 2, "lock_refinement": 0, "seed": 0})

    def to_dict(self) -> dict[str, int]:
        return {f: getattr(self, f) for f in (
            "seed", "starts", "popsize", "maxiter", "sweeps", "lattice", "points_per_voxel",
            "search_resolution", "refine_resolution", "resolution", "lock_samples",
            "lock_refinement")}


class _Model:
    """The coarse objective of one grid: a lock lattice per joint over C with the hit masks
    of every W_i(lambda_k) in a sparse table, and W(A) marked on demand.

    Parameters
    ----------
    arm : SpatialArm
    resolution, lattice, points_per_voxel, seed : int
    weights : ndarray, shape (n,)
    tasks : ndarray, shape (k, 3), or None
    """

    def __init__(self, arm: SpatialArm, resolution: int, lattice: int, points_per_voxel: int,
                 seed: int, weights: NDArray[np.float64], tasks: NDArray[np.float64] | None,
                 require: NDArray[np.float64] | None = None):
        self.arm, self.seed, self.weights = arm, seed, weights
        self.grid = spatial_grid(arm, resolution, seed)
        self.points = points_per_voxel * self.grid.n_cells
        self.moving = moving_joints(arm, seed)
        S = np.asarray(arm.sampling_limits)
        n = arm.n
        self.lams: list[NDArray[np.float64]] = []
        self.table: list[list[NDArray[np.bool_]]] = []
        for i in range(n):
            lam = np.linspace(S[i, 0], S[i, 1], lattice) if self.moving[i] else S[i, :1]
            plan = _with_split(arm.screw, self.grid, SetPlan(
                i, lam, 0, S, self.points, min(self.points, 1 << 14), seed), self.moving,
                self.points)
            unit = mark_unit(arm.screw, self.grid, plan, np.arange(lam.size))
            hits = np.unpackbits(unit.hits, axis=1, count=self.grid.n_cells).astype(bool)
            levels = [hits]
            while 2 ** len(levels) <= lam.size:
                prev, step = levels[-1], 2 ** (len(levels) - 1)
                levels.append(prev[:-step] & prev[step:])
            self.lams.append(lam)
            self.table.append(levels)
        self.task_cells = None if tasks is None else self._cells(tasks)
        self.require_cells = None if require is None else self._cells(require)
        self.evaluations = 0

    def _cells(self, points: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray]:
        idx, inside = self.grid.index_of(points)
        return np.ravel_multi_index(tuple(idx.T), self.grid.shape), inside

    def tolerant(self, i: int, p: int, q: int) -> NDArray[np.bool_]:
        """T_i([lambda_p, lambda_q]) on the lattice, flat."""
        if self.lams[i].size == 1:
            return self.table[i][0][0]
        level = int(np.log2(q - p + 1))
        t = self.table[i][level]
        return t[p] & t[q - 2 ** level + 1]

    def pre_failure(self, A: NDArray[np.float64]) -> NDArray[np.bool_]:
        """The voxels hit by W(A)'s samples, flat."""
        plan = _with_split(self.arm.screw, self.grid, SetPlan(
            -1, np.zeros(1), 0, A, self.points, min(self.points, 1 << 14), self.seed),
            self.moving, self.points)
        parts = _Parts(self.arm.screw, self.grid, plan)
        X, _ = parts.distal(0.0)
        R, t, _ = parts.proximal(0.0, X.shape[0])
        return _Marker(self.grid).mark(R, t, X)[0]

    def value(self, A: NDArray[np.float64], index: NDArray[np.intp], objective: str
              ) -> float:
        """The objective of A, whose ends are the lattice points ``index (n, 2)``, less
        the grid box's volume per required point whose voxel is outside FTW(A), and half
        of it per one in FTW(A) but not a voxel deep."""
        v = self._objective(A, index, objective)
        if self.require_cells is None:
            return v
        cells, inside = self.require_cells
        # a required point should lie in the coarse FTW, and better a voxel deep in it: its
        # guarantee needs a margin, and the coarse voxels are larger than the margin
        ftw = self._last_ftw
        deep = ndimage.binary_erosion(ftw.reshape(self.grid.shape), np.ones((3, 3, 3), bool),
                                      border_value=0).reshape(-1)
        c = cells[inside]
        missing = float((~inside).sum() + (~ftw[c]).sum() + 0.5 * (ftw[c] & ~deep[c]).sum())
        return v - missing * self.size()

    def _objective(self, A: NDArray[np.float64], index: NDArray[np.intp], objective: str
                   ) -> float:
        self.evaluations += 1
        W = self.pre_failure(A)
        T = [W & self.tolerant(i, int(index[i, 0]), int(index[i, 1]))
             for i in range(self.arm.n)]
        cm = self.grid.cell_measure
        self._last_ftw = np.logical_and.reduce(T)
        r = float(sum(self.weights[i] * T[i].sum() for i in range(self.arm.n))) * cm
        if objective == "expected":
            return r
        if objective == "ftw":
            return float(self._last_ftw.sum()) * cm
        cells, inside = self.task_cells
        if not (inside.all() and W[cells].all()):
            return TIE_BREAK * r / self.size()
        p = sum(self.weights[i] for i in range(self.arm.n) if T[i][cells].all())
        return float(p) + TIE_BREAK * r / self.size()

    def size(self) -> float:
        return float(self.grid.n_cells) * self.grid.cell_measure


@dataclass(frozen=True)
class _Family:
    """Which joints vary and the fixed A of the others, with the smallest width."""

    joints: tuple[int, ...]
    fixed: NDArray[np.float64]
    min_width: float

    def limits(self, model: _Model, x: ArrayLike) -> tuple[NDArray, NDArray[np.intp]]:
        """A and its lattice indices from the search vector ``x`` (2 per varied joint)."""
        n = model.arm.n
        A = self.fixed.copy()
        index = np.zeros((n, 2), np.intp)
        for i in range(n):  # fixed joints: the lattice points inside their A
            lam = model.lams[i]
            if lam.size == 1:
                continue
            inside = np.flatnonzero((lam >= A[i, 0] - 1e-12) & (lam <= A[i, 1] + 1e-12))
            if inside.size == 0:
                inside = np.array([int(np.argmin(np.abs(lam - A[i].mean())))])
            index[i] = inside[0], inside[-1]
        x = np.rint(np.asarray(x, float)).astype(np.intp)
        for j, i in enumerate(self.joints):
            lam = model.lams[i]
            if lam.size == 1:
                continue
            p, q = sorted((int(x[2 * j]), int(x[2 * j + 1])))
            while lam[q] - lam[p] < self.min_width - 1e-12 and (p > 0 or q < lam.size - 1):
                if q < lam.size - 1:
                    q += 1
                if lam[q] - lam[p] < self.min_width - 1e-12 and p > 0:
                    p -= 1
            index[i] = p, q
            A[i] = lam[p], lam[q]
        return A, index


def _search_start(model: _Model, family: _Family, objective: str, search: SpatialLimitSearch,
                  start: int, x0: NDArray[np.float64]) -> tuple[NDArray[np.float64], float,
                                                                  int]:
    """One seeded differential evolution over the lattice indices; (best x, value, evals)."""
    K = [model.lams[i].size - 1 for i in family.joints]
    bounds = [(0, k) for k in K for _ in range(2)]
    before = model.evaluations

    def f(x: NDArray[np.float64]) -> float:
        A, index = family.limits(model, x)
        return -model.value(A, index, objective)

    rng = np.random.default_rng(np.random.SeedSequence([search.seed, start, 31]))
    res = differential_evolution(
        f, bounds, integrality=[True] * len(bounds), seed=rng, popsize=search.popsize,
        maxiter=search.maxiter, tol=0.0, polish=False, x0=x0 if start == 0 else None,
        init="sobol" if start else "latinhypercube", updating="immediate")
    return np.asarray(res.x, float), -float(res.fun), model.evaluations - before


def _polish(model: _Model, family: _Family, objective: str, x: NDArray[np.float64],
            sweeps: int) -> tuple[NDArray[np.float64], float, int]:
    """Coordinate moves of one end by +-1 or +-2 lattice steps while the objective rises."""
    before = model.evaluations
    x = np.rint(x).astype(float)
    best = model.value(*family.limits(model, x), objective)
    K = np.array([model.lams[i].size - 1 for i in family.joints for _ in range(2)])
    for _ in range(sweeps):
        moved = False
        for d in range(x.size):
            for step in (1, -1, 2, -2):
                y = x.copy()
                y[d] = np.clip(y[d] + step, 0, K[d])
                if y[d] == x[d]:
                    continue
                v = model.value(*family.limits(model, y), objective)
                if v > best:
                    x, best, moved = y, v, True
                    break
        if not moved:
            break
    return x, best, model.evaluations - before


def _to_lattice(model: _Model, family: _Family, A: NDArray[np.float64]) -> NDArray[np.float64]:
    """The search vector of the lattice points nearest the ends of A's varied joints."""
    x = []
    for i in family.joints:
        lam = model.lams[i]
        x += [float(np.argmin(np.abs(lam - A[i, 0]))), float(np.argmin(np.abs(lam - A[i, 1])))]
    return np.asarray(x)


def _run_start(model: _Model, fine: _Model, family: _Family, objective: str,
               search: SpatialLimitSearch, start: int, x0: NDArray[np.float64]
               ) -> tuple[NDArray[np.float64], float, float, int]:
    """One start: global search on ``model``, polish on ``fine``; (A, search value, refine
    value, evaluations)."""
    x, v_search, e1 = _search_start(model, family, objective, search, start, x0)
    A, _ = family.limits(model, x)
    xf, v_fine, e2 = _polish(fine, family, objective, _to_lattice(fine, family, A),
                             search.sweeps)
    return family.limits(fine, xf)[0], v_search, v_fine, e1 + e2


def optimize_spatial_limits(
    chain: KinematicChain,
    probabilities: ArrayLike | None = None,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    objective: str = "expected",
    tasks: ArrayLike | None = None,
    joints: tuple[int, ...] | None = None,
    min_width: float = 0.0,
    require: ArrayLike | None = None,
    search: SpatialLimitSearch | None = None,
    progress: ProgressCallback | None = None,
    workers: int = 1,
    scheduler: str | None = None,
) -> LimitOptimization:
    """Artificial limits A inside C maximizing R(A), |FTW(A)| or P(X, A) of a spatial arm.

    Parameters
    ----------
    chain : KinematicChain
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities (default equal).
    physical_limits : array_like, shape (n, 2), optional
        C (default the chain's), radians or metres.
    artificial_limits : array_like, shape (n, 2), optional
        The A of the joints that do not vary, and the first start's seed (default C).
    objective : {"expected", "ftw", "tasks"}
    tasks : array_like, shape (k, 3), optional
        Task points X (required for ``"tasks"``).
    joints : tuple of int, optional
        The joints whose A varies (0-based; default all).
    min_width : float
        Smallest width of every varied A_i.
    require : array_like, shape (k, 3), optional
        Required points (Hoover et al.): the search penalizes every one whose voxel falls
        outside FTW(A), and the final A's points are decided by
        :func:`~ftdesign.ftw.spatial.guarantee_points` (``settings["require"]``: each
        point's guarantee and margin, and whether all are guaranteed).
    search : SpatialLimitSearch, optional
    progress : callable, optional
        ``progress(done, total)`` over the starts, then the final evaluation.
    workers, scheduler
        Run the starts on local processes or a dask.distributed scheduler (the same
        answer).

    Returns
    -------
    LimitOptimization
        ``value`` and ``workspace`` at the final resolution; ``start_values`` on the refine
        grid (with ``require``, less the penalty of the required points outside the coarse
        FTW); ``settings`` holds the search, the search-grid values and the timings.
        ``lengths`` is empty (a spatial arm is its chain).
    """
    t0 = time.perf_counter()
    search = SpatialLimitSearch() if search is None else search
    progress = progress or no_progress
    if objective not in SPATIAL_OBJECTIVES:
        raise ValueError(f"objective must be one of {', '.join(SPATIAL_OBJECTIVES)}, "
                         f"got {objective!r}")
    arm = check_spatial_arm(chain, physical_limits=physical_limits,
                            artificial_limits=artificial_limits, seed=search.seed)
    n = arm.n
    pts = None
    if objective == "tasks":
        if tasks is None:
            raise ValueError("the 'tasks' objective needs task points")
        pts = np.atleast_2d(np.asarray(tasks, float))
        if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
            raise ValueError(f"tasks must be finite, with 3 coordinates each, got shape "
                             f"{pts.shape}")
    req = None
    if require is not None:
        req = np.atleast_2d(np.asarray(require, float))
        if req.ndim != 2 or req.shape[1] != 3 or not np.all(np.isfinite(req)):
            raise ValueError(f"require must be finite, with 3 coordinates each, got shape "
                             f"{req.shape}")
    w = weights_from_probabilities(probabilities_or_equal(probabilities, n), n)
    varied = tuple(range(n)) if joints is None else tuple(int(j) for j in joints)
    if not varied or any(j < 0 or j >= n for j in varied) or len(set(varied)) < len(varied):
        raise ValueError(f"joints must be distinct joint indices in [0, {n}), got {joints!r}")
    if not np.isfinite(min_width) or min_width < 0:
        raise ValueError(f"min_width must be finite and >= 0, got {min_width!r}")
    family = _Family(varied, np.array(arm.artificial_limits, float), float(min_width))
    total = search.starts + 3
    progress(0, total)
    coarse = _Model(arm, search.search_resolution, search.lattice, search.points_per_voxel,
                    search.seed, w, pts, req)
    fine = _Model(arm, search.refine_resolution, 2 * search.lattice - 1,
                  search.points_per_voxel, search.seed, w, pts, req)
    progress(2, total)
    x0 = _to_lattice(coarse, family, family.fixed)
    t1 = time.perf_counter()
    with make_executor(workers=None if scheduler else workers, scheduler=scheduler) as ex:
        runs = _starts(ex, coarse, fine, family, objective, search, x0, progress, total)
    t2 = time.perf_counter()
    fine_values = np.array([r[2] for r in runs])
    best = int(np.argmax(fine_values))
    A = runs[best][0]
    result = spatial_workspace(chain, w, physical_limits=arm.physical_limits,
                               artificial_limits=A, resolution=search.resolution,
                               lock_samples=search.lock_samples,
                               lock_refinement=search.lock_refinement, seed=search.seed)
    evaluation = None
    if objective == "expected":
        value = result.expected_tolerant_measure
    elif objective == "ftw":
        value = result.ftw_measure
    else:
        evaluation = spatial_tasks(chain, pts, w, physical_limits=arm.physical_limits,
                                   artificial_limits=A, lock_samples=search.lock_samples,
                                   seed=search.seed)
        value = evaluation.task_probability
    if req is not None:
        g = guarantee_points(chain, req, physical_limits=arm.physical_limits,
                             artificial_limits=A, lock_samples=search.lock_samples,
                             seed=search.seed)
        required = g.to_dict() | {"all_guaranteed": bool(g.guaranteed.all()),
                                  "smallest_margin": float(g.margin.min())}
    progress(total, total)
    settings: dict[str, Any] = search.to_dict() | {
        "joints": [j + 1 for j in varied], "min_width": float(min_width),
        "start_values_grid": "refine_resolution",
        "search_values": [float(r[1]) for r in runs],
        "timings": {"models_s": round(t1 - t0, 3), "search_s": round(t2 - t1, 3),
                    "final_s": round(time.perf_counter() - t2, 3)}}
    if req is not None:
        settings["require"] = required
    return LimitOptimization(
        objective=objective, value=float(value), lengths=np.zeros(0),
        artificial_limits=A, start_values=fine_values, start_lengths=np.zeros((len(runs), 0)),
        start_limits=np.stack([r[0] for r in runs]), workspace=result, tasks=evaluation,
        evaluations=int(sum(r[3] for r in runs)) + 1, settings=settings)


def _starts(ex: Executor | None, coarse: _Model, fine: _Model, family: _Family,
            objective: str, search: SpatialLimitSearch, x0: NDArray[np.float64],
            progress: ProgressCallback, total: int) -> list[tuple]:
    """Every start, locally in order or as units of ``ex`` (collected in start order)."""
    jobs = [(coarse, fine, family, objective, search, s, x0) for s in range(search.starts)]
    out = []
    if ex is None:
        for k, job in enumerate(jobs):
            out.append(_run_start(*job))
            progress(3 + k, total)
        return out
    futures = [ex.submit(_run_start, *job) for job in jobs]
    for k, f in enumerate(futures):
        out.append(f.result())
        progress(3 + k, total)
    return out
