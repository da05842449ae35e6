"""Beyond the paper: the optimal families characterized as whole robots (Section V)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...executor import make_executor
from ...family import FamilySettings, enumerate_family, level_set_family, study_family
from ...family.geometry import total_length
from ...family.study import FamilyStudy
from ...isotropic import isotropic_jacobian
from ...measures import analyze_jacobian
from ...paper_data import FIG1_PROBABILITIES, FIG4_OPTIMAL_L3
from ...plotting.family import (
    member_ftw_figure,
    members_figure,
    plot_level_set,
    plot_measures,
    plot_pareto,
)
from ...sweep.engine import SweepSpec, run_sweep
from ...tolerances import ATOL_EXACT_CONSTRUCTION, ATOL_GRID, ATOL_SWEEP_FAMILY
from ..core import FigureRef, ReportContext, ResultRow, SectionResult

SECTION_ID = "V.B"
TITLE = "Beyond the paper: the optimal families as whole robots (the future work of Section V)"
ORDER = 80
#: The extra this section needs: pinocchio builds the members' kinematics, coal checks
#: their links for collisions (``pip install ftdesign[urdf]``).
EXTRAS = {"urdf": ("pinocchio", "coal")}

#: Not a paper figure: keeps the coverage table from reading "Fig. 1" in the captions.
WHERE = "beyond the paper"

#: Per mode: presets of the planar 3R and positioning 4R families, the Section IV sweep
#: (step, points, manifold samples, backend) and the preset of its level-set members, the
#: link radius, and how many positioning members are characterized (None: all).
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"planar": "quick", "positioning": "quick", "positioning_members": 1,
              "limits": "quick", "limit_members": 1,
              "sweep": (0.1, 600, 180, "numpy"), "level_set": "quick", "workers": 1,
              "spatial": {"spatial_resolution": 8, "spatial_search_resolution": 6,
                          "spatial_lock_samples": 3, "spatial_half_widths": (90.0,),
                          "spatial_samples": 1 << 11, "exclusion_spatial_samples": 1 << 9,
                          "backend": "numpy"}},
    "default": {"planar": "default", "positioning": "quick", "positioning_members": None,
                "limits": "quick", "limit_members": None,
                "sweep": (0.05, 2000, 360, "auto"), "level_set": "quick", "workers": None,
                "spatial": {"spatial_resolution": 10, "spatial_search_resolution": 8,
                            "spatial_lock_samples": 4, "spatial_half_widths": (45.0, 90.0,
                                                                               135.0),
                            "spatial_samples": 1 << 12, "exclusion_spatial_samples": 1 << 10}},
    "full": {"planar": "full", "positioning": "default", "positioning_members": None,
             "limits": "default", "limit_members": None,
             "sweep": (0.02, 5000, 360, "auto"), "level_set": "default", "workers": None,
             "spatial": {}},
}

#: Capsule radius of the links at total length 1 (2 % of the length, a slender arm).
LINK_RADIUS = 0.02

#: Physical joint ranges of the joint-limit study: +-this (degrees) at every joint.
JOINT_LIMIT_DEG = 120.0

#: Fig. 2 (equal probabilities): the positioning 4R design.
FIG2_EQUAL = (0.25, 0.25, 0.25, 0.25)


def _finding(item: str, value: str, ok: bool = True, gap: float | None = None) -> ResultRow:
    return ResultRow(SECTION_ID, WHERE, item, "no published value (beyond the paper)", value,
                     "finding (finite)", bool(ok), gap)


def _count_row(item: str, want: int, got: int) -> ResultRow:
    return ResultRow(SECTION_ID, WHERE, item, f"{want} (derived by hand, docs/family.md)",
                     str(got), "abs 0", want == got, float(abs(want - got)))


def _local_row(name: str, J, weights, members) -> ResultRow:
    F0 = float(analyze_jacobian(J, weights).fault_tolerance)
    gap = max(abs(float(analyze_jacobian(m.design.jacobian, m.weights).fault_tolerance) - F0)
              for m in members)
    return ResultRow(SECTION_ID, WHERE, f"{name}: every member keeps the design's local F "
                     "(eq. 3) at its design configuration (sigma = 1)", f"F = {F0:.6f}",
                     f"max |F_member - F| = {gap:.1e}", f"abs {ATOL_EXACT_CONSTRUCTION:g}",
                     gap <= ATOL_EXACT_CONSTRUCTION, gap)


def _spread_text(st: FamilyStudy, key: str, digits: int = 3) -> str:
    s = st.spread(key)
    ratio = "inf" if s["ratio"] is None else f"{s['ratio']:.2f}"
    return f"{s['min']:.{digits}g} to {s['max']:.{digits}g} (x {ratio})"


def _findings(name: str, st: FamilyStudy) -> list[ResultRow]:
    rows = []
    for key, label in (("expected_tolerant_area", "R with its optimal A"),
                       ("ftw_area", "|FTW| with its optimal A"),
                       ("collision_free_fraction", "collision-free fraction"),
                       ("fault_tolerance_p10", "10th percentile of the best F over W"),
                       ("design_fault_tolerance", "F at the design configuration")):
        s = st.spread(key)
        rows.append(_finding(f"{name}: {label}, over the {len(st.measures)} members at total "
                             "length 1", _spread_text(st, key),
                             bool(np.isfinite(s["min"]) and np.isfinite(s["max"]))))
    rec = st.ranking.recommended
    rows.append(ResultRow(SECTION_ID, WHERE, f"{name}: the recommended member is on the Pareto "
                          "front of (R, collision-free fraction, workspace area)", "on the front",
                          st.measures[rec].label, "membership", rec in st.ranking.pareto))
    return rows


#: A family "differs globally" in a measure when its largest member exceeds its smallest by
#: more than this factor (well above the grid and sampling errors of the measures).
DIFFERENCE = 1.1

#: The measures the answer is read from (key, name).
GLOBAL_MEASURES = (("expected_tolerant_area", "R"), ("ftw_area", "|FTW|"),
                   ("collision_free_fraction", "the collision-free fraction"),
                   ("fault_tolerance_p10", "the 10th percentile of F"))


def _answer(studies: dict[str, FamilyStudy]) -> str:
    """The section's answer, read from the spreads (largest max/min ratio per family)."""
    parts, differ = [], False
    for name, st in studies.items():
        best_key, best_ratio = None, 1.0
        for key, label in GLOBAL_MEASURES:
            s = st.spread(key)
            ratio = np.inf if s["ratio"] is None and s["max"] > 0 else (s["ratio"] or 1.0)
            if ratio > best_ratio:
                best_key, best_ratio = label, ratio
        if best_key is None:
            parts.append(f"{name}: no measure differs")
            continue
        differ |= best_ratio > DIFFERENCE
        shown = "from zero" if np.isinf(best_ratio) else f"by a factor {best_ratio:.2f}"
        parts.append(f"{name} differs most in {best_key}, {shown}")
    head = "Yes." if differ else f"Hardly (every ratio below {DIFFERENCE:g})."
    return head + " Largest spread over the members: " + "; ".join(parts) + "."


