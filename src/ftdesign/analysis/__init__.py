"""Fault tolerance of existing robots across their configurations.

This goes beyond the paper, which designs new robots: it applies the measure of Section II
of Xie & Maciejewski (2018) to arms that exist, compares them with the optimum of Section
III.A and finds, along the self-motion manifold at a pose, the configuration whose
fault tolerance is largest. Robots come in through :mod:`ftdesign.interop` (URDF, DH
tables, roboticstoolbox-python) as :class:`~ftdesign.kinematics.chain.KinematicChain`
objects; the task rows are :mod:`ftdesign.kinematics.task`.

- :mod:`~ftdesign.analysis.workspace` -- batched analysis over configurations
  (:func:`analyze_configurations`; the failure-tolerant *workspace* is :mod:`ftdesign.ftw`);
- :mod:`~ftdesign.analysis.optimize` -- the best configuration at an end-effector pose.
"""

from .optimize import (
    PoseOptimization,
    closest_configuration,
    optimize_at_pose,
    pose_error,
    pose_target,
)
from .workspace import (
    MeasureStats,
    WorkspaceAnalysis,
    WorkspaceSummary,
    analyze_configurations,
    binned_maximum,
    sample_configurations,
    sampling_limits,
    summarize,
)

__all__ = [
    "MeasureStats",
    "PoseOptimization",
    "WorkspaceAnalysis",
    "WorkspaceSummary",
    "analyze_configurations",
    "binned_maximum",
    "closest_configuration",
    "optimize_at_pose",
    "pose_error",
    "pose_target",
    "sample_configurations",
    "sampling_limits",
    "summarize",
]
