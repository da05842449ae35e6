"""Issue 23 item 2 at the command line: ``workspace --require FILE`` / ``--require-box``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.kinematics import DHLink, DHRobot

ARM_4R = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(0.5, 0.0, 0.0), DHLink(0.4, 0.0, 0.0),
                  DHLink(0.1, 0.0, 0.0)), name="4R")
FAST = ["--resolution", "8", "--lock-samples", "3"]


@pytest.fixture
def dh_file(tmp_path):
    path = tmp_path / "arm.json"
    path.write_text(json.dumps(ARM_4R.to_dict()))
    return path


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_required_point_is_decided_and_the_document_validates(dh_file, tmp_path, capsys):
    """The 4R cannot guarantee a point off its axis: locked joint 1 leaves it one plane."""
    req = tmp_path / "req.csv"
    req.write_text("0.6, 0.0, 0.2\n")
    code, out, err = _run(capsys, "workspace", "--dh", dh_file, *FAST, "--require", req,
                          "--json")
    assert code == 0, err
    doc = json.loads(out)
    r = doc["required"]
    assert r["all_guaranteed"] is False and r["points"][0]["failed_joint"] == 1
    assert r["points"][0]["in_pre_failure"] is True
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")
    from ftdesign.schemas import validate

    validate(doc)


def test_required_box_reports_its_lattice(dh_file, capsys):
    code, out, err = _run(capsys, "workspace", "--dh", dh_file, *FAST, "--require-box",
                          "0.5", "0.6", "-0.05", "0.05", "0.1", "0.2", "--json")
    assert code == 0, err
    box = json.loads(out)["required"]["box"]
    assert box["points_per_edge"] == 5
    assert box["spacing"] == pytest.approx([0.025, 0.025, 0.025])
    assert len(json.loads(out)["required"]["points"]) == 125


@pytest.mark.parametrize("argv,message", [
    (["--require-box", "0", "1", "0"], "--require-box takes X0 X1 Y0 Y1 Z0 Z1"),
    (["--require-box", "1", "0", "0", "1", "0", "1"], "LO <= HI"),
])
def test_bad_boxes_are_one_line_errors(dh_file, capsys, argv, message):
    code, _, err = _run(capsys, "workspace", "--dh", dh_file, *FAST, *argv)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_require_is_for_spatial_arms_and_goes_alone(tmp_path, capsys):
    req = tmp_path / "req.csv"
    req.write_text("0.6, 0.0, 0.2\n")
    code, _, err = _run(capsys, "workspace", "--links", 1, 1, 1, "--require", req)
    assert code == 2 and "--require is for spatial arms" in err
    code, _, err = _run(capsys, "workspace", "--links", 1, 1, 1, "--require", req,
                        "--require-box", 0, 1, 0, 1, 0, 1)
    assert code == 2 and "not both" in err
