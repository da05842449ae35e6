"""Beyond the paper: finishing the task after a failure (task completion, docs/task.md)."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ...arm import arm_from_chain, arm_from_links
from ...completion import (
    REASONS,
    check_path,
    check_tracking,
    evaluate_trajectory,
    forward_points,
    plan_trajectory,
    recovery_trajectory,
    task_completion,
)
from ...completion.placement import place_spatial
from ...completion.spatial import targets_from_path, verify_recovery
from ...completion.spatial_plan import check_spatial_tracking, evaluate_spatial, plan_spatial
from ...ftw import failure_tolerant_workspace
from ...ftw.literature import LOCAL_DESIGNS
from ...interop.dh import dh_chain
from ...kinematics import DHLink, DHRobot
from ...paper_data import FIG1_PROBABILITIES
from ...plotting.completion import plot_completion_convergence, plot_recoverable, plot_task_path
from ...tolerances import ATOL_COMPLETION_FK, ATOL_COMPLETION_STEP, ATOL_EXACT_CONSTRUCTION
from ..core import ReportContext, ResultRow, SectionResult

SECTION_ID = "V.C"
TITLE = "Beyond the paper: finishing the task after a failure"
ORDER = 90

#: Not a paper figure: keeps the coverage table from reading "Fig. 1" in the captions.
WHERE = "beyond the paper"

#: Per mode: waypoints of the seam, self-motion samples per waypoint, random starts of
#: the placement search, the sample counts of the convergence figure, the grid of the
#: reliability map drawn under the path (None: the arm alone, quick mode's CPU budget), the
#: 7R's waypoints and samples, and its placement search (random starts, coarse plans).
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"waypoints": 60, "samples": 90, "starts": 0, "convergence": (90,),
              "map_resolution": None, "spatial": (16, 8), "spatial_place": (0, 3)},
    "default": {"waypoints": 60, "samples": 180, "starts": 2,
                "convergence": (45, 90, 180, 360), "map_resolution": 128,
                "spatial": (30, 16), "spatial_place": (4, 24)},
    "full": {"waypoints": 100, "samples": 360, "starts": 8,
             "convergence": (90, 180, 360, 720), "map_resolution": 192,
             "spatial": (60, 32), "spatial_place": (8, 40)},
}

#: The arm: the paper's Fig. 1 design for equal failure probabilities (total length 1).
DESIGN = "Fig. 1, equal"

#: Its physical joint ranges C, degrees (a real arm's stops; the paper has none).
JOINT_LIMITS_DEG = ((-170.0, 170.0), (-150.0, 150.0), (-150.0, 150.0))

#: Largest joint step between consecutive waypoints, degrees.
MAX_STEP_DEG = 8.0

#: The 7R: an anthropomorphic spherical-shoulder, spherical-wrist arm (standard DH, the
#: geometry of a KUKA LBR iiwa 7 R800), a, alpha, d per joint (metres, radians).
SRS_7R = ((0.0, -np.pi / 2, 0.34), (0.0, np.pi / 2, 0.0), (0.0, np.pi / 2, 0.4),
          (0.0, -np.pi / 2, 0.0), (0.0, -np.pi / 2, 0.4), (0.0, np.pi / 2, 0.0),
          (0.0, 0.0, 0.126))

#: Its physical joint ranges C, +- degrees.
SRS_LIMITS_DEG = (170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0)

#: The configuration at the middle of its seam, radians.
SRS_MIDDLE = (0.0, 0.6, 0.0, -1.2, 0.0, 0.8, 0.0)

#: Largest joint step of the 7R between waypoints, degrees.
SRS_MAX_STEP_DEG = 10.0


def seam(K: int) -> np.ndarray:
    """The path: a curved seam of ``K`` waypoints through the arm's workspace, metres."""
    s = np.linspace(0.0, 1.0, K)
    return np.stack([0.8 - 1.0 * s, 0.15 + 0.45 * np.sin(np.pi * s)], axis=1)


