"""Run the report sections and write report.md, report.html and results.json.

The builder only assembles: each section builds its rows and figures from library calls
and plotting functions. A section that raises does not stop the report; it shows as one
failing row with its traceback. A section whose optional extra (its ``EXTRAS``) is not
installed does not run; it shows as "skipped: needs `pip install ftdesign[EXTRA]`", with
no rows, and is never counted as a mismatch.
"""

from __future__ import annotations

import importlib
import importlib.util
import math
import os
import pkgutil
import platform
import re
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import asdict, replace
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from types import ModuleType
from typing import Any

from ..outputs import write_json_atomic, write_text_atomic
from ..schemas import schema_id
from .core import FigureRef, Mode, Report, ReportContext, ResultRow, SectionResult
from .coverage import PAPER_FIGURES, PUBLISHED_RESULTS, coverage, section_matches
from .render_html import render_html
from .render_md import render_markdown

__all__ = [
    "discover_sections",
    "select_sections",
    "run_sections",
    "missing_extras",
    "skip_reason",
    "build_report",
    "render_markdown",
    "render_html",
    "MODES",
]

#: The report modes: ``quick`` (CI), ``default`` (the README's command, under 2 minutes)
#: and ``full`` (the paper's resolutions).
MODES: tuple[str, ...] = ("quick", "default", "full")

#: Packages whose versions the environment table lists (when installed).
ENVIRONMENT_PACKAGES = (
    "ftdesign", "numpy", "scipy", "matplotlib", "click", "rich",
    "roboticstoolbox-python", "spatialmath-python", "pin", "dask", "numba",
)

#: A passing row's gap may exceed its stated absolute tolerance by this relative slack
#: (the rounding of the comparison itself) before the builder flags the verdict.
RTOL_VERDICT = 1e-9

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

_ABS_TOLERANCE = re.compile(r"^\s*abs\s+([0-9.eE+-]+)\s*$")

SectionProgress = Callable[[str, int, int], Callable[[int, int], None]]
SectionDone = Callable[[SectionResult, int, int], None]


def discover_sections() -> list[ModuleType]:
    """Section modules of :mod:`ftdesign.report.sections`, in paper order.

    A module counts when it defines ``SECTION_ID`` and ``run``; it is sorted by ``ORDER``.
    """
    from . import sections

    mods = []
    for info in pkgutil.iter_modules(sections.__path__):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{sections.__name__}.{info.name}")
        if hasattr(mod, "SECTION_ID") and hasattr(mod, "run"):
            mods.append(mod)
    return sorted(mods, key=lambda m: (getattr(m, "ORDER", 1000), m.SECTION_ID))


def select_sections(mods: Sequence[ModuleType], only: Sequence[str] | None) -> list[ModuleType]:
    """Sections whose id equals, contains or is contained in one of ``only``.

    ``III`` selects every section of III; ``III.B.1`` selects the module ``III.B``. All
    sections when ``only`` is empty.

    Raises
    ------
    ValueError
        If an entry of ``only`` is neither a known section or subsection (of a section
        module, a published result or a figure) nor a prefix of one.
    """
    if not only:
        return list(mods)
    ids = [m.SECTION_ID for m in mods]
    chosen = [m for m in mods if any(section_matches(m.SECTION_ID, o) for o in only)]
    # a selector names a known section or subsection (of a module, a published result or
    # a figure), or a prefix of one: "III.B.1" and "III" pass, "IV.Z" and "III.A.9" do not
    known = set(ids) | {r.section for r in PUBLISHED_RESULTS} | {f.section for f in
                                                                  PAPER_FIGURES}
    unknown = [o for o in only if not any(k == o or k.startswith(o + ".") for k in known)]
    if unknown:
        raise ValueError(f"--only must name report sections ({', '.join(ids)}), got "
                         f"{', '.join(unknown)}")
    return chosen


def missing_extras(mod: ModuleType) -> list[str]:
    """The optional extras a section module needs that are not installed, sorted.

    A section declares ``EXTRAS``, a mapping from an extra of ftdesign (``"urdf"``) to
    the top-level modules it brings that the section imports (``("pinocchio", "coal")``);
    an extra is missing when one of its modules cannot be found.

    Examples
    --------
    >>> import types
    >>> mod = types.ModuleType("s")
    >>> mod.EXTRAS = {"x": ("no_such_module_here",), "y": ("json",)}
    >>> missing_extras(mod)
    ['x']
    """
    extras = getattr(mod, "EXTRAS", {})
    return sorted(extra for extra, modules in extras.items()
                  if any(importlib.util.find_spec(m) is None for m in modules))


