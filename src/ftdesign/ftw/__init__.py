"""The failure-tolerant workspace (FTW) and reliability maps.

After Roberts, Jamisola & Maciejewski; Hoover et al., IEEE T-ASE 12(4), 2015; and Bader &
Maciejewski, Mechanism and Machine Theory 143 (2020) 103635, combined with the failure
probabilities of Xie & Maciejewski (2018), eq. (4). See ``docs/workspace.md`` for the
definitions of W(A), W_i(lambda), T_i(A), FTW(A), rho, R(A) and P(X, A).

This package is not :func:`ftdesign.analysis.analyze_configurations`, which samples
configurations of an existing robot to map the local measure F.

Entry points (each takes an :class:`ftdesign.arm.Arm` and picks the planar or spatial route)
------------------------------------------------------------------------------------------
failure_tolerant_workspace
    W, T_i, FTW, rho and R on a grid (areas for planar arms, volumes for spatial ones).
evaluate_tasks
    rho, guarantees and P(X, A) at task points, each decided at the point itself.
optimize_limits
    Artificial limits (and link lengths) maximizing R(A), |FTW(A)| or P(X, A).

Subpackages and records
-----------------------
planar
    The planar 3R / 4R routes (exact wherever the geometry allows) and their reference.
spatial
    The spatial routes (voxels, forward-kinematics marking, inverse-kinematics refinement)
    and their reference.
result, budget, grid
    The records shared by both routes: :class:`FailureTolerantWorkspace`,
    :class:`TaskEvaluation`, :class:`LimitOptimization` and :class:`LimitSearch`; the error
    budgets; the grid :class:`WorkspaceGrid`.
"""

from .budget import (
    PlanarErrorBudget,
    ReferenceRun,
    SpatialErrorBudget,
    SpatialRun,
    ThinSet,
    VoxelCounts,
)
from .grid import WorkspaceGrid, boundary_cells, grid_error_estimate
from .optimize import OBJECTIVES, optimize_limits
from .result import (
    ESTIMATE_DIRECTIONS,
    FailureTolerantWorkspace,
    LimitOptimization,
    LimitSearch,
    TaskEvaluation,
    limits_to_degrees,
)
from .spatial.optimize import SpatialLimitSearch
from .workspace import PLANAR_RESOLUTION, evaluate_tasks, failure_tolerant_workspace

__all__ = [
    "ESTIMATE_DIRECTIONS",
    "OBJECTIVES",
    "PLANAR_RESOLUTION",
    "FailureTolerantWorkspace",
    "LimitOptimization",
    "LimitSearch",
    "PlanarErrorBudget",
    "ReferenceRun",
    "SpatialErrorBudget",
    "SpatialLimitSearch",
    "SpatialRun",
    "TaskEvaluation",
    "ThinSet",
    "VoxelCounts",
    "WorkspaceGrid",
    "boundary_cells",
    "evaluate_tasks",
    "failure_tolerant_workspace",
    "grid_error_estimate",
    "limits_to_degrees",
    "optimize_limits",
]
