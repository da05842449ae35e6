"""``ftdesign task``: plan and evaluate, the JSON contract, figures, mission success, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.completion import forward_points
from ftdesign.schemas import validate

LINKS = ["1", "0.8", "0.5"]


@pytest.fixture
def path_csv(tmp_path):
    s = np.linspace(0, 1, 30)
    X = np.stack([2.0 - 2.5 * s, 0.3 + 1.2 * np.sin(np.pi * s)], axis=1)
    f = tmp_path / "path.csv"
    np.savetxt(f, X, delimiter=",")
    return f, X


def run_json(capsys, *args):
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")  # validate
    code = main(["task", *args, "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    doc = json.loads(out.out)
    validate(doc)
    return doc


def test_plan_document_tracks_the_path_and_validates(capsys, path_csv):
    f, X = path_csv
    doc = run_json(capsys, "--links", *LINKS, "--path", str(f), "--max-step", "15",
                   "--self-motion-samples", "90", "--probabilities", "0.2", "0.3", "0.5")
    assert doc["schema"] == "ftdesign/task/1" and doc["mode"] == "plan"
    q = np.array(doc["trajectory"])
    np.testing.assert_allclose(forward_points([1, 0.8, 0.5], q), X, atol=1e-9)
    S = np.array(doc["recoverable"])
    assert S.shape == (30, 3) and S[-1].all()
    w = np.array([r["weight"] for r in doc["per_joint"]])
    tau = np.array(doc["segment_weights"])
    assert doc["probability_of_completion"] == pytest.approx(tau @ S[:-1] @ w, abs=1e-12)
    assert doc["plan_value"] == pytest.approx(doc["probability_of_completion"], abs=1e-12)
    lost = {(e["joint"], e["waypoint"]) for e in doc["failures"]}
    assert lost == {(i + 1, k + 1) for k, i in np.argwhere(S == 0)}
    assert doc["joint_units"] == ["deg"] * 3 and doc["max_step"] == [15.0] * 3


def test_evaluating_a_trajectory_reports_the_plans_gain(capsys, tmp_path, path_csv):
    f, _ = path_csv
    base = ["--links", *LINKS, "--path", str(f), "--max-step", "15",
            "--self-motion-samples", "90"]
    naive = run_json(capsys, *base, "--probabilities", "1", "0", "0")  # a different plan
    traj = tmp_path / "q.csv"
    np.savetxt(traj, np.array(naive["trajectory"]), delimiter=",")
    doc = run_json(capsys, *base, "--trajectory", str(traj))
    assert doc["mode"] == "evaluate"
    assert doc["plan_gain"] >= -1e-12
    assert doc["plan_probability"] == pytest.approx(doc["probability_of_completion"]
                                                    + doc["plan_gain"], abs=1e-12)


def test_mission_success_from_failure_rates(capsys, path_csv):
    f, _ = path_csv
    doc = run_json(capsys, "--links", *LINKS, "--path", str(f), "--max-step", "15",
                   "--self-motion-samples", "90", "--failure-rates", "1e-3", "1e-3", "2e-3",
                   "--duration", "10")
    m = doc["mission"]
    assert m["success"] == pytest.approx(m["no_failure"] + m["one_failure"]
                                         * doc["probability_of_completion"], abs=1e-12)
    assert m["neglected"]
    assert doc["probability_source"]["kind"] == "failure_rates"


def test_plot_writes_the_three_figures(capsys, tmp_path, path_csv):
    f, _ = path_csv
    out = tmp_path / "figs"
    doc = run_json(capsys, "--links", *LINKS, "--path", str(f), "--max-step", "15",
                   "--self-motion-samples", "48", "--plot", str(out))
    names = sorted(p.name for p in out.iterdir())
    assert names == ["task_convergence.png", "task_path.png", "task_recoverable.png"]
    assert len(doc["plots"]) == 3


@pytest.mark.parametrize(("args", "message"), [
    (["--links", "1", "1", "1", "1", "1"], "3 or 4 joints"),
    (["--links", "1", "1"], "3 or 4 joints"),
    (["--links", *LINKS, "--mtbf", "1", "2", "3"], "--mtbf needs --duration"),
    (["--links", *LINKS, "--duration", "3"], "--duration goes with --mtbf or --failure-rates"),
    (["--links", *LINKS, "--max-step", "-1"], "--max-step must be a positive angle"),
    (["--links", *LINKS, "--trajectory", "{bad}"], "must hold one row of 3 joint values"),
])
def test_user_errors_are_one_line(capsys, tmp_path, path_csv, args, message):
    f, _ = path_csv
    dh = tmp_path / "arm.csv"
    dh.write_text("a,alpha,d,offset\n0.5,0,0,0\n0.5,1.5707963,0,0\n0.5,0,0,0\n")
    bad = tmp_path / "bad.csv"
    np.savetxt(bad, np.zeros((3, 3)), delimiter=",")
    args = [a.format(dh=dh, bad=bad) for a in args]
    assert main(["task", *args, "--path", str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_a_path_of_the_wrong_shape_is_refused(capsys, tmp_path):
    f = tmp_path / "p.csv"
    np.savetxt(f, np.zeros((4, 5)), delimiter=",")
    assert main(["task", "--links", *LINKS, "--path", str(f)]) == 2
    assert "2 coordinates" in capsys.readouterr().err


def test_place_moves_the_path_and_never_loses(capsys, path_csv):
    f, _ = path_csv
    doc = run_json(capsys, "--links", *LINKS, "--path", str(f), "--max-step", "15",
                   "--self-motion-samples", "48", "--place", "--starts", "1", "--seed", "3")
    pl = doc["placement"]
    assert pl["probability"] >= pl["baseline"] - 1e-12
    assert doc["probability_of_completion"] == pytest.approx(pl["probability"], abs=1e-12)
    X = np.array(doc["waypoints"])
    np.testing.assert_allclose(X.mean(axis=0), pl["centre"], atol=1e-12)
    np.testing.assert_allclose(forward_points([1, 0.8, 0.5], np.array(doc["trajectory"])), X,
                               atol=1e-9)


def test_place_budget_caps_the_planar_search(capsys, path_csv):
    f, _ = path_csv
    doc = run_json(capsys, "--links", *LINKS, "--path", str(f), "--max-step", "15",
                   "--self-motion-samples", "48", "--place", "--starts", "3",
                   "--place-budget", "5")
    pl = doc["placement"]
    assert pl["budget"] == 5 and pl["evaluations"] == 5 and "coarse_samples" not in pl
    # the first start's pattern search alone needs more than 5 plans: the others never run
    assert len(pl["starts"]) == 1
    assert pl["probability"] >= pl["baseline"] - 1e-12


@pytest.mark.parametrize(("args", "message"), [
    (["--seed", "1"], "--seed goes with --place"),
    (["--starts", "2"], "--starts goes with --place"),
    (["--place-budget", "2"], "--place-budget goes with --place"),
    (["--place", "--trajectory", "q.csv"], "give either --trajectory or --place"),
])
def test_placement_options_without_effect_are_refused(capsys, path_csv, args, message):
    f, _ = path_csv
    assert main(["task", "--links", *LINKS, "--path", str(f), *args]) == 2
    assert message in capsys.readouterr().err
