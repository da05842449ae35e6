"""The literature comparison: FTW areas of locally optimal designs against a joint optimum.

Bader & Maciejewski, Mechanism and Machine Theory 143 (2020) 103635, report a planar 3R
whose link lengths and artificial limits were optimized together, with more than twice the
failure-tolerant area of previously published locally optimal designs. Here the locally
optimal designs are those of Xie & Maciejewski (2018), optimal for the local measure F:

- Fig. 1 (Section III.B.1): equal probabilities l = [sqrt 2, sqrt 2, sqrt(2/3)]; joint 1
  certain to fail [1, sqrt 2, 1]; joint 2 [1, 1, 1]; joint 3 [sqrt 2, 1, 0];
- Section IV (Fig. 4): the family l = [x, 0.6 - x, 0.4];

all scaled to total length 1 (the length of the Section IV family). Each design gets its
own optimal A for |FTW(A)| (:func:`~ftdesign.ftw.optimize_limits`), and the joint optimum
varies the link lengths as well, at the same total length.

Examples
--------
>>> sorted(LOCAL_DESIGNS)[:2]
['Fig. 1, equal', 'Fig. 1, joint 1']
>>> float(sum(LOCAL_DESIGNS["Fig. 1, joint 2"]))
1.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..paper_data import FIG1_LINK_LENGTHS, FIG4_OPTIMAL_L3
from ..progress import ProgressCallback, no_progress
from .planar import optimize_planar_limits
from .result import LimitOptimization, LimitSearch

__all__ = ["LOCAL_DESIGNS", "SECTION_IV_X", "LiteratureComparison", "compare_with_literature"]


def _unit(lengths) -> tuple[float, ...]:
    ln = np.asarray(lengths, float)
    return tuple(float(v) for v in ln / ln.sum())


#: The x values of the Section IV family l = [x, 0.6 - x, 0.4] compared.
SECTION_IV_X = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)

#: Locally optimal designs (Xie & Maciejewski 2018), total length 1.
LOCAL_DESIGNS: dict[str, tuple[float, ...]] = {
    **{f"Fig. 1, {case}": _unit(lengths) for case, lengths in FIG1_LINK_LENGTHS.items()},
    **{f"Section IV, x = {x:.1f}": _unit([x, 1.0 - FIG4_OPTIMAL_L3 - x, FIG4_OPTIMAL_L3])
       for x in SECTION_IV_X},
}


@dataclass(frozen=True)
class LiteratureComparison:
    """FTW areas of the locally optimal designs and of the joint optimum.

    Attributes
    ----------
    local : dict of str to LimitOptimization
        Each locally optimal design with its own optimal A.
    joint : LimitOptimization
        Link lengths and A optimized together (total length 1).
    min_width : float
        Smallest width allowed for every A_i (radians).
    """

    local: dict[str, LimitOptimization]
    joint: LimitOptimization
    min_width: float = 0.0

    def best_local(self) -> tuple[str, float]:
        """The locally optimal design with the largest FTW area, and that area."""
        name = max(self.local, key=lambda k: self.local[k].value)
        return name, self.local[name].value

    def ratios(self) -> dict[str, float]:
        """The joint optimum's FTW area over each local design's (inf for zero)."""
        return {k: (self.joint.value / v.value if v.value > 0 else float("inf"))
                for k, v in self.local.items()}

    def ratio_to_best(self) -> float:
        return self.joint.value / self.best_local()[1]

    def to_dict(self) -> dict[str, Any]:
        best, area = self.best_local()
        return {
            "local": {k: {"links": v.lengths.tolist(), "ftw_area": v.value,
                          "artificial_limits": np.degrees(v.artificial_limits).tolist(),
                          "spread": v.spread()} for k, v in self.local.items()},
            "joint": {"links": self.joint.lengths.tolist(), "ftw_area": self.joint.value,
                      "artificial_limits": np.degrees(self.joint.artificial_limits).tolist(),
                      "spread": self.joint.spread()},
            "best_local": {"name": best, "ftw_area": area},
            "min_width_deg": float(np.degrees(self.min_width)),
            "ratio_to_best_local": self.ratio_to_best(),
            "ratios": self.ratios(),
        }


def compare_with_literature(
    *,
    designs: dict[str, tuple[float, ...]] | None = None,
    resolution: int = 192,
    starts: int = 4,
    joint_starts: int = 8,
    min_width: float = 0.0,
    seed: int = 0,
    progress: ProgressCallback = no_progress,
    **search: Any,
) -> LiteratureComparison:
    """Optimize A for |FTW(A)| for every locally optimal design, then links and A together.

    A design with a zero link is a 2R arm: locking either of its other joints leaves a
    single joint, whose reach is a curve, so its FTW has no area for any A; it is
    evaluated without a search (one start of one generation). The joint search starts
    from the best fixed design (its first start; the others at random), so it contains
    every fixed design's answer.

    Parameters
    ----------
    designs : dict, optional
        Name -> link lengths (default :data:`LOCAL_DESIGNS`).
    resolution : int
        Final grid of every design.
    starts, joint_starts : int
        Multi-start counts for the fixed designs and for the joint optimum.
    min_width : float
        Smallest width of every A_i, radians (see :func:`~ftdesign.ftw.optimize_limits`).
    seed : int
    progress : callable
        ``progress(done, total)`` over designs.
    **search
        Fields of :class:`~ftdesign.ftw.LimitSearch` (``search_resolution``,
        ``maxiter``, ...).
    """
    designs = dict(LOCAL_DESIGNS if designs is None else designs)
    total = len(designs) + 1
    local: dict[str, LimitOptimization] = {}
    for k, (name, lengths) in enumerate(designs.items()):
        kw = dict(search, starts=starts)
        if min(lengths) <= 0.0:
            kw.update(starts=1, maxiter=1, popsize=1, refine_iterations=0)
        local[name] = optimize_planar_limits(
            lengths, objective="ftw", min_width=min_width,
            search=LimitSearch(resolution=resolution, seed=seed, **kw))
        progress(k + 1, total)
    best = max(local.values(), key=lambda v: v.value)
    joint = optimize_planar_limits(
        best.lengths, objective="ftw", optimize_links=True, min_width=min_width,
        initial=(best.lengths, best.artificial_limits),
        search=LimitSearch(resolution=resolution, starts=joint_starts, seed=seed, **search))
    progress(total, total)
    return LiteratureComparison(local, joint, float(min_width))
