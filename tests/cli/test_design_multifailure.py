"""``ftdesign design --failures K`` (K > 1): JSON keys, files, realization, exit codes.

Covers the spatial positioning acceptance case of Section III.D.2 end to end: two failures
of a 5R positioning robot, designed, realized as a DH robot and checked on that robot
(its Jacobian by roboticstoolbox-python, its URDF by pinocchio).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.cli._design_multi import run
from ftdesign.cli._design_options import DesignOptions
from ftdesign.cli.main import main
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.measures import post_failure_sigma_min
from ftdesign.multifailure import RM4R_WEIGHTED, RM4R_WORST
from ftdesign.multifailure.realized import end_effector_axis_distances
from ftdesign.realize import realize_planar

ATOL_REALIZATION = 1e-9


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_fig3a_json(capsys):
    doc = _json(capsys, ["design", "--robot", "planar", "--probabilities", "0.1", "0.1", "0.1",
                         "0.1", "--failures", "2", "--starts", "4", "--json"])
    assert doc["robot"] == "planar"
    assert doc["objective"]["kind"] == "weighted"
    assert doc["objective"]["value"] == pytest.approx(RM4R_WEIGHTED, abs=1e-8)
    assert doc["objective"]["failures"] == doc["failures"] == 2
    assert doc["fault_tolerance"] == doc["objective"]["value"]
    assert doc["worst_case_possible"] == pytest.approx(RM4R_WORST, abs=1e-6)
    assert doc["worst_case"] == doc["worst_case_possible"]  # every pair can fail
    assert len(doc["failure_sets"]) == 6
    assert {tuple(f["joints"]) for f in doc["failure_sets"]} == {
        (1, 2), (1, 3), (1, 4), (2, 3), (2, 4), (3, 4)}
    for f in doc["failure_sets"]:
        assert set(f) == {"joints", "weight", "sigma_min"}
        assert f["weight"] == pytest.approx(1 / 6, abs=1e-15)
    J = np.array(doc["jacobian"])
    assert np.max(np.abs(J @ J.T - np.eye(2))) <= 1e-10
    assert np.max(np.abs(np.linalg.norm(J, axis=0) - 1 / np.sqrt(2))) <= 1e-4
    assert doc["verification_error"] <= ATOL_REALIZATION
    for key in ("dh", "q", "base", "tool", "link_lengths"):
        assert key in doc


def test_fig3b_json_end_effector_on_both_axes(capsys):
    doc = _json(capsys, ["design", "--robot", "planar", "--probabilities", "1", "0", "1", "0",
                         "--failures", "2", "--json"])
    assert doc["objective"]["method"] == "closed form: certain failures"
    assert doc["objective"]["value"] == pytest.approx(1.0, abs=1e-12)
    d = np.array(doc["axis_distances"])
    assert np.max(d[[0, 2]]) <= 1e-12
    assert np.min(d[[1, 3]]) >= 0.5
    f13 = next(f for f in doc["failure_sets"] if f["joints"] == [1, 3])
    assert f13["weight"] == 1.0 and f13["sigma_min"] == pytest.approx(1.0, abs=1e-12)
    # issue 11: over the one pair that can fail the robot keeps sigma_min = 1; over all
    # pairs it does not ({2, 4} leaves only the zero columns 1 and 3)
    assert doc["worst_case_possible"] == pytest.approx(1.0, abs=1e-12)
    assert doc["worst_case"] == pytest.approx(0.0, abs=1e-12)


def test_worst_objective_and_seed_are_reported(capsys):
    doc = _json(capsys, ["design", "--robot", "planar", "--probabilities", "1", "1", "1", "1",
                         "--failures", "2", "--objective", "worst", "--seed", "3",
                         "--starts", "3", "--json"])
    assert doc["objective"]["kind"] == "worst"
    assert doc["objective"]["seed"] == 3 and doc["objective"]["starts"] == 3
    assert len(doc["objective"]["start_values"]) == 3
    assert doc["objective"]["value"] == pytest.approx(RM4R_WORST, abs=1e-8)


def test_positioning_5r_two_failures_end_to_end(tmp_path):
    """n = 5 positioning robot, two failures: designed, realized, verified on the robot."""
    pin = pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")

    p = (0.05, 0.1, 0.15, 0.2, 0.1)
    urdf, plot = tmp_path / "r.urdf", tmp_path / "r.png"
    doc = run(DesignOptions(robot="positioning", probabilities=p, failures=2, starts=8,
                            seed=1, urdf=str(urdf), plot=str(plot)))
    assert doc["robot"] == "positioning" and doc["verification_error"] <= ATOL_REALIZATION
    J = np.array(doc["jacobian"])
    assert np.max(np.abs(J @ J.T - np.eye(3))) <= 1e-10
    # Independent oracle: roboticstoolbox's jacob0 of the DH table at the design q.
    links = [rtb.RevoluteDH(a=lk["a"], alpha=lk["alpha"], d=lk["d"], offset=lk["offset"])
             for lk in doc["dh"]]
    robot = rtb.DHRobot(links, base=np.array(doc["base"]), tool=np.array(doc["tool"]))
    J_rtb = robot.jacob0(np.array(doc["q"]))[:3]
    assert np.max(np.abs(J_rtb - J)) <= ATOL_REALIZATION
    smin = post_failure_sigma_min(J_rtb, 2)
    reported = np.array([f["sigma_min"] for f in doc["failure_sets"]])
    assert np.max(np.abs(smin - reported)) <= 1e-8
    assert doc["post_failure_sigma_min"] == reported.tolist()
    w = np.array([f["weight"] for f in doc["failure_sets"]])
    assert doc["objective"]["value"] == pytest.approx(smin @ w, abs=1e-8)
    # The axis distances measured on the robot are the column norms.
    assert np.max(np.abs(np.array(doc["axis_distances"]) - np.linalg.norm(J, axis=0))) <= 1e-9
    # The URDF loads in pinocchio and has the same Jacobian (position rows, world frame).
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    q = np.array(doc["q"])
    qp = np.ravel(np.column_stack([np.cos(q), np.sin(q)])) if model.nq == 10 else q
    fid = model.getFrameId("tool")
    pin.computeJointJacobians(model, data, qp)
    pin.updateFramePlacements(model, data)
    J_pin = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    assert np.max(np.abs(np.asarray(J_pin)[:3] - J)) <= ATOL_REALIZATION
    assert plot.stat().st_size > 10_000
    assert doc["urdf"] == str(urdf) and doc["plot"] == str(plot)


def test_family_member_order_renumbers_failure_sets():
    doc = run(DesignOptions(robot="planar", probabilities=(1, 0, 1, 0), failures=2,
                            signs=(1, -1, 1, 1), order=(2, 1, 3, 4)))
    # New joint 1 is old joint 2, so the certain pair {1, 3} becomes {2, 3}.
    sure = [f["joints"] for f in doc["failure_sets"] if f["weight"] == 1.0]
    assert sure == [[2, 3]]
    assert np.max(np.array(doc["axis_distances"])[[1, 2]]) <= 1e-12
    assert doc["probabilities"] == [0.0, 1.0, 1.0, 0.0]


def test_axis_distances_against_planar_geometry():
    d = realize_planar(np.array([[0.0, 0.6, 0.0, 0.8], [0.0, 0.8, 0.0, -0.6]]))
    dist = end_effector_axis_distances(d)
    assert np.max(np.abs(dist - [0.0, 1.0, 0.0, 1.0])) <= 1e-12
    bent = DHRobot((DHLink(1.0, 0.0, 0.0), DHLink(1.0, 0.0, 0.0)))

    class _D:  # a robot at q = (0, 90 deg): tip at (1, 1)
        robot, q = bent, np.array([0.0, np.pi / 2])

    assert np.max(np.abs(end_effector_axis_distances(_D) - [np.sqrt(2), 1.0])) <= 1e-12


def test_text_output(capsys):
    assert main(["design", "--robot", "planar", "--probabilities", "1", "0", "1", "0",
                 "--failures", "2"]) == 0
    out = capsys.readouterr().out
    assert "planar 4R design" in out and "fault tolerance F = 1" in out


@pytest.mark.parametrize("argv,match", [
    (["--probabilities", "1", "1", "1", "1", "--failures", "3"],
     "failures must be between 1 and the degree of redundancy n - m = 2, got 3"),
    (["--probabilities", "1", "0", "0", "0", "--failures", "2"],
     "at least 2 joints with a non-zero failure probability"),
    (["--probabilities", "1", "1", "1", "1", "--failures", "2", "--plot", "x.gif"],
     "--plot must name a .png, .svg or .pdf file"),
    (["--probabilities", "1", "1", "1", "1", "--failures", "2", "--objective", "mean"],
     "Invalid value for '--objective'"),
    (["--probabilities", "1", "1", "1", "-1", "--failures", "2"],
     "must be non-negative"),
])
def test_cli_errors_exit_2(capsys, argv, match):
    assert main(["design", "--robot", "planar", *argv]) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1


def test_runner_rejects_spatial_and_bad_order():
    from ftdesign.cli._common import UsageFailure

    with pytest.raises(UsageFailure, match="designs planar or positioning robots"):
        run(DesignOptions(robot="spatial", probabilities=(1,) * 8, failures=2))
    with pytest.raises(UsageFailure, match="1-based joint numbers"):
        run(DesignOptions(robot="planar", probabilities=(1,) * 4, failures=2,
                          order=(0, 1, 2, 3)))
    with pytest.raises(UsageFailure, match=r"--plot must name a \.png"):
        run(DesignOptions(robot="planar", probabilities=(1,) * 4, failures=2, plot="a.txt"))
