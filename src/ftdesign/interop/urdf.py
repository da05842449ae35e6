"""URDF in both directions: robots read through pinocchio, designs written as URDF.

Reading needs the optional extra ``urdf`` (package ``pin``); writing needs nothing.

:func:`load_urdf` reads a URDF, finds the end-effector frame and keeps the chain of joints
from the root to it; every other joint (fingers, other branches) is locked at its neutral
value with ``pinocchio.buildReducedModel``, which does not move the chain. The Jacobian is
pinocchio's frame Jacobian in the ``LOCAL_WORLD_ALIGNED`` reference frame: the linear and
angular velocity of the end-effector frame's origin, in world axes, rows ``[v; omega]``,
the convention of :mod:`ftdesign.measures`.

Configurations are one value per chain joint: an angle in radians for revolute and
continuous joints (a continuous joint is stored by pinocchio as ``(cos, sin)``; the
conversion is done here), a displacement in metres for prismatic joints.

Writing (:func:`urdf_string`, :func:`write_urdf`) takes a
:class:`~ftdesign.kinematics.DHRobot` or a design's robot.

Each DH link ``A_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`` becomes a revolute
joint ``joint<i>`` (1-based) about ``z`` with origin ``rpy = (0, 0, offset_i)``, followed
by a fixed joint with origin ``xyz = (a_i, 0, d_i)``, ``rpy = (alpha_i, 0, 0)``. A fixed
joint from the root link ``world`` carries the base transform and a fixed joint to the link
``tool`` carries the tool transform. So the URDF's joint vector is the DH ``q`` and the
``tool`` frame's Jacobian equals :func:`~ftdesign.kinematics.geometric_jacobian`.
Numbers are written with 17 significant digits (exact round trip of doubles).
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape, quoteattr

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import resolve_backend
from ..kinematics import robot_of
from ..kinematics.chain import check_configurations
from ..outputs import write_text_atomic
from ..tolerances import URDF_NO_LIMIT
from ._pinocchio_chain import PinocchioFrameChain, frame_values
from .matrix import check_input_file

__all__ = [
    "JOINT_KIND_OF_PINOCCHIO",
    "UrdfChain",
    "load_urdf",
    "rpy_from_rotation",
    "urdf_string",
    "write_urdf",
]

#: pinocchio joint models accepted on the chain, and the kind each one is.
JOINT_KIND_OF_PINOCCHIO = {
    "JointModelRX": "revolute",
    "JointModelRY": "revolute",
    "JointModelRZ": "revolute",
    "JointModelRevoluteUnaligned": "revolute",
    "JointModelRUBX": "revolute",
    "JointModelRUBY": "revolute",
    "JointModelRUBZ": "revolute",
    "JointModelRevoluteUnboundedUnaligned": "revolute",
    "JointModelPX": "prismatic",
    "JointModelPY": "prismatic",
    "JointModelPZ": "prismatic",
    "JointModelPrismaticUnaligned": "prismatic",
}

#: How many frame names an error message lists.
_FRAMES_LISTED = 8


def _pinocchio() -> Any:
    try:
        import pinocchio
    except ImportError as exc:
        raise ImportError(
            "loading URDF files needs pinocchio: pip install 'ftdesign[urdf]' (package pin)"
        ) from exc
    return pinocchio


@contextlib.contextmanager
def _captured_stderr() -> Iterator[list[str]]:
    """Capture what C++ code (urdfdom) writes on file descriptor 2; yields a list that
    receives the captured lines when the block ends.

    The parser's messages become part of the error raised instead of being printed (the
    library never prints). The redirection is process-wide for the few milliseconds of
    parsing, so another thread writing to stderr at that moment would be captured too.
    """
    lines: list[str] = []
    try:
        fd = os.dup(2)
    except OSError:  # pragma: no cover - no stderr to capture
        yield lines
        return
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(fd, 2)
            os.close(fd)
            tmp.seek(0)
            text = tmp.read().decode("utf-8", "replace")
            lines.extend(s.strip() for s in text.splitlines() if s.strip())


def _urdf_reason(lines: list[str]) -> str:
    errors = [s.removeprefix("Error:").strip() for s in lines if s.startswith("Error:")]
    return errors[0] if errors else (lines[0] if lines else "")


#: URDF joint types that move (and need a non-zero axis).
_MOVING_TYPES = ("revolute", "continuous", "prismatic")

#: An axis whose largest component is below this is a zero axis.
_ZERO_AXIS = 1e-12


class _EntityDeclared(Exception):
    pass


def _urdf_structure(data: bytes | str, label: str) -> dict[str, str]:
    """Check a URDF's joint structure before pinocchio reads it; ``{joint: mimicked joint}``.

    The document is scanned with expat, with no entity expansion and no external DTD.
    Refused, each in one line naming the joint: an XML entity declaration, a moving joint
    whose axis is zero, and a closed kinematic chain (a link that is the child of two
    joints, or its own ancestor). A malformed document is left to the URDF parser, whose
    message is more precise.
    """
    import xml.parsers.expat as expat

    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[str] = []
    joints: list[dict[str, Any]] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        stack.append(tag)
        if stack == ["robot", "joint"]:
            joints.append({"name": attrs.get("name", ""), "type": attrs.get("type", ""),
                           "parent": None, "child": None, "axis": None, "mimic": None})
        elif len(stack) == 3 and stack[:2] == ["robot", "joint"] and joints:
            joint = joints[-1]
            if tag in ("parent", "child"):
                joint[tag] = attrs.get("link")
            elif tag == "axis":
                joint["axis"] = attrs.get("xyz")
            elif tag == "mimic":
                joint["mimic"] = attrs.get("joint", "")

    def entity(*args: Any) -> None:
        raise _EntityDeclared

    parser.StartElementHandler = start
    parser.EndElementHandler = lambda tag: stack.pop()
    parser.EntityDeclHandler = entity
    try:
        parser.Parse(data, True)
    except _EntityDeclared:
        raise ValueError(f"{label}: declares XML entities (<!ENTITY>), which URDF readers do "
                         f"not expand; remove the declarations") from None
    except expat.ExpatError:
        return {}
    child_of: dict[str, str] = {}
    parent_of: dict[str, str] = {}
    for j in joints:
        if j["type"] in _MOVING_TYPES and j["axis"] is not None:
            try:
                xyz = [float(v) for v in j["axis"].split()]
            except ValueError:
                xyz = []
            if len(xyz) == 3 and max(abs(v) for v in xyz) < _ZERO_AXIS:
                raise ValueError(f"{label}: {j['type']} joint {j['name']!r} has a zero axis "
                                 f"(axis xyz=\"{j['axis']}\"); give its direction")
        child = j["child"]
        if child is None:
            continue
        if child in child_of:
            raise ValueError(f"{label}: closed kinematic chains are not supported: joint "
                             f"{j['name']!r} closes a loop (link {child!r} is already the "
                             f"child of joint {child_of[child]!r})")
        child_of[child] = j["name"]
        parent_of[child] = j["parent"]
    for link, joint in child_of.items():
        seen, up = {link}, parent_of.get(link)
        while up is not None:
            if up in seen:
                raise ValueError(f"{label}: closed kinematic chains are not supported: joint "
                                 f"{joint!r} closes a loop (link {link!r} is its own ancestor)")
            seen.add(up)
            up = parent_of.get(up)
    return {j["name"]: j["mimic"] for j in joints if j["mimic"] is not None}


def _frame_index(model: Any, name: str, pin: Any) -> int:
    """Index of the frame called ``name``; a link wins over a joint of the same name."""
    matches = [i for i, f in enumerate(model.frames) if f.name == name]
    links = [i for i in matches if model.frames[i].type == pin.FrameType.BODY]
    return int((links or matches)[0])


@dataclass(frozen=True, eq=False)
class UrdfChain(PinocchioFrameChain):
    """The serial chain from a URDF's root to one frame, evaluated with pinocchio.

    Build it with :func:`load_urdf`. Frozen; each evaluation creates its own pinocchio
    ``Data``, so one chain may be shared between threads.

    Attributes
    ----------
    name : str
        Robot name from the URDF.
    ee_frame : str
        End-effector frame.
    joint_names : tuple of str, length n
    joint_types : tuple of str, length n
        ``"revolute"`` or ``"prismatic"``.
    lower, upper : ndarray, shape (n,)
        Joint limits from the URDF (``-inf`` / ``inf`` for continuous joints).
    source : str
        File the chain came from (empty for a URDF given as text).
    model : pinocchio.Model
        Reduced model holding only the chain joints.
    velocity_limits : ndarray, shape (n,)
        ``<limit velocity=...>`` of each joint (rad/s, m/s); ``inf`` where the URDF gives
        none (a continuous joint without ``<limit>``).
    """

    name: str
    ee_frame: str
    joint_names: tuple[str, ...]
    joint_types: tuple[str, ...]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    source: str
    model: Any = field(repr=False)
    _frame_id: int = field(repr=False)
    _idx_q: NDArray[np.intp] = field(repr=False)
    _unbounded: NDArray[np.bool_] = field(repr=False)
    _serial: tuple[NDArray[np.float64], ...] | None = field(default=None, repr=False)
    velocity_limits: NDArray[np.float64] | None = field(default=None, repr=False)

    def pinocchio_configuration(self, q: ArrayLike) -> NDArray[np.float64]:
        """Pinocchio configuration vector(s) ``(..., nq)`` for joint values ``(..., n)``."""
        q = check_configurations(q, self)
        out = np.zeros((*q.shape[:-1], self.model.nq))
        for j in range(self.n):
            k = self._idx_q[j]
            if self._unbounded[j]:
                out[..., k] = np.cos(q[..., j])
                out[..., k + 1] = np.sin(q[..., j])
            else:
                out[..., k] = q[..., j]
        return out

    def _evaluate(self, q: ArrayLike, jacobian: bool) -> NDArray[np.float64]:
        if self._serial is not None:
            qa = check_configurations(q, self)
            if resolve_backend("auto", batch=qa.size // self.n) == "numba":
                from .._compiled.kinematics import serial_kinematics, serial_poses

                if jacobian:
                    out, _ = serial_kinematics(qa.reshape(-1, self.n), *self._serial,
                                               poses=False)
                else:  # poses alone: the threaded pass with the joint axes turned to z
                    out = serial_poses(qa.reshape(-1, self.n), *self._serial)
                return out.reshape(*qa.shape[:-1], *out.shape[1:])
        pin = _pinocchio()
        qp = self.pinocchio_configuration(q)
        out = frame_values(pin, self.model, self._frame_id, qp.reshape(-1, self.model.nq),
                           self.n, jacobian)
        return out.reshape(*qp.shape[:-1], *out.shape[1:])

    def jacobians_and_poses(self, q: ArrayLike) -> tuple[NDArray[np.float64],
                                                         NDArray[np.float64]]:
        """:meth:`jacobian` and :meth:`forward_kinematics` of ``q`` in one pass (the batched
        kinematics computes both at once; pinocchio's loop evaluates them in turn).

        Returns
        -------
        J : ndarray, shape (..., 6, n)
        T : ndarray, shape (..., 4, 4)
        """
        if self._serial is not None:
            qa = check_configurations(q, self)
            if resolve_backend("auto", batch=qa.size // self.n) == "numba":
                from .._compiled.kinematics import serial_kinematics

                J, T = serial_kinematics(qa.reshape(-1, self.n), *self._serial)
                lead = qa.shape[:-1]
                return J.reshape(*lead, 6, self.n), T.reshape(*lead, 4, 4)
        return self.jacobian(q), self.forward_kinematics(q)


def load_urdf(
    source: str | os.PathLike[str], ee_frame: str, *, text: bool = False
) -> UrdfChain:
    """Load the chain from a URDF's root to the frame ``ee_frame``.

    Parameters
    ----------
    source : path-like or str
        URDF file, or the URDF text itself when ``text`` is true. Meshes are not read.
    ee_frame : str
        Name of the end-effector frame: any URDF link or joint name (a link wins over a
        joint of the same name).
    text : bool
        Treat ``source`` as URDF text instead of a file name.

    Returns
    -------
    UrdfChain

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        If the URDF cannot be parsed (the parser's reason is quoted), the frame does not
        exist (a few available frames are listed), or a joint on the chain is not revolute,
        continuous or prismatic.
    ImportError
        If pinocchio is not installed.

    Examples
    --------
    >>> urdf = '''<robot name="r"><link name="a"/><link name="b"/><link name="tip"/>
    ... <joint name="j1" type="continuous"><parent link="a"/><child link="b"/>
    ...   <axis xyz="0 0 1"/></joint>
    ... <joint name="f" type="fixed"><parent link="b"/><child link="tip"/>
    ...   <origin xyz="1 0 0"/></joint></robot>'''
    >>> chain = load_urdf(urdf, "tip", text=True)
    >>> chain.joint_names, (chain.jacobian([0.0])[:, 0].round(12) + 0.0).tolist()
    (('j1',), [0.0, 1.0, 0.0, 0.0, 0.0, 1.0])
    """
    pin = _pinocchio()
    if text:
        label, where = "URDF text", ""
        mimics = _urdf_structure(str(source), label)
    else:
        path = check_input_file(source)
        label, where = str(path), str(path)
        try:
            mimics = _urdf_structure(path.read_bytes(), label)
        except OSError as exc:
            raise ValueError(f"{label}: cannot read file ({exc.strerror or exc})") from None
    with _captured_stderr() as lines:
        try:
            full = (pin.buildModelFromXML(str(source)) if text
                    else pin.buildModelFromUrdf(str(source)))
        except (ValueError, RuntimeError) as exc:
            failure: Exception | None = exc
        else:
            failure = None
    if failure is not None:
        reason = _urdf_reason(lines) or str(failure)
        raise ValueError(f"{label}: cannot load URDF: {' '.join(reason.split())}")
    if not isinstance(ee_frame, str) or not full.existFrame(ee_frame):
        names = [f.name for f in full.frames if f.name != "universe"]
        links = [f.name for f in full.frames if f.type == pin.FrameType.BODY]
        shown = ", ".join((links or names)[-_FRAMES_LISTED:])
        raise ValueError(
            f"{label}: end-effector frame {ee_frame!r} does not exist; available link "
            f"frames include {shown} ({len(names)} frames in all)"
        )
    frame = full.frames[_frame_index(full, ee_frame, pin)]
    parent = frame.parentJoint if hasattr(frame, "parentJoint") else frame.parent  # pin < 3
    chain_ids = [int(j) for j in full.supports[parent] if int(j) != 0]
    if not chain_ids:
        raise ValueError(f"{label}: frame {ee_frame!r} is attached to the root; "
                         f"no joint moves it")
    for j in chain_ids:
        if full.names[j] in mimics:
            raise ValueError(
                f"{label}: joint {full.names[j]!r} on the chain to {ee_frame!r} mimics joint "
                f"{mimics[full.names[j]]!r} (<mimic>); coupled joints are not supported, "
                f"remove the <mimic> element to analyse it as an independent joint")
        kind = full.joints[j].shortname()
        if kind not in JOINT_KIND_OF_PINOCCHIO:
            raise ValueError(
                f"{label}: joint {full.names[j]!r} on the chain to {ee_frame!r} is a "
                f"{kind.removeprefix('JointModel')} joint; only revolute, continuous and "
                f"prismatic joints are supported"
            )
    lock = [j for j in range(1, full.njoints) if j not in chain_ids]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    names = tuple(model.names[j] for j in range(1, model.njoints))
    joints = [model.joints[j] for j in range(1, model.njoints)]
    kinds = tuple(JOINT_KIND_OF_PINOCCHIO[jm.shortname()] for jm in joints)
    unbounded = np.array([jm.nq == 2 for jm in joints])
    idx_q = np.array([jm.idx_q for jm in joints], dtype=np.intp)
    velocity = np.array([model.velocityLimit[jm.idx_v] for jm in joints], dtype=float)
    velocity[~(velocity > 0) | (velocity > URDF_NO_LIMIT)] = np.inf
    velocity.setflags(write=False)
    lower = np.array([-np.inf if ub else model.lowerPositionLimit[k]
                      for ub, k in zip(unbounded, idx_q, strict=True)])
    upper = np.array([np.inf if ub else model.upperPositionLimit[k]
                      for ub, k in zip(unbounded, idx_q, strict=True)])
    lower[lower < -URDF_NO_LIMIT] = -np.inf
    upper[upper > URDF_NO_LIMIT] = np.inf
    bad = np.flatnonzero(lower > upper)
    if bad.size:
        j = int(bad[0])
        raise ValueError(f"{label}: joint {names[j]!r} has lower limit {lower[j]} above its "
                         f"upper limit {upper[j]}")
    for arr in (lower, upper, unbounded, idx_q):
        arr.setflags(write=False)
    frame_id = _frame_index(model, ee_frame, pin)
    return UrdfChain(
        name=full.name, ee_frame=ee_frame, joint_names=names, joint_types=kinds,
        lower=lower, upper=upper, source=where, model=model,
        _frame_id=frame_id, _idx_q=idx_q, _unbounded=unbounded,
        _serial=_serial_description(model, frame_id, pin), velocity_limits=velocity,
    )


def _serial_description(model: Any, frame_id: int, pin: Any) -> tuple[NDArray[np.float64], ...]:
    """Joint placements, unit motion axes, prismatic flags and the end-effector placement
    of the (serial, reduced) chain model, for the batched kinematics of
    :mod:`ftdesign._compiled.kinematics` (used for large stacks when numba is installed;
    they equal pinocchio's to rounding, ``tests/analysis/test_fast_paths.py``)."""
    n = model.njoints - 1
    frame = model.frames[frame_id]
    parent = frame.parentJoint if hasattr(frame, "parentJoint") else frame.parent  # pin < 3
    if list(model.parents)[1:] != list(range(n)) or int(parent) != n:  # pragma: no cover
        raise ValueError("internal: the reduced URDF chain is not serial")
    neutral = pin.neutral(model)
    axes = np.empty((n, 3))
    prismatic = np.empty(n, dtype=bool)
    for j in range(1, n + 1):
        jm = model.joints[j]
        jd = jm.createData()
        jm.calc(jd, neutral)
        S = np.asarray(jd.S).reshape(6, -1)[:, 0]  # motion subspace [linear; angular]
        prismatic[j - 1] = not np.any(S[3:])
        axes[j - 1] = S[:3] if prismatic[j - 1] else S[3:]
    placements = np.stack([model.jointPlacements[j].homogeneous for j in range(1, n + 1)])
    tool = np.asarray(frame.placement.homogeneous, dtype=float)
    for arr in (placements, axes, prismatic, tool):
        arr.setflags(write=False)
    return placements, axes, prismatic, tool


# --- writing ---------------------------------------------------------------------------

def rpy_from_rotation(R: NDArray[np.float64]) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw of a rotation: ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Parameters
    ----------
    R : ndarray, shape (3, 3)

    Returns
    -------
    tuple of float
        ``(roll, pitch, yaw)``, rad. At ``pitch = +-pi/2`` roll is set to zero.

    Examples
    --------
    >>> [round(x, 12) + 0.0 for x in rpy_from_rotation(np.eye(3))]
    [0.0, 0.0, 0.0]
    """
    pitch = float(np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0])))
    if np.hypot(R[0, 0], R[1, 0]) < 1e-12:  # gimbal lock
        return 0.0, pitch, float(np.arctan2(-R[0, 1], R[1, 1]))
    return float(np.arctan2(R[2, 1], R[2, 2])), pitch, float(np.arctan2(R[1, 0], R[0, 0]))


def _num(x: float) -> str:
    return repr(float(x) + 0.0)


def _origin(T: NDArray[np.float64]) -> str:
    xyz = " ".join(_num(v) for v in T[:3, 3])
    rpy = " ".join(_num(v) for v in rpy_from_rotation(T[:3, :3]))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def urdf_string(robot_or_design: object, name: str | None = None) -> str:
    """URDF text of a robot (or of a :class:`~ftdesign.realize.RobotDesign`'s robot).

    Parameters
    ----------
    robot_or_design : DHRobot or RobotDesign
    name : str, optional
        ``<robot name>``; default the robot's name, else ``"ftdesign_robot"``.

    Returns
    -------
    str
        Links ``world``, ``link0`` ... ``link<n>``, ``tool``; revolute joints
        ``joint1`` ... ``joint<n>`` (no limits: type ``continuous``). A design's
        configuration is recorded in a comment.

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> text = urdf_string(DHRobot((DHLink(1.0, 0.0, 0.0),), name="1R"))
    >>> text.count("<joint"), 'name="joint1" type="continuous"' in text
    (4, True)
    """
    robot = robot_of(robot_or_design)
    name = name or robot.name or "ftdesign_robot"
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", name)
    out = ['<?xml version="1.0"?>', f"<robot name={quoteattr(name)}>",
           "  <!-- generated by ftdesign: standard DH, SI units, radians -->"]
    q = getattr(robot_or_design, "q", None)
    if q is not None:
        qs = ", ".join(_num(v) for v in np.asarray(q))
        out.append(f"  <!-- design configuration q (joint1..joint{robot.n}): "
                   f"[{escape(qs)}] -->")
    out.append('  <link name="world"/>')
    out.append('  <link name="link0"/>')
    out.append('  <joint name="base_joint" type="fixed"><parent link="world"/>'
               f'<child link="link0"/>{_origin(robot.base)}</joint>')
    for i, lk in enumerate(robot.links, start=1):
        out.append(f'  <link name="joint{i}_rotor"/>')
        out.append(f'  <link name="link{i}"/>')
        out.append(
            f'  <joint name="joint{i}" type="continuous"><parent link="link{i - 1}"/>'
            f'<child link="joint{i}_rotor"/>'
            f'<origin xyz="0 0 0" rpy="0 0 {_num(lk.offset)}"/><axis xyz="0 0 1"/></joint>')
        out.append(
            f'  <joint name="link{i}_dh" type="fixed"><parent link="joint{i}_rotor"/>'
            f'<child link="link{i}"/><origin xyz="{_num(lk.a)} 0 {_num(lk.d)}" '
            f'rpy="{_num(lk.alpha)} 0 0"/></joint>')
    out.append('  <link name="tool"/>')
    out.append(f'  <joint name="tool_joint" type="fixed"><parent link="link{robot.n}"/>'
               f'<child link="tool"/>{_origin(robot.tool)}</joint>')
    out.append("</robot>")
    return "\n".join(out) + "\n"


def write_urdf(robot_or_design: object, path: str | os.PathLike[str],
               name: str | None = None) -> Path:
    """Write :func:`urdf_string` to ``path`` atomically and return the path."""
    return write_text_atomic(path, urdf_string(robot_or_design, name))
