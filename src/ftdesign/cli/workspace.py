"""``ftdesign workspace``: the failure-tolerant workspace and the reliability map."""

from __future__ import annotations

from typing import Any

import click

from ._common import UsageFailure, check_figure_paths, console, document, emit_json, progress_bar
from ._options import OutputPath, VariadicOption, floats
from ._robot_input import arm_options
from ._workspace_options import DEFAULT_SEED, DEFAULT_STARTS, WorkspaceOptions

#: Default grid of planar arms (cells a side of the reach square; ftw's default too).
PLANAR_RESOLUTION = 256

#: Lattice points per edge of --require-box.
REQUIRE_BOX_POINTS = 5

#: The figures of --plot, by file stem (planar and spatial arms alike).
WORKSPACE_FIGURES = ("workspace_sets", "workspace_reliability")


@click.command("workspace")
@arm_options(dh_help="Spatial arm: a DH table (.json or .csv, as for 'analyze --dh').",
             design_help="The JSON document of 'ftdesign design' (planar, positioning or "
                         "spatial).",
             after_lock="After a lock the healthy joints use all of C.")
@click.option("--optimize-limits", is_flag=True,
              help="Choose A to maximize --objective (planar and spatial arms; seeded "
                   "multi-start, coarse to fine for a spatial arm).")
@click.option("--optimize-links", is_flag=True,
              help="With --optimize-limits: optimize the link lengths too, at the same total "
                   "length.")
@click.option("--objective", type=click.Choice(["expected", "ftw", "tasks"]), default=None,
              help="What --optimize-limits maximizes: R(A) (expected, the default), |FTW(A)| "
                   "(ftw) or P(X, A) with R as the tie-break (tasks, needs --tasks).")
@click.option("--probabilities", cls=VariadicOption,
              help="Joint failure probabilities P1 ... Pn (default: equal, or the design's).")
@click.option("--tasks", "tasks_file", type=click.Path(dir_okay=False),
              help="Task points X, one per row (x y, or x y z): .csv, .json or .npy; each "
                   "point is decided itself (planar: exactly; spatial: inverse kinematics).")
@click.option("--require", "require_file", type=click.Path(dir_okay=False),
              help="Spatial arms: required points, x y z per row (.csv, .json or .npy), "
                   "decided at every lock angle (margins cover the gaps); with "
                   "--optimize-limits, A is chosen to guarantee them.")
@click.option("--require-box", cls=VariadicOption,
              help="Spatial arms: a required box X0 X1 Y0 Y1 Z0 Z1 (metres), guaranteed at a "
                   f"lattice of {REQUIRE_BOX_POINTS} points per edge (the spacing is "
                   "reported).")
@click.option("--resolution", type=click.IntRange(min=2), default=None,
              help=f"Grid cells along the longest axis [default: {PLANAR_RESOLUTION} planar; "
                   "the spatial default otherwise].")
@click.option("--starts", type=click.IntRange(min=1), default=DEFAULT_STARTS, show_default=True,
              help="Independent starts of --optimize-limits.")
@click.option("--seed", type=click.IntRange(min=0), default=DEFAULT_SEED, show_default=True,
              help="Seed of the optimization (and of the spatial sampling).")
@click.option("--lock-samples", type=click.IntRange(min=2), default=None, metavar="N",
              help="Spatial arms: lock angles sampled per joint [default: the spatial "
                   "default]; counts 2^m + 1 nest, so a refinement keeps the old angles.")
@click.option("--lock-refinement", type=click.IntRange(min=0, max=8), default=None,
              metavar="L", help="Spatial arms: bisect the lock-angle gaps that leave a voxel "
                                "in doubt, L levels deep [default: 0]; every volume comes "
                                "with its [inner, outer] interval either way.")
@click.option("--workers", type=click.IntRange(min=1), default=None, metavar="N",
              help="Spatial arms: run the sampling and inverse-kinematics units on N local "
                   "processes (the same answer, bit for bit).")
