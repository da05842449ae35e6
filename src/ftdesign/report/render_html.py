"""The report as one self-contained HTML page (``report.html``).

Figures are embedded as base64 PNG, the stylesheet is inlined and the page has no script,
so the single file opens anywhere. Layout: verdict and key numbers, failures (if any), the
summary table of every row, the coverage of the paper's published results and figures, one
part per paper section, and the environment.
"""

from __future__ import annotations

import base64
import html
import re
import struct
from pathlib import Path
from typing import Any

from ..plotting.save import FIGURE_DPI
from ._format import (
    CITATION,
    DOI,
    gap_text,
    skipped_text,
    status_text,
    value_text,
    verdict_text,
)
from ._style import CSS
from .core import FigureRef, Report, ResultRow, SectionResult
from .coverage import SKIPPED_EXTRA, SKIPPED_QUICK

__all__ = ["render_html", "markdown_to_html"]

#: CSS pixels per inch: a figure is shown at its printed size (capped by the page width).
CSS_PX_PER_INCH = 96

_STATUS_CLASS = {"pass": "pass", "FAIL": "fail", "missing": "fail", "not run": "idle",
                 SKIPPED_QUICK: "warn", SKIPPED_EXTRA: "warn", "skipped": "warn"}


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _anchor(section: str) -> str:
    return "sec-" + re.sub(r"[^A-Za-z0-9]+", "-", section).strip("-")


def _anchors(report: Report) -> dict[int, str]:
    """Unique anchor of each section (by ``id``), even if two share a section id."""
    out: dict[int, str] = {}
    used: set[str] = set()
    for k, res in enumerate(report.sections):
        a = _anchor(res.section)
        if a in used:
            a = f"{a}-{k + 1}"
        used.add(a)
        out[id(res)] = a
    return out


def _inline(text: str) -> str:
    h = html.escape(text, quote=False)
    h = re.sub(r"`([^`]+)`", r"<code>\1</code>", h)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", h)


def markdown_to_html(text: str) -> str:
    """The small Markdown subset of section texts as HTML.

    Paragraphs are separated by blank lines; lines starting with ``- `` form bullet lists;
    ``code`` and **bold** are rendered; everything else is escaped.

    Examples
    --------
    >>> markdown_to_html("A `J` **b** <x>\\n\\n- one\\n- two")
    '<p>A <code>J</code> <strong>b</strong> &lt;x&gt;</p>\\n<ul><li>one</li><li>two</li></ul>'
    """
    out = []
    for para in [p for p in re.split(r"\n\s*\n", text.strip()) if p.strip()]:
        block: list[str] = []
        items: list[str] = []
        for line in para.splitlines():
            s = line.strip()
            if s.startswith("- "):
                if block:
                    out.append(f"<p>{_inline(' '.join(block))}</p>")
                    block = []
                items.append(f"<li>{_inline(s[2:])}</li>")
            elif items and line.startswith((" ", "\t")) and s:
                items[-1] = items[-1][:-5] + " " + _inline(s) + "</li>"
            else:
                if items:
                    out.append(f"<ul>{''.join(items)}</ul>")
                    items = []
                if s:
                    block.append(s)
        if block:
            out.append(f"<p>{_inline(' '.join(block))}</p>")
        if items:
            out.append(f"<ul>{''.join(items)}</ul>")
    return "\n".join(out)


def _pill(status: str) -> str:
    return f"<span class='pill {_STATUS_CLASS.get(status, 'fail')}'>{_e(status)}</span>"


def _row_cells(r: ResultRow, number: int, link: str) -> str:
    return (
        f"<td class='idx'><a href='{link}'>{number}</a></td>"
        f"<td class='sec'>{_e(r.section)}</td><td class='where'>{_e(r.where)}</td>"
        f"<td>{_e(r.item)}</td><td class='num'>{_e(r.paper)}</td>"
        f"<td class='num'>{_e(r.computed)}</td><td class='num'>{_e(r.tolerance)}</td>"
        f"<td class='gap'>{_e(gap_text(r.gap))}</td><td>{_pill(status_text(r.passed))}</td>"
    )


