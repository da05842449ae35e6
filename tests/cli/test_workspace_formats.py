"""``ftdesign workspace --mjcf FILE --ee SITE`` and ``--xacro FILE [--xacro-arg ...]``: the
same spatial route as ``--urdf``. One small 4R arm is written here three ways (URDF, MJCF with
the end effector as a site, xacro with a macro and an argument); the three documents follow
the schema and are equal apart from where the arm came from."""

from __future__ import annotations

import json

import pytest

from ftdesign.cli.main import main
from ftdesign.schemas import validate

pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

#: A coarse grid keeps each spatial run near a second.
RESOLUTION = 8

URDF = """<robot name="arm4">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l4"/><child link="tip"/>
    <origin xyz="0.1 0.15 0"/></joint>
</robot>
"""

#: The same arm in MuJoCo's format: radians, joints at their bodies' origins, a site.
MJCF = """<mujoco model="arm4">
  <compiler angle="radian"/>
  <default><geom type="sphere" size="0.02"/></default>
  <worldbody>
    <body name="l1" pos="0 0 0.1"><joint name="j1" axis="0 0 1" range="-2.5 2.5"/><geom/>
      <body name="l2" pos="0 0 0.05"><joint name="j2" axis="0 1 0" range="-1.5 1.5"/><geom/>
        <body name="l3" pos="0.4 0 0"><joint name="j3" axis="0 1 0" range="-2 2"/><geom/>
          <body name="l4" pos="0.3 0 0"><joint name="j4" axis="1 0 0" range="-2 2"/><geom/>
            <site name="tip" pos="0.1 0.15 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""

#: The same arm as xacro: a macro per joint; the upper arm's length is an argument whose
#: default (0.5) is not the URDF's, so the argument must reach the kinematics.
XACRO = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="arm4">
  <xacro:arg name="upper" default="0.5"/>
  <xacro:macro name="joint" params="i parent xyz axis limit">
    <link name="l${i}"/>
    <joint name="j${i}" type="revolute"><parent link="${parent}"/><child link="l${i}"/>
      <origin xyz="${xyz}"/><axis xyz="${axis}"/>
      <limit lower="${-limit}" upper="${limit}" effort="1" velocity="1"/></joint>
  </xacro:macro>
  <link name="base"/>
  <xacro:joint i="1" parent="base" xyz="0 0 0.1" axis="0 0 1" limit="2.5"/>
  <xacro:joint i="2" parent="l1" xyz="0 0 0.05" axis="0 1 0" limit="1.5"/>
  <xacro:joint i="3" parent="l2" xyz="$(arg upper) 0 0" axis="0 1 0" limit="2"/>
  <xacro:joint i="4" parent="l3" xyz="0.3 0 0" axis="1 0 0" limit="2"/>
  <link name="tip"/>
  <joint name="tool" type="fixed"><parent link="l4"/><child link="tip"/>
    <origin xyz="0.1 0.15 0"/></joint>
</robot>
"""


@pytest.fixture(scope="module")
def arm_files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("arm4")
    files = {"urdf": folder / "arm4.urdf", "mjcf": folder / "arm4.xml",
             "xacro": folder / "arm4.urdf.xacro"}
    for kind, text in (("urdf", URDF), ("mjcf", MJCF), ("xacro", XACRO)):
        files[kind].write_text(text)
    return files


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def workspace_json(capsys, *args):
    code, out, err = run(capsys, "workspace", *args, "--resolution", RESOLUTION,
                         "--probabilities", 0.1, 0.2, 0.3, 0.4, "--json")
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    return doc


def assert_same(a, b, where="document"):
    """Equal structure and strings, numbers to 1e-9 relative (the chains come from three
    parsers, so their last bits may differ)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and sorted(a) == sorted(b), where
        for k in a:
            assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) and not isinstance(b, bool):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-12), where
    else:
        assert a == b, where


def comparable(doc):
    """The document without where the arm came from and without wall-clock timings."""
    out = {k: v for k, v in doc.items() if k not in ("input", "ignored_constraints")}
    out["details"] = {k: v for k, v in doc["details"].items() if k != "timings"}
    return out


def test_mjcf_and_xacro_give_the_urdf_document(capsys, arm_files):
    pytest.importorskip("mujoco", reason="needs pip install ftdesign[mjcf]")
    pytest.importorskip("xacro", reason="needs pip install ftdesign[xacro]")
    ref = workspace_json(capsys, "--urdf", arm_files["urdf"], "--ee", "tip")
    assert ref["robot"] == "spatial" and ref["dimension"] == 3 and ref["joints"] == [1, 2, 3, 4]
    assert ref["pre_failure_area"] > 0 and ref["expected_tolerant_area"] > 0
    mjcf = workspace_json(capsys, "--mjcf", arm_files["mjcf"], "--ee", "tip")
    xacro = workspace_json(capsys, "--xacro", arm_files["xacro"], "--ee", "tip",
                           "--xacro-arg", "upper:=0.4")
    assert mjcf["input"] == {"mjcf": str(arm_files["mjcf"]), "ee": "tip"}
    assert xacro["input"] == {"xacro": str(arm_files["xacro"]), "ee": "tip",
                              "xacro_args": {"upper": "0.4"}}
    for doc in (mjcf, xacro):
        assert_same(comparable(doc), comparable(ref))


def test_the_xacro_argument_reaches_the_workspace(capsys, arm_files):
    pytest.importorskip("xacro", reason="needs pip install ftdesign[xacro]")
    default = workspace_json(capsys, "--xacro", arm_files["xacro"], "--ee", "tip")
    longer = workspace_json(capsys, "--xacro", arm_files["xacro"], "--ee", "tip",
                            "--xacro-arg", "upper:=0.4")
    assert default["input"]["xacro_args"] == {}
    assert default["grid"]["cell_size"] > longer["grid"]["cell_size"]  # a longer reach


@pytest.mark.parametrize("args, message", [
    (["--mjcf", "{mjcf}"], "--mjcf needs --ee SITE_OR_BODY"),
    (["--xacro", "{xacro}"], "--xacro needs --ee FRAME"),
    (["--urdf", "{urdf}", "--mjcf", "{mjcf}", "--ee", "tip"], "give one arm"),
    (["--links", 1, 1, 1, "--xacro-arg", "upper:=0.4"], "--xacro-arg goes with --xacro"),
    (["--links", 1, 1, 1, "--ee", "tip"], "--ee goes with --urdf, --mjcf or --xacro"),
    (["--xacro", "{xacro}", "--ee", "tip", "--xacro-arg", "upper=0.4"], "NAME:=VALUE"),
    (["--mjcf", "{mjcf}", "--ee", "nowhere"], "nowhere"),
])
def test_user_errors_are_one_line(capsys, arm_files, args, message):
    if "{mjcf}" in args:
        pytest.importorskip("mujoco", reason="needs pip install ftdesign[mjcf]")
    if "{xacro}" in args:
        pytest.importorskip("xacro", reason="needs pip install ftdesign[xacro]")
    args = [str(a).format(**arm_files) for a in args]
    code, out, err = run(capsys, "workspace", *args, "--resolution", RESOLUTION)
    assert code == 2, err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
