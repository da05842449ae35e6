"""Fault tolerance of existing robots, from URDF or DH, across their workspace.

This goes beyond the paper, which designs new robots: it applies the measure of Section II
of Xie & Maciejewski (2018) to arms that exist, compares them with the optimum of Section
III.A and finds, along the self-motion manifold at a pose, the configuration whose
fault tolerance is largest.

Layers, bottom up:

- :mod:`~ftdesign.robots.task` -- task rows ``[v; omega]`` and the characteristic length;
- :mod:`~ftdesign.robots.reliability` -- failure probabilities from MTBF or failure rates;
- :mod:`~ftdesign.robots.chain` -- what a robot must provide (Jacobians, poses, limits);
- :mod:`~ftdesign.robots.urdf` -- URDF chains through pinocchio;
- :mod:`~ftdesign.robots.dhfile` -- DH tables (JSON, CSV) with joint limits;
- :mod:`~ftdesign.robots.rtb` -- roboticstoolbox-python robots;
- :mod:`~ftdesign.robots.workspace` -- batched analysis over configurations;
- :mod:`~ftdesign.robots.optimize` -- the best configuration at an end-effector pose.
"""

from .chain import KinematicChain, check_configurations
from .dhfile import DHChain, dh_chain, load_dh
from .examples import EXAMPLE_ROBOTS, example_urdf
from .optimize import PoseOptimization, optimize_at_pose, pose_error, pose_target
from .reliability import probabilities_from_failure_rates, probabilities_from_mtbf
from .rtb import RtbChain, rtb_chain
from .task import ROW_NAMES, TaskSpace, task_jacobian, task_space
from .urdf import UrdfChain, load_urdf
from .workspace import (
    MeasureStats,
    WorkspaceAnalysis,
    WorkspaceSummary,
    analyze_workspace,
    binned_maximum,
    measures_from_jacobians,
    sample_configurations,
    sampling_limits,
)

__all__ = [
    "DHChain",
    "EXAMPLE_ROBOTS",
    "KinematicChain",
    "MeasureStats",
    "PoseOptimization",
    "ROW_NAMES",
    "RtbChain",
    "TaskSpace",
    "UrdfChain",
    "WorkspaceAnalysis",
    "WorkspaceSummary",
    "analyze_workspace",
    "binned_maximum",
    "check_configurations",
    "dh_chain",
    "example_urdf",
    "load_dh",
    "load_urdf",
    "measures_from_jacobians",
    "optimize_at_pose",
    "pose_error",
    "pose_target",
    "probabilities_from_failure_rates",
    "probabilities_from_mtbf",
    "rtb_chain",
    "sample_configurations",
    "sampling_limits",
    "task_jacobian",
    "task_space",
]
