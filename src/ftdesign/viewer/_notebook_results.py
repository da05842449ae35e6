"""Jupyter HTML of the design, sweep, workspace and family records (registered by
:mod:`ftdesign.viewer.notebook`).

- :func:`isotropic_html` -- :class:`~ftdesign.isotropic.IsotropicDesign`: per joint ``p``,
  ``w``, the null-space row norm and ``sigma_min`` after the joint locks; bars of the last.
- :func:`sweep_html` -- :class:`~ftdesign.sweep.SweepResult`: the best designs with their
  objective and per-case components; a histogram of the objective.
- :func:`ftw_html` -- :class:`~ftdesign.ftw.FailureTolerantWorkspace`: the measures (areas
  or volumes) with the error estimate, per joint ``w``, C, A and ``|W(A) ∩ T_i(A)|``; the
  reliability map of a planar arm (a small PNG written with zlib).
- :func:`task_evaluation_html` -- :class:`~ftdesign.ftw.TaskEvaluation`: P(X, A) and the
  points with rho and their guarantee.
- :func:`limit_optimization_html` -- :class:`~ftdesign.ftw.LimitOptimization`: the best
  limits and links, the spread over the starts and the workspace they give.
- :func:`family_study_html` -- :class:`~ftdesign.family.FamilyStudy`: the ranking table with
  the recommended member marked.
- :func:`multifailure_html` -- :class:`~ftdesign.multifailure.MultiFailureDesign`: both
  objectives, the bound, and the failure sets worst first.
- :func:`revolute_html` -- :class:`~ftdesign.spatial7r.OptimalRevoluteJacobian`: requested and
  realized weights.
"""

from __future__ import annotations

import base64
import html
import struct
import zlib
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._html import CSS, histogram_svg, num, table

__all__ = ["family_study_html", "ftw_html", "isotropic_html", "limit_optimization_html",
           "multifailure_html", "revolute_html",
           "png_data_uri", "reliability_image", "sweep_html", "task_completion_html",
           "task_evaluation_html"]

#: Rows shown of a long table (best designs, task points, family members).
ROWS_SHOWN = 10


def _page(head: str, *blocks: str) -> str:
    inner = "".join(f"<div>{b}</div>" for b in blocks if b)
    return f'{CSS}<div class="ftd">{head}<div class="row">{inner}</div></div>'


def _more(total: int) -> str:
    return f" (first {ROWS_SHOWN} of {total})" if total > ROWS_SHOWN else ""


def isotropic_html(d: Any) -> str:
    """HTML of an :class:`~ftdesign.isotropic.IsotropicDesign`."""
    m, n = d.jacobian.shape
    rows = [[str(i), num(p), num(w), num(nu), num(s)] for i, (p, w, nu, s) in enumerate(
        zip(d.probabilities, d.weights, d.row_norms, d.post_failure_sigma_min, strict=True),
        start=1)]
    per_joint = table("per joint", ["joint", "p", "w", "null-space row norm",
                                    "&sigma;<sub>min</sub> after it locks"], rows)
    head = (f"<b>isotropic design</b>: {m} &times; {n} Jacobian, &sigma; = {num(d.sigma)}, "
            f"F = {num(d.fault_tolerance)} (the optimum), worst case "
            f"{num(np.min(d.post_failure_sigma_min))}")
    bars = histogram_svg(d.post_failure_sigma_min, label="sigma_min after joint i locks",
                         bars=[str(i) for i in range(1, n + 1)])
    return _page(head, per_joint, bars)


def sweep_html(r: Any) -> str:
    """HTML of a :class:`~ftdesign.sweep.SweepResult`."""
    objective = r.objective()
    components = r.components()
    ranked = r.ranking()
    shown = ranked[:ROWS_SHOWN]
    labels = [html.escape(str(c)) for c in r.labels]
    rows = [[str(k), "[" + ", ".join(num(x, 3) for x in r.link_lengths[i]) + "]",
             num(objective[i])] + [num(c) for c in np.atleast_1d(components[i])]
            for k, i in enumerate(shown, start=1)]
    best = table(f"best designs, variant {html.escape(r.variant)}{_more(ranked.size)}",
                 ["rank", "link lengths", "objective", *labels], rows, picked=0)
    unreached = r.unreached().size
    head = (f"<b>sweep</b> of {len(r)} designs, {len(labels)} failure cases, "
            f"{r.seconds:.3g} s" + (f"; {unreached} reach no workspace point"
                                    if unreached else ""))
    return _page(head, best, histogram_svg(objective, label="objective"))


