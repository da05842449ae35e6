"""``ftdesign reproduce``: every published result of the paper, with figures."""

from __future__ import annotations

import shlex
import time
from collections.abc import Callable
from typing import Any

import click

from ._common import UsageFailure, emit_json
from ._options import OutputPath


def _command_line(out_dir: str, mode: str, only: tuple[str, ...], seed: int) -> str:
    args = ["ftdesign", "reproduce", "--out", out_dir]
    if mode != "default":
        args.append(f"--{mode}")
    for o in only:
        args += ["--only", o]
    args += ["--seed", str(seed)]
    return shlex.join(args)


class _SectionLog:
    """Per-section progress: a rich bar per section on a terminal, one line otherwise."""

    def __init__(self, bar: Any | None):
        self.bar = bar
        self.tasks: dict[str, Any] = {}

    def start(self, sid: str, i: int, count: int) -> Callable[[int, int], None]:
        label = f"[{i + 1}/{count}] section {sid}"
        if self.bar is None:
            click.echo(f"{label} ...", err=True)
            return lambda done, total: None
        task = self.bar.add_task(label, total=None)
        self.tasks[sid] = task
        return lambda done, total: self.bar.update(task, completed=done, total=total)

    def done(self, res: Any, i: int, count: int) -> None:
        n_pass = sum(r.passed for r in res.rows)
        verdict = "ok" if n_pass == len(res.rows) else "FAIL"
        text = (f"[{i + 1}/{count}] section {res.section}: {n_pass}/{len(res.rows)} rows "
                f"pass in {res.seconds:.1f} s ({verdict})")
        if res.skipped:
            text = f"[{i + 1}/{count}] section {res.section}: skipped: {res.skipped}"
        if self.bar is None:
            click.echo(text, err=True)
            return
        task = self.tasks[res.section]
        total = self.bar.tasks[task].total or 1
        self.bar.update(task, completed=total, total=total, description=text)


@click.command("reproduce")
@click.option("--out", "out_dir", type=OutputPath(folder=True), default="reproduce-out",
              show_default=True, metavar="DIR",
              help="Folder for report.html, report.md, results.json, figures.")
@click.option("--quick", is_flag=True, help="Coarse resolutions, for CI.")
@click.option("--full", is_flag=True, help="The paper's exact resolutions (slow).")
@click.option("--only", multiple=True, metavar="SECTION",
              help="Run only this section (e.g. III.C, or III for all of III); repeatable.")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seed of random choices.")
@click.option("--json", "as_json", is_flag=True, help="Print results.json on stdout.")
def reproduce(out_dir: str, quick: bool, full: bool, only: tuple[str, ...], seed: int,
              as_json: bool) -> None:
    """Reproduce the paper's results: writes DIR/report.html (self-contained),
    DIR/report.md, DIR/results.json and the figures as PNG and SVG. Without --quick or
    --full the default resolutions take a few minutes on a 2-core machine.

    Exits with code 0 when every result that ran matches, 1 if a result does not match
    or a published result is missing, 2 for a usage error. A section that needs an
    optional extra which is not installed is skipped and says so ("skipped: needs `pip
    install ftdesign[EXTRA]`"); a skip is never a mismatch and leaves the exit code at 0
    (pip install "ftdesign[reproduce]" brings every extra the report uses)."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ..report import build_report

    if quick and full:
        raise UsageFailure("--quick and --full exclude each other; give at most one")
    mode = "quick" if quick else "full" if full else "default"
    command = _command_line(out_dir, mode, only, seed)
    t0 = time.perf_counter()
    err = Console(stderr=True)
    if err.is_terminal:
        with Progress(TextColumn("{task.description:<34}"), BarColumn(), MofNCompleteColumn(),
                      TimeElapsedColumn(), console=err) as bar:
            log = _SectionLog(bar)
            doc = build_report(out_dir, mode=mode, seed=seed, only=list(only) or None,
                               section_progress=log.start, section_done=log.done,
                               command=command)
    else:
        log = _SectionLog(None)
        doc = build_report(out_dir, mode=mode, seed=seed, only=list(only) or None,
                           section_progress=log.start, section_done=log.done,
                           command=command)
    if as_json:
        emit_json(doc)
    else:
        _echo_summary(doc, out_dir, time.perf_counter() - t0)
    if not doc["passed"]:
        raise click.exceptions.Exit(1)


def _echo_summary(doc: dict[str, Any], out_dir: str, seconds: float) -> None:
    rows = doc["rows"]
    failed = [r for r in rows if not r["passed"]]
    scope = [e for e in doc["coverage"] if e["status"] != "not run"]
    covered = sum(e["status"] == "pass" for e in scope)
    skipped = [s for s in doc["sections"] if s["skipped"]]
    n_skipped = f", {len(skipped)} section(s) skipped" if skipped else ""
    click.echo(f"{len(rows) - len(failed)}/{len(rows)} results reproduced, {covered}/"
               f"{len(scope)} published results and figures covered{n_skipped}, in "
               f"{seconds:.1f} s; report: {out_dir}/report.html")
    for s in skipped:
        click.echo(f"  SKIPPED {s['section']} ({s['title']}): skipped: {s['skipped']}")
    for r in failed:
        gap = "n/a" if r["gap"] is None else f"{r['gap']:.3g}"
        click.echo(f"  FAIL {r['section']} {r['where']}: {r['item']}: paper {r['paper']}, "
                   f"ftdesign {r['computed']} (gap {gap}, tolerance {r['tolerance']})")
    for e in scope:
        if not e["ok"]:
            click.echo(f"  {e['status'].upper()} {e['kind']} {e['where']}: {e['description']}")
