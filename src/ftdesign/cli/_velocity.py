"""``--velocity-limits`` of ``analyze`` and ``design``: parse the option, add the velocity
measures of :mod:`ftdesign.velocity` to a document (docs/velocity.md, docs/json.md)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._common import UsageFailure
from ._options import floats

__all__ = ["OPTION_HELP", "jump_keys", "print_velocity", "velocity_keys", "velocity_limits",
           "velocity_summary", "with_velocity"]

#: Help text of ``--velocity-limits``.
OPTION_HELP = ("Joint velocity limits V1 ... Vn (rad/s revolute, m/s prismatic; each joint "
               "within +-Vj), or 'file' to take them from the robot file (URDF <limit "
               "velocity>): adds the guaranteed speed after each failure set, F_v and its "
               "worst case (docs/velocity.md).")


def velocity_limits(values: tuple[str, ...] | None, n: int, chain: Any = None,
                    option: str = "--velocity-limits") -> NDArray[np.float64] | None:
    """The checked limits of ``--velocity-limits``, or ``None`` when it was not given.

    ``file`` takes ``chain.velocity_limits`` (a URDF's ``<limit velocity>``); a chain
    without them (MJCF, DH tables, a Jacobian) is a :class:`UsageFailure` naming the option.
    """
    from ..checks import check_velocity_limits

    if values is None:
        return None
    if len(values) == 1 and values[0].lower() == "file":
        v = None if chain is None else getattr(chain, "velocity_limits", None)
        if v is None:
            raise UsageFailure(f"{option} file needs a robot file with velocity limits (--urdf "
                               f"or --xacro: <limit velocity>); give {option} V1 ... V{n}")
        missing = np.flatnonzero(~np.isfinite(np.asarray(v, dtype=float)))
        if missing.size:
            raise UsageFailure(f"{option} file: the robot file gives no velocity limit for "
                               f"joint {int(missing[0]) + 1}; give {option} V1 ... V{n}")
        return np.asarray(v, dtype=float)
    v = floats(values, option)
    try:
        return check_velocity_limits(v, None, n, name=option)[1]
    except ValueError as exc:
        raise UsageFailure(str(exc)) from None


def velocity_keys(J: ArrayLike, limits: ArrayLike, probabilities: ArrayLike | None,
                  failures: int) -> dict[str, Any]:
    """The velocity keys of one Jacobian's document (:meth:`VelocityAnalysis.to_dict`)."""
    from ..velocity import analyze_velocity

    return analyze_velocity(J, limits, probabilities=probabilities,
                            failures=failures).to_dict()


def with_velocity(a: Any, limits: ArrayLike, probabilities: ArrayLike, failures: int) -> Any:
    """A workspace analysis (a chunk of one) with its :attr:`velocity` measures."""
    from dataclasses import replace

    from ..velocity import analyze_velocity

    return replace(a, velocity=analyze_velocity(a.analysis.jacobian, limits,
                                                probabilities=probabilities,
                                                failures=failures))


def velocity_summary(fault_tolerance_velocity: ArrayLike, worst_case_velocity: ArrayLike
                     ) -> dict[str, Any]:
    """The distributions of ``F_v`` and of its worst case over the samples, beside ``F`` in
    the ``summary`` (:class:`ftdesign.analysis.MeasureStats`)."""
    from ..analysis import MeasureStats

    return {"fault_tolerance_velocity": MeasureStats.of(fault_tolerance_velocity).to_dict(),
            "worst_case_velocity": MeasureStats.of(worst_case_velocity).to_dict()}


def jump_keys(J: ArrayLike, values: tuple[str, ...], limits: NDArray[np.float64] | None,
              failures: int) -> dict[str, Any]:
    """The ``velocity_jump`` key of ``--joint-velocity`` (:meth:`VelocityJump.to_dict`)."""
    from ..velocity import velocity_jump

    if limits is None:
        raise UsageFailure("--joint-velocity needs --velocity-limits V1 ... Vn (the jump the "
                           "other joints can reach depends on their limits)")
    qdot = floats(values, "--joint-velocity")
    n = np.shape(J)[-1]
    if len(qdot) != n:
        raise UsageFailure(f"--joint-velocity needs one value per joint ({n}), got {len(qdot)}")
    try:
        return velocity_jump(J, qdot, limits, failures=failures).to_dict()
    except ValueError as exc:
        raise UsageFailure(f"--joint-velocity: {exc}") from None


def print_velocity(out: Any, doc: dict[str, Any]) -> None:
    """The velocity lines of a printed Jacobian analysis or design (nothing without
    ``--velocity-limits``)."""
    if doc.get("fault_tolerance_velocity") is None:
        return
    speeds = ", ".join(f"{r:.6g}" for r in doc["guaranteed_speed"])
    out.print(f"guaranteed speed per failure set: {speeds}", soft_wrap=True)
    out.print(f"F_v = {doc['fault_tolerance_velocity']:.6g}, worst case "
              f"{doc['worst_case_velocity']:.6g} (velocity limits "
              f"{doc['velocity_limits']['upper']})", soft_wrap=True)
    for f in doc.get("velocity_jump", {}).get("failure_sets", []):
        who = (f"joint {f['joints'][0]} locks" if len(f["joints"]) == 1
               else f"joints {', '.join(map(str, f['joints']))} lock")
        out.print(f"{who}: the end-effector velocity "
                  f"jumps by {f['immediate_jump']:.6g} at once, {f['minimum_jump']:.6g} at "
                  "least after re-planning", soft_wrap=True)
