"""The short ``repr`` of each result record: its class and headline numbers on one line.

Registered in :mod:`ftdesign.display` by :mod:`ftdesign.viewer.notebook` under the same kinds
as the HTML builders. Numbers have four significant digits; a stack of values shows its
median and range.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["TEXT_BUILDERS"]


def _g(x: float) -> str:
    x = float(x)
    return f"{x + 0.0:.4g}" if np.isfinite(x) else str(x)


def _spread(values: ArrayLike) -> str:
    """``"median M [min, max]"`` of the finite values, or ``"none finite"``."""
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    if v.size == 0:
        return "none finite"
    return f"median {_g(np.median(v))} [{_g(v.min())}, {_g(v.max())}]"


def _list(values: ArrayLike) -> str:
    return "[" + ", ".join(_g(x) for x in np.asarray(values, dtype=float).ravel()) + "]"


def isotropic_text(d: Any) -> str:
    m, n = d.jacobian.shape
    return (f"IsotropicDesign(m={m}, n={n}, sigma={_g(d.sigma)}, "
            f"fault_tolerance={_g(d.fault_tolerance)}, "
            f"worst_case={_g(np.min(d.post_failure_sigma_min))})")


def jacobian_analysis_text(a: Any) -> str:
    m, n = a.jacobian.shape[-2:]
    if np.ndim(a.fault_tolerance) == 0:
        return (f"FaultToleranceAnalysis(m={m}, n={n}, failures={a.failures}, "
                f"fault_tolerance={_g(a.fault_tolerance)}, worst_case={_g(a.worst_case)})")
    stack = "x".join(str(s) for s in np.shape(a.fault_tolerance))
    return (f"FaultToleranceAnalysis({stack} Jacobians {m}x{n}, failures={a.failures}, "
            f"fault_tolerance {_spread(a.fault_tolerance)})")


def workspace_text(a: Any) -> str:
    n = len(a.joint_names)
    return (f"WorkspaceAnalysis({len(a.configurations)} configurations, task={a.task.name}, "
            f"n={n}, failures={a.analysis.failures}, "
            f"fault_tolerance {_spread(a.analysis.fault_tolerance)})")


def design_text(d: Any) -> str:
    lengths = "" if d.link_lengths is None else f", link_lengths={_list(d.link_lengths)}"
    return (f"RobotDesign(kind={d.kind!r}, n={d.n}{lengths}, "
            f"verification_error={d.verification_error:.2g})")


def sweep_text(r: Any) -> str:
    best = ""
    ranked = r.ranking()
    if ranked.size:
        i = int(ranked[0])
        best = (f", best objective={_g(r.objective()[i])} at "
                f"link_lengths={_list(r.link_lengths[i])}")
    return (f"SweepResult({len(r)} designs, {len(r.labels)} cases, variant={r.variant!r}"
            f"{best}, seconds={r.seconds:.3g})")


def ftw_text(w: Any) -> str:
    kind = "planar" if w.grid.dim == 2 else "spatial"
    name = w.measure_name
    return (f"FailureTolerantWorkspace({kind}, n={w.n}, pre_failure_{name}="
            f"{_g(w.pre_failure_measure)}, ftw_{name}={_g(w.ftw_measure)}, "
            f"expected_tolerant_{name}={_g(w.expected_tolerant_measure)}, "
            f"expected_fraction={_g(w.expected_fraction)}, "
            f"error_estimate={_g(w.error_estimate)})")


def task_evaluation_text(e: Any) -> str:
    k = len(e.points)
    return (f"TaskEvaluation({k} points, task_probability={_g(e.task_probability)}, "
            f"guaranteed={int(np.sum(e.guaranteed))}/{k}, rho {_spread(e.rho)})")


def task_completion_text(c: Any) -> str:
    K, n = c.recoverable.shape
    upper = "" if c.probability_upper is None else f", upper={_g(c.probability_upper)}"
    return (f"TaskCompletion(mode={c.mode!r}, probability={_g(c.probability)}{upper}, "
            f"waypoints={K}, joints={n}, lost={len(c.failures())}/{(K - 1) * n})")


def limit_optimization_text(o: Any) -> str:
    return (f"LimitOptimization(objective={o.objective!r}, value={_g(o.value)}, "
            f"starts={len(o.start_values)}, worst start={_g(np.min(o.start_values))}, "
            f"evaluations={o.evaluations})")


def family_text(s: Any) -> str:
    rec = s.recommended
    return (f"FamilyStudy({len(s.measures)} members, recommended={rec.label!r}, "
            f"expected_tolerant_area={_g(rec.expected_tolerant_area)}, "
            f"ftw_area={_g(rec.ftw_area)}, seconds={s.seconds:.3g})")


def multifailure_text(d: Any) -> str:
    m, n = d.jacobian.shape
    return (f"MultiFailureDesign(m={m}, n={n}, failures={d.failures}, "
            f"objective={d.objective_kind!r}, weighted={_g(d.weighted)}, worst={_g(d.worst)}, "
            f"upper_bound={_g(d.upper_bound)}, method={d.method!r})")


def revolute_text(r: Any) -> str:
    return (f"OptimalRevoluteJacobian(n={len(r.weights)}, exact={r.exact}, "
            f"residual={r.residual:.2g}, distance={_g(r.distance)}, starts={r.starts})")


#: Kind -> text builder (the kinds of :mod:`ftdesign.viewer.notebook`).
TEXT_BUILDERS = {
    "isotropic_design": isotropic_text,
    "fault_tolerance_analysis": jacobian_analysis_text,
    "workspace_analysis": workspace_text,
    "robot_design": design_text,
    "sweep_result": sweep_text,
    "failure_tolerant_workspace": ftw_text,
    "task_evaluation": task_evaluation_text,
    "task_completion": task_completion_text,
    "limit_optimization": limit_optimization_text,
    "family_study": family_text,
    "multifailure_design": multifailure_text,
    "optimal_revolute_jacobian": revolute_text,
}
