"""How the records of :mod:`ftdesign.velocity` show themselves: a short ``repr`` and a
Jupyter table of their headline numbers.

Registered in :mod:`ftdesign.display` under the kinds ``velocity_analysis``,
``velocity_polytope`` and ``velocity_jump`` when this module is imported (the registry
imports it by name, :data:`ftdesign.display.BUILDER_MODULES`).
"""

from __future__ import annotations

import html
from typing import Any

import numpy as np

from ..display import register_html, register_text

__all__ = ["velocity_analysis_html", "velocity_analysis_text", "velocity_jump_html",
           "velocity_jump_text", "velocity_polytope_html", "velocity_polytope_text"]

_STYLE = ("<style>.ftdv{font-family:system-ui,sans-serif;font-size:13px}"
          ".ftdv table{border-collapse:collapse;margin:4px 0 8px 0}"
          ".ftdv td,.ftdv th{border:1px solid #ccd;padding:2px 7px;text-align:right}"
          ".ftdv th{background:#eef0f4}.ftdv caption{text-align:left;font-weight:600}</style>")


def _g(x: float) -> str:
    x = float(x)
    return f"{x + 0.0:.4g}" if np.isfinite(x) else str(x)


def _joints(S: Any) -> str:
    return "{" + ", ".join(str(int(j) + 1) for j in S) + "}"


def _table(caption: str, header: list[str], rows: list[list[str]]) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>"
                   for r in rows)
    return (f'{_STYLE}<div class="ftdv"><table><caption>{html.escape(caption)}</caption>'
            f"<tr>{head}</tr>{body}</table></div>")


def velocity_analysis_text(a: Any) -> str:
    """One line: the stack, ``k``, ``F_v`` and the worst case (median and range of a stack)."""
    m, n = a.jacobian.shape[-2:]
    F = np.asarray(a.fault_tolerance_velocity)
    if F.ndim == 0:
        return (f"VelocityAnalysis(m={m}, n={n}, failures={a.failures}, "
                f"fault_tolerance_velocity={_g(F)}, worst_case_velocity="
                f"{_g(a.worst_case_velocity)})")
    return (f"VelocityAnalysis({F.size} Jacobians {m}x{n}, failures={a.failures}, "
            f"fault_tolerance_velocity median {_g(np.median(F))} "
            f"[{_g(F.min())}, {_g(F.max())}])")


def velocity_analysis_html(a: Any) -> str:
    """The guaranteed speed per failure set (one Jacobian) or the distributions of ``F_v``
    and the worst case (a stack)."""
    m, n = a.jacobian.shape[-2:]
    if np.ndim(a.fault_tolerance_velocity) == 0:
        rows = [[_joints(S), _g(w), _g(r), ", ".join(_g(x) for x in u)]
                for S, w, r, u in zip(a.failure_sets, a.set_weights, a.guaranteed_speed,
                                      a.limiting_directions, strict=True)]
        rows.append(["F_v", "", _g(a.fault_tolerance_velocity), ""])
        rows.append(["worst case", "", _g(a.worst_case_velocity), ""])
        return _table(f"velocity-limited fault tolerance, {m}x{n}, k = {a.failures}",
                      ["failure set", "weight", "guaranteed speed", "limiting direction"], rows)
    rows = []
    for name, x in (("F_v", a.fault_tolerance_velocity), ("worst case", a.worst_case_velocity)):
        v = np.asarray(x).ravel()
        rows.append([name] + [_g(q) for q in np.percentile(v, [0, 5, 50, 95, 100])]
                    + [_g(v.mean())])
    return _table(f"{np.size(a.fault_tolerance_velocity)} Jacobians {m}x{n}, k = {a.failures}",
                  ["measure", "min", "p05", "median", "p95", "max", "mean"], rows)


def velocity_polytope_text(P: Any) -> str:
    """One line: joints, dimension, facet and vertex counts, the guaranteed speed."""
    return (f"VelocityPolytope(m={P.m}, joints={[j + 1 for j in P.joints]}, "
            f"dimension={P.dimension}, facets={len(P.offsets)}, vertices={len(P.vertices)}, "
            f"guaranteed_speed={_g(P.guaranteed_speed)})")


def velocity_polytope_html(P: Any) -> str:
    """The headline numbers of a polytope."""
    rows = [["joints", ", ".join(str(j + 1) for j in P.joints)],
            ["dimension", str(P.dimension)], ["facets", str(len(P.offsets))],
            ["vertices", str(len(P.vertices))], ["guaranteed speed", _g(P.guaranteed_speed)],
            ["limiting direction", ", ".join(_g(x) for x in P.limiting_direction)]]
    return _table("velocity polytope", ["", "value"], rows)


def velocity_jump_text(jump: Any) -> str:
    """One line: the minimum jump of each failure set."""
    sets = ", ".join(f"{_joints(S)}: {_g(b)}"
                     for S, b in zip(jump.failure_sets, jump.minimum_jump, strict=True))
    return f"VelocityJump(minimum jump per failure set {sets})"


def velocity_jump_html(jump: Any) -> str:
    """Immediate and minimum jumps per failure set."""
    rows = [[_joints(S), _g(a), _g(b)]
            for S, a, b in zip(jump.failure_sets, jump.immediate_jump, jump.minimum_jump,
                               strict=True)]
    return _table("velocity jump at the moment of failure",
                  ["failure set", "immediate", "minimum (re-planned)"], rows)


for _kind, _text, _html in (
    ("velocity_analysis", velocity_analysis_text, velocity_analysis_html),
    ("velocity_polytope", velocity_polytope_text, velocity_polytope_html),
    ("velocity_jump", velocity_jump_text, velocity_jump_html),
):
    register_text(_kind, _text)
    register_html(_kind, _html)
