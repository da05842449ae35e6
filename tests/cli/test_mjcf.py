"""ftdesign design/analyze with MJCF models, checked against MuJoCo itself.

The test model and its fixture are tests/interop/test_mjcf.py's.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.interop import test_mjcf as model
from tests.interop import test_mjcf_scenes as scenes

mujoco = model.mujoco
ATOL, CHAIN, TWO_LINK = model.ATOL, model.CHAIN, model.TWO_LINK
arm_file = model.arm_file  # the fixture
SCENE, SCENE_CHAIN, _gripper_with = scenes.SCENE, scenes.SCENE_CHAIN, scenes._gripper_with


def test_cli_design_mjcf_matches_the_designed_jacobian(tmp_path, capsys):
    """``ftdesign design --mjcf``: the file MuJoCo loads has, at keyframe ``design``, the
    Jacobian the JSON document reports, at the site ``tool``."""
    import json

    from ftdesign.cli.main import main

    out = tmp_path / "arm.xml"
    assert main(["design", "--robot", "positioning", "--probabilities", "0.1", "0.2", "0.3",
                 "0.4", "--mjcf", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["mjcf"] == str(out)
    m = mujoco.MjModel.from_xml_path(str(out))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("design").id)
    np.testing.assert_allclose(d.qpos, doc["q"], rtol=0, atol=0)
    mujoco.mj_forward(m, d)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, m.site("tool").id)
    J = np.vstack([jacp, jacr])[doc["task_rows"]]
    np.testing.assert_allclose(J, doc["jacobian"], rtol=0, atol=ATOL)


def test_cli_analyze_mjcf(arm_file, capsys):
    import json

    from ftdesign.cli.main import main

    assert main(["analyze", "--mjcf", str(arm_file), "--ee", "tcp", "--task", "position",
                 "--samples", "40", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["robot"]["format"] == "mjcf" and doc["robot"]["ee_frame"] == "tcp"
    assert [j["name"] for j in doc["robot"]["joints"]] == list(CHAIN)
    assert doc["robot"]["joints"][2]["upper"] == pytest.approx(0.15)


@pytest.mark.parametrize("args, match", [
    (["--ee", "tcp"], None),  # the file is added below
    ([], "--mjcf needs --ee SITE_OR_BODY"),
    (["--ee", "nope"], "'nope' is neither a site nor a body"),
])
def test_cli_analyze_mjcf_user_errors(arm_file, tmp_path, capsys, args, match):
    from ftdesign.cli.main import main

    if match is None:  # an MJCF with a tendon: refused in one line, exit 2
        bad = tmp_path / "tendon.xml"
        bad.write_text(TWO_LINK % ('<tendon><fixed name="t"><joint joint="ja" coef="1"/>'
                                   '</fixed></tendon>'))
        code = main(["analyze", "--mjcf", str(bad), "--ee", "tip"])
        match = "1 tendon"
    else:
        code = main(["analyze", "--mjcf", str(arm_file), *args])
    err = capsys.readouterr().err
    assert code == 2 and match in err and err.count("\n") == 1, err


def test_cli_analyzes_the_scene_and_refuses_a_coupled_chain(tmp_path, capsys):
    from ftdesign.cli.main import main

    assert main(["analyze", "--mjcf", str(SCENE), "--ee", "tcp", "--task", "position",
                 "--samples", "20", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [j["name"] for j in doc["robot"]["joints"]] == list(SCENE_CHAIN)
    # the gripper's connect constraint and spatial tendon are off the chain: listed, ignored
    assert doc["robot"]["ignored_constraints"] == [
        {"kind": "equality", "type": "connect", "name": "finger_link",
         "joints": ["finger_a", "finger_b"]},
        {"kind": "tendon", "type": "spatial", "name": "finger_cable",
         "joints": ["finger_a", "finger_b"]}]
    _valid(doc)
    assert main(["analyze", "--mjcf", str(SCENE), "--ee", "tcp", "--task", "position",
                 "--samples", "20"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "ignored, off the chain: connect equality finger_link of finger_a, finger_b" in text
    bad = _gripper_with('<tendon><fixed name="t"><joint joint="joint2" coef="1"/></fixed>'
                        '</tendon>', tmp_path)
    assert main(["analyze", "--mjcf", str(bad), "--ee", "tcp", "--task", "position",
                 "--samples", "5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "fixed 't' on 'joint2'" in err, err


def _valid(doc):
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")
    from ftdesign.schemas import validate

    validate(doc)


@pytest.mark.slow
def test_cli_workspace_lists_the_ignored_constraints(capsys):
    from ftdesign.cli.main import main

    assert main(["workspace", "--mjcf", str(scenes.GRIPPER_ARM), "--ee", "link4",
                 "--resolution", "4", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [(c["kind"], c["name"]) for c in doc["ignored_constraints"]] == [
        ("equality", "fingers_together"), ("tendon", "split")]
    _valid(doc)
