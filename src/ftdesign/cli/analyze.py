"""``ftdesign analyze``: fault tolerance of a Jacobian, or of a robot over its workspace."""

from __future__ import annotations

import contextlib
from dataclasses import replace
from pathlib import Path
from typing import Any

import click
import numpy as np

from ..kinematics.task import TASK_PRESETS
from . import _velocity
from ._analyze_options import AnalyzeOptions
from ._common import (
    UsageFailure,
    check_figure_paths,
    console,
    document,
    emit_json,
    one_line,
    progress_bar,
)
from ._options import OutputPath, VariadicOption, floats
from ._robot_input import robot_file_options

#: Configurations sampled when neither --samples nor --configurations is given.
DEFAULT_SAMPLES = 2000


@click.command("analyze")
@click.option("--jacobian", "jacobian_file", type=click.Path(dir_okay=False),
              help="Jacobian file: .json (list of rows, or object with key 'jacobian'), "
                   ".csv or .npy.")
@robot_file_options("Robot")
@click.option("--dh", "dh_file", type=click.Path(dir_okay=False),
              help="Robot DH table: .json (DHRobot document, links may hold 'qlim') or .csv "
                   "(header a,alpha,d[,offset,qmin,qmax]); standard DH, SI units, radians.")
@click.option("--links", cls=VariadicOption, metavar="L1 ... Ln",
              help="Robot: a planar nR arm of these link lengths (metres; task planar).")
@click.option("--design", "design_file", type=click.Path(dir_okay=False),
              help="Robot: the JSON document of 'ftdesign design' (its DH table, its "
                   "probabilities, and the task of its kind unless --task is given).")
@click.option("--task", type=click.Choice(list(TASK_PRESETS)), default="full",
              show_default=True,
              help="Task preset, the rows the robot is asked to control: full [v; omega] (6), "
                   "position x,y,z (3), planar x,y (2). A robot of 'design --robot KIND' is "
                   "designed for one of them: spatial -> full, positioning -> position, "
                   "planar -> planar.")
@click.option("--task-mask", "task_mask", metavar="ROWS",
              help="Custom task rows instead of --task: names from x,y,z,rx,ry,rz "
                   "(e.g. x,y,rz) or six 0/1 values (e.g. 110001).")
@click.option("--length-scale", "length_scale", type=float, default=1.0, show_default=True,
              metavar="L",
              help="Characteristic length L in m: linear rows are divided by L.")
@click.option("--probabilities", cls=VariadicOption, metavar="P1 ... Pn",
              help="Joint failure probabilities P1 ... Pn (default: all equal).")
@click.option("--mtbf", cls=VariadicOption, metavar="M1 ... Mn",
              help="Per-joint MTBF M1 ... Mn (with --mission-time): p = 1 - exp(-T/M).")
@click.option("--failure-rates", "failure_rates", cls=VariadicOption, metavar="L1 ... Ln",
              help="Per-joint failure rates L1 ... Ln (with --mission-time): p = 1 - exp(-L T).")
@click.option("--mission-time", "mission_time", type=float, metavar="T",
              help="Mission time T, in the time unit of --mtbf or --failure-rates.")
@click.option("--samples", type=int, metavar="N",
              help=f"Random configurations within the joint limits [default: {DEFAULT_SAMPLES}].")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, metavar="S",
              help="Seed of the sampled configurations and optimizer starts.")
@click.option("--configurations", "configurations_file", type=click.Path(dir_okay=False),
              help="Configurations to analyse instead of sampling: .csv, .npy (or .json), "
                   "one per row, radians (m for prismatic joints).")
@click.option("--strict-limits", "strict_limits", is_flag=True,
              help="Refuse --configurations outside the robot's joint limits (default: warn "
                   "on stderr, naming the first row and joint; configurations are radians, "
                   "metres for prismatic joints).")
@click.option("--optimize-pose", "optimize_pose", cls=VariadicOption,
              metavar="X Y Z [ROLL PITCH YAW]",
              help="Optimize the configuration at this end-effector target: X Y Z (position "
                   "held) or X Y Z ROLL PITCH YAW (pose held; URDF rpy, rad).")
@click.option("--starts", type=int, default=16, show_default=True, metavar="K",
              help="Random optimizer starts of --optimize-pose, besides the sample "
                   "closest to the target.")
