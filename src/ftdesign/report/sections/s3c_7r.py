"""Section III.C: optimally fault-tolerant spatial 7R robots (eq. 20-24)."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ...measures import singular_values
from ...paper_data import EQ24_JACOBIAN, EQ24_WEIGHTS, SIGMA_7R
from ...plotting.realize import plot_spatial_design
from ...probabilities import weights_from_probabilities
from ...realize import realize_spatial
from ...spatial7r.alignment import align_jacobians
from ...spatial7r.design import optimal_revolute_jacobian
from ...spatial7r.nearest import closest_exact_design
from ...spatial7r.parameterization import revolute_defect
from ...tolerances import (
    ATOL_7R_CHECKS,
    ATOL_EQ24_ENTRIES,
    ATOL_EQ24_WEIGHTS,
    ATOL_EXACT_7R,
    HALF_UNIT_TWO_DIGITS,
)
from ..core import ReportContext, ResultRow, SectionResult, row_close

SECTION_ID = "III.C"
TITLE = "Spatial 7R robots for positioning and orienting (Section III.C)"
ORDER = 40

#: Random starts (exact solve, nearest search) per report mode.
#: In quick mode the printed weights are solved from one start only, the exact design
#: nearest to eq. (24) (a few seconds in all); the other modes use seeded random starts.
STARTS = {"quick": (0, 1), "default": (128, 2), "full": (256, 8)}
#: Random starts of the equal-probability solve, and near-misses handed on to the
#: nearest search, per mode.
EQUAL_STARTS = {"quick": 8, "default": 32, "full": 256}
EQUAL_CANDIDATES = {"quick": 1, "default": 4, "full": 4}


def _printed_rows(d: Any, design: Any) -> list[ResultRow]:
    """The design for the printed weights: exact, its weights, eq. (21), (20), the robot."""
    J = d.jacobian
    return [
        ResultRow(
            "III.C", "eq. (24), footnote 1", "printed weights: exact optimal 7R Jacobian found",
            "exists (rounded weights)", f"exact: {d.exact}, residual {d.residual:.1e}",
            f"residual <= {ATOL_EXACT_7R:g}", bool(d.exact), d.residual),
        row_close(
            "III.C", "eq. (24), footnote 1", "achieved weights vs printed weights",
            EQ24_WEIGHTS, d.weights, ATOL_EQ24_WEIGHTS, digits=3),
        row_close(
            "III.C", "eq. (21)", "singular values of the computed J vs sqrt(7/3)",
            np.full(6, SIGMA_7R), singular_values(J), ATOL_7R_CHECKS),
        row_close(
            "III.C", "eq. (20)", "computed J: revolute columns (max | ||w||-1 |, |v.w|)",
            0.0, revolute_defect(J), ATOL_7R_CHECKS, paper_text="0"),
        row_close(
            "III.C", "[19], robots issue", "7R robot: Jacobian at q vs computed J (all 6 rows)",
            0.0, design.verification_error, ATOL_7R_CHECKS, paper_text="0"),
    ]


def _nearest_printed_rows(closest: Any, al: Any) -> list[ResultRow]:
    """The exact design nearest to the printed eq. (24), against it."""
    return [
        ResultRow(
            "III.C", "eq. (24)", "exact design nearest to printed J: exact",
            "exact", f"exact: {closest.exact}, residual {closest.residual:.1e}",
            f"residual <= {ATOL_EXACT_7R:g}", bool(closest.exact), closest.residual),
        ResultRow(
            "III.C", "eq. (24)", "nearest exact design vs printed J, up to rotation and signs",
            "eq. (24), 42 two-digit entries",
            f"max entry gap {al.max_abs_gap:.4f}, rms {al.rms_gap:.4f}",
            f"abs {ATOL_EQ24_ENTRIES:g}", bool(al.max_abs_gap <= ATOL_EQ24_ENTRIES),
            al.max_abs_gap),
        row_close(
            "III.C", "eq. (24), footnote 1", "its weights, rounded to two digits",
            EQ24_WEIGHTS, closest.weights, HALF_UNIT_TWO_DIGITS, digits=3),
    ]


def _equal_rows(eq: Any) -> list[ResultRow]:
    """Equal probabilities: no exact design found, and the nearest realizable weights."""
    return [
        ResultRow(
            "III.C", "Section III.C, [16]", "equal probabilities: no exact design",
            "none found", f"exact: {eq.exact}, best residual {eq.target_residual:.3g} "
            f"({eq.starts} starts)", f"residual > {ATOL_EXACT_7R:g}", not eq.exact,
            eq.target_residual),
        ResultRow(
            "III.C", "beyond the paper", "equal probabilities: nearest realizable weights",
            "-", f"distance {eq.distance:.4f}, design residual {eq.residual:.1e}, "
            f"w' = [{', '.join(f'{x:.4f}' for x in eq.weights)}]",
            f"design residual <= {ATOL_EXACT_7R:g}",
            bool(eq.residual <= ATOL_EXACT_7R and eq.distance > 0), eq.distance),
    ]


def _figure(ctx: ReportContext, design: Any) -> Any:
    """The drawing of the 7R robot for the printed weights."""
    ax = plot_spatial_design(design, probabilities=EQ24_WEIGHTS,
                             title="Optimal 7R robot for the Section III.C weights")
    return ctx.save_figure(
        ax.figure, "s3c_7r_robot",
        "Joint axes and common normals of the 7R robot realizing the exact optimal Jacobian "
        "for the printed Section III.C weights (colour: failure probability).")


def run(ctx: ReportContext) -> SectionResult:
    starts, near_starts = STARTS[ctx.mode]
    # 1. The exact design nearest to the printed eq. (24).
    closest = closest_exact_design(EQ24_JACOBIAN)
    al = align_jacobians(closest.jacobian, EQ24_JACOBIAN)
    ctx.progress(1, 4)
    # 2. The printed weights of Section III.C.
    t0 = time.perf_counter()
    d = optimal_revolute_jacobian(EQ24_WEIGHTS, seed=ctx.seed, starts=starts,
                                  nearest_starts=near_starts,
                                  initial=[closest.jacobian] if starts == 0 else ())
    t_design = time.perf_counter() - t0
    how = ("one start, the exact design nearest to eq. (24)" if starts == 0
           else f"seeded random starts (seed {ctx.seed}, up to {starts})")
    ctx.progress(2, 4)
    design = realize_spatial(d.jacobian, name="7R Section III.C")
    rows = _printed_rows(d, design) + _nearest_printed_rows(closest, al)
    # 3. Equal probabilities.
    eq = optimal_revolute_jacobian(np.full(7, 1 / 7), seed=ctx.seed,
                                   starts=EQUAL_STARTS[ctx.mode],
                                   nearest_starts=near_starts,
                                   candidates=EQUAL_CANDIDATES[ctx.mode])
    ctx.progress(3, 4)
    rows += _equal_rows(eq)
    # 4. The drawing.
    figures = [_figure(ctx, design)]
    ctx.progress(4, 4)
    text = _text(d=d, t_design=t_design, how=how, first=align_jacobians(d.jacobian,
                                                                        EQ24_JACOBIAN),
                 al=al, closest=closest, eq=eq)
    return SectionResult(SECTION_ID, TITLE, text=text, rows=rows, figures=figures,
                         parameters={"seed": ctx.seed, "starts": starts,
                                     "nearest_starts": near_starts,
                                     "atol_exact": ATOL_EXACT_7R,
                                     "atol_eq24_entries": ATOL_EQ24_ENTRIES})


def _text(*, d: Any, t_design: float, how: str, first: Any, al: Any, closest: Any,
          eq: Any) -> str:
    return f"""
