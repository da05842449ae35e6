"""Section IV: designing for several failure-probability cases at once (Figs. 4-7)."""

from __future__ import annotations

import numpy as np

from ...paper_data import (
    FIG4_OPTIMAL_L3,
    FIG5B_SLOPE,
    FIG6_CONFIG_EQUAL_AND_JOINT2_DEG,
    FIG6_CONFIG_JOINT1_AND_JOINT3_DEG,
    FIG6_LINK_LENGTHS,
    FIG7_LINK_LENGTHS,
)
from ..core import ReportContext, ResultRow, SectionResult, row_close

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
#: Designs within this of the best objective form the optimal family (Fig. 4); above the
#: sampling error of the maxima, below the gap to designs off l3 = 0.4.
FAMILY_ATOL = 1e-3
#: Fig. 5: a component "depends only on" a quantity when its spread along every level set
#: of that quantity is below this fraction of the component's range over the region.
DEPENDENCE_RTOL = 0.05
#: Fig. 6: the paper prints whole degrees; its two configurations put the end effector at
#: radii 0.403 and 0.407 (rounding); manifold samples are 1 degree apart.
CONFIG_ATOL_DEG = 3.0
#: Fig. 7: "quite different" configurations: the largest joint-angle difference between
#: two components' configurations exceeds four times that of the paper's Fig. 6 (5 deg).
FIG7_MIN_SPREAD_DEG = 20.0


def _spread(values, key, mask):
    """Largest (max - min) of ``values`` over the level sets of ``key`` within ``mask``."""
    keys = np.round(key[mask], 9)
    v = values[mask]
    worst = 0.0
    for k in np.unique(keys):
        s = v[keys == k]
        if s.size > 1:
            worst = max(worst, float(s.max() - s.min()))
    return worst


def _config_spread_deg(q):
    d = np.degrees(np.abs(np.mod(q[:, None, :] - q[None, :, :] + np.pi, 2 * np.pi) - np.pi))
    return float(d.max())


