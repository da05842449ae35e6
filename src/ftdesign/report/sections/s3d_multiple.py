"""Section III.D.2: designs for two simultaneous joint failures (Fig. 3)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...kinematics import geometric_jacobian
from ...multifailure import (
    MU_FINAL,
    RM4R_WEIGHTED,
    RM4R_WORST,
    design_multiple_failures,
    objective_value,
    optimize_isotropic_jacobians,
    random_stiefel,
)
from ...multifailure.realized import end_effector_axis_distances
from ...nullspace import optimal_fault_tolerance
from ...plotting.multifailure import multifailure_figure
from ...realize import realize_planar, realize_positioning
from ...tolerances import ATOL_REALIZATION
from ..core import ReportContext, ResultRow, SectionResult, row_close

SECTION_ID = "III.D"
TITLE = "Several simultaneous joint failures: planar 4R designs of Fig. 3 (Section III.D.2)"
ORDER = 50

#: Exact constructions (closed forms, zero columns) are compared to double precision.
ATOL_EXACT = 1e-12
#: Optimized objectives: the smoothing continuation ends at MU_FINAL = 1e-9.
ATOL_OPTIMIZED = 1e-8
#: Geometry of an optimized design: an objective deficit delta allows a column error of
#: order delta along kinks and sqrt(delta) along smooth directions (~1e-8 here).
ATOL_GEOMETRY = 1e-6
#: Angles between column lines, degrees (ATOL_GEOMETRY in radians, rounded up).
ATOL_ANGLE_DEG = 1e-4
#: The issue's acceptance tolerance for k = 1 against eq. (15)/(29).
ATOL_K1 = 1e-8
#: Random isotropic starts compared with Fig. 3(a), by report mode.
STARTS = {"quick": 20, "default": 200, "full": 1000}
#: Starts of each design run.
DESIGN_STARTS = {"quick": 4, "default": 32, "full": 128}


def _line_gaps_deg(J: np.ndarray) -> np.ndarray:
    """Angles between consecutive column lines (sorted in [0, 180)), degrees."""
    ang = np.sort(np.degrees(np.arctan2(J[1], J[0])) % 180.0)
    return np.diff(np.r_[ang, ang[0] + 180.0])


def run(ctx: ReportContext) -> SectionResult:
    rows: list[ResultRow] = []
    figures = []
    total, done = 7, 0
    nstarts = STARTS[ctx.mode]
    dstarts = DESIGN_STARTS[ctx.mode]

    def tick():
        nonlocal done
        done += 1
        ctx.progress(done, total)

    # --- Fig. 3(a): equal probabilities, the Roberts & Maciejewski (1996) design -------------
    p_eq = (0.1, 0.1, 0.1, 0.1)
    da = design_multiple_failures(2, p_eq, failures=2, starts=dstarts, seed=ctx.seed)
    ra = realize_planar(da.jacobian)
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "planar 4R, equal p, 2 failures: weighted objective F of the "
        "optimized design", RM4R_WEIGHTED, da.objective, ATOL_OPTIMIZED,
        paper_text=f"R&M 1996 design: (sqrt2 + 4 sin(pi/8))/6 = {RM4R_WEIGHTED:.10f}",
        digits=10))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "same design: worst case over the six failure pairs",
        RM4R_WORST, da.worst, ATOL_GEOMETRY,
        paper_text=f"sin(pi/8) = {RM4R_WORST:.10f}", digits=10))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "geometry: column norms (equal, sigma/sqrt2)",
        np.full(4, 1 / np.sqrt(2)), np.linalg.norm(da.jacobian, axis=0), ATOL_GEOMETRY,
        paper_text="[0.7071 x 4]"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "geometry: angles between consecutive column lines (deg)",
        np.full(4, 45.0), _line_gaps_deg(da.jacobian), ATOL_ANGLE_DEG,
        paper_text="[45, 45, 45, 45] (lines 45 deg apart)"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(a)", "planar robot's Jacobian at q equals the designed J",
        da.jacobian, geometric_jacobian(ra.robot, ra.q)[:2], ATOL_REALIZATION,
        paper_text="designed J"))
    # Among equal-norm designs the optimum is proved (closed_form docstring): check the
    # one-parameter family w = (e^ia, -e^ia, e^ib, -e^ib)/2, d = (a - b)/2.
    d = np.linspace(0.0, np.pi / 2, 181)
    w = np.stack([np.ones_like(d), -np.ones_like(d), np.exp(-2j * d), -np.exp(-2j * d)],
                 axis=-1) / 2
    t = np.angle(w) / 2
    Jd = np.stack([np.cos(t), np.sin(t)], axis=-2) / np.sqrt(2)
    for kind in ("weighted", "worst"):
        vals = objective_value(Jd, None, 2, kind)
        rows.append(row_close(
            "III.D.2", "Fig. 3(a)", f"equal-norm isotropic designs ({d.size} on the family "
            f"that contains them all): angle between the lines of columns 1 and 3 at the "
            f"largest {kind} objective (deg)",
            45.0, np.degrees(d[np.argmax(vals)]), ATOL_ANGLE_DEG, digits=6))
    tick()
    # No locally optimized random start beats it (both objectives).
    rng = np.random.default_rng(ctx.seed)
    J0 = random_stiefel(4, 2, nstarts, rng).swapaxes(-1, -2)
    local, initial = {}, {}
    for kind, best in (("weighted", RM4R_WEIGHTED), ("worst", RM4R_WORST)):
        _, values = optimize_isotropic_jacobians(J0, None, 2, kind)
        local[kind] = values
        initial[kind] = objective_value(J0, None, 2, kind)
        excess = float(values.max() - best)
        reached = int(np.sum(values >= best - ATOL_OPTIMIZED))
        rows.append(ResultRow(
            "III.D.2", "Fig. 3(a)",
            f"{kind} objective: best of {nstarts} locally optimized random isotropic starts "
            f"minus the Fig. 3(a) value ({reached} of {nstarts} starts reach it)",
            "<= 0 (Fig. 3(a) is optimal)", f"{excess:.3g}", "abs 1e-12",
            passed=bool(excess <= 1e-12), gap=max(excess, 0.0)))
        tick()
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
            _starts_figure(initial, local, nstarts), "fig3a_random_starts",
            f"Fig. 3(a) check: the objective reached from each of {nstarts} random "
            "isotropic starts after local optimization (sorted), against the Fig. 3(a) value.",
            where="Fig. 3(a)"))
    tick()
    # --- Fig. 3(b): joints 1 and 3 certain to fail ------------------------------------------
    p_13 = (1.0, 0.0, 1.0, 0.0)
    db = design_multiple_failures(2, p_13, failures=2)
    rb = realize_planar(db.jacobian)
    i13 = [list(s) for s in db.failure_sets].index([0, 2])
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "joints 1, 3 certain to fail: columns 1 and 3 (norms)",
        [0.0, 0.0], np.linalg.norm(db.jacobian[:, [0, 2]], axis=0), ATOL_EXACT,
        paper_text="zero"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "end effector distance to the axes of joints 1 and 3, "
        "measured on the realized robot (m)", [0.0, 0.0],
        end_effector_axis_distances(rb)[[0, 2]], ATOL_EXACT,
        paper_text="0 (on both axes)"))
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "sigma_min after joints 1 and 3 fail (= sigma, the bound)",
        1.0, db.post_failure_sigma_min[i13], ATOL_EXACT))
    opt = design_multiple_failures(2, p_13, failures=2, starts=dstarts, seed=ctx.seed,
                                   closed_form=False)
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "optimizer without the closed form: objective", 1.0,
        opt.objective, ATOL_OPTIMIZED, digits=10))
    rows.append(row_close(
        "III.D.2", "Fig. 3(b)", "optimizer without the closed form: norms of columns 1, 3",
        [0.0, 0.0], np.linalg.norm(opt.jacobian[:, [0, 2]], axis=0), ATOL_GEOMETRY,
        paper_text="zero"))
    fig = multifailure_figure(db, rb, title="Fig. 3(b): planar 4R, joints 1 and 3 certain to "
                              "fail")
    figures.append(ctx.save_figure(
        fig, "fig3b_planar4r_joints13",
        "Fig. 3(b): joints 1 and 3 are certain to fail; their Jacobian columns vanish, so the "
        "end effector lies on both of their axes (joints 1 and 3 coincide with it), and "
        "after they lock the robot keeps sigma_min = sigma = 1.", where="Fig. 3(b)"))
    tick()
    # --- Checks of the optimizer on known answers: k = 1 against eq. (15) / (29) ------------
    for m, p in ((2, (0.2, 0.5, 0.3)), (4, (0.9, 0.1, 0.1, 0.1, 0.1, 0.1))):
        d1 = design_multiple_failures(m, p, failures=1, starts=4, seed=ctx.seed,
                                      closed_form=False)
        eq = "eq. (15)" if len(p) - m == 1 else "eq. (29)"
        rows.append(row_close(
            "III.D.1" if eq == "eq. (29)" else "III.A", eq,
            f"optimizer with k = 1, {m}x{len(p)}, p = {list(p)}: F against the closed form",
            optimal_fault_tolerance(p, 1.0, len(p) - m), d1.objective, ATOL_K1, digits=10))
    tick()
    # --- Extension: spatial positioning 5R, two failures, realized --------------------------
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
    tick()
    high = da.post_failure_sigma_min > 0.5 * (RM4R_WORST + 1 / np.sqrt(2))
    perpendicular = " and ".join(
        "{" + ",".join(str(j + 1) for j in S) + "}" for S in da.failure_sets[high])
    text = f"""
