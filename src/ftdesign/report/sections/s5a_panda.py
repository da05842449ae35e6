"""Beyond the paper: the Panda's artificial limits (a real arm, docs/workspace.md).

The Franka Emika Panda as the standard DH table that ftdesign ships
(:func:`ftdesign.interop.examples.panda_dh`, no optional extra): A = C, the "middle 30 %
of each range" heuristic, the A optimized for each objective, and a required box.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from ...arm import arm_from_chain
from ...ftw import (
    FailureTolerantWorkspace,
    LimitOptimization,
    SpatialLimitSearch,
    evaluate_tasks,
    failure_tolerant_workspace,
    optimize_limits,
)
from ...ftw.spatial import box_lattice
from ...interop.examples import panda_dh
from ...kinematics import DHRobot, forward_kinematics
from ...plotting.ftw_spatial import (
    AXES,
    plot_reliability_slice,
    plot_set_slice,
    slice_point,
    spatial_sets_figure,
)
from ..core import ReportContext, ResultRow, SectionResult

SECTION_ID = "V.A"
TITLE = "Beyond the paper: the Panda's artificial limits (a real arm)"
ORDER = 75

#: Not a paper figure: keeps the coverage table from reading a figure number in captions.
WHERE = "beyond the paper"

#: Per mode: the final grid (voxels along the longest edge) and lock angles of every
#: evaluation, the optimizer's search (:class:`~ftdesign.ftw.SpatialLimitSearch` fields
#: besides those two), the required box's lattice points per edge (None: not run, quick
#: mode's CPU budget) and the figures (quick: one figure of two z slices).
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"resolution": 8, "lock_samples": 3,
              "search": {"search_resolution": 6, "refine_resolution": 8, "lattice": 3,
                         "maxiter": 2, "popsize": 2, "starts": 1, "sweeps": 1,
                         "points_per_voxel": 4},
              "box_points": None, "figures": "z slices"},
    "default": {"resolution": 24, "lock_samples": 9,
                "search": {"search_resolution": 12, "refine_resolution": 16, "lattice": 7,
                           "maxiter": 6, "popsize": 4, "starts": 1, "sweeps": 1},
                "box_points": 2, "figures": "all"},
    "full": {"resolution": 64, "lock_samples": 17, "search": {}, "box_points": 5,
             "figures": "all"},
}

#: The heuristic: the middle 30 % of each physical range.
MIDDLE_FRACTION = 0.3

#: |FTW| of the heuristic at 64^3 voxels with 17 lock angles, m^3 (docs/workspace.md, the
#: URDF chain of example-robot-data; issue 23).
HEURISTIC_FTW_64 = 0.379

#: The required box X0 X1 Y0 Y1 Z0 Z1, metres: docs/workspace.md's 10 cm box around the tool
#: point at the middle of the ``ftw`` optimum.
REQUIRED_BOX = (0.05, 0.15, -0.05, 0.05, 0.9, 1.0)

#: The elbow (joint 4, 0-based 3) and the links from the base to the wrist point (the
#: origin of frame 5, on the joint-6 axis).
ELBOW = 3
TO_WRIST = 5

#: Elbow angles sampled over C_4 for the shoulder-wrist distance of the A = C row.
ELBOW_SAMPLES = 721


def middle_of_ranges(C: NDArray[np.float64], fraction: float) -> NDArray[np.float64]:
    """The middle ``fraction`` of each range of ``C`` (n, 2), radians."""
    mid, half = C.mean(axis=1), fraction * (C[:, 1] - C[:, 0]) / 2
    return np.stack([mid - half, mid + half], axis=1)


def elbow_shells(chain) -> tuple[float, float, float]:
    """Why T_4(C) is empty: the shoulder-wrist distance over C_4 and the wrist-tool reach.

    Joints 1-3 turn about axes through the shoulder (the origin of frame 1), so the
    distance D from the shoulder to the wrist point depends on the elbow angle alone, and
    the tool point lies at the fixed distance r from the wrist point whatever joints 6 and 7
    do. A point survives every elbow lock only if max D - r <= |x - shoulder| <= min D + r,
    so T_4 is empty when max D - min D > 2 r. D is sampled on :data:`ELBOW_SAMPLES` angles,
    which can only make its range smaller (the conclusion "empty" stays safe).

    Returns
    -------
    (float, float, float)
        min D, max D and r, metres.
    """
    robot = chain.robot
    head = DHRobot(robot.links[:TO_WRIST], base=robot.base)
    q = np.zeros((ELBOW_SAMPLES, TO_WRIST))
    q[:, ELBOW] = np.linspace(chain.lower[ELBOW], chain.upper[ELBOW], ELBOW_SAMPLES)
    shoulder = forward_kinematics(DHRobot(robot.links[:1], base=robot.base), q[:, :1])[:, :3, 3]
    D = np.linalg.norm(forward_kinematics(head, q)[:, :3, 3] - shoulder, axis=1)
    q7 = np.random.default_rng(0).uniform(chain.lower, chain.upper, (16, chain.n))
    wrist = forward_kinematics(head, q7[:, :TO_WRIST])[:, :3, 3]
    reach = np.linalg.norm(chain.forward_kinematics(q7)[:, :3, 3] - wrist, axis=1)
    return float(D.min()), float(D.max()), float(reach.mean())


@dataclass(frozen=True)
class PandaRuns:
    """What the section computed (its rows are pure functions of it).

    Attributes
    ----------
    C, heuristic : FailureTolerantWorkspace
        A = C and the middle-30 % heuristic, at the mode's grid.
    ftw, expected : LimitOptimization
        The optimized A for |FTW| and for R (final evaluation at the same grid).
    tasks : LimitOptimization or None
        The ``tasks`` objective on the required box's lattice, its points required.
    heuristic_tasks : TaskEvaluation or None
        P(X, A) of the heuristic at the same lattice.
    box : ndarray, shape (k, 3), or None
    spacing : list of float
    shells : (float, float, float)
        :func:`elbow_shells`.
    """

    C: FailureTolerantWorkspace
    heuristic: FailureTolerantWorkspace
    ftw: LimitOptimization
    expected: LimitOptimization
    tasks: LimitOptimization | None
    heuristic_tasks: Any
    box: NDArray[np.float64] | None
    spacing: list[float]
    shells: tuple[float, float, float]


def compute(cfg: dict[str, Any], seed: int, progress=None) -> PandaRuns:
    """Every computation of the section, at the settings ``cfg`` (one of :data:`SETTINGS`)."""
    step = progress or (lambda done, total: None)
    chain = panda_dh()
    C = np.stack([chain.lower, chain.upper], axis=1)
    H = middle_of_ranges(C, MIDDLE_FRACTION)
    kw = {"resolution": cfg["resolution"], "lock_samples": cfg["lock_samples"], "seed": seed}
    total = 6 if cfg["box_points"] else 4
    step(0, total)
    at_c = failure_tolerant_workspace(arm_from_chain(chain), **kw)
    step(1, total)
    heuristic = failure_tolerant_workspace(arm_from_chain(chain, artificial_limits=H), **kw)
    step(2, total)
    search = SpatialLimitSearch(**kw, **cfg["search"])
    arm = arm_from_chain(chain)
    best = {}
    for k, objective in enumerate(("ftw", "expected")):
        best[objective] = optimize_limits(arm, objective=objective, search=search)
        step(3 + k, total)
    tasks = heuristic_tasks = box = None
    spacing: list[float] = []
    if cfg["box_points"]:
        box, spacing = box_lattice(REQUIRED_BOX, cfg["box_points"])
        tasks = optimize_limits(arm, objective="tasks", tasks=box, require=box, search=search)
        heuristic_tasks = evaluate_tasks(arm_from_chain(chain, artificial_limits=H), box,
                                         lock_samples=cfg["lock_samples"], seed=seed)
        step(total, total)
    return PandaRuns(at_c, heuristic, best["ftw"], best["expected"], tasks, heuristic_tasks,
                     box, spacing, elbow_shells(chain))


def _row(item: str, want: str, got: str, tolerance: str, ok: bool,
         gap: float | None = None) -> ResultRow:
    return ResultRow(SECTION_ID, WHERE, item, want, got, tolerance, bool(ok), gap)


def _ratio(a: float, b: float) -> float:
    """``a / b``, infinite for ``b = 0`` (a factor over an empty set)."""
    return a / b if b > 0 else float("inf")


def _iv(pair) -> str:
    return f"[{pair[0]:.3f}, {pair[1]:.3f}]"


def _intervals(r: FailureTolerantWorkspace):
    return r.budget.intervals


def rows(runs: PandaRuns, mode: str) -> list[ResultRow]:
    """The section's checks, from what :func:`compute` returned."""
    C, H = runs.C, runs.heuristic
    iv_c, iv_h = _intervals(C), _intervals(H)
    d_lo, d_hi, r = runs.shells
    t4 = float(C.tolerant_measure[ELBOW])
    empty = d_hi - d_lo > 2 * r
    out = [
        _row("A = C: T_4 (the elbow locked anywhere in C_4) and so FTW(C) are empty: the "
             "shoulder-wrist distance D over C_4 spans more than twice the wrist-tool reach r "
             "(closed form), no voxel is marked, and both intervals reach down to 0",
             f"D in [{d_lo:.4f}, {d_hi:.4f}] m, r = {r:.4f} m: "
             f"{d_hi - d_lo:.4f} > {2 * r:.4f}, so empty",
             f"|W ∩ T_4| = {t4:g} {_iv(iv_c.tolerant[ELBOW])}, |FTW| = {C.ftw_measure:g} "
             f"{_iv(iv_c.ftw)} m³ (|W(C)| = {C.pre_failure_measure:.3f} m³)",
             "exact 0 voxels; inner bounds 0",
             empty and t4 == 0.0 and C.ftw_measure == 0.0 and iv_c.ftw[0] == 0.0
             and iv_c.tolerant[ELBOW][0] == 0.0, t4 + C.ftw_measure),
        _row("middle 30 % of each range: |FTW| and R lie inside their intervals",
             "inner <= value <= outer",
             f"|FTW| = {H.ftw_measure:.3f} {_iv(iv_h.ftw)}, R = "
             f"{H.expected_tolerant_measure:.3f} {_iv(iv_h.expected_tolerant)} m³",
             "interval containment",
             iv_h.ftw[0] <= H.ftw_measure <= iv_h.ftw[1]
             and iv_h.expected_tolerant[0] <= H.expected_tolerant_measure
             <= iv_h.expected_tolerant[1]),
    ]
    if mode == "full":
        lo, hi = iv_h.ftw
        out.append(_row(f"middle 30 %: |FTW| at {H.resolution} voxels a side, {H.lock_samples} "
                        "lock angles, against the URDF chain's 64^3 value (docs/workspace.md)",
                        f"{HEURISTIC_FTW_64} m³", f"{H.ftw_measure:.3f} {_iv(iv_h.ftw)} m³",
                        "inside the interval", lo <= HEURISTIC_FTW_64 <= hi,
                        H.ftw_measure - HEURISTIC_FTW_64))
    f, e = runs.ftw, runs.expected
    f_ws, e_ws = f.workspace, e.workspace
    factor_f = _ratio(f.value, H.ftw_measure)
    factor_e = _ratio(e.value, H.expected_tolerant_measure)
    sure_f = _intervals(f_ws).ftw[0] > iv_h.ftw[1]
    sure_e = _intervals(e_ws).expected_tolerant[0] > iv_h.expected_tolerant[1]
    out += [
        _row("the `ftw` optimum beats the middle-30 % heuristic on |FTW| (same grid and lock "
             "angles)", "factor > 1",
             f"{f.value:.3f} {_iv(_intervals(f_ws).ftw)} / {H.ftw_measure:.3f} = "
             f"{factor_f:.2f} (intervals {'disjoint' if sure_f else 'overlap'})",
             "factor > 1", factor_f > 1.0, factor_f),
        _row("the `expected` optimum beats the middle-30 % heuristic on R (same grid and lock "
             "angles)", "factor > 1",
             f"{e.value:.3f} {_iv(_intervals(e_ws).expected_tolerant)} / "
             f"{H.expected_tolerant_measure:.3f} = {factor_e:.2f} "
             f"(intervals {'disjoint' if sure_e else 'overlap'})",
             "factor > 1", factor_e > 1.0, factor_e),
    ]
    if runs.tasks is not None:
        out += _box_rows(runs)
    return out


