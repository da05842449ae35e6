"""Issue 25 item 1: a design document is checked the same way on every route.

``workspace --design`` (planar and positioning) and ``family`` check the document's DH
table, link lengths, Jacobian and q against each other; an edited copy is refused with exit
2 and a line saying what disagrees, never with a realization failure ("the generated robot
reproduces the target only to ...") and never computed as if it were the original.
"""

from __future__ import annotations

import json

import pytest

from ._helpers import assert_one_line_error, run


def _design(capsys, robot, *p):
    code, out, err = run(capsys, ["design", "--robot", robot, "--probabilities", *p, "--json"])
    assert code == 0, err
    return json.loads(out)


@pytest.fixture(scope="module")
def planar(tmp_path_factory):
    from ftdesign import isotropic_jacobian
    from ftdesign.realize import realize_planar

    return realize_planar(isotropic_jacobian(2, [0.2, 0.3, 0.5])).to_dict() | {
        "probabilities": [0.2, 0.3, 0.5]}


def _double(doc):
    for lk in doc["dh"]:
        lk["a"] *= 2


EDITS = [
    ("every a doubled", _double, "the document's DH table and its Jacobian disagree by"),
    ("a = -5", lambda d: d["dh"][0].__setitem__("a", -5.0),
     "the document's DH table and its Jacobian disagree by"),
    ("garbage Jacobian", lambda d: d.__setitem__("jacobian", [[5, -1, 2], [0.5, 9, -3]]),
     "the document's DH table and its Jacobian disagree by"),
    ("q NaN", lambda d: d.__setitem__("q", [float("nan")] * 3), "the document's q must be "
                                                                 "finite"),
    ("link lengths", lambda d: d["link_lengths"].__setitem__(1, 9.0),
     "the document's link_lengths and its Jacobian disagree by"),
]


def _write(tmp_path, doc):
    p = tmp_path / "d.json"
    p.write_text(json.dumps(doc).replace("NaN", "NaN"))
    return p


@pytest.mark.parametrize("name, edit, message", EDITS, ids=[e[0] for e in EDITS])
@pytest.mark.parametrize("command", ["workspace", "family"])
def test_every_route_refuses_an_edited_design(tmp_path, capsys, planar, command, name, edit,
                                              message):
    doc = json.loads(json.dumps(planar))
    edit(doc)
    path = _write(tmp_path, doc)
    argv = (["workspace", "--design", path, "--resolution", 16] if command == "workspace"
            else ["family", path, "--preset", "quick", "--workers", 1])
    code, out, err = run(capsys, argv)
    line = assert_one_line_error(code, err, message)
    assert "reproduces the target" not in line and out == ""
    if "disagree" in message:
        assert line.endswith("was it edited?")


def test_the_original_still_works(tmp_path, capsys, planar):
    path = _write(tmp_path, planar)
    code, out, err = run(capsys, ["workspace", "--design", path, "--resolution", 16, "--json"])
    assert code == 0, err
    assert json.loads(out)["links"] == pytest.approx(planar["link_lengths"])


def test_positioning_route_says_the_same(tmp_path, capsys):
    doc = _design(capsys, "positioning", 1, 1, 1, 1)
    _double(doc)
    code, _, err = run(capsys, ["workspace", "--design", _write(tmp_path, doc),
                                "--resolution", 8])
    assert_one_line_error(code, err, "the document's DH table and its Jacobian disagree by",
                          "was it edited?")
