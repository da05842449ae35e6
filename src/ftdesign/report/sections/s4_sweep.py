"""Section IV: designing for several failure-probability cases at once (Figs. 4-7)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...executor import make_executor
from ...paper_data import (
    FIG4_OPTIMAL_L3,
    FIG6_CONFIG_EQUAL_AND_JOINT2_DEG,
    FIG6_CONFIG_JOINT1_AND_JOINT3_DEG,
    FIG6_LINK_LENGTHS,
    FIG7_LINK_LENGTHS,
)
from ...plotting.sweep import component_maps_figure, configurations_figure, objective_figure
from ...sweep.engine import SweepSpec, evaluate_design, run_sweep
from ...sweep.result import design_from_evaluation
from ...sweep.summaries import (
    align_base_rotation,
    configuration_spread,
    fig5_dependences,
    location_gain,
    margin_outside,
    optimal_family,
)
from ...tolerances import (
    ATOL_FIG6_CONFIG_DEG,
    ATOL_GRID,
    ATOL_SWEEP_FAMILY,
    FIG7_MIN_SPREAD_DEG,
)
from ..core import FigureRef, ReportContext, ResultRow, SectionResult, row_close

SECTION_ID = "IV"
TITLE = "Design for several cases of failure probabilities (Section IV, Figs. 4-7)"
ORDER = 60

#: Resolutions per report mode: (grid step, workspace points, manifold samples per turn,
#: backend). "default" is the paper's resolution (about 7 s on two cores with the compiled
#: kernel); "full" halves the manifold spacing, finer than the paper.
RESOLUTION = {
    "quick": (0.05, 600, 180, "numpy"),
    "default": (0.02, 5000, 360, "auto"),
    "full": (0.02, 5000, 720, "auto"),
}


def _fig4_rows(res: Any) -> tuple[list[ResultRow], dict[str, Any]]:
    """Fig. 4: the optimal family on l3 = 0.4, and the same location losing nothing; the
    rows and the numbers the text quotes."""
    L = res.link_lengths
    rows: list[ResultRow] = []
    F = res.objective("same")
    fam = optimal_family(F)
    gap = float(np.max(np.abs(L[fam, 2] - FIG4_OPTIMAL_L3)))
    margin = margin_outside(F, np.abs(L[:, 2] - FIG4_OPTIMAL_L3) <= ATOL_GRID)
    rows.append(ResultRow(
        "IV", "Fig. 4", f"designs within {ATOL_SWEEP_FAMILY:g} of the best F lie on l3 = 0.4",
        "l3 = 0.4", f"{int(fam.sum())} designs, l3 in [{L[fam, 2].min():.2f}, "
        f"{L[fam, 2].max():.2f}]; best off the line is {margin:.2e} lower",
        f"abs {ATOL_GRID:g} on l3", bool(gap <= ATOL_GRID), gap))
    best = res.best("same")
    rows.append(row_close("IV", "Fig. 4", "l3 of the best design", FIG4_OPTIMAL_L3,
                          best.link_lengths[2], ATOL_GRID))
    dF = location_gain(res, fam)
    rows.append(ResultRow(
        "IV", "Sec. IV text", "family: each case anywhere gains nothing over the same location",
        "no loss of optimality", f"max F_any - F_same = {dF:.2e}", f"abs {ATOL_SWEEP_FAMILY:g}",
        bool(dF <= ATOL_SWEEP_FAMILY), dF))

    return rows, {"F": F, "fam": fam, "margin": margin, "dF": dF}


def _fig5_rows(res: Any) -> tuple[list[ResultRow], list[str]]:
    """Fig. 5: functional dependencies of each component (each maximized on its own)."""
    rows: list[ResultRow] = []
    spreads = []
    for dep in fig5_dependences(res, "any"):
        spreads.append(f"{dep.where} {100 * dep.relative:.2g}%")
        rows.append(ResultRow(
            "IV", dep.where, dep.claim + " (spread on level sets / range)",
            "depends only on it",
            f"spread {dep.spread:.2e} of range {dep.span:.3f} ({100 * dep.relative:.2f}%)",
            f"rel {dep.rtol:g}", dep.holds, dep.relative))

    return rows, spreads


def _fig6_fig7_rows(res: Any, spec: SweepSpec) -> tuple[list[ResultRow], Any, Any,
                                                        dict[str, float]]:
    """Figs. 6 and 7: the configurations of two designs; the rows, both designs and their
    spreads."""
    rows: list[ResultRow] = []
    # Fig. 6: configurations of l = [0.3, 0.3, 0.4], compared modulo the base rotation.
    d6 = res.design(res.find(FIG6_LINK_LENGTHS), "same")
    q6 = np.degrees(align_base_rotation(d6, np.radians(FIG6_CONFIG_EQUAL_AND_JOINT2_DEG)))
    wanted = [FIG6_CONFIG_EQUAL_AND_JOINT2_DEG, FIG6_CONFIG_JOINT1_AND_JOINT3_DEG,
              FIG6_CONFIG_EQUAL_AND_JOINT2_DEG, FIG6_CONFIG_JOINT1_AND_JOINT3_DEG]
    for c, label in enumerate(res.labels):
        rows.append(row_close(
            "IV", "Fig. 6", f"l = [0.3, 0.3, 0.4], {label}: theta (deg, base rotated so the "
            "equal case's end effector matches the paper's)", wanted[c], q6[c],
            ATOL_FIG6_CONFIG_DEG, digits=3))
    spread6 = float(np.degrees(configuration_spread(d6.configurations)))

    # Fig. 7: l = [0.43, 0.29, 0.28] (off the 0.02 grid only by rounding; evaluated directly).
    d7 = design_from_evaluation(evaluate_design(FIG7_LINK_LENGTHS, spec), "same")
    spread7 = float(np.degrees(configuration_spread(d7.configurations)))
    rows.append(ResultRow(
        "IV", "Fig. 7", "l = [0.43, 0.29, 0.28]: configurations of the four cases differ "
        "widely (largest joint-angle difference between two cases)",
        "quite different (Fig. 6: very close, 5 deg)",
        f"{spread7:.1f} deg (Fig. 6 design: {spread6:.1f} deg)",
        f">= {FIG7_MIN_SPREAD_DEG:g} deg", bool(spread7 >= FIG7_MIN_SPREAD_DEG), spread7))

    return rows, d6, d7, {"spread6": spread6, "spread7": spread7}


def _figures(ctx: ReportContext, res: Any, d6: Any, d7: Any) -> list[FigureRef]:
    """Figs. 4 to 7."""
    return [
        ctx.save_figure(objective_figure(res, "same"), "s4_fig4_objective",
                        "Fig. 4: objective of eq. (30) over (l1, l2) with all cases at the "
                        f"same location; red circles: designs within {ATOL_SWEEP_FAMILY:g} of "
                        "the best"),
        ctx.save_figure(component_maps_figure(res, "any"), "s4_fig5_components",
                        "Fig. 5: each component of eq. (30) maximized on its own"),
        ctx.save_figure(configurations_figure(d6), "s4_fig6_configurations",
                        "Fig. 6: l = [0.30, 0.30, 0.40] in the optimal configuration of each "
                        "component (same end-effector location)"),
        ctx.save_figure(configurations_figure(d7), "s4_fig7_configurations",
                        "Fig. 7: l = [0.43, 0.29, 0.28] in the optimal configuration of each "
                        "component (same end-effector location)"),
    ]


def run(ctx: ReportContext) -> SectionResult:
    step, points, samples, backend = RESOLUTION[ctx.mode]
    spec = SweepSpec(step=step, points=points, manifold_samples=samples, backend=backend)
    workers = 1 if ctx.mode == "quick" else None
    with make_executor(workers) as ex:
        res = run_sweep(spec, executor=ex, progress=ctx.progress)
    rows, fig4 = _fig4_rows(res)
    more, spreads = _fig5_rows(res)
    rows += more
    more, d6, d7, spread = _fig6_fig7_rows(res, spec)
    rows += more
    figures = _figures(ctx, res, d6, d7)
    p = res.parameters
    text = _text(ctx, res, step=step, points=points, samples=samples, spreads=spreads,
                 **fig4, **spread)
    return SectionResult(SECTION_ID, TITLE, text=text, rows=rows, figures=figures,
                         parameters=dict(p, mode=ctx.mode, seconds=round(res.seconds, 2)))


def _text(ctx: ReportContext, res: Any, *, step: float, points: int, samples: int,
          spreads: list[str], F: Any, fam: Any, margin: float, dF: float, spread6: float,
          spread7: float) -> str:
    p = res.parameters
    return f"""