With k simultaneous failures the post-failure sigma_min of an isotropic J = sigma Q is
sigma * sigma_min(N_S), where N_S holds the null-space rows of the failed joints: their
angles matter, not only their norms, so eq. (15) has no counterpart. ftdesign maximizes the
weighted k-failure measure (set weights prod p_i, normalized) or the worst case over the
sets that can occur, over isotropic Jacobians directly (a Riemannian BFGS on the Stiefel
manifold, no penalty on J J^T - I), smoothing the minima by a soft minimum whose width
follows 1e-2 ... {MU_FINAL:g}, from seeded random starts ({dstarts} per design here).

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
recovers eq. (15) and eq. (29) to {ATOL_K1:g}.
"""
    return SectionResult(SECTION_ID, TITLE, text=text, rows=rows, figures=figures,
                         parameters={"random_starts": nstarts, "design_starts": dstarts,
                                     "mu_final": MU_FINAL, "seed": ctx.seed})


def _starts_figure(before: dict[str, np.ndarray], after: dict[str, np.ndarray],
                   nstarts: int) -> Figure:
    fig = Figure(figsize=(11.0, 4.2), layout="constrained")
    for i, (kind, best, color) in enumerate((("weighted", RM4R_WEIGHTED, "tab:green"),
                                             ("worst", RM4R_WORST, "tab:red"))):
        ax = fig.add_subplot(1, 2, i + 1)
        order = np.argsort(before[kind])[::-1]
        x = np.arange(1, nstarts + 1)
        ax.plot(x, before[kind][order], "o", ms=3, color="0.6", label="random start")
        ax.plot(x, after[kind][order], "o", ms=3, color=color,
                label="after local optimization")
        ax.axhline(best, color="k", lw=1, ls="--", label=f"Fig. 3(a) value {best:.6f}")
        reached = int(np.sum(after[kind] >= best - ATOL_OPTIMIZED))
        ax.set_title(f"{kind} objective: {reached} of {nstarts} starts reach Fig. 3(a), "
                     "none exceeds it", fontsize=10)
        ax.set_xlabel("start (sorted by its initial objective)")
        ax.set_ylabel(f"{kind} objective (m/rad)")
        ax.set_ylim(0, 1.15 * best)
        ax.legend(loc="lower left", fontsize=8)
        ax.grid(True, lw=0.4, alpha=0.5)
    return fig
