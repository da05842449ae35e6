"""Section III.B: robots generated from the optimal Jacobians (Figs. 1 and 2)."""

from __future__ import annotations

import numpy as np

from ...isotropic import isotropic_jacobian
from ...kinematics import geometric_jacobian
from ...measures import post_failure_singular_values
from ...multifailure.realized import end_effector_axis_distances
from ...paper_data import FIG1_LINK_LENGTHS, FIG1_PROBABILITIES, FIG2_POST_FAILURE_SINGULAR_VALUES
from ...plotting.realize import planar_designs_figure, spatial_designs_figure
from ...realize import realize_planar, realize_positioning
from ...tolerances import (
    ATOL_EXACT_CONSTRUCTION,
    ATOL_REALIZATION,
    ATOL_TWIST_DEG,
    HALF_UNIT_TWO_DIGITS,
)
from ..core import FigureRef, ReportContext, ResultRow, SectionResult, row_close

SECTION_ID = "III.B"
TITLE = "Robots from the optimal Jacobians: planar 3R (Fig. 1) and positioning 4R (Fig. 2)"
ORDER = 30

FIG2_CASES = {"equal": (0.25, 0.25, 0.25, 0.25), "joint 1": (1.0, 0, 0, 0),
              "joint 2": (0, 1.0, 0, 0), "joint 3": (0, 0, 1.0, 0), "joint 4": (0, 0, 0, 1.0)}
_LETTERS = "abcde"

#: How to read the drawings of Fig. 2 (shown in the figure's last panel).
FIG2_NOTE = ("Joint axes (coloured segments, arrow = positive sense),\n"
             "common normals (dashed), offsets d along the axes (grey),\n"
             "joint origins coloured by failure probability\n(0 pale yellow, 1 dark red),"
             " end effector (star).\n\nIn (b)-(e) the end effector lies on the\n"
             "axis of the failing joint.")


def _verification_row(section: str, where: str, what: str, target, realized) -> ResultRow:
    gap = float(np.max(np.abs(np.asarray(realized) - target)))
    return ResultRow(section, where, f"{what}: robot Jacobian at q (from the DH table) vs "
                     "the target", "target J of eq. (18)", f"max |difference| = {gap:.2g}",
                     f"abs {ATOL_REALIZATION:g}", gap <= ATOL_REALIZATION, gap)


def _fig1(ctx: ReportContext, total: int) -> tuple[list[ResultRow], FigureRef]:
    """Fig. 1: the planar 3R robots (sigma = 1), their rows and the saved figure."""
    rows: list[ResultRow] = []
    done = 0
    fig1_designs, fig1_titles = [], []
    for k, (case, p) in enumerate(FIG1_PROBABILITIES.items()):
        d = realize_planar(isotropic_jacobian(2, p, 1.0))
        where = f"Fig. 1({_LETTERS[k]})"
        rows.append(row_close("III.B.1", where, f"planar 3R, {case}: link lengths l (sigma = 1)",
                              FIG1_LINK_LENGTHS[case], d.link_lengths, ATOL_EXACT_CONSTRUCTION))
        realized = geometric_jacobian(d.robot, d.q)[:2]
        rows.append(_verification_row("III.B.1", where, f"planar 3R, {case}", d.jacobian,
                                      realized))
        if case != "equal":
            f = int(np.argmax(p))
            rows.append(row_close("III.B.1", where,
                                  f"joint {f + 1} failing: distance from end effector to "
                                  f"axis {f + 1} (m)", 0.0, end_effector_axis_distances(d)[f],
                                  ATOL_EXACT_CONSTRUCTION,
                                  paper_text="0 (end effector on the axis)"))
        fig1_designs.append(d)
        fig1_titles.append(f"({_LETTERS[k]}) {case}: l = ["
                           + ", ".join(f"{v:.3f}" for v in d.link_lengths) + "] m")
        done += 1
        ctx.progress(done, total)
    figure = ctx.save_figure(
        planar_designs_figure(fig1_designs, list(FIG1_PROBABILITIES.values()), fig1_titles,
                              title="Fig. 1: optimally fault-tolerant planar 3R robots "
                                    "(sigma = 1); ellipses: end-effector velocities for unit "
                                    "joint speed"),
        "fig1_planar_3r",
        "Fig. 1 reproduced: the planar 3R robots generated from the optimal isotropic "
        "Jacobians, joints coloured by failure probability, with the velocity ellipse before "
        "failure (solid) and after the most likely failure (dashed).", where="Fig. 1")
    ctx.progress(done + 1, total)
    return rows, figure