def skip_reason(extras: Sequence[str]) -> str:
    """What a section skipped for missing ``extras`` says: ``needs `pip install ...```.

    Examples
    --------
    >>> skip_reason(["urdf"])
    'needs `pip install ftdesign[urdf]`'
    """
    return f"needs `pip install ftdesign[{','.join(extras)}]`"


def _skipped(mod: ModuleType, extras: Sequence[str]) -> SectionResult:
    sid = str(mod.SECTION_ID)
    needed = ", ".join(m for e in extras for m in getattr(mod, "EXTRAS", {})[e])
    reason = skip_reason(extras)
    text = (f"**skipped: {reason}.** This section needs {needed}, which are not installed; "
            f"it did not run, and nothing in it counts as a mismatch. Install the extra "
            f"and run the report again to see it.")
    return SectionResult(sid, str(getattr(mod, "TITLE", sid)), text=text, skipped=reason)


def _crashed(mod: ModuleType, exc: BaseException) -> SectionResult:
    sid = str(mod.SECTION_ID)
    msg = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
    row = ResultRow(sid, "(whole section)", "section runs to completion", "runs",
                    f"raised {msg}", "no exception", False, None)
    tb = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return SectionResult(sid, str(getattr(mod, "TITLE", sid)), rows=[row], error=tb)


def _inconsistent(res: SectionResult) -> list[ResultRow]:
    """Failing rows for rows that passed although their gap exceeds their tolerance."""
    out = []
    for r in res.rows:
        if not r.passed:
            continue
        m = _ABS_TOLERANCE.match(r.tolerance)
        bad_gap = r.gap is not None and not math.isfinite(r.gap)
        if m and r.gap is not None and math.isfinite(r.gap):
            tol = float(m.group(1))
            bad_gap = r.gap > tol * (1 + RTOL_VERDICT)
        if bad_gap:
            out.append(ResultRow(r.section, r.where, f"verdict of '{r.item}'",
                                 f"gap <= {r.tolerance}", f"passed with gap {r.gap:.3g}",
                                 r.tolerance, False, r.gap))
    return out


def _check_result(mod: ModuleType, res: Any) -> SectionResult:
    if not isinstance(res, SectionResult):
        raise TypeError(f"section {mod.SECTION_ID} run() must return a SectionResult, got "
                        f"{type(res).__name__}")
    bad = [type(r).__name__ for r in res.rows if not isinstance(r, ResultRow)]
    if bad:
        raise TypeError(f"section {mod.SECTION_ID} rows must be ResultRow, got {bad}")
    return res


def _file_problems(fig: FigureRef, out_dir: Path) -> list[str]:
    png, svg = out_dir / fig.png, out_dir / fig.svg
    problems = []
    if not png.is_file() or png.read_bytes()[:8] != PNG_SIGNATURE:
        problems.append(f"PNG file {fig.png} is missing or not a PNG")
    if not svg.is_file():
        problems.append(f"SVG file {fig.svg} is missing")
    return problems


def _check_figures(res: SectionResult, out_dir: Path) -> None:
    """Append a warning to every figure whose files are missing (such a figure covers
    nothing in the coverage table)."""
    for k, fig in enumerate(res.figures):
        problems = _file_problems(fig, out_dir)
        if problems:
            res.figures[k] = replace(fig, warnings=tuple(fig.warnings) + tuple(problems))


def run_sections(
    mods: Sequence[ModuleType],
    out_dir: Path,
    *,
    mode: Mode,
    seed: int,
    section_progress: SectionProgress | None = None,
    section_done: SectionDone | None = None,
) -> list[SectionResult]:
    """Run each section module, timing it and turning an exception into a failing row; a
    section whose extras are missing (:func:`missing_extras`) is skipped instead."""
    results: list[SectionResult] = []
    seen: set[str] = set()
    for i, mod in enumerate(mods):
        ctx = ReportContext(out_dir=out_dir, mode=mode, seed=seed)
        if section_progress is not None:
            ctx.progress = section_progress(mod.SECTION_ID, i, len(mods))
        ts = time.perf_counter()
        extras = missing_extras(mod)
        try:
            res = _skipped(mod, extras) if extras else _check_result(mod, mod.run(ctx))
        except Exception as exc:  # shown as a failing row with its traceback
            res = _crashed(mod, exc)
        res.seconds = time.perf_counter() - ts
        res.rows.extend(_inconsistent(res))
        if mod.SECTION_ID in seen:
            res.rows.append(ResultRow(str(mod.SECTION_ID), "(whole section)",
                                      f"section id unique ({mod.__name__})", "unique",
                                      "used by an earlier section too", "unique", False))
        seen.add(mod.SECTION_ID)
        _check_figures(res, out_dir)
        results.append(res)
        if section_done is not None:
            section_done(res, i, len(mods))
    return results