def _box_rows(runs: PandaRuns) -> list[ResultRow]:
    """The required box: the `tasks` optimum's P(X, A) against the heuristic's, and its
    guarantees (each decided at the point) against its own sampled membership."""
    t, ev = runs.tasks, runs.tasks.tasks
    req = t.settings["require"]["points"]
    guaranteed = np.array([p["guaranteed"] for p in req])
    k = guaranteed.size
    missed = _missed(req)
    stray = int((guaranteed & ~ev.guaranteed).sum())
    hp = runs.heuristic_tasks.task_probability
    return [
        _row(f"the `tasks` optimum on the box's {k} lattice points: P(X, A) at least the "
             "middle-30 % heuristic's", f">= {hp:.4f}", f"{t.value:.4f}",
             "order (same lock angles)", t.value >= hp, t.value - hp),
        _row(f"required box {_box_text()}: lattice points guaranteed (every lock angle, with "
             "margin), each also in the sampled FTW(A) of the same A",
             "guaranteed ⊆ sampled FTW", f"{int(guaranteed.sum())} of {k} guaranteed "
             f"(spacing {runs.spacing[0] * 100:.1f} cm, smallest margin of a guaranteed point "
             f"{_margin(req) * 1000:.1f} mm); missed: {missed}; "
             f"{stray} guaranteed outside the sampled FTW",
             "subset (the guarantee is the stronger test)", stray == 0, float(stray)),
    ]


