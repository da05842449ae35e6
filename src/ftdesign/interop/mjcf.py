"""MJCF (MuJoCo XML) in both directions: robots read through pinocchio, designs written.

Reading needs the optional extras ``mjcf`` (package ``mujoco``) and ``urdf`` (package
``pin``); writing needs nothing.

:func:`load_mjcf` reads the model twice, with two independent implementations:

- **MuJoCo** compiles it (defaults, ``<include>``, units, ``autolimits`` are MuJoCo's own
  rules). Its compiled model gives the chain from the world to the end effector, wherever
  its top-level body sits in ``<worldbody>`` (tables and free-floating objects before it
  are not on it), the structure that is refused (free and ball joints on the chain;
  equality constraints and tendons that couple a joint of the chain, that is closed loops
  and coupled joints), the names of the chain joints and their limits (``jnt_range`` where
  ``jnt_limited``). Equality constraints and tendons that couple only joints off the chain
  (a gripper's fingers) are ignored and listed in :attr:`MjcfChain.ignored_constraints`.
- **pinocchio's MJCF loader** builds the kinematic model from a flat copy of the file that
  holds only the top-level body of the arm, with ``<include>`` files expanded and the
  coupling sections left out (:mod:`ftdesign.interop._mjcf_xml`; entity declarations are
  refused there). The chain from the world to the end effector is kept; every other joint
  is locked with ``pinocchio.buildReducedModel``, as for URDF. The Jacobian is pinocchio's
  frame Jacobian in the ``LOCAL_WORLD_ALIGNED`` frame: rows ``[v; omega]`` of the
  end-effector point in world axes, the convention of :mod:`ftdesign.measures`.

pinocchio's loader leaves out the pose of a body that has no joint and hangs directly from
the world (pinocchio 3 and 4): the whole chain then sits in a frame ``T_fix`` away from
MuJoCo's world. ``T_fix`` is measured once, from the end-effector pose of both
implementations at MuJoCo's reference configuration ``qpos0``, and applied to every pose
and Jacobian. Both implementations must then agree at a second configuration, in pose and
Jacobian, to ``ATOL_MJCF_AGREEMENT`` (relative to the size of the chain), or the model is
refused: ftdesign never analyses a model that the two read differently.

Configurations are MuJoCo's ``qpos`` entries of the chain joints, in chain order: radians
for hinge joints (whatever the model's ``<compiler angle>``), metres for slide joints.

Writing (:func:`mjcf_string`, :func:`write_mjcf`, :func:`quaternion_from_rotation`)
lives in :mod:`ftdesign.interop._mjcf_write` and is re-exported here.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..kinematics.chain import check_configurations
from ..tolerances import ATOL_MJCF_AGREEMENT
from ._mjcf_write import mjcf_string, quaternion_from_rotation, write_mjcf
from ._mjcf_xml import arm_only_copy, parse_mjcf
from ._pinocchio_chain import PinocchioFrameChain, frame_values
from .matrix import check_input_file
from .urdf import JOINT_KIND_OF_PINOCCHIO, _captured_stderr, _pinocchio, _urdf_reason

__all__ = [
    "IgnoredConstraint",
    "MjcfChain",
    "load_mjcf",
    "mjcf_string",
    "quaternion_from_rotation",
    "write_mjcf",
]

#: MuJoCo joint types (``mjtJoint``) and what ftdesign calls them.
_MUJOCO_JOINT = {0: "free", 1: "ball", 2: "slide", 3: "hinge"}

#: How many names an error message lists.
_NAMES_LISTED = 8


def _mujoco() -> Any:
    try:
        import mujoco
    except ImportError as exc:
        raise ImportError(
            "loading MJCF files needs mujoco: pip install 'ftdesign[mjcf]'"
        ) from exc
    return mujoco


def _first_line(text: str) -> str:
    lines = [s.strip() for s in str(text).splitlines() if s.strip()]
    return lines[0] if lines else str(text)


@dataclass(frozen=True)
class IgnoredConstraint:
    """An equality constraint or tendon of an MJCF model that couples no joint of the chain.

    Attributes
    ----------
    kind : {"equality", "tendon"}
    type : str
        MuJoCo's type: ``"connect"``, ``"weld"``, ``"joint"``, ``"tendon"``, ``"flex"``, ...
        for an equality; ``"fixed"`` or ``"spatial"`` for a tendon.
    name : str
        MuJoCo name (empty when unnamed).
    joints : tuple of str
        The joints off the chain that it couples (empty when it couples none, such as a
        weld between two bodies with no joint between them).

    Examples
    --------
    >>> IgnoredConstraint("equality", "joint", "fingers", ("finger1", "finger2")).to_dict()
    {'kind': 'equality', 'type': 'joint', 'name': 'fingers', 'joints': ['finger1', 'finger2']}
    """

    kind: str
    type: str
    name: str
    joints: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """``{"kind", "type", "name", "joints"}``, the JSON form."""
        return {"kind": self.kind, "type": self.type, "name": self.name,
                "joints": list(self.joints)}


@dataclass(frozen=True, eq=False)
class MjcfChain(PinocchioFrameChain):
    """The serial chain from an MJCF model's world to one site or body, with pinocchio.

    Build it with :func:`load_mjcf`. Frozen; each evaluation creates its own pinocchio
    ``Data``, so one chain may be shared between threads.

    Attributes
    ----------
    name : str
        Model name (``<mujoco model>``).
    ee_frame : str
        End-effector site or body.
    ee_kind : {"site", "body"}
    joint_names : tuple of str, length n
        MuJoCo joint names (an unnamed joint is called ``<body>_joint<k>``).
    joint_types : tuple of str, length n
        ``"revolute"`` (MuJoCo hinge) or ``"prismatic"`` (slide).
    lower, upper : ndarray, shape (n,)
        Joint limits from MuJoCo's compiled model (``-inf`` / ``inf`` where unlimited).
    reference : ndarray, shape (n,)
        MuJoCo's reference configuration ``qpos0`` of the chain joints (the ``ref``
        attributes).
    source : str
        File the chain came from (empty for MJCF given as text).
    world_from_pinocchio : ndarray, shape (4, 4)
        ``T_fix``: the pose of pinocchio's world frame in MuJoCo's (see the module notes).
    model : pinocchio.Model
        Reduced model holding only the chain joints.
    ignored_constraints : tuple of IgnoredConstraint
        The model's equality constraints and tendons off the chain (a gripper's coupled
        fingers), in MuJoCo's order, equalities first; they do not move the chain and are
        left out of the analysis.
    velocity_limits : None
        MJCF gives joints no velocity limits (MuJoCo limits actuators, not joint speeds):
        always ``None``; velocity measures of an MJCF arm need the limits given.
    """

    name: str
    ee_frame: str
    ee_kind: str
    joint_names: tuple[str, ...]
    joint_types: tuple[str, ...]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    reference: NDArray[np.float64]
    source: str
    world_from_pinocchio: NDArray[np.float64]
    model: Any = field(repr=False)
    _frame_id: int = field(repr=False)
    ignored_constraints: tuple[IgnoredConstraint, ...] = ()
    velocity_limits: None = None

    def ignored_constraints_dict(self) -> list[dict[str, Any]]:
        """:attr:`ignored_constraints` in their JSON form (the ``ignored_constraints`` key of
        the ``robot`` object of ``analyze`` and ``workspace``)."""
        return [c.to_dict() for c in self.ignored_constraints]

    def _evaluate(self, q: ArrayLike, jacobian: bool) -> NDArray[np.float64]:
        """pinocchio's values moved into MuJoCo's world by ``T_fix``."""
        pin = _pinocchio()
        q = check_configurations(q, self)
        out = frame_values(pin, self.model, self._frame_id, q.reshape(-1, self.n), self.n,
                           jacobian)
        T = self.world_from_pinocchio
        for b in range(len(out)):  # one product per configuration, as pinocchio gives them
            if jacobian:
                out[b, :3] = T[:3, :3] @ out[b, :3]
                out[b, 3:] = T[:3, :3] @ out[b, 3:]
            else:
                out[b] = T @ out[b]
        return out.reshape(*q.shape[:-1], *out.shape[1:])


# --- reading ---------------------------------------------------------------------------

def _names(mj: Any, count: int, kind: Any) -> list[str]:
    mujoco = _mujoco()
    out = []
    for i in range(count):
        nm = mujoco.mj_id2name(mj, kind, i)
        if nm:
            out.append(nm)
    return out


def _end_effector(mj: Any, ee: str, label: str) -> tuple[str, int, int]:
    """``(kind, MuJoCo id, body id)`` of the site (preferred) or body called ``ee``."""
    mujoco = _mujoco()
    if isinstance(ee, str) and ee:
        sid = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_SITE, ee)
        if sid >= 0:
            return "site", int(sid), int(mj.site_bodyid[sid])
        bid = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, ee)
        if bid > 0:
            return "body", int(bid), int(bid)
    sites = _names(mj, mj.nsite, mujoco.mjtObj.mjOBJ_SITE)
    bodies = _names(mj, mj.nbody, mujoco.mjtObj.mjOBJ_BODY)[1:]  # not the world
    shown = ", ".join((sites + bodies)[-_NAMES_LISTED:])
    raise ValueError(f"{label}: end effector {ee!r} is neither a site nor a body; sites and "
                     f"bodies include {shown} ({len(sites)} sites, {len(bodies)} bodies)")


def _chain_joints(mj: Any, body: int, ee: str, label: str) -> list[int]:
    """MuJoCo joint ids from the world to ``body``, in chain order; refuses what ftdesign
    cannot analyse."""
    mujoco = _mujoco()
    bodies = []
    b = body
    while b > 0:
        bodies.append(b)
        b = int(mj.body_parentid[b])
    joints: list[int] = []
    for b in reversed(bodies):
        start, count = int(mj.body_jntadr[b]), int(mj.body_jntnum[b])
        joints.extend(range(start, start + count))
    for j in joints:
        kind = _MUJOCO_JOINT.get(int(mj.jnt_type[j]), str(int(mj.jnt_type[j])))
        if kind not in ("hinge", "slide"):
            nm = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, j) or f"#{j}"
            raise ValueError(
                f"{label}: joint {nm!r} on the chain to {ee!r} is a {kind} joint; only hinge "
                f"and slide joints are supported (no floating base or {kind} joint inside "
                f"the chain)")
    if not joints:
        raise ValueError(f"{label}: {ee!r} is fixed to the world; no joint moves it")
    return joints


def _joint_name(mj: Any, j: int) -> str:
    """MuJoCo's name of joint ``j``; an unnamed joint is ``<body>_joint<k>``."""
    mujoco = _mujoco()
    nm = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, j)
    if nm:
        return str(nm)
    b = int(mj.jnt_bodyid[j])
    bname = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_BODY, b) or f"body{b}"
    return f"{bname}_joint{j - int(mj.body_jntadr[b])}"


