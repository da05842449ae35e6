"""``ftdesign task``: will the task finish after a joint locks, and how likely is it?"""

from __future__ import annotations

from typing import Any

import click

from ._common import UsageFailure, check_figure_paths, console, document, emit_json, progress_bar
from ._options import OutputPath, VariadicOption, floats
from ._robot_input import arm_options

#: The figures of --plot, by file stem.
TASK_FIGURES = ("task_path", "task_recoverable", "task_convergence")

#: Sample counts of the convergence figure, as multiples of --self-motion-samples (the
#: last one is the finer discretization the result is compared with).
CONVERGENCE_FRACTIONS = (0.25, 0.5, 1.0, 2.0)


@click.command("task")
@arm_options(dh_help="Spatial arm: a DH table.",
             design_help="The JSON document of 'ftdesign design' (planar, or a positioning "
                         "or spatial design: a spatial arm).",
             after_lock="After a lock the healthy joints use all of C.")
@click.option("--task", "task_rows", type=click.Choice(["position", "full"]),
              default="position", show_default=True,
              help="Spatial arms: track positions (x y z) or poses (x y z and a rotation "
                   "vector, radians). Planar arms track planar points.")
@click.option("--path", "path_file", type=click.Path(dir_okay=False), required=True,
              help="The waypoints, one per row (x y; a third column is the duration of the "
                   "segment to the next row): .csv, .json or .npy.")
@click.option("--trajectory", "trajectory_file", type=click.Path(dir_okay=False),
              help="Evaluate this trajectory (radians, one row per waypoint, as 'analyze "
                   "--configurations'); without it the command plans.")
@click.option("--probabilities", cls=VariadicOption,
              help="Joint failure probabilities P1 ... Pn (default: equal, or the design's).")
@click.option("--mtbf", cls=VariadicOption, metavar="M1 ... Mn",
              help="Per-joint MTBF (with --duration): p = 1 - exp(-T/M); adds P(success).")
@click.option("--failure-rates", "failure_rates", cls=VariadicOption, metavar="L1 ... Ln",
              help="Per-joint failure rates (with --duration): p = 1 - exp(-L T); adds "
                   "P(success).")
@click.option("--duration", type=float, metavar="T",
              help="Duration of the task, in the time unit of --mtbf or --failure-rates.")
@click.option("--max-step", type=float, default=10.0, show_default=True, metavar="DEG",
              help="Largest joint step between consecutive waypoints, degrees; 180 is no "
                   "bound.")
@click.option("--self-motion-samples", "samples", type=click.IntRange(min=2), default=None,
              metavar="N",
              help="Self-motion samples per waypoint of the healthy arm (planar: each with "
                   "both elbow branches) [default: 720 planar, 32 spatial].")
@click.option("--locked-samples", type=click.IntRange(min=2), default=72, show_default=True,
              metavar="N", help="Self-motion samples of a locked 4R arm (a 3R arm locked is "
                                "exact).")
@click.option("--place", is_flag=True,
              help="Search the rigid placement of the path that maximizes the planned P "
                   "(planar: turn and move it in the plane; spatial: move it in x, y, z and "
                   "turn it about the base z axis, maximizing the lower bound); seeded, "
                   "multi-start.")
@click.option("--starts", type=click.IntRange(min=0), default=None, metavar="N",
              help="With --place: random starts besides the given placement [default: 8 "
                   "planar, 4 spatial].")
@click.option("--place-budget", type=click.IntRange(min=1), default=None, metavar="N",
              help="With --place: the most coarse plans the search computes [default: no "
                   "limit planar, 24 spatial].")
@click.option("--seed", type=click.IntRange(min=0), default=None,
              help="Seed of the random starts of --place, and of a spatial arm's self-motion "
                   "samples [default: 0].")
@click.option("--plot", "plot_dir", type=OutputPath(folder=True),
              help="Write the path coloured by sum_i w_i S_i(k), the strip chart of S_i(k) "
                   "and P against the self-motion samples here (PNG).")
@click.option("--html", "html_file", type=OutputPath(),
              help="Write an interactive 3-D page: the arm following the trajectory along "
                   "the path (waypoints coloured by sum_i w_i S_i(k)), with a control that "
                   "locks a joint at the current waypoint and plays the recovery motion or "
                   "shows where the task is lost.")
