"""Issue 25 item 7: configurations outside the joint limits are not analysed silently.

``analyze --configurations`` warns on stderr, naming the first row and joint and saying that
configurations are in radians (a user who typed degrees gets values far outside); with
``--strict-limits`` it refuses them. Sampled configurations are inside the limits, so
``--strict-limits`` without ``--configurations`` does nothing and is refused.
"""

from __future__ import annotations

import json

import pytest

from ._helpers import assert_one_line_error, run

DH = "a,alpha,d,offset,qmin,qmax\n1,0,0,0,-2.5,2.5\n1,0,0,0,-2.5,2.5\n1,0,0,0,-2.5,2.5\n"


@pytest.fixture()
def files(tmp_path):
    (tmp_path / "arm.csv").write_text(DH)
    return tmp_path


@pytest.mark.parametrize("rows, where", [
    ("10,20,30\n", "row 1, joint 1 is 10 rad"),
    ("0,0,0\n0.1,1e100,0\n", "row 2, joint 2 is 1e+100 rad"),
    ("0,0,0\n0,0,-2.6\n", "row 2, joint 3 is -2.6 rad"),
])
def test_warns_naming_row_and_joint(files, capsys, rows, where):
    (files / "q.csv").write_text(rows)
    code, out, err = run(capsys, ["analyze", "--dh", files / "arm.csv", "--task", "planar",
                                  "--configurations", files / "q.csv", "--json"])
    assert code == 0, err
    json.loads(out)  # stdout stays one JSON document
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ftdesign: warning: ")
    assert where in lines[0] and "configurations are in radians" in lines[0]
    assert "[-2.5, 2.5] rad" in lines[0] and "deg)" in lines[0]


def test_inside_is_silent(files, capsys):
    (files / "q.csv").write_text("0,0.5,-2.5\n2.5,0,0\n")
    code, _, err = run(capsys, ["analyze", "--dh", files / "arm.csv", "--task", "planar",
                                "--configurations", files / "q.csv", "--json"])
    assert code == 0 and err == ""


def test_strict_limits_refuse(files, capsys):
    (files / "q.csv").write_text("0,0,0\n10,20,30\n")
    code, out, err = run(capsys, ["analyze", "--dh", files / "arm.csv", "--task", "planar",
                                  "--configurations", files / "q.csv", "--strict-limits"])
    assert_one_line_error(code, err, "row 2, joint 1 is 10 rad", "--strict-limits",
                          "configurations are in radians")
    assert out == ""


def test_strict_limits_need_configurations(files, capsys):
    code, _, err = run(capsys, ["analyze", "--dh", files / "arm.csv", "--task", "planar",
                                "--samples", 10, "--strict-limits"])
    assert_one_line_error(code, err, "--strict-limits checks --configurations")


def test_the_help_says_which(capsys):
    code, out, _ = run(capsys, ["analyze", "--help"])
    assert code == 0 and "--strict-limits" in out and "warn" in out