def _versions() -> dict[str, str]:
    out = {}
    for name in ENVIRONMENT_PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _environment(mode: Mode, seed: int, seconds: float, only: Sequence[str] | None,
                 command: str | None, results: Sequence[SectionResult]) -> dict[str, Any]:
    env: dict[str, Any] = {
        "command": command or "",
        "mode": mode,
        "seed": seed,
        "only": ", ".join(only) if only else "all sections",
        "run time (s)": round(seconds, 2),
        "section run times (s)": {r.section: round(r.seconds, 2) for r in results},
        "date (UTC)": datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S"),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "cpu count": os.cpu_count(),
    }
    env.update(_versions())
    return env


def build_report(
    out_dir: str | Path,
    *,
    mode: Mode = "default",
    seed: int = 0,
    only: Sequence[str] | None = None,
    section_progress: SectionProgress | None = None,
    section_done: SectionDone | None = None,
    command: str | None = None,
) -> dict[str, Any]:
    """Run the selected sections and write the report files.

    Writes ``report.html`` (self-contained, figures embedded), ``report.md``,
    ``results.json`` and, through the sections, ``figures/*.png`` and ``figures/*.svg``.

    Parameters
    ----------
    out_dir : path-like
        Output folder (created).
    mode : {"quick", "default", "full"}
    seed : int
        Seed handed to every section.
    only : sequence of str, optional
        Section ids (or prefixes such as ``"III"``) to run.
    section_progress : callable, optional
        ``section_progress(section_id, index, count)`` returns the ``progress(done,
        total)`` callback handed to that section.
    section_done : callable, optional
        ``section_done(result, index, count)`` is called after each section.
    command : str, optional
        The command line, recorded in the environment table.

    Returns
    -------
    dict
        The ``results.json`` document (schema ``ftdesign/reproduce/2``): ``schema``,
        ``passed``, ``rows``, ``coverage``, ``sections`` and ``environment``. ``passed``
        is false when a row fails or a published result of the selected sections is
        missing; a section skipped for a missing extra (its ``skipped`` says which) does
        not make it false.

    Raises
    ------
    ValueError
        For an unknown mode or an ``only`` entry that names no section.
    TypeError
        If ``seed`` is not an integer.
    """
    if mode not in MODES:
        raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    only = [str(o) for o in only] if only else None
    mods = select_sections(discover_sections(), only)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = run_sections(mods, out, mode=mode, seed=seed, section_progress=section_progress,
                           section_done=section_done)
    env = _environment(mode, seed, time.perf_counter() - t0, only, command, results)
    rows = [r for res in results for r in res.rows]
    figures = [f for res in results for f in res.figures if not _file_problems(f, out)]
    skipped = {k: f"{res.section}: {v}" for res in results
               for k, v in res.figures_skipped.items()}
    sections_skipped = {res.section: res.skipped for res in results if res.skipped}
    report = Report(tuple(results), tuple(coverage(rows, figures, only=only, skipped=skipped,
                                                   mode=mode,
                                                   sections_skipped=sections_skipped)), env)
    doc = {
        "schema": schema_id("reproduce"),
        "passed": report.passed,
        "rows": [asdict(r) for r in rows],
        "coverage": [{**asdict(e), "ok": e.ok} for e in report.coverage],
        "sections": [
            {
                "section": res.section,
                "title": res.title,
                "seconds": round(res.seconds, 3),
                "parameters": res.parameters,
                "figures": [asdict(f) for f in res.figures],
                "rows": len(res.rows),
                "error": res.error,
                "figures_skipped": res.figures_skipped,
                "skipped": res.skipped or None,
            }
            for res in results
        ],
        "environment": env,
    }
    write_json_atomic(out / "results.json", doc)
    write_text_atomic(out / "report.md", render_markdown(report))
    write_text_atomic(out / "report.html", render_html(report, out))
    return doc