def _margin(req: list[dict[str, Any]]) -> float:
    """The smallest margin of a guaranteed point (nan when none is), metres."""
    return min((p["margin"] for p in req if p["guaranteed"]), default=float("nan"))


def _box_text() -> str:
    b = REQUIRED_BOX
    return f"[{b[0]:g}, {b[1]:g}] x [{b[2]:g}, {b[3]:g}] x [{b[4]:g}, {b[5]:g}] m"


def _missed(req: list[dict[str, Any]]) -> str:
    joints: dict[str, int] = {}
    for p in req:
        if not p["guaranteed"]:
            j = "outside W(A)" if p["failed_joint"] is None else f"joint {p['failed_joint']}"
            joints[j] = joints.get(j, 0) + 1
    return ", ".join(f"{c} at {j}" for j, c in sorted(joints.items())) or "none"


def _deg(A: NDArray[np.float64]) -> str:
    return "; ".join(f"[{lo:.1f}, {hi:.1f}]" for lo, hi in np.degrees(A))


def _figures(ctx: ReportContext, runs: PandaRuns, cfg: dict[str, Any]) -> list:
    """A = C against the `ftw` optimum through the same point: in quick mode one figure of
    the two z slices (its CPU budget), else the x, y and z slices of each and the
    reliability map of the `expected` optimum."""
    point = slice_point(runs.ftw.workspace)
    where = ", ".join(f"{v:.2f}" for v in point)
    sets = "W(A) (grey), each T_i(A) (outlined) and FTW(A) (filled)"
    if cfg["figures"] == "z slices":
        fig = Figure(figsize=(10.5, 4.6), layout="constrained")
        a, b = fig.subplots(1, 2)
        plot_set_slice(runs.C, a, axis="z", value=float(point[2]), legend=False)
        a.set_title(f"A = C: |FTW| = {runs.C.ftw_measure:.3g} m³ (T_4 empty)", fontsize=9)
        plot_set_slice(runs.ftw.workspace, b, axis="z", value=float(point[2]))
        b.set_title(f"A maximizing |FTW|: {runs.ftw.value:.3g} m³", fontsize=9)
        return [ctx.save_figure(fig, "s5a_panda_sets", f"The Panda (standard DH, "
                                f"panda_hand_tcp): {sets} in the plane z = {point[2]:.2f} m, "
                                "for A = C (left) and the A that maximizes |FTW(A)| (right)",
                                where=WHERE)]
    return [
        ctx.save_figure(spatial_sets_figure(runs.C, point), "s5a_panda_sets_C",
                        f"The Panda (standard DH, panda_hand_tcp) with A = C: {sets} in the "
                        f"slices through ({where}) m; T_4 is empty, and so is the FTW",
                        where=WHERE),
        ctx.save_figure(spatial_sets_figure(runs.ftw.workspace, point), "s5a_panda_sets_ftw",
                        "The Panda with the A that maximizes |FTW(A)|: the same slices",
                        where=WHERE),
        ctx.save_figure(_reliability_figure(runs.expected.workspace, point),
                        "s5a_panda_reliability_expected", "The Panda with the A that "
                        f"maximizes R(A): the reliability map rho on W(A) in the slices "
                        f"through ({where}) m", where=WHERE),
    ]


