"""URDF chains through pinocchio (ftdesign.interop.urdf).

Layers: closed form (planar 3R), finite differences of the forward kinematics, URDFs built
by the test from DH robots (Jacobians equal to the DH path to 1e-9), and independent
oracles for a real arm: a direct pinocchio computation on example-robot-data's Franka
Panda, and roboticstoolbox-python's modified-DH Panda. Every loading error is checked.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from ftdesign.analysis import analyze_configurations, sample_configurations
from ftdesign.interop import load_urdf
from ftdesign.interop.examples import EXAMPLE_ROBOTS
from ftdesign.kinematics import DHLink, DHRobot, forward_kinematics, geometric_jacobian
from tests._extras import example_urdf

pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

#: The issue's acceptance tolerance between the URDF and DH paths.
ATOL_URDF_DH = 1e-9
#: Central differences with step 1e-6 on metre-size robots.
ATOL_FD = 1e-7
#: Two double-precision implementations of the same quantity.
ATOL_ORACLE = 1e-11


def _origin(T: np.ndarray) -> str:
    rpy = Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
    return (f'<origin xyz="{T[0, 3]:.17g} {T[1, 3]:.17g} {T[2, 3]:.17g}" '
            f'rpy="{rpy[0]:.17g} {rpy[1]:.17g} {rpy[2]:.17g}"/>')


def urdf_from_dh(robot: DHRobot, limits: tuple[float, float] | None = None,
                 continuous: bool = False) -> str:
    """A URDF of a standard-DH robot, written here independently of ftdesign.interop.urdf_string.

    Joint i turns about z of frame i-1; the fixed transform Tz(d) Tx(a) Rx(alpha) follows.
    """
    kind = "continuous" if continuous else "revolute"
    lim = "" if continuous else (
        f'<limit lower="{limits[0]}" upper="{limits[1]}" effort="1" velocity="1"/>'
        if limits else '<limit lower="-3.2" upper="3.2" effort="1" velocity="1"/>')
    out = [f'<robot name="{robot.name or "dh"}">', '<link name="world"/>', '<link name="f0"/>',
           f'<joint name="base" type="fixed"><parent link="world"/><child link="f0"/>'
           f'{_origin(robot.base)}</joint>']
    for i, lk in enumerate(robot.links, start=1):
        out += [f'<link name="r{i}"/>', f'<link name="f{i}"/>',
                f'<joint name="j{i}" type="{kind}"><parent link="f{i - 1}"/>'
                f'<child link="r{i}"/><origin xyz="0 0 0" rpy="0 0 {lk.offset:.17g}"/>'
                f'<axis xyz="0 0 1"/>{lim}</joint>',
                f'<joint name="dh{i}" type="fixed"><parent link="r{i}"/><child link="f{i}"/>'
                f'<origin xyz="{lk.a:.17g} 0 {lk.d:.17g}" rpy="{lk.alpha:.17g} 0 0"/></joint>']
    out += ['<link name="tool"/>',
            f'<joint name="tool" type="fixed"><parent link="f{robot.n}"/><child link="tool"/>'
            f'{_origin(robot.tool)}</joint>', "</robot>"]
    return "\n".join(out)


def random_transform(rng: np.random.Generator) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.random(random_state=rng).as_matrix()
    T[:3, 3] = rng.normal(size=3)
    return T


def random_dh(rng: np.random.Generator, n: int) -> DHRobot:
    links = tuple(DHLink(*rng.uniform(-1, 1, 2) * (1.0, np.pi), rng.uniform(-1, 1),
                         rng.uniform(-np.pi, np.pi)) for _ in range(n))
    return DHRobot(links, random_transform(rng), random_transform(rng), name="random")


PLANAR_3R = DHRobot((DHLink(0.3, 0.0, 0.0), DHLink(0.3, 0.0, 0.0), DHLink(0.4, 0.0, 0.0)),
                    name="planar3r")


def planar_jacobian(lengths, q):
    """Closed-form planar positioning Jacobian: column i is z x (p_e - p_i)."""
    th = np.cumsum(q)
    x = np.cumsum((lengths * np.cos(th))[::-1])[::-1]
    y = np.cumsum((lengths * np.sin(th))[::-1])[::-1]
    return np.array([-y, x])


# ------------------------------------------------------------------ closed form and FD


def test_planar_3r_closed_form():
    chain = load_urdf(urdf_from_dh(PLANAR_3R), "tool", text=True)
    q = np.array([0.3, -0.7, 1.1])
    J = chain.jacobian(q)
    assert J.shape == (6, 3)
    assert_allclose(J[:2], planar_jacobian(np.array([0.3, 0.3, 0.4]), q), atol=1e-14)
    assert_allclose(J[2:5], 0.0, atol=1e-14)
    assert_allclose(J[5], 1.0, atol=1e-14)
    assert chain.joint_names == ("j1", "j2", "j3")
    assert chain.joint_types == ("revolute",) * 3


def _fd_jacobian(chain, q, h=1e-6):
    cols = []
    for k in range(chain.n):
        e = np.zeros(chain.n)
        e[k] = h
        Tp, Tm = chain.forward_kinematics(q + e), chain.forward_kinematics(q - e)
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        w = Rotation.from_matrix(Tp[:3, :3] @ Tm[:3, :3].T).as_rotvec() / (2 * h)
        cols.append(np.concatenate([v, w]))
    return np.array(cols).T


@pytest.mark.parametrize("name", sorted(EXAMPLE_ROBOTS))
def test_finite_differences_real_arms(name):
    chain = load_urdf(example_urdf(name), EXAMPLE_ROBOTS[name][1])
    assert chain.n in (6, 7) and set(chain.joint_types) == {"revolute"}
    for q in sample_configurations(chain, 4, seed=3):
        assert_allclose(chain.jacobian(q), _fd_jacobian(chain, q), atol=ATOL_FD)


def test_finite_differences_prismatic_and_continuous():
    urdf = """<robot name="rp"><link name="b"/><link name="l1"/><link name="l2"/>
    <link name="tip"/>
    <joint name="j1" type="continuous"><parent link="b"/><child link="l1"/>
      <axis xyz="0 0.6 0.8"/></joint>
    <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
      <origin xyz="0.5 0 0.1" rpy="0.2 0.1 0"/><axis xyz="1 0 0"/>
      <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
    <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/>
      <origin xyz="0.2 0.3 0"/></joint></robot>"""
    chain = load_urdf(urdf, "tip", text=True)
    assert chain.joint_types == ("revolute", "prismatic")
    assert chain.lower[0] == -np.inf and chain.upper[0] == np.inf
    assert_allclose([chain.lower[1], chain.upper[1]], [-0.5, 0.5])
    for q in ([0.4, 0.2], [-2.5, -0.3], [3.0, 0.0]):
        q = np.array(q)
        J = chain.jacobian(q)
        assert_allclose(J, _fd_jacobian(chain, q), atol=ATOL_FD)
        assert_allclose(J[3:, 1], 0.0, atol=1e-15)  # a prismatic joint does not rotate
        assert_allclose(np.linalg.norm(J[:3, 1]), 1.0, atol=1e-14)


# ------------------------------------------------------------------ URDF path == DH path


@given(st.integers(0, 2**32 - 1), st.integers(2, 7))
def test_urdf_from_dh_equals_dh_path(seed, n):
    rng = np.random.default_rng(seed)
    robot = random_dh(rng, n)
    chain = load_urdf(urdf_from_dh(robot), "tool", text=True)
    q = rng.uniform(-3.0, 3.0, (5, n))
    assert_allclose(chain.jacobian(q), geometric_jacobian(robot, q), atol=ATOL_URDF_DH)
    assert_allclose(chain.forward_kinematics(q), forward_kinematics(robot, q),
                    atol=ATOL_URDF_DH)


def test_continuous_joints_equal_revolute():
    robot = random_dh(np.random.default_rng(5), 4)
    rev = load_urdf(urdf_from_dh(robot), "tool", text=True)
    cont = load_urdf(urdf_from_dh(robot, continuous=True), "tool", text=True)
    q = np.random.default_rng(6).uniform(-3, 3, (6, 4))
    assert_allclose(cont.jacobian(q), rev.jacobian(q), atol=1e-13)
    assert np.all(np.isinf(cont.lower)) and np.all(np.isinf(cont.upper))


def test_urdf_written_by_ftdesign_export_equals_dh_path(tmp_path):
    """The project's own URDF writer (ftdesign.interop.write_urdf) read back through pinocchio."""
    from ftdesign.interop import write_urdf

    robot = random_dh(np.random.default_rng(11), 7)
    path = write_urdf(robot, tmp_path / "r.urdf")
    chain = load_urdf(path, "tool")
    q = np.random.default_rng(12).uniform(-3, 3, (8, 7))
    assert_allclose(chain.jacobian(q), geometric_jacobian(robot, q), atol=ATOL_URDF_DH)


