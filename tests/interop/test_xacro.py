"""xacro in: a small xacro file (an include, a macro, an argument) written here, expanded
by the xacro package and read as URDF."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.interop import load_urdf
from ftdesign.interop.xacro import expand_xacro, load_xacro, parse_xacro_args

pytest.importorskip("xacro", reason="needs pip install ftdesign[xacro]")
pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

MACROS = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="revolute_link" params="i parent length axis">
    <link name="link${i}"/>
    <joint name="joint${i}" type="revolute">
      <parent link="${parent}"/><child link="link${i}"/>
      <origin xyz="${length} 0 0" rpy="0 0 ${pi / 6}"/><axis xyz="${axis}"/>
      <limit lower="${-pi / 2}" upper="${pi / 2}" effort="10" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
"""

ARM = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="xacro_arm">
  <xacro:arg name="reach" default="0.4"/>
  <xacro:property name="L" value="$(arg reach)"/>
  <xacro:include filename="macros.xacro"/>
  <link name="base"/>
  <xacro:revolute_link i="1" parent="base" length="0" axis="0 0 1"/>
  <xacro:revolute_link i="2" parent="link1" length="${L}" axis="0 1 0"/>
  <xacro:revolute_link i="3" parent="link2" length="${L}" axis="0 1 0"/>
  <xacro:revolute_link i="4" parent="link3" length="${L / 2}" axis="1 0 0"/>
  <link name="tcp"/>
  <joint name="tcp_joint" type="fixed"><parent link="link4"/><child link="tcp"/>
    <origin xyz="0.1 0 0"/></joint>
</robot>
"""


def urdf_by_hand(reach):
    """The URDF that ARM should expand to, written out."""
    joints = [(1, "base", 0.0, "0 0 1"), (2, "link1", reach, "0 1 0"),
              (3, "link2", reach, "0 1 0"), (4, "link3", reach / 2, "1 0 0")]
    body = "".join(
        f'<link name="link{i}"/><joint name="joint{i}" type="revolute"><parent link="{p}"/>'
        f'<child link="link{i}"/><origin xyz="{L!r} 0 0" rpy="0 0 {np.pi / 6!r}"/>'
        f'<axis xyz="{ax}"/><limit lower="{-np.pi / 2!r}" upper="{np.pi / 2!r}" effort="10" '
        f'velocity="1"/></joint>' for i, p, L, ax in joints)
    return (f'<robot name="xacro_arm"><link name="base"/>{body}<link name="tcp"/>'
            f'<joint name="tcp_joint" type="fixed"><parent link="link4"/><child link="tcp"/>'
            f'<origin xyz="0.1 0 0"/></joint></robot>')


@pytest.fixture
def arm(tmp_path):
    (tmp_path / "macros.xacro").write_text(MACROS)
    path = tmp_path / "arm.urdf.xacro"
    path.write_text(ARM)
    return path


@pytest.mark.parametrize("args, reach", [(None, 0.4), (["reach:=0.75"], 0.75),
                                         ({"reach": 1.5}, 1.5)])
def test_expanded_arm_equals_the_urdf_written_by_hand(arm, args, reach):
    chain = load_xacro(arm, "tcp", args)
    ref = load_urdf(urdf_by_hand(reach), "tcp", text=True)
    assert chain.name == "xacro_arm" and chain.source == str(arm)
    assert chain.joint_names == ("joint1", "joint2", "joint3", "joint4")
    np.testing.assert_allclose(chain.lower, -np.pi / 2)
    np.testing.assert_allclose(chain.upper, np.pi / 2)
    q = np.random.default_rng(0).uniform(-1.5, 1.5, size=(5, 4))
    np.testing.assert_allclose(chain.jacobian(q), ref.jacobian(q), atol=1e-12)
    np.testing.assert_allclose(chain.forward_kinematics(q), ref.forward_kinematics(q),
                               atol=1e-12)
    # the argument reaches the kinematics: at q = 0 the arm is stretched along x
    x = chain.forward_kinematics(np.zeros(4))[:3, 3]
    assert x[2] == pytest.approx(0.0, abs=1e-12)
    assert np.linalg.norm(x) > 2 * reach


def test_expand_returns_urdf_text(arm):
    text = expand_xacro(arm, ["reach:=0.5"])
    assert "<xacro:" not in text and 'name="joint4"' in text


def test_misspelt_argument_is_refused(arm):
    with pytest.raises(ValueError, match=r"xacro argument\(s\) raech are neither declared nor "
                       r"used by the file; it declares reach"):
        load_xacro(arm, "tcp", ["raech:=0.5"])


@pytest.mark.parametrize("bad, match", [
    (["reach=0.5"], "must look like NAME:=VALUE, got 'reach=0.5'"),
    (["reach:=1", "reach:=2"], "'reach' is given twice"),
    ({"1x": 2}, "names must be identifiers"),
])
def test_parse_xacro_args_refuses(bad, match):
    with pytest.raises(ValueError, match=match):
        parse_xacro_args(bad)
    with pytest.raises(TypeError, match="not one str"):
        parse_xacro_args("reach:=1")


def test_xacro_errors_are_one_line(tmp_path):
    path = tmp_path / "broken.xacro"
    path.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="b">'
                    '<xacro:undefined_macro/></robot>')
    with pytest.raises(ValueError, match="xacro failed: ") as info:
        load_xacro(path, "tcp")
    assert "\n" not in str(info.value)
    with pytest.raises(FileNotFoundError):
        load_xacro(tmp_path / "missing.xacro", "tcp")


def test_unknown_end_effector_names_the_xacro_file(arm):
    with pytest.raises(ValueError, match=r"arm.urdf.xacro \(expanded by xacro\): end-effector "
                       r"frame 'nope' does not exist"):
        load_xacro(arm, "nope")
