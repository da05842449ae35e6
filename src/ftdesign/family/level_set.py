"""Level-set families: the designs of a Section IV sweep with one value of the objective.

Section IV finds not one design but a set of equally good link lengths (for the objective
of eq. 30, the line ``l = [x, 0.6 - x, 0.4]``). :func:`level_set_family` turns the designs
of a sweep whose objective lies within ``atol`` of a value (by default the best, the optimal
family of Fig. 4) into a family of planar robots; their local measures are not equal, their
objective is.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..checks import check_vector
from ..kinematics import DHLink, DHRobot
from ..probabilities import normalized_weights
from ..realize import verified_design
from ..sweep.planar import planar_jacobian
from ..sweep.summaries import optimal_family
from ..tolerances import ATOL_SWEEP_FAMILY
from .enumeration import Family, Member

__all__ = ["family_from_sweep_document", "level_set_family", "member_from_link_lengths"]

#: A default design configuration for link lengths without one (relative angles, rad):
#: an elbow-bent arm, away from the straight singular configuration.
DEFAULT_BEND = np.radians(60.0)


def member_from_link_lengths(
    link_lengths: ArrayLike, configuration: ArrayLike | None = None, *, index: int = 0,
    weights: ArrayLike | None = None, objective: float | None = None,
) -> Member:
    """A planar level-set member: the arm with ``link_lengths`` (DH lengths ``a_i = l_i``,
    exactly), verified at a design configuration.

    Parameters
    ----------
    link_lengths : array_like, shape (n,)
    configuration : array_like, shape (n,), optional
        Relative joint angles (rad) of the design configuration; default 60 degrees at
        every joint after the first.
    index : int
    weights : array_like, shape (n,), optional
        Failure weights (default equal).
    objective : float, optional

    Examples
    --------
    >>> m = member_from_link_lengths([0.2, 0.4, 0.4])
    >>> m.design.link_lengths.round(12).tolist(), m.source
    ([0.2, 0.4, 0.4], 'level set')
    """
    lengths = check_vector(link_lengths, name="link_lengths")
    n = lengths.size
    q = np.r_[0.0, np.full(n - 1, DEFAULT_BEND)] if configuration is None else \
        check_vector(configuration, n, name="configuration")
    w = normalized_weights(np.ones(n) if weights is None else weights, n, name="weights")
    robot = DHRobot(tuple(DHLink(float(v), 0.0, 0.0) for v in lengths))
    design = verified_design("planar", robot, q, planar_jacobian(lengths, q), link_lengths=lengths)
    return Member(index, (1,) * n, tuple(range(n)), w, design, 1, 1, "level set",
                  None if objective is None else float(objective))


def level_set_family(
    link_lengths: ArrayLike,
    objective: ArrayLike,
    configurations: ArrayLike | None = None,
    *,
    value: float | None = None,
    atol: float = ATOL_SWEEP_FAMILY,
    weights: ArrayLike | None = None,
) -> Family:
    """The planar designs of a sweep whose objective is within ``atol`` of ``value``.

    Parameters
    ----------
    link_lengths : array_like, shape (d, n)
        The sweep's designs (:attr:`ftdesign.sweep.SweepResult.link_lengths`).
    objective : array_like, shape (d,)
        Their objective values (NaN: never a member).
    configurations : array_like, shape (d, n), optional
        A design configuration per design (relative angles, rad), e.g. the sweep's
        configuration of its first case.
    value : float, optional
        The level; default the best objective, which gives the optimal family of Fig. 4
        (:func:`ftdesign.sweep.summaries.optimal_family`).
    atol : float
    weights : array_like, shape (n,), optional
        Failure weights of every member's joints (default equal).

    Returns
    -------
    Family
        ``source="level set"``, members in the sweep's order.

    Examples
    --------
    >>> L = np.array([[0.2, 0.4, 0.4], [0.3, 0.3, 0.4], [0.5, 0.5, 0.0]])
    >>> fam = level_set_family(L, [0.70, 0.7004, 0.5])
    >>> [m.design.link_lengths.tolist() for m in fam.members]
    [[0.2, 0.4, 0.4], [0.3, 0.3, 0.4]]
    """
    L = np.asarray(link_lengths, dtype=float)
    v = np.asarray(objective, dtype=float)
    if L.ndim != 2 or v.shape != (L.shape[0],):
        raise ValueError(f"link_lengths must have shape (d, n) and objective (d,), got "
                         f"{L.shape} and {v.shape}")
    if value is None:
        inside = optimal_family(v, atol)
    else:
        with np.errstate(invalid="ignore"):
            inside = np.abs(v - float(value)) <= float(atol)
    if not inside.any():
        raise ValueError(f"no design has an objective within {atol:g} of {value!r}")
    Q = None if configurations is None else np.asarray(configurations, dtype=float)
    members = []
    for i in np.flatnonzero(inside):
        q = None if Q is None or not np.all(np.isfinite(Q[i])) else Q[i]
        members.append(member_from_link_lengths(L[i], q, index=len(members), weights=weights,
                                                objective=float(v[i])))
    n = L.shape[1]
    w = normalized_weights(np.ones(n) if weights is None else weights, n, name="weights")
    level = float(np.nanmax(v)) if value is None else float(value)
    text = (f"{len(members)} of the sweep's {len(L)} designs have an objective within "
            f"{atol:g} of {level:.6g}" + (" (the best)" if value is None else "") + ".")
    counts = {"combinations": int(len(L)), "gram_classes": len(members),
              "robots": len(members)}
    return Family("planar", "level set", None, w, tuple(members), counts, text)


def family_from_sweep_document(doc: Mapping[str, Any], *, atol: float = ATOL_SWEEP_FAMILY,
                               weights: ArrayLike | None = None) -> Family:
    """:func:`level_set_family` of a ``ftdesign sweep --json`` document (its best level).

    Each member's design configuration is the sweep's configuration of its first case.
    """
    designs = doc.get("designs") if isinstance(doc, Mapping) else None
    if not isinstance(designs, Sequence) or not designs:
        raise ValueError("a sweep document needs a non-empty 'designs' list")
    L = np.array([d["link_lengths"] for d in designs], dtype=float)
    v = np.array([np.nan if d["objective"]["value"] is None else d["objective"]["value"]
                  for d in designs], dtype=float)
    Q = np.radians(np.array([d["configurations"][0] for d in designs], dtype=float))
    return level_set_family(L, v, Q, atol=atol, weights=weights)
