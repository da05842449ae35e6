"""Robots from Jacobians: DH tables that realize a target Jacobian at a configuration.

After Section III.A (end) and III.B of Xie & Maciejewski (2018) and the method of
Ben-Gharbia, Maciejewski and Roberts (2010, 2013): each Jacobian column is a joint axis
(a line in space, or a circle of candidate lines for a positioning column), and the DH
table follows from the common normals of consecutive axes. Every realization is verified:
the robot's Jacobian at its design configuration equals the target to
``ATOL_REALIZATION`` (1e-9), or the call raises :class:`RealizationError`.

Examples
--------
>>> from ftdesign import isotropic_jacobian
>>> from ftdesign.realize import realize_planar
>>> realize_planar(isotropic_jacobian(2, [0, 1, 0])).link_lengths.round(12).tolist()
[1.0, 1.0, 1.0]
"""

from ._axes import axis_points, dh_from_axes
from ._design import RealizationError, RobotDesign, verified_design
from .planar import planar_link_lengths, realize_planar
from .positioning import axis_angles_of, axis_circle, orthogonal_axes, realize_positioning
from .spatial import realize_spatial
from .variants import (
    SignOrderVariant,
    apply_signs_and_order,
    check_order,
    check_signs,
    planar_variants,
    realize,
)

__all__ = [
    "SignOrderVariant",
    "RealizationError",
    "RobotDesign",
    "apply_signs_and_order",
    "axis_angles_of",
    "axis_circle",
    "axis_points",
    "check_order",
    "check_signs",
    "dh_from_axes",
    "orthogonal_axes",
    "planar_variants",
    "planar_link_lengths",
    "realize",
    "realize_planar",
    "realize_positioning",
    "realize_spatial",
    "verified_design",
]
