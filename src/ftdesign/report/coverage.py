"""Which published result of the paper each report row and figure reproduces.

:data:`PUBLISHED_RESULTS` lists every row of the "Published results" table of the reading
notes, and :data:`PAPER_FIGURES` every figure of the paper (Figs. 1-7). :func:`coverage`
matches them with the rows and figures that the sections produced, through the rows'
``section`` and ``where`` fields and the figures' ``where`` field (or a ``Fig. N`` in their
caption), so that a published result nobody reproduces shows as *missing* instead of being
silently absent.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from .core import FigureRef, ResultRow

__all__ = [
    "PublishedResult",
    "PaperFigure",
    "CoverageEntry",
    "PUBLISHED_RESULTS",
    "PAPER_FIGURES",
    "coverage",
    "section_matches",
]


#: Status of a figure that its section does not draw in quick mode, by declaration.
SKIPPED_QUICK = "skipped (quick)"

#: Status of a published result or figure whose section did not run because an optional
#: extra it needs is not installed (the entry's reason says which).
SKIPPED_EXTRA = "skipped (extra)"


def section_matches(section: str, selector: str) -> bool:
    """True when two section ids are equal or one contains the other (``III`` ~ ``III.B.1``).

    Examples
    --------
    >>> section_matches("III.B.1", "III.B"), section_matches("III.B", "III.B.2")
    (True, True)
    >>> section_matches("III.B", "III.C"), section_matches("IV", "I")
    (False, False)
    """
    return (section == selector or section.startswith(selector + ".")
            or selector.startswith(section + "."))


def _figure_pattern(number: int) -> str:
    # "Fig. 1", "Fig. 1(a)", "Figs. 1 and 2", "Figure 5"; "Figs. 4-7" names 4 and 7 only
    # (ranges are not expanded); never "Fig. 10" for 1.
    return rf"\bFig(?:ure)?s?\.?\s*(?:\d+\s*(?:,|-|–|and)\s*)*{number}(?!\d)"


@dataclass(frozen=True)
class PublishedResult:
    """One row of the reading notes' "Published results" table.

    Attributes
    ----------
    where : str
        Section and figure or equation, as in the notes (e.g. ``"III.B.1, Fig. 1"``).
    result : str
        The published result, as in the notes.
    section : str
        Paper section; report rows must have a matching ``section`` field.
    pattern : str
        Regular expression searched (case-insensitively) in a row's ``where`` field.
    """

    where: str
    result: str
    section: str
    pattern: str


@dataclass(frozen=True)
class PaperFigure:
    """A figure of the paper: its number, paper section and what it shows."""

    number: int
    section: str
    shows: str

    @property
    def label(self) -> str:
        return f"Fig. {self.number}"


#: Every row of the "Published results" table of the reading notes, in paper order.
PUBLISHED_RESULTS: tuple[PublishedResult, ...] = (
    PublishedResult(
        "III.B.1, Fig. 1",
        "planar 3R: equal probabilities l = [sqrt2, sqrt2, sqrt(2/3)]; joint 1 failing "
        "l = [1, sqrt2, 1]; joint 2 l = [1, 1, 1]; joint 3 l = [sqrt2, 1, 0]",
        "III.B.1", _figure_pattern(1)),
    PublishedResult(
        "III.B.2, Fig. 2",
        "spatial positioning 4R, equal probabilities: after any failure sigma = "
        "(1.00, 1.00, 0.50); joint f failing: end effector on axis f, post-failure ellipsoid "
        "a unit sphere",
        "III.B.2", _figure_pattern(2)),
    PublishedResult(
        "III.C, eq. (24)",
        "a 6x7 isotropic revolute Jacobian for w = [0.15 0.11 0.11 0.12 0.19 0.19 0.12]; no "
        "optimal 7R Jacobian for equal probabilities has been found",
        "III.C", r"\beq(?:uation)?s?\.?\s*\(?24\)?"),
    PublishedResult(
        "III.D.2, Fig. 3",
        "planar 4R, two failures: equal probabilities -> the design of Roberts & Maciejewski "
        "1996; joints 1 and 3 certain to fail -> end effector on both of their axes",
        "III.D.2", _figure_pattern(3)),
    PublishedResult(
        "IV, Fig. 4",
        "the family of optimal designs is the line l3 = 0.4",
        "IV", _figure_pattern(4)),
    PublishedResult(
        "IV, Fig. 5",
        "(a) for l1 + l2 < 0.6 the equal-probability component depends only on l1 + l2; "
        "(b) joint-1 component depends only on l2 below the line l1 = 1 - (sqrt2/2 + 1) l2 "
        "and on l1 + l2 above it; (c) joint-2 component depends only on l1 + l2; "
        "(d) joint-3 component depends only on l1",
        "IV", _figure_pattern(5)),
    PublishedResult(
        "IV, Fig. 6",
        "l = [0.30, 0.30, 0.40]: optimal configuration for the equal and joint-2 cases "
        "theta = [59, 39, 115] deg, for the joint-1 and joint-3 cases [55, 44, 111] deg "
        "(theta_1 only rotates the robot)",
        "IV", _figure_pattern(6)),
    PublishedResult(
        "IV, Fig. 7",
        "l = [0.43, 0.29, 0.28]: the optimal configurations of the four cases differ widely",
        "IV", _figure_pattern(7)),
)

#: The seven figures of the paper.
PAPER_FIGURES: tuple[PaperFigure, ...] = (
    PaperFigure(1, "III.B.1", "optimal planar 3R robots: equal probabilities and each "
                              "joint certain to fail"),
    PaperFigure(2, "III.B.2", "optimal spatial positioning 4R robots: equal probabilities "
                              "and each joint certain to fail"),
    PaperFigure(3, "III.D.2", "optimal planar 4R robots for two simultaneous failures"),
    PaperFigure(4, "IV", "objective F of eq. (30) over all link lengths with l1+l2+l3 = 1"),
    PaperFigure(5, "IV", "each component of F over all link lengths, (a)-(d)"),
    PaperFigure(6, "IV", "robot l = [0.30, 0.30, 0.40] at its optimal configurations"),
    PaperFigure(7, "IV", "robot l = [0.43, 0.29, 0.28] at its optimal configurations"),
)


@dataclass(frozen=True)
class CoverageEntry:
    """How one published result or paper figure is covered by the report.

    Attributes
    ----------
    kind : {"result", "figure"}
    where : str
        ``"III.B.1, Fig. 1"`` for a result, ``"Fig. 1"`` for a figure.
    description : str
    rows : tuple of int
        Indices (from 0) of the covering rows in the report's list of rows.
    figures : tuple of str
        Names of the covering report figures.
    status : {"pass", "FAIL", "missing", "not run", "skipped (quick)", "skipped (extra)"}
        ``pass``: covered and every covering row passed; ``FAIL``: a covering row failed;
        ``missing``: in the sections that ran, nothing covers it; ``not run``: its section
        was left out by ``--only``; ``skipped (quick)``: a figure that its section declared
        it does not draw in quick mode (:attr:`SectionResult.figures_skipped`);
        ``skipped (extra)``: its section did not run because an optional extra is not
        installed (:attr:`SectionResult.skipped`).
    reason : str
        Why it was skipped, e.g. ``"needs `pip install ftdesign[urdf]`"`` (empty
        otherwise).
    """

    kind: str
    where: str
    description: str
    rows: tuple[int, ...]
    figures: tuple[str, ...]
    status: str
    reason: str = ""

    @property
    def ok(self) -> bool:
        """False for a failing or missing entry."""
        return self.status in ("pass", "not run", SKIPPED_QUICK, SKIPPED_EXTRA)


def _in_scope(section: str, only: Sequence[str] | None) -> bool:
    return not only or any(section_matches(section, o) for o in only)


def _figure_where(fig: FigureRef) -> str:
    return fig.where or fig.caption


def _skipped_reason(section: str, sections_skipped: Mapping[str, str] | None) -> str:
    """The reason of the skipped report section that holds ``section`` ("" if none)."""
    for sid, reason in (sections_skipped or {}).items():
        if section_matches(section, sid):
            return reason
    return ""


def coverage(
    rows: Sequence[ResultRow],
    figures: Sequence[FigureRef],
    *,
    only: Sequence[str] | None = None,
    skipped: Mapping[str, str] | None = None,
    mode: str = "default",
    sections_skipped: Mapping[str, str] | None = None,
) -> list[CoverageEntry]:
    """Match published results and paper figures with report rows and figures.

    Parameters
    ----------
    rows : sequence of ResultRow
        All rows of the report, in order.
    figures : sequence of FigureRef
        All figures of the report.
    only : sequence of str, optional
        The ``--only`` selection; entries outside it are ``"not run"``.
    skipped : mapping, optional
        Paper figures (``"Fig. 1"``) that sections declared they skip, with the reason.
        In quick mode such a figure, if nothing draws it, is ``"skipped (quick)"``; in the
        other modes it is ``"missing"``.
    mode : {"quick", "default", "full"}
    sections_skipped : mapping, optional
        Report sections (``"V.B"``) that did not run for a missing extra, with the reason;
        what nothing else covers in them is ``"skipped (extra)"``, never ``"missing"``.

    Returns
    -------
    list of CoverageEntry
        One per :data:`PUBLISHED_RESULTS` entry, then one per :data:`PAPER_FIGURES` entry.

    Examples
    --------
    >>> from ftdesign.report.core import ResultRow
    >>> r = ResultRow("IV", "Fig. 4", "optimal l3", "0.4", "0.4", "abs 0.02", True, 0.0)
    >>> [(e.where, e.status) for e in coverage([r], [], only=["IV"])][4:6]
    [('IV, Fig. 4', 'pass'), ('IV, Fig. 5', 'missing')]
    """
    out = []
    for pub in PUBLISHED_RESULTS:
        idx = tuple(i for i, r in enumerate(rows)
                    if section_matches(r.section, pub.section)
                    and re.search(pub.pattern, r.where, flags=re.IGNORECASE))
        figs = tuple(f.name for f in figures
                     if re.search(pub.pattern, _figure_where(f), flags=re.IGNORECASE))
        reason = ""
        if idx:
            status = "pass" if all(rows[i].passed for i in idx) else "FAIL"
        elif not _in_scope(pub.section, only):
            status = "not run"
        else:
            reason = _skipped_reason(pub.section, sections_skipped)
            status = SKIPPED_EXTRA if reason else "missing"
        out.append(CoverageEntry("result", pub.where, pub.result, idx, figs, status, reason))
    for pf in PAPER_FIGURES:
        pattern = _figure_pattern(pf.number)
        figs = tuple(f.name for f in figures
                     if re.search(pattern, _figure_where(f), flags=re.IGNORECASE))
        reason = (skipped or {}).get(pf.label, "")
        if figs:
            status, reason = "pass", ""
        elif not _in_scope(pf.section, only):
            status = "not run"
        elif _skipped_reason(pf.section, sections_skipped):
            status, reason = SKIPPED_EXTRA, _skipped_reason(pf.section, sections_skipped)
        else:
            status = SKIPPED_QUICK if reason and mode == "quick" else "missing"
        out.append(CoverageEntry("figure", pf.label, pf.shows, (), figs, status, reason))
    return out