@click.option("--threshold", type=float, metavar="T",
              help="Post-failure sigma_min threshold of the failure-tolerant workspace fraction.")
@click.option("--top", type=int, default=5, show_default=True, metavar="K",
              help="Number of best configurations reported.")
@click.option("--failures", type=int, default=1, show_default=True,
              help="Number of simultaneous joint failures k (1 <= k <= n - m).")
@click.option("--plot", "plot_dir", type=OutputPath(folder=True),
              help="Write figures (PNG) of the robot analysis to this folder.")
@click.option("--html", "html_file", type=OutputPath(),
              help="Write an interactive 3-D page: the robot at its best sampled "
                   "configuration, the sampled end-effector positions coloured by F (only the "
                   "failure-tolerant ones with --threshold).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document on stdout.")
@click.option("--out", "out_file", type=OutputPath(), metavar="FILE.npz",
              help="Write every configuration's results as columns (numpy .npz, read with "
                   "numpy.load), chunk by chunk.")
@click.option("--workers", type=click.IntRange(min=1), metavar="N",
              help="Analyse the configurations in chunks on N local processes.")
@click.option("--scheduler", metavar="ADDRESS",
              help="Analyse the configurations in chunks on a dask.distributed scheduler "
                   "(e.g. tcp://host:8786; extra 'dask').")
@click.option("--backend", type=click.Choice(["auto", "numba", "numpy"]), default="auto",
              show_default=True,
              help="Kernels of the measures: compiled (numba, extra 'fast') or numpy; the "
                   "same values to 1e-10 relative.")
@click.option("--velocity-limits", "velocity_limits", cls=VariadicOption,
              metavar="V1 ... Vn | file", help=_velocity.OPTION_HELP)
@click.option("--joint-velocity", "joint_velocity", cls=VariadicOption, metavar="QD1 ... QDn",
              help="With --jacobian and --velocity-limits: the joint velocity when a joint "
                   "locks; adds the velocity jump per failure set, immediate (J_S qdot_S "
                   "lost) and the least the other joints can reach within their limits.")
@click.option("--pose-objective", "pose_objective", type=click.Choice(["sigma", "velocity"]),
              default="sigma", show_default=True,
              help="What --optimize-pose maximizes: F of eq. (3) (sigma), or the "
                   "velocity-limited F_v (velocity; needs --velocity-limits).")
def analyze(**options: Any) -> None:
    """Fault tolerance of a Jacobian (Section II): post-failure sigma_min for every failure
    set, the measure F of eq. (3), the worst case and the reduced manipulabilities.

    With --urdf FILE --ee FRAME (or --mjcf, --xacro), --dh FILE, --design FILE or
    --links L1 ... Ln: the same for a robot
    across its workspace (sampled or given configurations), compared with the optimal bound
    sigma_1 F*(w) (single failures; no bound is claimed for --failures K > 1), and
    optionally the most fault-tolerant configuration at an end-effector pose.

    The task (--task) is what the robot is asked to do; a robot designed by 'ftdesign
    design --robot KIND' is built for the task of its kind: planar -> planar,
    positioning -> position, spatial -> full (--design takes it unless --task is given;
    --links is a planar arm)."""
    opts = AnalyzeOptions.from_click(click.get_current_context(), options)
    robots = opts.robots_given()
    if opts.jacobian_file is not None and robots:
        raise UsageFailure(f"give either --jacobian or a robot ({' / '.join(robots)}), "
                           f"not both")
    if robots:
        _analyze_robot(opts)
        return
    if opts.jacobian_file is None:
        raise UsageFailure("give --jacobian FILE, or a robot: --urdf, --mjcf or --xacro "
                           "FILE --ee FRAME, --dh FILE, --design FILE or --links L1 .. Ln")
    extra = opts.robot_only_given()
    if extra:
        raise UsageFailure(f"{', '.join(extra)} need a robot (--urdf, --mjcf, --xacro, --dh, "
                           f"--design or --links), "
                           f"not --jacobian")
    from ..interop.matrix import load_jacobian
    from ..measures import analyze_jacobian

    J = load_jacobian(opts.jacobian_file)
    p = floats(opts.probabilities, "--probabilities")
    limits = _velocity.velocity_limits(opts.velocity_limits, J.shape[-1])
    doc = document("analyze", analyze_jacobian(J, p, opts.failures, opts.backend).to_dict())
    if limits is not None:
        doc.update(_velocity.velocity_keys(J, limits, p, opts.failures))
    if opts.joint_velocity is not None:
        doc["velocity_jump"] = _velocity.jump_keys(J, opts.joint_velocity, limits,
                                                   opts.failures)
    if opts.as_json:
        emit_json(doc)
        return
    _print_jacobian_analysis(doc)


