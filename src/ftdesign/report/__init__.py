"""The reproduction report: every published result of the paper, side by side.

Each paper section is a module in :mod:`ftdesign.report.sections` exposing ``SECTION_ID``,
``TITLE``, ``ORDER`` and ``run(ctx) -> SectionResult``; :func:`build_report` discovers them,
runs them and writes ``report.md``, ``report.html`` and ``results.json``.
:mod:`ftdesign.report.coverage` maps the rows and figures to the paper's published results
and :func:`lint_figure` flags unreadable figures.
"""

from .build import MODES, build_report, discover_sections, select_sections
from .core import FigureRef, Report, ReportContext, ResultRow, SectionResult, row_close
from .coverage import PAPER_FIGURES, PUBLISHED_RESULTS, CoverageEntry, coverage
from .figure_lint import lint_figure

__all__ = [
    "FigureRef",
    "Report",
    "ReportContext",
    "ResultRow",
    "SectionResult",
    "build_report",
    "discover_sections",
    "select_sections",
    "row_close",
    "coverage",
    "CoverageEntry",
    "PUBLISHED_RESULTS",
    "PAPER_FIGURES",
    "lint_figure",
    "MODES",
]
