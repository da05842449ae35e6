"""``ftdesign sweep``: the Section IV design sweep over link lengths."""

from __future__ import annotations

import click

from ._common import UsageFailure, console, document, emit_json, progress_bar
from ._options import OutputPath, VariadicOption, floats


@click.command("sweep")
@click.option("--robot", type=click.Choice(["planar"]), default="planar", show_default=True,
              help="Robot family (planar nR positioning arms).")
@click.option("--joints", type=int, default=3, show_default=True,
              help="Number of joints n (3 as in the paper; 4 supported).")
@click.option("--step", type=float, default=0.02, show_default=True,
              help="Link-length grid increment; lengths sum to one.")
@click.option("--points", type=int, default=5000, show_default=True,
              help="Workspace points per design.")
@click.option("--manifold-samples", type=int, default=360, show_default=True,
              help="Samples per turn of each self-motion parameter (360 = 1 degree).")
@click.option("--any-location", is_flag=True,
              help="Let each case use its own end-effector location (default: all cases at "
                   "the same location, as in Fig. 4).")
@click.option("--joint-limits", cls=VariadicOption,
              help="Joint limits LO1 HI1 ... LOn HIn in degrees (beyond the paper).")
@click.option("--probabilities", cls=VariadicOption,
              help="Failure-probability cases, n values per case, cases one after another "
                   "(default: eq. (30): all equal, then joint 1, ..., joint n).")
@click.option("--case-weights", cls=VariadicOption,
              help="Weight of each case in the objective (default: all one).")
@click.option("--sampling", type=click.Choice(["sunflower", "random"]), default="sunflower",
              show_default=True, help="Workspace sampling (uniform by area).")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seed of the random workspace sampling.")
@click.option("--workers", type=int, default=None,
              help="Local worker processes (default: all cores; 1 = in this process).")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="dask.distributed scheduler address; chunks run on its workers.")
@click.option("--checkpoint", "checkpoint_dir", type=OutputPath(folder=True),
              help="Folder for completed chunks; a rerun resumes from it.")
@click.option("--restart", is_flag=True,
              help="Discard the chunks in --checkpoint and compute everything again.")
@click.option("--chunk-size", type=int, default=16, show_default=True,
              help="Designs per chunk (unit of work and of checkpointing).")
@click.option("--backend", type=click.Choice(["auto", "numba", "numpy"]), default="auto",
              show_default=True, help="Kernel: compiled (numba) or numpy; same answer.")
@click.option("--out", "out_file", type=OutputPath(),
              help="Write the JSON document to this file.")
@click.option("--plot", "plot_dir", type=OutputPath(folder=True),
              help="Write heat maps and the best design's configurations here (PNG).")
