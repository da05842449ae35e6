"""MJCF in and out, checked against MuJoCo itself (``mj_jacSite`` / ``mj_jacBody``).

The test model is written here. It uses what MuJoCo models do and what a hand-written
reader gets wrong: degrees (MuJoCo's default unit), Euler angles, ``xyaxes`` and
``axisangle``, joint ``ref`` values, default classes and ``childclass``, a joint placed
away from its body's origin, an inherited range switched off with ``limited="false"``, two joints in one body, a slide joint, a rotated body without
joints under the world (pinocchio's loader drops its pose; ftdesign corrects it), a finger
branch and a free-floating object off the chain.
"""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.interop import load_mjcf, mjcf_string, quaternion_from_rotation, write_mjcf
from ftdesign.kinematics import DHLink, DHRobot, geometric_jacobian

mujoco = pytest.importorskip("mujoco", reason="needs pip install ftdesign[mjcf]")
pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

#: Agreement required between ftdesign's chain and MuJoCo (the acceptance tolerance).
ATOL = 1e-9

ARM = """<mujoco model="test_arm">
  <compiler autolimits="true"/>
  <default>
    <joint damping="0.1"/>
    <geom size="0.03"/>
    <default class="pitch"><joint axis="0 1 0" range="-120 120"/></default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="pedestal" pos="0.2 -0.1 0.4" euler="10 -20 35">
      <geom type="cylinder" size="0.1 0.2"/>
      <body name="shoulder" pos="0 0 0.1" xyaxes="0 1 0 -1 0 0">
        <joint name="yaw" axis="0 0 1" range="-170 170" ref="15"/>
        <geom type="capsule" fromto="0 0 0 0.4 0 0"/>
        <body name="upper" pos="0.4 0 0" euler="30 10 0" childclass="pitch">
          <joint name="pitch1" pos="0.02 0.01 0"/>
          <geom type="capsule" fromto="0 0 0 0.35 0 0"/>
          <body name="forearm" pos="0.35 0 0" axisangle="0.6 0.8 0 40">
            <joint name="slide" type="slide" axis="1 0 0" range="0 0.15"/>
            <joint name="roll" type="hinge" axis="1 0 0" limited="false"/>
            <geom type="capsule" fromto="0 0 0 0.3 0 0"/>
            <body name="wrist" pos="0.3 0 0" zaxis="0 1 1">
              <joint name="pitch2" class="pitch" ref="-20"/>
              <geom type="sphere"/>
              <site name="tcp" pos="0.08 0.02 -0.01" euler="0 90 0"/>
              <body name="finger" pos="0.05 0 0">
                <joint name="finger_joint" type="slide" axis="0 1 0" range="0 0.04"/>
                <geom type="box" size="0.01 0.01 0.02"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="object" pos="1 1 0.1">
      <freejoint/>
      <geom type="box" size="0.05 0.05 0.05"/>
    </body>
  </worldbody>
</mujoco>
"""

CHAIN = ("yaw", "pitch1", "slide", "roll", "pitch2")


@pytest.fixture(scope="module")
def arm_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("mjcf") / "arm.xml"
    path.write_text(ARM)
    return path


def mujoco_jacobian(path, name, q, chain_joints, kind="site"):
    """MuJoCo's Jacobian of a site or body, rows reordered to [v; omega], columns of the
    chain joints; pose (4, 4). Joints off the chain stay at qpos0."""
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    for nm, value in zip(chain_joints, q, strict=True):
        d.qpos[m.joint(nm).qposadr[0]] = value
    mujoco.mj_forward(m, d)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    T = np.eye(4)
    if kind == "site":
        sid = m.site(name).id
        mujoco.mj_jacSite(m, d, jacp, jacr, sid)
        T[:3, :3], T[:3, 3] = d.site_xmat[sid].reshape(3, 3), d.site_xpos[sid]
    else:
        bid = m.body(name).id
        mujoco.mj_jacBody(m, d, jacp, jacr, bid)
        T[:3, :3], T[:3, 3] = d.xmat[bid].reshape(3, 3), d.xpos[bid]
    cols = [m.joint(nm).dofadr[0] for nm in chain_joints]
    return np.vstack([jacp, jacr])[:, cols], T


def random_configurations(chain, count, seed):
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    return rng.uniform(lo, hi, size=(count, chain.n))


def test_chain_structure_and_limits_follow_mujoco(arm_file):
    chain = load_mjcf(arm_file, "tcp")
    m = mujoco.MjModel.from_xml_path(str(arm_file))
    assert chain.name == "test_arm"
    assert chain.joint_names == CHAIN
    assert chain.joint_types == ("revolute", "revolute", "prismatic", "revolute", "revolute")
    # degrees converted by MuJoCo's rules; slide range in metres (not converted)
    # (roll inherits a range from its childclass but says limited="false")
    np.testing.assert_allclose(chain.lower, [np.deg2rad(-170), np.deg2rad(-120), 0.0, -np.inf,
                                             np.deg2rad(-120)])
    np.testing.assert_allclose(chain.upper, [np.deg2rad(170), np.deg2rad(120), 0.15, np.inf,
                                             np.deg2rad(120)])
    np.testing.assert_allclose(chain.reference, [m.joint(j).qpos0[0] for j in CHAIN])
    np.testing.assert_allclose(chain.reference[[0, 4]], np.deg2rad([15, -20]))
    # the pedestal has no joint: its pose is the correction pinocchio's loader needs
    assert not np.allclose(chain.world_from_pinocchio, np.eye(4))


