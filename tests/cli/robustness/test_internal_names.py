"""Issue 25 item 13: errors name what the user gave, never internal names: the options the
command has, the included xacro file that failed, the orientation of an unreachable pose.
(``--out`` into an unwritable place: test_outputs_first; whitespace-separated ``--tasks``:
test_whitespace_tables.)"""

from __future__ import annotations

import pytest

from tests._extras import needs

from ._helpers import assert_one_line_error, run

DH = "a,alpha,d,offset,qmin,qmax\n1,0,0,0,-2.5,2.5\n1,0,0,0,-2.5,2.5\n1,0,0,0,-2.5,2.5\n"


@pytest.mark.parametrize("arm", [["--links", 1, 1, 1], ["--dh", "{dh}"]])
def test_a_huge_resolution_names_resolution_only(tmp_path, capsys, arm):
    (tmp_path / "arm.csv").write_text(DH)
    code, out, err = run(capsys, ["workspace", *[str(a).format(dh=tmp_path / "arm.csv")
                                                 for a in arm],
                                  "--resolution", 100000000000])
    line = assert_one_line_error(code, err, "--resolution")
    assert "--samples" not in line and "--points" not in line and out == ""


@needs("xacro", "pinocchio")
@pytest.mark.parametrize("command", ["workspace", "analyze"])
def test_a_xacro_error_in_an_included_file_names_it(tmp_path, capsys, command):
    (tmp_path / "main.xacro").write_text(
        '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">\n'
        '  <xacro:include filename="part.xacro"/>\n  <link name="base"/>\n</robot>\n')
    (tmp_path / "part.xacro").write_text(
        '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <link name="a">\n  <oops>\n</robot>\n')
    code, _, err = run(capsys, [command, "--xacro", tmp_path / "main.xacro", "--ee", "a"])
    assert_one_line_error(code, err, "main.xacro", "in the included file",
                          "part.xacro: mismatched tag: line 5")


def test_an_unreachable_pose_keeps_its_orientation(tmp_path, capsys):
    (tmp_path / "arm.csv").write_text(DH)
    code, _, err = run(capsys, ["analyze", "--dh", tmp_path / "arm.csv", "--task", "planar",
                                "--samples", 20, "--optimize-pose", 10, 0, 0, 0.1, 0.2, 0.3,
                                "--starts", 2])
    assert_one_line_error(code, err, "[10.0, 0.0, 0.0] with roll, pitch, yaw [0.1, 0.2, 0.3] "
                                     "rad (pose) is not reachable")


def test_an_unreachable_position_says_position(tmp_path, capsys):
    (tmp_path / "arm.csv").write_text(DH + "1,0,0,0,-2.5,2.5\n")
    code, _, err = run(capsys, ["analyze", "--dh", tmp_path / "arm.csv", "--task", "position",
                                "--samples", 20, "--optimize-pose", 10, 0, 0, "--starts", 2])
    line = assert_one_line_error(code, err, "[10.0, 0.0, 0.0] (position) is not reachable")
    assert "roll" not in line
