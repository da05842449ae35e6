"""Issue 25 item 11: messages name the option as typed, number joints from 1 and echo the
user's values in the user's units: limits, task rows, members and indices, in every command
that takes them."""

from __future__ import annotations

import json

import pytest

from ._helpers import assert_one_line_error, run

DH = "a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n"


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    from ftdesign import isotropic_jacobian
    from ftdesign.realize import realize_planar

    p = tmp_path_factory.mktemp("design") / "d.json"
    p.write_text(json.dumps(realize_planar(isotropic_jacobian(2, [1, 1, 1])).to_dict()))
    return p


LIMITS_ORDER = "--joint-limits of joint 1 must have LO <= HI, got 90 -90 (deg)"


@pytest.mark.parametrize("argv, needles", [
    (["workspace", "--links", 1, 1, 1, "--joint-limits", 90, -90, -90, 90, -90, 90],
     [LIMITS_ORDER]),
    (["workspace", "--links", 1, 1, 1, "--joint-limits", -90, 90, -90, 90, 45, 0],
     ["--joint-limits of joint 3 must have LO <= HI, got 45 0 (deg)"]),
    (["workspace", "--links", 1, 1, 1, "--joint-limits", -90, 90, -90, 90, -90, 90,
      "--artificial-limits", -10, 10, -120, 10, -10, 10],
     ["--artificial-limits of joint 2 must lie inside --joint-limits -90 90 (deg), got -120 10"]),
    (["workspace", "--links", 1, 1, 1, "--artificial-limits", 10, -10, 0, 1, 0, 1],
     ["--artificial-limits of joint 1 must have LO <= HI, got 10 -10 (deg)"]),
    (["sweep", "--step", 0.25, "--points", 20, "--joint-limits", 90, -90, -90, 90, -90, 90],
     [LIMITS_ORDER]),
    (["family", "{design}", "--joint-limits", 90, -90, -90, 90, -90, 90], [LIMITS_ORDER]),
    (["family", "{design}", "--members", 0], ["--members must be numbers from 1 to", "got 0"]),
    (["family", "{design}", "--members", 2, 99], ["--members", "got 99"]),
    (["family", "{design}", "--probabilities", 0.5, 0.5], ["--probabilities needs one value "
                                                          "per joint of the design (3), got 2"]),
    (["analyze", "--dh", "{dh}", "--task-mask", "x,x,y"], ["--task-mask", "got x,x,y"]),
    (["analyze", "--dh", "{dh}", "--task", "planar", "--probabilities", 0.5, 2, 0.5],
     ["--probabilities must each be at most 1"]),
    (["analyze", "--dh", "{dh}", "--task", "planar", "--failures", 5], ["--failures"]),
])
def test_messages_speak_the_users_terms(tmp_path, capsys, design, argv, needles):
    dh = tmp_path / "arm.csv"
    dh.write_text(DH)
    code, _, err = run(capsys, [str(a).format(design=design, dh=dh) for a in argv])
    line = assert_one_line_error(code, err, *needles)
    assert "joint 0" not in line and "0..5" not in line and "[-1]" not in line
    assert "1.5707" not in line  # no radians echoed back for degrees typed