def _row(item: str, want: str, got: str, tolerance: str, ok: bool,
         gap: float | None = None) -> ResultRow:
    return ResultRow(SECTION_ID, WHERE, item, want, got, tolerance, bool(ok), gap)


def _recoveries_row(track, path, result, name: str) -> ResultRow:
    """Every recoverable lock of ``result`` has a recovery that finishes the path (FK,
    frozen joint, step bound, C), and no lost lock has one."""
    X = path.waypoints
    C = track.lower, track.upper
    found = verified = lost_with_motion = 0
    worst = 0.0
    S = result.recoverable
    for k, i in np.argwhere(np.ones_like(S[:-1])):
        rec = recovery_trajectory(track, X, int(i), result.trajectory[k], int(k))
        if not S[k, i]:
            lost_with_motion += rec is not None
            continue
        if rec is None:
            continue
        found += 1
        miss = float(np.max(np.linalg.norm(forward_points(track.lengths, rec) - X[k:], axis=1)))
        worst = max(worst, miss)
        steps = np.abs(np.diff(rec, axis=0))
        held = np.mod(rec - np.where(np.isfinite(C[0]), C[0], 0.0), 2 * np.pi) \
            + np.where(np.isfinite(C[0]), C[0], 0.0)
        ok = (miss <= ATOL_COMPLETION_FK
              and np.all(np.abs(rec[:, i] - rec[0, i]) <= ATOL_COMPLETION_STEP)
              and np.all(steps <= track.max_step + ATOL_COMPLETION_STEP)
              and np.all(held <= C[1] + ATOL_COMPLETION_STEP))
        verified += bool(ok)
    counted = int(S[:-1].sum())
    return _row(f"{name}: every lock counted in P has a recovery motion that finishes the path "
                "(forward kinematics, joint frozen, steps, C), and no lost lock has one",
                f"{counted} recoveries, 0 lost locks with one",
                f"{verified} of {found} found verified ({counted} counted), {lost_with_motion} "
                f"lost with one; largest miss {worst:.1e} m",
                f"FK {ATOL_COMPLETION_FK:g} m",
                verified == found == counted and lost_with_motion == 0, worst)


def _convergence(arm, path, counts, max_step, run_samples, plan) -> tuple[list[int], list[float]]:
    done, values = [], []
    for n in counts:
        if n == run_samples:
            p = plan.probability
        else:
            try:
                p = task_completion(arm, path, max_step=max_step, samples=n).probability
            except ValueError:  # too coarse for a trajectory within the step bound
                continue
        done.append(int(n))
        values.append(float(p))
    return done, values


def _figures(ctx, cfg, arm, path, naive, plan, placed, convergence):
    ftw = None if cfg["map_resolution"] is None else failure_tolerant_workspace(
        arm, resolution=cfg["map_resolution"])
    under = {"workspace": ftw, "lengths": arm.link_lengths}
    fig = Figure(figsize=(12.4, 5.6), layout="constrained")
    a, b = fig.subplots(1, 2)
    plot_task_path(naive, path, a, **under)
    a.set_title(f"first feasible trajectory: P(complete) = {naive.probability:.3f}", fontsize=9)
    plot_task_path(plan, path, b, **under)
    b.set_title(f"planned trajectory: P(complete) = {plan.probability:.3f}", fontsize=9)
    strips = Figure(figsize=(7.5, 6.4), layout="constrained")
    s1, s2 = strips.subplots(2, 1)
    plot_recoverable(naive, s1)
    s1.set_ylabel("locked joint (fraction)")
    s1.set_title(f"first feasible trajectory: S_i(k), P(complete) = {naive.probability:.3f}",
                 fontsize=9)
    plot_recoverable(plan, s2)
    s2.set_ylabel("locked joint (fraction)")
    _one_legend(strips, (s1, s2))
    s2.set_title(f"planned trajectory: S_i(k), P(complete) = {plan.probability:.3f}",
                 fontsize=9)
    design = "the paper's Fig. 1 design for equal probabilities"
    where = "in the workspace" if ftw is None else "over the reliability map"
    refs = [
        ctx.save_figure(fig, "s7_task_paths", f"The seam {where} of {design}, "
                        "each waypoint coloured by sum_i w_i S_i(k), the chance of finishing "
                        "when a joint locks there: the first feasible trajectory (left) and "
                        "the plan that maximizes P(complete) (right), the arm at the first "
                        "waypoint", where=WHERE),
        ctx.save_figure(strips, "s7_task_recoverable", "S_i(k) along the seam: green where a "
                        "lock of joint i at waypoint k is recovered, else coloured by why the "
                        "task is lost; each joint's completion fraction in the labels",
                        where=WHERE),
    ]
    if ftw is not None:  # not in quick mode (its CPU budget)
        refs.append(ctx.save_figure(_placed_figure(placed, under),
                                    "s7_task_placed", "The seam at the placement that "
                                    "maximizes the planned P (turned about its centroid and "
                                    "moved), with its plan", where=WHERE))
    if len(convergence[0]) >= 2:
        refs.append(ctx.save_figure(plot_completion_convergence(*convergence).figure,
                                    "s7_task_convergence", "The planned P(complete) against "
                                    "the self-motion samples per waypoint", where=WHERE))
    return refs