def _print_jacobian_analysis(doc: dict) -> None:
    from rich.table import Table

    out = console()
    m, n = len(doc["jacobian"]), len(doc["jacobian"][0])
    sv = ", ".join(f"{s:.6g}" for s in doc["singular_values"])
    out.print(f"Jacobian {m} x {n}, rank {doc['rank']}; singular values: {sv}")
    norms = ", ".join(f"{x:.6g}" for x in doc["null_space_row_norms"])
    out.print(f"null-space row norms (joints 1..{n}): {norms}")
    table = Table(title=f"{doc['failures']} simultaneous failure(s)")
    table.add_column("failed joints")
    table.add_column("weight", justify="right")
    table.add_column("sigma_min", justify="right")
    table.add_column("relative manipulability", justify="right")
    for f in doc["failure_sets"]:
        rel = f["relative_manipulability"]
        table.add_row(
            ", ".join(map(str, f["joints"])), f"{f['weight']:.4f}", f"{f['sigma_min']:.6g}",
            "n/a" if rel is None else f"{rel:.6g}",
        )
    out.print(table)
    out.print(f"fault tolerance F = {doc['fault_tolerance']:.6g}")
    out.print(f"worst case        = {doc['worst_case']:.6g} (all failure sets)")
    out.print(f"worst possible    = {doc['worst_case_possible']:.6g} (failure sets that can "
              f"occur, weight > 0)")
    _velocity.print_velocity(out, doc)


# --------------------------------------------------------------------------- robot path


#: The figures of --plot, by file stem (``along_configurations`` with --configurations).
ANALYZE_FIGURES = ("measure_histogram", "workspace_map", "post_failure_sigma_min")

#: The figure --plot adds with --velocity-limits: F_v against F over the samples.
VELOCITY_FIGURE = "velocity_against_sigma"


def _load_arm(opts: AnalyzeOptions) -> tuple[Any, dict]:
    """The checked arm (chain, task rows, probabilities) and ``probability_source``."""
    from ..arm import arm_with
    from ..interop.arm import load_arm
    from ..kinematics.task import task_space

    robots = opts.robots_given()
    if len(robots) > 1:
        raise UsageFailure(f"give either {' or '.join(robots)}, not both" if len(robots) == 2
                           else f"give only one of {', '.join(robots)}")
    own = opts.task_mask is None and "task" not in opts.given and (
        opts.design_file is not None or opts.links is not None)
    try:
        task = task_space(opts.task_mask if opts.task_mask is not None else opts.task,
                          opts.length_scale)
        if own:  # the design's own task (or a planar arm's), at the length scale given
            task = None
    except ValueError:
        if opts.task_mask is None:
            raise UsageFailure(f"--length-scale must be a positive finite length in metres, "
                               f"got {opts.length_scale:g}") from None
        raise UsageFailure(f"--task-mask must name distinct rows from x, y, z, rx, ry, rz "
                           f"(e.g. x,y,rz) or give six 0/1 values (e.g. 110001), got "
                           f"{opts.task_mask}") from None
    try:
        arm = load_arm(opts.robot_input(), noun="robot", task=task, planar_chain=True,
                       length_scale=opts.length_scale)
        p, source = _probabilities(arm, opts)
        return arm_with(arm, probabilities=p), source
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None


def _count_check(values: list[float], arm: Any, option: str) -> None:
    if len(values) != arm.n:
        names = ", ".join(arm.chain.joint_names[:8]) + (", ..." if arm.n > 8 else "")
        raise UsageFailure(f"{option} has {len(values)} values but the chain of "
                           f"{arm.name or 'the robot'} has {arm.n} joints ({names})")


