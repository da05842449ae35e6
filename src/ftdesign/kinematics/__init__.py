"""Kinematics of all-revolute DH robots: DH tables, forward kinematics, Jacobians.

Standard Denavit-Hartenberg convention (``Rz(theta) Tz(d) Tx(a) Rx(alpha)``), SI units and
radians. Jacobian rows are ``[v; omega]`` of the tool point in the world frame, linear
velocity first, as in roboticstoolbox-python's ``jacob0``. Joints are numbered from 0.

Examples
--------
>>> import numpy as np
>>> from ftdesign.kinematics import DHLink, DHRobot, geometric_jacobian
>>> planar_2r = DHRobot((DHLink(a=1.0, alpha=0.0, d=0.0), DHLink(a=1.0, alpha=0.0, d=0.0)))
>>> geometric_jacobian(planar_2r, np.zeros(2))[:2].tolist()
[[0.0, 0.0], [2.0, 1.0]]
"""

from ._dh import DHLink, DHRobot, check_robot, dh_parameters
from ._forward import forward_kinematics, geometric_jacobian, joint_transforms, link_transforms

__all__ = [
    "DHLink",
    "DHRobot",
    "check_robot",
    "dh_parameters",
    "forward_kinematics",
    "geometric_jacobian",
    "joint_transforms",
    "link_transforms",
]