def srs_arm():
    """The 7R arm (full task, equal probabilities) of the spatial part."""
    lim = np.radians(SRS_LIMITS_DEG)
    robot = DHRobot(tuple(DHLink(a, alpha, d) for a, alpha, d in SRS_7R), name="SRS 7R")
    return arm_from_chain(dh_chain(robot, -lim, lim), probabilities=[1.0] * len(SRS_7R),
                          task="full")


def pose_seam(chain, K: int) -> np.ndarray:
    """A seam of ``K`` poses ``(x y z, rotation vector)``: the tool keeps the orientation it
    has at :data:`SRS_MIDDLE` while its point sweeps 0.6 m sideways on a gentle arc."""
    from scipy.spatial.transform import Rotation

    T = np.asarray(chain.forward_kinematics(np.array(SRS_MIDDLE)), dtype=float)
    s = np.linspace(-1.0, 1.0, K)
    P = T[:3, 3] + np.stack([0.05 * np.sin(np.pi * s), 0.3 * s, 0.05 * np.cos(np.pi * s)],
                            axis=1)
    return np.hstack([P, np.tile(Rotation.from_matrix(T[:3, :3]).as_rotvec(), (K, 1))])


def spatial_rows(track, path, naive, plan, again) -> list[ResultRow]:
    """The 7R's rows: both bounds ordered, the plan against the first feasible trajectory
    and against its own evaluation, and every counted recovery verified by FK."""
    targets = targets_from_path(path.waypoints, full=True)
    counted = int(plan.recoverable[:-1].sum())
    bad = sum(verify_recovery(track, targets, plan.trajectory[k], i, k, rec) != -1
              for (i, k), rec in (plan.recoveries or {}).items())
    held = len(plan.recoveries or {})
    gap = abs(plan.probability - again.probability)
    name = "7R, full task"
    return [
        _row(f"{name}: lower <= upper bound, first feasible trajectory and plan",
             "lower <= upper", f"[{naive.probability:.4f}, {naive.probability_upper:.4f}], "
             f"[{plan.probability:.4f}, {plan.probability_upper:.4f}]", "order",
             naive.probability <= naive.probability_upper
             and plan.probability <= plan.probability_upper),
        _row(f"{name}: the plan's lower bound beats the first feasible trajectory's (the plan "
             "for zero weights)", ">= the first feasible",
             f"{plan.probability:.4f} >= {naive.probability:.4f} "
             f"(+{plan.probability - naive.probability:.4f})", "exact on the samples",
             plan.probability >= naive.probability - ATOL_EXACT_CONSTRUCTION,
             plan.probability - naive.probability),
        _row(f"{name}: the plan's lower bound equals its trajectory evaluated afresh",
             f"{plan.probability:.6f}", f"{again.probability:.6f}",
             f"abs {ATOL_EXACT_CONSTRUCTION:g}", gap <= ATOL_EXACT_CONSTRUCTION, gap),
        _row(f"{name}: every lock counted in the lower bound holds a recovery that the "
             "chain's forward kinematics verifies (pose, joint frozen, steps, C)",
             f"{counted} verified", f"{held - bad} of {held} verified ({counted} counted)",
             f"FK {ATOL_COMPLETION_FK:g}", bad == 0 and held == counted, float(bad)),
    ]