def test_urdf_file_and_text_agree(tmp_path):
    text = urdf_from_dh(PLANAR_3R, limits=(-2.0, 2.0))
    (tmp_path / "p.urdf").write_text(text)
    a = load_urdf(tmp_path / "p.urdf", "tool")
    b = load_urdf(text, "tool", text=True)
    q = np.array([[0.1, 0.2, 0.3]])
    assert_allclose(a.jacobian(q), b.jacobian(q), atol=0)
    assert_allclose(a.lower, -2.0) and a.source.endswith("p.urdf") and b.source == ""


# ------------------------------------------------------------------ real arm oracles


def test_panda_measure_matches_direct_pinocchio():
    """example-robot-data's Panda: F, worst case and every post-failure sigma_min against a
    direct pinocchio computation on the unreduced model (fingers included) and an SVD of
    each reduced Jacobian."""
    pin = pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

    path = example_urdf("panda")
    chain = load_urdf(path, "panda_hand_tcp")
    assert chain.n == 7
    model = pin.buildModelFromUrdf(str(path))
    assert model.nv == 9  # 7 arm joints and 2 finger joints
    data = model.createData()
    fid = model.getFrameId("panda_hand_tcp")
    rng = np.random.default_rng(2018)
    q7 = rng.uniform(chain.lower, chain.upper, (6, 7))
    p = np.array([0.05, 0.1, 0.02, 0.2, 0.08, 0.03, 0.12])
    w = p / p.sum()
    for task, rows in (("full", slice(0, 6)), ("position", slice(0, 3))):
        a = analyze_configurations(chain, q7, task=task, probabilities=p)
        for b, q in enumerate(q7):
            qfull = np.concatenate([q, [0.02, 0.01]])  # finger positions do not matter
            J = pin.computeFrameJacobian(model, data, qfull, fid,
                                         pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[rows, :7]
            smin = np.array([np.linalg.svd(np.delete(J, i, axis=1), compute_uv=False)[-1]
                             for i in range(7)])
            assert_allclose(a.analysis.post_failure_sigma_min[b], smin, atol=ATOL_ORACLE)
            assert_allclose(a.analysis.fault_tolerance[b], w @ smin, atol=ATOL_ORACLE)
            assert_allclose(a.analysis.worst_case[b], smin.min(), atol=ATOL_ORACLE)
            pin.framesForwardKinematics(model, data, qfull)
            assert_allclose(a.poses[b], data.oMf[fid].homogeneous, atol=ATOL_ORACLE)


def test_panda_urdf_matches_roboticstoolbox_modified_dh():
    """The URDF Panda's flange (panda_link8) against roboticstoolbox's modified-DH Panda."""
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    from spatialmath import SE3

    from ftdesign.interop.rtb import rtb_chain

    r = rtb.models.DH.Panda()
    r.tool = SE3()
    oracle = rtb_chain(r)
    chain = load_urdf(example_urdf("panda"), "panda_link8")
    assert_allclose(chain.lower, oracle.lower) and assert_allclose(chain.upper, oracle.upper)
    q = sample_configurations(chain, 10, seed=4)
    assert_allclose(chain.jacobian(q), oracle.jacobian(q), atol=ATOL_ORACLE)
    assert_allclose(chain.forward_kinematics(q), oracle.forward_kinematics(q), atol=ATOL_ORACLE)


def test_branches_and_fingers_are_locked():
    chain = load_urdf(example_urdf("panda"), "panda_leftfinger")
    assert chain.n == 8 and chain.joint_types[-1] == "prismatic"
    assert chain.joint_names[-1] == "panda_finger_joint1"


# ------------------------------------------------------------------ loading errors


BAD_JOINT = """<robot name="bad"><link name="b"/><link name="l1"/><link name="l2"/>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="float" type="{kind}"><parent link="l1"/><child link="l2"/>{axis}</joint>
</robot>"""


@pytest.mark.parametrize("kind, axis, shown", [("floating", "", "FreeFlyer"),
                                                ("planar", '<axis xyz="0 0 1"/>', "Planar")])
def test_unsupported_joint_type(kind, axis, shown):
    with pytest.raises(ValueError, match=rf"joint 'float' on the chain to 'l2' is a {shown} "
                                         r"joint; only revolute, continuous and prismatic"):
        load_urdf(BAD_JOINT.format(kind=kind, axis=axis), "l2", text=True)
    # the same joint off the chain is locked and harmless
    assert load_urdf(BAD_JOINT.format(kind=kind, axis=axis), "l1", text=True).n == 1


def test_unloadable_urdf(tmp_path, capfd):
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="x"><link name="a"/><joint name="j" type="revolute">'
                   '<parent link="a"/><child link="b"/></joint></robot>')
    with pytest.raises(ValueError, match=r"bad.urdf: cannot load URDF: Joint \[j\] is of type "
                                         r"REVOLUTE but it does not specify limits"):
        load_urdf(bad, "a")
    assert capfd.readouterr().err == ""  # the C++ parser's own messages are captured
    (tmp_path / "junk.urdf").write_text("not xml at all")
    with pytest.raises(ValueError, match="junk.urdf: cannot load URDF"):
        load_urdf(tmp_path / "junk.urdf", "a")
    with pytest.raises(FileNotFoundError, match="no such file"):
        load_urdf(tmp_path / "none.urdf", "a")
    with pytest.raises(ValueError, match="not a regular file"):
        load_urdf(tmp_path, "a")


def test_missing_frame_lists_frames():
    with pytest.raises(ValueError, match=r"end-effector frame 'gripper' does not exist; "
                                         r"available link frames include .*panda_hand_tcp"):
        load_urdf(example_urdf("panda"), "gripper")


def test_frame_on_the_root():
    with pytest.raises(ValueError, match="attached to the root; no joint moves it"):
        load_urdf(urdf_from_dh(PLANAR_3R), "f0", text=True)


def test_configuration_count_checked():
    chain = load_urdf(urdf_from_dh(PLANAR_3R), "tool", text=True)
    with pytest.raises(ValueError, match=r"one value per joint of planar3r \(3\), got 2"):
        chain.jacobian([0.0, 1.0])
    with pytest.raises(ValueError, match="must be finite"):
        chain.forward_kinematics([0.0, np.nan, 1.0])


def test_unknown_example_robot():
    with pytest.raises(ValueError, match="example robot must be one of panda"):
        example_urdf("r2d2")
