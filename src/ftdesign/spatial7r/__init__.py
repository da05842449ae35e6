"""Optimally fault-tolerant spatial 7R robots (Section III.C) and their feasibility.

- :mod:`~ftdesign.spatial7r.parameterization`: revolute columns from the angles of
  eq. (22), the linear-velocity norms of eq. (23), ``sigma = sqrt(n / 3)``;
- :mod:`~ftdesign.spatial7r.solver`: the exact solve for given weights (multi-start
  Levenberg-Marquardt);
- :mod:`~ftdesign.spatial7r.nearest`: the nearest realizable weights when no exact
  design is found;
- :mod:`~ftdesign.spatial7r.design`: both combined, as used by ``ftdesign design --robot
  spatial``;
- :mod:`~ftdesign.spatial7r.alignment`: comparison with eq. (24) up to a rotation and
  column signs;
- :mod:`~ftdesign.spatial7r.feasibility`: which weight vectors are realizable (sampled).
"""

from .alignment import align_jacobians
from .design import OptimalRevoluteJacobian, optimal_revolute_jacobian
from .feasibility import feasibility_study
from .nearest import NearestRealizable, nearest_realizable
from .parameterization import (
    angles_from_columns,
    columns_from_angles,
    linear_velocity_norms,
    revolute_defect,
    spatial_sigma,
)
from .solver import (
    ATOL_EXACT_7R,
    RevoluteIsotropicSolution,
    achieved_weights,
    isotropy_defect,
    solve_revolute_isotropic,
)

__all__ = [
    "ATOL_EXACT_7R",
    "OptimalRevoluteJacobian",
    "align_jacobians",
    "feasibility_study",
    "optimal_revolute_jacobian",
    "NearestRealizable",
    "RevoluteIsotropicSolution",
    "achieved_weights",
    "angles_from_columns",
    "columns_from_angles",
    "isotropy_defect",
    "linear_velocity_norms",
    "nearest_realizable",
    "revolute_defect",
    "solve_revolute_isotropic",
    "spatial_sigma",
]