def _spatial_part(ctx, cfg):
    """The 7R: rows, the strip-chart figure, and the text (both bounds)."""
    K, samples = cfg["spatial"]
    arm = srs_arm()
    path = check_path(pose_seam(arm.chain, K), dim=6)
    track = check_spatial_tracking(arm.chain, task="full", physical_limits=arm.physical_limits,
                                   artificial_limits=arm.limits_A,
                                   max_step=np.radians(SRS_MAX_STEP_DEG), samples=samples,
                                   seed=ctx.seed)
    w = arm.weights
    first = plan_spatial(track, path, np.zeros(arm.n))
    naive = evaluate_spatial(track, path, first.trajectory, w)
    plan = plan_spatial(track, path, w)
    again = evaluate_spatial(track, path, plan.trajectory, w)
    rows = spatial_rows(track, path, naive, plan, again)
    starts, budget = cfg["spatial_place"]
    placed = place_spatial(arm, path, max_step=np.radians(SRS_MAX_STEP_DEG), samples=samples,
                           starts=starts, budget=budget, seed=ctx.seed)
    rows += placement_rows(path, plan, placed)
    pl = placed.placement
    held = len(plan.recoveries or {})
    reach = _shoulder_wrist(path)
    strips = Figure(figsize=(7.5, 9.0), layout="constrained")
    s1, s2, s3 = strips.subplots(3, 1)
    for ax, res, label in ((s1, naive, "first feasible trajectory"), (s2, plan, "plan"),
                           (s3, placed, "plan at the best placement")):
        plot_recoverable(res, ax)
        ax.set_ylabel("locked joint (fraction)")
        ax.set_title(f"7R, {label}: S_i(k) of the lower bound, P in [{res.probability:.3f}, "
                     f"{res.probability_upper:.3f}]", fontsize=9)
    _one_legend(strips, (s1, s2, s3))
    fig = ctx.save_figure(strips, "s7_task_7r_recoverable", "The 7R tracking poses along its "
                          "seam: S_i(k) of the lower bound (a recovery found and verified) for "
                          "the first feasible trajectory, for the plan, and for the plan "
                          "at the best placement", where=WHERE)
    text = f"""
**A 7R arm.** An anthropomorphic 7R (standard DH, spherical shoulder and wrist, the geometry
of a KUKA LBR iiwa 7 R800; C = +-{', '.join(f'{v:g}' for v in SRS_LIMITS_DEG)} deg, equal
probabilities) tracks a seam of {K} poses (the tool's orientation fixed, its point moving
0.6 m sideways), maximum step {SRS_MAX_STEP_DEG:g} deg, {samples} self-motion samples per
waypoint. With one joint locked, six are left for a six-dimensional task, so a lock is not
always recoverable. For spatial arms S_i(k) is bounded: the lower bound counts a lock only
when a recovery was found and verified by the chain's forward kinematics; the upper bound
loses it only where a later pose is proven out of the locked arm's reach.

- First feasible trajectory: P(complete) in [{naive.probability:.4f},
  {naive.probability_upper:.4f}].
- Plan: P(complete) in [**{plan.probability:.4f}**, {plan.probability_upper:.4f}]
  ({held} recoveries held, each checked by forward kinematics in the rows).
- A locked elbow (joint 4) fixes the distance from the shoulder (axes 1-3 meet) to the
  wrist centre (axes 5-7 meet); along the seam that distance runs from {reach[0]:.3f} to
  {reach[1]:.3f} m, so those locks are truly lost. The lower bound counts them lost; the
  upper bound, whose reach shells prove only what is beyond the locked arm's reach, cannot.
- Placing the seam (a rigid motion: its centroid moved to ({pl.centre[0]:.3f},
  {pl.centre[1]:.3f}, {pl.centre[2]:.3f}) m and the poses turned {np.degrees(pl.rotation):.1f}
  deg about the vertical through it; {len(pl.starts)} starts, {pl.evaluations} coarse plans,
  seed {pl.seed}) gives P(complete) in [**{placed.probability:.4f}**,
  {placed.probability_upper:.4f}] (+{pl.gain:.4f} on the lower bound, which the search
  maximizes: only verified recoveries count).
"""
    params = {"arm": "SRS 7R (standard DH)", "dh": [list(r) for r in SRS_7R],
              "joint_limits_deg": list(SRS_LIMITS_DEG), "task": "full", "waypoints": K,
              "samples": samples, "max_step_deg": SRS_MAX_STEP_DEG,
              "placement_starts": starts, "placement_budget": budget}
    return rows, [fig], text, params


