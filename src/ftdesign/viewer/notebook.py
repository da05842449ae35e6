"""What result records show in Jupyter: HTML tables and small inline SVG drawings.

The records' ``_repr_html_`` and ``__repr__`` (written by
:func:`ftdesign.display.displayed`) find these builders through :mod:`ftdesign.display`,
where this module registers them when it is imported (the registry imports it on the first
display), so the math modules import nothing from here. The drawings are plain SVG made
with numpy (no matplotlib, no script), so they survive in a saved notebook and in any HTML
export. Every kind has an HTML builder and a one-line text builder
(:mod:`ftdesign.viewer._notebook_text`); the builders of the isotropic design, the sweep,
the failure-tolerant workspace records and the family study are in
:mod:`ftdesign.viewer._notebook_results`.

- :func:`design_html` -- a :class:`~ftdesign.realize.RobotDesign`: its DH table and design
  configuration, its measures (singular values, post-failure ``sigma_min`` per joint,
  ``F`` and the worst case for equal weights) and a drawing of the robot.
- :func:`jacobian_analysis_html` -- a :class:`~ftdesign.measures.FaultToleranceAnalysis`:
  its summary table and a histogram (of ``F`` over a stack of Jacobians, or of the
  post-failure ``sigma_min`` of each failure set for one Jacobian).
- :func:`workspace_html` -- a :class:`~ftdesign.analysis.WorkspaceAnalysis`: the
  distribution table of ``F``, the worst case and the efficiency, and a histogram of ``F``.
"""

from __future__ import annotations

import html
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..display import register_html, register_text
from . import _notebook_results, _notebook_text
from ._html import CSS as _CSS
from ._html import histogram_svg
from ._html import num as _f
from ._html import table as _table

__all__ = ["design_html", "jacobian_analysis_html", "workspace_html", "histogram_svg",
           "robot_svg"]


def _view(points: NDArray[np.float64], planar: bool) -> NDArray[np.float64]:
    """2-D drawing coordinates: x, y for a planar robot, an oblique view otherwise."""
    if planar:
        return points[:, :2]
    az, el = np.deg2rad(-35.0), np.deg2rad(25.0)
    right = np.array([np.cos(az + np.pi / 2), np.sin(az + np.pi / 2), 0.0])
    up = np.array([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
    return np.stack([points @ right, points @ up], axis=-1)


def robot_svg(robot: object, q: ArrayLike | None = None, *, size: int = 260) -> str:
    """A small drawing of a robot at ``q`` (default its design configuration) as SVG.

    The skeleton of :func:`ftdesign.viewer.scene_from`: joints as circles in their colours,
    links as lines, the base as a square and the end effector in red. Planar robots
    (every axis along z) are drawn in their plane, others in an oblique view.

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> robot_svg(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3), [0.0, 0.5, 0.5]).count("<circle")
    4
    """
    from .scene import scene_from

    scene = scene_from(robot, q)
    axes_vertical = np.allclose(np.abs(scene.omega[:, 2]), 1.0)
    joints_level = np.allclose(scene.points[:, 2], scene.points[0, 2])
    planar = bool(axes_vertical and joints_level)
    pts3 = np.vstack([scene.points, scene.home[None, :3, 3]])
    xy = _view(pts3, planar)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    span = float(max(hi[0] - lo[0], hi[1] - lo[1], 1e-9))
    pad = 18
    scale = (size - 2 * pad) / span
    mid = (lo + hi) / 2

    def px(p: NDArray[np.float64]) -> tuple[float, float]:
        return (size / 2 + (p[0] - mid[0]) * scale, size / 2 - (p[1] - mid[1]) * scale)

    colors = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
              "#bcbd22", "#7f7f7f", "#d62728"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" '
           f'viewBox="0 0 {size} {size}" role="img" aria-label="robot drawing">',
           f'<rect width="{size}" height="{size}" fill="white" stroke="#ccd"/>']
    path = " ".join(f"{x:.1f},{y:.1f}" for x, y in (px(p) for p in xy[:-1]))
    out.append(f'<polyline points="{path}" fill="none" stroke="#4a5568" stroke-width="4" '
               f'stroke-linejoin="round" stroke-linecap="round"/>')
    bx, by = px(xy[0])
    out.append(f'<rect x="{bx - 8:.1f}" y="{by - 8:.1f}" width="16" height="16" '
               f'fill="#4a5568"/>')
    anchors = _view(scene.anchors, planar)
    for i, a in enumerate(anchors):
        x, y = px(a)
        out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="6" fill="{colors[i % 10]}" '
                   f'stroke="white"><title>joint {i + 1}</title></circle>')
    ex, ey = px(xy[-1])
    out.append(f'<circle cx="{ex:.1f}" cy="{ey:.1f}" r="5" fill="#d62728">'
               f'<title>end effector</title></circle>')
    view = "x-y plane" if planar else "oblique view"
    out.append(f'<text x="6" y="{size - 6}" font-size="10" fill="#555">{view}</text></svg>')
    return "".join(out)


