"""The failure-tolerant workspace of spatial arms on a voxel grid (position task).

The spatial route of :func:`ftdesign.ftw.failure_tolerant_workspace` and
:func:`ftdesign.ftw.evaluate_tasks`. Every function takes the chain first (then the points,
then the probabilities where they matter), and the limits by keyword: ``physical_limits``
(C) and ``artificial_limits`` (A), radians for revolute and metres for prismatic joints.

Functions
---------
spatial_workspace
    W, T_i, FTW, rho and R on a voxel grid (forward-kinematics marking, inverse-kinematics
    refinement of the boundary voxels).
spatial_tasks
    rho, guarantees and P(X, A) at task points, each decided by inverse kinematics.
guarantee_points
    Whether task points lie in FTW(A) at every lock angle (margins cover the gaps).
optimize_spatial_limits
    Artificial limits maximizing R(A), |FTW(A)| or P(X, A) (global search, then finer).
spatial_reference
    The straightforward reference: inverse kinematics at every voxel centre and lock angle.
check_spatial_arm, spatial_grid, reachable_box
    The checked arm, its voxel grid and the box of W(C).
"""

from ._arm import (
    DEFAULT_LOCK_SAMPLES,
    DEFAULT_RESOLUTION,
    SpatialArm,
    check_spatial_arm,
    reachable_box,
    spatial_grid,
)
from .guarantee import PointGuarantee, box_lattice, guarantee_points
from .optimize import SPATIAL_OBJECTIVES, SpatialLimitSearch, optimize_spatial_limits
from .reference import spatial_reference
from .tasks import spatial_tasks
from .workspace import IK_CHUNK, POINTS_PER_VOXEL, spatial_workspace

__all__ = [
    "DEFAULT_LOCK_SAMPLES",
    "DEFAULT_RESOLUTION",
    "IK_CHUNK",
    "PointGuarantee",
    "SPATIAL_OBJECTIVES",
    "POINTS_PER_VOXEL",
    "SpatialArm",
    "SpatialLimitSearch",
    "box_lattice",
    "check_spatial_arm",
    "guarantee_points",
    "optimize_spatial_limits",
    "reachable_box",
    "spatial_grid",
    "spatial_reference",
    "spatial_tasks",
    "spatial_workspace",
]
