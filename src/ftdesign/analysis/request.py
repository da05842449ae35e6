"""Check the request once: an analysis of configurations, checked before any work.

:func:`check_analysis_request` checks everything an analysis of configurations needs (a
redundant task, the number of simultaneous failures, the failure sets that can occur, the
configurations, the memory of a whole analysis) and returns an :class:`AnalysisRequest`.
:func:`ftdesign.analysis.large.analyze_request` runs a request chunk by chunk without
checking again, so a command checks its request once (issue 20 §4), not once in the
command, once per run and once per chunk.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arm import Arm
from ..checks import check_failures
from ..kinematics.chain import KinematicChain, check_configurations
from ..kinematics.task import TaskSpace
from ..probabilities import failure_set_weights, probabilities_or_equal
from .workspace import check_workspace_size

__all__ = ["AnalysisRequest", "check_analysis_request", "outside_limits"]

#: How the arguments are named in messages; a command passes its options
#: (``{"failures": "--failures", "configurations": "--configurations", ...}``).
DEFAULT_NAMES = {"failures": "failures", "configurations": "configurations",
                 "samples": "samples"}


@dataclass(frozen=True, eq=False)
class AnalysisRequest:
    """An analysis of configurations of one arm, checked.

    Attributes
    ----------
    arm : Arm
        A spatial arm: its chain, task rows and probabilities.
    configurations : ndarray, shape (N, n), or a sampler
        The configurations (checked: finite, one value per joint), or a sampler with
        ``len()`` and ``take(stop)`` that draws them chunk by chunk
        (:class:`~ftdesign.analysis.large.SampledConfigurations`).
    probabilities : ndarray, shape (n,)
        The arm's probabilities, or equal ones.
    failures : int
        Simultaneous failures k, checked against the arm and its task.
    """

    arm: Arm
    configurations: Any
    probabilities: NDArray[np.float64]
    failures: int

    @property
    def chain(self) -> KinematicChain:
        """The arm's chain."""
        return self.arm.chain

    @property
    def task(self) -> TaskSpace:
        """The arm's task rows."""
        return self.arm.task

    @property
    def count(self) -> int:
        """Number of configurations N."""
        return len(self.configurations)

    @property
    def sampled(self) -> bool:
        """Whether the configurations are drawn chunk by chunk."""
        return not isinstance(self.configurations, np.ndarray)


def check_analysis_request(
    arm: Arm,
    configurations: ArrayLike | Any,
    *,
    failures: int = 1,
    whole: bool = False,
    names: Mapping[str, str] | None = None,
) -> AnalysisRequest:
    """Check an analysis of ``configurations`` of ``arm`` once, before any work.

    Parameters
    ----------
    arm : Arm
        A spatial arm (:func:`~ftdesign.arm.arm_from_chain`): chain, task, probabilities.
    configurations : array_like, shape (N, n), or a sampler
        Configurations (radians; metres for prismatic joints), or an object with ``len()``
        and ``take(stop)`` that draws them (its count was checked when it was made).
    failures : int
        Simultaneous failures k, ``1 <= k <= n - m``.
    whole : bool
        The whole analysis is held at once (figures, a pose optimization): its memory is
        checked too. Chunked runs hold one chunk at a time.
    names : mapping, optional
        Names of ``failures``, ``configurations`` and ``samples`` in messages.

    Returns
    -------
    AnalysisRequest

    Raises
    ------
    ValueError
        If the task is not redundant, k is out of range or leaves no failure set that can
        occur, the configurations are not (N, n) finite values, or a whole analysis would
        not fit in memory; the message names the argument.

    Examples
    --------
    >>> from ftdesign.arm import arm_from_chain
    >>> from ftdesign.interop.dh import dh_chain
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> arm = arm_from_chain(dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3)), task="planar")
    >>> r = check_analysis_request(arm, [[0.0, 1.0, 1.0]])
    >>> r.count, r.failures, r.probabilities.round(3).tolist()
    (1, 1, [0.333, 0.333, 0.333])
    >>> check_analysis_request(arm, [[0.0, 1.0]])
    Traceback (most recent call last):
    ...
    ValueError: configurations must have one value per joint of the chain (3), got 2 in shape (1, 2)
    """
    names = {**DEFAULT_NAMES, **(names or {})}
    if not isinstance(arm, Arm) or arm.chain is None:
        raise TypeError("an analysis of configurations takes a spatial Arm (arm_from_chain), "
                        f"got {type(arm).__name__}")
    chain, task = arm.chain, arm.task
    if task.m >= chain.n:
        raise ValueError(
            f"task {task.name!r} has {task.m} rows ({', '.join(task.row_names)}) but "
            f"{chain.name or 'the chain'} has {chain.n} joints; fault tolerance needs a "
            f"redundant task (fewer rows than joints): choose fewer task rows")
    p = probabilities_or_equal(arm.probabilities, chain.n)
    k = check_failures(failures, chain.n, task.m, names["failures"])
    if k > 1:
        failure_set_weights(p, chain.n, k)  # fails now if fewer than k joints can fail
    if hasattr(configurations, "take"):
        count, q = len(configurations), configurations
        size_name = names["samples"]
    else:
        q = check_configurations(configurations, chain, names["configurations"])
        if q.ndim != 2 or len(q) == 0:
            raise ValueError(f"{names['configurations']} must have shape (N, {chain.n}) with "
                             f"N >= 1, got shape {q.shape}")
        count, size_name = len(q), names["configurations"]
    if whole:
        check_workspace_size(count, chain.n, task.m, failures=k, name=size_name)
    return AnalysisRequest(arm=arm, configurations=q, probabilities=p, failures=k)


def outside_limits(configurations: NDArray[np.float64], arm: Arm
                   ) -> tuple[int, int] | None:
    """The first configuration value outside the arm's physical limits C.

    Parameters
    ----------
    configurations : ndarray, shape (N, n)
    arm : Arm

    Returns
    -------
    (row, joint) or None
        0-based indices of the first value outside C (row by row), None if all are inside
        (up to :data:`~ftdesign.tolerances.ATOL_JOINT_LIMIT`).

    Examples
    --------
    >>> from ftdesign.arm import arm_from_chain
    >>> from ftdesign.interop.dh import dh_chain
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> arm = arm_from_chain(dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3)),
    ...                      physical_limits=[[-1, 1]] * 3)
    >>> outside_limits(np.array([[0.0, 0.5, 0.5], [0.0, 2.0, 0.0]]), arm)
    (1, 1)
    """
    from ..tolerances import ATOL_JOINT_LIMIT

    C = arm.physical_limits
    bad = ((configurations < C[:, 0] - ATOL_JOINT_LIMIT)
           | (configurations > C[:, 1] + ATOL_JOINT_LIMIT))
    if not bad.any():
        return None
    row = int(np.flatnonzero(bad.any(axis=1))[0])
    return row, int(np.flatnonzero(bad[row])[0])