@click.option("--json", "as_json", is_flag=True, help="Print the JSON document on stdout.")
def sweep(robot: str, joints: int, step: float, points: int, manifold_samples: int,
          any_location: bool, joint_limits, probabilities, case_weights, sampling: str,
          seed: int, workers: int | None, scheduler: str | None, checkpoint_dir: str | None,
          restart: bool, chunk_size: int, backend: str, out_file: str | None,
          plot_dir: str | None, as_json: bool) -> None:
    """Design sweep of Section IV: evaluate every link-length design on a grid for several
    failure-probability cases (eq. 30), sampling the workspace and every self-motion
    manifold, and report each design's objective, components and configurations."""

    from ..executor import make_executor
    from ..outputs import keep_result, write_json_or_keep
    from ..sweep.engine import SweepSpec, run_sweep

    if workers is not None and scheduler is not None:
        raise UsageFailure("give either --workers or --scheduler, not both")
    if restart and checkpoint_dir is None:
        raise UsageFailure("--restart goes with --checkpoint DIR")
    if sampling != "random" and _typed("seed"):
        raise UsageFailure("--seed seeds --sampling random; the sunflower sampling has no "
                           "random numbers")
    limits = None
    typed_limits = floats(joint_limits, "--joint-limits")
    if typed_limits is not None:  # interop (xml, urllib, ...) is imported only then
        from ..interop.arm import check_user_limits

        try:  # planar revolute joints: degrees, joints numbered from 1 in messages
            checked = check_user_limits(typed_limits, ("revolute",) * joints)
        except ValueError as exc:
            raise UsageFailure(str(exc)) from None
        if checked is not None:
            limits = tuple((float(lo), float(hi)) for lo, hi in checked)
    probs = floats(probabilities, "--probabilities")
    if probs is not None:
        if len(probs) % joints:
            raise UsageFailure(f"--probabilities needs {joints} values per case, got "
                               f"{len(probs)} values")
        probs = tuple(tuple(probs[i:i + joints]) for i in range(0, len(probs), joints))
    weights = floats(case_weights, "--case-weights")
    spec = SweepSpec(
        n=joints, step=step, points=points, manifold_samples=manifold_samples,
        sampling=sampling, seed=seed, probabilities=probs,
        case_weights=None if weights is None else tuple(weights), joint_limits=limits,
        chunk_size=chunk_size, backend=backend,
    )
    variant = "any" if any_location else "same"
    with make_executor(workers, scheduler) as executor, progress_bar("sweep") as progress:
        result = run_sweep(spec, executor=executor, checkpoint=checkpoint_dir,
                           progress=progress, variant=variant, restart=restart)
    doc = document("sweep", result.to_dict())
    doc["parameters"]["scheduler"] = scheduler
    if out_file is not None:  # if it cannot be written now, the result is kept elsewhere
        write_json_or_keep(out_file, doc, "--out", "sweep")
    if plot_dir is not None:
        try:
            _plots(result, plot_dir)
        except (OSError, ValueError) as exc:
            if out_file is not None:  # the result is safe in --out
                raise
            kept = keep_result(doc, "sweep")
            where = f"the result was kept in {kept}" if kept else "the result is lost"
            raise UsageFailure(f"cannot write --plot {plot_dir} ({exc}); {where}") from None
    if as_json:
        emit_json(doc)
        return
    _summary(result, doc)


def _typed(name: str) -> bool:
    """Whether the user typed the option of parameter ``name`` (not its default)."""
    source = click.get_current_context().get_parameter_source(name)
    return source not in (click.core.ParameterSource.DEFAULT, None)


def _plots(result, plot_dir: str) -> None:
    from ..plotting.save import save_figures
    from ..plotting.sweep import component_maps_figure, configurations_figure, objective_figure

    figures = {"best_configurations": configurations_figure(result.best(), result.labels)}
    if result.parameters["joints"] == 3:  # heat maps over (l1, l2) need l3 = 1 - l1 - l2
        figures["objective"] = objective_figure(result)
        figures["components"] = component_maps_figure(result)
    save_figures(figures, plot_dir)


def _summary(result, doc: dict) -> None:
    from rich.table import Table

    out = console()
    p = doc["parameters"]
    out.print(f"{p['designs']} designs (step {p['step']}), {p['points']} workspace points, "
              f"{p['manifold_samples']} manifold samples per turn, variant "
              f"'{p['variant']}', backend {p['backend']}: {doc['seconds']:.1f} s")
    table = Table(title="best designs")
    table.add_column("link lengths")
    table.add_column("objective", justify="right")
    for label in doc["cases"]:
        table.add_column(label, justify="right")
    for i in result.ranking()[:8]:
        d = result.design(int(i))
        table.add_row(", ".join(f"{x:.2f}" for x in d.link_lengths), f"{d.objective:.5f}",
                      *[f"{c:.5f}" for c in d.components])
    out.print(table)
    unreached = result.unreached().size
    if unreached:
        out.print(f"{unreached} of {len(result)} designs reach no workspace point within the "
                  "joint limits (not ranked)")
    best = doc["best"]
    for label, q, loc in zip(doc["cases"], best["configurations"], best["locations"],
                             strict=True):
        out.print(f"  {label:>8}: theta = [{', '.join(f'{x:7.2f}' for x in q)}] deg at "
                  f"x = [{loc[0]:.4f}, {loc[1]:.4f}]")