Every design with link lengths on a grid of step {step:g} summing to one
({p['designs']} designs) is evaluated for the four cases of eq. (30): equal failure
probabilities, then each joint certain to fail. For each design, {points} workspace points
are sampled uniformly by area in the reachable annulus (a deterministic sunflower
pattern), every self-motion manifold of every point is sampled at {360 / samples:g} degree
spacing of the relative angle of joint 3 with both elbow branches of joints 1 and 2, and
each component is maximized over them; sigma_min of each 2x2 reduced Jacobian comes from
its closed form. Without joint limits only a point's radius matters and mirror images are
evaluated once; both are exact. Mode `{ctx.mode}`, backend `{p['backend']}`, sweep time
{res.seconds:.1f} s.

Fig. 4: {int(fam.sum())} designs are within {ATOL_SWEEP_FAMILY:g} of the best objective
{np.nanmax(F):.5f}, all with l3 = 0.4; the best design off that line is {margin:.2e} lower.
Letting each case use its own location raises F on the family by at most {dF:.1e}, so, as
the paper says, nothing is lost by keeping all cases at the same location.

Fig. 5: each component is maximized on its own over the workspace. A dependence "only on
l1 + l2" (or l2, or l1) is measured by the largest spread of the component along a level
set of that quantity, relative to the component's range: {'; '.join(spreads)} (in the
order of the rows above). Panel (a) is the loosest: the middle of each level set
l1 + l2 = s < 0.6 lies slightly below its ends, so "a function of l1 + l2" holds to about
2%, not exactly; the others hold to the sampling error.

Fig. 6: for l = [0.3, 0.3, 0.4] the configurations (rotated about the base by one angle so
that the equal case's end effector points where the paper's does) are compared with the
printed ones to {ATOL_FIG6_CONFIG_DEG:g} degrees. Where several sampled configurations reach a
component's maximum to within the sampling resolution (joint 1 and joint 3 failing: both
elbow branches; joint 2 failing: every configuration with link 3 perpendicular to the end
effector), the tie is broken toward the equal case's configuration.
Fig. 7: for l = [0.43, 0.29, 0.28] the four configurations differ by up to
{spread7:.0f} degrees, against {spread6:.0f} degrees for the Fig. 6 robot.
"""
