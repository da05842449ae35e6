"""MJCF models as users have them (issue 21 §5), checked against MuJoCo's ``mj_jacSite`` /
``mj_jacBody`` to 1e-8 (rows ``[v; omega]``).

The models in ``mjcf_models/`` are written for these tests, in the shape of MuJoCo
Menagerie's arms:

- ``gripper_arm.xml``: seven joints and a two-finger hand whose fingers are coupled by a
  fixed tendon and a joint equality, driven through the tendon; a keyframe.
- ``scene.xml``: a floor, a table and a free-floating box come first in ``<worldbody>``;
  the arm comes from ``arm_only.xml`` (a top-level ``<include>``), which includes its
  body from ``parts/arm_body.xml`` inside a mount body (a nested ``<include>``, found next
  to the including file). Its gripper is closed by a ``connect`` constraint and a spatial
  tendon; two joints are named like their bodies.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from ftdesign.interop import load_mjcf

from .test_mjcf import TWO_LINK, mujoco, mujoco_jacobian, random_configurations

MODELS = Path(__file__).resolve().parent / "mjcf_models"
GRIPPER_ARM = MODELS / "gripper_arm.xml"
SCENE = MODELS / "scene.xml"

#: Agreement with MuJoCo that the issue asks for.
ATOL = 1e-8

ARM7 = tuple(f"joint{i}" for i in range(1, 8))
SCENE_CHAIN = ("turn", "shoulder", "elbow", "reach", "wrist")


def assert_equals_mujoco(path, chain, ee, kind, count=5, seed=0):
    qs = np.vstack([chain.reference, random_configurations(chain, count, seed)])
    J, T = chain.jacobian(qs), chain.forward_kinematics(qs)
    for q, Jq, Tq in zip(qs, J, T, strict=True):
        J_mj, T_mj = mujoco_jacobian(path, ee, q, chain.joint_names, kind)
        np.testing.assert_allclose(Jq, J_mj, rtol=0, atol=ATOL)
        np.testing.assert_allclose(Tq, T_mj, rtol=0, atol=ATOL)


@pytest.mark.parametrize("ee, kind", [("tcp", "site"), ("hand", "body"), ("link4", "body")])
def test_gripper_arm_loads_with_its_finger_coupling_ignored(ee, kind):
    chain = load_mjcf(GRIPPER_ARM, ee)
    assert chain.ee_kind == kind
    assert chain.joint_names == ARM7[:chain.n] and chain.n == (4 if ee == "link4" else 7)
    assert chain.ignored_constraints_dict() == [
        {"kind": "equality", "type": "joint", "name": "fingers_together",
         "joints": ["finger_joint1", "finger_joint2"]},
        {"kind": "tendon", "type": "fixed", "name": "split",
         "joints": ["finger_joint1", "finger_joint2"]},
    ]
    np.testing.assert_allclose(chain.lower[[1, 3]], [-1.76, -3.07])
    assert_equals_mujoco(GRIPPER_ARM, chain, ee, kind)


def test_the_fingers_do_not_move_the_chains_jacobian():
    """MuJoCo's Jacobian of the tool site with the fingers open equals ftdesign's (which
    holds the fingers at ``qpos0``): the ignored constraints act off the chain."""
    chain = load_mjcf(GRIPPER_ARM, "tcp")
    m = mujoco.MjModel.from_xml_path(str(GRIPPER_ARM))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
    assert d.qpos[7] == d.qpos[8] == 0.04
    mujoco.mj_forward(m, d)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, m.site("tcp").id)
    np.testing.assert_allclose(chain.jacobian(d.qpos[:7]), np.vstack([jacp, jacr])[:, :7],
                               rtol=0, atol=ATOL)


@pytest.mark.parametrize("ee, kind", [("tcp", "site"), ("wrist", "body"), ("fore", "body")])
def test_scene_with_includes_and_other_bodies_first(ee, kind):
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    first = m.body(1)
    assert first.name == "table" and m.body("box").jntnum[0] == 1  # the arm is not first
    chain = load_mjcf(SCENE, ee)
    assert chain.name == "scene" and chain.ee_kind == kind
    assert chain.joint_names == SCENE_CHAIN[:chain.n]
    assert [(c.kind, c.type, c.name) for c in chain.ignored_constraints] == [
        ("equality", "connect", "finger_link"), ("tendon", "spatial", "finger_cable")]
    assert all(c.joints == ("finger_a", "finger_b") for c in chain.ignored_constraints)
    # the mount (no joint, under the world) is pinocchio's missing pose
    assert not np.allclose(chain.world_from_pinocchio, np.eye(4))
    assert_equals_mujoco(SCENE, chain, ee, kind, seed=4)


def test_an_arm_that_is_not_the_first_body():
    chain = load_mjcf(TWO_LINK % "", "c_tip", text=True)
    assert chain.joint_names == ("jc",)
    np.testing.assert_allclose(chain.jacobian([0.3])[:3, 0], [-np.sin(0.3), np.cos(0.3), 0.0],
                               atol=1e-12)


def test_the_analysis_runs_on_the_scene():
    from ftdesign.analysis import analyze_configurations

    chain = load_mjcf(SCENE, "tcp")
    q = random_configurations(chain, 16, seed=2)
    a = analyze_configurations(chain, q, task="position")
    F = a.analysis.fault_tolerance
    assert F.shape == (16,) and np.all(F > 0) and np.all(F <= a.analysis.bound + 1e-12)


# --- constraints on the chain are still refused, naming them -------------------------------

def _gripper_with(extra_section: str, tmp_path: Path) -> Path:
    text = GRIPPER_ARM.read_text().replace("<keyframe>", extra_section + "\n  <keyframe>")
    path = tmp_path / "coupled.xml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("section, words", [
    ('<equality><joint name="wrist_lock" joint1="joint7" joint2="finger_joint1"/></equality>',
     ["2 equality constraint(s)", "joint 'wrist_lock' on 'joint7'", "joint #2 on 'joint7'"]),
    ('<equality><weld name="held" body1="left_finger"/></equality>',
     ["1 equality constraint(s)", "weld 'held' on 'joint1', 'joint2'"]),
    ('<tendon><fixed name="wrist_couple"><joint joint="joint6" coef="1"/>'
     '<joint joint="joint7" coef="-1"/></fixed></tendon>',
     ["1 tendon(s)", "fixed 'wrist_couple' on 'joint6', 'joint7'"]),
])
def test_constraints_on_the_chain_are_refused_by_name(tmp_path, section, words):
    if "joint1=\"joint7\"" in section:  # the first, unnamed, constraint also takes joint 7
        section = section.replace("<equality>", '<equality><joint joint1="joint7"/>')
    path = _gripper_with(section, tmp_path)
    with pytest.raises(ValueError, match="that couple joints of the chain to 'tcp'") as info:
        load_mjcf(path, "tcp")
    message = str(info.value)
    assert "\n" not in message and all(w in message for w in words), message
    # the same model is fine to a frame that the coupled joint does not move
    if "wrist" in section:
        assert load_mjcf(path, "link5").n == 5


# --- hostile files: entities are never expanded, in the model or in an included file ---------

BODY = ('<body name="a"><joint name="j" axis="0 0 1"/><geom size="0.1"/>'
        '<site name="tip" pos="1 0 0"/></body>')
LAUGHS = ('<!DOCTYPE m [<!ENTITY a "aaaaaaaaaa">'
          + "".join(f'<!ENTITY {b} "{("&" + a + ";") * 10}">'
                    for a, b in zip("abcdefgh", "bcdefghi", strict=True)) + "]>\n")


@pytest.mark.parametrize("doctype, model", [
    ('<!DOCTYPE m [<!ENTITY e SYSTEM "file:///etc/passwd">]>\n', "&e;"),
    (LAUGHS, "&i;"),
])
def test_entity_declarations_are_refused(tmp_path, capsys, doctype, model):
    from ftdesign.cli.main import main

    path = tmp_path / "hostile.xml"
    path.write_text(f'<?xml version="1.0"?>\n{doctype}<mujoco model="{model}"><worldbody>'
                    f"{BODY}</worldbody></mujoco>")
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"declares XML entities \(<!ENTITY>\)"):
        load_mjcf(path, "tip")
    assert main(["analyze", "--mjcf", str(path), "--ee", "tip", "--task", "position",
                 "--samples", "5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ENTITY" in err and "root:" not in err, err
    assert time.perf_counter() - start < 5.0


def test_entity_declarations_in_an_included_file_are_refused(tmp_path):
    (tmp_path / "part.xml").write_text(f"{LAUGHS}<mujoco>{BODY}</mujoco>")
    main = tmp_path / "main.xml"
    main.write_text('<mujoco model="m"><worldbody><include file="part.xml"/></worldbody>'
                    "</mujoco>")
    try:
        mujoco.MjModel.from_xml_path(str(main))
    except ValueError:
        pytest.skip("this MuJoCo refuses the included file itself")
    with pytest.raises(ValueError, match=r"part.xml declares XML entities"):
        load_mjcf(main, "tip")
