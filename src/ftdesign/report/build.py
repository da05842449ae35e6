"""Run the report sections and write report.md, report.html and results.json."""

from __future__ import annotations

import base64
import html
import importlib
import pkgutil
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict
from pathlib import Path
from types import ModuleType
from typing import Any

from ..io import write_json_atomic, write_text_atomic
from .core import Mode, ReportContext, SectionResult

__all__ = ["discover_sections", "build_report", "select_sections"]


def discover_sections() -> list[ModuleType]:
    """Section modules of :mod:`ftdesign.report.sections`, in paper order."""
    from . import sections

    mods = []
    for info in pkgutil.iter_modules(sections.__path__):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{sections.__name__}.{info.name}")
        if hasattr(mod, "SECTION_ID") and hasattr(mod, "run"):
            mods.append(mod)
    return sorted(mods, key=lambda m: m.ORDER)


def select_sections(mods: Sequence[ModuleType], only: Sequence[str] | None) -> list[ModuleType]:
    """Sections whose id equals or starts with one of ``only`` (all when empty)."""
    if not only:
        return list(mods)
    ids = [m.SECTION_ID for m in mods]

    def match(sid: str, o: str) -> bool:
        return sid == o or sid.startswith(o + ".") or o.startswith(sid + ".")

    chosen = [m for m in mods if any(match(m.SECTION_ID, o) for o in only)]
    unknown = [o for o in only if not any(match(i, o) for i in ids)]
    if unknown:
        raise ValueError(f"--only must name report sections ({', '.join(ids)}), got {unknown}")
    return chosen


def _environment(mode: Mode, seed: int, seconds: float) -> dict[str, Any]:
    import matplotlib
    import numpy
    import scipy

    from .. import __version__

    return {
        "ftdesign": __version__,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "matplotlib": matplotlib.__version__,
        "platform": platform.platform(),
        "mode": mode,
        "seed": seed,
        "seconds": round(seconds, 2),
        "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
    }


