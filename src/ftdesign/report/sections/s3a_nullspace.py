"""Sections II and III.A: the measure, the optimal null space and isotropic Jacobians."""

from __future__ import annotations

import numpy as np

from ...analysis.implied import null_vector_rounding_allowance, weights_from_null_vector
from ...isotropic import isotropic_design
from ...measures import analyze_jacobian, post_failure_singular_values, singular_values
from ...nullspace import optimal_null_space_row_norms, optimal_null_vector
from ...paper_data import EQ24_JACOBIAN, EQ24_WEIGHTS, FIG1_PROBABILITIES, SIGMA_7R
from ...probabilities import weights_from_probabilities
from ...tolerances import (
    ATOL_EQ24_AXIS_NORMS,
    ATOL_EQ24_SINGULAR_VALUES,
    ATOL_EXACT_CONSTRUCTION,
    HALF_UNIT_TWO_DIGITS,
)
from ..core import ReportContext, ResultRow, SectionResult, row_close

SECTION_ID = "III.A"
TITLE = "Optimal null spaces and isotropic Jacobians (Sections II, III.A, III.D.1)"
ORDER = 20


def _vec(x: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.3g}" for v in x) + "]"


def _fig1_rows(ctx: ReportContext) -> list[ResultRow]:
    """Eq. (15) and (18) for the four planar 3R cases of Fig. 1."""
    rows: list[ResultRow] = []
    for i, (case, p) in enumerate(FIG1_PROBABILITIES.items()):
        d = isotropic_design(2, p)
        rows.append(row_close(
            "III.A", "eq. (15), Fig. 1", f"planar 3R, {case}: post-failure sigma_min = w/||w||",
            optimal_null_vector(weights_from_probabilities(p)),
            post_failure_singular_values(d.jacobian)[:, -1], ATOL_EXACT_CONSTRUCTION,
        ))
        rows.append(row_close(
            "III.A", "eq. (18)", f"planar 3R, {case}: singular values of J (isotropic)",
            [1.0, 1.0], singular_values(d.jacobian), ATOL_EXACT_CONSTRUCTION,
        ))
        ctx.progress(i + 1, 7)
    return rows


def _fig2_row() -> ResultRow:
    """Fig. 2: spatial 4R, equal probabilities."""
    d4 = isotropic_design(3, [0.25] * 4)
    sv4 = post_failure_singular_values(d4.jacobian)
    return row_close(
        "III.B.2", "Fig. 2(a)", "3x4 isotropic J, equal p: singular values after each failure",
        np.tile([1.0, 1.0, 0.5], (4, 1)), sv4, ATOL_EXACT_CONSTRUCTION,
        paper_text="(1.00, 1.00, 0.50) for all 4",
    )


def _eq24_rows() -> tuple[list[ResultRow], dict[str, np.ndarray]]:
    """Eq. (24): the printed 7R Jacobian, compared to its two-digit rounding; the rows and
    the vectors the text quotes."""
    rows: list[ResultRow] = []
    a = analyze_jacobian(EQ24_JACOBIAN, EQ24_WEIGHTS)
    n_hat = a.null_space[:, 0]
    implied = weights_from_null_vector(n_hat)
    rows.append(row_close(
        "III.C", "eq. (24), footnote 1",
        "weights implied by the null vector of printed J (normalized to sum 1)",
        EQ24_WEIGHTS, implied, HALF_UNIT_TWO_DIGITS, digits=3,
    ))
    target = optimal_null_vector(EQ24_WEIGHTS)
    gaps = np.abs(n_hat - target)
    allowed = null_vector_rounding_allowance(EQ24_WEIGHTS, HALF_UNIT_TWO_DIGITS)
    rows.append(ResultRow(
        section="III.C", where="eq. (15), (24)",
        item="null vector of printed J vs w/||w|| (per entry, within the rounding of w)",
        paper=_vec(target), computed=_vec(n_hat),
        tolerance=f"per entry {allowed.min():.3f} to {allowed.max():.3f} (rounding of w)",
        passed=bool(np.all(gaps <= allowed)), gap=float(gaps.max()),
    ))
    rows.append(row_close(
        "III.C", "eq. (21), (24)", "singular values of printed J vs sqrt(7/3)",
        np.full(6, SIGMA_7R), a.singular_values, ATOL_EQ24_SINGULAR_VALUES, digits=4,
    ))
    omega = np.linalg.norm(EQ24_JACOBIAN[3:], axis=0)
    rows.append(row_close(
        "III.C", "eq. (20)", "printed J: ||omega_i|| = 1 (revolute columns)",
        np.ones(7), omega, ATOL_EQ24_AXIS_NORMS, digits=3,
    ))
    return rows, {"implied": implied, "n_hat": n_hat, "target": target, "gaps": gaps,
                  "allowed": allowed}


