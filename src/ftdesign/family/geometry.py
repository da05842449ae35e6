"""Members compared at one size: scaling a design to a total length, joint ranges.

The members of a sign/order family differ in size (the planar 3R family of Fig. 1(a) has
total lengths from ``3 sqrt(2/3) = 2.45`` to ``2 sqrt2 + sqrt(2/3) = 3.64``), so they are
compared at a common *total length*: the skeleton length of
:func:`ftdesign.interop.collision.skeleton_length` (the sum of the link lengths of a planar
arm). Every length of a design scales linearly: the DH lengths ``a`` and ``d``, the base
and tool translations and the linear rows of the Jacobian; angles do not change.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_joint_limits
from ..interop.collision import skeleton_length
from ..kinematics import DHLink, DHRobot
from ..realize import RobotDesign, verified_design

__all__ = ["check_joint_ranges", "joint_box", "scale_design", "total_length"]


def total_length(design: RobotDesign) -> float:
    """The skeleton length of a design's robot (planar: ``sum l``).

    Examples
    --------
    >>> from ftdesign import isotropic_jacobian
    >>> from ftdesign.realize import realize_planar
    >>> round(total_length(realize_planar(isotropic_jacobian(2, [1, 1, 1]))), 6)
    3.644924
    """
    return skeleton_length(design.robot)


def scale_design(design: RobotDesign, length: float) -> RobotDesign:
    """``design`` scaled to the total length ``length`` (verified again).

    Parameters
    ----------
    design : RobotDesign
    length : float
        Positive total length (:func:`total_length` of the result).

    Returns
    -------
    RobotDesign
        Same kind, configuration and angles; lengths and linear Jacobian rows scaled.

    Examples
    --------
    >>> from ftdesign import isotropic_jacobian
    >>> from ftdesign.realize import realize_planar
    >>> d = scale_design(realize_planar(isotropic_jacobian(2, [1, 1, 1])), 1.0)
    >>> d.link_lengths.round(4).tolist()
    [0.388, 0.388, 0.224]
    """
    L = float(length)
    if not np.isfinite(L) or L <= 0:
        raise ValueError(f"length (total length) must be positive and finite, got {length!r}")
    current = total_length(design)
    if current <= 0:
        raise ValueError("the design has no length to scale (every link has length zero)")
    s = L / current
    robot = design.robot
    links = tuple(DHLink(lk.a * s, lk.alpha, lk.d * s, lk.offset) for lk in robot.links)
    base, tool = np.array(robot.base), np.array(robot.tool)
    base[:3, 3] *= s
    tool[:3, 3] *= s
    scaled = DHRobot(links, base=base, tool=tool, name=robot.name)
    J = np.array(design.jacobian, dtype=float)
    rows = list(design.task_rows)
    linear = [k for k, r in enumerate(rows) if r < 3]
    J[linear] *= s
    lengths = None if design.link_lengths is None else design.link_lengths * s
    return verified_design(design.kind, scaled, np.array(design.q), J, link_lengths=lengths)


def check_joint_ranges(limits: ArrayLike | None, n: int,
                       name: str = "joint_limits") -> NDArray[np.float64] | None:
    """Physical joint ranges C as an (n, 2) array in radians, or None (unlimited).

    The family study samples inside every range, so it asks the one checker of joint ranges
    (:func:`~ftdesign.checks.check_joint_limits`) for finite ranges of at most one turn:
    ``lo < hi <= lo + 2 pi``.

    Examples
    --------
    >>> check_joint_ranges(np.radians([[-90, 90]] * 3), 3).shape
    (3, 2)
    >>> check_joint_ranges(None, 3) is None
    True
    >>> try:
    ...     check_joint_ranges([[0, 1], [0, 7], [0, 1]], 3)
    ... except ValueError as e:
    ...     print(e)
    joint_limits of joint 1 must be at most 6.28319 wide, got [0. 7.]
    """
    if limits is None:
        return None
    return check_joint_limits(limits, n, name, finite=True, max_width=2 * np.pi)


def joint_box(limits: NDArray[np.float64] | None, n: int) -> NDArray[np.float64]:
    """The sampling box of the joint space: C, or ``[-pi, pi]`` for every joint when
    unlimited; shape (n, 2)."""
    if limits is None:
        return np.tile([-np.pi, np.pi], (n, 1))
    return np.asarray(limits, dtype=float)