def build_report(
    out_dir: str | Path,
    mode: Mode = "default",
    seed: int = 0,
    only: Sequence[str] | None = None,
    section_progress: Callable[[str, int, int], Callable[[int, int], None]] | None = None,
) -> dict[str, Any]:
    """Run the selected sections and write the report files.

    Parameters
    ----------
    out_dir : path-like
        Output folder (created).
    mode : {"quick", "default", "full"}
    seed : int
    only : sequence of str, optional
        Section ids (or prefixes such as ``"III"``) to run.
    section_progress : callable, optional
        ``section_progress(section_id, index, count)`` returns the progress callback to
        hand to that section.

    Returns
    -------
    dict
        The ``results.json`` document: ``rows``, ``sections``, ``environment`` and
        ``passed``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    mods = select_sections(discover_sections(), only)
    t0 = time.perf_counter()
    results: list[SectionResult] = []
    for i, mod in enumerate(mods):
        cb = section_progress(mod.SECTION_ID, i, len(mods)) if section_progress else None
        ctx = ReportContext(out_dir=out, mode=mode, seed=seed)
        if cb is not None:
            ctx.progress = cb
        ts = time.perf_counter()
        res = mod.run(ctx)
        res.seconds = time.perf_counter() - ts
        results.append(res)
    seconds = time.perf_counter() - t0
    env = _environment(mode, seed, seconds)
    rows = [r for res in results for r in res.rows]
    doc = {
        "passed": all(r.passed for r in rows),
        "rows": [asdict(r) for r in rows],
        "sections": [
            {
                "section": res.section,
                "title": res.title,
                "seconds": round(res.seconds, 3),
                "parameters": res.parameters,
                "figures": [asdict(f) for f in res.figures],
                "rows": len(res.rows),
            }
            for res in results
        ],
        "environment": env,
    }
    write_json_atomic(out / "results.json", doc)
    write_text_atomic(out / "report.md", render_markdown(results, env))
    write_text_atomic(out / "report.html", render_html(results, env, out))
    return doc


def _status(passed: bool) -> str:
    return "pass" if passed else "FAIL"


def _gap(g: float | None) -> str:
    return "" if g is None else f"{g:.2e}"


def render_markdown(results: Sequence[SectionResult], env: dict[str, Any]) -> str:
    """The report as Markdown."""
    lines = [
        "# ftdesign reproduction of Xie & Maciejewski (2018)",
        "",
        "B. Xie and A. A. Maciejewski, \"Kinematic Design of Optimally Fault Tolerant Robots "
        "for Different Joint Failure Probabilities\", IEEE RA-L 3(2), 2018.",
        "",
        "## Summary",
        "",
        "| section | where | item | paper | ftdesign | tolerance | gap | status |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for res in results:
        for r in res.rows:
            lines.append(
                f"| {r.section} | {r.where} | {r.item} | {r.paper} | {r.computed} | "
                f"{r.tolerance} | {_gap(r.gap)} | {_status(r.passed)} |"
            )
    for res in results:
        lines += ["", f"## {res.section}: {res.title}", "", res.text.strip(), ""]
        for f in res.figures:
            lines += [f"![{f.caption}]({f.png})", "", f"*{f.caption}*", ""]
    lines += ["", "## Environment", "", "| key | value |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in env.items()]
    return "\n".join(lines) + "\n"


def _md_inline(text: str) -> str:
    """Tiny Markdown subset for section texts: paragraphs, `code` and **bold**."""
    import re

    out = []
    for para in [p.strip() for p in text.strip().split("\n\n") if p.strip()]:
        h = html.escape(para)
        h = re.sub(r"`([^`]+)`", r"<code>\1</code>", h)
        h = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", h)
        if all(line.lstrip().startswith("- ") for line in para.splitlines()):
            items = "".join(f"<li>{line.lstrip()[2:]}</li>" for line in h.splitlines())
            out.append(f"<ul>{items}</ul>")
        else:
            out.append(f"<p>{h}</p>")
    return "\n".join(out)


def render_html(results: Sequence[SectionResult], env: dict[str, Any], out: Path) -> str:
    """The report as one self-contained HTML page (figures embedded as base64 PNG)."""
    rows_html = []
    for res in results:
        for r in res.rows:
            cls = "pass" if r.passed else "fail"
            rows_html.append(
                f"<tr class='{cls}'><td>{html.escape(r.section)}</td><td>{html.escape(r.where)}"
                f"</td><td>{html.escape(r.item)}</td><td>{html.escape(r.paper)}</td>"
                f"<td>{html.escape(r.computed)}</td><td>{html.escape(r.tolerance)}</td>"
                f"<td>{_gap(r.gap)}</td><td class='status'>{_status(r.passed)}</td></tr>"
            )
    sections_html = []
    for res in results:
        figs = []
        for f in res.figures:
            data = base64.b64encode((out / f.png).read_bytes()).decode("ascii")
            figs.append(
                f"<figure><img alt='{html.escape(f.caption)}' src='data:image/png;base64,{data}'>"
                f"<figcaption>{html.escape(f.caption)}</figcaption></figure>"
            )
        sections_html.append(
            f"<section id='sec-{html.escape(res.section)}'><h2>{html.escape(res.section)}: "
            f"{html.escape(res.title)}</h2>{_md_inline(res.text)}{''.join(figs)}</section>"
        )
    env_html = "".join(
        f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>"
        for k, v in env.items()
    )
    n_fail = sum(1 for res in results for r in res.rows if not r.passed)
    n_rows = sum(len(res.rows) for res in results)
    verdict = (f"All {n_rows} results reproduced." if n_fail == 0
               else f"{n_fail} of {n_rows} results do NOT match.")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>ftdesign: reproduction of Xie &amp; Maciejewski 2018</title>
<style>
body {{ font-family: system-ui, -apple-system, "Segoe UI", sans-serif; max-width: 1100px;
       margin: 2em auto; padding: 0 1em; color: #222; line-height: 1.45; }}
table {{ border-collapse: collapse; width: 100%; font-size: 0.9em; margin: 1em 0; }}
th, td {{ border: 1px solid #ccc; padding: 4px 6px; text-align: left; vertical-align: top; }}
thead th {{ background: #f0f0f0; }}
tr.pass td.status {{ color: #11772d; font-weight: bold; }}
tr.fail td {{ background: #fde8e8; }}
tr.fail td.status {{ color: #b00020; font-weight: bold; }}
figure {{ margin: 1.5em 0; }} figure img {{ max-width: 100%; border: 1px solid #eee; }}
figcaption {{ font-size: 0.9em; color: #555; }}
code {{ background: #f5f5f5; padding: 0 3px; }}
.verdict {{ font-size: 1.1em; font-weight: bold; }}
</style></head><body>
<h1>Reproduction of Xie &amp; Maciejewski (2018)</h1>
<p>B. Xie and A. A. Maciejewski, "Kinematic Design of Optimally Fault Tolerant Robots for
Different Joint Failure Probabilities", IEEE Robotics and Automation Letters 3(2), 2018.
Generated by ftdesign {html.escape(str(env.get('ftdesign')))}.</p>
<p class="verdict">{verdict}</p>
<h2>Summary</h2>
<table id="summary"><thead><tr><th>section</th><th>where</th><th>item</th><th>paper</th>
<th>ftdesign</th><th>tolerance</th><th>gap</th><th>status</th></tr></thead>
<tbody>{''.join(rows_html)}</tbody></table>
{''.join(sections_html)}
<h2>Environment</h2><table id="environment">{env_html}</table>
</body></html>
"""
