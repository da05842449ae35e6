"""ftdesign.interop.arm: one loader for every robot input, design documents checked."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign import isotropic_jacobian
from ftdesign.interop.arm import (
    RobotInput,
    check_design_document,
    limits_from_user,
    limits_to_user,
    load_arm,
)
from ftdesign.realize import realize_planar, realize_positioning
from tests._extras import needs

PRISMATIC_URDF = """<robot name="rrpr">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.5 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="t" type="fixed"><parent link="l4"/><child link="tool"/>
    <origin xyz="0.3 0 0"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def planar_doc():
    return realize_planar(isotropic_jacobian(2, [0.2, 0.3, 0.5])).to_dict() | {
        "probabilities": [0.2, 0.3, 0.5]}


def write(tmp_path, name, doc):
    p = tmp_path / name
    p.write_text(json.dumps(doc) if not isinstance(doc, str) else doc)
    return str(p)


def test_links_in_degrees():
    arm = load_arm(RobotInput(links=(1.0, 2.0, 3.0)), joint_limits=[-90, 90] * 3,
                   artificial_limits=[-45, 45] * 3, probabilities=[0.1, 0.2, 0.3])
    assert arm.kind == "planar" and arm.source.to_dict() == {"links": [1.0, 2.0, 3.0]}
    np.testing.assert_allclose(arm.physical_limits, np.radians([[-90, 90]] * 3))
    np.testing.assert_allclose(arm.limits_A, np.radians([[-45, 45]] * 3))
    np.testing.assert_allclose(arm.probabilities, [0.1, 0.2, 0.3])


@pytest.mark.parametrize("kw, message", [
    ({"joint_limits": [90, -90, -90, 90, -90, 90]},
     "--joint-limits of joint 1 must have LO <= HI, got 90 -90 (deg)"),
    ({"joint_limits": [-90, 90] * 2},
     "--joint-limits needs 2 values per joint (6 for 3 joints"),
    ({"joint_limits": [-90, 90] * 3, "artificial_limits": [-45, 45, -45, 45, 0, 120]},
     "--artificial-limits of joint 3 must lie inside --joint-limits -90 90 (deg), got 0 120"),
    ({"artificial_limits": [-45, 45, -45, 45, float("nan"), 1]},
     "--artificial-limits of joint 3 must be numbers"),
    ({"probabilities": [0.5, 0.5]}, "--probabilities needs one value per joint (the 3 joints)"),
    ({"probabilities": [0.5, 0.5, 3]}, "--probabilities must each be at most 1"),
])
def test_limit_and_probability_messages(kw, message):
    with pytest.raises(ValueError) as info:
        load_arm(RobotInput(links=(1.0, 1.0, 1.0)), **kw)
    assert message in str(info.value)


@pytest.mark.parametrize("robot, message", [
    (RobotInput(), "give one arm: --links L1 .. Ln, --dh FILE, --design FILE, --urdf, "
                   "--mjcf, --xacro FILE --ee FRAME"),
    (RobotInput(links=(1.0,) * 3, dh="x.csv"), "give one arm: ... (got --links, --dh)"),
    (RobotInput(urdf="a.urdf"), "--urdf needs --ee FRAME"),
    (RobotInput(mjcf="a.xml"), "--mjcf needs --ee SITE_OR_BODY"),
    (RobotInput(links=(1.0,) * 3, ee="tool"), "--ee goes with --urdf, --mjcf or --xacro"),
    (RobotInput(links=(1.0,) * 3, xacro_args=("a:=1",)), "--xacro-arg goes with --xacro"),
    (RobotInput(links=(1.0, -1.0, 1.0)), "--links must be finite, non-negative and not all "
                                          "zero, got 1 -1 1"),
])
def test_robot_option_messages(robot, message):
    with pytest.raises(ValueError) as info:
        load_arm(robot)
    head, _, tail = message.partition("...")
    assert head.strip() in str(info.value) and tail.strip() in str(info.value)


def test_an_option_the_command_lacks():
    with pytest.raises(ValueError, match="--links is not a robot input of this command"):
        load_arm(RobotInput(links=(1.0,) * 3), allowed=("--dh", "--urdf"), noun="robot")


def test_dh_table_limits_from_the_file(tmp_path):
    p = write(tmp_path, "t.csv", "a,alpha,d,offset,qmin,qmax\n1,0,0,0,-1,1\n1,0,0,0,-2,2\n"
                                 "1,0,0,0,-3,3\n")
    arm = load_arm(RobotInput(dh=p), task="planar")
    assert arm.kind == "spatial" and arm.task.name == "planar"
    np.testing.assert_array_equal(arm.physical_limits, [[-1, 1], [-2, 2], [-3, 3]])
    assert arm.source.to_dict() == {"dh": p}
    with pytest.raises(ValueError, match=r"--artificial-limits of joint 2 must lie inside its "
                                         r"limits \[-114.592, 114.592\] in the robot file "
                                         r"\(deg\), got -120 0"):
        load_arm(RobotInput(dh=p), artificial_limits=[-10, 10, -120, 0, -10, 10])


