"""Beyond the paper: the failure-tolerant workspace of the Fig. 1 and Section IV designs."""

from __future__ import annotations

import numpy as np

from ...arm import arm_from_links
from ...ftw import LimitSearch, WorkspaceGrid, optimize_limits
from ...ftw.literature import LOCAL_DESIGNS, compare_with_literature
from ...ftw.planar import planar_ftw, planar_membership, reference_membership
from ...ftw.planar.closed_form import annuli_area, full_turn_annuli, tolerant_annulus
from ...ftw.planar.convergence import area_convergence, lock_convergence
from ...plotting.ftw import plot_design_comparison, plot_reliability_map, plot_workspace_sets
from ..core import ReportContext, ResultRow, SectionResult

SECTION_ID = "V"
TITLE = "Beyond the paper: failure-tolerant workspace (the future work of Section V)"
ORDER = 70

#: Not a paper figure: keeps the coverage table from reading "Fig. 1" in the captions.
WHERE = "beyond the paper"

#: Per mode: designs of the comparison, final grid, multi-start counts (fixed designs,
#: joint optimum) and the search settings of optimize_limits.
SETTINGS = {
    "quick": {
        "designs": ("Fig. 1, equal", "Fig. 1, joint 2", "Section IV, x = 0.2"),
        "resolution": 64, "starts": 1, "joint_starts": 2,
        "search": {"maxiter": 6, "search_resolution": 24, "refine_resolution": 32,
                   "refine_iterations": 20, "popsize": 6},
        "exact_resolution": 128, "convergence": (32, 64, 128), "reference_grid": 20,
        "lock_samples": (8, 32, 128),
    },
    "default": {
        "designs": tuple(LOCAL_DESIGNS), "resolution": 128, "starts": 2, "joint_starts": 3,
        "search": {"maxiter": 15, "search_resolution": 32, "refine_resolution": 48,
                   "refine_iterations": 40},
        "exact_resolution": 256, "convergence": (64, 128, 256, 512), "reference_grid": 28,
        "lock_samples": (8, 32, 128, 720),
    },
    "full": {
        "designs": tuple(LOCAL_DESIGNS), "resolution": 192, "starts": 4, "joint_starts": 8,
        "search": {}, "exact_resolution": 512, "convergence": (64, 128, 256, 512, 1024),
        "reference_grid": 40, "lock_samples": (8, 32, 128, 720),
    },
}

#: Designs whose full-turn sets are checked against the closed forms.
EXACT_DESIGNS = ("Fig. 1, equal", "Fig. 1, joint 1", "Fig. 1, joint 2", "Fig. 1, joint 3",
                 "Section IV, x = 0.1", "Section IV, x = 0.3", "Section IV, x = 0.5")

#: Limits of the reference check (degrees): A, and C with joint 1 limited (sampled T_2, T_3).
REFERENCE_A = np.radians([[-40, 70], [-100, 30], [20, 150]])
REFERENCE_C = np.radians([[-90, 120], [-150, 150], [-10, 170]])

#: "More than twice" (Bader & Maciejewski 2020, abstract).
CLAIMED_RATIO = 2.0


def _exact_rows(res: int) -> list[ResultRow]:
    rows = []
    for name in EXACT_DESIGNS:
        ln = LOCAL_DESIGNS[name]
        exact = full_turn_annuli(ln)
        r = planar_ftw(ln, resolution=res)
        want = [annuli_area(exact["W"])] + [annuli_area(t) for t in exact["T"]] \
            + [annuli_area(exact["FTW"])]
        got = [r.pre_failure_measure, *r.tolerant_measure.tolist(), r.ftw_measure]
        gap = float(np.max(np.abs(np.subtract(want, got))))
        rows.append(ResultRow(
            "V", WHERE, f"{name}, C unlimited, A = full turns: |W|, |T_1|, |T_2|, |T_3|, "
            "|FTW| against the closed-form annuli", _fmt(want), _fmt(got),
            f"error estimate {r.error_estimate:.1e}", gap <= r.error_estimate, gap))
    ln = LOCAL_DESIGNS["Section IV, x = 0.3"]
    A = np.tile([-np.pi, np.pi], (3, 1))
    A[1] = np.radians([-90, 90])
    r = planar_ftw(ln, artificial_limits=A, resolution=res)
    want = annuli_area(tolerant_annulus(ln, 1, *A[1]))
    gap = abs(r.tolerant_measure[1] - want)
    rows.append(ResultRow(
        "V", WHERE, "l = [0.3, 0.3, 0.4], joint 2 locked in [-90, 90] deg: |T_2| against the "
        "annulus of the extreme merged link lengths", f"{want:.5f}",
        f"{r.tolerant_measure[1]:.5f}", f"error estimate {r.error_estimate:.1e}",
        gap <= r.error_estimate, gap))
    return rows