@click.option("--json", "as_json", is_flag=True, help="Print the JSON document on stdout.")
def task(**opts: Any) -> None:
    """Probability of finishing a path after one joint locks, and the trajectory that
    maximizes it.

    P(complete) = sum_i w_i sum_k tau_k S_i(k): when one joint locks during the path, can
    the others still track the rest of it continuously (steps at most --max-step, inside
    C)? S_i(k) for every joint and waypoint; with --trajectory that trajectory is
    evaluated, without it the command plans. See docs/task.md."""
    if not opts["place"]:
        for option in ("starts", "place_budget"):
            if opts[option] is not None:
                raise UsageFailure(f"--{option.replace('_', '-')} goes with --place")
    elif opts["trajectory_file"] is not None:
        raise UsageFailure("--place moves the path, so it plans: give either --trajectory or "
                           "--place")
    if opts["plot_dir"] is not None:
        check_figure_paths(opts["plot_dir"], TASK_FIGURES)
    arm, source = _arm(opts)
    if opts["seed"] is not None and not opts["place"] and arm.is_planar:
        raise UsageFailure("--seed goes with --place (or a spatial arm's self-motion "
                           "samples)")
    path = _path(opts["path_file"], arm)
    trajectory = _trajectory(opts["trajectory_file"], arm, path)

    import numpy as np

    from ..completion import task_completion

    max_step = np.radians(opts["max_step"])
    if not np.isfinite(max_step) or max_step <= 0:
        raise UsageFailure(f"--max-step must be a positive angle in degrees, got "
                           f"{opts['max_step']:g}")
    kw = {"max_step": max_step, "samples": opts["samples"],
          "locked_samples": opts["locked_samples"]}
    if opts["samples"] is None and arm.is_planar:
        kw["samples"] = 720
    if not arm.is_planar and not opts.get("place"):
        kw["seed"] = opts.get("seed") or 0
    place = {} if not opts["place"] else {
        "place": True, "starts": opts["starts"], "place_budget": opts["place_budget"],
        "seed": opts["seed"] or 0}
    try:
        with progress_bar("task") as progress:
            result = task_completion(arm, path, trajectory=trajectory, progress=progress,
                                     **kw, **place)
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None
    path = result.path if result.path is not None else path
    doc = _document(arm, path, result, source, opts)
    if opts["plot_dir"] is not None:
        doc["plots"], doc["convergence"] = _plots(arm, path, result, opts["plot_dir"], kw)
    if opts["html_file"] is not None:
        from ..viewer.task import write_task_html

        doc["html"] = str(write_task_html(opts["html_file"], arm, result, path=path))
    if opts["as_json"]:
        emit_json(doc)
        return
    _summary(doc)


