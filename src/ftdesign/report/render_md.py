"""The report as Markdown (``report.md``): same content as the HTML page."""

from __future__ import annotations

from ._format import CITATION, DOI, gap_text, skipped_text, value_text, verdict_text
from .core import Report

__all__ = ["render_markdown"]


def _cell(text: object) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def render_markdown(report: Report) -> str:
    """Render a :class:`~ftdesign.report.core.Report` as Markdown.

    Examples
    --------
    >>> from ftdesign.report.core import Report, ResultRow, SectionResult
    >>> r = ResultRow("IV", "Fig. 4", "l3", "0.4", "0.4", "abs 0.02", True, 0.0)
    >>> md = render_markdown(Report((SectionResult("IV", "Sweep", rows=[r]),), (), {}))
    >>> "| 1 | IV | Fig. 4 | l3 | 0.4 | 0.4 | abs 0.02 | 0 | pass |" in md
    True
    """
    rows = report.rows
    lines = [
        "# ftdesign reproduction of Xie & Maciejewski (2018)",
        "",
        f"{CITATION} doi:{DOI}",
        "",
        f"**{verdict_text(len(rows), report.n_failed, len(report.coverage), report.n_uncovered)}"
        f"{skipped_text(report)}**",
        "",
        "## Summary",
        "",
        "| # | section | where | item | paper | ftdesign | tolerance | gap | status |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for i, r in enumerate(rows, start=1):
        lines.append(
            f"| {i} | {_cell(r.section)} | {_cell(r.where)} | {_cell(r.item)} | "
            f"{_cell(r.paper)} | {_cell(r.computed)} | {_cell(r.tolerance)} | "
            f"{gap_text(r.gap)} | {'pass' if r.passed else '**FAIL**'} |"
        )
    if report.coverage:
        lines += ["", "## Coverage of the paper", "",
                  "| published | result | report rows | figures | status |",
                  "|---|---|---|---|---|"]
        for e in report.coverage:
            nums = ", ".join(str(i + 1) for i in e.rows) or "-"
            figs = ", ".join(e.figures) or e.reason or "-"
            status = e.status if e.ok else f"**{e.status}**"
            lines.append(f"| {_cell(e.where)} | {_cell(e.description)} | {nums} | "
                         f"{_cell(figs)} | {status} |")
    for res in report.sections:
        lines += ["", f"## {res.section}: {res.title}", ""]
        if res.skipped:
            lines += [f"> skipped: {res.skipped}", ""]
        if res.text.strip():
            lines += [res.text.strip(), ""]
        if res.error:
            lines += ["**This section raised an exception:**", "", "```", res.error.rstrip(),
                      "```", ""]
        for f in res.figures:
            lines += [f"![{_cell(f.caption)}]({f.png})", "",
                      f"*{_cell(f.caption)}* ([SVG]({f.svg}))", ""]
            lines += [f"> figure warning: {_cell(w)}" for w in f.warnings]
            if f.warnings:
                lines.append("")
        if res.parameters:
            lines += ["Parameters: " + _cell(value_text(res.parameters)), ""]
    lines += ["", "## Environment", "", "| key | value |", "|---|---|"]
    lines += [f"| {_cell(k)} | {_cell(value_text(v))} |" for k, v in report.environment.items()]
    lines += [f"| parameters {_cell(res.section)} | {_cell(value_text(res.parameters or 'none'))} |"
              for res in report.sections]
    return "\n".join(lines) + "\n"