def _placement_rows(prefix: str, suffix: str, plan, placed) -> list[ResultRow]:
    """A placement search's two rows: its baseline is the plan at the given placement, and
    the best placement is never worse than it."""
    pl = placed.placement
    gap = abs(pl.baseline - plan.probability)
    return [
        _row(f"{prefix}the placement search starts from the given placement: its baseline is "
             f"the plan there{suffix}", f"{plan.probability:.6f}", f"{pl.baseline:.6f}",
             f"abs {ATOL_EXACT_CONSTRUCTION:g}", gap <= ATOL_EXACT_CONSTRUCTION, gap),
        _row(f"{prefix}the best placement ({len(pl.starts)} starts, seed {pl.seed}) is never "
             f"worse than the given one{suffix}", ">= the plan",
             f"{placed.probability:.4f} >= {plan.probability:.4f} (+{pl.gain:.4f})",
             "exact on the samples",
             placed.probability >= plan.probability - ATOL_EXACT_CONSTRUCTION, pl.gain),
    ]


def placement_rows(path, plan, placed) -> list[ResultRow]:
    """The 7R's placement: its baseline is the plan at the given placement, the best one is
    never worse, and the placed seam is the given one moved rigidly (the same distances
    between waypoints and the same relative orientations)."""
    from scipy.spatial.transform import Rotation

    pl = placed.placement
    X, Y = path.waypoints, placed.path.waypoints
    dist = np.abs(np.linalg.norm(X[:, None, :3] - X[None, :, :3], axis=-1)
                  - np.linalg.norm(Y[:, None, :3] - Y[None, :, :3], axis=-1)).max()
    rx, ry = Rotation.from_rotvec(X[:, 3:6]), Rotation.from_rotvec(Y[:, 3:6])
    turn = (ry * rx.inv()).as_rotvec()
    expect = np.tile([0.0, 0.0, pl.rotation], (len(X), 1))
    twist = float(np.abs((turn - expect + np.pi) % (2 * np.pi) - np.pi).max())
    rigid = max(float(dist), twist)
    return [
        *_placement_rows("7R: ", " (lower bound)", plan, placed),
        _row("7R: the placed seam is the given one moved rigidly (distances between "
             "waypoints, every pose turned by the yaw about z)", "0 (metres, radians)",
             f"{rigid:.1e}", f"abs {ATOL_COMPLETION_FK:g}", rigid <= ATOL_COMPLETION_FK,
             rigid),
    ]


def _shoulder_wrist(path) -> tuple[float, float]:
    """Smallest and largest shoulder-to-wrist-centre distance along the 7R's pose seam."""
    from scipy.spatial.transform import Rotation

    X = path.waypoints
    tool = Rotation.from_rotvec(X[:, 3:6]).as_matrix()[:, :, 2]
    wrist = X[:, :3] - SRS_7R[-1][2] * tool
    d = np.linalg.norm(wrist - np.array([0.0, 0.0, SRS_7R[0][2]]), axis=1)
    return float(d.min()), float(d.max())


