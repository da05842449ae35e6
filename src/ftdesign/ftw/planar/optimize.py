"""Optimal artificial limits A (and link lengths) for the planar failure-tolerant workspace.

Three objectives, for given failure probabilities (weights w of eq. 4):

- ``"expected"``: R(A) = sum_i w_i |W(A) ∩ T_i(A)|, the expected failure-tolerant area;
- ``"ftw"``: |FTW(A)|, the area guaranteed whichever joint fails (Hoover et al. 2015; Bader
  & Maciejewski 2020);
- ``"tasks"``: P(X, A), the probability that every task point of X survives one failure
  (points outside W(A) count as lost), with R(A) as the tie-break.

The objective is piecewise constant on a grid and, in the limit, continuous but not
smooth: its gradient jumps wherever the set of curves bounding the FTW changes. So the
search is derivative-free and global: ``starts`` independent runs of
:func:`scipy.optimize.differential_evolution` (each seeded from ``seed``) on a coarse grid,
each polished by Nelder-Mead on a finer grid, each start's result evaluated once more on
the final grid. The best start is returned with the spread of all of them.

Parameterization. A joint with an unlimited physical range gets a centre and a half-width
in [0, pi]; a limited one gets two fractions of its range C_i (the smaller one is the
lower limit), so A stays inside C. With joint 1 unlimited and no tasks, rotating A_1 only
rotates every set, so A_1 is centred on 0. Link lengths at a fixed total length (planar
arms, ``optimize_links=True``) are parameterized by stick-breaking fractions.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..._compiled import resolve_backend
from ...probabilities import probabilities_or_equal, weights_from_probabilities
from ...progress import ProgressCallback, no_progress
from ..grid import WorkspaceGrid
from ..result import LimitOptimization, LimitSearch
from ._chain import is_full
from .workspace import _membership, check_planar_arm, planar_ftw, planar_tasks

__all__ = ["OBJECTIVES", "optimize_planar_limits"]

#: Objectives of :func:`optimize_planar_limits`.
OBJECTIVES = ("expected", "ftw", "tasks")

#: Weight of R(A) / (pi L^2) (at most 1) added to P(X, A) as the tie-break of ``"tasks"``.
TASK_TIE_BREAK = 1e-6


class _Problem:
    """Decoding of the search vector and the objective on one grid."""

    def __init__(self, lengths, physical_limits, weights, objective, tasks, optimize_links,
                 lock_samples, backend, min_width=0.0):
        self.arm0 = check_planar_arm(lengths, physical_limits=physical_limits)
        self.n = self.arm0.n
        self.total = self.arm0.reach
        self.C = self.arm0.physical_limits
        self.w = weights
        self.objective = objective
        self.tasks = tasks
        self.optimize_links = optimize_links
        self.lock_samples = lock_samples
        self.backend = backend
        self.min_width = float(min_width)
        self.fix_first = is_full(*self.C[0]) and objective != "tasks"
        self.bounds: list[tuple[float, float]] = []
        self.kinds: list[str] = []
        for i in range(self.n):
            if is_full(*self.C[i]):
                if not (i == 0 and self.fix_first):
                    self.bounds.append((-np.pi, np.pi))
                    self.kinds.append("centre")
                self.bounds.append((0.5 * self.min_width, np.pi))
                self.kinds.append("half")
            else:
                self.bounds += [(0.0, 1.0), (0.0, 1.0)]
                self.kinds += ["frac", "frac"]
        if optimize_links:
            self.bounds += [(0.0, 1.0)] * (self.n - 1)
        self.evaluations = 0
        self.grids: dict[int, tuple[NDArray[np.float64], float]] = {}

    def decode(self, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        A = np.zeros((self.n, 2))
        k = 0
        for i in range(self.n):
            if is_full(*self.C[i]):
                if i == 0 and self.fix_first:
                    c = 0.0
                else:
                    c = float(x[k])
                    k += 1
                h = float(np.clip(x[k], 0.5 * self.min_width, np.pi))
                k += 1
                A[i] = (c - h, c + h)
            else:
                lo, hi = self.C[i]
                u, v = sorted((float(np.clip(x[k], 0, 1)), float(np.clip(x[k + 1], 0, 1))))
                k += 2
                need = min(1.0, self.min_width / (hi - lo))
                if v - u < need:  # widen about the middle, inside [0, 1]
                    mid = float(np.clip(0.5 * (u + v), 0.5 * need, 1.0 - 0.5 * need))
                    u, v = mid - 0.5 * need, mid + 0.5 * need
                A[i] = (lo + u * (hi - lo), lo + v * (hi - lo))
        if self.optimize_links:
            lengths = np.zeros(self.n)
            rest = self.total
            for i in range(self.n - 1):
                lengths[i] = rest * float(np.clip(x[k + i], 0.0, 1.0))
                rest -= lengths[i]
            lengths[-1] = rest
        else:
            lengths = self.arm0.lengths.copy()
        return lengths, A

    def encode(self, lengths: NDArray[np.float64], A: NDArray[np.float64]) -> NDArray[np.float64]:
        """The search vector of (lengths, A), inside the bounds (inverse of :meth:`decode`
        where A fits the parameterization; a joint 1 fixed at centre 0 keeps its width)."""
        x: list[float] = []
        for i in range(self.n):
            lo, hi = A[i]
            if is_full(*self.C[i]):
                if not (i == 0 and self.fix_first):
                    x.append(float(np.angle(np.exp(0.5j * (lo + hi)))))
                x.append(0.5 * (hi - lo))
            else:
                clo, chi = self.C[i]
                x += [(lo - clo) / (chi - clo), (hi - clo) / (chi - clo)]
        if self.optimize_links:
            rest = self.total
            for i in range(self.n - 1):
                x.append(lengths[i] / rest if rest > 0 else 0.0)
                rest -= lengths[i]
        lo_b, hi_b = np.array(self.bounds).T
        return np.clip(np.array(x), lo_b, hi_b)

    def points(self, resolution: int) -> tuple[NDArray[np.float64], float]:
        if resolution not in self.grids:
            g = WorkspaceGrid.covering_disc(self.total, resolution)
            pts = g.centers().reshape(-1, 2)
            inside = np.hypot(pts[:, 0], pts[:, 1]) <= self.total * (1 + 1e-12)
            self.grids[resolution] = (np.ascontiguousarray(pts[inside]), g.cell_measure)
        return self.grids[resolution]

    def scores(self, x: NDArray[np.float64], resolution: int) -> dict[str, float]:
        lengths, A = self.decode(x)
        arm = check_planar_arm(lengths, physical_limits=self.C, artificial_limits=A)
        pts, cm = self.points(resolution)
        mem = _membership(arm, pts, self.lock_samples, backend=self.backend)
        self.evaluations += 1
        WT = mem.T & mem.W
        R = float(self.w @ WT.sum(axis=1)) * cm
        ftw = float((mem.W & mem.T.all(axis=0)).sum()) * cm
        out = {"expected": R, "ftw": ftw}
        if self.objective == "tasks":
            tw, tt = self.tasks_membership(arm)
            ok = tt.all(axis=1) if tw.all() else np.zeros(self.n, bool)
            out["tasks"] = float(self.w @ ok)
            out["score"] = out["tasks"] + TASK_TIE_BREAK * R / (np.pi * self.total**2)
        else:
            out["score"] = out[self.objective]
        return out

    def tasks_membership(self, arm):
        mem = _membership(arm, self.tasks, self.lock_samples, backend=self.backend)
        return mem.W, mem.T

    def loss(self, x: NDArray[np.float64], resolution: int) -> float:
        return -self.scores(x, resolution)["score"]


def _task_points(objective: str, tasks: ArrayLike | None) -> NDArray[np.float64] | None:
    """The checked task points X of objective ``"tasks"`` (None for the others)."""
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    if objective != "tasks":
        return None
    if tasks is None:
        raise ValueError("objective 'tasks' needs task points (tasks=...)")
    pts = np.asarray(tasks, float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] == 0 or not np.all(np.isfinite(pts)):
        raise ValueError(f"tasks must be a (k, 2) array of finite points, got shape {pts.shape}")
    return pts


def _one_start(prob: _Problem, search: LimitSearch, seed: int, x0, tick) -> NDArray[np.float64]:
    """One seeded differential-evolution run on the search grid, polished by Nelder-Mead on
    the refinement grid; the search vector found."""
    from scipy.optimize import differential_evolution, minimize

    de = differential_evolution(
        prob.loss, prob.bounds, args=(search.search_resolution,), seed=seed,
        popsize=search.popsize, maxiter=search.maxiter, polish=False, tol=0.0,
        init="latinhypercube", callback=tick, x0=x0,
    )
    x = de.x
    if search.refine_iterations > 0:
        res = minimize(prob.loss, x, args=(search.refine_resolution,), method="Nelder-Mead",
                       bounds=prob.bounds,
                       options={"maxiter": search.refine_iterations, "xatol": 1e-4,
                                "fatol": 0.0, "initial_simplex": _simplex(x, prob.bounds)})
        if res.fun <= prob.loss(x, search.refine_resolution):
            x = res.x
    return x


def optimize_planar_limits(
    lengths: ArrayLike,
    probabilities: ArrayLike | None = None,
    *,
    physical_limits: ArrayLike | None = None,
    objective: str = "expected",
    tasks: ArrayLike | None = None,
    optimize_links: bool = False,
    min_width: float = 0.0,
    initial: tuple[ArrayLike, ArrayLike] | None = None,
    search: LimitSearch | None = None,
    backend: str = "auto",
    progress: ProgressCallback = no_progress,
) -> LimitOptimization:
    """Artificial limits A (and, with ``optimize_links``, link lengths at the same total
    length) that maximize ``objective`` for a planar 3R or 4R arm.

    Parameters
    ----------
    lengths : array_like, shape (n,)
        Link lengths (their sum is kept when ``optimize_links``).
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities (default equal).
    physical_limits : array_like, shape (n, 2), optional
        C, radians (default unlimited).
    objective : {"expected", "ftw", "tasks"}
    tasks : array_like, shape (k, 2), optional
        Task points X; required for ``"tasks"``.
    optimize_links : bool
    min_width : float
        Smallest width of every A_i, radians (default 0: a joint may be held still before a
        failure, a spare joint in standby; ``docs/workspace.md`` discusses it).
    initial : (lengths, A), optional
        A known design (link lengths, A in radians) placed in the first start's population
        (``x0`` of differential evolution); the other starts begin at random.
    search : LimitSearch, optional
        Grids, starts, search sizes and seed (default ``LimitSearch()``).
    backend : {"auto", "numba", "numpy"}
    progress : callable
        ``progress(done, total)`` over generations and polishes of all starts.

    Returns
    -------
    LimitOptimization

    Examples
    --------
    >>> opt = optimize_planar_limits(
    ...     [1, 1, 1], objective="ftw", search=LimitSearch(
    ...         resolution=48, search_resolution=24, refine_resolution=32, starts=2, maxiter=8,
    ...         refine_iterations=20))
    >>> bool(opt.value > 0), opt.start_values.size
    (True, 2)
    """
    search = LimitSearch() if search is None else search
    task_pts = _task_points(objective, tasks)
    if not (np.isfinite(min_width) and 0.0 <= min_width <= 2 * np.pi):
        raise ValueError(f"min_width must be in [0, 2 pi] radians, got {min_width!r}")
    arm0 = check_planar_arm(lengths, physical_limits=physical_limits)
    w = weights_from_probabilities(probabilities_or_equal(probabilities, arm0.n))
    backend = resolve_backend(backend)
    prob = _Problem(arm0.lengths, arm0.physical_limits, w, objective, task_pts, optimize_links,
                    search.lock_samples, backend, min_width)
    seeds = np.random.SeedSequence(search.seed).generate_state(search.starts)
    per_start = search.maxiter + 2
    total = search.starts * per_start
    done = 0
    results = []
    for s in range(search.starts):
        def tick(*_args, **_kw):
            nonlocal done
            done = min(done + 1, total)
            progress(done, total)

        x0 = None
        if initial is not None and s == 0:
            x0 = prob.encode(np.asarray(initial[0], float),
                             np.asarray(initial[1], float).reshape(prob.n, 2))
        x = _one_start(prob, search, int(seeds[s]), x0, tick)
        done = s * per_start + search.maxiter + 1
        progress(done, total)
        results.append((prob.scores(x, search.resolution), x))
        done = (s + 1) * per_start
        progress(done, total)
    return _best(prob, results, arm0, w, task_pts, search, backend, optimize_links, min_width)


def _best(prob: _Problem, results: list, arm0, w, task_pts, search: LimitSearch, backend: str,
          optimize_links: bool, min_width: float) -> LimitOptimization:
    """The record of the best start, its workspace on the final grid, and the spread."""
    values = np.array([r[0][prob.objective] for r in results])
    scores = np.array([r[0]["score"] for r in results])
    best = int(np.argmax(scores))
    decoded = [prob.decode(r[1]) for r in results]
    lengths_b, A_b = decoded[best]
    limits = {"physical_limits": arm0.physical_limits, "artificial_limits": A_b,
              "lock_samples": search.lock_samples, "backend": backend}
    ws = planar_ftw(lengths_b, w, resolution=search.resolution, **limits)
    ev = None if task_pts is None else planar_tasks(lengths_b, task_pts, w, **limits)
    settings = {**search.to_dict(), "optimize_links": bool(optimize_links),
                "min_width_deg": float(np.degrees(min_width)),
                "total_length": float(arm0.reach),
                "method": "differential evolution + Nelder-Mead, multi-start"}
    return LimitOptimization(
        objective=prob.objective,
        value=float(values[best]),
        lengths=lengths_b,
        artificial_limits=A_b,
        start_values=values,
        start_lengths=np.array([d[0] for d in decoded]),
        start_limits=np.array([d[1] for d in decoded]),
        workspace=ws,
        tasks=ev,
        evaluations=prob.evaluations,
        settings=settings,
    )


def _simplex(x: NDArray[np.float64], bounds) -> NDArray[np.float64]:
    """A Nelder-Mead start simplex of 5 % of each bound's width around ``x``."""
    x = np.asarray(x, float)
    pts = [x.copy()]
    for k, (lo, hi) in enumerate(bounds):
        y = x.copy()
        step = 0.05 * (hi - lo)
        y[k] = y[k] + step if y[k] + step <= hi else y[k] - step
        pts.append(y)
    return np.array(pts)
