"""Records of a Section IV sweep: one design's result and the whole sweep's."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..display import displayed
from ..tolerances import ATOL_GRID

__all__ = ["DesignResult", "SweepResult", "Variant", "VARIANTS", "FIELDS", "design_from_evaluation",
           "sweep_document"]

Variant = Literal["same", "any"]
#: ``"same"``: every case at the same end-effector location (Fig. 4, eq. 30 as published);
#: ``"any"``: each case at its own best location.
VARIANTS: tuple[str, ...] = ("same", "any")

#: Per-design arrays a sweep stores, with their trailing shape in terms of (c cases, n joints).
FIELDS = {
    "link_lengths": ("n",),
    "same_objective": (),
    "same_components": ("c",),
    "same_configurations": ("c", "n"),
    "same_locations": ("c", 2),
    "any_objective": (),
    "any_components": ("c",),
    "any_configurations": ("c", "n"),
    "any_locations": ("c", 2),
}


@dataclass(frozen=True)
class DesignResult:
    """The result of one design for one variant.

    Attributes
    ----------
    link_lengths : ndarray, shape (n,)
    objective : float
        Eq. (30): the case-weighted sum of the components (NaN when no sampled
        configuration is admissible, e.g. under joint limits).
    components : ndarray, shape (c,)
        Best value of each case's component, in the order of the cases (eq. 30: equal
        probabilities first, then joints 1..n).
    configurations : ndarray, shape (c, n)
        Relative joint angles (radians) achieving each component.
    locations : ndarray, shape (c, 2)
        End-effector point of each configuration (all rows equal for ``"same"``).
    variant : {"same", "any"}
    """

    link_lengths: NDArray[np.float64]
    objective: float
    components: NDArray[np.float64]
    configurations: NDArray[np.float64]
    locations: NDArray[np.float64]
    variant: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary; configurations in degrees.

        ``objective`` has the shape it has in every ftdesign document:
        ``{"kind": "eq30", "failures": 1, "value": ...}`` (``value`` null when no sampled
        configuration is admissible).
        """
        return {
            "link_lengths": self.link_lengths.tolist(),
            "objective": {"kind": "eq30", "failures": 1, "value": float(self.objective)},
            "components": self.components.tolist(),
            "configurations": np.degrees(self.configurations).tolist(),
            "locations": self.locations.tolist(),
        }


def design_from_evaluation(
    evaluation: Mapping[str, NDArray[np.float64]], variant: str = "same"
) -> DesignResult:
    """The :class:`DesignResult` of one variant of one evaluated design.

    Parameters
    ----------
    evaluation : mapping of str to ndarray
        One row of each array of :data:`FIELDS`, as returned by
        :func:`ftdesign.sweep.evaluate_design`.
    variant : {"same", "any"}

    Returns
    -------
    DesignResult

    Examples
    --------
    >>> from ftdesign.sweep import SweepSpec, evaluate_design
    >>> out = evaluate_design([0.3, 0.3, 0.4], SweepSpec(points=200, manifold_samples=90))
    >>> d = design_from_evaluation(out, "any")
    >>> d.variant, d.configurations.shape, d.objective == float(out["any_objective"])
    ('any', (4, 3), True)
    """
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    return DesignResult(
        link_lengths=np.asarray(evaluation["link_lengths"], dtype=float),
        objective=float(evaluation[f"{variant}_objective"]),
        components=evaluation[f"{variant}_components"],
        configurations=evaluation[f"{variant}_configurations"],
        locations=evaluation[f"{variant}_locations"],
        variant=variant,
    )


