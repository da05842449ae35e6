"""The reproduction report: every published result of the paper, side by side.

Each paper section is a module in :mod:`ftdesign.report.sections` exposing ``SECTION_ID``,
``TITLE``, ``ORDER`` and ``run(ctx) -> SectionResult``; :func:`build_report` discovers them,
runs them and writes ``report.md``, ``report.html`` and ``results.json``.
"""

from .core import FigureRef, ReportContext, ResultRow, SectionResult, row_close
from .build import build_report, discover_sections

__all__ = [
    "FigureRef",
    "ReportContext",
    "ResultRow",
    "SectionResult",
    "build_report",
    "discover_sections",
    "row_close",
]