def _one_legend(fig, axes) -> None:
    """One legend of the strips' statuses below them (each axes' own is removed)."""
    handles = {}
    for ax in axes:
        legend = ax.get_legend()
        for h, t in zip(legend.legend_handles, legend.get_texts(), strict=True):
            handles.setdefault(t.get_text(), h)
        legend.remove()
    fig.legend(list(handles.values()), list(handles), loc="outside lower center",
               ncol=len(handles), fontsize=8, frameon=False)


def _placed_figure(placed, under):
    ax = plot_task_path(placed, placed.path, **under)
    pl = placed.placement
    ax.set_title(f"the seam placed (turned {np.degrees(pl.rotation):.1f} deg, moved), planned: "
                 f"P(complete) = {placed.probability:.3f}", fontsize=9)
    return ax.figure


def run(ctx: ReportContext) -> SectionResult:
    cfg = SETTINGS[ctx.mode]
    lengths = LOCAL_DESIGNS[DESIGN]
    C = np.radians(JOINT_LIMITS_DEG)
    arm = arm_from_links(lengths, probabilities=FIG1_PROBABILITIES["equal"],
                         physical_limits=C)
    path = check_path(seam(cfg["waypoints"]), dim=2)
    max_step = float(np.radians(MAX_STEP_DEG))
    track = check_tracking(lengths, physical_limits=C, max_step=max_step,
                           samples=cfg["samples"])
    w = arm.weights
    first = plan_trajectory(track, path, np.zeros(arm.n))
    naive = evaluate_trajectory(track, path, first.trajectory, w)
    plan = task_completion(arm, path, max_step=max_step, samples=cfg["samples"])
    again = evaluate_trajectory(track, path, plan.trajectory, w)
    placed = task_completion(arm, path, max_step=max_step, samples=cfg["samples"], place=True,
                             starts=cfg["starts"], seed=ctx.seed)
    convergence = _convergence(arm, path, cfg["convergence"], max_step, cfg["samples"], plan)

    rows = _planar_rows(track, path, naive, plan, again, placed, convergence)
    figures = _figures(ctx, cfg, arm, path, naive, plan, placed, convergence)
    spatial_rows, spatial_figures, spatial_text, spatial_params = _spatial_part(ctx, cfg)
    rows += spatial_rows
    figures += spatial_figures
    text = _text(ctx, cfg, lengths, path, naive, plan, placed, spatial_text)
    params = {"mode": ctx.mode, "seed": ctx.seed, "design": DESIGN,
              "link_lengths": [float(v) for v in lengths],
              "probabilities": list(FIG1_PROBABILITIES["equal"]),
              "joint_limits_deg": [list(p) for p in JOINT_LIMITS_DEG],
              "max_step_deg": MAX_STEP_DEG, "waypoints": path.size,
              "samples": cfg["samples"], "starts": cfg["starts"],
              "convergence_samples": convergence[0], "map_resolution": cfg["map_resolution"],
              "spatial": spatial_params}
    return SectionResult(SECTION_ID, TITLE, text=text, rows=rows, figures=figures,
                         parameters=params)


def _planar_rows(track, path, naive, plan, again, placed, convergence) -> list[ResultRow]:
    """The planar part's checks: the plan's value, against the first feasible trajectory and
    the placement, its recoveries, the convergence with the samples."""
    gap_eval = abs(plan.probability - again.probability)
    rows = [
        _row("the plan's P(complete) equals P of its trajectory evaluated afresh (S_i(k) "
             "searched again from its configurations)", f"{plan.probability:.6f}",
             f"{again.probability:.6f}", f"abs {ATOL_EXACT_CONSTRUCTION:g}",
             gap_eval <= ATOL_EXACT_CONSTRUCTION, gap_eval),
        _row("the plan beats the first feasible trajectory through the same samples (the "
             "plan for zero weights, evaluated with the real ones)", ">= the first feasible",
             f"{plan.probability:.4f} >= {naive.probability:.4f} "
             f"(+{plan.probability - naive.probability:.4f})", "exact on the samples",
             plan.probability >= naive.probability - ATOL_EXACT_CONSTRUCTION,
             plan.probability - naive.probability),
        *_placement_rows("", "", plan, placed),
        _recoveries_row(track, path, plan, "plan"),
        _recoveries_row(track, path, naive, "first feasible trajectory"),
    ]
    if len(convergence[0]) >= 2:
        finest = convergence[1][-1]
        rows.append(_row(f"planned P against the samples per waypoint "
                         f"({', '.join(map(str, convergence[0]))})",
                         "no published value (beyond the paper)",
                         ", ".join(f"{p:.4f}" for p in convergence[1]),
                         "finding (in [0, 1]); gap of the run to the finest "
                         f"{finest - plan.probability:+.4f}",
                         all(0.0 <= p <= 1.0 for p in convergence[1]),
                         finest - plan.probability))
    return rows