def _reliability_figure(r: FailureTolerantWorkspace, point) -> Figure:
    fig = Figure(figsize=(14.0, 4.6), layout="constrained")
    for j, (axis, ax) in enumerate(zip("xyz", fig.subplots(1, 3), strict=True)):
        plot_reliability_slice(r, ax, axis=axis, value=float(point[AXES[axis][0]]),
                               colorbar=j == 2)
    fig.suptitle(f"R(A) = {r.expected_tolerant_measure:.3g} m³ "
                 f"({100 * r.expected_fraction:.1f} % of |W(A)|)")
    return fig


def run(ctx: ReportContext) -> SectionResult:
    cfg = SETTINGS[ctx.mode]
    runs = compute(cfg, ctx.seed, ctx.progress)
    figures = _figures(ctx, runs, cfg)
    params = {"arm": "Franka Emika Panda, standard DH (ftdesign.interop.examples.panda_dh)",
              "mode": ctx.mode, "seed": ctx.seed, "resolution": cfg["resolution"],
              "lock_samples": cfg["lock_samples"], "search": dict(cfg["search"]),
              "middle_fraction": MIDDLE_FRACTION, "probabilities": "equal",
              "required_box_m": list(REQUIRED_BOX), "box_points_per_edge": cfg["box_points"]}
    return SectionResult(SECTION_ID, TITLE, text=_text(ctx, runs), rows=rows(runs, ctx.mode),
                         figures=figures, parameters=params)