A revolute column is [v; omega] with ||omega|| = 1 and v orthogonal to omega (eq. 20), so the
isotropic Jacobian of eq. (18) is not a 7R Jacobian. ftdesign parameterizes each column by
eq. (22), fixes ||v_i|| by eq. (23) and solves J J^T = (7/3) I by Levenberg-Marquardt from
seeded random starts (exact means every condition holds to {ATOL_EXACT_7R:g}).
One rotation of the world frame is fixed (3 of the 21 angles); of the 21 isotropy
equations 3 hold identically, so for given weights the system is square
(18 x 18): the realizable weights form a region with a boundary, not a lower-dimensional
set. Equal weights are outside the region as far as the searches tell.

For the printed weights (normalized to sum one, as eq. (4) requires; printed, they sum
to {EQ24_WEIGHTS.sum():.2f}) the solver ({how}) found an exact design after {d.starts}
start(s) ({t_design:.1f} s here); its weights equal the normalized printed ones to
{np.max(np.abs(d.weights - weights_from_probabilities(EQ24_WEIGHTS))):.1e}. After the best
rotation and column signs it differs from eq. (24) by up to {first.max_abs_gap:.3f} (rms
{first.rms_gap:.3f}). From random starts the solver finds other members of the solution
set than eq. (24) (the square system has several real solutions for these weights), and
the printed weights lie close to the boundary of the region, where solutions move fast
with the weights. To compare with eq. (24) itself, the
exact design nearest to the printed matrix was computed (weights free, starting from
eq. (24)): it differs from eq. (24) by at most {al.max_abs_gap:.4f} (rms
{al.rms_gap:.4f}) after rotation and signs, and its weights
[{', '.join(f'{x:.4f}' for x in closest.weights)}] round to the printed ones. The
two-digit eq. (24) itself is not exact (its singular values and axis norms are off by
its rounding, see Section III.A above).

For equal probabilities no start converged (best residual {eq.target_residual:.3g}).
The nearest realizable weights found are at distance {eq.distance:.4f}. This is an upper
bound from local searches. It does not prove that no design exists; see docs/7r.md and
`ftdesign feasibility-7r`.
"""