def _fmt(values) -> str:
    return "[" + ", ".join(f"{v:.4f}" for v in values) + "]"


def _convergence_rows(resolutions, lock_samples) -> tuple[list[ResultRow], str, str]:
    ln = LOCAL_DESIGNS["Fig. 1, equal"]
    exact = full_turn_annuli(ln)
    ex = {"pre_failure_area": annuli_area(exact["W"]),
          "tolerant_area": [annuli_area(t) for t in exact["T"]],
          "ftw_area": annuli_area(exact["FTW"])}
    table = area_convergence(ln, resolutions, exact=ex)
    errors = [t["error"] for t in table]
    estimates = [t["error_estimate"] for t in table]
    falls = errors[-1] < errors[0]
    rows = [ResultRow(
        "V", WHERE, "convergence with the grid (Fig. 1 equal design, full turns): largest area "
        f"error at {resolutions[0]} ... {resolutions[-1]} cells a side",
        "falls with the cell size", ", ".join(f"{e:.1e}" for e in errors),
        "finest error below twice its estimate", bool(falls and errors[-1] <= 2 * estimates[-1]),
        errors[-1])]
    conv = "; ".join(f"{t['resolution']}: error {t['error']:.1e} (estimate "
                     f"{t['error_estimate']:.1e})" for t in table)
    A = np.radians([[-20, 20], [-105, 105], [-108, 108]])
    locks = lock_convergence(LOCAL_DESIGNS["Fig. 1, joint 2"], lock_samples, artificial_limits=A,
                             resolution=resolutions[-2])
    missing = sum(t["missing_cells"] for t in locks)
    extra = [t["extra_cells"] for t in locks]
    rows.append(ResultRow(
        "V", WHERE, "sampled lock angles (every T_i from M angles) against the exact route, "
        f"M = {', '.join(str(t['lock_samples']) for t in locks)}: extra grid points",
        "outer estimate, converging", f"extra {extra}, missing {missing}",
        "missing 0, extra non-increasing",
        bool(missing == 0 and all(a >= b for a, b in zip(extra, extra[1:], strict=False))),
        float(extra[-1])))
    lk = "; ".join(f"M = {t['lock_samples']}: |FTW| off by {t['ftw_error']:+.1e}"
                   for t in locks)
    return rows, conv, lk


def _reference_row(res: int) -> ResultRow:
    ln = [1.0, 0.8, 0.6]
    pts = WorkspaceGrid.covering_disc(sum(ln), res).centers().reshape(-1, 2)
    limits = {"physical_limits": REFERENCE_C, "artificial_limits": REFERENCE_A}
    W, T = planar_membership(ln, pts, **limits, lock_samples=90)
    Wr, Tr = reference_membership(ln, pts, **limits, lock_samples=90, samples=360)
    differ = int((W != Wr).sum() + (T != Tr).sum())
    return ResultRow(
        "V", WHERE, f"fast path against the per-point, per-lock-angle inverse-kinematics "
        f"reference ({res} x {res} grid, joint 1 limited, 90 lock angles)", "same membership",
        f"{differ} of {W.size * 4} memberships differ", "at most 2 boundary points",
        differ <= 2, float(differ))


