"""One call from a design (or a sweep) to a ranked, characterized family.

:func:`family_from_document` reads a ``ftdesign design --json`` document (planar,
positioning or spatial; a design that is itself a family member is fine: its Jacobian is
the starting point) or a ``ftdesign sweep --json`` document (the level-set family of its
best objective). :func:`study_family` characterizes every member
(:mod:`ftdesign.family.characterize`) and ranks them (:mod:`ftdesign.family.ranking`).

Failure probabilities belong to the design's joints and travel with them through the sign
flips and joint orders, so every member has the design's local fault tolerance; without
``probabilities`` the document's own are used (equal for a sweep).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..display import displayed
from ..probabilities import check_probabilities, weights_from_probabilities
from ..progress import ProgressCallback, no_progress
from ..realize import RobotDesign
from .characterize import FamilySettings, MemberMeasures, characterize_family
from .enumeration import Family, enumerate_family
from .level_set import family_from_sweep_document
from .ranking import Ranking, rank_family

__all__ = ["FamilyStudy", "document_kind", "family_from_document", "study_family"]


@displayed("family_study")
@dataclass(frozen=True, eq=False)
class FamilyStudy:
    """A family, every member's global measures, and the ranking.

    Attributes
    ----------
    family : Family
    probabilities : ndarray, shape (n,)
        Failure probabilities of the original joints.
    settings : FamilySettings
    measures : tuple of MemberMeasures
    ranking : Ranking
    seconds : float
    """

    family: Family
    probabilities: NDArray[np.float64]
    settings: FamilySettings
    measures: tuple[MemberMeasures, ...]
    ranking: Ranking
    seconds: float = 0.0

    @property
    def recommended(self) -> MemberMeasures:
        return self.measures[self.ranking.recommended]

    def spread(self, key: str) -> dict[str, float]:
        """Smallest and largest value of a summary key over the members, and their ratio
        (``None`` when the smallest is zero)."""
        v = np.array([m.summary()[key] for m in self.measures], dtype=float)
        lo, hi = float(v.min()), float(v.max())
        return {"min": lo, "max": hi, "ratio": hi / lo if lo > 0 else None}

    def to_dict(self) -> dict[str, Any]:
        """The ``ftdesign family --json`` document (without its ``schema`` key)."""
        fam = self.family.to_dict()
        keys = ("pre_failure_area", "ftw_area", "expected_tolerant_area",
                "collision_free_fraction", "fault_tolerance_mean", "fault_tolerance_p10",
                "design_fault_tolerance")
        return {
            **fam,
            "probabilities": self.probabilities.tolist(),
            "weights": weights_from_probabilities(self.probabilities).tolist(),
            "total_length": self.settings.total_length,
            "link_radius": self.settings.link_radius,
            "joint_limits": self.settings.to_dict()["joint_limits"],
            "settings": self.settings.to_dict(),
            "members": [m.to_dict() for m in self.measures],
            "spread": {k: self.spread(k) for k in keys},
            "ranking": self.ranking.to_dict(),
            "recommended": self.ranking.recommended + 1,
            "seconds": round(float(self.seconds), 3),
        }


def document_kind(doc: Mapping[str, Any]) -> str:
    """``"sweep"`` for a sweep document, else ``"design"`` (by its ``schema`` key, or by
    its keys when it has none)."""
    if not isinstance(doc, Mapping):
        raise TypeError(f"a design document must be a JSON object, got {type(doc).__name__}")
    schema = str(doc.get("schema", ""))
    if schema.startswith("ftdesign/sweep/") or ("designs" in doc and "robot" not in doc):
        return "sweep"
    return "design"


def family_from_document(doc: Mapping[str, Any], probabilities: ArrayLike | None = None
                         ) -> tuple[Family, NDArray[np.float64]]:
    """The family of a design or sweep document, and the probabilities it is ranked for.

    Parameters
    ----------
    doc : mapping
        A decoded ``ftdesign design --json`` or ``ftdesign sweep --json`` document.
    probabilities : array_like, shape (n,), optional
        Failure probabilities of the document's joints; default the document's own
        (``probabilities`` of a design; equal for a sweep).

    Returns
    -------
    family : Family
    probabilities : ndarray, shape (n,)

    Examples
    --------
    >>> from ftdesign import isotropic_jacobian
    >>> from ftdesign.realize import realize_planar
    >>> doc = realize_planar(isotropic_jacobian(2, [1, 1, 1])).to_dict()
    >>> fam, p = family_from_document(doc)
    >>> len(fam), p.tolist()
    (4, [0.3333333333333333, 0.3333333333333333, 0.3333333333333333])
    """
    if document_kind(doc) == "sweep":
        n = len(doc["designs"][0]["link_lengths"])
        p = np.full(n, 1.0 / n) if probabilities is None else \
            check_probabilities(probabilities, n)
        return family_from_sweep_document(doc, weights=p), p
    design = RobotDesign.from_dict(doc)
    n = design.n
    if probabilities is not None:
        p = check_probabilities(probabilities, n)
    elif doc.get("probabilities") is not None:
        p = check_probabilities(doc["probabilities"], n, name="the document's probabilities")
    else:
        p = np.full(n, 1.0 / n)
    return enumerate_family(design.kind, design.jacobian, p), p


def study_family(
    family: Family,
    probabilities: ArrayLike | None = None,
    *,
    settings: FamilySettings | None = None,
    executor: Executor | None = None,
    progress: ProgressCallback = no_progress,
) -> FamilyStudy:
    """Characterize and rank every member of ``family``.

    Parameters
    ----------
    family : Family
    probabilities : array_like, shape (n,), optional
        Recorded in the study (the members already carry their weights); default the
        family's weights.
    settings : FamilySettings, optional
    executor : concurrent.futures.Executor, optional
        See :func:`~ftdesign.family.characterize.characterize_family`.
    progress : callable

    Returns
    -------
    FamilyStudy
    """
    t0 = time.perf_counter()
    settings = FamilySettings() if settings is None else settings
    p = family.weights if probabilities is None else check_probabilities(probabilities,
                                                                          family.n)
    measures = characterize_family(family, settings, executor=executor, progress=progress)
    return FamilyStudy(family, np.asarray(p, float), settings, measures, rank_family(measures),
                       time.perf_counter() - t0)
