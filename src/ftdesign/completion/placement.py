"""Where to put the task: the rigid placement of a planar path that maximizes the plan's P.

The path moves as a rigid body in the base frame: it turns by ``theta`` about its centroid,
and its centroid goes to ``centre``. The search is seeded and multi-start: random
placements whose centroid lies inside the arm's reach, each improved by a pattern search
(steps in x, y and theta, halved when none improves) on a coarse plan (a quarter of the
self-motion samples), and the best placement planned again at full resolution. The planned
P is piecewise constant in the placement, so the search uses no derivatives.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..arm import Arm
from ..progress import no_progress
from .path import TaskPath

__all__ = ["Placement", "place_path", "placed_path"]

#: Pattern-search halvings before a start stops.
PLACEMENT_HALVINGS = 4


@dataclass(frozen=True, eq=False)
class Placement:
    """The best placement found and what it gains.

    Attributes
    ----------
    centre : ndarray, shape (2,)
        Where the path's centroid goes, metres, base frame.
    rotation : float
        How far the path turns about its centroid, radians.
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
    """

    centre: NDArray[np.float64]
    rotation: float
    probability: float
    baseline: float
    starts: list[dict[str, Any]]
    evaluations: int
    seed: int

    @property
    def gain(self) -> float:
        return self.probability - self.baseline

    def to_dict(self) -> dict[str, Any]:
        return {"centre": self.centre.tolist(), "rotation": float(np.degrees(self.rotation)),
                "probability": self.probability, "baseline": self.baseline,
                "gain": self.gain, "starts": self.starts, "evaluations": self.evaluations,
                "seed": self.seed}


def placed_path(path: TaskPath, centre: NDArray[np.float64], rotation: float) -> TaskPath:
    """``path`` turned by ``rotation`` about its centroid, its centroid moved to ``centre``.

    Examples
    --------
    >>> from ftdesign.completion import check_path
    >>> p = placed_path(check_path([[0.0, 0.0], [2.0, 0.0]], dim=2), np.array([1.0, 1.0]),
    ...                 np.pi / 2)
    >>> p.waypoints.round(12).tolist()
    [[1.0, 0.0], [1.0, 2.0]]
    """
    X = path.waypoints
    c = X.mean(axis=0)
    R = np.array([[np.cos(rotation), -np.sin(rotation)], [np.sin(rotation), np.cos(rotation)]])
    return TaskPath((X - c) @ R.T + centre, path.segment_weights, path.durations)


def place_path(arm: Arm, path: TaskPath, *, solve: Callable[[TaskPath, int], float],
               samples: int, starts: int = 8, seed: int = 0,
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
    progress : callable, optional
        ``progress(done, total)`` over the starts.

    Returns
    -------
    Placement
    """
    rng = np.random.default_rng(seed)
    reach = float(np.sum(arm.link_lengths))
    coarse = max(16, samples // 4)
    centroid = path.waypoints.mean(axis=0)
    evaluations = 0

    def value(x: NDArray[np.float64]) -> float:
        nonlocal evaluations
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
                     evaluations, seed)


def _pattern_search(value: Callable[[NDArray[np.float64]], float], x: NDArray[np.float64],
                    step: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """Coordinate steps of ``step``, taken while one improves, halved when none does."""
    v = value(x)
    for _ in range(PLACEMENT_HALVINGS):
        improved = True
        while improved:
            improved = False
            for d in range(x.size):
                for sign in (1.0, -1.0):
                    y = x.copy()
                    y[d] += sign * step[d]
                    w = value(y)
                    if w > v:
                        x, v, improved = y, w, True
                        break
        step = step / 2.0
    return x, v