def _text(ctx, cfg, lengths, path, naive, plan, placed, spatial_text) -> str:
    """The section's text, from the planar results and the spatial part's text."""
    pl = placed.placement
    lost = {REASONS[r]: int(c) for r, c in zip(*np.unique(
        plan.reasons[:-1][~plan.recoverable[:-1]], return_counts=True), strict=True)}
    per_joint = ", ".join(f"joint {i + 1}: {f:.3f}" for i, f in enumerate(plan.per_joint))
    lo = ", ".join(f"[{a:g}, {b:g}]" for a, b in JOINT_LIMITS_DEG)
    return f"""
The failure-tolerant workspace says where an arm still works after a joint locks, point by
point. A task asks more: the arm follows a path, one joint may lock at any moment of it,
and then the rest of the path must be tracked continuously with that joint frozen. This is
the question of Xie & Maciejewski, "Maximizing the probability of task completion for
redundant robots experiencing locked joint failures" (IEEE T-RO 38(1), 2022), computed by
`ftdesign task` (docs/task.md): S_i(k) = 1 when, with joint i frozen at q_i(k), the other
joints can track x_(k+1) ... x_(K-1) from q_k with steps of at most the maximum step inside
C, and P(complete) = sum_i w_i sum_k tau_k S_i(k). For a planar 3R arm S_i(k) is exact on the
waypoints (the locked arm is a 2R arm with at most two configurations per waypoint); the
plan maximizes P by dynamic programming over the self-motion samples.

The arm is the paper's Fig. 1 design for equal failure probabilities (links
{', '.join(f'{v:.4f}' for v in lengths)}, total length 1, w = 1/3 each), with joint stops
C = {lo} deg; the path is a curved seam of {path.size} waypoints through its workspace, the
maximum step {MAX_STEP_DEG:g} deg, {cfg['samples']} self-motion samples per waypoint (each
with both elbow branches).

- The first trajectory that tracks the seam within C and the step bound (the plan for zero
  weights) finishes the task with P(complete) = {naive.probability:.4f}.
- The plan raises that to **{plan.probability:.4f}** ({per_joint}); the locks it still loses:
  {', '.join(f'{c} x {r}' for r, c in lost.items()) or 'none'}.
- Moving the seam (turned by {np.degrees(pl.rotation):.1f} deg about its centroid, the
  centroid to ({pl.centre[0]:.3f}, {pl.centre[1]:.3f}) m; {len(pl.starts)} starts,
  {pl.evaluations} coarse plans) gives **{placed.probability:.4f}** (+{pl.gain:.4f}).

The reliability map under the path is not the same question. It counts a point as tolerant
of joint i when the point stays reachable whatever angle in A the joint locks at, point by
point; the task needs only the angle the trajectory holds when the joint locks, but then
the whole rest of the path, continuously and within the step bound. So a seam can finish
with certainty where the map is dark, and fail where it is bright.

The same run with `ftdesign task --html FILE` writes a 3-D page that animates the plan
along the seam and locks a chosen joint at the current waypoint: it plays the recovery
motion, or marks the waypoint where the task is lost and says why.

{spatial_text}
Mode `{ctx.mode}`, seed {ctx.seed}.
"""