@needs("pinocchio")
def test_prismatic_joint_is_in_metres(tmp_path):
    p = write(tmp_path, "rrpr.urdf", PRISMATIC_URDF)
    arm = load_arm(RobotInput(urdf=p, ee="tool"))
    assert arm.joint_types == ("revolute", "revolute", "prismatic", "revolute")
    assert arm.joint_units == ("deg", "deg", "m", "deg")
    np.testing.assert_array_equal(arm.physical_limits[2], [-0.1, 0.1])
    arm = load_arm(RobotInput(urdf=p, ee="tool"),
                   joint_limits=[-45, 45, -45, 45, -0.05, 0.05, -90, 90])
    np.testing.assert_allclose(arm.physical_limits[2], [-0.05, 0.05])  # metres, as typed
    np.testing.assert_allclose(arm.physical_limits[0], np.radians([-45, 45]))
    with pytest.raises(ValueError, match=r"--joint-limits of joint 3 must have LO <= HI, got "
                                         r"0.1 -0.1 \(m\)"):
        load_arm(RobotInput(urdf=p, ee="tool"),
                 joint_limits=[-45, 45, -45, 45, 0.1, -0.1, -90, 90])


def test_user_units_round_trip():
    types = ("revolute", "prismatic", "revolute")
    typed = [-90.0, 90.0, -0.1, 0.25, -180.0, 30.0]
    rad = limits_from_user(typed, types, "--joint-limits")
    np.testing.assert_allclose(rad[1], [-0.1, 0.25])
    np.testing.assert_allclose(limits_to_user(rad, types).reshape(-1), typed)


def test_planar_design_document(tmp_path, planar_doc):
    arm = load_arm(RobotInput(design=write(tmp_path, "d.json", planar_doc)))
    assert arm.kind == "planar"
    np.testing.assert_allclose(arm.link_lengths, planar_doc["link_lengths"])
    np.testing.assert_allclose(arm.probabilities, [0.2, 0.3, 0.5])


def test_positioning_design_document(tmp_path):
    doc = realize_positioning(isotropic_jacobian(3, [1, 1, 1, 1])).to_dict()
    arm = load_arm(RobotInput(design=write(tmp_path, "d.json", doc)))
    assert arm.kind == "spatial" and arm.n == 4 and arm.probabilities is None


def _edited(doc, edit):
    doc = json.loads(json.dumps(doc))
    edit(doc)
    return doc


def _double_a(d):
    for lk in d["dh"]:
        lk["a"] *= 2


EDITS = {
    "every a doubled": (_double_a, "DH table and its Jacobian disagree by"),
    "a = -5": (lambda d: d["dh"][0].__setitem__("a", -5), "DH table and its Jacobian disagree"),
    "garbage Jacobian": (lambda d: d.__setitem__("jacobian", [[1, 2, 3], [4, 5, 6]]),
                         "DH table and its Jacobian disagree"),
    "Jacobian not numbers": (lambda d: d.__setitem__("jacobian", "garbage"),
                             "the document's jacobian must be numbers"),
    "q NaN": (lambda d: d.__setitem__("q", [float("nan")] * 3),
              "the document's q must be finite"),
    "q short": (lambda d: d.__setitem__("q", [0.0, 0.0]), "the document's q has 2 values"),
    "link lengths": (lambda d: d["link_lengths"].__setitem__(0, 3.0),
                     "the document's link_lengths and its Jacobian disagree by"),
    "no link lengths": (lambda d: d.pop("link_lengths"), "a planar design needs 'link_lengths'"),
    "probabilities": (lambda d: d.__setitem__("probabilities", [0.2, 0.3]),
                      "the document's probabilities must have one value per joint"),
}


@pytest.mark.parametrize("name", sorted(EDITS))
def test_an_edited_design_is_refused(tmp_path, planar_doc, name):
    edit, message = EDITS[name]
    path = write(tmp_path, "d.json", _edited(planar_doc, edit))
    with pytest.raises(ValueError) as info:
        load_arm(RobotInput(design=path))
    text = str(info.value)
    assert text.startswith(f"--design {path}: ") and message in text
    assert "reproduces the target" not in text  # not a realization failure
    with pytest.raises(ValueError, match="was it edited|needs|must"):
        check_design_document(_edited(planar_doc, edit))


def test_design_documents_must_be_designs(tmp_path):
    with pytest.raises(ValueError, match="expected the JSON document of 'ftdesign design'"):
        load_arm(RobotInput(design=write(tmp_path, "d.json", [1, 2])))
    with pytest.raises(ValueError, match="not a JSON document"):
        load_arm(RobotInput(design=write(tmp_path, "e.json", "{nope")))