def _loop_joints(mj: Any, bodies: list[int]) -> set[int]:
    """Joints that a constraint between ``bodies`` holds: those on the paths from each body
    up to their lowest common ancestor (the loop it closes)."""
    paths = []
    for b in bodies:
        path = [b]
        while path[-1] > 0:
            path.append(int(mj.body_parentid[path[-1]]))
        paths.append(path)
    common = set.intersection(*(set(p) for p in paths))
    joints: set[int] = set()
    for path in paths:
        for b in path:
            if b in common:
                break
            start = int(mj.body_jntadr[b])
            joints.update(range(start, start + int(mj.body_jntnum[b])))
    return joints


def _tendon_joints(mj: Any, t: int) -> tuple[str, set[int] | None]:
    """``(type, joints it couples)`` of tendon ``t``; ``None`` for an object ftdesign does
    not know (such a tendon counts as coupling the chain)."""
    mujoco = _mujoco()
    wrap = mujoco.mjtWrap
    joints: set[int] = set()
    bodies: list[int] = []
    start = int(mj.tendon_adr[t])
    for w in range(start, start + int(mj.tendon_num[t])):
        kind, obj = int(mj.wrap_type[w]), int(mj.wrap_objid[w])
        if kind == wrap.mjWRAP_JOINT:
            joints.add(obj)
        elif kind == wrap.mjWRAP_SITE:
            bodies.append(int(mj.site_bodyid[obj]))
        elif kind in (wrap.mjWRAP_SPHERE, wrap.mjWRAP_CYLINDER):
            bodies.append(int(mj.geom_bodyid[obj]))
        elif kind != wrap.mjWRAP_PULLEY:
            return "spatial", None
    if not bodies:
        return "fixed", joints
    return "spatial", joints | _loop_joints(mj, bodies)