@displayed("sweep_result")
@dataclass(frozen=True)
class SweepResult:
    """All designs of a sweep, both variants.

    Attributes
    ----------
    parameters : dict
        The sweep's parameters (JSON-ready).
    labels : tuple of str
        Case names, in component order.
    arrays : dict of str to ndarray
        The per-design arrays of :data:`FIELDS`, first axis over designs in grid order.
    variant : {"same", "any"}
        The variant that :meth:`design`, :meth:`best` and :meth:`to_dict` report by default.
    seconds : float
        Wall time of the sweep.
    """

    parameters: dict[str, Any]
    labels: tuple[str, ...]
    arrays: dict[str, NDArray[np.float64]] = field(repr=False)
    variant: str = "same"
    seconds: float = 0.0

    @property
    def link_lengths(self) -> NDArray[np.float64]:
        return self.arrays["link_lengths"]

    def objective(self, variant: str | None = None) -> NDArray[np.float64]:
        """Objective of every design, shape (d,)."""
        return self.arrays[f"{self._variant(variant)}_objective"]

    def components(self, variant: str | None = None) -> NDArray[np.float64]:
        """Components of every design, shape (d, c)."""
        return self.arrays[f"{self._variant(variant)}_components"]

    def _variant(self, variant: str | None) -> str:
        v = self.variant if variant is None else variant
        if v not in VARIANTS:
            raise ValueError(f"variant must be one of {VARIANTS}, got {v!r}")
        return v

    def __len__(self) -> int:
        return int(self.link_lengths.shape[0])

    def design(self, i: int, variant: str | None = None) -> DesignResult:
        """The result of design ``i`` (grid order)."""
        v = self._variant(variant)
        return DesignResult(
            link_lengths=self.link_lengths[i],
            objective=float(self.arrays[f"{v}_objective"][i]),
            components=self.arrays[f"{v}_components"][i],
            configurations=self.arrays[f"{v}_configurations"][i],
            locations=self.arrays[f"{v}_locations"][i],
            variant=v,
        )

    def ranking(self, variant: str | None = None) -> NDArray[np.intp]:
        """Indices of the designs best first (ties in grid order), only those that reach a
        workspace point: a design with a NaN objective (none of its sampled configurations
        is admissible, e.g. under joint limits) is never ranked; see :meth:`unreached`.

        Examples
        --------
        >>> res = SweepResult({}, ("a",), {"same_objective": np.array([0.2, np.nan, 0.5])})
        >>> res.ranking().tolist(), res.unreached().tolist()
        ([2, 0], [1])
        """
        obj = self.objective(variant)
        finite = np.flatnonzero(np.isfinite(obj))
        return finite[np.argsort(-obj[finite], kind="stable")]

    def unreached(self, variant: str | None = None) -> NDArray[np.intp]:
        """Indices of the designs that reach none of their workspace points (NaN objective)."""
        return np.flatnonzero(~np.isfinite(self.objective(variant)))

    def best_index(self, variant: str | None = None) -> int:
        """Index of the design with the largest objective (first of ties)."""
        ranked = self.ranking(variant)
        if ranked.size == 0:
            raise ValueError("no design reaches any of its workspace points; none can be "
                             "ranked")
        return int(ranked[0])

    def best(self, variant: str | None = None) -> DesignResult:
        """The design with the largest objective."""
        return self.design(self.best_index(variant), variant)

    def find(self, link_lengths, atol: float = ATOL_GRID) -> int:
        """Index of the design with the given link lengths."""
        d = np.max(np.abs(self.link_lengths - np.asarray(link_lengths, dtype=float)), axis=1)
        i = int(np.argmin(d))
        if d[i] > atol:
            raise ValueError(f"link_lengths {list(link_lengths)} are not on the sweep's grid")
        return i

    def to_dict(self) -> dict[str, Any]:
        """The JSON document of the CLI for the run's variant (:func:`sweep_document`)."""
        return sweep_document(self)


def sweep_document(result: SweepResult, *, variant: str | None = None) -> dict[str, Any]:
    """The JSON document of the CLI: parameters, designs, best, seconds.

    Parameters
    ----------
    result : SweepResult
    variant : {"same", "any"}, optional
        Which objective the designs and the best design report; default the run's.
    """
    v = result._variant(variant)
    return {
        "parameters": dict(result.parameters, variant=v),
        "cases": list(result.labels),
        "designs": [result.design(i, v).to_dict() for i in range(len(result))],
        "best": result.best(v).to_dict(),
        "seconds": round(float(result.seconds), 3),
    }