def _probabilities(arm: Any, opts: AnalyzeOptions) -> tuple[np.ndarray, dict]:
    """The joint failure probabilities and where they came from (``probability_source``)."""
    from ..checks import check_probabilities
    from ..probabilities import (
        probabilities_from_failure_rates,
        probabilities_from_mtbf,
        probabilities_or_equal,
    )

    given = [o for o, v in (("--probabilities", opts.probabilities), ("--mtbf", opts.mtbf),
                            ("--failure-rates", opts.failure_rates)) if v is not None]
    if len(given) > 1:
        raise UsageFailure(f"give only one of {', '.join(given)}")
    if opts.probabilities is not None:
        p = floats(opts.probabilities, "--probabilities")
        _count_check(p, arm, "--probabilities")
        return check_probabilities(p, arm.n, "--probabilities"), {"kind": "given"}
    for option, values, fn, key in (("--mtbf", opts.mtbf, probabilities_from_mtbf, "mtbf"),
                                    ("--failure-rates", opts.failure_rates,
                                     probabilities_from_failure_rates, "failure_rates")):
        if values is None:
            continue
        v = floats(values, option)
        _count_check(v, arm, option)
        if opts.mission_time is None:
            raise UsageFailure(f"{option} needs --mission-time T (same time unit)")
        return (fn(v, opts.mission_time, arm.n),
                {"kind": key, key: v, "mission_time": opts.mission_time})
    return probabilities_or_equal(None, arm.n), {"kind": "equal"}


def _configurations(arm: Any, opts: AnalyzeOptions) -> tuple[Any, dict]:
    """The configurations to analyse and where they came from (``configurations``): a
    file's rows (checked against the joint limits), or a sampler that draws them chunk by
    chunk."""
    from ..analysis.large import SampledConfigurations
    from ..interop.matrix import load_matrix

    if opts.configurations_file is not None:
        q = load_matrix(opts.configurations_file)
        if q.shape[1] != arm.n:
            raise UsageFailure(f"{opts.configurations_file}: {q.shape[1]} values per row but "
                               f"the chain has {arm.n} joints")
        _check_inside_limits(q, arm, opts)
        return q, {"kind": "file", "file": opts.configurations_file, "count": len(q)}
    count = DEFAULT_SAMPLES if opts.samples is None else opts.samples
    if count < 1:
        raise UsageFailure(f"--samples must be at least 1, got {count}")
    try:
        sampler = SampledConfigurations(arm.chain, count, opts.seed)
    except ValueError as exc:
        raise UsageFailure(f"--{exc}" if str(exc).startswith("samples ") else str(exc)
                           ) from None
    return sampler, {"kind": "sampled", "count": count, "seed": opts.seed}


def _check_inside_limits(q: np.ndarray, arm: Any, opts: AnalyzeOptions) -> None:
    """Warn (or, with --strict-limits, refuse) when a configuration leaves the limits: a
    user who typed degrees gets values far outside (issue 25 item 7)."""
    from ..analysis.request import outside_limits
    from ..interop.arm import limits_to_user

    hit = outside_limits(q, arm)
    if hit is None:
        return
    row, j = hit
    unit = "m" if arm.joint_types[j] == "prismatic" else "rad"
    lo, hi = arm.physical_limits[j]
    text = (f"--configurations {opts.configurations_file}: row {row + 1}, joint {j + 1} is "
            f"{q[row, j]:.6g} {unit}, outside the joint limits [{lo:.6g}, {hi:.6g}] {unit}")
    if unit == "rad":
        lo_d, hi_d = limits_to_user(arm.physical_limits[j:j + 1], ("revolute",))[0]
        text += f" ([{lo_d:.4g}, {hi_d:.4g}] deg)"
    text += "; configurations are in radians (metres for prismatic joints)"
    if opts.strict_limits:
        raise UsageFailure(text + " (--strict-limits)")
    click.echo(one_line(text, prefix="ftdesign: warning: "), err=True)


