"""``ftdesign design``: an optimally fault-tolerant robot for given failure probabilities.

Parsing and dispatch only. ``--robot spatial`` goes to ``_design_spatial``, ``--failures K``
with ``K > 1`` to ``_design_multi``, everything else to ``_design_single``; each runner
takes :class:`~ftdesign.cli._design_options.DesignOptions`, writes ``--urdf`` / ``--plot``
and returns the JSON document (schema ``ftdesign/design/2``, ``docs/json.md``).
"""

from __future__ import annotations

import importlib
from typing import Any

import click
import numpy as np

from ..kinematics.task import ROBOT_KINDS, robot_task
from ..limits import MAX_STARTS, check_limit, check_scale
from . import _velocity
from ._common import UsageFailure, check_plot_path, console, emit_json
from ._design_options import DesignOptions
from ._options import OutputPath, VariadicOption, floats, ints


def _options(robot: str, probabilities: tuple[str, ...] | None, sigma: float | None,
             signs: tuple[str, ...] | None, order: tuple[str, ...] | None, failures: int,
             objective: str, seed: int, starts: int | None, urdf: str | None,
             plot: str | None, mjcf: str | None = None,
             html: str | None = None) -> DesignOptions:
    p = floats(probabilities, "--probabilities")
    if not p:
        raise UsageFailure("give --probabilities P1 ... Pn (one per joint)")
    n = len(p)
    m = robot_task(robot).m
    if n <= m:
        raise UsageFailure(f"a redundant {robot} robot needs more than {m} "
                           f"joints, got {n} probabilities")
    s = ints(signs, "--signs")
    if s is not None and (len(s) != n or any(v not in (-1, 1) for v in s)):
        raise UsageFailure(f"--signs must be {n} values, each 1 or -1, got {list(signs or ())}")
    o = ints(order, "--order")
    if o is not None and sorted(o) != list(range(1, n + 1)):
        raise UsageFailure(f"--order must be a permutation of 1..{n}, got {list(order or ())}")
    if failures < 1:
        raise UsageFailure(f"--failures must be at least 1, got {failures}")
    if starts is not None and starts < 1:
        raise UsageFailure(f"--starts must be at least 1, got {starts}")
    if starts is not None:
        check_limit(starts, MAX_STARTS, "--starts", "solver starts")
    if sigma is not None:
        check_scale(sigma, "--sigma")
    check_plot_path(plot)
    return DesignOptions(
        robot=robot, probabilities=tuple(p), sigma=sigma,
        signs=None if s is None else tuple(s), order=None if o is None else tuple(o),
        failures=failures, objective=objective, seed=seed, starts=starts, urdf=urdf, plot=plot,
        mjcf=mjcf, html=html,
    )


def _runner(opts: DesignOptions) -> Any:
    if opts.robot == "spatial":
        name = "_design_spatial"
    elif opts.failures > 1:
        name = "_design_multi"
    else:
        name = "_design_single"
    try:
        return importlib.import_module(f"{__package__}.{name}")
    except ModuleNotFoundError as exc:
        if exc.name == f"{__package__}.{name}":
            what = "--robot spatial" if name == "_design_spatial" else "--failures > 1"
            raise UsageFailure(f"{what} is not available in this installation") from None
        raise


@click.command("design")
@click.option("--robot", type=click.Choice(list(ROBOT_KINDS)), required=True,
              help="Robot kind, which fixes the task the robot is designed for: planar "
                   "(task planar: x, y), positioning (task position: x, y, z) or spatial "
                   "(task full: [v; omega]); the tasks are those of 'analyze --task'.")
@click.option("--probabilities", cls=VariadicOption, required=True,
              help="Joint failure probabilities P1 ... Pn; n is their count.")
@click.option("--sigma", type=float, default=None,
              help="Singular value of the isotropic Jacobian [default: 1; sqrt(7/3) spatial].")
@click.option("--signs", cls=VariadicOption,
              help="Column signs s1 ... sn (1 or -1), a member of the design's family.")
@click.option("--order", cls=VariadicOption,
              help="Joint order j1 ... jn (a permutation of 1..n): robot joint k is input "
                   "joint j_k, with its probability.")
@click.option("--failures", type=int, default=1, show_default=True,
              help="Number of simultaneous joint failures designed for.")
@click.option("--objective", type=click.Choice(["weighted", "worst"]), default="weighted",
              show_default=True,
              help="Maximize the weighted measure F (eq. 3) or the worst-case sigma_min over "
                   "the failure sets that can occur (worst_case_possible).")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seed of the randomized solvers (spatial, several failures).")
@click.option("--starts", type=int, default=None,
              help="Number of solver starts (spatial, several failures).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document on stdout.")
@click.option("--urdf", type=OutputPath(), help="Write the robot as URDF.")
@click.option("--plot", type=OutputPath(),
              help="Draw the robot (.png, .svg or .pdf).")
@click.option("--mjcf", type=OutputPath(),
              help="Write the robot as an MJCF (MuJoCo) model: site 'tool' at the end "
                   "effector, keyframe 'design' at the design configuration.")
@click.option("--html", type=OutputPath(),
              help="Write an interactive 3-D page of the robot (one file, works offline).")
@click.option("--velocity-limits", cls=VariadicOption,
              help="Joint velocity limits V1 ... Vn (rad/s, m/s): also report how the design "
                   "fares under them, the guaranteed speed after each failure set, F_v and "
                   "its worst case (docs/velocity.md).")
