"""The result of a realization: a robot, its design configuration and its verification."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..checks import check_jacobian, check_joint_angles
from ..display import displayed
from ..exceptions import RealizationError
from ..kinematics import DHLink, DHRobot, geometric_jacobian
from ..kinematics.task import check_robot_kind, robot_task
from ..limits import check_scale
from ..tolerances import ATOL_REALIZATION

__all__ = ["RobotDesign", "RealizationError", "verified_design", "realization_scale",
           "scaled_robot"]


def realization_scale(J: NDArray[np.float64], name: str = "J") -> float:
    """The power of two at or above ``max |J|`` (1 for a zero ``J``), after checking that
    a robot can be built at that size (:func:`ftdesign.limits.check_scale`).

    A Jacobian of positioning rows is linear in the robot's lengths: the robot for
    ``J / s`` scaled by ``s`` (:func:`scaled_robot`) realizes ``J``. Dividing by a power of
    two is exact, so every geometric threshold of the construction applies at unit scale.

    Examples
    --------
    >>> realization_scale(np.array([[3.0, 0.0]])), realization_scale(np.zeros((2, 2)))
    (4.0, 1.0)
    """
    amax = float(np.max(np.abs(J))) if J.size else 0.0
    check_scale(amax, f"{name} (largest |entry|)")
    return float(np.ldexp(1.0, np.frexp(amax)[1])) if amax > 0 else 1.0


def scaled_robot(robot: DHRobot, s: float) -> DHRobot:
    """``robot`` with every length (``a``, ``d``, base and tool translations) times ``s``."""
    links = tuple(DHLink(lk.a * s, lk.alpha, lk.d * s, lk.offset) for lk in robot.links)
    base, tool = np.array(robot.base), np.array(robot.tool)
    base[:3, 3] *= s
    tool[:3, 3] *= s
    return DHRobot(links, base=base, tool=tool, name=robot.name)


def _plain(a: NDArray[np.float64]) -> list:
    """Nested lists of floats, with -0.0 written as 0.0."""
    return (np.asarray(a, dtype=float) + 0.0).tolist()


def _readonly(a: Any) -> NDArray[np.float64]:
    arr = np.array(a, dtype=float)
    arr.setflags(write=False)
    return arr


@displayed("robot_design")
@dataclass(frozen=True, eq=False)
class RobotDesign:
    """A robot that realizes a target Jacobian at its design configuration.

    Attributes
    ----------
    kind : {"planar", "positioning", "spatial"}
    robot : DHRobot
        Standard DH table, base and tool.
    q : ndarray, shape (n,)
        Design configuration, rad.
    jacobian : ndarray, shape (m, n)
        The target Jacobian.
    task_rows : tuple of int
        Rows of :func:`~ftdesign.kinematics.geometric_jacobian` that form the task:
        ``(0, 1)`` planar (vx, vy), ``(0, 1, 2)`` positioning, ``(0, ..., 5)`` spatial.
    verification_error : float
        ``max |geometric_jacobian(robot, q)[task_rows] - jacobian|``; at most
        ``ATOL_REALIZATION`` (1e-9) times ``max |jacobian|`` (relative to the scale),
        which :func:`verified_design` enforces.
    link_lengths : ndarray, shape (n,), or None
        Planar only: ``l_i = ||j_i - j_{i+1}||``, ``l_n = ||j_n||``.
    """

    kind: str
    robot: DHRobot
    q: NDArray[np.float64]
    jacobian: NDArray[np.float64]
    task_rows: tuple[int, ...]
    verification_error: float
    link_lengths: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        check_robot_kind(self.kind, "kind")
        object.__setattr__(self, "q", _readonly(self.q))
        object.__setattr__(self, "jacobian", _readonly(self.jacobian))
        object.__setattr__(self, "task_rows", tuple(int(r) for r in self.task_rows))
        if self.link_lengths is not None:
            object.__setattr__(self, "link_lengths", _readonly(self.link_lengths))

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.robot.n

    @property
    def full_jacobian(self) -> NDArray[np.float64]:
        """The robot's complete 6 x n geometric Jacobian at ``q``."""
        return geometric_jacobian(self.robot, self.q)

    @property
    def realized_jacobian(self) -> NDArray[np.float64]:
        """The task rows of :attr:`full_jacobian` (equal to :attr:`jacobian` to 1e-9)."""
        return self.full_jacobian[list(self.task_rows)]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record: ``robot`` (the kind), ``jacobian``, ``dh``, ``q``, ``base``,
        ``tool``, ``link_lengths`` (planar only), ``task_rows``, ``verification_error``."""
        doc: dict[str, Any] = {
            "robot": self.kind,
            "jacobian": _plain(self.jacobian),
            "dh": [{k: v + 0.0 for k, v in lk.to_dict().items()} for lk in self.robot.links],
            "q": _plain(self.q),
            "base": _plain(self.robot.base),
            "tool": _plain(self.robot.tool),
        }
        if self.link_lengths is not None:
            doc["link_lengths"] = _plain(self.link_lengths)
        doc["task_rows"] = list(self.task_rows)
        doc["verification_error"] = self.verification_error
        return doc

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> RobotDesign:
        """Rebuild a design from :meth:`to_dict` output (extra keys are ignored).

        The design is verified again, so a document whose DH table does not realize its
        Jacobian raises :class:`RealizationError`.
        """
        if not isinstance(doc, Mapping):
            raise TypeError(f"a design document must be a mapping, got {type(doc).__name__}")
        missing = [k for k in ("robot", "jacobian", "dh", "q") if k not in doc]
        if missing:
            raise ValueError(f"a design document needs keys robot, jacobian, dh, q; "
                             f"missing {', '.join(missing)}")
        kind = doc["robot"]
        check_robot_kind(kind)
        robot = DHRobot(tuple(DHLink.from_dict(lk) for lk in doc["dh"]), base=doc.get("base"),
                        tool=doc.get("tool"), name=doc.get("name", ""))
        J = check_jacobian(doc["jacobian"], "jacobian", redundant=False, batched=False)
        if J.shape != (robot_task(kind).m, robot.n):
            raise ValueError(f"jacobian must have shape {(robot_task(kind).m, robot.n)} "
                             f"for a {kind} robot with {robot.n} joints, got {J.shape}")
        q = check_joint_angles(doc["q"], robot.n)
        lengths = doc.get("link_lengths")
        lengths = None if lengths is None else np.asarray(lengths, dtype=float)
        return verified_design(kind, robot, q, J, link_lengths=lengths)


def verified_design(
    kind: str,
    robot: DHRobot,
    q: NDArray[np.float64],
    jacobian: NDArray[np.float64],
    *,
    link_lengths: NDArray[np.float64] | None = None,
    atol: float = ATOL_REALIZATION,
) -> RobotDesign:
    """Build a :class:`RobotDesign` after checking that ``robot`` realizes ``jacobian``.

    The tolerance is relative to the Jacobian's scale: the realized Jacobian must match to
    ``atol * max |jacobian|`` (a Jacobian of any size is verified to the same digits).

    Raises
    ------
    RealizationError
        If ``max |geometric_jacobian(robot, q)[task_rows] - jacobian| > atol max|jacobian|``.
    """
    rows = robot_task(kind).rows
    if not np.all(np.isfinite(q)):
        raise RealizationError(f"the {kind} realization produced non-finite joint angles")
    got = geometric_jacobian(robot, q)[list(rows)]
    err = float(np.max(np.abs(got - jacobian))) if jacobian.size else 0.0
    scale = float(np.max(np.abs(jacobian))) if jacobian.size else 0.0
    if not err <= atol * scale:
        raise RealizationError(
            f"the generated {kind} robot reproduces the target Jacobian only to {err:.3g} "
            f"(required {atol:g} x max|J| = {atol * scale:.3g}); the axes may be nearly "
            f"parallel or the input ill-conditioned"
        )
    return RobotDesign(kind, robot, q, jacobian, rows, err, link_lengths)