def _arm(opts: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    from ..interop.arm import RobotInput, load_arm

    links = floats(opts["links"], "--links")
    robot = RobotInput(links=None if links is None else tuple(links), dh=opts["dh_file"],
                       urdf=opts["urdf_file"], mjcf=opts["mjcf_file"],
                       xacro=opts["xacro_file"], xacro_args=tuple(opts["xacro_args"]),
                       ee=opts["ee_frame"], design=opts["design_file"])
    given = [o for o in ("probabilities", "mtbf", "failure_rates") if opts[o] is not None]
    if len(given) > 1:
        raise UsageFailure("give only one of " + ", ".join(
            "--" + g.replace("_", "-") for g in given))
    if opts["duration"] is not None and not (opts["mtbf"] or opts["failure_rates"]):
        raise UsageFailure("--duration goes with --mtbf or --failure-rates")
    try:
        arm = load_arm(robot, task=opts["task_rows"],
                       joint_limits=floats(opts["joint_limits"], "--joint-limits"),
                       artificial_limits=floats(opts["artificial_limits"],
                                                "--artificial-limits"),
                       probabilities=floats(opts["probabilities"], "--probabilities"))
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None
    from ..completion import check_task_arm

    try:
        check_task_arm(arm)
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None
    source: dict[str, Any] = {"kind": "given" if opts["probabilities"] else "equal"}
    for option in ("mtbf", "failure_rates"):
        if opts[option] is None:
            continue
        values = floats(opts[option], "--" + option.replace("_", "-"))
        if opts["duration"] is None:
            raise UsageFailure(f"--{option.replace('_', '-')} needs --duration T (same time "
                               "unit)")
        from ..arm import arm_with
        from ..probabilities import probabilities_from_failure_rates

        if len(values) != arm.n:
            raise UsageFailure(f"--{option.replace('_', '-')} needs one value per joint "
                               f"({arm.n}), got {len(values)}")
        rates = [1.0 / v if v > 0 else float("inf") for v in values] if option == "mtbf" \
            else values
        try:
            p = probabilities_from_failure_rates(rates, opts["duration"], arm.n)
        except ValueError as exc:
            raise UsageFailure(f"--{option.replace('_', '-')}: {exc}") from None
        arm = arm_with(arm, probabilities=p)
        source = {"kind": option, option: values, "duration": opts["duration"],
                  "rates": rates}
    return arm, source


def _path(path_file: str, arm: Any) -> Any:
    from ..completion import check_path
    from ..interop.matrix import load_matrix

    dim = 2 if arm.is_planar else (6 if len(arm.task.rows) == 6 else 3)
    try:
        return check_path(load_matrix(path_file), dim=dim, name=f"--path {path_file}")
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None


def _trajectory(trajectory_file: str | None, arm: Any, path: Any) -> Any:
    if trajectory_file is None:
        return None
    from ..interop.matrix import load_matrix

    q = load_matrix(trajectory_file)
    if q.shape != (path.size, arm.n):
        raise UsageFailure(f"--trajectory {trajectory_file} must hold one row of {arm.n} joint "
                           f"values per waypoint ({path.size}), got {q.shape[0]} rows of "
                           f"{q.shape[1]}")
    return q


def _success(source: dict[str, Any], P: float) -> dict[str, Any] | None:
    """P(success) = P(no failure) + P(exactly one failure) P(complete), for constant rates."""
    if "rates" not in source:
        return None
    from ..completion import success_probability

    return success_probability(source["rates"], source["duration"], P)


def _document(arm: Any, path: Any, result: Any, source: dict[str, Any],
              opts: dict[str, Any]) -> dict[str, Any]:
    from ..interop.arm import limits_to_user

    rd = result.to_dict()
    doc = document("task", {"robot": arm.kind, "input": arm.source.to_dict()}, rd)
    if arm.is_planar:
        doc["links"] = [float(v) for v in arm.link_lengths]
    doc["joint_units"] = list(arm.joint_units)
    # a prismatic joint's bound is the same number in metres as the revolute one in radians
    doc["max_step"] = [float(opts["max_step"]) if u == "deg" else
                       round(float(opts["max_step"]) * 3.141592653589793 / 180.0, 12)
                       for u in arm.joint_units]
    doc["probabilities"] = [float(v) for v in arm.weights] if arm.probabilities is None \
        else [float(v) for v in arm.probabilities]
    doc["probability_source"] = {k: v for k, v in source.items() if k != "rates"}
    doc["waypoints"] = path.waypoints.tolist()
    doc["segment_weights"] = path.segment_weights.tolist()
    for key, limits in (("joint_limits", arm.physical_limits),
                        ("artificial_limits", arm.limits_A)):
        doc[key] = [[None if abs(v) == float("inf") else round(float(v), 10) for v in pair]
                    for pair in limits_to_user(limits, arm.joint_types)]
    success = _success(source, result.probability)
    if success is not None:
        doc["mission"] = success
    return doc


def _plots(arm: Any, path: Any, result: Any, folder: str, kw: dict[str, Any]
           ) -> tuple[list[str], dict[str, Any]]:
    """The figures written, and the numbers of the convergence figure for the document."""
    from ..ftw import failure_tolerant_workspace
    from ..plotting.completion import task_figures

    convergence = _convergence(arm, path, result, kw)
    numbers = {"samples": convergence[0], "probability": convergence[1]}
    if not arm.is_planar:  # the path seen from above, the strip chart (lower bound), the
        from dataclasses import replace  # convergence of both bounds

        numbers["probability_upper"] = convergence[2]
        above = replace(path, waypoints=path.waypoints[:, :2])
        files = task_figures(result, above, folder, convergence=convergence)
    else:
        ftw = failure_tolerant_workspace(arm, resolution=128)
        files = task_figures(result, path, folder, workspace=ftw, convergence=convergence)
    return [str(p) for p in files], numbers


def _convergence(arm: Any, path: Any, result: Any, kw: dict[str, Any]) -> tuple[Any, ...]:
    """The plan's P (a spatial arm's P_lower and P_upper) at CONVERGENCE_FRACTIONS of the
    self-motion samples, on the run's own path (the placed one after --place) and seed."""
    from ..completion import task_completion
    from ..completion.spatial_plan import DEFAULT_SPATIAL_SAMPLES

    samples = kw["samples"] or (DEFAULT_SPATIAL_SAMPLES if not arm.is_planar else 720)
    seed = result.settings.get("seed", kw.get("seed", 0))
    extra = {} if arm.is_planar else {"seed": seed}
    counts, lower, upper = [], [], []
    for frac in CONVERGENCE_FRACTIONS:
        n = max(2, int(round(samples * frac)))
        if n in counts:
            continue
        if frac == 1.0 and result.mode == "plan":
            p = result
        else:
            try:
                with progress_bar(f"convergence, {n} samples") as progress:
                    p = task_completion(arm, path, **{**kw, **extra, "samples": n},
                                        progress=progress)
            except ValueError:  # too coarse for a trajectory within the step bound
                continue
        counts.append(n)
        lower.append(p.probability)
        upper.append(p.probability_upper)
    return (counts, lower) if arm.is_planar else (counts, lower, upper)


def _summary(doc: dict[str, Any]) -> None:
    from rich.table import Table

    con = console()
    head = f"{doc['robot']} arm" + (", links " + ", ".join(f"{v:.4g}" for v in doc["links"])
                                   if "links" in doc else "")
    con.print(f"[bold]Task completion after one locked joint[/bold] ({head}; "
              f"{len(doc['waypoints'])} waypoints, {doc['mode']})")
    table = Table(show_header=True, header_style="bold")
    for col in ("joint", "w", "completion fraction"):
        table.add_column(col, justify="right")
    for row in doc["per_joint"]:
        table.add_row(str(row["joint"]), f"{row['weight']:.3f}", f"{row['completion']:.3f}")
    con.print(table)
    con.print(f"P(complete) = {doc['probability_of_completion']:.4f}  (max step "
              f"{doc['max_step'][0]:g} deg, {doc['samples']} self-motion samples per waypoint)")
    if "probability_upper" in doc:
        con.print(f"spatial arm: P(complete) lies in [{doc['probability_lower']:.4f}, "
                  f"{doc['probability_upper']:.4f}] (lower: recoveries found and verified; "
                  "upper: locks proven lost only)")
    if "plan_probability" in doc:
        con.print(f"the plan reaches {doc['plan_probability']:.4f} "
                  f"(+{doc['plan_gain']:.4f})")
    if "placement" in doc:
        pl = doc["placement"]
        spatial = len(pl["centre"]) == 3
        con.print(f"placement: centroid to ({', '.join(f'{v:.4g}' for v in pl['centre'])}), "
                  f"turned {pl['rotation']:.1f} deg{' about z' if spatial else ''}: "
                  f"P{'_lower' if spatial else ''} {pl['baseline']:.4f} -> "
                  f"{pl['probability']:.4f} (+{pl['gain']:.4f}; {len(pl['starts'])} starts, "
                  f"{pl['evaluations']} coarse plans"
                  f"{'' if 'budget' not in pl else ' of ' + str(pl['budget'])}"
                  f"{'' if 'coarse_samples' not in pl else ' at ' + str(pl['coarse_samples'])}"
                  f"{'' if 'coarse_samples' not in pl else ' samples'}, seed {pl['seed']})")
    if "mission" in doc:
        m = doc["mission"]
        con.print(f"P(success) = {m['success']:.6f}: no failure {m['no_failure']:.6f}, "
                  f"exactly one {m['one_failure']:.6f} (two or more counted as lost)")
    lost = doc["failures"]
    if lost:
        from collections import Counter

        counts = Counter((f["joint"], f["reason"]) for f in lost)
        con.print("locks that end the task: " + "; ".join(
            f"joint {j}: {c} x {r}" for (j, r), c in sorted(counts.items())))
    for p in [*doc.get("plots", []), *([doc["html"]] if "html" in doc else [])]:
        con.print(f"wrote {p}")