def _fig2(ctx: ReportContext, done: int, total: int) -> tuple[list[ResultRow], FigureRef]:
    """Fig. 2: the spatial positioning 4R robots, their rows and the saved figure."""
    rows: list[ResultRow] = []
    fig2_designs = []
    for k, (case, p) in enumerate(FIG2_CASES.items()):
        d = realize_positioning(isotropic_jacobian(3, p, 1.0))
        where = f"Fig. 2({_LETTERS[k]})"
        realized = geometric_jacobian(d.robot, d.q)[:3]
        rows.append(_verification_row("III.B.2", where, f"positioning 4R, {case}", d.jacobian,
                                      realized))
        rows.append(row_close("III.B.2", where,
                              f"positioning 4R, {case}: consecutive twist angles |alpha| (deg)",
                              [90.0] * 3, np.abs(np.degrees(d.robot.alpha[:3])), ATOL_TWIST_DEG,
                              paper_text="+-90 (the paper's choice)"))
        sv = post_failure_singular_values(realized)
        if case == "equal":
            rows.append(row_close("III.B.2", where,
                                  "equal p: singular values of the robot after each failure",
                                  np.tile([1.0, 1.0, 0.5], (4, 1)), sv, ATOL_EXACT_CONSTRUCTION,
                                  paper_text="(1.00, 1.00, 0.50) for each i"))
            rows.append(row_close("III.B.2", where,
                                  "equal p: as printed, two decimals",
                                  np.tile(FIG2_POST_FAILURE_SINGULAR_VALUES, (4, 1)),
                                  np.round(sv, 2), HALF_UNIT_TWO_DIGITS,
                                  paper_text="(1.00, 1.00, 0.50) for each i"))
        else:
            f = int(np.argmax(p))
            rows.append(row_close("III.B.2", where,
                                  f"joint {f + 1} failing: distance from end effector to "
                                  f"axis {f + 1} (m)", 0.0, end_effector_axis_distances(d)[f],
                                  ATOL_EXACT_CONSTRUCTION,
                                  paper_text="0 (end effector on the axis)"))
            rows.append(row_close("III.B.2", where,
                                  f"joint {f + 1} failing: post-failure ellipsoid semi-axes",
                                  [1.0, 1.0, 1.0], sv[f], ATOL_EXACT_CONSTRUCTION,
                                  paper_text="unit sphere"))
        fig2_designs.append(d)
        done += 1
        ctx.progress(done, total)
    figure = ctx.save_figure(
        spatial_designs_figure(fig2_designs, list(FIG2_CASES.values()),
                               [f"({_LETTERS[k]}) {case}" for k, case in enumerate(FIG2_CASES)],
                               title="Fig. 2: optimally fault-tolerant spatial positioning 4R "
                                     "robots (sigma = 1, consecutive twists +-90 deg)",
                               note=FIG2_NOTE),
        "fig2_positioning_4r",
        "Fig. 2 reproduced: positioning 4R robots for equal probabilities (a) and for each "
        "joint failing (b)-(e), with consecutive joint axes orthogonal as in the paper.",
        where="Fig. 2")
    ctx.progress(done + 1, total)
    return rows, figure


def run(ctx: ReportContext) -> SectionResult:
    # every mode draws Figs. 1 and 2: the coverage table needs them (about 5 s)
    total = len(FIG1_PROBABILITIES) + len(FIG2_CASES) + 2
    rows1, figure1 = _fig1(ctx, total)
    rows2, figure2 = _fig2(ctx, len(FIG1_PROBABILITIES) + 1, total)
    return SectionResult(SECTION_ID, TITLE, text=TEXT, rows=rows1 + rows2,
                         figures=[figure1, figure2],
                         parameters={"sigma": 1.0, "atol_exact": ATOL_EXACT_CONSTRUCTION,
                                     "atol_realization": ATOL_REALIZATION})


TEXT = f"""
Each optimal isotropic Jacobian of Section III.A is turned into a robot (the method of
reference [17]). A planar column j_i = z x (p_e - p_i) fixes the joint position relative
to the end effector, so the link lengths are l_i = ||j_i - j_(i+1)|| and l_n = ||j_n||. A
positioning column v_i fixes the joint axis up to a circle of directions orthogonal to v_i;
the axis passes at distance ||v_i|| from the end effector. As in the paper, the directions
are chosen so that consecutive axes are orthogonal (twists +-90 deg), which is always
possible. The DH table follows from the common normals of consecutive axes.

Every robot is verified in the library: its geometric Jacobian at the design
configuration must equal the target to {ATOL_REALIZATION:g}; the rows above recompute that
from the DH table. The paper's link lengths and singular values are closed forms and are
compared to {ATOL_EXACT_CONSTRUCTION:g}. The paper shows only one member of each family of
robots; the drawings of Fig. 2 are ftdesign's choice within the +-90 deg family and need
not match the paper's pictures (which are not in the text version).
"""
