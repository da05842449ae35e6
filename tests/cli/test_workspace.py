"""``ftdesign workspace``: text and JSON output, schema, tasks, optimization, figures and
one-line user errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.ftw.planar import planar_ftw
from ftdesign.schemas import validate

LIMITS = ["--artificial-limits", -60, 60, -90, 90, -90, 90]


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *args):
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")  # validate
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    return doc


@pytest.fixture(scope="module")
def tasks_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("tasks") / "tasks.csv"
    p.write_text("# x, y\n2.0, 0.0\n2.2, 0.5\n")
    return p


def test_json_matches_the_library(capsys):
    doc = run_json(capsys, "workspace", "--links", 1, 1, 1, *LIMITS, "--probabilities",
                   0.2, 0.3, 0.5, "--resolution", 64)
    r = planar_ftw([1, 1, 1], [0.2, 0.3, 0.5], resolution=64,
                   artificial_limits=np.radians([[-60, 60], [-90, 90], [-90, 90]]))
    assert doc["schema"] == "ftdesign/workspace/2" and doc["robot"] == "planar"
    for key in ("pre_failure_area", "ftw_area", "expected_tolerant_area", "expected_fraction",
                "error_estimate"):
        assert doc[key] == pytest.approx(getattr(r, key.replace("_area", "_measure")))
    assert doc["tolerant_area"] == pytest.approx(r.tolerant_measure.tolist())
    assert np.allclose(doc["artificial_limits"], [[-60, 60], [-90, 90], [-90, 90]], atol=1e-12)
    assert doc["resolution"] == 64 and doc["joints"] == [1, 2, 3]
    assert doc["probabilities"] == [0.2, 0.3, 0.5]


def test_text_output(capsys):
    code, out, err = run(capsys, "workspace", "--links", 1, 1, 1, *LIMITS, "--resolution", 32)
    assert code == 0, err
    assert "failure-tolerant area |FTW(A)|" in out and "R/|W|" in out


def test_tasks(capsys, tasks_file):
    doc = run_json(capsys, "workspace", "--links", 1, 1, 1, *LIMITS, "--tasks", tasks_file,
                   "--resolution", 32)
    assert [t["guaranteed"] for t in doc["tasks"]] == [True, False]
    assert doc["tasks"][1]["rho"] == pytest.approx(2 / 3)
    assert doc["task_probability"] == pytest.approx(2 / 3)
    assert doc["all_guaranteed"] is False


def test_optimize_tasks_objective(capsys, tasks_file):
    doc = run_json(capsys, "workspace", "--links", 1, 1, 1, "--optimize-limits", "--objective",
                   "tasks", "--tasks", tasks_file, "--resolution", 32, "--starts", 1,
                   "--seed", 3)
    assert doc["task_probability"] == 1.0 and doc["all_guaranteed"]
    assert doc["optimization"]["objective"] == "tasks"
    assert doc["optimization"]["settings"]["seed"] == 3


def test_planar_design_document_and_plots(capsys, tmp_path):
    code, out, err = run(capsys, "design", "--robot", "planar", "--probabilities", 1, 1, 1,
                         "--json")
    assert code == 0, err
    design = tmp_path / "design.json"
    design.write_text(out)
    doc = run_json(capsys, "workspace", "--design", design, *LIMITS, "--resolution", 48,
                   "--plot", tmp_path / "figs")
    assert doc["links"] == pytest.approx([np.sqrt(2), np.sqrt(2), np.sqrt(2 / 3)])
    assert sorted(p.rsplit("/", 1)[-1] for p in doc["plots"]) == [
        "workspace_reliability.png", "workspace_sets.png"]
    assert all((tmp_path / "figs" / n).stat().st_size > 1000
               for n in ("workspace_sets.png", "workspace_reliability.png"))


@pytest.mark.parametrize("args,message", [
    ([], "give one arm"),
    (["--links", 1, 1, 1, "--dh", "x.json"], "give one arm"),
    (["--links", 1, 1], "3 or 4 link lengths"),
    (["--links", 1, 1, 1, "--artificial-limits", 0, 10], "2 values per joint"),
    (["--links", 1, 1, 1, "--probabilities", 1, 1], "one value per joint"),
    (["--links", 1, 1, 1, *LIMITS, "--optimize-limits"], "not both"),
    (["--links", 1, 1, 1, "--objective", "ftw"], "give --optimize-limits too"),
    (["--links", 1, 1, 1, "--optimize-limits", "--objective", "tasks"], "needs --tasks"),
    (["--links", 1, 1, 1, "--optimize-links"], "goes with --optimize-limits"),
    (["--links", 1, 1, 1, "--joint-limits", -10, 10, -10, 10, -10, 10, *LIMITS],
     "--artificial-limits of joint 1 must lie inside --joint-limits -10 10 (deg), got -60 60"),
    (["--urdf", "x.urdf"], "needs --ee"),
    (["--links", 1, 1, 1, "--ee", "tool"], "--ee goes with --urdf"),
])
def test_user_errors_are_one_line(capsys, args, message):
    code, out, err = run(capsys, "workspace", *args, "--resolution", 8)
    assert code == 2
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_tasks_of_the_wrong_dimension(capsys, tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("1, 2, 3\n")
    code, out, err = run(capsys, "workspace", "--links", 1, 1, 1, "--tasks", p,
                         "--resolution", 8)
    assert code == 2 and "2 coordinates per point" in err


def test_spatial_design_goes_to_the_voxel_code(capsys, tmp_path):
    code, out, err = run(capsys, "design", "--robot", "positioning", "--probabilities",
                         1, 1, 1, 1, "--json")
    assert code == 0, err
    design = tmp_path / "design.json"
    design.write_text(out)
    tasks = tmp_path / "tasks.csv"
    tasks.write_text("0.5, 0.0, 0.4\n")
    doc = run_json(capsys, "workspace", "--design", design, "--resolution", 8, "--tasks",
                   tasks)
    assert doc["robot"] == "spatial" and doc["dimension"] == 3
    assert len(doc["tolerant_area"]) == 4 and len(doc["tasks"]) == 1
    # spatial arms optimize their limits (tests/cli/test_workspace_optimize_spatial.py), not
    # their links
    code, out, err = run(capsys, "workspace", "--design", design, "--optimize-limits",
                         "--optimize-links", "--resolution", 8)
    assert code == 2 and "for planar arms" in err
