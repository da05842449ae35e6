"""The arm record: an arm as the user gave it, checked once (issue 20).

Every capability that takes a robot (the failure-tolerant workspace, the analysis of
configurations, limit optimization) takes an :class:`Arm`, and chooses the planar or spatial
route itself. An arm is a planar nR arm given by its link lengths, or a spatial
:class:`~ftdesign.kinematics.chain.KinematicChain`, with its task rows, the physical joint
limits C, the artificial limits A inside C, and the joint failure probabilities.

Build one in Python with :func:`arm_from_links` or :func:`arm_from_chain` (0-based joints,
radians and metres); the command line reads every robot input with
:func:`ftdesign.interop.arm.load_arm`.

Examples
--------
>>> import numpy as np
>>> from ftdesign.arm import arm_from_links
>>> arm = arm_from_links([1.0, 1.0, 1.0], artificial_limits=np.radians([[-60, 60]] * 3))
>>> arm.n, arm.kind, np.degrees(arm.limits_A[0]).round(6).tolist()
(3, 'planar', [-60.0, 60.0])
"""

from ._build import arm_from_chain, arm_from_links, arm_with, check_limits_inside
from ._record import ARM_KINDS, JOINT_UNITS, SOURCE_OPTIONS, Arm, ArmSource, limits_to_user

__all__ = [
    "ARM_KINDS",
    "JOINT_UNITS",
    "SOURCE_OPTIONS",
    "Arm",
    "ArmSource",
    "arm_from_chain",
    "arm_from_links",
    "arm_with",
    "check_limits_inside",
    "limits_to_user",
]