@click.option("--scheduler", metavar="ADDRESS", default=None,
              help="Spatial arms: run the units on a dask.distributed scheduler (e.g. "
                   "tcp://host:8786; extra 'dask'; the same answer, bit for bit).")
@click.option("--plot", "plot_dir", type=OutputPath(folder=True),
              help="Write the sets figure and the reliability map here (PNG).")
@click.option("--html", "html_file", type=OutputPath(),
              help="Write an interactive 3-D page: the arm at the middle of A, with W(A) "
                   "as a point cloud coloured by rho (FTW(A) where every T_i holds).")
@click.option("--json", "as_json", is_flag=True, help="Print the JSON document on stdout.")
def workspace(**options: Any) -> None:
    """Failure-tolerant workspace: the points an arm reaches before a failure (W(A)) and,
    whichever joint locks wherever it is, after it (T_i(A)); their intersection FTW(A); the
    reliability map rho(x) = sum_i w_i [x in T_i(A)] and its integral R(A). Limits are in
    degrees for revolute joints and metres for prismatic ones; see docs/workspace.md."""
    opts = WorkspaceOptions.from_click(click.get_current_context(), options)
    opts.refuse_conflicts()
    if opts.plot_dir is not None:  # every output is checked before the long part
        check_figure_paths(opts.plot_dir, WORKSPACE_FIGURES)
    arm = _load(opts)
    opts.refuse_without_effect(arm.is_planar)
    tasks = _tasks(opts, arm)
    required, box = _required(opts)
    if opts.resolution is not None:
        from ..limits import check_memory

        check_memory(float(opts.resolution) ** (2 if arm.is_planar else 3) * (arm.n + 3),
                     "--resolution", "the grid")

    from ..arm import arm_with
    from ..ftw import evaluate_tasks, failure_tolerant_workspace, optimize_limits

    optimization = None
    with progress_bar("workspace") as progress:
        if opts.optimize_limits:
            spatial = {} if arm.is_planar else {"workers": opts.workers or 1,
                                                "scheduler": opts.scheduler,
                                                "require": required}
            optimization = optimize_limits(
                arm, objective=opts.objective or "expected", tasks=tasks,
                optimize_links=opts.optimize_links, progress=progress,
                resolution=opts.resolution or (PLANAR_RESOLUTION if arm.is_planar else None),
                starts=opts.starts, seed=opts.seed, **spatial)
            result = optimization.workspace
            arm = arm_with(arm, link_lengths=optimization.lengths if arm.is_planar else None,
                           artificial_limits=optimization.artificial_limits)
        else:
            result = failure_tolerant_workspace(
                arm, resolution=opts.resolution, lock_samples=opts.lock_samples,
                seed=opts.seed, progress=progress, workers=opts.workers or 1,
                scheduler=opts.scheduler, lock_refinement=opts.lock_refinement)
        evaluation = None if tasks is None else evaluate_tasks(
            arm, tasks, lock_samples=None if arm.is_planar else result.lock_samples,
            seed=opts.seed)
        guarantee = None if required is None else _guarantee(arm, required, optimization)
    doc = _document(arm, result, evaluation, optimization)
    if guarantee is not None:
        doc["required"] = guarantee | ({} if box is None else {"box": box})
    if opts.plot_dir is not None:
        doc["plots"] = [str(p) for p in _plots(result, opts.plot_dir)]
    if opts.html_file is not None:
        doc["html"] = _page(opts.html_file, arm, result)
    if opts.as_json:
        emit_json(doc)
        return
    _summary(doc)


def _load(opts: WorkspaceOptions) -> Any:
    """The checked arm of the options (limits in the user's units per joint)."""
    from ..interop.arm import load_arm

    try:
        return load_arm(opts.robot_input(),
                        joint_limits=floats(opts.joint_limits, "--joint-limits"),
                        artificial_limits=floats(opts.artificial_limits, "--artificial-limits"),
                        probabilities=floats(opts.probabilities, "--probabilities"))
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None


