"""Robot descriptions shipped by installed packages, for examples and tests.

``example-robot-data`` (a dependency of the ``test`` extra) installs URDF files of real
arms inside its package data: the 7-joint Franka Emika Panda and UFactory xArm7, and the
6-joint Universal Robots UR5, Kinova Jaco2 (j2s6s200) and Unitree Z1 (redundant for
positioning only).

One arm ships with ftdesign itself, needing no extra: the Panda as a standard DH table
built from Franka's published kinematic parameters and joint limits (:func:`panda_dh`,
file :func:`panda_dh_file`, readable by ``--dh``). Its tool frame is ``panda_hand_tcp``
(flange 0.107 m plus the hand's 0.1034 m on the joint-7 axis, turned -45 deg about it); the
tests check its pose and [v; omega] Jacobian against the URDF chain of example-robot-data.
"""

from __future__ import annotations

from importlib import metadata, resources
from pathlib import Path

from .dh import DHChain, load_dh

__all__ = ["EXAMPLE_ROBOTS", "example_urdf", "panda_dh", "panda_dh_file"]

#: Arms of example-robot-data: name -> (URDF file inside the package, end-effector frame).
EXAMPLE_ROBOTS = {
    "panda": ("robots/panda_description/urdf/panda.urdf", "panda_hand_tcp"),
    "xarm7": ("robots/xarm_description/urdf/xarm7.urdf", "link_eef"),
    "kinova_jaco2_6dof": ("robots/kinova_description/robots/kinova.urdf",
                          "j2s6s200_end_effector"),
    "ur5": ("robots/ur_description/urdf/ur5_robot.urdf", "tool0"),
    "z1": ("robots/z1_description/urdf/z1.urdf", "link06"),
}


def example_urdf(name: str) -> Path:
    """Path of an example arm's URDF from the installed ``example-robot-data`` package.

    Parameters
    ----------
    name : str
        One of ``EXAMPLE_ROBOTS`` (its end-effector frame is the second item there).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ValueError
        If ``name`` is not known.
    FileNotFoundError
        If example-robot-data is not installed or lacks the file.

    Examples
    --------
    >>> example_urdf("panda").name
    'panda.urdf'
    """
    if name not in EXAMPLE_ROBOTS:
        raise ValueError(f"example robot must be one of {', '.join(EXAMPLE_ROBOTS)}, "
                         f"got {name!r}")
    tail = EXAMPLE_ROBOTS[name][0]
    try:
        files = metadata.files("example-robot-data") or []
    except metadata.PackageNotFoundError:
        raise FileNotFoundError(
            "example-robot-data is not installed: pip install example-robot-data"
        ) from None
    for f in files:
        if str(f).replace("\\", "/").endswith("example-robot-data/" + tail):
            return Path(str(f.locate()))
    raise FileNotFoundError(f"example-robot-data has no file {tail}")


def panda_dh_file() -> Path:
    """Path of the Panda's standard DH table shipped with ftdesign (the ``--dh`` format).

    Returns
    -------
    pathlib.Path
        A JSON document (links with ``qlim`` in radians, base and tool 4 x 4).

    Examples
    --------
    >>> panda_dh_file().name
    'panda_dh.json'
    """
    return Path(str(resources.files(__package__).joinpath("data", "panda_dh.json")))


def panda_dh() -> DHChain:
    """The Franka Emika Panda as a standard DH chain with its joint limits (no extra needed).

    Franka's modified DH table regrouped into the standard convention (joint i turns about
    z_(i-1); d along z_(i-1); a, alpha of the next frame), in metres and radians:

    ====  ======  =======  =======  ===================
    link  d       a        alpha    limits
    ====  ======  =======  =======  ===================
    1     0.333   0        -pi/2    [-2.8973, 2.8973]
    2     0       0        pi/2     [-1.7628, 1.7628]
    3     0.316   0.0825   pi/2     [-2.8973, 2.8973]
    4     0       -0.0825  -pi/2    [-3.0718, -0.0698]
    5     0.384   0        pi/2     [-2.8973, 2.8973]
    6     0       0.088    pi/2     [-0.0175, 3.7525]
    7     0.2104  0        0        [-2.8973, 2.8973]
    ====  ======  =======  =======  ===================

    The last ``d`` puts the tool point on the joint-7 axis at the flange (0.107 m) plus the
    hand's TCP (0.1034 m); the tool frame turns -45 deg about that axis, so the whole pose
    is example-robot-data's ``panda_hand_tcp``.

    Returns
    -------
    DHChain
        Seven revolute joints, named ``panda``.

    Examples
    --------
    >>> import numpy as np
    >>> arm = panda_dh()
    >>> (arm.n, arm.name)
    (7, 'panda')
    >>> round(float(arm.forward_kinematics(np.zeros(7))[2, 3]), 4)  # 0.333 + 0.316 + 0.384 - 0.2104
    0.8226
    """
    return load_dh(panda_dh_file())