#: Column widths of the tables of rows (percent): #, section, where, item, paper,
#: ftdesign, tolerance, gap, status.
ROW_COLUMN_WIDTHS = (3, 6, 10, 25, 17, 17, 9, 7, 6)

_ROW_HEAD = ("<colgroup>" + "".join(f"<col style='width:{w}%'>" for w in ROW_COLUMN_WIDTHS)
             + "</colgroup>"
             "<thead><tr><th>#</th><th>section</th><th>where</th><th>item</th>"
             "<th>paper</th><th>ftdesign</th><th>tolerance</th><th>gap</th><th>status</th>"
             "</tr></thead>")


def _numbered(report: Report) -> list[tuple[int, SectionResult, ResultRow]]:
    out, n = [], 0
    for res in report.sections:
        for r in res.rows:
            n += 1
            out.append((n, res, r))
    return out


def _summary(report: Report) -> str:
    anchors = _anchors(report)
    body = "".join(
        f"<tr id='row-{n}' class='row {'pass' if r.passed else 'fail'}'>"
        f"{_row_cells(r, n, '#' + anchors[id(res)])}</tr>"
        for n, res, r in _numbered(report)
    )
    return (
        "<section id='summary'><h2>Summary of results</h2>"
        "<p class='note'>One row per published result compared. <b>paper</b> is the value "
        "printed in the paper (or as corrected in the reading notes), <b>ftdesign</b> the "
        "value computed here, <b>gap</b> the largest absolute difference between the two "
        "where both are numbers, and <b>tolerance</b> the bound it must respect. Click a "
        "row number to jump to its section.</p>"
        "<div class='table-wrap sticky'><table id='summary-table' class='rows'>"
        f"{_ROW_HEAD}<tbody>{body}</tbody></table></div></section>"
    )


def _failures(report: Report) -> str:
    failed = [(n, r) for n, _, r in _numbered(report) if not r.passed]
    uncovered = [e for e in report.coverage if not e.ok]
    if not failed and not uncovered:
        return ""
    items = [
        f"<li><a href='#row-{n}'>#{n}</a> {_e(r.section)} {_e(r.where)}: {_e(r.item)}: "
        f"paper {_e(r.paper)}, ftdesign {_e(r.computed)}, gap "
        f"<b>{_e(gap_text(r.gap) or 'n/a')}</b> (tolerance {_e(r.tolerance)})</li>"
        for n, r in failed
    ]
    items += [f"<li><a href='#coverage'>{_e(e.where)}</a>: {_e(e.status)} "
              f"({_e(e.kind)})</li>" for e in uncovered]
    return (f"<div class='callout fail' id='failures'><h3>Not reproduced ({len(items)})</h3>"
            f"<ul>{''.join(items)}</ul></div>")


def _coverage(report: Report) -> str:
    if not report.coverage:
        return ""
    body, all_rows = [], report.rows
    fig_number = {f.name: k for k, f in enumerate(report.figures, start=1)}
    for e in report.coverage:
        rows = ", ".join(f"<a href='#row-{i + 1}' title='{_e(all_rows[i].item)}'>#{i + 1}</a>"
                         for i in e.rows) or "&ndash;"
        figs = ", ".join(f"<a href='#fig-{_e(f)}' title='{_e(f)}'>Figure {fig_number[f]}</a>"
                         for f in e.figures) or "&ndash;"
        cls = "fail" if not e.ok else "pass"
        if e.reason:
            figs = f"<span class='note'>{_e(e.reason)}</span>"
        body.append(
            f"<tr class='cov {cls}'><td class='where'>{_e(e.where)}</td>"
            f"<td>{_e(e.description)}</td><td>{rows}</td><td>{figs}</td>"
            f"<td>{_pill(e.status)}</td></tr>"
        )
    return (
        "<section id='coverage'><h2>Coverage of the paper</h2>"
        "<p class='note'>Every row of the reading notes' table of published results and "
        "every figure of the paper, with the report rows and figures that reproduce it. "
        "<b>missing</b> means that no section of this run reproduces it, and counts as a "
        "failure; <b>not run</b> means its section was left out with <code>--only</code>; "
        "<b>skipped (quick)</b> marks a figure that its section declares it does not draw "
        "in quick mode (a failure in the other modes); <b>skipped (extra)</b> marks what a "
        "section that did not run for a missing optional extra would have shown (never a "
        "mismatch)."
        "</p><div class='table-wrap'><table id='coverage-table'><thead><tr><th>published</th>"
        "<th>result</th><th>report rows</th><th>report figures</th><th>status</th></tr>"
        f"</thead><tbody>{''.join(body)}</tbody></table></div></section>"
    )


