"""``ftdesign task`` on spatial arms: --dh and --urdf, --task position|full, both bounds in
the JSON document (schema ftdesign/task/1), one-line errors."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.interop.dh import load_dh
from tests.cli.test_task import run_json

#: A spatial 5R arm (standard DH a, alpha, d, offset, qmin, qmax; radians).
DH_5R = ("a,alpha,d,offset,qmin,qmax\n"
         "0,1.5707963267948966,0.4,0,-3,3\n"
         "0.5,0,0,0,-3,3\n"
         "0.4,1.5707963267948966,0.05,0,-3,3\n"
         "0,-1.5707963267948966,0.3,0,-3,3\n"
         "0.15,0,0,0,-3,3\n")

Q0 = np.array([0.3, 0.5, -0.9, 0.6, 0.4])


@pytest.fixture
def dh_arm(tmp_path):
    f = tmp_path / "arm5.csv"
    f.write_text(DH_5R)
    chain = load_dh(f)
    x0 = chain.forward_kinematics(Q0)[:3, 3]
    X = x0 + np.linspace(0.0, 1.0, 6)[:, None] * [0.1, -0.06, 0.04]
    p = tmp_path / "path.csv"
    np.savetxt(p, X, delimiter=",")
    return f, p, X, chain


def test_plan_and_evaluate_a_dh_arm(capsys, tmp_path, dh_arm):
    f, p, X, chain = dh_arm
    doc = run_json(capsys, "--dh", str(f), "--path", str(p), "--self-motion-samples", "3",
                   "--probabilities", "0.1", "0.2", "0.3", "0.2", "0.2", "--seed", "2")
    assert doc["robot"] == "spatial" and doc["mode"] == "plan" and doc["seed"] == 2
    assert doc["probability_lower"] == doc["probability_of_completion"]
    assert 0 <= doc["probability_lower"] <= doc["probability_upper"] <= 1
    q = np.array(doc["trajectory"])
    assert np.abs(chain.forward_kinematics(q)[:, :3, 3] - X).max() < 1e-6
    low = np.array(doc["recoverable"]["lower"])
    up = np.array(doc["recoverable"]["upper"])
    assert low.shape == up.shape == (6, 5) and np.all(low <= up)
    w = np.array([r["weight"] for r in doc["per_joint"]])
    tau = np.array(doc["segment_weights"])
    assert doc["probability_lower"] == pytest.approx(tau @ low[:-1] @ w, abs=1e-12)
    assert doc["probability_upper"] == pytest.approx(tau @ up[:-1] @ w, abs=1e-12)
    assert {(e["joint"], e["waypoint"]) for e in doc["failures"]} == {
        (i + 1, k + 1) for k, i in np.argwhere(low == 0)}
    traj = tmp_path / "q.csv"
    np.savetxt(traj, q, delimiter=",")
    ev = run_json(capsys, "--dh", str(f), "--path", str(p), "--self-motion-samples", "3",
                  "--trajectory", str(traj), "--probabilities", "0.1", "0.2", "0.3", "0.2",
                  "0.2", "--seed", "2")
    assert ev["mode"] == "evaluate"
    assert ev["probability_lower"] == pytest.approx(doc["probability_lower"], abs=1e-12)
    assert ev["plan_gain"] >= -1e-12


def test_panda_position_task_end_to_end(capsys, tmp_path, panda_urdf):
    from ftdesign.interop import load_urdf

    chain = load_urdf(panda_urdf, "panda_hand_tcp")
    x0 = chain.forward_kinematics([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.78])[:3, 3]
    p = tmp_path / "seam.csv"
    np.savetxt(p, x0 + np.linspace(0, 1, 8)[:, None] * [0.2, 0.1, -0.05], delimiter=",")
    doc = run_json(capsys, "--urdf", panda_urdf, "--ee", "panda_hand_tcp", "--task",
                   "position", "--path", str(p), "--self-motion-samples", "3")
    assert doc["input"] == {"urdf": panda_urdf, "ee": "panda_hand_tcp"}
    assert 0 <= doc["probability_lower"] <= doc["probability_upper"] <= 1
    assert doc["reach_radius"] > 0.5 and doc["joint_units"] == ["deg"] * 7
    assert main(["task", "--urdf", panda_urdf, "--ee", "panda_hand_tcp", "--path", str(p),
                 "--self-motion-samples", "3"]) == 0
    assert "P(complete) lies in" in capsys.readouterr().out


def test_full_task_reads_poses(capsys, tmp_path, dh_arm):
    f, _, X, _ = dh_arm
    p = tmp_path / "poses.csv"
    np.savetxt(p, np.hstack([X, np.zeros((len(X), 3))]), delimiter=",")
    assert main(["task", "--dh", str(f), "--task", "full", "--path", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    # a 5R arm cannot hold a fixed orientation along the path: its first pose is out of reach
    assert "\n" not in err and "waypoint 1" in err


@pytest.mark.parametrize(("extra", "message"), [
    (["--task", "full"], "6 coordinates"),
])
def test_spatial_user_errors_are_one_line(capsys, tmp_path, dh_arm, extra, message):
    f, p, _, _ = dh_arm
    args = [a.format(tmp=tmp_path) for a in extra]
    assert main(["task", "--dh", str(f), "--path", str(p), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_artificial_limits_hold_the_plan_and_rates_give_mission_bounds(capsys, dh_arm):
    f, p, _, _ = dh_arm
    A = ["-170", "170", "-30", "90", "-120", "0", "-170", "170", "-170", "170"]
    doc = run_json(capsys, "--dh", str(f), "--path", str(p), "--self-motion-samples", "3",
                   "--artificial-limits", *A, "--failure-rates", "1e-3", "1e-3", "2e-3",
                   "1e-3", "1e-3", "--duration", "10")
    q = np.degrees(np.array(doc["trajectory"]))
    lo, hi = np.array(A, dtype=float).reshape(5, 2).T
    assert np.all(q >= lo - 1e-6) and np.all(q <= hi + 1e-6)
    assert doc["artificial_limits"][1] == [-30.0, 90.0]
    m = doc["mission"]
    assert m["completion"] == doc["probability_lower"]
    assert m["success"] == pytest.approx(m["no_failure"] + m["one_failure"]
                                         * doc["probability_lower"], abs=1e-12)


def test_mjcf_arm_with_a_prismatic_joint(capsys, tmp_path):
    pytest.importorskip("mujoco", reason="needs pip install ftdesign[mjcf] (mujoco)")
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[mjcf] (pinocchio)")
    from ftdesign.interop.arm import RobotInput, load_arm
    from tests.interop.test_mjcf import ARM

    f = tmp_path / "arm.xml"
    f.write_text(ARM)
    arm = load_arm(RobotInput(mjcf=str(f), ee="tcp"))
    assert "prismatic" in arm.joint_types
    q = np.clip(np.full(arm.n, 0.3), *arm.physical_limits.T)
    x0 = arm.chain.forward_kinematics(q)[:3, 3]
    p = tmp_path / "p.csv"
    np.savetxt(p, x0 + np.linspace(0, 1, 6)[:, None] * [0.05, 0.03, -0.02], delimiter=",")
    doc = run_json(capsys, "--mjcf", str(f), "--ee", "tcp", "--path", str(p),
                   "--self-motion-samples", "3")
    j = arm.joint_types.index("prismatic")
    assert doc["joint_units"][j] == "m"
    assert doc["max_step"][j] == pytest.approx(np.radians(10.0))  # metres
    assert 0 <= doc["probability_lower"] <= doc["probability_upper"] <= 1
    traj = np.array(doc["trajectory"])
    assert np.all(traj >= arm.physical_limits[:, 0] - 1e-9)
    assert np.all(traj <= arm.physical_limits[:, 1] + 1e-9)


def test_plot_writes_the_path_the_strip_chart_and_the_convergence(capsys, tmp_path, dh_arm):
    from ftdesign.plotting.completion import plot_completion_convergence
    from ftdesign.report import lint_figure

    f, p, _, _ = dh_arm
    out = tmp_path / "figs"
    doc = run_json(capsys, "--dh", str(f), "--path", str(p), "--self-motion-samples", "2",
                   "--plot", str(out))
    assert sorted(x.name for x in out.iterdir()) == ["task_convergence.png", "task_path.png",
                                                      "task_recoverable.png"]
    assert len(doc["plots"]) == 3
    c = doc["convergence"]
    # 1/4 and 1/2 of 2 samples are 2 too: one plan each of 2 and 4 samples
    assert c["samples"] == [2, 4]
    lower, upper = np.array(c["probability"]), np.array(c["probability_upper"])
    assert lower[0] == doc["probability_lower"] and upper[0] == doc["probability_upper"]
    assert np.all(lower <= upper) and np.all(np.diff(lower) >= -1e-12)  # nested samples
    ax = plot_completion_convergence(c["samples"], lower, upper=upper)
    assert lint_figure(ax.figure) == []


def test_place_moves_a_spatial_path_rigidly_and_never_loses(capsys, dh_arm):
    f, p, X, chain = dh_arm
    args = ["--dh", str(f), "--path", str(p), "--self-motion-samples", "2", "--seed", "4"]
    doc = run_json(capsys, *args, "--place", "--starts", "1", "--place-budget", "3")
    pl = doc["placement"]
    assert len(pl["centre"]) == 3 and pl["budget"] == 3 and pl["evaluations"] <= 3
    assert pl["seed"] == doc["seed"] == 4 and pl["coarse_samples"] == 2
    unplaced = run_json(capsys, *args)
    assert pl["baseline"] == unplaced["probability_lower"]
    assert doc["probability_lower"] == pl["probability"] >= pl["baseline"]
    assert pl["gain"] == pytest.approx(pl["probability"] - pl["baseline"], abs=1e-12)
    W = np.array(doc["waypoints"])
    np.testing.assert_allclose(W.mean(axis=0), pl["centre"], atol=1e-12)
    dist = np.linalg.norm(W[:, None] - W[None], axis=-1)
    np.testing.assert_allclose(dist, np.linalg.norm(X[:, None] - X[None], axis=-1),
                               atol=1e-12)
    q = np.array(doc["trajectory"])
    assert np.abs(chain.forward_kinematics(q)[:, :3, 3] - W).max() < 1e-6
    assert main(["task", *args, "--place", "--starts", "1", "--place-budget", "3"]) == 0
    assert "turned" in capsys.readouterr().out


def test_place_budget_goes_with_place(capsys, dh_arm):
    f, p, _, _ = dh_arm
    assert main(["task", "--dh", str(f), "--path", str(p), "--place-budget", "3"]) == 2
    err = capsys.readouterr().err.strip()
    assert "--place-budget goes with --place" in err and "\n" not in err
