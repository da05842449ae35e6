"""``--velocity-limits`` on the command line: the velocity keys of the documents, their
schemas, and one-line refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from ftdesign.cli.main import cli
from ftdesign.velocity import analyze_velocity
from tests._extras import needs_example_robots

jsonschema = pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")

from ftdesign.schemas import validate  # noqa: E402


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_design_reports_the_velocity_measures():
    res = invoke("design", "--robot", "planar", "--probabilities", 1, 1, 1, "--velocity-limits",
                 1, 1.5, 2, "--json")
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    validate(doc)
    assert doc["schema"] == "ftdesign/design/2"
    a = analyze_velocity(doc["jacobian"], [1, 1.5, 2])
    np.testing.assert_allclose(doc["guaranteed_speed"], a.guaranteed_speed, rtol=1e-14)
    assert doc["fault_tolerance_velocity"] == pytest.approx(float(a.fault_tolerance_velocity))
    assert doc["velocity_limits"] == {"lower": [-1.0, -1.5, -2.0], "upper": [1.0, 1.5, 2.0]}
    plain = json.loads(invoke("design", "--robot", "planar", "--probabilities", 1, 1, 1,
                              "--json").output)
    assert "guaranteed_speed" not in plain and set(plain) < set(doc)
    text = invoke("design", "--robot", "planar", "--probabilities", 1, 1, 1,
                  "--velocity-limits", 1, 1.5, 2)
    assert "F_v = 0.824958, worst case 0.707107" in text.output


@pytest.mark.parametrize(("limits", "message"), [
    ([1, 2], "one value per joint \\(3\\)"),
    ([1, -1, 1], "must be >= 0"),
    (["fast", 1, 1], "must be numbers"),
    (["file"], "needs a robot file"),
])
def test_design_refusals(limits, message):
    res = invoke("design", "--robot", "planar", "--probabilities", 1, 1, 1,
                 "--velocity-limits", *limits)
    assert res.exit_code == 2
    assert len(res.output.strip().splitlines()) == 1
    assert __import__("re").search(message, res.output)


def test_analyze_jacobian_velocity_keys(tmp_path):
    path = tmp_path / "J.json"
    path.write_text("[[1, 0, 1], [0, 1, 1]]")
    doc = json.loads(invoke("analyze", "--jacobian", path, "--velocity-limits", 1, 1, 2,
                            "--json").output)
    validate(doc)
    assert doc["schema"] == "ftdesign/analyze/2"
    np.testing.assert_allclose(doc["guaranteed_speed"], [np.sqrt(0.5), np.sqrt(0.5), 1.0])
    assert doc["fault_tolerance_velocity"] == pytest.approx((2 * np.sqrt(0.5) + 1) / 3)
    assert doc["worst_case_velocity"] == pytest.approx(np.sqrt(0.5))
    assert len(doc["limiting_direction"]) == 2
    assert len(doc["guaranteed_speed"]) == len(doc["failure_sets"])
    res = invoke("analyze", "--jacobian", path, "--velocity-limits", "file")
    assert res.exit_code == 2 and "needs a robot file" in res.output


@needs_example_robots
def test_analyze_robot_velocity_keys(panda_urdf):
    args = ("analyze", "--urdf", panda_urdf, "--ee", "panda_hand_tcp", "--task", "position",
            "--samples", 40, "--velocity-limits", "file", "--json")
    streamed = json.loads(invoke(*args).output)
    whole = json.loads(invoke(*args, "--optimize-pose", 0.4, 0.1, 0.5, "--starts", 1).output)
    for doc in (streamed, whole):
        validate(doc)
        assert doc["velocity_limits"]["upper"] == [2.175] * 4 + [2.61] * 3
        assert set(doc["summary"]) >= {"fault_tolerance_velocity", "worst_case_velocity"}
    assert streamed["samples"] == whole["samples"]
    assert streamed["summary"] == {k: v for k, v in whole["summary"].items()}
    q = np.array([s["q"] for s in streamed["samples"]])
    from ftdesign.interop.urdf import load_urdf

    chain = load_urdf(panda_urdf, "panda_hand_tcp")
    a = analyze_velocity(chain.jacobian(q)[:, :3], chain.velocity_limits)
    np.testing.assert_allclose([s["guaranteed_speed"] for s in streamed["samples"]],
                               a.guaranteed_speed, rtol=1e-12, atol=1e-15)
    assert streamed["summary"]["fault_tolerance_velocity"]["median"] == pytest.approx(
        float(np.median(a.fault_tolerance_velocity)))
    text = invoke(*args[:-1]).output
    assert "F_v (speed)" in text


def test_design_with_two_failures():
    res = invoke("design", "--robot", "planar", "--probabilities", 1, 1, 1, 1, "--failures", 2,
                 "--velocity-limits", 1, 1, 1, 1, "--json")
    doc = json.loads(res.output)
    validate(doc)
    assert len(doc["guaranteed_speed"]) == len(doc["failure_sets"]) == 6
    a = analyze_velocity(doc["jacobian"], 1.0, failures=2)
    np.testing.assert_allclose(doc["guaranteed_speed"], a.guaranteed_speed, rtol=1e-12)


@needs_example_robots
def test_analyze_full_task_length_scale(panda_urdf, tmp_path):
    from ftdesign.interop.urdf import load_urdf
    from ftdesign.kinematics import task_jacobian, task_space

    doc = json.loads(invoke("analyze", "--urdf", panda_urdf, "--ee", "panda_hand_tcp",
                            "--samples", 5, "--length-scale", 0.5, "--velocity-limits", 2, 2,
                            2, 2, 3, 3, 3, "--json").output)
    validate(doc)
    chain = load_urdf(panda_urdf, "panda_hand_tcp")
    q = np.array([s["q"] for s in doc["samples"]])
    J = task_jacobian(chain.jacobian(q), task_space("full", length_scale=0.5))
    a = analyze_velocity(J, [2, 2, 2, 2, 3, 3, 3])
    np.testing.assert_allclose([s["guaranteed_speed"] for s in doc["samples"]],
                               a.guaranteed_speed, rtol=1e-12, atol=1e-15)


@needs_example_robots
def test_analyze_plot_adds_the_velocity_figure(panda_urdf, tmp_path):
    res = invoke("analyze", "--urdf", panda_urdf, "--ee", "panda_hand_tcp", "--task",
                 "position", "--samples", 30, "--velocity-limits", "file", "--plot",
                 tmp_path / "figs", "--json")
    doc = json.loads(res.output)
    assert any(f.endswith("velocity_against_sigma.png") for f in doc["figures"])
    assert (tmp_path / "figs" / "velocity_against_sigma.png").stat().st_size > 0


@needs_example_robots
def test_analyze_out_has_the_velocity_columns(panda_urdf, tmp_path):
    out = tmp_path / "cols.npz"
    doc = json.loads(invoke("analyze", "--urdf", panda_urdf, "--ee", "panda_hand_tcp", "--task",
                            "position", "--samples", 30, "--velocity-limits", "file", "--out",
                            out, "--json").output)
    cols = np.load(out)
    np.testing.assert_array_equal(cols["guaranteed_speed"],
                                  [s["guaranteed_speed"] for s in doc["samples"]])
    np.testing.assert_array_equal(cols["velocity_upper"], doc["velocity_limits"]["upper"])
    assert cols["limiting_direction"].shape == (30, 3)
    plain = tmp_path / "plain.npz"
    invoke("analyze", "--urdf", panda_urdf, "--ee", "panda_hand_tcp", "--task", "position",
           "--samples", 30, "--out", plain, "--json")
    assert "guaranteed_speed" not in np.load(plain).files


def test_joint_velocity_adds_the_velocity_jump(capsys, tmp_path):
    """``analyze --jacobian --velocity-limits --joint-velocity``: the jump per failure set,
    as :func:`ftdesign.velocity.velocity_jump` gives it; the document validates."""
    import json

    from ftdesign.cli.main import main
    from ftdesign.schemas import validate
    from ftdesign.velocity import velocity_jump

    f = tmp_path / "J.json"
    f.write_text("[[1, 0, 2], [0, 1, 2]]")
    assert main(["analyze", "--jacobian", str(f), "--velocity-limits", "1", "1", "0.5",
                 "--joint-velocity", "0", "0", "0.5", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    validate(doc)
    expected = velocity_jump([[1, 0, 2], [0, 1, 2]], [0, 0, 0.5], [1, 1, 0.5]).to_dict()
    assert doc["velocity_jump"] == expected
    assert doc["velocity_jump"]["failure_sets"][2]["immediate_jump"] > 1.4


def test_joint_velocity_needs_limits_and_one_value_per_joint(capsys, tmp_path):
    from ftdesign.cli.main import main

    f = tmp_path / "J.json"
    f.write_text("[[1, 0, 2], [0, 1, 2]]")
    assert main(["analyze", "--jacobian", str(f), "--joint-velocity", "0", "0", "1"]) == 2
    assert "needs --velocity-limits" in capsys.readouterr().err
    assert main(["analyze", "--jacobian", str(f), "--velocity-limits", "1", "1", "1",
                 "--joint-velocity", "0", "1"]) == 2
    assert "one value per joint (3), got 2" in capsys.readouterr().err


@needs_example_robots
def test_cli_pose_objective(panda_urdf):
    from ftdesign.cli.main import cli
    from ftdesign.schemas import validate

    res = CliRunner().invoke(cli, ["analyze", "--urdf", panda_urdf, "--ee", "panda_hand_tcp",
                                   "--task", "position", "--samples", "30", "--velocity-limits",
                                   "file", "--optimize-pose", "0.4", "0.1", "0.5", "--starts",
                                   "1", "--pose-objective", "velocity", "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")
    validate(doc)
    o = doc["optimization"]
    assert o["objective"] == "fault_tolerance_velocity"
    assert o["fault_tolerance_velocity"] >= o["start_fault_tolerance_velocity"]
