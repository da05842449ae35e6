"""The failure-tolerant workspace of planar 3R and 4R arms, exact wherever the geometry
allows.

The planar route of :func:`ftdesign.ftw.failure_tolerant_workspace`,
:func:`ftdesign.ftw.evaluate_tasks` and :func:`ftdesign.ftw.optimize_limits`. Every
function takes the link lengths first (then the probabilities where they matter), and the
limits by keyword: ``physical_limits`` (C) and ``artificial_limits`` (A), radians.

Functions
---------
planar_ftw
    W, T_i, FTW, rho and R on a grid.
planar_tasks
    rho, guarantees and P(X, A) decided at task points.
planar_membership
    W and each T_i at points.
optimize_planar_limits
    A (and link lengths) maximizing R(A), |FTW(A)| or P(X, A).
reference_ftw, reference_membership
    The straightforward per-point, per-lock-angle reference that checks the fast path.
check_planar_arm, lock_angles, thin_sets
    The checked arm, the sampled lock angles, the sets thinner than a grid cell.

Modules ``closed_form`` (annuli of unlimited arms) and ``convergence`` (areas against the
resolution and the lock sampling) hold the studies of ``docs/workspace.md``.
"""

from .optimize import OBJECTIVES, optimize_planar_limits
from .reference import reference_ftw, reference_membership
from .workspace import (
    LOCK_METHODS,
    PlanarArm,
    check_planar_arm,
    lock_angles,
    planar_ftw,
    planar_membership,
    planar_tasks,
    thin_sets,
)

__all__ = [
    "LOCK_METHODS",
    "OBJECTIVES",
    "PlanarArm",
    "check_planar_arm",
    "lock_angles",
    "optimize_planar_limits",
    "planar_ftw",
    "planar_membership",
    "planar_tasks",
    "reference_ftw",
    "reference_membership",
    "thin_sets",
]