def design_html(design: Any) -> str:
    """HTML of a :class:`~ftdesign.realize.RobotDesign`: DH table, measures, drawing."""
    from ..measures import analyze_jacobian

    robot = design.robot
    rows = [[str(i), _f(lk.a, 6), _f(lk.alpha, 6), _f(lk.d, 6), _f(lk.offset, 6),
             _f(q, 6)] for i, (lk, q) in enumerate(zip(robot.links, design.q, strict=True),
                                                    start=1)]
    dh = _table("DH table (standard; m, rad) and design configuration q",
                ["joint", "a", "alpha", "d", "offset", "q"], rows)
    J = np.asarray(design.jacobian)
    parts = [f"<b>{html.escape(design.kind)} design, {design.n} joints</b> "
             f"(verified: |J(q) &minus; J<sub>target</sub>| = "
             f"{_f(design.verification_error, 2)})"]
    measures = ""
    if J.shape[0] < J.shape[1]:
        a = analyze_jacobian(J)
        sv = ", ".join(_f(s) for s in a.singular_values)
        per = [[str(int(S[0]) + 1), _f(s)] for S, s in zip(a.failure_sets,
                                                           a.post_failure_sigma_min,
                                                           strict=True)]
        measures = (_table(f"measures (singular values {sv})", ["joint locked",
                                                                "&sigma;<sub>min</sub> after"],
                           per)
                    + f"<div>F = {_f(a.fault_tolerance)} and worst case "
                      f"{_f(a.worst_case)} for equal weights</div>")
    drawing = robot_svg(design)
    return (f'{_CSS}<div class="ftd">{parts[0]}<div class="row"><div>{dh}</div>'
            f"<div>{measures}</div><div>{drawing}</div></div></div>")


def jacobian_analysis_html(a: Any) -> str:
    """HTML of a :class:`~ftdesign.measures.FaultToleranceAnalysis`."""
    k = int(a.failures)
    labels = ["+".join(str(int(j) + 1) for j in S) for S in a.failure_sets]
    if np.ndim(a.fault_tolerance) == 0:
        rows = [[lab, _f(w), _f(s), _f(r)] for lab, w, s, r in zip(
            labels, a.set_weights, a.post_failure_sigma_min, a.relative_manipulability,
            strict=True)]
        table = _table(f"after {k} joint(s) lock", ["joints", "weight", "&sigma;<sub>min</sub>",
                                                    "relative manipulability"], rows)
        head = (f"<b>fault-tolerance analysis</b>: F = {_f(a.fault_tolerance)}, worst case "
                f"{_f(a.worst_case)}, singular values "
                f"{', '.join(_f(s) for s in a.singular_values)}")
        plot = histogram_svg(a.post_failure_sigma_min, label="sigma_min after each failure set",
                             bars=labels)
    else:
        F = np.asarray(a.fault_tolerance).ravel()
        wc = np.asarray(a.worst_case).ravel()
        rows = [[name, _f(np.nanmin(x)), _f(np.nanmedian(x)), _f(np.nanmean(x)),
                 _f(np.nanmax(x))] for name, x in (("F", F), ("worst case", wc))]
        table = _table(f"{F.size} Jacobians, {k} simultaneous failure(s)",
                       ["measure", "min", "median", "mean", "max"], rows)
        head = "<b>fault-tolerance analysis of a stack of Jacobians</b>"
        plot = histogram_svg(F, label="fault tolerance F")
    return f'{_CSS}<div class="ftd">{head}<div class="row"><div>{table}</div>{plot}</div></div>'


def workspace_html(a: Any) -> str:
    """HTML of a :class:`~ftdesign.analysis.WorkspaceAnalysis`."""
    from ..analysis import summarize

    s = summarize(a)
    fields = ("min", "p05", "median", "p95", "max", "mean")
    rows = []
    for name, st in (("F", s.fault_tolerance), ("worst case", s.worst_case),
                     ("efficiency F / bound", s.efficiency)):
        rows.append([name] + [_f(getattr(st, f)) for f in fields])
    table = _table(f"{s.samples} configurations, task {html.escape(a.task.name)}, "
                   f"{a.analysis.failures} simultaneous failure(s)", ["measure", *fields], rows)
    best = s.best[0] if s.best else None
    where = ""
    if best is not None:
        q = ", ".join(_f(x) for x in a.configurations[best])
        where = (f"<div>best sample #{best}: F = {_f(a.analysis.fault_tolerance[best])}, "
                 f"q = [{q}]</div>")
    plot = histogram_svg(a.analysis.fault_tolerance, label="fault tolerance F")
    names = ", ".join(html.escape(n) for n in a.joint_names)
    return (f'{_CSS}<div class="ftd"><b>analysis of configurations</b> (joints {names})'
            f'<div class="row"><div>{table}{where}</div>{plot}</div></div>')


register_html("robot_design", design_html)
register_html("fault_tolerance_analysis", jacobian_analysis_html)
register_html("workspace_analysis", workspace_html)
for _kind, _builder in _notebook_results.HTML_BUILDERS.items():
    register_html(_kind, _builder)
for _kind, _builder in _notebook_text.TEXT_BUILDERS.items():
    register_text(_kind, _builder)