def _ratio(a: float, b: float) -> str:
    return f"{a / b:.3g}" if b > 0 else ("1" if a == 0 else "inf")


def _limit_rows(st: FamilyStudy) -> list[ResultRow]:
    rows = []
    for m in st.measures:
        ref = m.unlimited
        ratio = m.pre_failure_area / ref.pre_failure_area
        allowed = 1.0 + (m.pre_failure_error + ref.pre_failure_error) / ref.pre_failure_area
        rows.append(ResultRow(
            SECTION_ID, WHERE, f"{m.label}, joints within +-{JOINT_LIMIT_DEG:g} deg: |W(C)| "
            "with the limits / without (limits can only shrink it)", "<= 1",
            f"{ratio:.4f}", f"<= 1 + error estimates = {allowed:.4f}", ratio <= allowed,
            None))
        eff = m.to_dict()["joint_limit_effect"]
        text = ", ".join(f"{k} x {v:.3g}" for k, v in eff.items() if v is not None)
        rows.append(_finding(f"{m.label}, joints within +-{JOINT_LIMIT_DEG:g} deg: each "
                             "measure with the limits / without", text,
                             all(v is None or np.isfinite(v) for v in eff.values())))
    return rows


def _settings(preset: str, seed: int, extra: dict | None = None) -> FamilySettings:
    return FamilySettings.preset(preset, link_radius=LINK_RADIUS, seed=seed, **(extra or {}))