def _tasks(opts: WorkspaceOptions, arm: Any) -> Any:
    if opts.tasks_file is None:
        return None
    from ..interop.matrix import load_matrix

    tasks = load_matrix(opts.tasks_file)
    dim = 2 if arm.is_planar else 3
    if tasks.shape[1] != dim:
        raise UsageFailure(f"--tasks must hold {dim} coordinates per point "
                           f"({'x y' if dim == 2 else 'x y z'}), got {tasks.shape[1]} "
                           f"columns in {opts.tasks_file}")
    return tasks


def _required(opts: WorkspaceOptions) -> tuple[Any, dict[str, Any] | None]:
    """The required points of --require or --require-box (a lattice), and the box."""
    import numpy as np

    if opts.require_file is not None:
        from ..interop.matrix import load_matrix

        pts = load_matrix(opts.require_file)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise UsageFailure(f"--require must hold 3 coordinates per point (x y z), got "
                               f"shape {pts.shape} in {opts.require_file}")
        return pts, None
    if opts.require_box is None:
        return None, None
    b = floats(opts.require_box, "--require-box")
    if len(b) != 6 or not all(np.isfinite(b)) or any(b[2 * a] > b[2 * a + 1]
                                                     for a in range(3)):
        raise UsageFailure("--require-box takes X0 X1 Y0 Y1 Z0 Z1 (metres, finite, each "
                           f"LO <= HI), got {' '.join(opts.require_box)}")
    from ..ftw.spatial import box_lattice

    pts, spacing = box_lattice(b, REQUIRE_BOX_POINTS)
    return pts, {"bounds": [float(v) for v in b], "points_per_edge": REQUIRE_BOX_POINTS,
                 "spacing": spacing}


def _guarantee(arm: Any, required: Any, optimization: Any) -> dict[str, Any]:
    """Each required point's guarantee (the optimizer's, or decided at the arm's A)."""
    if optimization is not None and "require" in optimization.settings:
        return dict(optimization.settings["require"])
    from ..ftw.spatial import guarantee_points

    g = guarantee_points(arm.chain, required, physical_limits=arm.physical_limits,
                         artificial_limits=arm.artificial_limits)
    return g.to_dict() | {"all_guaranteed": bool(g.guaranteed.all()),
                          "smallest_margin": float(g.margin.min())}


def _document(arm: Any, result: Any, evaluation: Any, optimization: Any) -> dict[str, Any]:
    """The JSON document: the result's keys, the arm's, tasks and optimization."""
    import numpy as np

    extra: dict[str, Any] = {"robot": arm.kind, "input": arm.source.to_dict()}
    if arm.is_planar:
        extra["links"] = [float(v) for v in arm.link_lengths]
    extra["probabilities"] = [float(v) for v in (
        arm.probabilities if arm.probabilities is not None else np.full(arm.n, 1.0 / arm.n))]
    doc = document("workspace", result.to_dict(), extra)  # limits in joint_units already
    if hasattr(arm.chain, "ignored_constraints_dict"):  # an MJCF model's off-chain couplings
        doc["ignored_constraints"] = arm.chain.ignored_constraints_dict()
    if evaluation is not None:
        ev = evaluation.to_dict()
        doc["tasks"] = ev["points"]
        doc["task_probability"] = ev["task_probability"]
        doc["all_guaranteed"] = ev["all_guaranteed"]
    if optimization is not None:
        od = optimization.to_dict()
        doc["optimization"] = {k: od[k] for k in ("objective", "value", "spread", "starts",
                                                  "evaluations", "settings")}
    return doc


def _plots(result, plot_dir: str) -> list:
    if result.grid.dim == 2:
        from ..plotting.ftw import planar_workspace_figures

        return planar_workspace_figures(result, plot_dir)
    from ..plotting.ftw_spatial import spatial_workspace_figures

    return spatial_workspace_figures(result, plot_dir)


