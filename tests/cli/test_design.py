"""``ftdesign design``: JSON contract, roboticstoolbox contract, files, dispatch, errors."""

from __future__ import annotations

import json
import sys
import types

import numpy as np
import pytest

from ftdesign import isotropic_design, isotropic_jacobian
from ftdesign.cli._design_options import DesignOptions
from ftdesign.cli.main import main
from ftdesign.paper_data import FIG1_LINK_LENGTHS
from ftdesign.tolerances import ATOL_REALIZATION

KEYS = {"robot", "jacobian", "weights", "post_failure_sigma_min", "fault_tolerance", "dh",
        "q", "base", "tool"}


def run_json(capsys, *args):
    assert main(["design", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def rtb_task_jacobian(doc):
    """The issue's contract, verbatim: DHRobot([RevoluteDH(...)], base=SE3(base),
    tool=SE3(tool)).jacob0(q) restricted to the task rows."""
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    from spatialmath import SE3

    robot = rtb.DHRobot(
        [rtb.RevoluteDH(a=lk["a"], alpha=lk["alpha"], d=lk["d"], offset=lk["offset"])
         for lk in doc["dh"]],
        base=SE3(np.array(doc["base"])), tool=SE3(np.array(doc["tool"])))
    rows = {"planar": [0, 1], "positioning": [0, 1, 2]}[doc["robot"]]
    return robot.jacob0(np.array(doc["q"]))[rows]


@pytest.mark.parametrize("robot,p", [("planar", ["1", "1", "1"]),
                                     ("planar", ["0.1", "0.5", "0.2", "0.2"]),
                                     ("positioning", ["0.25"] * 4),
                                     ("positioning", ["0.1", "0.3", "0.2", "0.4", "0"])])
def test_json_keys_and_rtb_contract(capsys, robot, p):
    doc = run_json(capsys, "--robot", robot, "--probabilities", *p)
    assert KEYS <= set(doc)
    assert ("link_lengths" in doc) == (robot == "planar")
    assert doc["robot"] == robot
    assert set(doc["dh"][0]) == {"a", "alpha", "d", "offset"}
    np.testing.assert_allclose(rtb_task_jacobian(doc), doc["jacobian"], atol=ATOL_REALIZATION)
    probs = np.array(p, dtype=float)
    np.testing.assert_allclose(doc["weights"], probs / probs.sum(), atol=1e-15)
    m = {"planar": 2, "positioning": 3}[robot]
    if len(p) == m + 1:  # one degree of redundancy: eq. (15), F = ||w||
        np.testing.assert_allclose(doc["post_failure_sigma_min"],
                                   probs / np.linalg.norm(probs), atol=1e-12)
        np.testing.assert_allclose(doc["fault_tolerance"], np.linalg.norm(probs / probs.sum()),
                                   atol=1e-12)
    else:  # eq. (29): the realized robot keeps the optimum of the Jacobian
        d = isotropic_design(m, probs)
        np.testing.assert_allclose(doc["post_failure_sigma_min"], d.post_failure_sigma_min,
                                   atol=1e-12)
        assert doc["fault_tolerance"] == pytest.approx(d.fault_tolerance, abs=1e-12)


def test_fig1_joint3_link_lengths_and_sigma(capsys):
    doc = run_json(capsys, "--robot", "planar", "--probabilities", "0", "0", "1")
    np.testing.assert_allclose(doc["link_lengths"], FIG1_LINK_LENGTHS["joint 3"], atol=1e-12)
    doc = run_json(capsys, "--robot", "planar", "--probabilities", "0", "0", "1",
                   "--sigma", "2")
    np.testing.assert_allclose(doc["link_lengths"], 2 * np.array(FIG1_LINK_LENGTHS["joint 3"]),
                               atol=1e-12)
    np.testing.assert_allclose(rtb_task_jacobian(doc), doc["jacobian"], atol=ATOL_REALIZATION)


def test_signs_and_order(capsys):
    base = run_json(capsys, "--robot", "planar", "--probabilities", "0.2", "0.3", "0.5")
    doc = run_json(capsys, "--robot", "planar", "--probabilities", "0.2", "0.3", "0.5",
                   "--signs", "1", "-1", "1", "--order", "3", "1", "2")
    J0 = np.array(base["jacobian"])
    np.testing.assert_allclose(doc["jacobian"], (J0 * [1, -1, 1])[:, [2, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(doc["probabilities"], [0.5, 0.2, 0.3])
    assert doc["order"] == [3, 1, 2] and doc["signs"] == [1, -1, 1]
    assert doc["fault_tolerance"] == pytest.approx(base["fault_tolerance"], abs=1e-12)
    np.testing.assert_allclose(rtb_task_jacobian(doc), doc["jacobian"], atol=ATOL_REALIZATION)


def test_worst_objective_uses_equal_null_space(capsys):
    doc = run_json(capsys, "--robot", "planar", "--probabilities", "0.7", "0.2", "0.1",
                   "--objective", "worst")
    np.testing.assert_allclose(doc["post_failure_sigma_min"], [3**-0.5] * 3, atol=1e-12)
    assert doc["worst_case"] == pytest.approx(3**-0.5, abs=1e-12)


def test_worst_objective_ignores_joints_that_cannot_fail(capsys):
    # joint 3 cannot fail: the worst case over joints 1 and 2 is largest with
    # |n_1| = |n_2| = 1/sqrt(2) and n_3 = 0
    doc = run_json(capsys, "--robot", "planar", "--probabilities", "0.7", "0.2", "0",
                   "--objective", "worst")
    np.testing.assert_allclose(doc["post_failure_sigma_min"], [2**-0.5, 2**-0.5, 0.0],
                               atol=1e-12)


def test_urdf_and_plot_files(capsys, tmp_path):
    urdf, png = tmp_path / "r.urdf", tmp_path / "r.png"
    doc = run_json(capsys, "--robot", "planar", "--probabilities", "1", "0", "0",
                   "--urdf", str(urdf), "--plot", str(png))
    assert urdf.read_text().startswith("<?xml") and png.read_bytes()[:4] == b"\x89PNG"
    assert doc["urdf"] == str(urdf) and doc["plot"] == str(png)
    svg = tmp_path / "p.svg"
    run_json(capsys, "--robot", "positioning", "--probabilities", "1", "1", "1", "1",
             "--plot", str(svg))
    assert "<svg" in svg.read_text()[:500]


def test_human_summary(capsys):
    assert main(["design", "--robot", "planar", "--probabilities", "1", "1", "1"]) == 0
    out = capsys.readouterr().out
    assert "q (deg)" in out and "fault tolerance F = 0.57735" in out
    assert "post-failure sigma_min" in out and "60.0000" in out


@pytest.mark.parametrize("args,message", [
    (["--robot", "planar", "--probabilities", "1", "1"], "needs more than 2 joints"),
    (["--robot", "planar", "--probabilities", "1", "x", "1"], "--probabilities must be numbers"),
    (["--robot", "planar", "--probabilities", "1", "-1", "1"], "non-negative"),
    (["--robot", "planar", "--probabilities", "0", "0", "0"], "not all zero"),
    (["--robot", "planar", "--probabilities", "1", "1", "1", "--signs", "1", "2", "1"],
     "--signs must be 3 values, each 1 or -1"),
    (["--robot", "planar", "--probabilities", "1", "1", "1", "--signs", "1", "1"],
     "--signs must be 3 values"),
    (["--robot", "planar", "--probabilities", "1", "1", "1", "--order", "1", "1", "2"],
     r"--order must be a permutation of 1..3"),
    (["--robot", "planar", "--probabilities", "1", "1", "1", "--sigma", "-1"],
     "sigma must be a positive"),
    (["--robot", "planar", "--probabilities", "1", "1", "1", "--failures", "0"],
     "--failures must be at least 1"),
    (["--robot", "planar", "--probabilities", "1", "1", "1", "--starts", "0"],
     "--starts must be at least 1"),
    (["--robot", "planar", "--probabilities", "1", "1", "1", "--plot", "x.jpg"],
     "--plot must name a .png, .svg or .pdf"),
    (["--robot", "cartesian", "--probabilities", "1", "1", "1"], "Invalid value for '--robot'"),
    (["--robot", "planar"], "Missing option '--probabilities'"),
])
def test_user_errors_exit_2_with_one_line(capsys, args, message):
    assert main(["design", *args]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1 and err.startswith("ftdesign: error:")


def test_dispatch_to_spatial_and_multi_runners(capsys, monkeypatch):
    seen = {}

    def fake(name):
        mod = types.ModuleType(f"ftdesign.cli.{name}")

        def run(opts: DesignOptions) -> dict:
            seen[name] = opts
            return {"robot": opts.robot, "dh": [], "q": []}

        mod.run = run
        return mod

    for name in ("_design_spatial", "_design_multi"):
        monkeypatch.setitem(sys.modules, f"ftdesign.cli.{name}", fake(name))
    p7 = ["0.15", "0.11", "0.11", "0.12", "0.19", "0.19", "0.12"]
    doc = run_json(capsys, "--robot", "spatial", "--probabilities", *p7, "--seed", "3",
                   "--starts", "5", "--order", "7", "6", "5", "4", "3", "2", "1")
    assert doc["robot"] == "spatial"
    opts = seen["_design_spatial"]
    assert opts.seed == 3 and opts.starts == 5 and opts.order == (7, 6, 5, 4, 3, 2, 1)
    assert opts.sigma is None and opts.probabilities[0] == 0.15
    run_json(capsys, "--robot", "planar", "--probabilities", "1", "1", "1", "1",
             "--failures", "2", "--objective", "worst")
    assert seen["_design_multi"].failures == 2 and seen["_design_multi"].objective == "worst"


def test_single_runner_rejects_other_kinds():
    from ftdesign.cli import _design_single

    with pytest.raises(ValueError, match="planar and positioning"):
        _design_single.run(DesignOptions(robot="spatial", probabilities=(1.0,) * 7))
    with pytest.raises(ValueError, match="one failure"):
        _design_single.run(DesignOptions(robot="planar", probabilities=(1.0,) * 4,
                                         failures=2))
    J = isotropic_jacobian(2, [1, 1, 1])
    assert J.shape == (2, 3)


def test_missing_runner_is_a_user_error(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ftdesign.cli._design_spatial", None)
    assert main(["design", "--robot", "spatial", "--probabilities", *["1"] * 7]) == 2
    assert "--robot spatial is not available" in capsys.readouterr().err