def _analyze_robot(opts: AnalyzeOptions) -> None:
    from .._compiled import resolve_backend
    from ..analysis import closest_configuration, optimize_at_pose, pose_target, summarize
    from ..analysis.large import ColumnWriter, analyze_request, concatenate
    from ..analysis.request import check_analysis_request
    from ..limits import MAX_STARTS, check_limit

    opts.refuse_without_effect()
    if opts.top < 0:
        raise UsageFailure(f"--top must be non-negative, got {opts.top}")
    if opts.workers is not None and opts.scheduler is not None:
        raise UsageFailure("give either --workers or --scheduler, not both")
    if opts.out_file is not None and not str(opts.out_file).lower().endswith(".npz"):
        raise UsageFailure(f"--out must name a .npz file, got {opts.out_file!r}")
    t = opts.threshold
    if t is not None and not (np.isfinite(t) and t >= 0):
        raise UsageFailure(f"--threshold must be a non-negative number, got {t}")
    if opts.plot_dir is not None:  # every output is checked before the long part
        check_figure_paths(opts.plot_dir, ANALYZE_FIGURES + (
            ("along_configurations",) if opts.configurations_file is not None else ()) + (
            (VELOCITY_FIGURE,) if opts.velocity_limits is not None else ()))
    resolve_backend(opts.backend)  # the fast extra is named before the long part
    arm, p_source = _load_arm(opts)
    limits = _velocity.velocity_limits(opts.velocity_limits, arm.n, arm.chain)
    target = floats(opts.optimize_pose, "--optimize-pose")
    if target is not None:  # fail before the long part
        pose_target(target)
        check_limit(opts.starts, MAX_STARTS, "--starts", "optimizer starts")
    # figures, the 3-D page and the pose optimizer read the whole analysis; the summary,
    # --json and --out are computed chunk by chunk in bounded memory
    whole = target is not None or opts.plot_dir is not None or opts.html_file is not None
    q, q_source = _configurations(arm, opts)
    request = check_analysis_request(
        arm, q, failures=opts.failures, whole=whole,
        names={"failures": "--failures", "configurations": "--configurations",
               "samples": "--samples"})
    inputs = _inputs(opts, arm, p_source, q_source)
    if limits is not None:
        inputs["velocity_limits"] = {"lower": (-limits).tolist(), "upper": limits.tolist()}
    with progress_bar("Jacobians", enabled=None if not opts.as_json else False) as cb:
        chunks = analyze_request(request, workers=opts.workers, scheduler=opts.scheduler,
                                 backend=opts.backend, progress=cb)
        velocity = None if limits is None else (limits, request.probabilities,
                                                  request.failures)
        if not whole:
            _analyze_robot_in_chunks(opts, chunks, inputs, velocity)
            return
        a = concatenate([c for _, c in chunks])
    chain, p, k = arm.chain, request.probabilities, request.failures
    if velocity is not None:
        a = _velocity.with_velocity(a, *velocity)
    opt = None
    if target is not None:
        opt = optimize_at_pose(chain, target, task=arm.task, probabilities=p,
                               q0=closest_configuration(a.configurations, a.positions, target),
                               starts=opts.starts, seed=opts.seed, failures=k,
                               velocity_limits=limits if opts.pose_objective == "velocity"
                               else None)
    outputs: dict[str, Any] = {}
    if opt is not None:
        outputs["optimization"] = opt.to_dict()
    if opts.plot_dir is not None:
        outputs["figures"] = _write_figures(Path(opts.plot_dir), a, opt, opts.threshold,
                                            along=opts.configurations_file is not None)
    if opts.html_file is not None:
        from ._robot_files import analysis_page

        outputs["html"] = analysis_page(opts.html_file, chain, a, opts.threshold)
    if opts.out_file is not None:
        with _writing(opts.out_file):
            writer = ColumnWriter(opts.out_file, len(a))
            writer.add(0, a)
            outputs["columns"] = str(writer.close())
    # the velocity keys stay out of the best samples, as in the chunked summary
    summary = summarize(replace(a, velocity=None), threshold=opts.threshold,
                        top=opts.top).to_dict()
    if a.velocity is not None:
        summary.update(_velocity.velocity_summary(a.velocity.fault_tolerance_velocity,
                                                  a.velocity.worst_case_velocity))
    doc = document("analyze", inputs, {**a.to_dict(), "summary": summary}, outputs)
    if opts.as_json:
        emit_json(doc)
        return
    _print_robot_analysis(doc)


@contextlib.contextmanager
def _writing(path: str) -> Any:
    """Say a failed write of --out with the user's path, not a temporary file's."""
    from ..outputs import OutputError

    try:
        yield
    except OutputError:
        raise
    except OSError as exc:
        raise UsageFailure(f"cannot write --out {path} ({exc.strerror or exc})") from None