def png_data_uri(rgb: NDArray[np.uint8]) -> str:
    """A ``data:image/png;base64,...`` URI of an RGB image (rows top first), written with
    the standard library (zlib); no imaging package needed.

    Examples
    --------
    >>> png_data_uri(np.zeros((2, 3, 3), np.uint8)).startswith("data:image/png;base64,iVBOR")
    True
    """
    img = np.ascontiguousarray(rgb, dtype=np.uint8)
    h, w = img.shape[:2]

    def chunk(tag: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + tag + data
                + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

    raw = b"".join(b"\x00" + img[r].tobytes() for r in range(h))  # filter 0 on every row
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def reliability_image(reliability: NDArray[np.float64], pre_failure: NDArray[np.bool_],
                      ftw: NDArray[np.bool_], *, size: int = 240) -> str:
    """The reliability map rho of a 2-D grid as an ``<img>``: blue by rho on W(A), FTW(A)
    darkest, grey outside W(A); x to the right, y up.

    Examples
    --------
    >>> rho = np.array([[0.0, 0.5], [1.0, 1.0]])
    >>> reliability_image(rho, rho > 0, rho == 1).startswith("<img")
    True
    """
    rho = np.clip(np.asarray(reliability, dtype=float), 0.0, 1.0)
    colour = np.stack([230 - 180 * rho, 240 - 150 * rho, 255 - 60 * rho], axis=-1)
    colour[~np.asarray(pre_failure, bool)] = (242, 242, 242)
    colour[np.asarray(ftw, bool)] = (8, 48, 107)
    rgb = np.transpose(colour, (1, 0, 2))[::-1].astype(np.uint8)  # mask[ix, iy] -> row y
    return (f'<img src="{png_data_uri(rgb)}" width="{size}" alt="reliability map: FTW(A) '
            f'darkest, grey outside W(A)" style="image-rendering:pixelated;'
            f'border:1px solid #ccd">')


def _ftw_tables(w: Any) -> tuple[str, str]:
    unit = "area" if w.measure_name == "area" else "volume"
    measures = table(f"measures ({unit}s)", ["measure", "value"], [
        ["|W(A)|", num(w.pre_failure_measure)], ["|FTW(A)|", num(w.ftw_measure)],
        ["R(A) = &Sigma; w<sub>i</sub> |W(A) &cap; T<sub>i</sub>(A)|",
         num(w.expected_tolerant_measure)],
        ["R(A) / |W(A)|", num(w.expected_fraction)],
        ["error estimate", f"&plusmn; {num(w.error_estimate, 2)} "
                           f"({html.escape(w.estimate_direction)})"],
    ])
    rows = [[str(i), num(wi), num(c[0]), num(c[1]), num(a[0]), num(a[1]), num(t)]
            for i, (wi, c, a, t) in enumerate(zip(w.weights, w.physical_limits,
                                                   w.artificial_limits, w.tolerant_measure,
                                                   strict=True), start=1)]
    joints = table("per joint (limits in rad; m for a slide)",
                   ["joint", "w", "C low", "C high", "A low", "A high",
                    "|W(A) &cap; T<sub>i</sub>(A)|"], rows)
    return measures, joints


def ftw_html(w: Any) -> str:
    """HTML of a :class:`~ftdesign.ftw.FailureTolerantWorkspace`."""
    kind = "planar" if w.grid.dim == 2 else "spatial"
    measures, joints = _ftw_tables(w)
    head = (f"<b>failure-tolerant workspace</b> ({kind}, {w.n} joints, grid of "
            f"{' &times; '.join(str(s) for s in w.pre_failure.shape)} cells)")
    warnings = "".join(f"<div>warning: {html.escape(t)}</div>" for t in w.warnings)
    picture = (reliability_image(w.reliability, w.pre_failure, w.ftw)
               if w.grid.dim == 2 else "")
    return _page(head + warnings, measures, joints, picture)


def task_evaluation_html(e: Any) -> str:
    """HTML of a :class:`~ftdesign.ftw.TaskEvaluation`."""
    k = len(e.points)
    rows = [["[" + ", ".join(num(x) for x in e.points[j]) + "]",
             "yes" if e.in_pre_failure[j] else "no", num(e.rho[j]),
             "yes" if e.guaranteed[j] else "no",
             ", ".join(str(int(i) + 1) for i in np.flatnonzero(e.tolerant[:, j])) or "none"]
            for j in range(min(k, ROWS_SHOWN))]
    points = table(f"task points{_more(k)}", ["point", "in W(A)", "&rho;", "in FTW(A)",
                                              "tolerant to joint"], rows)
    head = (f"<b>task evaluation</b>: P(X, A) = {num(e.task_probability)}, "
            f"{int(np.sum(e.guaranteed))} of {k} points guaranteed (in FTW(A))")
    return _page(head, points)


def task_completion_html(c: Any) -> str:
    """HTML of a :class:`~ftdesign.completion.TaskCompletion`."""
    K, n = c.recoverable.shape
    rows = [[str(i + 1), num(w), num(f)] for i, (w, f) in enumerate(
        zip(c.weights, c.per_joint, strict=True))]
    joints = table("per joint", ["joint", "w", "completion fraction"], rows)
    bounds = "" if c.probability_upper is None else (
        f" (upper bound {num(c.probability_upper)})")
    head = (f"<b>task completion</b> ({c.mode}): P(complete) = {num(c.probability)}{bounds} "
            f"over {K} waypoints, max step {num(np.degrees(c.max_step))}&deg;, "
            f"{len(c.failures())} of {(K - 1) * n} locks lost")
    if c.placement is not None:
        head += (f"; placement gains {num(c.placement.gain)} "
                 f"(from {num(c.placement.baseline)})")
    return _page(head, joints)


def limit_optimization_html(o: Any) -> str:
    """HTML of a :class:`~ftdesign.ftw.LimitOptimization`."""
    rows = [[str(i), num(length), num(a[0]), num(a[1])] for i, (length, a) in enumerate(
        zip(o.lengths, o.artificial_limits, strict=True), start=1)]
    best = table("best design (A in rad)", ["joint", "link length", "A low", "A high"], rows)
    s = o.spread()
    spread = table(f"{len(o.start_values)} starts", ["best", "median", "worst", "std"],
                   [[num(s["best"]), num(s["median"]), num(s["worst"]), num(s["std"])]])
    measures, _ = _ftw_tables(o.workspace)
    head = (f"<b>limit optimization</b>: objective {html.escape(o.objective)} = "
            f"{num(o.value)} ({o.evaluations} evaluations)")
    return _page(head, best, spread, measures)


def family_study_html(s: Any) -> str:
    """HTML of a :class:`~ftdesign.family.FamilyStudy`."""
    rows_all = s.ranking.rows
    picked = next((k for k, r in enumerate(rows_all[:ROWS_SHOWN])
                   if r.member == s.ranking.recommended), None)
    rows = []
    for r in rows_all[:ROWS_SHOWN]:
        v = r.values
        rows.append([str(r.rank), html.escape(r.label), num(v["expected_tolerant_area"]),
                     num(v["expected_tolerant_area_collision_free"]), num(v["ftw_area"]),
                     num(v["pre_failure_area"]), num(v["collision_free_fraction"]),
                     num(v["fault_tolerance_mean"]), "yes" if r.pareto else "no"])
    ranking = table(f"ranking by R{_more(len(rows_all))}",
                    ["rank", "member", "R", "R banned", "|FTW|", "|W(C)|", "collision-free",
                     "F mean", "Pareto"], rows, picked=picked)
    rec = s.recommended
    head = (f"<b>family</b> of {len(s.measures)} members; recommended "
            f"{html.escape(rec.label)}: {html.escape(s.ranking.reason)}")
    return _page(head, ranking)


def multifailure_html(d: Any) -> str:
    """HTML of a :class:`~ftdesign.multifailure.MultiFailureDesign`."""
    m, n = d.jacobian.shape
    order = np.argsort(d.post_failure_sigma_min, kind="stable")  # the worst sets first
    rows = [["+".join(str(int(j) + 1) for j in d.failure_sets[i]), num(d.set_weights[i]),
             num(d.post_failure_sigma_min[i])] for i in order[:ROWS_SHOWN]]
    sets = table(f"failure sets, worst first{_more(len(order))}",
                 ["joints", "weight", "&sigma;<sub>min</sub> after"], rows)
    head = (f"<b>design for {d.failures} simultaneous failures</b>: {m} &times; {n} "
            f"isotropic Jacobian, &sigma; = {num(d.sigma)}; weighted F = {num(d.weighted)}, "
            f"worst case {num(d.worst)}, bound of the {html.escape(d.objective_kind)} "
            f"objective {num(d.upper_bound)} ({html.escape(d.method)})")
    return _page(head, sets)


def revolute_html(r: Any) -> str:
    """HTML of a :class:`~ftdesign.spatial7r.OptimalRevoluteJacobian`."""
    rows = [[str(i), num(t), num(w)] for i, (t, w) in enumerate(
        zip(r.weights_target, r.weights, strict=True), start=1)]
    weights = table("weights (eq. 4)", ["joint", "requested", "realized"], rows)
    what = ("exact for the requested weights" if r.exact else
            f"nearest realizable weights, at distance {num(r.distance)}")
    head = (f"<b>optimal {len(r.weights)}R revolute Jacobian</b>: {what} (isotropy defect "
            f"{r.residual:.2g}, {r.starts} starts)")
    return _page(head, weights)


#: Kind -> HTML builder.
HTML_BUILDERS = {
    "isotropic_design": isotropic_html,
    "sweep_result": sweep_html,
    "failure_tolerant_workspace": ftw_html,
    "task_evaluation": task_evaluation_html,
    "task_completion": task_completion_html,
    "limit_optimization": limit_optimization_html,
    "family_study": family_study_html,
    "multifailure_design": multifailure_html,
    "optimal_revolute_jacobian": revolute_html,
}
