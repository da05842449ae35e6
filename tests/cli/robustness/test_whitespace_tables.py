"""Issue 25 item 13: task and configuration files separated by spaces or tabs are read like
comma-separated ones ("x y, or x y z", as the help says), in every command that reads one."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.interop.matrix import load_matrix

from ._helpers import assert_one_line_error, run


@pytest.mark.parametrize("text", ["2 0\n2.2 0.5\n", "2\t0\n2.2\t0.5\n", "# x y\n 2  0 \n2.2 0.5\n",
                                  "2, 0\n2.2, 0.5\n"])
def test_separators(tmp_path, text):
    (tmp_path / "t.csv").write_text(text)
    np.testing.assert_array_equal(load_matrix(tmp_path / "t.csv"), [[2, 0], [2.2, 0.5]])


def test_a_bad_row_names_both_separators(tmp_path):
    (tmp_path / "t.csv").write_text("2 0\n2 zero\n")
    with pytest.raises(ValueError, match="line 2 is not a row of numbers .separated by commas, "
                                         "or by spaces."):
        load_matrix(tmp_path / "t.csv")


def test_workspace_tasks_with_spaces(tmp_path, capsys):
    (tmp_path / "t.csv").write_text("2.0 0.0\n2.2\t0.5\n")
    code, out, err = run(capsys, ["workspace", "--links", 1, 1, 1, "--artificial-limits",
                                  -60, 60, -90, 90, -90, 90, "--tasks", tmp_path / "t.csv",
                                  "--resolution", 16, "--json"])
    assert code == 0, err
    assert [t["point"] for t in json.loads(out)["tasks"]] == [[2.0, 0.0], [2.2, 0.5]]


def test_analyze_configurations_with_spaces(tmp_path, capsys):
    (tmp_path / "t.csv").write_text("a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n")
    (tmp_path / "q.csv").write_text("0 0.5 0.5\n0.1\t0.2\t0.3\n")
    code, out, err = run(capsys, ["analyze", "--dh", tmp_path / "t.csv", "--task", "planar",
                                  "--configurations", tmp_path / "q.csv", "--json"])
    assert code == 0, err
    assert [s["q"] for s in json.loads(out)["samples"]] == [[0, 0.5, 0.5], [0.1, 0.2, 0.3]]


def test_a_mixed_row_is_one_line(tmp_path, capsys):
    (tmp_path / "t.csv").write_text("2.0 0.0\n2.2 0.5 x\n")
    code, _, err = run(capsys, ["workspace", "--links", 1, 1, 1, "--tasks", tmp_path / "t.csv",
                                "--resolution", 16])
    assert_one_line_error(code, err, "t.csv: line 2 is not a row of numbers")