def run(ctx: ReportContext) -> SectionResult:
    cfg = SETTINGS[ctx.mode]
    rows = _exact_rows(cfg["exact_resolution"])
    conv_rows, conv_text, lock_text = _convergence_rows(cfg["convergence"], cfg["lock_samples"])
    rows += conv_rows
    rows.append(_reference_row(cfg["reference_grid"]))
    designs = {k: LOCAL_DESIGNS[k] for k in cfg["designs"]}
    cmp = compare_with_literature(designs=designs, resolution=cfg["resolution"],
                                  starts=cfg["starts"], joint_starts=cfg["joint_starts"],
                                  seed=ctx.seed, progress=ctx.progress, **cfg["search"])
    rows += _literature_rows(cmp)

    # R(A) against |FTW(A)|: unequal probabilities move the optimal limits
    p = (0.5, 0.25, 0.25)
    expected = optimize_limits(
        arm_from_links(LOCAL_DESIGNS["Fig. 1, joint 1"], probabilities=p), objective="expected",
        search=LimitSearch(resolution=cfg["resolution"], starts=cfg["starts"], seed=ctx.seed,
                           **cfg["search"]))
    figures = _figures(ctx, cmp, expected, p)
    text = _text(ctx, cmp, expected, p, conv_text, lock_text)
    params = {
        "mode": ctx.mode, "seed": ctx.seed, "resolution": cfg["resolution"],
        "starts": cfg["starts"], "joint_starts": cfg["joint_starts"],
        "search": cfg["search"], "exact_resolution": cfg["exact_resolution"],
        "convergence_resolutions": list(cfg["convergence"]),
        "lock_samples": list(cfg["lock_samples"]), "designs": list(designs),
    }
    return SectionResult(SECTION_ID, TITLE, text=text, rows=rows, figures=figures,
                         parameters=params)


def _literature_rows(cmp) -> list[ResultRow]:
    """The comparison with Bader & Maciejewski (2020): the jointly optimized planar 3R
    against the Fig. 1 designs, and against every fixed design it contains."""
    rows: list[ResultRow] = []
    ratios = cmp.ratios()
    fig1 = {k: v for k, v in ratios.items() if k.startswith("Fig. 1") and np.isfinite(v)}
    worst_fig1 = min(fig1.values())
    rows.append(ResultRow(
        "V", "Bader & Maciejewski 2020", "jointly optimized planar 3R against the Fig. 1 "
        "designs (total length 1, each with its own optimal A): smallest FTW-area ratio",
        "more than twice", f"{worst_fig1:.2f} (" + ", ".join(
            f"{k[8:]}: {v:.2f}" for k, v in fig1.items()) + ")",
        f"> {CLAIMED_RATIO:g}", bool(worst_fig1 > CLAIMED_RATIO), worst_fig1))
    best_name, best_area = cmp.best_local()
    rows.append(ResultRow(
        "V", "Bader & Maciejewski 2020", "the joint optimum is at least as large as every "
        "fixed design it contains (ratio to the best of them)", ">= 1",
        f"{cmp.ratio_to_best():.3f} (best fixed: {best_name}, {best_area:.4f})",
        f">= 1 - {cmp.joint.workspace.error_estimate:.1e} relative",
        bool(cmp.joint.value >= best_area - cmp.joint.workspace.error_estimate),
        cmp.ratio_to_best()))

    return rows


def _figures(ctx: ReportContext, cmp, expected, p) -> list:
    """The comparison bars, the sets of the joint optimum and of the equal-link design, and
    the reliability map for unequal probabilities."""
    names = list(cmp.local) + ["joint optimum"]
    areas = [v.value for v in cmp.local.values()] + [cmp.joint.value]
    return [
        ctx.save_figure(plot_design_comparison(
            [n.replace("Section IV, ", "IV ") for n in names], areas, highlight=len(names) - 1,
            title="FTW area with each design's own optimal artificial limits (total length 1)"
        ).figure, "s5_ftw_comparison",
            "Failure-tolerant areas of the locally optimal designs (Xie & Maciejewski 2018, "
            "the paper's Fig. 1 and the Section IV family l = [x, 0.6 - x, 0.4]) and of the "
            "jointly optimized design", where=WHERE),
        ctx.save_figure(plot_workspace_sets(cmp.joint.workspace).figure, "s5_ftw_joint_sets",
                        "The jointly optimized planar 3R: W(A), each T_i(A) and the FTW",
                        where=WHERE),
        ctx.save_figure(plot_workspace_sets(cmp.local["Fig. 1, joint 2"].workspace).figure,
                        "s5_ftw_equal_links_sets",
                        "The equal-link design of the paper's Fig. 1 (joint 2 case) with its "
                        "optimal artificial limits", where=WHERE),
        ctx.save_figure(plot_reliability_map(expected.workspace).figure, "s5_ftw_reliability",
                        f"Reliability map of the paper's Fig. 1 joint-1 design with the limits "
                        f"that maximize R(A) for p = {list(p)}", where=WHERE),
    ]