def _planar_family(ctx: ReportContext, cfg: dict, ex: Any,
                   ) -> tuple[list[ResultRow], Any, Any, FamilyStudy]:
    """The Fig. 1(a) planar 3R family, equal probabilities: rows, p, family, study."""
    rows: list[ResultRow] = []
    p3 = np.asarray(FIG1_PROBABILITIES["equal"])
    J3 = isotropic_jacobian(2, p3, 1.0)
    fam3 = enumerate_family("planar", J3, p3)
    rows.append(_count_row("Fig. 1(a) planar 3R family: distinct robots (2^(n-1) sign "
                           "partitions; orders add none)", 4, len(fam3)))
    rows.append(_local_row("Fig. 1(a) family", J3, p3, fam3.members))
    st3 = study_family(fam3, p3, settings=_settings(cfg["planar"], ctx.seed), executor=ex)
    rows += _findings("Fig. 1(a) family", st3)
    return rows, p3, fam3, st3


def _limits_family(ctx: ReportContext, cfg: dict, ex: Any, fam3: Any,
                   p3: Any) -> tuple[list[ResultRow], FamilyStudy]:
    """The same family with physical joint limits."""
    lim = tuple((-np.radians(JOINT_LIMIT_DEG), np.radians(JOINT_LIMIT_DEG))
                for _ in range(3))
    nl = cfg["limit_members"]
    fam3l = fam3 if nl is None else fam3.select(range(len(fam3) - nl, len(fam3)))
    settings = _settings(cfg["limits"], ctx.seed, {"joint_limits": lim})
    st3l = study_family(fam3l, p3, settings=settings, executor=ex)
    return _limit_rows(st3l), st3l


def _positioning_family(ctx: ReportContext, cfg: dict, ex: Any,
                        ) -> tuple[list[ResultRow], Any, FamilyStudy]:
    """The Fig. 2 positioning 4R family, equal probabilities: rows, family, study."""
    rows: list[ResultRow] = []
    p4 = np.asarray(FIG2_EQUAL)
    J4 = isotropic_jacobian(3, p4, 1.0)
    fam4 = enumerate_family("positioning", J4, p4)
    rows.append(_count_row("Fig. 2(a) positioning 4R family: Gram classes (2^(n-1) sign "
                           "partitions)", 8, fam4.counts["gram_classes"]))
    rows.append(_count_row("Fig. 2(a) positioning 4R family: distinct robots (the classes "
                           "pair up by the last sign: -v_4 lies on the same axis line)",
                           4, len(fam4)))
    rows.append(_local_row("Fig. 2(a) family", J4, p4, fam4.members))
    keep = cfg["positioning_members"]
    sub4 = fam4 if keep is None else fam4.select(range(keep))
    st4 = study_family(sub4, p4, executor=ex,
                       settings=_settings(cfg["positioning"], ctx.seed, cfg["spatial"]))
    rows += _findings("Fig. 2(a) family" + ("" if keep is None else
                                            f" (first {keep} members)"), st4)
    return rows, fam4, st4


def _level_set_family(ctx: ReportContext, cfg: dict, ex: Any,
                      res: Any) -> tuple[list[ResultRow], FamilyStudy]:
    """The Section IV family: the level set of the best objective of the sweep ``res``."""
    rows: list[ResultRow] = []
    step = cfg["sweep"][0]
    fam_iv = level_set_family(res.link_lengths, res.objective("same"),
                              res.arrays["same_configurations"][:, 0])
    l3 = np.array([m.design.link_lengths[2] for m in fam_iv.members])
    gap = float(np.max(np.abs(l3 - FIG4_OPTIMAL_L3)))
    rows.append(ResultRow(SECTION_ID, WHERE, f"Section IV level-set family (sweep step "
                          f"{step:g}): every design within the family tolerance lies on "
                          "l3 = 0.4", "l3 = 0.4 (Fig. 4)",
                          f"{len(fam_iv)} designs, max |l3 - 0.4| = {gap:.1e}",
                          f"abs {ATOL_GRID:g}", gap <= ATOL_GRID, gap))
    p_iv = np.full(3, 1 / 3)
    st_iv = study_family(fam_iv, p_iv, settings=_settings(cfg["level_set"], ctx.seed),
                         executor=ex)
    rows += _findings("Section IV family", st_iv)
    return rows, st_iv


