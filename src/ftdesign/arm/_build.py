"""Building a checked :class:`~ftdesign.arm.Arm`: from planar link lengths or a chain."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import JointLimitsError, check_joint_limits, check_probabilities, short_repr
from ..kinematics.chain import JOINT_TYPES, KinematicChain
from ..kinematics.task import TaskSpace, task_space
from ..tolerances import ATOL_JOINT_LIMIT
from ._record import Arm, ArmSource

__all__ = ["arm_from_chain", "arm_from_links", "arm_with", "check_limits_inside"]


def arm_from_links(
    lengths: ArrayLike,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    probabilities: ArrayLike | None = None,
    source: ArmSource | None = None,
) -> Arm:
    """A checked planar nR arm from its link lengths.

    Parameters
    ----------
    lengths : array_like, shape (n,)
        Link lengths in metres: finite, non-negative, not all zero.
    physical_limits : array_like, shape (n, 2), optional
        C in radians, ``[lo, hi]`` per joint (``-inf`` / ``inf`` allowed). Default: every
        joint unlimited.
    artificial_limits : array_like, shape (n, 2), optional
        A in radians, inside C (anywhere for a joint whose C covers a whole turn). Default:
        None, A = C.
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities in [0, 1]. Default: None, equal.
    source : ArmSource, optional
        What the arm was read from (default: ``ArmSource("python")``).

    Returns
    -------
    Arm
        ``kind="planar"``, task rows ``x, y``, revolute joints.

    Raises
    ------
    ValueError
        Naming the argument: ``lengths``, ``physical_limits`` or ``artificial_limits``
        (a :class:`~ftdesign.exceptions.JointLimitsError` with the joint), ``probabilities``.

    Examples
    --------
    >>> arm = arm_from_links([1, 1, 0.5], physical_limits=[[-1, 1]] * 3)
    >>> arm.kind, arm.n, arm.task.row_names, arm.link_lengths.tolist()
    ('planar', 3, ('x', 'y'), [1.0, 1.0, 0.5])
    >>> arm_from_links([1, -1, 1])
    Traceback (most recent call last):
    ...
    ValueError: lengths must be finite, non-negative and not all zero, got [1, -1, 1]
    """
    ln = np.array(lengths, dtype=float)
    if ln.ndim != 1 or ln.size == 0:
        raise ValueError(f"lengths must be a non-empty 1-D sequence of link lengths, got "
                         f"{short_repr(ln)}")
    if not np.all(np.isfinite(ln)) or np.any(ln < 0) or not ln.sum() > 0:
        raise ValueError(f"lengths must be finite, non-negative and not all zero, got "
                         f"{short_repr(ln)}")
    n = ln.size
    types = ("revolute",) * n
    C, A = _limits(physical_limits, artificial_limits, types)
    return Arm(kind="planar", link_lengths=_frozen(ln), chain=None,
               task=task_space("planar"), physical_limits=C, artificial_limits=A,
               probabilities=_probabilities(probabilities, n), joint_types=types,
               source=source or ArmSource())


def arm_from_chain(
    chain: KinematicChain,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    probabilities: ArrayLike | None = None,
    source: ArmSource | None = None,
    task: str | TaskSpace = "position",
) -> Arm:
    """A checked spatial arm from a kinematic chain.

    Parameters
    ----------
    chain : KinematicChain
        A DH, URDF, MJCF or design chain (:mod:`ftdesign.interop`).
    physical_limits : array_like, shape (n, 2), optional
        C, radians for revolute and metres for prismatic joints (``-inf`` / ``inf``
        allowed). Default: the chain's ``lower`` and ``upper``.
    artificial_limits, probabilities, source
        As for :func:`arm_from_links` (A inside C, in the joints' units).
    task : str or TaskSpace
        The task rows (:func:`~ftdesign.kinematics.task.task_space`), default the
        end-effector position.

    Returns
    -------
    Arm
        ``kind="spatial"``.

    Raises
    ------
    TypeError
        If ``chain`` is not a :class:`~ftdesign.kinematics.chain.KinematicChain`.
    ValueError
        Naming the argument, as for :func:`arm_from_links`.

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.interop.dh import dh_chain
    >>> chain = dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 4))
    >>> arm = arm_from_chain(chain, artificial_limits=[[-1, 1]] * 4)
    >>> arm.kind, arm.n, arm.task.name, arm.physical_limits[0].tolist()
    ('spatial', 4, 'position', [-inf, inf])
    >>> arm.limits_A[0].tolist()
    [-1.0, 1.0]
    """
    if not isinstance(chain, KinematicChain):
        raise TypeError(f"chain must be a KinematicChain (DH, URDF, MJCF or design chain), "
                        f"got {type(chain).__name__}")
    n = int(chain.n)
    types = tuple(chain.joint_types)
    if len(types) != n or any(t not in JOINT_TYPES for t in types):
        raise ValueError(f"chain.joint_types must hold one of {JOINT_TYPES} per joint ({n}), "
                         f"got {types!r}")
    if physical_limits is None:
        physical_limits = np.stack([np.asarray(chain.lower, dtype=float),
                                    np.asarray(chain.upper, dtype=float)], axis=-1)
    C, A = _limits(physical_limits, artificial_limits, types)
    # a TaskSpace is kept as it is: task_space(TaskSpace) would reset its length scale to 1
    task = task if isinstance(task, TaskSpace) else task_space(task)
    return Arm(kind="spatial", link_lengths=None, chain=chain, task=task,
               physical_limits=C, artificial_limits=A,
               probabilities=_probabilities(probabilities, n), joint_types=types,
               source=source or ArmSource())


def arm_with(
    arm: Arm,
    *,
    link_lengths: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    probabilities: ArrayLike | None = None,
) -> Arm:
    """A copy of ``arm`` with new link lengths (planar), A or probabilities, checked again.

    Parameters
    ----------
    arm : Arm
    link_lengths : array_like, shape (n,), optional
        New link lengths of a planar arm.
    artificial_limits : array_like, shape (n, 2), optional
        New A, inside the arm's C.
    probabilities : array_like, shape (n,), optional
        New joint failure probabilities.

    Returns
    -------
    Arm
        Everything not given is the arm's own.

    Examples
    --------
    >>> arm = arm_from_links([1, 1, 1])
    >>> arm_with(arm, probabilities=[0.1, 0.1, 0.2]).weights.tolist()
    [0.25, 0.25, 0.5]
    """
    A = arm.artificial_limits if artificial_limits is None else artificial_limits
    p = arm.probabilities if probabilities is None else probabilities
    if arm.is_planar:
        return arm_from_links(arm.link_lengths if link_lengths is None else link_lengths,
                              physical_limits=arm.physical_limits, artificial_limits=A,
                              probabilities=p, source=arm.source)
    if link_lengths is not None:
        raise ValueError("link_lengths are for planar arms; a spatial arm is its chain")
    return arm_from_chain(arm.chain, task=arm.task, physical_limits=arm.physical_limits,
                          artificial_limits=A, probabilities=p, source=arm.source)


def check_limits_inside(
    artificial_limits: NDArray[np.float64],
    physical_limits: NDArray[np.float64],
    joint_types: tuple[str, ...],
    name: str = "artificial_limits",
) -> None:
    """Refuse an A that leaves C, up to :data:`~ftdesign.tolerances.ATOL_JOINT_LIMIT`.

    A revolute joint whose C covers a whole turn (``hi - lo >= 2 pi``) takes any A: its
    angles are read modulo a turn.

    Parameters
    ----------
    artificial_limits, physical_limits : ndarray, shape (n, 2)
        A and C, checked by :func:`~ftdesign.checks.check_joint_limits`.
    joint_types : tuple of str, length n
    name : str
        The name of A in the message.

    Raises
    ------
    JointLimitsError
        Naming the first joint (0-based) whose A leaves C.

    Examples
    --------
    >>> C = np.array([[-1.0, 1.0], [-np.inf, np.inf]])
    >>> check_limits_inside(np.array([[-0.5, 0.5], [-9.0, 9.0]]), C, ("revolute",) * 2)
    >>> check_limits_inside(np.array([[-2.0, 0.5], [0.0, 1.0]]), C, ("revolute",) * 2)
    Traceback (most recent call last):
    ...
    ftdesign.exceptions.JointLimitsError: artificial_limits of joint 0 must lie inside ... [-2, 0.5]
    """
    for i, kind in enumerate(joint_types):
        lo, hi = physical_limits[i]
        if kind == "revolute" and hi - lo >= 2 * math.pi - ATOL_JOINT_LIMIT:
            continue
        a_lo, a_hi = artificial_limits[i]
        if a_lo < lo - ATOL_JOINT_LIMIT or a_hi > hi + ATOL_JOINT_LIMIT:
            raise JointLimitsError(
                f"{name} of joint {i} must lie inside the physical limits "
                f"[{lo:.6g}, {hi:.6g}], got [{a_lo:.6g}, {a_hi:.6g}]", name, i)


def _limits(
    physical_limits: ArrayLike | None,
    artificial_limits: ArrayLike | None,
    types: tuple[str, ...],
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    n = len(types)
    if physical_limits is None:
        C = np.tile([-np.inf, np.inf], (n, 1))
    else:
        C = check_joint_limits(physical_limits, n, "physical_limits").copy()
    if artificial_limits is None:
        return _frozen(C), None
    A = check_joint_limits(artificial_limits, n, "artificial_limits").copy()
    check_limits_inside(A, C, types)
    return _frozen(C), _frozen(A)


def _probabilities(probabilities: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    if probabilities is None:
        return None
    return _frozen(check_probabilities(probabilities, n, "probabilities").copy())


def _frozen(arr: NDArray[np.float64]) -> NDArray[np.float64]:
    arr.setflags(write=False)
    return arr