def _inputs(opts: AnalyzeOptions, arm: Any, p_source: dict, q_source: dict) -> dict:
    """The ``robot``, ``probability_source`` and ``configurations`` keys of the document."""
    from ..kinematics.chain import joint_limits_table

    src = arm.source
    robot_doc = {"name": arm.chain.name, "file": src.path, "format": src.option,
                 "ee_frame": src.ee, "joints": joint_limits_table(arm.chain)}
    if src.option == "xacro":
        robot_doc["xacro_args"] = dict(src.xacro_args)
    if src.option == "links":
        robot_doc["links"] = [float(v) for v in src.links]
    if hasattr(arm.chain, "ignored_constraints_dict"):  # an MJCF model's off-chain couplings
        robot_doc["ignored_constraints"] = arm.chain.ignored_constraints_dict()
    return {"robot": robot_doc, "probability_source": p_source, "configurations": q_source}


def _analyze_robot_in_chunks(opts: AnalyzeOptions, chunks: Any, inputs: dict,
                             velocity: tuple | None = None) -> None:
    """Summary, streamed --json and --out of a chunked analysis (bounded memory); with
    ``velocity`` (limits, probabilities, k) each chunk gets its velocity measures."""
    import sys

    from ..analysis.large import ColumnWriter, SummaryAccumulator, write_json_document

    acc = SummaryAccumulator(opts.top)
    writer = None
    speeds: list[tuple[np.ndarray, np.ndarray]] = []  # F_v and its worst case, per chunk

    def consumed() -> Any:
        nonlocal writer
        for start, a in chunks:
            acc.add(start, a)
            if velocity is not None:
                a = _velocity.with_velocity(a, *velocity)
                speeds.append((a.velocity.fault_tolerance_velocity,
                               a.velocity.worst_case_velocity))
            if opts.out_file is not None:
                with _writing(opts.out_file):
                    if writer is None:
                        writer = ColumnWriter(opts.out_file, inputs["configurations"]["count"])
                    writer.add(start, a)
            yield a

    def tail() -> dict:
        out: dict[str, Any] = {"summary": acc.summary_dict(opts.threshold)}
        if speeds:
            out["summary"].update(_velocity.velocity_summary(
                np.concatenate([f for f, _ in speeds]), np.concatenate([w for _, w in speeds])))
        if writer is not None:
            with _writing(opts.out_file):
                out["columns"] = str(writer.close())
        return out

    try:
        if opts.as_json:
            first = next(consumed_iter := consumed())
            head = document("analyze", inputs, acc.head_dict())
            write_json_document(sys.stdout, head, "samples",
                                _chain_first(first, consumed_iter), tail)
            return
        for _ in consumed():
            pass
        doc = document("analyze", inputs, acc.head_dict(), tail())
    finally:
        if writer is not None:
            writer.abort()
    _print_robot_analysis(doc)


def _chain_first(first: Any, rest: Any) -> Any:
    yield first
    yield from rest


def _num(x: Any, fmt: str) -> str:
    return "n/a" if x is None or not np.isfinite(x) else format(x, fmt)


def _write_figures(out: Path, a: Any, opt: Any, threshold: float | None,
                   along: bool) -> list[str]:
    from ..plotting.analysis import analysis_figures
    from ..plotting.save import save_figures

    figures = analysis_figures(a, opt, threshold, along)
    if a.velocity is not None:  # --velocity-limits: F_v against F over the samples
        from ..plotting.analysis import measure_unit
        from ..plotting.velocity import plot_speed_against_sigma

        unit = measure_unit(a.task)
        figures[VELOCITY_FIGURE] = plot_speed_against_sigma(
            a.analysis.fault_tolerance, a.velocity.fault_tolerance_velocity,
            sigma_unit=unit, speed_unit=unit.replace("/rad", "/s"),
            title=f"F_v against F, task {a.task.name}").figure
    return [str(p) for p in save_figures(figures, out)]