def _figures(ctx: ReportContext, st3: FamilyStudy, st4: FamilyStudy,
             st_iv: FamilyStudy) -> list[FigureRef]:
    """The figures of the three families."""
    figures = []
    fig = plot_pareto(st3).figure
    figures.append(ctx.save_figure(fig, "s6_family_fig1a_pareto",
                                   "The Fig. 1(a) planar 3R family (equal probabilities) at "
                                   "total length 1: R against the collision-free fraction, "
                                   "marker area by the workspace area", where=WHERE))
    figures.append(ctx.save_figure(plot_measures(st3).figure, "s6_family_fig1a_measures",
                                   "The Fig. 1(a) family: every measure relative to the best "
                                   "member", where=WHERE))
    figures.append(ctx.save_figure(members_figure(st3), "s6_family_fig1a_members",
                                   "The Fig. 1(a) family by R, with capsule links of radius "
                                   f"{LINK_RADIUS:g}", where=WHERE))
    figures.append(ctx.save_figure(member_ftw_figure(st3.recommended),
                                   "s6_family_fig1a_recommended_ftw",
                                   "The recommended Fig. 1(a) member: sets at the limits that "
                                   "maximize |FTW|, reliability map at those that maximize R",
                                   where=WHERE))
    figures.append(ctx.save_figure(plot_measures(st4).figure, "s6_family_fig2_measures",
                                   "The Fig. 2(a) positioning 4R family: measures relative to "
                                   "the best member", where=WHERE))
    figures.append(ctx.save_figure(members_figure(st4), "s6_family_fig2_members",
                                   "The Fig. 2(a) family by R: joint axes at the design "
                                   "configuration", where=WHERE))
    figures.append(ctx.save_figure(plot_level_set(st_iv).figure, "s6_family_section4",
                                   "The Section IV family l = [x, 0.6 - x, 0.4]: measures "
                                   "against l1", where=WHERE))

    return figures


def run(ctx: ReportContext) -> SectionResult:
    cfg = SETTINGS[ctx.mode]
    total = 5
    with make_executor(cfg["workers"]) as ex:
        rows, p3, fam3, st3 = _planar_family(ctx, cfg, ex)
        ctx.progress(1, total)
        more, st3l = _limits_family(ctx, cfg, ex, fam3, p3)
        rows += more
        ctx.progress(2, total)
        more, fam4, st4 = _positioning_family(ctx, cfg, ex)
        rows += more
        ctx.progress(3, total)
        step, points, samples, backend = cfg["sweep"]
        res = run_sweep(SweepSpec(step=step, points=points, manifold_samples=samples,
                                  backend=backend), executor=ex)
        ctx.progress(4, total)
        more, st_iv = _level_set_family(ctx, cfg, ex, res)
        rows += more
        ctx.progress(5, total)
    figures = _figures(ctx, st3, st4, st_iv)
    text = _text(ctx, fam3=fam3, fam4=fam4, st3=st3, st3l=st3l, st4=st4, st_iv=st_iv,
                 step=step, points=points, samples=samples)
    params = {"mode": ctx.mode, "seed": ctx.seed, "link_radius": LINK_RADIUS,
              "planar_preset": cfg["planar"], "positioning_preset": cfg["positioning"],
              "positioning_members": cfg["positioning_members"] or len(fam4),
              "sweep": list(cfg["sweep"]), "level_set_preset": cfg["level_set"],
              "joint_limits_deg": JOINT_LIMIT_DEG, "limits_preset": cfg["limits"],
              "seconds": {"fig1a": st3.seconds, "fig1a_limits": st3l.seconds,
                          "fig2a": st4.seconds,
                          "section4": st_iv.seconds}}
    return SectionResult(SECTION_ID, TITLE, text=text, rows=rows, figures=figures,
                         parameters=params)