def _page(path: str, arm: Any, result: Any) -> str:
    """Write the --html page: the arm (planar: its final link lengths) with W(A) as a cloud
    coloured by rho."""
    from ..viewer import planar_arm, write_workspace_html

    robot = (planar_arm(arm.link_lengths, result.physical_limits) if arm.is_planar
             else arm.chain)
    return str(write_workspace_html(path, robot, result))


def _fmt_limits(pair: list, unit: str) -> str:
    lo, hi = pair
    if lo is None or hi is None:
        return "unlimited"
    return f"[{lo:.1f}, {hi:.1f}]" if unit == "deg" else f"[{lo:.4g}, {hi:.4g}]"


def _summary(doc: dict) -> None:
    from rich.table import Table

    con = console()
    unit = "area" if doc["dimension"] == 2 else "volume"
    head = f"{doc['robot']} arm"
    if "links" in doc:
        head += ", links " + ", ".join(f"{v:.4g}" for v in doc["links"])
    con.print(f"[bold]Failure-tolerant workspace[/bold] ({head})")
    table = Table(show_header=True, header_style="bold")
    for col in ("joint", "w", "unit", "C", "A", f"|W ∩ T_i| ({unit})"):
        table.add_column(col, justify="right")
    for i, j in enumerate(doc["joints"]):
        u = doc["joint_units"][i]
        table.add_row(str(j), f"{doc['weights'][i]:.3f}", u,
                      _fmt_limits(doc["joint_limits"][i], u),
                      _fmt_limits(doc["artificial_limits"][i], u),
                      f"{doc['tolerant_area'][i]:.4g}")
    con.print(table)
    con.print(f"pre-failure {unit} |W(A)|         {doc['pre_failure_area']:.4g}")
    con.print(f"failure-tolerant {unit} |FTW(A)| {doc['ftw_area']:.4g}")
    con.print(f"expected tolerant {unit} R(A)    {doc['expected_tolerant_area']:.4g}  "
              f"(R/|W| = {doc['expected_fraction']:.3f})")
    con.print(f"resolution {doc['resolution']}, error estimate +-{doc['error_estimate']:.2g} "
              f"({doc['estimate_direction']} at the grid points)")
    if "optimization" in doc:
        o = doc["optimization"]
        s = o["spread"]
        con.print(f"optimized {o['objective']}: best {s['best']:.4g}, median {s['median']:.4g}, "
                  f"worst {s['worst']:.4g} over {len(o['starts'])} starts "
                  f"({o['evaluations']} evaluations, seed {o['settings']['seed']})")
    if "tasks" in doc:
        t = Table(show_header=True, header_style="bold")
        for col in ("task point", "in W(A)", "rho", "guaranteed", "tolerant joints"):
            t.add_column(col, justify="right")
        for row in doc["tasks"]:
            t.add_row(", ".join(f"{v:.4g}" for v in row["point"]),
                      "yes" if row["in_pre_failure"] else "no", f"{row['rho']:.3f}",
                      "yes" if row["guaranteed"] else "no",
                      " ".join(str(j) for j in row["tolerant_joints"]) or "-")
        con.print(t)
        con.print(f"P(X, A) = {doc['task_probability']:.4g}"
                  + ("  (every task guaranteed)" if doc["all_guaranteed"] else ""))
    if "required" in doc:
        r = doc["required"]
        ok = sum(1 for row in r["points"] if row["guaranteed"])
        where = ""
        if "box" in r:
            spacing = ", ".join(f"{v:.3g}" for v in r["box"]["spacing"])
            where = f" (box lattice, spacing {spacing} m)"
        con.print(f"required points{where}: {ok} of {len(r['points'])} guaranteed, smallest "
                  f"margin {r['smallest_margin']:.3g} m"
                  + ("" if r["all_guaranteed"] else "; missed: " + ", ".join(
                      f"({', '.join(f'{v:.3g}' for v in row['point'])})"
                      for row in r["points"] if not row["guaranteed"])[:400]))
    for p in [*doc.get("plots", []), *([doc["html"]] if "html" in doc else [])]:
        con.print(f"wrote {p}")
