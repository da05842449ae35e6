"""``ftdesign analyze`` on robots: --urdf/--dh, JSON document, figures and user errors."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ftdesign.analysis import analyze_configurations
from ftdesign.cli.main import main
from ftdesign.interop import load_urdf
from ftdesign.kinematics import DHLink, DHRobot
from tests._extras import example_urdf, has, reason

PANDA = "{panda}"  # example-robot-data's file, looked up when a test runs
EE = "panda_hand_tcp"


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *args):
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    return json.loads(out)


@pytest.fixture(scope="module")
def planar_dh(tmp_path_factory):
    doc = DHRobot((DHLink(0.3, 0.0, 0.0), DHLink(0.3, 0.0, 0.0), DHLink(0.4, 0.0, 0.0)),
                  name="fig6").to_dict()
    for lk in doc["links"]:
        lk["qlim"] = [-3.0, 3.0]
    path = tmp_path_factory.mktemp("dh") / "fig6.json"
    path.write_text(json.dumps(doc))
    return path


def test_urdf_json_document(capsys, panda_urdf):
    doc = run_json(capsys, "analyze", "--urdf", panda_urdf, "--ee", EE, "--samples", 25,
                   "--seed", 3, "--threshold", 0.01, "--top", 4)
    assert set(doc) >= {"probabilities", "weights", "summary", "samples", "robot", "task"}
    assert len(doc["samples"]) == 25
    assert set(doc["samples"][0]) >= {"q", "fault_tolerance", "worst_case",
                                      "post_failure_sigma_min"}
    assert_allclose(doc["probabilities"], [1 / 7] * 7)
    assert_allclose(sum(doc["weights"]), 1.0)
    assert [j["joint"] for j in doc["robot"]["joints"]] == list(range(1, 8))
    assert doc["summary"]["joints_considered"] == list(range(1, 8))
    assert doc["task"] == {"name": "full", "rows": ["x", "y", "z", "rx", "ry", "rz"],
                           "length_scale": 1.0, "m": 6, "redundancy": 1}
    # the samples agree with the library, in input order
    chain = load_urdf(panda_urdf, EE)
    q = np.array([s["q"] for s in doc["samples"]])
    a = analyze_configurations(chain, q, task="full")
    assert_allclose([s["fault_tolerance"] for s in doc["samples"]], a.analysis.fault_tolerance,
                    atol=1e-12)
    assert_allclose([s["post_failure_sigma_min"] for s in doc["samples"]],
                    a.analysis.post_failure_sigma_min, atol=1e-12)
    best = doc["summary"]["best"]
    assert len(best) == 4 and best[0]["sample_index"] == int(np.argmax(a.analysis.fault_tolerance))
    assert_allclose(doc["optimal_fault_tolerance_per_sigma"], np.sqrt(1 / 7), atol=1e-12)
    assert doc["summary"]["tolerant_fraction"] == pytest.approx(
        np.mean(a.analysis.worst_case >= 0.01))


def test_configurations_file_keeps_input_order(tmp_path, capsys, panda_urdf):
    chain = load_urdf(panda_urdf, EE)
    q = np.random.default_rng(1).uniform(chain.lower, chain.upper, (6, 7))
    np.save(tmp_path / "q.npy", q)
    np.savetxt(tmp_path / "q.csv", q, delimiter=",")
    for f in ("q.npy", "q.csv"):
        doc = run_json(capsys, "analyze", "--urdf", panda_urdf, "--ee", EE, "--task", "position",
                       "--configurations", tmp_path / f)
        assert_allclose([s["q"] for s in doc["samples"]], q, atol=1e-15)
        a = analyze_configurations(chain, q, task="position")
        assert_allclose([s["worst_case"] for s in doc["samples"]], a.analysis.worst_case, atol=1e-12)
        assert doc["configurations"]["kind"] == "file"
    doc = run_json(capsys, "analyze", "--urdf", panda_urdf, "--ee", EE, "--task", "position",
                   "--configurations", tmp_path / "q.csv", "--plot", tmp_path / "figs")
    assert [p.rsplit("/", 1)[-1] for p in doc["figures"]] == [
        "measure_histogram.png", "workspace_map.png", "post_failure_sigma_min.png",
        "along_configurations.png"]


def test_reliability_options(capsys, panda_urdf):
    mtbf = [1000, 2000, 1500, 800, 3000, 3000, 2500]
    doc = run_json(capsys, "analyze", "--urdf", panda_urdf, "--ee", EE, "--samples", 3,
                   "--mtbf", *mtbf, "--mission-time", 500)
    p = 1 - np.exp(-500 / np.array(mtbf, dtype=float))
    assert_allclose(doc["probabilities"], p, rtol=1e-14)
    assert_allclose(doc["weights"], p / p.sum(), rtol=1e-14)
    assert doc["probability_source"]["kind"] == "mtbf"
    doc = run_json(capsys, "analyze", "--urdf", panda_urdf, "--ee", EE, "--samples", 3,
                   "--failure-rates", *(1 / np.array(mtbf, dtype=float)),
                   "--mission-time", 500)
    assert_allclose(doc["probabilities"], p, rtol=1e-12)


def test_dh_task_mask_optimize_and_plots(planar_dh, tmp_path, capsys):
    out = tmp_path / "figs"
    doc = run_json(capsys, "analyze", "--dh", planar_dh, "--task-mask", "x,y", "--samples",
                   400, "--probabilities", 0.2, 0.5, 0.3, "--optimize-pose", 0.45, 0.35, 0,
                   "--starts", 4, "--plot", out)
    assert doc["robot"]["format"] == "dh" and doc["task"]["rows"] == ["x", "y"]
    o = doc["optimization"]
    assert o["constraint"] == "position" and o["gain"] >= 0 and o["position_error"] < 1e-9
    assert o["fault_tolerance"] == pytest.approx(o["start_fault_tolerance"] + o["gain"])
    assert 0 < o["efficiency"] <= 1 and o["efficiency"] == pytest.approx(
        o["fault_tolerance"] / o["bound"])
    names = sorted(p.name for p in out.iterdir())
    assert names == ["measure_histogram.png", "post_failure_sigma_min.png",
                     "workspace_map.png"]
    for p in out.iterdir():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000
    assert sorted(doc["figures"]) == sorted(str(out / n) for n in names)


def test_text_output(capsys, planar_dh):
    code, out, err = run(capsys, "analyze", "--dh", planar_dh, "--task", "planar",
                         "--samples", 50, "--threshold", 0.05)
    assert code == 0, err
    assert "F, eq. (3)" in out and "failure-tolerant fraction" in out and "best #" in out


def _urdf_file(tmp_path, text, name="r.urdf"):
    p = tmp_path / name
    p.write_text(text)
    return p


FLOATING = """<robot name="flying"><link name="b"/><link name="l1"/><link name="l2"/>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="free" type="floating"><parent link="l1"/><child link="l2"/></joint></robot>"""


@pytest.mark.parametrize("args, match", [
    (["--urdf", "{tmp}/bad.urdf", "--ee", "a"], r"bad.urdf: cannot load URDF: Joint \[j\]"),
    (["--urdf", "{tmp}/none.urdf", "--ee", "a"], "none.urdf: no such file"),
    (["--urdf", PANDA, "--ee", "gripper"],
     "end-effector frame 'gripper' does not exist; available link frames include"),
    (["--urdf", "{tmp}/flying.urdf", "--ee", "l2"],
     "joint 'free' on the chain to 'l2' is a FreeFlyer joint; only revolute"),
    (["--urdf", PANDA, "--ee", EE, "--probabilities", "0.1", "0.2", "0.3"],
     r"--probabilities has 3 values but the chain of panda has 7 joints \(panda_joint1"),
    (["--urdf", PANDA, "--ee", EE, "--mtbf", "1", "2", "3", "4", "5", "6", "7"],
     "--mtbf needs --mission-time"),
    (["--urdf", PANDA, "--ee", EE, "--mtbf", "1", "2", "--mission-time", "1"],
     "--mtbf has 2 values but the chain of panda has 7 joints"),
    (["--urdf", PANDA, "--ee", EE, "--mission-time", "5"], "--mission-time goes with --mtbf"),
    (["--urdf", PANDA, "--ee", EE, "--probabilities", "1", "1", "1", "1", "1", "1", "1",
      "--mtbf", "1", "1", "1", "1", "1", "1", "1"], "give only one of --probabilities, --mtbf"),
    (["--urdf", PANDA], "--urdf needs --ee FRAME"),
    (["--urdf", PANDA, "--ee", EE, "--dh", "x.json"], "give either --urdf or --dh"),
    (["--dh", "{tmp}/none.json", "--ee", "tool"], "--ee goes with --urdf"),
    (["--jacobian", "J.json", "--urdf", PANDA], "give either --jacobian or a robot"),
    (["--jacobian", "J.json", "--threshold", "0.1"],
     "--threshold need a robot .--urdf, --mjcf, --xacro, --dh, --design or --links., not "
     "--jacobian"),
    ([], "give --jacobian FILE, or a robot: --urdf, --mjcf or --xacro FILE --ee FRAME, --dh "
         "FILE, --design FILE or --links L1 .. Ln"),
    (["--urdf", PANDA, "--ee", EE, "--samples", "3", "--configurations", "{tmp}/q.csv"],
     "give either --samples or --configurations"),
    (["--urdf", PANDA, "--ee", EE, "--configurations", "{tmp}/q.csv"],
     "q.csv: 2 values per row but the chain has 7 joints"),
    (["--urdf", PANDA, "--ee", EE, "--samples", "0"], "--samples must be at least 1"),
    (["--urdf", PANDA, "--ee", EE, "--failures", "2"],
     "--failures must be between 1 and the degree of redundancy n - m = 1, got 2"),
    (["--urdf", PANDA, "--ee", EE, "--task", "position", "--failures", "5"],
     "--failures must be between 1 and the degree of redundancy n - m = 4, got 5"),
    (["--urdf", PANDA, "--ee", EE, "--task", "position", "--failures", "2",
      "--probabilities", "0", "0", "0", "0", "0", "0", "0.1"],
     "at least 2 joints with a non-zero failure probability"),
    (["--urdf", "{ur5}", "--ee", "tool0"],
     r"task 'full' has 6 rows .* but ur5 has 6 joints"),
    (["--urdf", PANDA, "--ee", EE, "--task-mask", "x,w"], "--task-mask must name distinct rows"),
    (["--urdf", PANDA, "--ee", EE, "--threshold", "-1"], "--threshold must be a non-negative"),
    (["--urdf", PANDA, "--ee", EE, "--length-scale", "0"], "--length-scale must be a positive"),
    (["--urdf", PANDA, "--ee", EE, "--samples", "2", "--optimize-pose", "3", "0", "0"],
     r"target pose \[3.0, 0.0, 0.0\] \(position\) is not reachable"),
    (["--urdf", PANDA, "--ee", EE, "--samples", "2", "--optimize-pose", "3", "0"],
     "target pose must be X Y Z or X Y Z ROLL PITCH YAW"),
    (["--urdf", PANDA, "--ee", EE, "--probabilities", "a", "1", "1", "1", "1", "1", "1"],
     "--probabilities must be numbers"),
])
def test_user_errors_exit_2_one_line(tmp_path, capsys, args, match):
    _urdf_file(tmp_path, '<robot name="x"><link name="a"/><joint name="j" type="revolute">'
                         '<parent link="a"/><child link="b"/></joint></robot>', "bad.urdf")
    _urdf_file(tmp_path, FLOATING, "flying.urdf")
    (tmp_path / "q.csv").write_text("0.1,0.2\n0.3,0.4\n")
    if "--urdf" in args and not has("pinocchio"):
        pytest.skip(reason("pinocchio"))
    robots = {"{panda}": "panda", "{ur5}": "ur5"}
    args = [example_urdf(robots[a]) if a in robots else a.replace("{tmp}", str(tmp_path))
            for a in args]
    code, out, err = run(capsys, "analyze", *args)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ftdesign: error:"), err
    assert re.search(match, lines[0]), lines[0]


def test_help_lists_robot_options(capsys):
    code, out, _ = run(capsys, "analyze", "--help")
    assert code == 0
    for opt in ("--urdf", "--ee", "--dh", "--task", "--task-mask", "--length-scale", "--mtbf",
                "--failure-rates", "--mission-time", "--samples", "--configurations",
                "--optimize-pose", "--threshold", "--plot", "--jacobian", "--json"):
        assert opt in out