@pytest.mark.parametrize("ee, kind", [("tcp", "site"), ("wrist", "body"), ("upper", "body")])
def test_jacobian_and_pose_equal_mujoco(arm_file, ee, kind):
    chain = load_mjcf(arm_file, ee)
    assert chain.ee_kind == kind
    joints = chain.joint_names
    qs = np.vstack([chain.reference, random_configurations(chain, 4, seed=3)])
    J = chain.jacobian(qs)
    T = chain.forward_kinematics(qs)
    assert J.shape == (5, 6, chain.n) and T.shape == (5, 4, 4)
    for q, Jq, Tq in zip(qs, J, T, strict=True):
        J_mj, T_mj = mujoco_jacobian(arm_file, ee, q, joints, kind)
        np.testing.assert_allclose(Jq, J_mj, rtol=0, atol=ATOL)
        np.testing.assert_allclose(Tq, T_mj, rtol=0, atol=ATOL)


def test_jacobian_is_the_derivative_of_the_pose(arm_file):
    """Finite differences of the end-effector position give the v rows."""
    chain = load_mjcf(arm_file, "tcp")
    q = random_configurations(chain, 1, seed=5)[0]
    h = 1e-6
    fd = np.stack([(chain.forward_kinematics(q + h * e)[:3, 3]
                    - chain.forward_kinematics(q - h * e)[:3, 3]) / (2 * h)
                   for e in np.eye(chain.n)], axis=-1)
    np.testing.assert_allclose(chain.jacobian(q)[:3], fd, atol=1e-7)


def test_mjcf_text_and_analysis(arm_file):
    from ftdesign.analysis import analyze_configurations

    chain = load_mjcf(ARM, "tcp", text=True)
    assert chain.source == ""
    q = random_configurations(chain, 8, seed=1)
    np.testing.assert_allclose(chain.jacobian(q), load_mjcf(arm_file, "tcp").jacobian(q),
                               atol=1e-14)
    a = analyze_configurations(chain, q, task="position")
    assert np.all(a.analysis.fault_tolerance <= a.analysis.bound + 1e-12)


# --- refusals: one line each ---------------------------------------------------------------

def _refused(xml, ee, match, tmp_path):
    path = tmp_path / "bad.xml"
    path.write_text(xml)
    with pytest.raises(ValueError, match=match) as info:
        load_mjcf(path, ee)
    assert "\n" not in str(info.value)


TWO_LINK = """<mujoco model="two"><worldbody>
  <body name="a"><joint name="ja" axis="0 0 1"/><geom size="0.05"/>
    <body name="b" pos="1 0 0"><joint name="jb" axis="0 0 1"/><geom size="0.05"/>
      <site name="tip" pos="1 0 0"/></body></body>
  <body name="c" pos="0 2 0"><joint name="jc" axis="0 0 1"/><geom size="0.05"/>
    <site name="c_tip" pos="1 0 0"/></body>
</worldbody>%s</mujoco>"""


def test_refuses_equality_constraints(tmp_path):
    extra = '<equality><connect body1="b" body2="c" anchor="1 0 0"/></equality>'
    _refused(TWO_LINK % extra, "tip", r"1 equality constraint\(s\) \(closed loops", tmp_path)


def test_refuses_tendons(tmp_path):
    extra = ('<tendon><fixed name="t"><joint joint="ja" coef="1"/><joint joint="jb" '
             'coef="-1"/></fixed></tendon>')
    _refused(TWO_LINK % extra, "tip", r"1 tendon\(s\)", tmp_path)


@pytest.mark.parametrize("first, second, kind", [
    ("<freejoint/>", '<joint axis="0 0 1"/>', "free"),  # a floating base
    ('<joint axis="0 0 1"/>', '<joint type="ball"/>', "ball"),
])
def test_refuses_free_and_ball_joints_on_the_chain(tmp_path, first, second, kind):
    xml = f"""<mujoco model="m"><worldbody><body name="a">{first}
      <geom size="0.05"/><body name="b" pos="1 0 0">{second}<geom size="0.05"/>
      <site name="tip" pos="1 0 0"/></body></body></worldbody></mujoco>"""
    _refused(xml, "tip", f"is a {kind} joint; only hinge and slide", tmp_path)