def _eq29_rows() -> list[ResultRow]:
    """Eq. (29): several degrees of redundancy, with clamping."""
    w = np.array([0.5, 0.1, 0.1, 0.1, 0.1, 0.1])
    nu = optimal_null_space_row_norms(w, 2)
    d = isotropic_design(4, w)
    return [
        row_close(
            "III.D.1", "eq. (29)",
            "4x6, w=[.5,.1,.1,.1,.1,.1]: clamped row norms of null space",
            [1.0] + [np.sqrt(1 / 5)] * 5, nu, ATOL_EXACT_CONSTRUCTION,
            paper_text="[1, sqrt(1/5) x 5]",
        ),
        row_close(
            "III.D.1", "eq. (27)", "4x6: post-failure sigma_min = sigma ||n_i|| of built J",
            nu, post_failure_singular_values(d.jacobian)[:, -1], ATOL_EXACT_CONSTRUCTION,
        ),
    ]


def run(ctx: ReportContext) -> SectionResult:
    rows = _fig1_rows(ctx)
    rows.append(_fig2_row())
    ctx.progress(5, 7)
    eq24, quoted = _eq24_rows()
    rows += eq24
    ctx.progress(6, 7)
    rows += _eq29_rows()
    ctx.progress(7, 7)
    return SectionResult(SECTION_ID, TITLE, text=_text(**quoted), rows=rows,
                         parameters={"atol_exact": ATOL_EXACT_CONSTRUCTION,
                                     "half_unit": HALF_UNIT_TWO_DIGITS})


def _text(implied: np.ndarray, n_hat: np.ndarray, target: np.ndarray, gaps: np.ndarray,
          allowed: np.ndarray) -> str:
    return f"""
The fault-tolerance measure of eq. (3) weights the smallest singular value left after each
locked-joint failure by the normalized failure probabilities of eq. (4). For an isotropic
Jacobian the post-failure sigma_min of joint i is sigma times the norm of row i of the
null-space basis (eq. 12, 27), so the optimum is the null vector w/||w|| of eq. (15), or
the clamped row norms of eq. (29) for several degrees of redundancy.

ftdesign builds the Jacobian of eq. (18) (in the corrected form of the reading notes) for
one degree of redundancy and an exact Givens (Chan-Li) construction for several; both are
compared here to machine precision (abs {ATOL_EXACT_CONSTRUCTION:g}).

The printed Jacobian of eq. (24) and its weights have two-digit entries (footnote 1), so
they are compared to their rounding error: the weights implied by the null vector of the
printed Jacobian, {np.array2string(implied, precision=4)}, must round to the printed
weights (abs {HALF_UNIT_TWO_DIGITS:g}); its singular values may differ from sqrt(7/3) by at
most the Frobenius norm of the rounding error, {ATOL_EQ24_SINGULAR_VALUES:.4f} (Weyl's
inequality), and each joint-axis norm from one by at most {ATOL_EQ24_AXIS_NORMS:.4f}.
Compared directly, the null vector {np.array2string(n_hat, precision=3)} differs from
w/||w|| = {np.array2string(target, precision=3)} by at most {gaps.max():.4f}: just above 0.01,
and well within what the two-digit rounding of w alone allows, {allowed.min():.3f} to
{allowed.max():.3f} per entry (first-order propagation of +-{HALF_UNIT_TWO_DIGITS:g} in every
weight).
"""
