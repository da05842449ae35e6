"""Where to put the task: the rigid placement of a path that maximizes the plan's P.

The path moves as a rigid body in the base frame: it turns by ``theta`` about its centroid
(in the plane for a planar path; about the vertical through the centroid, the base z axis,
for a spatial one: a yaw), and its centroid goes to ``centre``. The planned P is piecewise
constant in the placement, so the searches use no derivatives.

- **Planar** (:func:`place_path`): random placements whose centroid lies inside the arm's
  reach, each improved by a pattern search (steps in x, y and theta, halved when none
  improves) on a coarse plan (a quarter of the self-motion samples), and the best placement
  planned again at full resolution.
- **Spatial** (:func:`place_spatial_path`): a plan costs seconds, so the search has a budget
  of coarse plans. The given placement and random ones (centroid inside the reach shell,
  any yaw) are planned coarsely, and the best of them is improved by a pattern search in
  x, y, z and yaw until the budget is spent; the best placement is planned again at full
  resolution.

Both keep the given placement when the search finds nothing better at full resolution, so
they never report less than the plan where the path was given.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arm import Arm
from ..progress import no_progress
from .path import TaskPath
from .result import TaskCompletion

__all__ = ["SPATIAL_PLACEMENT_BUDGET", "SPATIAL_PLACEMENT_STARTS", "Placement", "place_path",
           "place_spatial", "place_spatial_path", "placed_path"]

#: Pattern-search halvings before a start stops.
PLACEMENT_HALVINGS = 4

#: Coarse plans a spatial placement search computes when no budget is given.
SPATIAL_PLACEMENT_BUDGET = 24

#: Random starts of a spatial placement search when none are given.
SPATIAL_PLACEMENT_STARTS = 4

#: Random starts of a planar placement search when none are given.
PLACEMENT_STARTS = 8

#: A spatial search stops once its coarse P_lower is this close to 1 (none can be higher).
ATOL_PLACEMENT_CEILING = 1e-12

#: Random centroids lie within this fraction of the arm's reach from its base.
START_REACH_FRACTION = 0.8


@dataclass(frozen=True, eq=False)
class Placement:
    """The best placement found and what it gains.

    Attributes
    ----------
    centre : ndarray, shape (2,) or (3,)
        Where the path's centroid goes, metres, base frame (planar or spatial).
    rotation : float
        How far the path turns about its centroid, radians: in the plane, or for a spatial
        path about the vertical through its centroid (the base z axis; a yaw).
    probability : float
        The planned P(complete) at this placement, full resolution.
    baseline : float
        The planned P(complete) of the path where it was given (0 when no trajectory
        tracks it there).
    starts : list of dict
        Each start's placement and coarse value.
    evaluations : int
        Coarse plans computed.
    seed : int
    budget : int or None
        The most coarse plans the search could compute (None: no budget).
    coarse_samples : int or None
        Self-motion samples per waypoint of a coarse plan (spatial searches; None for
        planar ones, which use a quarter of the samples, at least 16).
    """

    centre: NDArray[np.float64]
    rotation: float
    probability: float
    baseline: float
    starts: list[dict[str, Any]]
    evaluations: int
    seed: int
    budget: int | None = None
    coarse_samples: int | None = None

    @property
    def gain(self) -> float:
        return self.probability - self.baseline

    def to_dict(self) -> dict[str, Any]:
        return {"centre": self.centre.tolist(), "rotation": float(np.degrees(self.rotation)),
                "probability": self.probability, "baseline": self.baseline,
                "gain": self.gain, "starts": self.starts, "evaluations": self.evaluations,
                "seed": self.seed,
                **({} if self.budget is None else {"budget": self.budget}),
                **({} if self.coarse_samples is None else
                   {"coarse_samples": self.coarse_samples})}


def placed_path(path: TaskPath, centre: NDArray[np.float64], rotation: float) -> TaskPath:
    """``path`` turned by ``rotation`` about its centroid, its centroid moved to ``centre``.

    Parameters
    ----------
    path : TaskPath
        Planar points ``(K, 2)``, positions ``(K, 3)`` or poses ``(K, 6)`` (``x y z`` and a
        rotation vector).
    centre : ndarray, shape (2,) or (3,)
        Where the centroid (of the points or positions) goes.
    rotation : float
        Radians: in the plane, or about the vertical (base z) axis through the centroid for
        a spatial path. A pose's orientation turns with it: ``R -> Rz(rotation) R``.

    Returns
    -------
    TaskPath
        The same segment weights and durations: a rigid motion keeps the path's shape.

    Examples
    --------
    >>> from ftdesign.completion import check_path
    >>> p = placed_path(check_path([[0.0, 0.0], [2.0, 0.0]], dim=2), np.array([1.0, 1.0]),
    ...                 np.pi / 2)
    >>> p.waypoints.round(12).tolist()
    [[1.0, 0.0], [1.0, 2.0]]
    >>> s = placed_path(check_path([[0.0, 0.0, 0.0], [2.0, 0.0, 1.0]], dim=3),
    ...                 np.array([0.0, 0.0, 1.0]), np.pi / 2)
    >>> (s.waypoints.round(12) + 0.0).tolist()
    [[0.0, -1.0, 0.5], [0.0, 1.0, 1.5]]
    """
    X = path.waypoints
    planar = X.shape[1] == 2
    P = X[:, :2] if planar else X[:, :3]
    c = P.mean(axis=0)
    cos, sin = np.cos(rotation), np.sin(rotation)
    R = np.array([[cos, -sin], [sin, cos]]) if planar else \
        np.array([[cos, -sin, 0.0], [sin, cos, 0.0], [0.0, 0.0, 1.0]])
    moved = (P - c) @ R.T + np.asarray(centre, dtype=float)
    if X.shape[1] == 6:
        from scipy.spatial.transform import Rotation  # scipy: not at import (CLI start-up)

        turned = Rotation.from_matrix(R) * Rotation.from_rotvec(X[:, 3:6])
        moved = np.hstack([moved, turned.as_rotvec()])
    return TaskPath(moved, path.segment_weights, path.durations)


def place_path(arm: Arm, path: TaskPath, *, solve: Callable[[TaskPath, int], float],
               samples: int, starts: int = PLACEMENT_STARTS, seed: int = 0,
               budget: int | None = None,
               progress: Callable[[int, int], None] = no_progress) -> Placement:
    """Search the placement of ``path`` that maximizes ``solve(path, samples)``.

    Parameters
    ----------
    arm : Arm
        A planar arm (its reach bounds where the centroid may go).
    path : TaskPath
    solve : callable
        ``solve(path, samples) -> P``: the planned P(complete) at a placement with that many
        self-motion samples, 0 where no trajectory tracks it.
    samples : int
        Full-resolution samples; the search runs at a quarter of them (at least 16).
    starts : int
        Random starts, besides the given placement.
    seed : int
    budget : int, optional
        At most this many coarse plans in all (the starts run in order; a start that finds
        the budget spent keeps the value it has). None: no budget.
    progress : callable, optional
        ``progress(done, total)`` over the starts.

    Returns
    -------
    Placement
    """
    _check_budget(budget)
    rng = np.random.default_rng(seed)
    reach = float(np.sum(arm.link_lengths))
    coarse = max(16, samples // 4)
    centroid = path.waypoints.mean(axis=0)
    evaluations = 0

    def value(x: NDArray[np.float64]) -> float:
        nonlocal evaluations
        if budget is not None and evaluations >= budget:
            return -np.inf  # spent: no probe improves any more
        evaluations += 1
        return solve(placed_path(path, x[:2], float(x[2])), coarse)

    seeds = [np.array([centroid[0], centroid[1], 0.0])]
    for _ in range(starts):
        r, a = reach * np.sqrt(rng.uniform(0.0, 0.64)), rng.uniform(-np.pi, np.pi)
        seeds.append(np.array([r * np.cos(a), r * np.sin(a), rng.uniform(-np.pi, np.pi)]))
    records, best_x, best_v = [], seeds[0], -1.0
    for done, x0 in enumerate(seeds):
        progress(done, len(seeds))
        x, v = _pattern_search(value, x0, np.array([0.1 * reach, 0.1 * reach, np.pi / 8]))
        if not np.isfinite(v):  # the budget was spent before this start
            break
        records.append({"start": x0.tolist(), "centre": x[:2].tolist(),
                        "rotation": float(np.degrees(x[2])), "coarse_probability": v})
        if v > best_v:
            best_x, best_v = x, v
    progress(len(seeds), len(seeds))
    final = solve(placed_path(path, best_x[:2], float(best_x[2])), samples)
    baseline = solve(path, samples)
    if baseline > final:  # the coarse search missed: keep the given placement
        best_x, final = seeds[0], baseline
    return Placement(best_x[:2].copy(), float(best_x[2]), final, baseline, records,
                     evaluations, seed, budget=budget)


def place_spatial_path(arm: Arm, path: TaskPath, *, solve: Callable[[TaskPath, int], float],
                       samples: int, starts: int = SPATIAL_PLACEMENT_STARTS,
                       budget: int = SPATIAL_PLACEMENT_BUDGET, seed: int = 0,
                       progress: Callable[[int, int], None] = no_progress) -> Placement:
    """Search the translation (x, y, z) and yaw of a spatial path that maximize
    ``solve(path, samples)``, the planned lower bound P_lower (verified recoveries only).

    The given placement and ``starts`` random ones (seeded: centroid uniform in the ball of
    :data:`START_REACH_FRACTION` of the reach ``r_out`` about the base point of the reach
    shell, yaw uniform) are planned coarsely (a quarter of the samples, at least 2), in
    that order; the best of them (the earliest on ties, so the given placement wins a tie)
    is improved by a pattern search (steps of a tenth of the reach in x, y, z and of 22.5
    degrees in yaw, halved when none improves, :data:`PLACEMENT_HALVINGS` times) until
    ``budget`` coarse plans are spent. A coarse P_lower of 1 ends the search at once (the
    later starts are then not planned). The best placement is planned at full resolution
    and kept only if it is at least the plan of the given placement.

    Parameters
    ----------
    arm : Arm
        A spatial arm (its reach shell bounds where random centroids go).
    path : TaskPath
        Positions ``(K, 3)`` or poses ``(K, 6)``.
    solve : callable
        ``solve(path, samples) -> P``: the planned P_lower at a placement with that many
        self-motion samples, 0 where no trajectory tracks it.
    samples : int
        Full-resolution samples.
    starts : int
        Random starts, besides the given placement.
    budget : int
        Coarse plans in all, at least 1 (the two full-resolution plans come on top).
    seed : int
    progress : callable, optional
        ``progress(done, total)`` over the plans (coarse and full).

    Returns
    -------
    Placement
        ``centre (3,)`` and ``rotation`` (the yaw); the start that was searched has
        ``"searched": True`` in its record.

    Examples
    --------
    >>> from ftdesign.arm import arm_from_chain
    >>> from ftdesign.completion import check_path
    >>> from ftdesign.interop.dh import dh_chain
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> chain = dh_chain(DHRobot((DHLink(0.0, np.pi / 2, 0.3), DHLink(0.5, 0.0, 0.0),
    ...                          DHLink(0.4, 0.0, 0.0))), [-3.0] * 3, [3.0] * 3)
    >>> path = check_path([[0.5, 0.0, 0.3], [0.5, 0.1, 0.3]], dim=3)
    >>> def solve(p, samples):  # a stand-in for the plan: prefer a centroid near x = 0.6
    ...     return max(0.0, 1.0 - abs(float(p.waypoints[:, 0].mean()) - 0.6))
    >>> found = place_spatial_path(arm_from_chain(chain), path, solve=solve, samples=8,
    ...                            starts=2, budget=12)
    >>> found.probability > found.baseline, found.evaluations <= 12, found.centre.size
    (True, True, 3)
    """
    _check_budget(budget, optional=False)
    from .reach import reach_bound

    rng = np.random.default_rng(seed)
    bound = reach_bound(arm.chain, arm.physical_limits[:, 0], arm.physical_limits[:, 1])
    base = bound.points[0]
    centroid = path.waypoints[:, :3].mean(axis=0)
    # an unlimited prismatic joint has no finite reach: draw about the base as far out as
    # the path lies
    reach = bound.radius if np.isfinite(bound.radius) else \
        2.0 * float(np.linalg.norm(centroid - base)) + 1.0
    coarse = max(2, samples // 4)
    evaluations, total = 0, budget + 2

    def value(x: NDArray[np.float64]) -> float:
        nonlocal evaluations
        if evaluations >= budget:
            return -np.inf  # spent: no probe improves any more
        v = solve(placed_path(path, x[:3], float(x[3])), coarse)
        evaluations += 1
        progress(evaluations, total)
        return v

    seeds = [np.array([*centroid, 0.0])]
    for _ in range(starts):
        d = rng.normal(size=3)
        r = START_REACH_FRACTION * reach * rng.uniform() ** (1.0 / 3.0)
        seeds.append(np.array([*(base + r * d / np.linalg.norm(d)),
                               rng.uniform(-np.pi, np.pi)]))
    progress(0, total)
    ceiling = 1.0 - ATOL_PLACEMENT_CEILING
    values = []
    for x0 in seeds:
        v = value(x0)
        if not np.isfinite(v):
            break
        values.append(v)
        if v >= ceiling:  # nothing can be better: the later starts are not planned
            break
    first = int(np.argmax(values))
    step = np.array([0.1 * reach] * 3 + [np.pi / 8])
    best_x, best_v = _pattern_search(value, seeds[first], step, known=values[first],
                                     ceiling=ceiling)
    records = [{"start": x0.tolist(), "centre": x0[:3].tolist(),
                "rotation": float(np.degrees(x0[3])), "coarse_probability": v}
               for x0, v in zip(seeds, values, strict=False)]
    records[first].update(centre=best_x[:3].tolist(), rotation=float(np.degrees(best_x[3])),
                          coarse_probability=best_v, searched=True)
    baseline = solve(path, samples)
    progress(budget + 1, total)
    final = solve(placed_path(path, best_x[:3], float(best_x[3])), samples) \
        if np.any(best_x != seeds[0]) else baseline
    progress(total, total)
    if baseline > final:  # the coarse search missed: keep the given placement
        best_x, final = seeds[0], baseline
    return Placement(best_x[:3].copy(), float(best_x[3]), final, baseline, records,
                     evaluations, seed, budget=budget, coarse_samples=coarse)


def place_spatial(arm: Arm, path: TaskPath, *, max_step: float | ArrayLike,
                  samples: int | None = None, starts: int | None = None,
                  budget: int | None = None, seed: int = 0, backend: str = "auto",
                  progress: Callable[[int, int], None] = no_progress) -> TaskCompletion:
    """The plan of a spatial arm at the placement of ``path`` that maximizes its P_lower
    (the route of :func:`~ftdesign.completion.task_completion` with ``place``).

    Every plan is :func:`~ftdesign.completion.spatial_plan.spatial_task_completion` with
    the same step bound and ``seed`` (so the same self-motion draws at every placement); a
    placement where it raises (no trajectory tracks the path) is worth 0.

    Parameters
    ----------
    arm : Arm
        A spatial arm (position or full task).
    path : TaskPath
        Positions ``(K, 3)`` or poses ``(K, 6)``, base frame.
    max_step : float or array_like, shape (n,)
    samples : int, optional
        Full-resolution samples (default
        :data:`~ftdesign.completion.spatial_plan.DEFAULT_SPATIAL_SAMPLES`).
    starts, budget : int, optional
        Random starts (default :data:`SPATIAL_PLACEMENT_STARTS`) and coarse plans (default
        :data:`SPATIAL_PLACEMENT_BUDGET`) of :func:`place_spatial_path`.
    seed : int
    backend : {"auto", "numba", "numpy"}
    progress : callable, optional

    Returns
    -------
    TaskCompletion
        The plan at the best placement, with ``path`` (the placed path) and ``placement``.

    Raises
    ------
    ValueError
        For a path of the wrong dimension, or when no trajectory tracks the path at the
        given placement nor at any placement tried.
    """
    from .spatial_plan import DEFAULT_SPATIAL_SAMPLES, spatial_task_completion

    full = len(arm.task.rows) == 6
    if path.dim != (6 if full else 3):
        raise ValueError(f"the {'full' if full else 'position'} task of a spatial arm tracks "
                         f"{6 if full else 3} coordinates per waypoint, got {path.dim}")
    samples = DEFAULT_SPATIAL_SAMPLES if samples is None else samples
    plans: dict[tuple[bytes, int], TaskCompletion | None] = {}

    def plan(p: TaskPath, n: int) -> TaskCompletion | None:
        key = (p.waypoints.tobytes(), n)
        if key not in plans:
            try:
                plans[key] = spatial_task_completion(arm, p, trajectory=None,
                                                     max_step=max_step, samples=n, seed=seed,
                                                     backend=backend)
            except ValueError:  # no trajectory tracks the path at this placement
                plans[key] = None
        return plans[key]

    def solve(p: TaskPath, n: int) -> float:
        res = plan(p, n)
        return 0.0 if res is None else res.probability

    found = place_spatial_path(arm, path, solve=solve, samples=samples,
                               starts=SPATIAL_PLACEMENT_STARTS if starts is None else starts,
                               budget=SPATIAL_PLACEMENT_BUDGET if budget is None else budget,
                               seed=seed, progress=progress)
    moved = placed_path(path, found.centre, found.rotation)
    best = plan(moved, samples)
    if best is None:
        raise ValueError("no trajectory within the limits and the step bound tracks the path "
                         "at the given placement or at any placement tried")
    return replace(best, path=moved, placement=found)


def _check_budget(budget: int | None, *, optional: bool = True) -> None:
    """Refuse a budget that is not an integer >= 1 (None only when ``optional``)."""
    if budget is None and optional:
        return
    if not isinstance(budget, (int, np.integer)) or budget < 1:
        raise ValueError(f"budget must be an integer >= 1, got {budget!r}")


def _pattern_search(value: Callable[[NDArray[np.float64]], float], x: NDArray[np.float64],
                    step: NDArray[np.float64], *, known: float | None = None,
                    ceiling: float = np.inf) -> tuple[NDArray[np.float64], float]:
    """Coordinate steps of ``step``, taken while one improves, halved when none does
    (``known``: the value at ``x`` when it was computed already; the search stops once the
    value reaches ``ceiling``)."""
    v = value(x) if known is None else known
    for _ in range(PLACEMENT_HALVINGS):
        improved = v < ceiling
        while improved:
            improved = False
            for d in range(x.size):
                for sign in (1.0, -1.0):
                    y = x.copy()
                    y[d] += sign * step[d]
                    w = value(y)
                    if w > v:
                        x, v, improved = y, w, w < ceiling
                        break
        step = step / 2.0
    return x, v