def test_refuses_a_model_that_pinocchio_reads_differently(tmp_path):
    """pinocchio 3-4 does not normalize an ``axisangle`` axis (MuJoCo does): the two
    readings disagree, and the model is refused rather than analysed wrongly."""
    xml = """<mujoco model="m"><worldbody><body name="a"><joint axis="0 0 1"/>
      <geom size="0.05"/><body name="b" pos="1 0 0" axisangle="1 1 0 40">
      <joint axis="0 0 1"/><geom size="0.05"/><site name="tip" pos="1 0 0"/></body></body>
      </worldbody></mujoco>"""
    _refused(xml, "tip", "pinocchio's MJCF loader and MuJoCo disagree on the chain to 'tip'",
             tmp_path)


def test_refuses_unknown_end_effector_and_fixed_one(tmp_path):
    _refused(TWO_LINK % "", "nope", r"'nope' is neither a site nor a body; sites and "
             r"bodies include .*c_tip", tmp_path)
    xml = """<mujoco model="m"><worldbody><body name="a"><geom size="0.05"/>
      <site name="tip"/></body></worldbody></mujoco>"""
    _refused(xml, "tip", "is fixed to the world; no joint moves it", tmp_path)


def test_refuses_broken_xml_with_mujocos_reason(tmp_path):
    _refused("<mujoco><worldbody><body></worldbody></mujoco>", "x", "cannot load MJCF: ",
             tmp_path)
    with pytest.raises(FileNotFoundError):
        load_mjcf(tmp_path / "missing.xml", "tip")


# --- writing -------------------------------------------------------------------------------

def random_robot(n, seed):
    rng = np.random.default_rng(seed)
    links = tuple(DHLink(a=float(rng.uniform(-1, 1)), alpha=float(rng.uniform(-np.pi, np.pi)),
                         d=float(rng.uniform(-1, 1)), offset=float(rng.uniform(-np.pi, np.pi)))
                  for _ in range(n))

    def pose():
        A = rng.normal(size=(3, 3))
        Q, R = np.linalg.qr(A)
        Q *= np.sign(np.diag(R))
        if np.linalg.det(Q) < 0:
            Q[:, 0] *= -1
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = Q, rng.normal(size=3)
        return T

    return DHRobot(links, base=pose(), tool=pose(), name="random arm")


def test_written_robot_has_the_dh_jacobian_in_mujoco(tmp_path):
    robot = random_robot(5, seed=7)
    path = write_mjcf(robot, tmp_path / "robot.xml")
    rng = np.random.default_rng(2)
    for q in rng.uniform(-np.pi, np.pi, size=(3, robot.n)):
        J_mj, T_mj = mujoco_jacobian(path, "tool", q, [f"joint{i}" for i in range(1, 6)])
        np.testing.assert_allclose(J_mj, geometric_jacobian(robot, q), rtol=0, atol=ATOL)
    assert 'model="random_arm"' in path.read_text()


@pytest.mark.parametrize("kind", ["planar", "positioning", "spatial"])
def test_written_design_reproduces_the_designed_jacobian(tmp_path, kind):
    """``design --mjcf``: MuJoCo loads the file; at the keyframe ``design`` (the design
    configuration q) the site ``tool`` has the designed Jacobian in the task rows."""
    import ftdesign as ft
    from ftdesign.realize import realize

    p = {"planar": [0.1, 0.2, 0.3], "positioning": [0.1, 0.2, 0.3, 0.4],
         "spatial": [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35]}[kind]
    if kind == "spatial":
        J = ft.optimal_revolute_jacobian(p, seed=0).jacobian
    else:
        J = ft.isotropic_jacobian(2 if kind == "planar" else 3, p)
    design = realize(kind, J)
    path = write_mjcf(design, tmp_path / "design.xml")
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("design").id)
    np.testing.assert_allclose(d.qpos, design.q, rtol=0, atol=0)
    mujoco.mj_forward(m, d)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, m.site("tool").id)
    J_mj = np.vstack([jacp, jacr])
    np.testing.assert_allclose(J_mj[list(design.task_rows)], design.jacobian, rtol=0, atol=ATOL)
    np.testing.assert_allclose(J_mj, design.full_jacobian, rtol=0, atol=ATOL)
    # and back in through pinocchio
    chain = load_mjcf(path, "tool")
    np.testing.assert_allclose(chain.jacobian(design.q), design.full_jacobian, atol=ATOL)


def test_quaternion_from_rotation_matches_mujoco():
    rng = np.random.default_rng(0)
    for _ in range(50):
        v = rng.normal(size=4)
        v /= np.linalg.norm(v)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, v)
        q = quaternion_from_rotation(R.reshape(3, 3))
        np.testing.assert_allclose(q, v if v[0] >= 0 else -v, atol=1e-12)
    with pytest.raises(ValueError, match=r"R must have shape \(3, 3\)"):
        quaternion_from_rotation(np.eye(4))


def test_mjcf_string_refuses_other_objects():
    with pytest.raises(TypeError, match="expected a DHRobot or a RobotDesign"):
        mjcf_string("robot")
