"""One way in: a checked :class:`~ftdesign.arm.Arm` from any robot input of the command line.

The robot options (``--links``, ``--dh``, ``--urdf`` / ``--mjcf`` / ``--xacro`` with ``--ee``
and ``--xacro-arg``, ``--design``) are gathered in a :class:`RobotInput`;
:func:`load_arm` reads the one given, converts the joint limits from the user's units
(degrees for revolute joints, metres for prismatic ones) and builds the arm with
:func:`~ftdesign.arm.arm_from_links` or :func:`~ftdesign.arm.arm_from_chain`. A design
document is checked by :func:`check_design_document` on every route: its DH table, link
lengths, Jacobian and ``q`` must agree. Messages name the option as typed, number joints
from 1 and echo the values in the user's units.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..arm import Arm, ArmSource, arm_from_chain, arm_from_links, limits_to_user
from ..checks import JointLimitsError, check_probabilities, short_repr
from ..kinematics.task import TaskSpace, robot_task, task_space

__all__ = [
    "ROBOT_OPTIONS",
    "RobotInput",
    "check_design_document",
    "check_user_limits",
    "limits_from_user",
    "limits_to_user",
    "load_arm",
]

#: Every robot option, in the order messages list them.
ROBOT_OPTIONS = ("--links", "--dh", "--urdf", "--mjcf", "--xacro", "--design")

#: How each robot option is written in a "give one ..." message.
_USAGE = {"--links": "--links L1 .. Ln", "--dh": "--dh FILE", "--urdf": "--urdf",
          "--mjcf": "--mjcf", "--xacro": "--xacro FILE --ee FRAME", "--design": "--design FILE"}

_FILES = ("--urdf", "--mjcf", "--xacro")


@dataclass(frozen=True)
class RobotInput:
    """The robot options of a command, as the user gave them (None where not given).

    Attributes
    ----------
    links : tuple of float or None
        ``--links L1 ... Ln`` (metres).
    dh, urdf, mjcf, xacro, design : str or None
        The files of ``--dh``, ``--urdf``, ``--mjcf``, ``--xacro``, ``--design``.
    xacro_args : tuple of str
        ``--xacro-arg NAME:=VALUE``, repeated.
    ee : str or None
        ``--ee FRAME`` of a robot file.

    Examples
    --------
    >>> RobotInput(urdf="arm.urdf", ee="tool").given()
    ['--urdf']
    """

    links: tuple[float, ...] | None = None
    dh: str | None = None
    urdf: str | None = None
    mjcf: str | None = None
    xacro: str | None = None
    xacro_args: tuple[str, ...] = ()
    ee: str | None = None
    design: str | None = None

    def given(self) -> list[str]:
        """The robot options given, in the order of :data:`ROBOT_OPTIONS`."""
        values = {"--links": self.links, "--dh": self.dh, "--urdf": self.urdf,
                  "--mjcf": self.mjcf, "--xacro": self.xacro, "--design": self.design}
        return [o for o in ROBOT_OPTIONS if values[o] is not None]


def load_arm(
    robot: RobotInput,
    *,
    allowed: Sequence[str] = ROBOT_OPTIONS,
    noun: str = "arm",
    task: str | TaskSpace | None = "position",
    joint_limits: Sequence[float] | None = None,
    artificial_limits: Sequence[float] | None = None,
    probabilities: Sequence[float] | None = None,
    planar_chain: bool = False,
    length_scale: float = 1.0,
) -> Arm:
    """The checked arm of the one robot option given.

    Parameters
    ----------
    robot : RobotInput
        The robot options as given.
    allowed : sequence of str
        The robot options the command has (a subset of :data:`ROBOT_OPTIONS`).
    noun : str
        What the command calls the robot in messages (``"arm"``, ``"robot"``).
    task : str or TaskSpace or None
        The task rows of a spatial arm (a planar arm's task is ``x, y``). None: the task a
        design document's robot is designed for (:func:`~ftdesign.kinematics.task.robot_task`:
        planar, position or full), ``"full"`` for a robot file.
    joint_limits, artificial_limits : sequence of float, optional
        ``--joint-limits`` (C) and ``--artificial-limits`` (A): ``LO HI`` per joint in
        degrees for a revolute joint, metres for a prismatic one. Default: the file's
        limits (unlimited for ``--links`` and designs), and A = C.
    probabilities : sequence of float, optional
        ``--probabilities``; default the design document's, else equal.
    planar_chain : bool
        Give a planar arm (``--links``, a planar design) as a chain too: standard DH links
        ``(a = L_i, alpha = 0, d = 0)`` with the planar task ``x, y``, for the commands that
        work on chains (``analyze``).
    length_scale : float
        The characteristic length of the task chosen when ``task`` is None, metres.

    Returns
    -------
    Arm

    Raises
    ------
    ValueError
        One line naming the option as typed (joints from 1, values in the user's units).
    FileNotFoundError
        If a file does not exist.

    Examples
    --------
    >>> arm = load_arm(RobotInput(links=(1.0, 1.0, 1.0)), joint_limits=[-90, 90] * 3)
    >>> arm.kind, np.degrees(arm.physical_limits[0]).tolist(), arm.source.to_dict()
    ('planar', [-90.0, 90.0], {'links': [1.0, 1.0, 1.0]})
    >>> load_arm(RobotInput(links=(1.0, 1.0, 1.0)), joint_limits=[90, -90] + [-90, 90] * 2)
    Traceback (most recent call last):
    ...
    ValueError: --joint-limits of joint 1 must have LO <= HI, got 90 -90 (deg)
    >>> arm = load_arm(RobotInput(links=(1.0, 1.0, 1.0)), task=None, planar_chain=True)
    >>> arm.kind, arm.task.name, arm.chain.jacobian([0.0, 0.0, 0.0])[:2].tolist()
    ('spatial', 'planar', [[0.0, 0.0, 0.0], [3.0, 2.0, 1.0]])
    """
    option = _one_option(robot, allowed, noun)
    doc_probabilities = None
    design_kind = None
    if option == "--links":
        links = tuple(robot.links or ())
        source = ArmSource("links", links=links)
        types: tuple[str, ...] = ("revolute",) * len(links)
        chain = None
    elif option == "--design":
        design_kind, lengths, chain, doc_probabilities = _read_design(robot.design)
        source = ArmSource("design", path=robot.design)
        if design_kind == "planar":
            links = tuple(float(v) for v in lengths)
            types = ("revolute",) * len(links)
        else:
            types = tuple(chain.joint_types)
    else:
        chain = _read_chain(option, robot)
        source = ArmSource(option.removeprefix("--"), path=_path_of(option, robot),
                           ee=robot.ee, xacro_args=_xacro_pairs(robot))
        types = tuple(chain.joint_types)
    n = len(types)
    C = limits_from_user(joint_limits, types, "--joint-limits")
    A = limits_from_user(artificial_limits, types, "--artificial-limits")
    p = doc_probabilities
    if probabilities is not None:
        p = _user_probabilities(probabilities, n, chain)
    try:
        if chain is None:
            if len(links) == 0 or not all(math.isfinite(v) and v >= 0 for v in links) \
                    or not sum(links) > 0:
                raise ValueError(f"--links must be finite, non-negative and not all zero, "
                                 f"got {' '.join(f'{v:g}' for v in links)}")
            if not planar_chain:
                return arm_from_links(links, physical_limits=C, artificial_limits=A,
                                      probabilities=p, source=source)
            chain, design_kind = _planar_dh_chain(links), "planar"
        if task is None:
            name = robot_task(design_kind).name if design_kind is not None else "full"
            task = task_space(name, length_scale)
        return arm_from_chain(chain, task=task, physical_limits=C, artificial_limits=A,
                              probabilities=p, source=source)
    except JointLimitsError as exc:
        raise ValueError(_limits_message(exc, types, joint_limits, artificial_limits, C, chain)
                         ) from None


def _planar_dh_chain(links: Sequence[float]) -> Any:
    """A planar nR arm as a standard-DH chain: ``a = L_i``, ``alpha = d = 0``, unlimited."""
    from ..kinematics import DHLink, DHRobot
    from .dh import dh_chain

    return dh_chain(DHRobot(tuple(DHLink(float(v), 0.0, 0.0) for v in links),
                            name=f"planar {len(links)}R"))


def limits_from_user(values: Sequence[float] | None, joint_types: Sequence[str], option: str
                     ) -> NDArray[np.float64] | None:
    """Joint limits typed as ``LO1 HI1 ... LOn HIn`` in the user's units, in radians and
    metres (degrees are converted for revolute joints; prismatic ones are metres already).

    Parameters
    ----------
    values : sequence of float or None
        Two values per joint, as typed.
    joint_types : sequence of str
        ``"revolute"`` or ``"prismatic"`` per joint.
    option : str
        The option as typed, for the message.

    Returns
    -------
    ndarray, shape (n, 2), or None
        None when ``values`` is None.

    Examples
    --------
    >>> limits_from_user([-90, 90, -0.1, 0.1], ("revolute", "prismatic"), "--joint-limits")
    array([[-1.57079633,  1.57079633],
           [-0.1       ,  0.1       ]])
    """
    if values is None:
        return None
    v = np.asarray(values, dtype=float).reshape(-1)
    n = len(joint_types)
    if v.size != 2 * n:
        raise ValueError(f"{option} needs 2 values per joint ({2 * n} for {n} joints: LO HI "
                         f"each, {_unit_words(joint_types)}), got {v.size}")
    out = v.reshape(n, 2).copy()
    revolute = np.array([t == "revolute" for t in joint_types])
    out[revolute] = np.radians(out[revolute])
    return out


def check_user_limits(values: Sequence[float] | None, joint_types: Sequence[str],
                      option: str = "--joint-limits") -> NDArray[np.float64] | None:
    """Joint limits typed in the user's units, checked and converted (radians, metres).

    :func:`limits_from_user`, then :func:`~ftdesign.checks.check_joint_limits`, whose
    refusal is said again with ``option``, the joint numbered from 1 and the typed values.

    Examples
    --------
    >>> check_user_limits([0, 90, 90, -90], ("revolute",) * 2)
    Traceback (most recent call last):
    ...
    ValueError: --joint-limits of joint 2 must have LO <= HI, got 90 -90 (deg)
    """
    from ..checks import check_joint_limits

    out = limits_from_user(values, joint_types, option)
    if out is None:
        return None
    try:
        return check_joint_limits(out, len(joint_types), option)
    except JointLimitsError as exc:
        exc.name = "physical_limits"
        raise ValueError(_limits_message(exc, tuple(joint_types), values, None, None, None)
                         ) from None


def check_design_document(doc: Any, label: str = "the design document") -> Any:
    """The :class:`~ftdesign.realize.RobotDesign` of a ``ftdesign design --json`` document,
    after checking its parts against each other.

    The DH table, evaluated at the document's ``q``, must reproduce its Jacobian, and a
    planar document's ``link_lengths`` must be the lengths of that Jacobian; an edited
    document is refused with what disagrees.

    Parameters
    ----------
    doc : object
        The decoded JSON document.
    label : str
        How messages name the document (``"--design d.json"``).

    Returns
    -------
    RobotDesign

    Raises
    ------
    ValueError
        If a part is missing or malformed, or two parts disagree.

    Examples
    --------
    >>> from ftdesign import isotropic_jacobian
    >>> from ftdesign.realize import realize_planar
    >>> doc = realize_planar(isotropic_jacobian(2, [1, 1, 1])).to_dict()
    >>> check_design_document(doc).n
    3
    >>> doc["dh"][0]["a"] *= 2
    >>> check_design_document(doc, "d.json")
    Traceback (most recent call last):
    ...
    ValueError: d.json: the document's DH table and its Jacobian disagree by 1.2; was it edited?
    """
    from ..checks import check_jacobian
    from ..kinematics import DHLink, DHRobot, geometric_jacobian
    from ..kinematics.task import check_robot_kind
    from ..realize import RobotDesign, planar_link_lengths
    from ..tolerances import ATOL_REALIZATION

    if not isinstance(doc, Mapping) or "robot" not in doc or "dh" not in doc:
        raise ValueError(f"{label}: expected the JSON document of 'ftdesign design' (with "
                         "'robot' and 'dh')")
    missing = [k for k in ("jacobian", "q") if k not in doc]
    if missing:
        raise ValueError(f"{label}: the design document has no {' and no '.join(missing)}")
    try:
        kind = check_robot_kind(doc["robot"], "the document's robot")
        if not isinstance(doc["dh"], list) or not doc["dh"]:
            raise ValueError("the document's DH table must be a non-empty list of links")
        robot = DHRobot(tuple(DHLink.from_dict(lk) for lk in doc["dh"]), base=doc.get("base"),
                        tool=doc.get("tool"), name=doc.get("name", ""))
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{label}: {exc}") from None
    n, rows = robot.n, robot_task(kind).rows
    J = _document_array(doc["jacobian"], label, "jacobian")
    if J.shape != (len(rows), n):
        raise ValueError(f"{label}: the document's Jacobian has shape {J.shape} but its DH "
                         f"table has {n} joints ({len(rows)} x {n} for a {kind} robot); was "
                         f"it edited?")
    check_jacobian(J, "the document's Jacobian", redundant=False, batched=False)
    q = _document_array(doc["q"], label, "q")
    if q.shape != (n,):
        raise ValueError(f"{label}: the document's q has {q.size} values but its DH table "
                         f"has {n} joints; was it edited?")
    scale = float(np.max(np.abs(J)))
    err = float(np.max(np.abs(geometric_jacobian(robot, q)[list(rows)] - J)))
    if not err <= ATOL_REALIZATION * scale:
        raise ValueError(f"{label}: the document's DH table and its Jacobian disagree by "
                         f"{err:.2g}; was it edited?")
    if kind == "planar":
        if "link_lengths" not in doc:
            raise ValueError(f"{label}: a planar design needs 'link_lengths'")
        lengths = _document_array(doc["link_lengths"], label, "link_lengths")
        want = planar_link_lengths(J)
        if lengths.shape != want.shape:
            raise ValueError(f"{label}: the document's link_lengths has {lengths.size} values "
                             f"but its Jacobian has {n} columns; was it edited?")
        diff = float(np.max(np.abs(lengths - want)))
        if not diff <= ATOL_REALIZATION * float(np.max(want)):
            raise ValueError(f"{label}: the document's link_lengths and its Jacobian disagree "
                             f"by {diff:.2g}; was it edited?")
    if doc.get("probabilities") is not None:
        check_probabilities(_document_array(doc["probabilities"], label, "probabilities"), n,
                            f"{label}: the document's probabilities")
    return RobotDesign.from_dict(doc)


# --------------------------------------------------------------------------- helpers


def _one_option(robot: RobotInput, allowed: Sequence[str], noun: str) -> str:
    given = robot.given()
    usage = ", ".join(_USAGE[o] for o in allowed if o not in _FILES)
    files = [o for o in allowed if o in _FILES]
    if files:
        usage += (", " if usage else "") + f"{', '.join(files)} FILE --ee FRAME"
    not_here = [o for o in given if o not in allowed]
    if not_here:
        raise ValueError(f"{not_here[0]} is not a robot input of this command; give one "
                         f"{noun}: {usage}")
    if len(given) != 1:
        raise ValueError(f"give one {noun}: {usage}"
                         + (f" (got {', '.join(given)})" if given else ""))
    option = given[0]
    if option in _FILES:
        if not robot.ee:
            what = ("SITE_OR_BODY (an MJCF site or body)" if option == "--mjcf"
                    else "FRAME (the end-effector frame)")
            raise ValueError(f"{option} needs --ee {what}")
    elif robot.ee is not None:
        tail = "; a DH table ends at its tool frame" if option == "--dh" else ""
        raise ValueError(f"--ee goes with --urdf, --mjcf or --xacro{tail}")
    if robot.xacro_args and option != "--xacro":
        raise ValueError("--xacro-arg goes with --xacro FILE")
    return option


def _path_of(option: str, robot: RobotInput) -> str | None:
    return {"--dh": robot.dh, "--urdf": robot.urdf, "--mjcf": robot.mjcf,
            "--xacro": robot.xacro, "--design": robot.design}.get(option)


def _xacro_pairs(robot: RobotInput) -> tuple[tuple[str, str], ...]:
    if robot.xacro is None:
        return ()
    from .xacro import parse_xacro_args

    return tuple(parse_xacro_args(list(robot.xacro_args)).items())


def _read_chain(option: str, robot: RobotInput) -> Any:
    if option == "--dh":
        from .dh import load_dh

        return load_dh(robot.dh)
    if option == "--urdf":
        from .urdf import load_urdf

        return load_urdf(robot.urdf, robot.ee)
    if option == "--mjcf":
        from .mjcf import load_mjcf

        return load_mjcf(robot.mjcf, robot.ee)
    from .xacro import load_xacro

    return load_xacro(robot.xacro, robot.ee, list(robot.xacro_args))


def _read_design(path: str | None) -> tuple[str, Any, Any, Any]:
    """kind, link lengths (planar), chain (otherwise) and probabilities of a design file."""
    import json

    from .dh import dh_chain
    from .matrix import check_input_file

    label = f"--design {path}"
    p = check_input_file(str(path))
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{label}: not a JSON document ({exc})") from None
    except RecursionError:
        raise ValueError(f"{label}: JSON nested too deeply to be a design") from None
    design = check_design_document(doc, label)
    probs = doc.get("probabilities")
    probs = None if probs is None else np.asarray(probs, dtype=float)
    if design.kind == "planar":
        return "planar", design.link_lengths, None, probs
    return design.kind, None, dh_chain(design.robot), probs


def _document_array(value: Any, label: str, key: str) -> NDArray[np.float64]:
    if isinstance(value, bool) or (isinstance(value, list) and _has_bool(value)):
        raise ValueError(f"{label}: the document's {key} must hold numbers, got true/false")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{label}: the document's {key} must be numbers, got "
                         f"{short_repr(value)}; was it edited?") from None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{label}: the document's {key} must be finite, got "
                         f"{short_repr(value)}; was it edited?")
    return arr


def _has_bool(items: list) -> bool:
    return any(isinstance(v, bool) or (isinstance(v, list) and _has_bool(v)) for v in items)


def _user_probabilities(values: Sequence[float], n: int, chain: Any) -> NDArray[np.float64]:
    if len(values) != n:
        what = f"the {n} joints" if chain is None else \
            f"the {n} joints of {chain.name or 'the robot'}"
        raise ValueError(f"--probabilities needs one value per joint ({what}), got "
                         f"{len(values)}")
    return check_probabilities(values, n, "--probabilities")


def _unit_words(joint_types: Sequence[str]) -> str:
    kinds = set(joint_types)
    if kinds == {"revolute"}:
        return "in degrees"
    if kinds == {"prismatic"}:
        return "in metres"
    return "degrees for revolute joints, metres for prismatic ones"


def _fmt(v: float) -> str:
    return f"{v:g}"


def _limits_message(exc: JointLimitsError, types: tuple[str, ...],
                    joint_limits: Sequence[float] | None,
                    artificial_limits: Sequence[float] | None,
                    C: NDArray[np.float64] | None, chain: Any) -> str:
    """``exc`` said again with the option, the joint numbered from 1 and the user's units."""
    j = exc.joint if exc.joint is not None else 0
    unit = "deg" if types[j] == "revolute" else "m"
    if exc.name == "physical_limits" and joint_limits is None:
        # the file's own limits (a loader checks them; kept for completeness)
        return f"the limits of joint {j + 1} in the robot file are invalid: {exc}"
    option = "--joint-limits" if exc.name == "physical_limits" else "--artificial-limits"
    typed = joint_limits if exc.name == "physical_limits" else artificial_limits
    lo, hi = (float(x) for x in np.asarray(typed, dtype=float).reshape(-1, 2)[j])
    if math.isnan(lo) or math.isnan(hi):
        return f"{option} of joint {j + 1} must be numbers, got {_fmt(lo)} {_fmt(hi)}"
    if lo > hi:
        return f"{option} of joint {j + 1} must have LO <= HI, got {_fmt(lo)} {_fmt(hi)} ({unit})"
    if C is not None:
        c_lo, c_hi = (float(x) for x in np.asarray(joint_limits, dtype=float).reshape(-1, 2)[j])
        where = f"--joint-limits {_fmt(c_lo)} {_fmt(c_hi)}"
    else:
        c = limits_to_user(np.stack([np.asarray(chain.lower, float),
                                     np.asarray(chain.upper, float)], axis=-1), types)[j]
        where = f"its limits [{_fmt(c[0])}, {_fmt(c[1])}] in the robot file"
    return (f"--artificial-limits of joint {j + 1} must lie inside {where} ({unit}), got "
            f"{_fmt(lo)} {_fmt(hi)}")
