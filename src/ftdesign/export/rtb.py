"""Conversion to roboticstoolbox-python (the optional extra ``ftdesign[rtb]``)."""

from __future__ import annotations

from typing import Any

from ..kinematics import DHRobot

__all__ = ["to_rtb"]

_MISSING = ("to_rtb needs roboticstoolbox-python and spatialmath-python; install them with "
            "`pip install ftdesign[rtb]`")


def to_rtb(robot_or_design: object) -> Any:
    """A ``roboticstoolbox.DHRobot`` with the same DH table, base and tool.

    Parameters
    ----------
    robot_or_design : DHRobot or RobotDesign

    Returns
    -------
    roboticstoolbox.DHRobot
        Its ``jacob0(q)`` equals :func:`~ftdesign.kinematics.geometric_jacobian`.

    Raises
    ------
    ImportError
        If roboticstoolbox-python is not installed; the message names ``ftdesign[rtb]``.
    """
    robot = getattr(robot_or_design, "robot", robot_or_design)
    if not isinstance(robot, DHRobot):
        raise TypeError(
            f"expected a DHRobot or a RobotDesign, got {type(robot_or_design).__name__}")
    try:
        import roboticstoolbox as rtb
        from spatialmath import SE3
    except ImportError as exc:
        raise ImportError(f"{_MISSING} ({exc})") from exc
    links = [rtb.RevoluteDH(a=lk.a, alpha=lk.alpha, d=lk.d, offset=lk.offset)
             for lk in robot.links]
    return rtb.DHRobot(links, base=SE3(robot.base, check=False),
                       tool=SE3(robot.tool, check=False), name=robot.name or "ftdesign")
