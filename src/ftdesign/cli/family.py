"""``ftdesign family``: the optimal family of a design, characterized globally and ranked."""

from __future__ import annotations

from typing import Any

import click

from ._common import UsageFailure, console, document, emit_json, progress_bar
from ._options import OutputPath, VariadicOption, floats, ints


@click.command("family")
@click.argument("design_file", metavar="DESIGN.json", type=click.Path(dir_okay=False))
@click.option("--link-radius", type=float, default=0.02, show_default=True,
              help="Capsule radius of the links for self-collision, in the units of "
                   "--total-length.")
@click.option("--total-length", type=float, default=1.0, show_default=True,
              help="Every member is scaled to this total link length before it is measured.")
@click.option("--joint-limits", cls=VariadicOption,
              help="Physical joint ranges LO1 HI1 ... LOn HIn in degrees, the same for every "
                   "member (default: unlimited); the measures are also given without them.")
@click.option("--probabilities", cls=VariadicOption,
              help="Failure probabilities of the design's joints P1 ... Pn; they travel with "
                   "the joints through the family (default: the document's, or equal).")
@click.option("--members", cls=VariadicOption,
              help="Characterize only these members (numbers from 1, in enumeration order); "
                   "the counts still describe the whole family.")
@click.option("--preset", type=click.Choice(["quick", "default", "full"]), default="default",
              show_default=True, help="Resolutions and search effort.")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seed of every random choice.")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Local worker processes, one member each (default: all cores).")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="dask.distributed scheduler address; members run on its workers.")
@click.option("--out", "out_file", type=OutputPath(), help="Write the JSON document here.")
@click.option("--plot", "plot_dir", type=OutputPath(folder=True),
              help="Write the Pareto plot, the top members and each member's FTW here (PNG).")
@click.option("--html", "html_file", type=OutputPath(),
              help="Write an interactive 3-D page of the members (a selector switches "
                   "between them; it opens on the recommended one), each at its design "
                   "configuration with W(A) of its best-R limits as a cloud coloured by rho.")
@click.option("--json", "as_json", is_flag=True, help="Print the JSON document on stdout.")
def family(design_file: str, link_radius: float, total_length: float, joint_limits,
           probabilities, members, preset: str, seed: int, workers: int | None,
           scheduler: str | None, out_file: str | None, plot_dir: str | None, html_file: str | None,
           as_json: bool) -> None:
    """Characterize the optimal family of DESIGN.json (a 'ftdesign design --json' document,
    planar, positioning or spatial; or a 'ftdesign sweep --json' document, whose family is
    the level set of its best objective): every distinct member under column sign flips
    and joint orders, measured as a whole robot at one total length (workspace,
    failure-tolerant workspace and R with optimized artificial limits, F over the
    workspace, self-collision of capsule links, joint limits), then ranked."""

    from ..executor import make_executor
    from ..family.characterize import FamilySettings
    from ..family.study import family_from_document, study_family
    from ..outputs import write_json_or_keep

    if workers is not None and scheduler is not None:
        raise UsageFailure("give either --workers or --scheduler, not both")
    doc_in = _read(design_file)
    probs = floats(probabilities, "--probabilities")
    if probs is not None:
        from ..checks import check_probabilities

        n = (len(doc_in["designs"][0]["link_lengths"]) if "designs" in doc_in
             else len(doc_in["dh"]))
        if len(probs) != n:
            raise UsageFailure(f"--probabilities needs one value per joint of the design "
                               f"({n}), got {len(probs)}")
        check_probabilities(probs, n, "--probabilities")
    fam, p = family_from_document(doc_in, probs)
    chosen = ints(members, "--members")
    if chosen is not None:
        bad = [k for k in chosen if not 1 <= k <= len(fam.members)]
        if bad or not chosen:
            raise UsageFailure(f"--members must be numbers from 1 to {len(fam.members)} (the "
                               f"family has {len(fam.members)} members), got "
                               f"{' '.join(str(k) for k in bad)}")
        fam = fam.select(chosen, first=1, name="--members")
    limits = _limits(joint_limits, fam.n)
    settings = FamilySettings.preset(preset, total_length=total_length,
                                     link_radius=link_radius, joint_limits=limits, seed=seed)
    if workers is None and scheduler is None:
        workers = min(len(fam.members), _cores())
    with make_executor(workers, scheduler) as executor, progress_bar("family") as progress:
        study = study_family(fam, p, settings=settings, executor=executor, progress=progress)
    doc = document("family", study.to_dict(), {"input": str(design_file), "figures": None})
    if html_file is not None:
        doc["html"] = _page(study, html_file)
    if out_file is not None:
        write_json_or_keep(out_file, doc, "--out", "family")
    if plot_dir is not None:
        doc["figures"] = _plots(study, plot_dir)
        if out_file is not None:
            write_json_or_keep(out_file, doc, "--out", "family")
    if as_json:
        emit_json(doc)
        return
    _summary(study, doc)