def _equality_joints(mj: Any, e: int) -> tuple[str, set[int] | None]:
    """``(type, joints it couples)`` of equality constraint ``e``; ``None`` for a type
    ftdesign does not know (such a constraint counts as coupling the chain)."""
    mujoco = _mujoco()
    eq = mujoco.mjtEq
    kind = int(mj.eq_type[e])
    name = mujoco.mjtEq(kind).name.removeprefix("mjEQ_").lower()
    o1, o2 = int(mj.eq_obj1id[e]), int(mj.eq_obj2id[e])
    if kind in (eq.mjEQ_CONNECT, eq.mjEQ_WELD):
        if int(mj.eq_objtype[e]) == mujoco.mjtObj.mjOBJ_SITE:
            bodies = [int(mj.site_bodyid[o]) for o in (o1, o2) if o >= 0]
        else:
            bodies = [o for o in (o1, o2) if o >= 0]
        if len(bodies) == 1:  # no second body: the first one is held to the world
            bodies.append(0)
        return name, _loop_joints(mj, bodies)
    if kind == eq.mjEQ_JOINT:
        return name, {o for o in (o1, o2) if o >= 0}
    if kind == eq.mjEQ_TENDON:
        joints: set[int] = set()
        for o in (o1, o2):
            if o >= 0:
                coupled = _tendon_joints(mj, o)[1]
                if coupled is None:
                    return name, None
                joints |= coupled
        return name, joints
    return name, None


