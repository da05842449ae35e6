"""Section III.D.2: designs for two simultaneous joint failures (Fig. 3)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ...kinematics import geometric_jacobian
from ...multifailure import (
    MU_FINAL,
    MU_SCHEDULE,
    RM4R_WEIGHTED,
    RM4R_WORST,
    design_multiple_failures,
    objective_value,
)
from ...multifailure.equal_norm import (
    EQUAL_NORM_SAMPLES,
    column_line_gaps,
    equal_norm_best_spacing,
    perpendicular_failure_pairs,
)
from ...multifailure.random_starts import random_start_study
from ...multifailure.realized import end_effector_axis_distances
from ...nullspace import optimal_fault_tolerance
from ...plotting.multifailure import multifailure_figure, random_starts_figure
from ...realize import realize_planar, realize_positioning
from ...tolerances import (
    ATOL_EXACT_CONSTRUCTION,
    ATOL_OPTIMIZED_ANGLE_DEG,
    ATOL_OPTIMIZED_GEOMETRY,
    ATOL_OPTIMIZED_OBJECTIVE,
    ATOL_REALIZATION,
)
from ..core import FigureRef, ReportContext, ResultRow, SectionResult, row_close

SECTION_ID = "III.D"
TITLE = "Several simultaneous joint failures: planar 4R designs of Fig. 3 (Section III.D.2)"
ORDER = 50

#: Random isotropic starts compared with Fig. 3(a), by report mode.
STARTS = {"quick": 20, "default": 200, "full": 1000}
#: Starts of each design run.
DESIGN_STARTS = {"quick": 4, "default": 32, "full": 128}


def _fig3a(ctx: ReportContext, dstarts: int) -> tuple[list[ResultRow], Any, Any]:
    """Fig. 3(a): equal probabilities, the Roberts & Maciejewski (1996) design; the rows,
    the design and its robot."""
    rows: list[ResultRow] = []
    p_eq = (0.1, 0.1, 0.1, 0.1)
    da = design_multiple_failures(2, p_eq, failures=2, starts=dstarts, seed=ctx.seed)
    ra = realize_planar(da.jacobian)
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "planar 4R, equal p, 2 failures: weighted objective F of the "
        "optimized design", RM4R_WEIGHTED, da.objective, ATOL_OPTIMIZED_OBJECTIVE,
        paper_text=f"R&M 1996 design: (sqrt2 + 4 sin(pi/8))/6 = {RM4R_WEIGHTED:.10f}",
        digits=10))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "same design: worst case over the six failure pairs",
        RM4R_WORST, da.worst, ATOL_OPTIMIZED_GEOMETRY,
        paper_text=f"sin(pi/8) = {RM4R_WORST:.10f}", digits=10))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "geometry: column norms (equal, sigma/sqrt2)",
        np.full(4, 1 / np.sqrt(2)), np.linalg.norm(da.jacobian, axis=0),
        ATOL_OPTIMIZED_GEOMETRY,
        paper_text="[0.7071 x 4]"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "geometry: angles between consecutive column lines (deg)",
        np.full(4, 45.0), np.degrees(column_line_gaps(da.jacobian)), ATOL_OPTIMIZED_ANGLE_DEG,
        paper_text="[45, 45, 45, 45] (lines 45 deg apart)"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "planar robot's Jacobian at q equals the designed J",
        da.jacobian, geometric_jacobian(ra.robot, ra.q)[:2], ATOL_REALIZATION,
        paper_text="designed J"))
    # Among equal-norm designs the optimum is proved (closed_form docstring): check the
    # one-parameter family that contains them all (multifailure.equal_norm).
    for kind in ("weighted", "worst"):
        rows.append(row_close(
            "III.D.2", "Fig. 3(a)", f"equal-norm isotropic designs ({EQUAL_NORM_SAMPLES} on "
            f"the family that contains them all): angle between the lines of columns 1 and 3 "
            f"at the largest {kind} objective (deg)",
            45.0, np.degrees(equal_norm_best_spacing(kind)), ATOL_OPTIMIZED_ANGLE_DEG,
            digits=6))
    return rows, da, ra


def _fig3a_random_starts(ctx: ReportContext, nstarts: int, da: Any, ra: Any,
                         tick: Callable[[], None]) -> tuple[list[ResultRow], list[FigureRef]]:
    """No locally optimized random start beats Fig. 3(a) (both objectives); its figures."""
    rows: list[ResultRow] = []
    figures = []
    study = random_start_study(2, 4, 2, nstarts, seed=ctx.seed,
                               progress=lambda done, total: tick())
    fig3a = {"weighted": RM4R_WEIGHTED, "worst": RM4R_WORST}
    for kind, best in fig3a.items():
        excess = study.excess(kind, best)
        rows.append(ResultRow(
            "III.D.2", "Fig. 3(a)",
            f"{kind} objective: best of {nstarts} locally optimized random isotropic starts "
            f"minus the Fig. 3(a) value ({study.reached(kind, best)} of {nstarts} starts "
            "reach it)",
            "<= 0 (Fig. 3(a) is optimal)", f"{excess:.3g}", f"abs {ATOL_EXACT_CONSTRUCTION:g}",
            passed=bool(excess <= ATOL_EXACT_CONSTRUCTION), gap=max(excess, 0.0)))
    fig = multifailure_figure(da, ra, title="Fig. 3(a): planar 4R, two simultaneous "
                              "failures, equal probabilities")
    figures.append(ctx.save_figure(
        fig, "fig3a_planar4r_two_failures",
        "Fig. 3(a): the optimized planar 4R design for two simultaneous failures with equal "
        "probabilities (Roberts & Maciejewski 1996): left the robot with its velocity ellipse "
        "before failure and after losing joints 1 and 2; middle the Jacobian columns, equal "
        "in norm and 45 deg apart as lines; right sigma_min after each failure pair.",
        where="Fig. 3(a)"))
    if ctx.mode != "quick":  # figures dominate the quick mode's time
        figures.append(ctx.save_figure(
            random_starts_figure(study, fig3a, label="Fig. 3(a)"), "fig3a_random_starts",
            f"Fig. 3(a) check: the objective reached from each of {nstarts} random "
            "isotropic starts after local optimization (sorted), against the Fig. 3(a) value.",
            where="Fig. 3(a)"))
    return rows, figures


def _fig3b(ctx: ReportContext, dstarts: int) -> tuple[list[ResultRow], FigureRef]:
    """Fig. 3(b): joints 1 and 3 certain to fail (a closed form), and the optimizer
    without it."""
    rows: list[ResultRow] = []
    p_13 = (1.0, 0.0, 1.0, 0.0)
    db = design_multiple_failures(2, p_13, failures=2)
    rb = realize_planar(db.jacobian)
    i13 = [list(s) for s in db.failure_sets].index([0, 2])
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "joints 1, 3 certain to fail: columns 1 and 3 (norms)",
        [0.0, 0.0], np.linalg.norm(db.jacobian[:, [0, 2]], axis=0), ATOL_EXACT_CONSTRUCTION,
        paper_text="zero"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "end effector distance to the axes of joints 1 and 3, "
        "measured on the realized robot (m)", [0.0, 0.0],
        end_effector_axis_distances(rb)[[0, 2]], ATOL_EXACT_CONSTRUCTION,
        paper_text="0 (on both axes)"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "sigma_min after joints 1 and 3 fail (= sigma, the bound)",
        1.0, db.post_failure_sigma_min[i13], ATOL_EXACT_CONSTRUCTION))
    opt = design_multiple_failures(2, p_13, failures=2, starts=dstarts, seed=ctx.seed,
                                   closed_form=False)
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "optimizer without the closed form: objective", 1.0,
        opt.objective, ATOL_OPTIMIZED_OBJECTIVE, digits=10))
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "optimizer without the closed form: norms of columns 1, 3",
        [0.0, 0.0], np.linalg.norm(opt.jacobian[:, [0, 2]], axis=0), ATOL_OPTIMIZED_GEOMETRY,
        paper_text="zero"))
    fig = multifailure_figure(db, rb, title="Fig. 3(b): planar 4R, joints 1 and 3 certain to "
                              "fail")
    figure = ctx.save_figure(
        fig, "fig3b_planar4r_joints13",
        "Fig. 3(b): joints 1 and 3 are certain to fail; their Jacobian columns vanish, so the "
        "end effector lies on both of their axes (joints 1 and 3 coincide with it), and "
        "after they lock the robot keeps sigma_min = sigma = 1.", where="Fig. 3(b)")
    return rows, figure


def _single_failure_rows(ctx: ReportContext) -> list[ResultRow]:
    """The optimizer on known answers: k = 1 against eq. (15) / (29)."""
    rows: list[ResultRow] = []
    for m, p in ((2, (0.2, 0.5, 0.3)), (4, (0.9, 0.1, 0.1, 0.1, 0.1, 0.1))):
        d1 = design_multiple_failures(m, p, failures=1, starts=4, seed=ctx.seed,
                                      closed_form=False)
        eq = "eq. (15)" if len(p) - m == 1 else "eq. (29)"
        rows.append(row_close(
            "III.D.1" if eq == "eq. (29)" else "III.A", eq,
            f"optimizer with k = 1, {m}x{len(p)}, p = {list(p)}: F against the closed form",
            optimal_fault_tolerance(p, 1.0, len(p) - m), d1.objective, ATOL_OPTIMIZED_OBJECTIVE,
            digits=10))
    return rows


def _positioning_5r_rows(ctx: ReportContext, dstarts: int) -> list[ResultRow]:
    """Extension: a spatial positioning 5R for two failures, realized and re-measured."""
    rows: list[ResultRow] = []
    d5 = design_multiple_failures(3, (0.05, 0.1, 0.15, 0.2, 0.1), failures=2,
                                  starts=dstarts, seed=ctx.seed)
    r5 = realize_positioning(d5.jacobian)
    rows.append(row_close(
        "III.D.2", "extension (not in the paper)",
        f"positioning 5R, 2 failures: robot Jacobian at q equals J (F = {d5.objective:.4f})",
        d5.jacobian, geometric_jacobian(r5.robot, r5.q)[:3], ATOL_REALIZATION,
        paper_text="designed J"))
    rows.append(row_close(
        "III.D.2", "extension (not in the paper)",
        "positioning 5R: F recomputed from the realized robot's Jacobian",
        d5.objective, objective_value(geometric_jacobian(r5.robot, r5.q)[:3], d5.probabilities,
                                      2, "weighted"), ATOL_REALIZATION, digits=10))
    return rows


def run(ctx: ReportContext) -> SectionResult:
    total, done = 7, 0
    nstarts = STARTS[ctx.mode]
    dstarts = DESIGN_STARTS[ctx.mode]

    def tick():
        nonlocal done
        done += 1
        ctx.progress(done, total)

    rows, da, ra = _fig3a(ctx, dstarts)
    tick()
    more, figures = _fig3a_random_starts(ctx, nstarts, da, ra, tick)
    rows += more
    tick()
    more, figure = _fig3b(ctx, dstarts)
    rows += more
    figures.append(figure)
    tick()
    rows += _single_failure_rows(ctx)
    tick()
    rows += _positioning_5r_rows(ctx, dstarts)
    tick()
    perpendicular = " and ".join(
        "{" + ",".join(str(j + 1) for j in S) + "}" for S in perpendicular_failure_pairs(da))
    return SectionResult(SECTION_ID, TITLE, text=_text(dstarts, nstarts, perpendicular),
                         rows=rows, figures=figures,
                         parameters={"random_starts": nstarts, "design_starts": dstarts,
                                     "mu_final": MU_FINAL, "seed": ctx.seed})


def _text(dstarts: int, nstarts: int, perpendicular: str) -> str:
    return f"""