def design(robot: str, probabilities: tuple[str, ...], sigma: float | None,
           signs: tuple[str, ...] | None, order: tuple[str, ...] | None, failures: int,
           objective: str, seed: int, starts: int | None, as_json: bool, urdf: str | None,
           plot: str | None, mjcf: str | None, html: str | None,
           velocity_limits: tuple[str, ...] | None) -> None:
    """Design a robot whose Jacobian at its design configuration is optimally fault
    tolerant for the given joint failure probabilities (Sections III.A-III.D), and print
    its DH table (standard DH, SI units, radians) and design configuration.

    A robot kind (--robot) names what a designed robot is built for; each kind designs for
    one task of 'analyze --task': planar -> planar, positioning -> position,
    spatial -> full."""
    opts = _options(robot, probabilities, sigma, signs, order, failures, objective, seed,
                    starts, urdf, plot, mjcf, html)
    _refuse_without_effect(robot, failures)
    limits = _velocity.velocity_limits(velocity_limits, len(opts.probabilities))
    doc = _runner(opts).run(opts)
    if limits is not None:
        doc.update(_velocity.velocity_keys(doc["jacobian"], limits, doc["probabilities"],
                                           doc["failures"]))
    if as_json:
        emit_json(doc)
    else:
        print_summary(doc)


def _refuse_without_effect(robot: str, failures: int) -> None:
    """--seed and --starts steer the randomized solvers; a planar or positioning design for
    one failure is a closed form (eq. 15/29) that uses neither (issue 25 item 10)."""
    ctx = click.get_current_context()
    typed = [o for o, name in (("--seed", "seed"), ("--starts", "starts"))
             if ctx.get_parameter_source(name) not in (click.core.ParameterSource.DEFAULT,
                                                       None)]
    if typed and robot != "spatial" and failures == 1:
        raise UsageFailure(f"{typed[0]} has no effect here: a {robot} design for one failure "
                           "is a closed form (eq. 15/29); it steers --robot spatial and "
                           "--failures K > 1")


def print_summary(doc: dict[str, Any]) -> None:
    """Readable summary: DH table, q in degrees, post-failure sigma_min, F."""
    from rich.table import Table

    out = console()
    dh = doc.get("dh", [])
    q = np.asarray(doc.get("q", []), dtype=float)
    table = Table(title=f"{doc.get('robot', '')} {len(dh)}R design (standard DH)")
    for col in ("joint", "a (m)", "alpha (deg)", "d (m)", "offset (deg)", "q (deg)"):
        table.add_column(col, justify="right")
    for i, lk in enumerate(dh):
        table.add_row(str(i + 1), f"{lk['a']:.6g}", f"{np.degrees(lk['alpha']):.4f}",
                      f"{lk['d']:.6g}", f"{np.degrees(lk['offset']):.4f}",
                      f"{np.degrees(q[i]):.4f}" if i < q.size else "")
    out.print(table)
    with np.printoptions(precision=6, suppress=True, linewidth=120):
        if doc.get("link_lengths") is not None:
            out.print(f"link lengths (m):       {np.asarray(doc['link_lengths'])}",
                      soft_wrap=True)
        if doc.get("weights") is not None:
            out.print(f"weights:                {np.asarray(doc['weights'])}", soft_wrap=True)
        if doc.get("post_failure_sigma_min") is not None:
            out.print(f"post-failure sigma_min: {np.asarray(doc['post_failure_sigma_min'])}",
                      soft_wrap=True)
    if doc.get("failures", 1) > 1 and doc.get("failure_sets"):
        sets = Table(title="post-failure sigma_min per failure set")
        for col in ("failed joints", "weight", "sigma_min"):
            sets.add_column(col, justify="right")
        for f in doc["failure_sets"]:
            sets.add_row(", ".join(map(str, f["joints"])), f"{f['weight']:.4f}",
                         f"{f['sigma_min']:.6g}")
        out.print(sets)
    if doc.get("fault_tolerance") is not None:
        out.print(f"fault tolerance F = {doc['fault_tolerance']:.6g}")
    if doc.get("worst_case") is not None:
        out.print(f"worst case        = {doc['worst_case']:.6g} (all failure sets)")
    if doc.get("worst_case_possible") is not None:
        out.print(f"worst possible    = {doc['worst_case_possible']:.6g} (failure sets that "
                  f"can occur, weight > 0)")
    if doc.get("fault_tolerance_velocity") is not None:
        with np.printoptions(precision=6, suppress=True, linewidth=120):
            out.print(f"guaranteed speed per failure set: {np.asarray(doc['guaranteed_speed'])}",
                      soft_wrap=True)
        out.print(f"F_v = {doc['fault_tolerance_velocity']:.6g}, worst case "
                  f"{doc['worst_case_velocity']:.6g} (velocity limits "
                  f"{doc['velocity_limits']['upper']})", soft_wrap=True)
    if doc.get("exact") is not None:
        out.print(f"exact: {doc['exact']} (residual {doc.get('residual', float('nan')):.2g})")
    if doc.get("verification_error") is not None:
        out.print(f"verified: |J(q) - J_target| = {doc['verification_error']:.2g}")
    for key in ("urdf", "plot", "mjcf", "html"):
        if doc.get(key):
            out.print(f"wrote {doc[key]}", markup=False)
