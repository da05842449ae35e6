"""Records shared by the report sections."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from ..plotting.save import save_figure
from ..progress import ProgressCallback, no_progress
from .figure_lint import lint_figure

Mode = Literal["quick", "default", "full"]

#: A figure name is a file stem: no folders, no hidden files.
_FIGURE_NAME = re.compile(r"[^./\\][^/\\]*")

__all__ = [
    "ResultRow", "FigureRef", "SectionResult", "ReportContext", "Report", "row_close", "Mode",
]


@dataclass(frozen=True)
class ResultRow:
    """One published result compared with ftdesign's value.

    Attributes
    ----------
    section : str
        Paper section, e.g. ``"III.B.1"``.
    where : str
        Figure or equation in the paper, e.g. ``"Fig. 1(a)"``.
    item : str
        What is compared.
    paper : str
        The paper's value, as printed (or as corrected in the reading notes).
    computed : str
        ftdesign's value.
    tolerance : str
        The tolerance applied, e.g. ``"abs 1e-9"``.
    passed : bool
    gap : float or None
        The numeric gap between the two values, where one exists.
    """

    section: str
    where: str
    item: str
    paper: str
    computed: str
    tolerance: str
    passed: bool
    gap: float | None = None


@dataclass(frozen=True)
class FigureRef:
    """A figure written by a section: PNG and SVG files relative to the report folder.

    Attributes
    ----------
    name : str
        File stem, unique within the report.
    caption : str
        Caption shown under the figure.
    png, svg : str
        Paths of the two files, relative to the report folder.
    where : str
        The paper figure it reproduces, e.g. ``"Fig. 4"`` (empty if none); the coverage
        table of the report uses it.
    warnings : tuple of str
        Readability problems found by :func:`ftdesign.report.figure_lint.lint_figure`
        (missing axis labels, title or legend, overlapping text); shown in the report.
    """

    name: str
    caption: str
    png: str
    svg: str
    where: str = ""
    warnings: tuple[str, ...] = ()


@dataclass
class SectionResult:
    """What one section contributes: explanation, result rows and figures.

    Attributes
    ----------
    section, title : str
        Section id (e.g. ``"III.B"``) and heading.
    text : str
        Short explanation; paragraphs separated by blank lines, ``code``, **bold** and
        ``- `` bullet lists are rendered.
    rows : list of ResultRow
    figures : list of FigureRef
    parameters : dict
        Parameters that produced the section (grid sizes, sample counts, ...); shown in
        the report and written to ``results.json``.
    seconds : float
        Run time, filled in by the report builder.
    error : str or None
        Traceback when the section raised, filled in by the report builder; such a
        section carries one failing row saying so.
    figures_skipped : dict of str to str
        Paper figures (``"Fig. 1"``) that the section does not draw in this mode, with the
        reason, e.g. ``{"Fig. 1": "drawing skipped in quick mode"}``. The coverage table
        shows them as ``skipped (quick)`` in quick mode and as ``missing`` (a failure) in
        the other modes.
    skipped : str
        Why the section did not run, filled in by the report builder when an optional
        extra it declares (``EXTRAS``) is not installed, e.g. ``"needs `pip install
        ftdesign[urdf]`"``; empty when it ran. A skipped section has no rows and is never
        counted as a mismatch.
    """

    section: str
    title: str
    text: str = ""
    rows: list[ResultRow] = field(default_factory=list)
    figures: list[FigureRef] = field(default_factory=list)
    parameters: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    error: str | None = None
    figures_skipped: dict[str, str] = field(default_factory=dict)
    skipped: str = ""


@dataclass
class ReportContext:
    """Settings and services handed to every section.

    Attributes
    ----------
    out_dir : Path
        Report folder; figures go to ``out_dir / "figures"``.
    mode : {"quick", "default", "full"}
        ``quick`` for CI, ``default`` for the README's command (under 2 minutes), ``full``
        for the paper's exact resolutions.
    seed : int
        Seed of every random choice.
    progress : callable
        ``progress(done, total)`` callback for the running section.
    """

    out_dir: Path
    mode: Mode = "default"
    seed: int = 0
    progress: ProgressCallback = no_progress

    @property
    def figure_dir(self) -> Path:
        return self.out_dir / "figures"

    def save_figure(self, fig: Any, name: str, caption: str, where: str = "") -> FigureRef:
        """Save a matplotlib figure as PNG and SVG and return its reference.

        Both files go through :func:`ftdesign.plotting.save.save_figure` (the PNG at
        :data:`~ftdesign.plotting.save.FIGURE_DPI`, both written atomically).

        Parameters
        ----------
        fig : matplotlib.figure.Figure
        name : str
            File stem (no ``/``, not starting with ``.``), unique within the report.
        caption : str
            Caption shown under the figure.
        where : str, optional
            The paper figure reproduced, e.g. ``"Fig. 5(b)"``; the report's coverage table
            uses it (it falls back on ``Fig. N`` in the caption).

        Returns
        -------
        FigureRef
            With the readability warnings of
            :func:`~ftdesign.report.figure_lint.lint_figure`.
        """
        if not isinstance(name, str) or not _FIGURE_NAME.fullmatch(name):
            raise ValueError(f"figure name must be a file stem without '/' or a leading '.', "
                             f"got {name!r}")
        self.figure_dir.mkdir(parents=True, exist_ok=True)
        paths = {}
        for ext in ("png", "svg"):
            target = save_figure(fig, self.figure_dir / f"{name}.{ext}", name="figure name")
            paths[ext] = str(target.relative_to(self.out_dir).as_posix())
        return FigureRef(name=name, caption=caption, png=paths["png"], svg=paths["svg"],
                         where=where, warnings=tuple(lint_figure(fig)))


def _fmt(value: ArrayLike, digits: int = 4) -> str:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return f"{float(arr):.{digits}g}"
    return "[" + ", ".join(f"{x:.{digits}g}" for x in arr.ravel()) + "]"


def row_close(
    section: str,
    where: str,
    item: str,
    paper: ArrayLike,
    computed: ArrayLike,
    atol: float,
    *,
    paper_text: str | None = None,
    digits: int = 4,
) -> ResultRow:
    """A row comparing two numbers or arrays to an absolute tolerance.

    The gap is the largest absolute difference; the row passes when it is at most ``atol``.
    """
    a = np.asarray(paper, dtype=float)
    b = np.asarray(computed, dtype=float)
    if a.shape != b.shape:
        return ResultRow(section, where, item, paper_text or _fmt(a, digits), _fmt(b, digits),
                         f"abs {atol:g}", False, None)
    gap = float(np.max(np.abs(a - b))) if a.size else 0.0
    return ResultRow(
        section=section,
        where=where,
        item=item,
        paper=paper_text or _fmt(a, digits),
        computed=_fmt(b, digits),
        tolerance=f"abs {atol:g}",
        passed=bool(gap <= atol),
        gap=gap,
    )


@dataclass(frozen=True)
class Report:
    """A finished report: what the renderers of report.md and report.html receive.

    Attributes
    ----------
    sections : tuple of SectionResult
        In paper order.
    coverage : tuple of CoverageEntry
        See :func:`ftdesign.report.coverage.coverage`.
    environment : dict
        Versions, mode, seed, run time, command.
    """

    sections: tuple[SectionResult, ...]
    coverage: tuple[Any, ...]
    environment: dict[str, Any]

    @property
    def rows(self) -> list[ResultRow]:
        """All rows, in the order of the summary table."""
        return [r for s in self.sections for r in s.rows]

    @property
    def figures(self) -> list[FigureRef]:
        """All figures, in order."""
        return [f for s in self.sections for f in s.figures]

    @property
    def n_failed(self) -> int:
        """Number of failing rows."""
        return sum(not r.passed for r in self.rows)

    @property
    def skipped(self) -> list[SectionResult]:
        """Sections that did not run for a missing optional extra."""
        return [s for s in self.sections if s.skipped]

    @property
    def n_uncovered(self) -> int:
        """Published results and figures that are failing or missing."""
        return sum(not e.ok for e in self.coverage)

    @property
    def passed(self) -> bool:
        """Every row passed and every published result in scope is covered and passed
        (sections skipped for a missing extra have no rows and count as covered)."""
        return self.n_failed == 0 and self.n_uncovered == 0