With k simultaneous failures the post-failure sigma_min of an isotropic J = sigma Q is
sigma * sigma_min(N_S), where N_S holds the null-space rows of the failed joints: their
angles matter, not only their norms, so eq. (15) has no counterpart. ftdesign maximizes the
weighted k-failure measure (set weights prod p_i, normalized) or the worst case over the
sets that can occur, over isotropic Jacobians directly (a Riemannian BFGS on the Stiefel
manifold, no penalty on J J^T - I), smoothing the minima by a soft minimum whose width
follows {MU_SCHEDULE[0]:g} ... {MU_FINAL:g}, from seeded random starts ({dstarts} per design here).

Fig. 3(a) (equal probabilities) is reached from every start tried: four columns of norm
sigma/sqrt2 whose lines are 45 deg apart, so two of the six failure pairs (in the design
drawn here {perpendicular}) leave two perpendicular columns (sigma_min = sigma/sqrt2) and
the other four pairs two columns 45 deg apart (sigma_min = sigma sin(pi/8)); which pairs
are perpendicular depends on the start, the designs differing only by a joint
renumbering. Its objective is
(sqrt2 + 4 sin(pi/8))/6 = {RM4R_WEIGHTED:.10f} (weighted) and sin(pi/8) =
{RM4R_WORST:.10f} (worst case); the same design maximizes both. These values are derived
here (the paper prints none) and confirmed by {nstarts} random isotropic starts, none of
which ends above them after local optimization. Among designs with equal column norms the
optimality is proved (docs/multiple-failures.md): such designs form a one-parameter family
whose objectives have closed forms maximized at a line spacing of 45 deg; with unequal
norms it rests on the random starts (and, in the tests, a brute-force grid).

Fig. 3(b) is a closed form: when at most n - m joints can fail, zeroing their columns
reaches sigma_min = sigma (the bound) after every possible failure set, and it is the only
way to reach it; a zero planar column puts the end effector on that joint's axis. The
optimizer, run without this fast path, converges to it as well. With k = 1 the optimizer
recovers eq. (15) and eq. (29) to {ATOL_OPTIMIZED_OBJECTIVE:g}.
"""