def _line(name: str, r: FailureTolerantWorkspace) -> str:
    iv = _intervals(r)
    return (f"- {name}: |W(A)| = {r.pre_failure_measure:.3f}, |FTW(A)| = {r.ftw_measure:.3f} "
            f"{_iv(iv.ftw)}, R(A) = {r.expected_tolerant_measure:.3f} "
            f"{_iv(iv.expected_tolerant)} m³")


def _grid_note(mode: str) -> str:
    """What the mode's grid allows to compare (the published 64^3 value only in full mode)."""
    at_64 = (f"docs/workspace.md gives the heuristic |FTW| = {HEURISTIC_FTW_64} m³ at 64 "
             "voxels a side on the URDF chain")
    if mode == "full":
        return f"At this grid {at_64} (a row checks it)."
    coarse = ("The quick mode's grids give coarse numbers, and its optimizer's lattice of 3 "
              "lock angles per joint rough optima that need not beat A = C; "
              if mode == "quick" else "")
    return f"{coarse}{'t' if coarse else 'T'}he full mode compares with the value {at_64}."


def _text(ctx: ReportContext, runs: PandaRuns) -> str:
    C, H, f, e = runs.C, runs.heuristic, runs.ftw, runs.expected
    d_lo, d_hi, r = runs.shells
    g = runs.C.grid
    box = ""
    if runs.tasks is not None:
        t = runs.tasks
        req = t.settings["require"]
        n_ok = sum(p["guaranteed"] for p in req["points"])
        n_in = int(np.sum(runs.heuristic_tasks.in_pre_failure))
        short = "" if req["all_guaranteed"] else \
            f" (not all: the best A found still misses {_missed(req['points'])})"
        box = f"""
**A required box.** The `tasks` objective on the {len(req['points'])} lattice points of the
box {_box_text()} (spacing {runs.spacing[0] * 100:.1f} cm), those points also required
(the search penalizes each outside the coarse FTW(A)): P(X, A) = {t.value:.4f} (the
heuristic: {runs.heuristic_tasks.task_probability:.4f}, with {n_in} of the points inside its
W(A)), A = {_deg(t.artificial_limits)} deg.
Decided point by point at every lock angle with a margin, {n_ok} of {len(req['points'])} are
guaranteed{short};
smallest margin of a guaranteed point {_margin(req['points']) * 1000:.1f} mm. Then |FTW(A)| =
{t.workspace.ftw_measure:.3f} and R(A) = {t.workspace.expected_tolerant_measure:.3f} m³.
"""
    else:
        box = """
The `tasks` objective and the required box are not run in quick mode (its CPU budget); the
default and full modes run them.
"""
    return f"""
A real arm: the Franka Emika Panda, seven joints for a three-dimensional position task, with
its physical joint ranges C and the tool point `panda_hand_tcp`. The arm is the standard DH
table that ftdesign ships (`ftdesign.interop.examples.panda_dh()`, built from Franka's
published kinematic parameters and joint limits, readable by `--dh`), so the section needs
no optional extra; the tests check its tool pose and Jacobian against example-robot-data's
URDF chain to 1e-9. Equal failure probabilities. Every set is evaluated on a grid of
{g.shape[0]} x {g.shape[1]} x {g.shape[2]} voxels with {C.lock_samples} lock angles per joint;
each volume is given with its interval [inner, outer] (docs/workspace.md).

{_line('A = C', C)}. FTW(C) is empty because T_4 is: joints 1-3 turn about the
  shoulder, so the elbow angle alone fixes the shoulder-wrist distance D, which runs from
  {d_lo:.3f} to {d_hi:.3f} m over C_4, while the tool point stays r = {r:.3f} m from the
  wrist point; no distance from the shoulder is within r of every D.
{_line('Middle 30 % of each range', H)}.
{_line('Optimized for |FTW| (`ftw`)', f.workspace)}; A = {_deg(f.artificial_limits)} deg.
{_line('Optimized for R (`expected`)', e.workspace)}; A = {_deg(e.artificial_limits)} deg.

At this grid the `ftw` objective beats the heuristic on |FTW| by a factor
{_ratio(f.value, H.ftw_measure):.2f}, and the `expected` objective beats it on R by
{_ratio(e.value, H.expected_tolerant_measure):.2f}; its R is
{_ratio(e.value, C.expected_tolerant_measure):.2f}
times that of A = C. {_grid_note(ctx.mode)}
{box}
Mode `{ctx.mode}`, seed {ctx.seed}.
"""
