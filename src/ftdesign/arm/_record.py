"""The arm record: an arm as the user gave it, checked once, and where it came from."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..kinematics.chain import KinematicChain
from ..kinematics.task import TaskSpace
from ..probabilities import probabilities_or_equal

__all__ = ["ARM_KINDS", "JOINT_UNITS", "SOURCE_OPTIONS", "Arm", "ArmSource",
           "limits_to_user"]

#: Kinds of arm: a planar nR arm given by its link lengths, or a spatial kinematic chain.
ARM_KINDS = ("planar", "spatial")

#: The unit in which the command line shows and takes each joint type's limits.
JOINT_UNITS = {"revolute": "deg", "prismatic": "m"}

#: What an arm can be read from: the robot options of the command line (without ``--``),
#: and ``"python"`` for an arm built in Python.
SOURCE_OPTIONS = ("links", "dh", "urdf", "mjcf", "xacro", "design", "python")


def limits_to_user(limits: NDArray[np.float64], joint_types: tuple[str, ...] | list[str]
                   ) -> NDArray[np.float64]:
    """``(n, 2)`` joint limits in the user's units (:data:`JOINT_UNITS`): degrees for
    revolute joints, metres for prismatic ones; the inverse of
    :func:`ftdesign.interop.arm.limits_from_user`.

    Parameters
    ----------
    limits : ndarray, shape (n, 2)
        Radians for revolute joints, metres for prismatic ones.
    joint_types : sequence of str, length n

    Returns
    -------
    ndarray, shape (n, 2)

    Examples
    --------
    >>> limits_to_user(np.array([[-np.pi, np.pi], [-0.1, 0.1]]), ("revolute", "prismatic")
    ...                ).tolist()
    [[-180.0, 180.0], [-0.1, 0.1]]
    """
    out = np.array(limits, dtype=float)
    revolute = np.array([t == "revolute" for t in joint_types], dtype=bool)
    out[revolute] = np.degrees(out[revolute])
    return out


@dataclass(frozen=True)
class ArmSource:
    """What the user gave to describe an arm: for JSON ``"input"`` keys and for messages.

    Attributes
    ----------
    option : str
        One of :data:`SOURCE_OPTIONS`: the command-line option without ``--``
        (``"urdf"``), or ``"python"``.
    path : str or None
        The file read (``--dh``, ``--urdf``, ``--mjcf``, ``--xacro``, ``--design``).
    ee : str or None
        The end-effector frame of a robot file (``--ee``).
    xacro_args : tuple of (str, str)
        The ``--xacro-arg NAME:=VALUE`` pairs, in the order given.
    links : tuple of float or None
        The link lengths of ``--links``, as typed.

    Examples
    --------
    >>> src = ArmSource("urdf", path="arm.urdf", ee="tool")
    >>> src.label, src.to_dict()
    ('--urdf arm.urdf', {'urdf': 'arm.urdf', 'ee': 'tool'})
    >>> ArmSource("links", links=(1.0, 1.0, 1.0)).to_dict()
    {'links': [1.0, 1.0, 1.0]}
    """

    option: str = "python"
    path: str | None = None
    ee: str | None = None
    xacro_args: tuple[tuple[str, str], ...] = ()
    links: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if self.option not in SOURCE_OPTIONS:
            raise ValueError(f"option must be one of {', '.join(SOURCE_OPTIONS)}, "
                             f"got {self.option!r}")
        args = self.xacro_args
        if isinstance(args, Mapping):
            args = tuple(args.items())
        object.__setattr__(self, "xacro_args", tuple((str(k), str(v)) for k, v in args))
        if self.links is not None:
            object.__setattr__(self, "links", tuple(float(v) for v in self.links))
        if self.path is not None:
            object.__setattr__(self, "path", str(self.path))

    @property
    def label(self) -> str:
        """The option as the user typed it, with its file: ``"--dh arm.csv"``."""
        if self.option == "python":
            return "the arm"
        if self.option == "links":
            return "--links"
        return f"--{self.option} {self.path}"

    def to_dict(self) -> dict[str, Any]:
        """The ``"input"`` object of a JSON document: the option (without ``--``) and its
        value, plus ``ee`` and ``xacro_args`` for a robot file."""
        if self.option == "python":
            return {}
        if self.option == "links":
            return {"links": list(self.links or ())}
        out: dict[str, Any] = {self.option: self.path}
        if self.option in ("urdf", "mjcf", "xacro"):
            out["ee"] = self.ee
        if self.option == "xacro":
            out["xacro_args"] = dict(self.xacro_args)
        return out


@dataclass(frozen=True, eq=False)
class Arm:
    """An arm as the user gave it, checked once.

    Build one with :func:`~ftdesign.arm.arm_from_links` or
    :func:`~ftdesign.arm.arm_from_chain` (the command line through
    :func:`ftdesign.interop.arm.load_arm`); they check every field, so code that takes an
    ``Arm`` checks nothing again. Joints are numbered from 0; limits are in radians for
    revolute joints and metres for prismatic ones.

    Attributes
    ----------
    kind : str
        ``"planar"`` (link lengths, a planar nR arm, revolute joints) or ``"spatial"`` (a
        kinematic chain).
    link_lengths : ndarray, shape (n,), or None
        Planar arms only.
    chain : KinematicChain or None
        Spatial arms only (a DH table, URDF, MJCF, xacro, or a spatial or positioning
        design).
    task : TaskSpace
        The task rows: ``x, y`` for a planar arm; position or full for a spatial one.
    physical_limits : ndarray, shape (n, 2)
        C, ``[lo, hi]`` per joint; ``-inf`` / ``inf`` where a joint is unlimited.
    artificial_limits : ndarray, shape (n, 2), or None
        A, inside C; None means A = C.
    probabilities : ndarray, shape (n,), or None
        Joint failure probabilities in [0, 1]; None means equal.
    joint_types : tuple of str, length n
        ``"revolute"`` or ``"prismatic"`` per joint.
    source : ArmSource
        What the user gave.

    Examples
    --------
    >>> from ftdesign.arm import arm_from_links
    >>> arm = arm_from_links([1.0, 1.0, 1.0], probabilities=[0.2, 0.3, 0.5])
    >>> arm.n, arm.is_planar, arm.joint_units
    (3, True, ('deg', 'deg', 'deg'))
    >>> arm.weights.tolist()
    [0.2, 0.3, 0.5]
    >>> arm.limits_A[0].tolist()
    [-inf, inf]
    """

    kind: str
    link_lengths: NDArray[np.float64] | None
    chain: KinematicChain | None
    task: TaskSpace
    physical_limits: NDArray[np.float64]
    artificial_limits: NDArray[np.float64] | None
    probabilities: NDArray[np.float64] | None
    joint_types: tuple[str, ...]
    source: ArmSource = field(default_factory=ArmSource)

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joint_types)

    @property
    def is_planar(self) -> bool:
        """Whether the arm is a planar arm given by its link lengths."""
        return self.kind == "planar"

    @property
    def joint_units(self) -> tuple[str, ...]:
        """The command-line unit of each joint's limits: ``"deg"`` (revolute) or ``"m"``
        (prismatic)."""
        return tuple(JOINT_UNITS[t] for t in self.joint_types)

    @property
    def weights(self) -> NDArray[np.float64]:
        """Failure weights ``w_i = p_i / sum p`` of eq. (4), shape (n,); equal when
        :attr:`probabilities` is None."""
        p = probabilities_or_equal(self.probabilities, self.n)
        return p / p.sum()

    @property
    def limits_A(self) -> NDArray[np.float64]:
        """A, shape (n, 2): :attr:`artificial_limits`, or C when it is None."""
        A = self.physical_limits if self.artificial_limits is None else self.artificial_limits
        return A.copy()

    @property
    def name(self) -> str:
        """The chain's name, ``"planar {n}R"`` for a planar arm."""
        if self.chain is not None:
            return self.chain.name
        return f"planar {self.n}R"