def _constraints(mj: Any, chain: list[int], ee: str, label: str
                 ) -> tuple[IgnoredConstraint, ...]:
    """The model's equality constraints and tendons off the chain; refuses those on it."""
    mujoco = _mujoco()
    on_chain = set(chain)
    found: dict[str, list[tuple[str, str, set[int] | None]]] = {"equality": [],
                                                                 "tendon": []}
    for e in range(mj.neq):
        nm = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_EQUALITY, e) or ""
        found["equality"].append((nm, *_equality_joints(mj, e)))
    for t in range(mj.ntendon):
        nm = mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_TENDON, t) or ""
        found["tendon"].append((nm, *_tendon_joints(mj, t)))

    def shown(number: int, nm: str, kind: str, joints: set[int] | None) -> str:
        what = f"{kind} {nm!r}" if nm else f"{kind} #{number}"
        if joints is None:
            return f"{what} (of a kind ftdesign does not follow)"
        return what + " on " + ", ".join(repr(_joint_name(mj, j)) for j in sorted(joints)
                                         if j in on_chain)

    for section, why in (("equality", "equality constraint(s) (closed loops or coupled "
                                      "joints)"), ("tendon", "tendon(s)")):
        refused = [(i, nm, kind, joints) for i, (nm, kind, joints)
                   in enumerate(found[section], start=1)
                   if joints is None or joints & on_chain]
        if refused:
            listed = "; ".join(shown(*r) for r in refused[:_NAMES_LISTED])
            more = f"; and {len(refused) - _NAMES_LISTED} more" if len(
                refused) > _NAMES_LISTED else ""
            raise ValueError(f"{label}: the model has {len(refused)} {why} that couple "
                             f"joints of the chain to {ee!r}: {listed}{more}; ftdesign "
                             f"analyses open serial chains of hinge and slide joints only")
    return tuple(IgnoredConstraint(section, kind, nm, tuple(_joint_name(mj, j)
                                                            for j in sorted(joints or ())))
                 for section in ("equality", "tendon") for nm, kind, joints in found[section])


def _mujoco_pose_and_jacobian(mj: Any, kind: str, ident: int, qpos: NDArray[np.float64],
                              dofs: list[int]) -> tuple[NDArray[np.float64],
                                                        NDArray[np.float64]]:
    mujoco = _mujoco()
    data = mujoco.MjData(mj)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(mj, data)
    mujoco.mj_comPos(mj, data)
    jp = np.zeros((3, mj.nv))
    jr = np.zeros((3, mj.nv))
    T = np.eye(4)
    if kind == "site":
        mujoco.mj_jacSite(mj, data, jp, jr, ident)
        T[:3, :3] = data.site_xmat[ident].reshape(3, 3)
        T[:3, 3] = data.site_xpos[ident]
    else:
        mujoco.mj_jacBody(mj, data, jp, jr, ident)
        T[:3, :3] = data.xmat[ident].reshape(3, 3)
        T[:3, 3] = data.xpos[ident]
    return T, np.vstack([jp, jr])[:, dofs]