def _png_size(data: bytes) -> tuple[int, int] | None:
    if data[:8] != b"\x89PNG\r\n\x1a\n" or len(data) < 24:
        return None
    return struct.unpack(">II", data[16:24])


def _figure(f: FigureRef, number: int, out: Path) -> str:
    path = out / f.png
    reproduces = f" (reproduces {_e(f.where)})" if f.where else ""
    caption = (f"<figcaption><b>Figure {number}</b>{reproduces}. {_e(f.caption)} "
               f"<a href='{_e(f.svg)}'>SVG</a></figcaption>")
    warnings = list(f.warnings)
    data = path.read_bytes() if path.is_file() else b""
    size = _png_size(data)
    if size is None:
        if not any(w.startswith("PNG file") for w in warnings):
            warnings.append(f"PNG file {f.png} is missing or not a PNG")
        img = ""
    else:
        width = round(size[0] * CSS_PX_PER_INCH / FIGURE_DPI)
        b64 = base64.b64encode(data).decode("ascii")
        img = (f"<a href='{_e(f.png)}' title='open the PNG at full resolution'>"
               f"<img alt='{_e(f.caption)}' width='{width}' "
               f"src='data:image/png;base64,{b64}'></a>")
    warn = ("<ul class='warnings'>" + "".join(f"<li>figure check: {_e(w)}</li>"
                                              for w in warnings) + "</ul>") if warnings else ""
    return f"<figure id='fig-{_e(f.name)}'>{img}{caption}{warn}</figure>"


def _kv_table(items: dict[str, Any], table_id: str = "") -> str:
    rows = "".join(f"<tr><th>{_e(k)}</th><td>{_e(value_text(v))}</td></tr>"
                   for k, v in items.items())
    ident = f" id='{table_id}'" if table_id else ""
    return f"<div class='table-wrap'><table class='kv'{ident}><tbody>{rows}</tbody></table></div>"


def _section(res: SectionResult, first_row: int, first_fig: int, out: Path,
             anchor: str) -> str:
    n_pass = sum(r.passed for r in res.rows)
    status = "pass" if n_pass == len(res.rows) else "FAIL"
    meta = (f"<span class='meta'>{n_pass}/{len(res.rows)} rows pass &middot; "
            f"{res.seconds:.1f} s {_pill(status)}</span>")
    if res.skipped:
        meta = f"<span class='meta'>{_pill('skipped')}</span>"
    parts = [f"<section class='paper' id='{anchor}'>"
             f"<h2><span class='secid'>{_e(res.section)}</span> {_e(res.title)} {meta}</h2>"]
    if res.skipped:
        parts.append(f"<div class='callout warn skipped'><h3>skipped: {_inline(res.skipped)}"
                     "</h3></div>")
    parts.append(markdown_to_html(res.text))
    if res.error:
        parts.append("<div class='callout fail'><h3>This section raised an exception</h3>"
                     f"<pre class='trace'>{_e(res.error)}</pre></div>")
    if res.rows:
        body = "".join(
            f"<tr class='{'pass' if r.passed else 'fail'}'>"
            f"{_row_cells(r, first_row + k, f'#row-{first_row + k}')}</tr>"
            for k, r in enumerate(res.rows)
        )
        is_open = " open" if n_pass < len(res.rows) else ""
        parts.append(f"<details class='rows'{is_open}><summary>Results of this section: "
                     f"{n_pass} of {len(res.rows)} rows pass (rows {first_row}&ndash;"
                     f"{first_row + len(res.rows) - 1} of the summary)</summary>"
                     f"<div class='table-wrap'><table class='section-rows rows'>"
                     f"{_ROW_HEAD}<tbody>{body}</tbody></table></div></details>")
    if res.figures:
        figs = "".join(_figure(f, first_fig + k, out) for k, f in enumerate(res.figures))
        parts.append(f"<h3>Figures</h3><div class='figures'>{figs}</div>")
    if res.parameters:
        parts.append("<h3>Parameters</h3>" + _kv_table(res.parameters))
    parts.append("</section>")
    return "\n".join(p for p in parts if p)


