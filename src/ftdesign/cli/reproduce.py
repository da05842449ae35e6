"""``ftdesign reproduce``: every published result of the paper, with figures."""

from __future__ import annotations

import sys
import time

import click

from ._common import emit_json


@click.command("reproduce")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default="reproduce-out",
              show_default=True, help="Folder for report.html, report.md, results.json, figures.")
@click.option("--quick", "mode", flag_value="quick", help="Coarse resolutions, for CI.")
@click.option("--full", "mode", flag_value="full", help="The paper's exact resolutions.")
@click.option("--only", multiple=True, metavar="SECTION",
              help="Run only this section (e.g. III.C, or III for all of III); repeatable.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of random choices.")
@click.option("--json", "as_json", is_flag=True, help="Print results.json on stdout.")
def reproduce(out_dir: str, mode: str | None, only: tuple[str, ...], seed: int,
              as_json: bool) -> None:
    """Reproduce the paper's results: writes DIR/report.html (self-contained),
    DIR/report.md, DIR/results.json and the figures as PNG and SVG. Exits with code 1 if
    any result does not match."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ..report import build_report

    mode = mode or "default"
    err = Console(stderr=True)
    t0 = time.perf_counter()
    with Progress(TextColumn("{task.description:<28}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=err, disable=not sys.stderr.isatty()) as bar:
        tasks: dict[str, int] = {}

        def section_progress(sid: str, i: int, count: int):
            tasks[sid] = bar.add_task(f"[{i + 1}/{count}] section {sid}", total=None)

            def cb(done: int, total: int) -> None:
                bar.update(tasks[sid], completed=done, total=total)

            return cb

        doc = build_report(out_dir, mode=mode, seed=seed, only=list(only) or None,
                           section_progress=section_progress)
    if as_json:
        emit_json(doc)
    else:
        rows = doc["rows"]
        failed = [r for r in rows if not r["passed"]]
        click.echo(f"{len(rows) - len(failed)}/{len(rows)} results reproduced "
                   f"in {time.perf_counter() - t0:.1f} s; report: {out_dir}/report.html")
        for r in failed:
            click.echo(f"  FAIL {r['section']} {r['where']}: {r['item']}: paper {r['paper']}, "
                       f"ftdesign {r['computed']} (gap {r['gap']}, tolerance {r['tolerance']})")
    if not doc["passed"]:
        sys.exit(1)
