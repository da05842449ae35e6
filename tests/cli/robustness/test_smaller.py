"""Class 7 of issue 12: the smaller defects, each a traceback or a misleading message."""

from __future__ import annotations

import builtins
import json

import pytest

from ._helpers import assert_one_line_error, run


def test_feasibility_plot_of_one_sample(tmp_path, capsys):
    plot = tmp_path / "f.png"
    code, _, err = run(capsys, ["feasibility-7r", "--samples", "1", "--starts", "2",
                                "--nearest-starts", "1", "--plot", plot])
    assert code == 0, err
    assert plot.stat().st_size > 0


@pytest.mark.parametrize("joints", ["9", "12"])
def test_feasibility_joints_beyond_the_solver_is_one_line(capsys, joints):
    code, _, err = run(capsys, ["feasibility-7r", "--joints", joints, "--samples", "1",
                                "--starts", "1", "--nearest-starts", "1"])
    assert_one_line_error(code, err, "--joints", "8")
    assert "Method 'lm'" not in err


def test_design_spatial_beyond_the_solver_is_one_line(capsys):
    code, _, err = run(capsys, ["design", "--robot", "spatial", "--probabilities",
                                *["1"] * 9, "--starts", "1"])
    assert_one_line_error(code, err, "8")
    assert "Method 'lm'" not in err


def test_backend_numba_without_numba_names_the_extra(capsys, monkeypatch):
    real_import = builtins.__import__

    def no_numba(name, *args, **kwargs):
        if name == "numba" or name.startswith("numba."):
            raise ModuleNotFoundError("No module named 'numba'", name="numba")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_numba)
    code, _, err = run(capsys, ["sweep", "--step", "0.5", "--points", "10",
                                "--manifold-samples", "8", "--workers", "1",
                                "--backend", "numba"])
    assert_one_line_error(code, err, "numba", "ftdesign[fast]")


@pytest.mark.parametrize("only", ["IV.Z", "III.A.9", "IX", "III.E"])
def test_reproduce_only_must_match_a_row(tmp_path, capsys, only):
    code, _, err = run(capsys, ["reproduce", "--quick", "--only", only, "--out",
                                tmp_path / "r"])
    assert_one_line_error(code, err, "--only", only)
    assert not (tmp_path / "r").exists()


def test_reproduce_only_accepts_a_published_subsection(tmp_path, capsys):
    code, _, err = run(capsys, ["reproduce", "--quick", "--only", "III.B.1", "--out",
                                tmp_path / "r", "--json"])
    assert code in (0, 1), err  # 1 means a row did not reproduce, not a refusal
    assert "error" not in err


@pytest.mark.parametrize("doc", [{"q": [[0, 0, 0]]}, {}, {"configurations": [[0, 0]]}])
def test_configurations_json_object_says_what_shape(tmp_path, capsys, doc):
    (tmp_path / "robot.csv").write_text("a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n")
    (tmp_path / "q.json").write_text(json.dumps(doc))
    code, _, err = run(capsys, ["analyze", "--dh", tmp_path / "robot.csv", "--task", "planar",
                                "--configurations", tmp_path / "q.json"])
    line = assert_one_line_error(code, err, "q.json", "list of rows")
    assert "key None" not in line