def _stats(report: Report) -> str:
    env = report.environment
    rows = report.rows
    results = [e for e in report.coverage if e.kind == "result"]
    figures = [e for e in report.coverage if e.kind == "figure"]

    def stat(label: str, value: str, bad: bool = False) -> str:
        return (f"<div class='stat{' bad' if bad else ''}'><dt>{_e(label)}</dt>"
                f"<dd>{_e(value)}</dd></div>")

    def covered(entries: list[Any]) -> str:
        scope = [e for e in entries if e.status != "not run"]
        return f"{sum(e.status == 'pass' for e in scope)}/{len(scope)}"

    return "<dl class='stats'>" + "".join([
        stat("results passing", f"{len(rows) - report.n_failed}/{len(rows)}",
             report.n_failed > 0),
        stat("published results", covered(results), any(not e.ok for e in results)),
        stat("paper figures", covered(figures), any(not e.ok for e in figures)),
        *([stat("sections skipped", ", ".join(s.section for s in report.skipped), True)]
          if report.skipped else []),
        stat("mode", str(env.get("mode", ""))),
        stat("seed", str(env.get("seed", ""))),
        stat("run time", f"{env.get('run time (s)', 0)} s"),
    ]) + "</dl>"


def render_html(report: Report, out: Path) -> str:
    """Render a :class:`~ftdesign.report.core.Report` as one self-contained HTML page.

    Parameters
    ----------
    report : Report
    out : Path
        The report folder; figure PNGs are read from it and embedded.

    Returns
    -------
    str
        The page. Its summary table (``#summary-table``) has one ``tbody`` row per report
        row, in the order of ``results.json``.
    """
    rows = report.rows
    verdict = verdict_text(len(rows), report.n_failed, len(report.coverage),
                           report.n_uncovered) + skipped_text(report)
    sections, first_row, first_fig = [], 1, 1
    anchors = _anchors(report)
    for res in report.sections:
        sections.append(_section(res, first_row, first_fig, out, anchors[id(res)]))
        first_row += len(res.rows)
        first_fig += len(res.figures)
    toc = " ".join(
        ["<a href='#summary'>Summary</a>", "<a href='#coverage'>Coverage</a>"]
        + [f"<a href='#{anchors[id(res)]}'>{_e(res.section)}</a>" for res in
           report.sections]
        + ["<a href='#environment'>Environment</a>"]
    )
    env = report.environment
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>ftdesign: reproduction of Xie &amp; Maciejewski 2018</title>
<style>{CSS}</style></head><body>
<header class="hero"><div class="inner">
<div class="kicker">ftdesign {_e(env.get('ftdesign', ''))} &middot; reproduction report</div>
<h1>Kinematic Design of Optimally Fault Tolerant Robots for Different Joint Failure
Probabilities</h1>
<p class="cite">{_e(CITATION)} <a href="https://doi.org/{DOI}">doi:{DOI}</a></p>
<div class="verdict {'pass' if report.passed else 'fail'}">{_e(verdict)}</div>
{_stats(report)}
<nav class="toc">Contents: {toc}</nav>
</div></header>
<main>
{_failures(report)}
{_summary(report)}
{_coverage(report)}
{''.join(sections)}
<section id="environment"><h2>Environment</h2>
<p class="note">Everything needed to rerun this report: the command, its mode and seed,
the run times, the versions of the software used and the parameters of each section.</p>
{_kv_table(env, 'environment-table')}
<h3>Parameters of each section</h3>
{_kv_table({res.section: res.parameters or "none" for res in report.sections},
           'parameters-table')}</section>
<footer>Generated by ftdesign on {_e(env.get('date (UTC)', ''))} UTC. The PNG figures are
embedded; the SVG links point to the <code>figures/</code> folder next to this file.</footer>
</main></body></html>
"""
