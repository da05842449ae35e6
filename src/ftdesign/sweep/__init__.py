"""Section IV: design sweep of planar nR arms for several failure-probability cases.

Layers, bottom up: :mod:`~ftdesign.sweep.planar` (planar kinematics, grids, workspace
sampling, closed-form 2x2 singular values), :mod:`~ftdesign.sweep.manifold` (self-motion
manifold samples), :mod:`~ftdesign.sweep.kernel` (component maxima per workspace point),
:mod:`~ftdesign.sweep.engine` (designs, chunks, both variants), with
:mod:`~ftdesign.executor` and :mod:`~ftdesign.sweep.checkpoint` for running it.
"""

from ..executor import make_executor
from .cases import FailureCases, eq30_cases
from .checkpoint import Checkpoint
from .engine import SweepSpec, evaluate_chunk, evaluate_design, run_sweep
from .kernel import point_maxima, sample_values
from .manifold import ManifoldSamples, configurations_from_samples, manifold_samples
from .planar import (
    design_grid,
    planar_jacobian,
    planar_joint_positions,
    sigma_min_from_gram,
    workspace_annulus,
    workspace_points,
)
from .result import DesignResult, SweepResult

__all__ = [
    "FailureCases",
    "eq30_cases",
    "Checkpoint",
    "SweepSpec",
    "evaluate_chunk",
    "evaluate_design",
    "run_sweep",
    "make_executor",
    "point_maxima",
    "sample_values",
    "ManifoldSamples",
    "configurations_from_samples",
    "manifold_samples",
    "design_grid",
    "planar_jacobian",
    "planar_joint_positions",
    "sigma_min_from_gram",
    "workspace_annulus",
    "workspace_points",
    "DesignResult",
    "SweepResult",
]