def _pinocchio_chain(path: str, ee: str, kind: str, count: int, label: str) -> tuple[Any, int]:
    """pinocchio's reduced model of the chain to ``ee`` and the end-effector frame id."""
    pin = _pinocchio()
    with _captured_stderr() as lines:
        try:
            full = pin.buildModelFromMJCF(path)
        except (ValueError, RuntimeError, IndexError, KeyError) as exc:
            failure: Exception | None = exc
        else:
            failure = None
    if failure is not None:
        reason = _urdf_reason(lines) or _first_line(str(failure))
        raise ValueError(f"{label}: pinocchio cannot load this MJCF: {' '.join(reason.split())}")
    ftype = pin.FrameType.OP_FRAME if kind == "site" else pin.FrameType.BODY
    ids = [i for i, f in enumerate(full.frames) if f.name == ee and f.type == ftype]
    if not ids:
        raise ValueError(f"{label}: pinocchio's MJCF loader has no {kind} frame {ee!r}")
    parent = full.frames[ids[0]].parentJoint
    chain = [int(j) for j in full.supports[parent] if int(j) != 0]
    for j in chain:
        jm = full.joints[j]
        short = jm.shortname()
        if short == "JointModelComposite":
            # several MuJoCo joints in one body: pinocchio stacks them in one joint whose
            # components must each be one revolute or prismatic degree of freedom
            if jm.nq != jm.nv:
                raise ValueError(f"{label}: joint {full.names[j]!r} has a component that "
                                 f"is not a hinge or slide joint")
        elif short not in JOINT_KIND_OF_PINOCCHIO or jm.nq != 1:
            raise ValueError(f"{label}: pinocchio reads joint {full.names[j]!r} on the chain "
                             f"to {ee!r} as {short.removeprefix('JointModel')}; only hinge "
                             f"and slide joints are supported")
    lock = [j for j in range(1, full.njoints) if j not in chain]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    if model.nq != count or model.nv != count:
        raise ValueError(f"{label}: pinocchio's MJCF loader finds {model.nv} degrees of "
                         f"freedom on the chain to {ee!r}, MuJoCo {count}; ftdesign cannot "
                         f"read this model reliably")
    fid = [i for i, f in enumerate(model.frames) if f.name == ee and f.type == ftype][0]
    return model, int(fid)


def _agreement_configuration(lower: NDArray[np.float64], upper: NDArray[np.float64],
                             reference: NDArray[np.float64]) -> NDArray[np.float64]:
    """A fixed configuration away from ``reference`` inside the limits (deterministic)."""
    n = len(reference)
    step = 0.37 + 0.11 * np.arange(n)  # distinct per joint, so no symmetry hides an error
    q = reference + step
    finite = np.isfinite(lower) & np.isfinite(upper)
    q[finite] = lower[finite] + (0.3 + 0.4 * ((np.arange(n)[finite] * 0.618) % 1.0)) * (
        upper[finite] - lower[finite])
    return q


def load_mjcf(source: str | os.PathLike[str], ee_frame: str, *, text: bool = False
              ) -> MjcfChain:
    """Load the chain from an MJCF model's world to the site or body ``ee_frame``.

    Parameters
    ----------
    source : path-like or str
        MJCF file, or the MJCF text itself when ``text`` is true (then ``<include>`` and
        asset files are looked up in a temporary folder, so give a file for such models).
    ee_frame : str
        Name of a site or of a body (a site wins over a body of the same name). The
        end-effector point is the site's position or the body frame's origin.
    text : bool
        Treat ``source`` as MJCF text instead of a file name.

    Returns
    -------
    MjcfChain

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        If MuJoCo or pinocchio cannot load the model (the reason is quoted), a file declares
        XML entities, an equality constraint or a tendon couples a joint of the chain (they
        are named; those off the chain are ignored and listed in
        :attr:`MjcfChain.ignored_constraints`), ``ee_frame`` is neither a site nor a body, a
        joint on the chain is a free or ball joint, or the two implementations disagree.
    ImportError
        If mujoco or pinocchio is not installed.

    Examples
    --------
    >>> xml = '''<mujoco model="2r"><worldbody>
    ... <body name="l1"><joint name="j1" axis="0 0 1"/><geom size="0.05"/>
    ...  <body name="l2" pos="1 0 0"><joint name="j2" axis="0 0 1"/><geom size="0.05"/>
    ...   <site name="tip" pos="1 0 0"/></body></body></worldbody></mujoco>'''
    >>> chain = load_mjcf(xml, "tip", text=True)
    >>> chain.joint_names, (chain.jacobian([0.0, 0.0])[:2].round(12) + 0.0).tolist()
    (('j1', 'j2'), [[0.0, 0.0], [2.0, 1.0]])
    """
    if text:
        if not isinstance(source, str):
            raise TypeError(f"MJCF text must be a str, got {type(source).__name__}")
        with tempfile.TemporaryDirectory(prefix="ftdesign-mjcf-") as tmp:
            path = Path(tmp) / "model.xml"
            path.write_text(source)
            chain = _load_mjcf_file(path, ee_frame, "MJCF text")
        return replace(chain, source="")
    path = check_input_file(source)
    return _load_mjcf_file(path, ee_frame, str(path))