def _print_robot_analysis(doc: dict) -> None:
    from rich.table import Table

    out = console()
    rb, tk, s = doc["robot"], doc["task"], doc["summary"]
    out.print(f"{rb['name'] or 'robot'} ({rb['format']}, {len(rb['joints'])} joints"
              f"{', end effector ' + rb['ee_frame'] if rb['ee_frame'] else ''}); task "
              f"{','.join(tk['rows'])} (m = {tk['m']}, redundancy {tk['redundancy']}, "
              f"L = {tk['length_scale']:g} m)", markup=False)
    ignored = rb.get("ignored_constraints") or []
    if ignored:  # an MJCF model's couplings off the chain (a gripper's fingers)
        out.print("ignored, off the chain: " + "; ".join(
            f"{c['type']} {c['kind']} {c['name'] or '(unnamed)'} of {', '.join(c['joints'])}"
            for c in ignored), markup=False)
    jt = Table(title="joints")
    for col in ("joint", "name", "lower", "upper", "unit", "probability", "weight"):
        jt.add_column(col, justify="right" if col not in ("name",) else "left")
    for j, pj, wj in zip(doc["robot"]["joints"], doc["probabilities"], doc["weights"],
                         strict=True):
        revolute = j["type"] == "revolute"  # limits as the CLI takes them: deg or m
        lim = ["-" if j[k] is None else f"{np.degrees(j[k]) if revolute else j[k]:.4g}"
               for k in ("lower", "upper")]
        jt.add_row(str(j["joint"]), j["name"], *lim, "deg" if revolute else "m",
                   f"{pj:.4g}", f"{wj:.4f}")
    out.print(jt)
    st = Table(title=f"{s['samples']} configurations")
    st.add_column("measure")
    for col in ("min", "p05", "median", "p95", "max", "mean"):
        st.add_column(col, justify="right")
    k = doc["failures"]
    rows = [("fault_tolerance", "F, eq. (3)"), ("worst_case", "worst case"),
            ("worst_case_possible", "worst case, p > 0")]
    if k == 1:
        rows.append(("efficiency", "F / bound"))
    if "fault_tolerance_velocity" in s:  # --velocity-limits
        rows += [("fault_tolerance_velocity", "F_v (speed)"),
                 ("worst_case_velocity", "worst speed")]
    for key, label in rows:
        st.add_row(label, *(_num(s[key][c], ".4g") for c in ("min", "p05", "median", "p95",
                                                               "max", "mean")))
    if k > 1:
        st.caption = f"{k} simultaneous failures over {len(doc['failure_sets'])} failure sets"
    out.print(st)
    if k == 1:
        out.print(f"optimal bound: F <= bound = sigma_1 x F*(w) = sigma_1 x "
                  f"{doc['optimal_fault_tolerance_per_sigma']:.4g}")
    else:
        out.print(f"optimal bound: none (sigma_1 F*(w) is proved for single failures only; "
                  f"bound and efficiency are null for k = {k})")
    sets = ["+".join(map(str, f["joints"])) for f in doc["failure_sets"]]
    if s["tolerant_fraction"] is not None:
        what = "every single failure" if k == 1 else f"every set of {k} failed joints"
        out.print(f"failure-tolerant fraction ({what} keeps sigma_min >= "
                  f"{s['threshold']:g}): {s['tolerant_fraction']:.4f} "
                  f"+/- {s['tolerant_fraction_stderr']:.4f}")
        if k > 1:
            worst = min(s["tolerant_fraction_per_set"], key=lambda f: f["fraction"])
            out.print(f"  weakest set: joints {'+'.join(map(str, worst['joints']))} "
                      f"({worst['fraction']:.4f})", markup=False)
    for b in s["best"][:3]:
        q = ", ".join(f"{x:.4f}" for x in b["q"])
        eff = f"efficiency {b['efficiency']:.3f}" if k == 1 else f"worst case {b['worst_case']:.4g}"
        out.print(f"best #{b['sample_index']}: F = {b['fault_tolerance']:.4g} "
                  f"({eff}), q = [{q}]", markup=False)
        if k > 1:
            low = np.argsort(b["post_failure_sigma_min"], kind="stable")[:3]
            out.print("  lowest sigma_min: " + ", ".join(
                f"{sets[j]}: {b['post_failure_sigma_min'][j]:.4g}" for j in low), markup=False)
    if "optimization" in doc:
        o = doc["optimization"]
        q = ", ".join(f"{x:.4f}" for x in o["configuration"])
        out.print(f"optimized at {o['constraint']} target: F = {o['fault_tolerance']:.4g} "
                  f"(start {o['start_fault_tolerance']:.4g}, gain {o['gain']:.4g}), "
                  f"q = [{q}]", markup=False)
        if "fault_tolerance_velocity" in o:
            out.print(f"  maximized F_v = {o['fault_tolerance_velocity']:.4g} (start "
                      f"{o['start_fault_tolerance_velocity']:.4g})", markup=False)
    for f in doc.get("figures", []):
        out.print(f"figure: {f}", markup=False)
    if doc.get("html"):
        out.print(f"3-D page: {doc['html']}", markup=False)
