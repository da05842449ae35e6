"""ftdesign: fault-tolerant kinematic design of robot manipulators.

Reference implementation of B. Xie and A. A. Maciejewski, "Kinematic Design of Optimally
Fault Tolerant Robots for Different Joint Failure Probabilities", IEEE Robotics and
Automation Letters 3(2), 2018, and beyond.

Joints are numbered from 0 in this Python API and from 1 in the CLI and JSON output.
Spatial Jacobian rows are ``[v; omega]``, linear velocity first.
"""

from __future__ import annotations

from .export import to_rtb, write_urdf
from .isotropic import (
    IsotropicDesign,
    isotropic_design,
    isotropic_frame,
    isotropic_jacobian,
    isotropic_jacobian_eq18,
)
from .kinematics import DHLink, DHRobot, forward_kinematics, geometric_jacobian, joint_transforms
from .measures import (
    FaultToleranceAnalysis,
    analyze_jacobian,
    failure_set_weights,
    failure_sets,
    fault_tolerance,
    manipulability,
    null_space,
    post_failure_sigma_min,
    post_failure_singular_values,
    reduced_jacobian,
    reduced_manipulability,
    relative_manipulability,
    singular_values,
    weights_from_probabilities,
    worst_case,
)
from .multifailure import (
    MultiFailureDesign,
    design_multiple_failures,
    objective_upper_bound,
    roberts_maciejewski_4r,
)
from .nullspace import optimal_fault_tolerance, optimal_null_space_row_norms, optimal_null_vector
from .realize import (
    RealizationError,
    RobotDesign,
    planar_designs,
    realize_planar,
    realize_positioning,
    realize_spatial,
)
from .robots import (
    PoseOptimization,
    WorkspaceAnalysis,
    analyze_workspace,
    load_dh,
    load_urdf,
    optimize_at_pose,
    probabilities_from_failure_rates,
    probabilities_from_mtbf,
    sample_configurations,
    task_space,
)
from .spatial7r import (
    ATOL_EXACT_7R,
    OptimalRevoluteJacobian,
    feasibility_study,
    nearest_realizable,
    optimal_revolute_jacobian,
    solve_revolute_isotropic,
)
from .sweep import (
    DesignResult,
    FailureCases,
    SweepResult,
    SweepSpec,
    eq30_cases,
    evaluate_design,
    run_sweep,
)

__version__ = "0.1.0"

__all__ = [
    "DesignResult",
    "MultiFailureDesign",
    "design_multiple_failures",
    "objective_upper_bound",
    "roberts_maciejewski_4r",
    "FailureCases",
    "SweepResult",
    "SweepSpec",
    "eq30_cases",
    "evaluate_design",
    "run_sweep",
    "ATOL_EXACT_7R",
    "OptimalRevoluteJacobian",
    "feasibility_study",
    "nearest_realizable",
    "optimal_revolute_jacobian",
    "solve_revolute_isotropic",
    "DHLink",
    "PoseOptimization",
    "WorkspaceAnalysis",
    "analyze_workspace",
    "load_dh",
    "load_urdf",
    "optimize_at_pose",
    "probabilities_from_failure_rates",
    "probabilities_from_mtbf",
    "sample_configurations",
    "task_space",
    "DHRobot",
    "RealizationError",
    "RobotDesign",
    "forward_kinematics",
    "geometric_jacobian",
    "joint_transforms",
    "planar_designs",
    "realize_planar",
    "realize_positioning",
    "realize_spatial",
    "to_rtb",
    "write_urdf",
    "FaultToleranceAnalysis",
    "IsotropicDesign",
    "analyze_jacobian",
    "failure_set_weights",
    "failure_sets",
    "fault_tolerance",
    "isotropic_design",
    "isotropic_frame",
    "isotropic_jacobian",
    "isotropic_jacobian_eq18",
    "manipulability",
    "null_space",
    "optimal_fault_tolerance",
    "optimal_null_space_row_norms",
    "optimal_null_vector",
    "post_failure_sigma_min",
    "post_failure_singular_values",
    "reduced_jacobian",
    "reduced_manipulability",
    "relative_manipulability",
    "singular_values",
    "weights_from_probabilities",
    "worst_case",
]