def _cores() -> int:
    from ..executor import default_workers

    return default_workers()


def _read(path: str) -> dict[str, Any]:
    import json

    from ..interop.matrix import check_input_file

    p = check_input_file(path)
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise UsageFailure(f"{path}: not a JSON document ({exc})") from None
    if not isinstance(doc, dict) or not ({"robot", "dh"} <= set(doc) or "designs" in doc):
        raise UsageFailure(f"{path}: expected the JSON document of 'ftdesign design' (with "
                           "'robot' and 'dh') or of 'ftdesign sweep' (with 'designs')")
    if "designs" not in doc:  # a design: its parts must agree, as on every route
        from ..interop.arm import check_design_document

        try:
            check_design_document(doc, str(path))
        except ValueError as exc:
            raise UsageFailure(str(exc)) from None
    return doc


def _limits(values: Any, n: int) -> tuple[tuple[float, float], ...] | None:
    """--joint-limits in degrees (the members' joints are revolute), checked, in radians."""
    from ..interop.arm import check_user_limits

    try:
        limits = check_user_limits(floats(values, "--joint-limits"), ("revolute",) * n)
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None
    return None if limits is None else tuple((float(lo), float(hi)) for lo, hi in limits)


def _plots(study, plot_dir: str) -> list[str]:
    from pathlib import Path

    from ..plotting.family import family_figures
    from ..plotting.save import save_figure

    out = Path(plot_dir)
    return [str(save_figure(fig, out / f"{name}.png"))
            for name, fig in family_figures(study).items()]


def _page(study, path: str) -> str:
    """Write the --html page: every member in rank order, opening on the recommended one."""
    from ..viewer import write_workspaces_html

    rows = sorted(study.ranking.rows, key=lambda r: r.rank)
    arms, titles = [], []
    for r in rows:
        m = study.measures[r.member]
        best = r.member == study.ranking.recommended
        R = r.values["expected_tolerant_area"]  # what the ranking sorts by
        arms.append((f"{r.rank}. {m.label} (R = {R:.4g}{', recommended' if best else ''})",
                     m.design, m.expected.workspace))
        titles.append(f"{'recommended member' if best else f'member ranked {r.rank}'} "
                      f"{m.label}: failure-tolerant workspace (best R)")
    initial = next(k for k, r in enumerate(rows) if r.member == study.ranking.recommended)
    return str(write_workspaces_html(path, arms, initial=initial, titles=titles))


def _summary(study, doc: dict) -> None:
    from rich.table import Table

    out = console()
    fam = study.family
    out.print(f"{fam.kind} family ({fam.source}) of {fam.n} joints: {len(fam)} distinct "
              f"member(s) at total length {study.settings.total_length:g}, link radius "
              f"{study.settings.link_radius:g}; {doc['seconds']:.1f} s")
    out.print(fam.explanation)
    table = Table(title="members by R (expected failure-tolerant area)")
    for col in ("rank", "member", "R", "R ban", "FTW", "W", "free", "F mean", "F p10",
                "Pareto"):
        table.add_column(col, justify="left" if col == "member" else "right")
    for r in study.ranking.rows:
        v = r.values
        table.add_row(str(r.rank), r.label, f"{v['expected_tolerant_area']:.4g}",
                      f"{v['expected_tolerant_area_collision_free']:.4g}",
                      f"{v['ftw_area']:.4g}", f"{v['pre_failure_area']:.4g}",
                      f"{v['collision_free_fraction']:.3f}",
                      f"{v['fault_tolerance_mean']:.4g}", f"{v['fault_tolerance_p10']:.4g}",
                      "yes" if r.pareto else "")
    out.print(table)
    out.print(f"recommended: {study.ranking.reason}")
    if doc.get("figures"):
        out.print("figures: " + ", ".join(doc["figures"]))
    if doc.get("html"):
        out.print(f"3-D page: {doc['html']}", markup=False)
