"""Geometry of a realized robot that matters for simultaneous failures.

A zero column of a planar or positioning Jacobian means the end effector lies on that
joint's axis (Fig. 3(b)). :func:`end_effector_axis_distances` measures this on the robot
itself, from its forward kinematics, independently of the Jacobian it was built from.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..kinematics import forward_kinematics, joint_transforms

__all__ = ["end_effector_axis_distances"]


def end_effector_axis_distances(design) -> NDArray[np.float64]:
    """Distance from the end effector to each joint axis, at the design configuration.

    Parameters
    ----------
    design : ftdesign.realize.RobotDesign
        A realized robot (its ``robot`` and ``q``).

    Returns
    -------
    ndarray, shape (n,)
        ``|| (p_e - p_i) x z_i ||`` with ``p_i`` a point on axis ``i`` and ``z_i`` its unit
        direction, both from :func:`ftdesign.kinematics.joint_transforms`. For a planar or
        positioning robot this equals the norm of joint ``i``'s Jacobian column.

    Examples
    --------
    >>> from ftdesign.realize import realize_planar
    >>> d = realize_planar([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    >>> end_effector_axis_distances(d).round(12).tolist()
    [0.0, 1.0, 0.0, 1.0]
    """
    T = joint_transforms(design.robot, design.q)[:-1]  # frames 0..n-1: the joint axes
    p_e = forward_kinematics(design.robot, design.q)[:3, 3]
    z = T[:, :3, 2]
    r = p_e[None, :] - T[:, :3, 3]
    return np.linalg.norm(np.cross(r, z), axis=-1)