def _load_mjcf_file(path: Path, ee_frame: str, label: str) -> MjcfChain:
    mujoco = _mujoco()
    try:
        mj = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as exc:
        raise ValueError(f"{label}: cannot load MJCF: {_first_line(str(exc))}") from None
    root = parse_mjcf(path, label)
    kind, ident, body = _end_effector(mj, ee_frame, label)
    joints = _chain_joints(mj, body, ee_frame, label)
    ignored = _constraints(mj, joints, ee_frame, label)
    names = [_joint_name(mj, j) for j in joints]
    kinds = tuple("revolute" if int(mj.jnt_type[j]) == 3 else "prismatic" for j in joints)
    limited = np.array([bool(mj.jnt_limited[j]) for j in joints])
    rng = np.array([mj.jnt_range[j] for j in joints], dtype=float).reshape(-1, 2)
    lower = np.where(limited, rng[:, 0], -np.inf)
    upper = np.where(limited, rng[:, 1], np.inf)
    qadr = [int(mj.jnt_qposadr[j]) for j in joints]
    dofs = [int(mj.jnt_dofadr[j]) for j in joints]
    reference = np.array(mj.qpos0[qadr], dtype=float)
    bad = np.flatnonzero(lower > upper)
    if bad.size:
        j = int(bad[0])
        raise ValueError(f"{label}: joint {names[j]!r} has lower limit {lower[j]} above its "
                         f"upper limit {upper[j]}")

    with tempfile.TemporaryDirectory(prefix="ftdesign-mjcf-") as tmp:
        flat = Path(tmp) / path.name
        flat.write_text(arm_only_copy(root, path, ee_frame, kind, label), encoding="utf-8")
        model, fid = _pinocchio_chain(str(flat), ee_frame, kind, len(joints), label)
    pin = _pinocchio()
    data = model.createData()

    def pin_pose(q: NDArray[np.float64]) -> NDArray[np.float64]:
        pin.framesForwardKinematics(model, data, q)
        return np.array(data.oMf[fid].homogeneous)

    def mj_qpos(q: NDArray[np.float64]) -> NDArray[np.float64]:
        full = np.array(mj.qpos0, dtype=float)
        full[qadr] = q
        return full

    T0_mj, _ = _mujoco_pose_and_jacobian(mj, kind, ident, mj_qpos(reference), dofs)
    fix = T0_mj @ np.linalg.inv(pin_pose(reference))
    fix[3] = (0.0, 0.0, 0.0, 1.0)
    if np.allclose(fix, np.eye(4), rtol=0.0, atol=1e-15):
        fix = np.eye(4)
    # second, independent configuration: pose and Jacobian of both implementations
    q1 = _agreement_configuration(lower, upper, reference)
    T1_mj, J1_mj = _mujoco_pose_and_jacobian(mj, kind, ident, mj_qpos(q1), dofs)
    T1 = fix @ pin_pose(q1)
    J1 = np.reshape(pin.computeFrameJacobian(model, data, q1, fid,
                                             pin.ReferenceFrame.LOCAL_WORLD_ALIGNED),
                    (6, len(joints)))
    J1 = np.vstack([fix[:3, :3] @ J1[:3], fix[:3, :3] @ J1[3:]])
    scale = max(1.0, float(np.max(np.abs(J1_mj))), float(np.max(np.abs(T1_mj[:3, 3]))))
    gap = max(float(np.max(np.abs(T1 - T1_mj))), float(np.max(np.abs(J1 - J1_mj))))
    if not gap <= ATOL_MJCF_AGREEMENT * scale:
        raise ValueError(
            f"{label}: pinocchio's MJCF loader and MuJoCo disagree on the chain to "
            f"{ee_frame!r} by {gap:.3g} (pose or Jacobian); ftdesign cannot read this model "
            f"reliably (frames, replicated or attached bodies are not read by pinocchio)")
    for arr in (lower, upper, reference, fix):
        arr.setflags(write=False)
    return MjcfChain(
        name=root.get("model", ""), ee_frame=ee_frame, ee_kind=kind,
        joint_names=tuple(names), joint_types=kinds, lower=lower, upper=upper,
        reference=reference, source=str(path), world_from_pinocchio=fix, model=model,
        _frame_id=fid, ignored_constraints=ignored,
    )