def _text(ctx: ReportContext, cmp, expected, p, conv_text: str, lock_text: str) -> str:
    """The section's text, with the numbers of the comparison."""
    ratios = cmp.ratios()
    fig1 = {k: v for k, v in ratios.items() if k.startswith("Fig. 1") and np.isfinite(v)}
    worst_fig1 = min(fig1.values())
    best_name, _ = cmp.best_local()
    jl = ", ".join(f"{v:.3f}" for v in cmp.joint.lengths)
    ja = "; ".join(f"[{lo:.1f}, {hi:.1f}]" for lo, hi in np.degrees(cmp.joint.artificial_limits))
    local_lines = "\n".join(
        f"- {k}: |FTW| = {v.value:.4f} (starts {v.spread()['worst']:.4f} ... "
        f"{v.spread()['best']:.4f})" for k, v in cmp.local.items())
    return f"""
Section V of the paper names, as future work, joint limits and their effect on the
workspace, and a fault-tolerance measure for a set of tasks that must stay possible after a
failure. This section computes the failure-tolerant workspace (docs/workspace.md):
W(A) = f(A) before a failure; T_i(A), the points still reachable when joint i locks
anywhere in its artificial range [a_i^lo, a_i^hi] while the other joints use their whole
physical range C; FTW(A) = W(A) ∩ T_1(A) ∩ ... ∩ T_n(A); the reliability map
rho(x) = sum_i w_i [x in T_i(A)] with the weights of eq. (4), and its integral R(A).

Exactness. Planar 3R membership is exact at every grid point: W(A) and T_1(A) by arcs of
at most six circles, T_2(A) and T_3(A) (joint 1 unlimited) by the extreme merged link
lengths. The rows check the closed forms of the full-turn case, the convergence with the
grid ({conv_text}), the sampled lock-angle route, an outer estimate ({lock_text}), and the
per-point inverse-kinematics reference. With full-turn limits no planar 3R has an FTW of
positive area (T_1 lies inside r <= l2 + l3 - l1, T_3 outside it): artificial limits are
what make it exist.

Comparison with Bader & Maciejewski (2020). Their abstract reports a jointly optimized
planar 3R with more than twice the failure-tolerant area of previously published locally
optimal designs. Each locally optimal design here gets its own optimal A for |FTW|:

{local_lines}

The jointly optimized design (links and A, total length 1) has |FTW| = {cmp.joint.value:.4f}:
l = [{jl}], A = {ja} deg (starts {cmp.joint.spread()['worst']:.4f} ...
{cmp.joint.spread()['best']:.4f}). That is {worst_fig1:.2f} to {max(fig1.values()):.2f} times the
Fig. 1 designs, in line with "more than twice", but only {cmp.ratio_to_best():.2f} times the
best design of the Section IV family ({best_name}), whose link lengths lie close to the
joint optimum. Two reasons for the difference: the designs Bader & Maciejewski compare
with are not these (their abstract does not say which), and the search here lets a range
A_i shrink to a point, so the best designs hold one joint still before a failure, a spare
joint (see docs/workspace.md). Designs with a zero link (Fig. 1 joint 3, x = 0 and 0.6)
are 2R arms and have no FTW area for any A.

R(A) for unequal probabilities: for the Fig. 1 joint-1 design and p = {list(p)}, the limits
that maximize R(A) give R = {expected.value:.4f}, R/|W| =
{expected.workspace.expected_fraction:.3f} (last figure).
Mode `{ctx.mode}`, seed {ctx.seed}.
"""
