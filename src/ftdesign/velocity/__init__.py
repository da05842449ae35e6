"""Post-failure velocity capability under joint velocity limits (issue 24).

The sigma_min measures of :mod:`ftdesign.measures` bound every joint velocity together by
``||qdot|| <= 1``. Real arms bound each joint on its own, ``qdot_min <= qdot <= qdot_max``,
so the end-effector velocities left after the joints of a failure set ``S`` lock form a
zonotope, the *post-failure velocity polytope* ``P_S = {J_{-S} qdot}``. This package gives

- :func:`guaranteed_speed` and :func:`speed_and_direction`: the radius ``r_S`` of the
  largest ball about the origin in each ``P_S`` (the speed reachable in every direction)
  and its limiting direction, batched over stacks ``(..., m, n)``;
- :func:`analyze_velocity`: the record :class:`VelocityAnalysis` with the velocity-limited
  fault tolerance ``F_v = sum_S w_S r_S`` and the worst case ``min_S r_S``;
- :func:`velocity_polytope` and :func:`post_failure_polytopes`: single polytopes
  (:class:`VelocityPolytope`) with vertices, unit facet normals and offsets;
- :func:`velocity_jump`: the end-effector velocity lost at the moment of a failure, and the
  least loss the other joints can reach by re-planning (:class:`VelocityJump`).

See docs/velocity.md for the definitions.
"""

from .analysis import VelocityAnalysis, analyze_velocity
from .jump import VelocityJump, velocity_jump
from .polytope import (
    VelocityPolytope,
    polygon_vertices,
    polytope_slice,
    post_failure_polytopes,
    velocity_polytope,
)
from .speed import guaranteed_speed, speed_and_direction

__all__ = [
    "VelocityAnalysis",
    "VelocityJump",
    "VelocityPolytope",
    "analyze_velocity",
    "guaranteed_speed",
    "polygon_vertices",
    "polytope_slice",
    "post_failure_polytopes",
    "speed_and_direction",
    "velocity_jump",
    "velocity_polytope",
]