def run(ctx: ReportContext) -> SectionResult:
    from ...plotting.sweep import component_maps_figure, configurations_figure, objective_figure
    from ...sweep.engine import SweepSpec, evaluate_design, run_sweep
    from ...sweep.executor import make_executor
    from ...sweep.result import DesignResult

    step, points, samples, backend = RESOLUTION[ctx.mode]
    spec = SweepSpec(step=step, points=points, manifold_samples=samples, backend=backend)
    workers = 1 if ctx.mode == "quick" else None
    with make_executor(workers) as ex:
        res = run_sweep(spec, ex, progress=ctx.progress)
    L = res.link_lengths
    rows: list[ResultRow] = []

    # Fig. 4: the optimal family.
    F = res.objective("same")
    fam = F >= np.nanmax(F) - FAMILY_ATOL
    gap = float(np.max(np.abs(L[fam, 2] - FIG4_OPTIMAL_L3)))
    on_line = np.isclose(L[:, 2], FIG4_OPTIMAL_L3)
    off = ~on_line
    margin = float(np.nanmax(F) - np.nanmax(F[off]))
    rows.append(ResultRow(
        "IV", "Fig. 4", f"designs within {FAMILY_ATOL:g} of the best F lie on l3 = 0.4",
        "l3 = 0.4", f"{int(fam.sum())} designs, l3 in [{L[fam, 2].min():.2f}, "
        f"{L[fam, 2].max():.2f}]; best off the line is {margin:.2e} lower",
        "abs 1e-9 on l3", bool(gap <= 1e-9), gap))
    best = res.best("same")
    rows.append(row_close("IV", "Fig. 4", "l3 of the best design", FIG4_OPTIMAL_L3,
                          best.link_lengths[2], 1e-9))
    Fa = res.objective("any")
    dF = float(np.max(Fa[fam] - F[fam]))
    rows.append(ResultRow(
        "IV", "Sec. IV text", "family: each case anywhere gains nothing over the same location",
        "no loss of optimality", f"max F_any - F_same = {dF:.2e}", f"abs {FAMILY_ATOL:g}",
        bool(dF <= FAMILY_ATOL), dF))

    # Fig. 5: functional dependencies of each component (each maximized on its own).
    C = res.components("any")
    l1, l2 = L[:, 0], L[:, 1]
    s12 = l1 + l2
    every = np.ones(len(L), dtype=bool)
    below = l1 < 1 - FIG5B_SLOPE * l2 - 1e-9
    above = l1 > 1 - FIG5B_SLOPE * l2 + 1e-9
    checks = [
        ("Fig. 5(a)", "equal case, l1 + l2 < 0.6: a function of l1 + l2", 0, s12,
         s12 < 0.6 - 1e-9),
        ("Fig. 5(b)", "joint 1, below l1 = 1 - (sqrt2/2+1) l2: a function of l2", 1, l2, below),
        ("Fig. 5(b)", "joint 1, above that line: a function of l1 + l2", 1, s12, above),
        ("Fig. 5(c)", "joint 2: a function of l1 + l2", 2, s12, every),
        ("Fig. 5(d)", "joint 3: a function of l1", 3, l1, every),
    ]
    spreads = []
    for where, item, c, key, mask in checks:
        spread = _spread(C[:, c], key, mask)
        span = float(np.ptp(C[mask, c]))
        rel = spread / span
        spreads.append(f"{where} {100 * rel:.2g}%")
        rows.append(ResultRow(
            "IV", where, item + " (spread on level sets / range)", "depends only on it",
            f"spread {spread:.2e} of range {span:.3f} ({100 * rel:.2f}%)",
            f"rel {DEPENDENCE_RTOL:g}", bool(rel <= DEPENDENCE_RTOL), rel))

    # Fig. 6: configurations of l = [0.3, 0.3, 0.4], compared modulo the base rotation.
    d6 = res.design(res.find(FIG6_LINK_LENGTHS), "same")
    paper_eq = np.radians(FIG6_CONFIG_EQUAL_AND_JOINT2_DEG)
    psi_paper = _ee_angle(FIG6_LINK_LENGTHS, paper_eq)
    psi_ours = np.arctan2(d6.locations[0, 1], d6.locations[0, 0])
    q6 = d6.configurations.copy()
    q6[:, 0] += psi_paper - psi_ours  # one base rotation for all four cases
    q6 = np.degrees(np.mod(q6 + np.pi, 2 * np.pi) - np.pi)
    wanted = [FIG6_CONFIG_EQUAL_AND_JOINT2_DEG, FIG6_CONFIG_JOINT1_AND_JOINT3_DEG,
              FIG6_CONFIG_EQUAL_AND_JOINT2_DEG, FIG6_CONFIG_JOINT1_AND_JOINT3_DEG]
    for c, label in enumerate(res.labels):
        rows.append(row_close(
            "IV", "Fig. 6", f"l = [0.3, 0.3, 0.4], {label}: theta (deg, base rotated so the "
            "equal case's end effector matches the paper's)", wanted[c], q6[c],
            CONFIG_ATOL_DEG, digits=3))
    spread6 = _config_spread_deg(d6.configurations)

    # Fig. 7: l = [0.43, 0.29, 0.28] (off the 0.02 grid only by rounding; evaluated directly).
    out7 = evaluate_design(FIG7_LINK_LENGTHS, spec)
    d7 = DesignResult(np.asarray(FIG7_LINK_LENGTHS, float), float(out7["same_objective"]),
                      out7["same_components"], out7["same_configurations"],
                      out7["same_locations"], "same")
    spread7 = _config_spread_deg(d7.configurations)
    rows.append(ResultRow(
        "IV", "Fig. 7", "l = [0.43, 0.29, 0.28]: configurations of the four cases differ "
        "widely (largest joint-angle difference between two cases)",
        "quite different (Fig. 6: very close, 5 deg)",
        f"{spread7:.1f} deg (Fig. 6 design: {spread6:.1f} deg)",
        f">= {FIG7_MIN_SPREAD_DEG:g} deg", bool(spread7 >= FIG7_MIN_SPREAD_DEG), spread7))

    figures = [
        ctx.save_figure(objective_figure(res, "same"), "s4_fig4_objective",
                        "Fig. 4: objective of eq. (30) over (l1, l2) with all cases at the "
                        "same location; red circles: designs within 1e-3 of the best"),
        ctx.save_figure(component_maps_figure(res, "any"), "s4_fig5_components",
                        "Fig. 5: each component of eq. (30) maximized on its own"),
        ctx.save_figure(configurations_figure(d6), "s4_fig6_configurations",
                        "Fig. 6: l = [0.30, 0.30, 0.40] in the optimal configuration of each "
                        "component (same end-effector location)"),
        ctx.save_figure(configurations_figure(d7), "s4_fig7_configurations",
                        "Fig. 7: l = [0.43, 0.29, 0.28] in the optimal configuration of each "
                        "component (same end-effector location)"),
    ]
    p = res.parameters
    text = f"""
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

Fig. 4: {int(fam.sum())} designs are within {FAMILY_ATOL:g} of the best objective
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
printed ones to {CONFIG_ATOL_DEG:g} degrees. Where several sampled configurations reach a
component's maximum to within the sampling resolution (joint 1 and joint 3 failing: both
elbow branches; joint 2 failing: every configuration with link 3 perpendicular to the end
effector), the tie is broken toward the equal case's configuration.
Fig. 7: for l = [0.43, 0.29, 0.28] the four configurations differ by up to
{spread7:.0f} degrees, against {spread6:.0f} degrees for the Fig. 6 robot.
"""
    return SectionResult(SECTION_ID, TITLE, text=text, rows=rows, figures=figures,
                         parameters=dict(p, mode=ctx.mode, seconds=round(res.seconds, 2)))


def _ee_angle(link_lengths, theta) -> float:
    phi = np.cumsum(theta)
    lengths = np.asarray(link_lengths, dtype=float)
    return float(np.arctan2(np.sum(lengths * np.sin(phi)), np.sum(lengths * np.cos(phi))))