def _text(ctx: ReportContext, *, fam3: Any, fam4: Any, st3: FamilyStudy, st3l: FamilyStudy,
          st4: FamilyStudy, st_iv: FamilyStudy, step: float, points: int,
          samples: int) -> str:
    def line(name: str, st: FamilyStudy) -> str:
        parts = [("R", "expected_tolerant_area"), ("|FTW|", "ftw_area"),
                 ("collision-free fraction", "collision_free_fraction"),
                 ("10th percentile of F", "fault_tolerance_p10"),
                 ("F at the design configuration", "design_fault_tolerance")]
        body = ", ".join(f"{label} {_spread_text(st, key)}" for label, key in parts)
        return f"- {name} ({len(st.measures)} members): {body}."

    table3 = st3.ranking.table()
    answer = _answer({"the Fig. 1(a) family": st3, "the Fig. 2(a) family": st4,
                      "the Section IV family": st_iv})
    sizes = [total_length(m.design) for m in fam3.members]
    w3 = st3.spread("pre_failure_area")
    zero_link = [m for m in st_iv.measures if np.min(m.design.link_lengths) <= ATOL_GRID]
    ends = (" A design with a zero-length link is a 2R arm, without failure-tolerant area: "
            + ", ".join(f"{m.label}: |FTW| = {m.ftw_area:.3g}" for m in zero_link) + "."
            if zero_link else "")
    f_iv = st_iv.spread("design_fault_tolerance")
    colliding = [m.label for m in st3.measures if not m.design_configuration_free]
    design_text = ("Every member's design configuration is free of self-collision."
                   if not colliding else
                   "The design configuration itself is in self-collision for "
                   + ", ".join(colliding) + " (a link crosses a non-adjacent one in the "
                   "plane): that member cannot use its own optimal configuration with "
                   "coplanar links.")
    limit_text = "; ".join(
        f"{m.label}: |W| x {m.pre_failure_area / m.unlimited.pre_failure_area:.3g}, "
        f"|FTW| x {_ratio(m.ftw_area, m.unlimited.ftw_area)}, R x "
        f"{_ratio(m.expected_tolerant_area, m.unlimited.expected_tolerant_area)}, "
        f"collision-free fraction {m.unlimited.collision_free_fraction:.2f} -> "
        f"{m.collision_free_fraction:.2f}" for m in st3l.measures)
    return f"""
Section V of the paper names as future work "the characterization of the families of
optimal robots with respect to practical considerations such as joint limits and self
collision, and how they affect the resulting workspace". Every locally optimal Jacobian J
comes with a family: its column sign flips and orders (Section III.B) keep every
post-failure singular value, and the Section IV objective is optimal on a whole line of
link lengths. Members with equal Gram matrices J^T J are the same robot up to a base
rotation and a mirror image (docs/family.md), so the Fig. 1(a) design has
{fam3.counts['robots']} distinct robots out of {fam3.counts['combinations']} combinations.
The Fig. 2(a) design has {fam4.counts['gram_classes']} Gram classes out of
{fam4.counts['combinations']}, realized as {fam4.counts['robots']} robots: a positioning
column fixes its axis only up to a circle of directions, and a flip of the last column is
realized on the same axis line with the opposite sense.

Each member is scaled to total length 1 and measured as a whole robot: |W(C)|; |FTW(A)|
and R(A), each with the artificial limits A that maximize it (ftdesign.ftw); the best F
over each point's self-motion, averaged over the workspace and at its 10th percentile; the
share of the joint space free of self-collision with capsule links of radius
{LINK_RADIUS:g} (pinocchio and coal, adjacent links exempt); and how much of |FTW| and R
survives when self-colliding configurations are banned before and after a failure.

Do members with equal local fault tolerance differ globally? {answer}

{line("Fig. 1(a) planar 3R", st3)}
{line("Fig. 2(a) positioning 4R", st4)}
{line("Section IV, l = [x, 0.6 - x, 0.4]", st_iv)}

The local measure is equal only at equal Jacobian scale (sigma = 1): at equal total length
the members differ already at their design configuration, because F grows with the arm's
size and the members' total lengths at sigma = 1 differ ({min(sizes):.3g} to
{max(sizes):.3g} for the Fig. 1(a) family). The failure-tolerant area separates the
members most; the workspace area hardly (Fig. 1(a): |W(C)| from {w3['min']:.3g} to
{w3['max']:.3g}, every member reaching about the whole disc of radius 1). The Section IV
designs share the objective of eq. (30) to {ATOL_SWEEP_FAMILY:g} and their local F at the
design configuration ({f_iv['min']:.4g} to {f_iv['max']:.4g}), yet differ globally as much
as the members of a sign/order family.{ends}

Physical joint limits. With every joint of the Fig. 1(a) members limited to
+-{JOINT_LIMIT_DEG:g} deg (relative angles, the artificial limits optimized again inside
them), the measures change by: {limit_text}. The rows above give every ratio.

{design_text}

Ranking of the Fig. 1(a) family (equal probabilities, total length 1, link radius
{LINK_RADIUS:g}; R banned: R once self-collision is banned before and after the failure):

{table3}

Recommended: {st3.ranking.reason}

Positioning and spatial members: their artificial limits come from the spatial optimizer of
ftdesign.ftw (seeded differential evolution over lock-lattice indices on a coarse voxel
grid, a polish on a finer one; stated in each member's record). Mode `{ctx.mode}`, seed
{ctx.seed}; the sweep of the Section IV family used step {step:g}, {points} points,
{samples} manifold samples per turn.
"""
