"""ftdesign analyze --failures 2: multiple-failure analysis from the command line."""

from __future__ import annotations

import json
import re
from itertools import combinations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ftdesign.cli.main import main
from ftdesign.interop import load_urdf
from ftdesign.measures import fault_tolerance

EE = "panda_hand_tcp"


def test_cli_json_k2(capsys, tmp_path, panda_urdf):
    code = main(["analyze", "--urdf", panda_urdf, "--ee", EE, "--task", "position", "--failures",
                 "2", "--samples", "30", "--threshold", "0.05", "--plot", str(tmp_path),
                 "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["failures"] == 2
    assert [f["joints"] for f in doc["failure_sets"]] == [
        [i + 1, j + 1] for i, j in combinations(range(7), 2)]
    assert sum(f["weight"] for f in doc["failure_sets"]) == pytest.approx(1.0)
    assert doc["optimal_fault_tolerance_per_sigma"] is None
    s0 = doc["samples"][0]
    assert len(s0["post_failure_sigma_min"]) == 21 and s0["bound"] is None
    J = load_urdf(panda_urdf, EE).jacobian(np.array([s0["q"]]))[:, :3]
    assert s0["fault_tolerance"] == pytest.approx(float(fault_tolerance(J, None, 2)[0]))
    summ = doc["summary"]
    assert summ["efficiency"]["median"] is None and summ["best"][0]["efficiency"] is None
    assert summ["tolerant_fraction_per_joint"] is None
    assert [f["joints"] for f in summ["tolerant_fraction_per_set"]][:2] == [[1, 2], [1, 3]]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "measure_histogram.png", "post_failure_sigma_min.png", "workspace_map.png"]


def test_cli_text_k2_labels_sets(capsys, panda_urdf):
    code = main(["analyze", "--urdf", panda_urdf, "--ee", EE, "--task", "position", "--failures",
                 "2", "--samples", "30", "--threshold", "0.05"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "optimal bound: none" in out
    assert re.search(r"lowest sigma_min: [1-7]\+[1-7]: ", out)
    assert re.search(r"weakest set: joints [1-7]\+[1-7]", out)
    assert "F / bound" not in out  # no efficiency row without a bound


def test_cli_dh_k2_matches_finite_difference_jacobians(capsys, tmp_path):
    # Planar 4R from a DH table, planar task (m = 2, r = 2): every pair of failures; the
    # oracle differentiates the forward kinematics numerically, not the chain's Jacobian.
    from ftdesign.interop.dh import load_dh
    from ftdesign.kinematics import DHLink, DHRobot

    doc = DHRobot(tuple(DHLink(a, 0.0, 0.0) for a in (0.4, 0.3, 0.2, 0.1)),
                  name="planar4r").to_dict()
    path = tmp_path / "p4.json"
    path.write_text(json.dumps(doc))
    code = main(["analyze", "--dh", str(path), "--task", "planar", "--failures", "2",
                 "--samples", "5", "--probabilities", "0.1", "0.2", "0.3", "0.4", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    res = json.loads(out)
    assert [f["joints"] for f in res["failure_sets"]] == [[1, 2], [1, 3], [1, 4], [2, 3],
                                                           [2, 4], [3, 4]]
    chain = load_dh(str(path))
    h = 1e-6
    for s in res["samples"]:
        q = np.array(s["q"])
        dq = h * np.eye(4)
        plus = chain.forward_kinematics(q + dq)[:, :2, 3]
        minus = chain.forward_kinematics(q - dq)[:, :2, 3]
        J = ((plus - minus) / (2 * h)).T  # (2, 4)
        smin = [np.linalg.svd(np.delete(J, [i - 1, j - 1], axis=1), compute_uv=False)[-1]
                for i, j in ([1, 2], [1, 3], [1, 4], [2, 3], [2, 4], [3, 4])]
        assert_allclose(s["post_failure_sigma_min"], smin, atol=1e-8)
        assert s["fault_tolerance"] == pytest.approx(
            float(fault_tolerance(J, [0.1, 0.2, 0.3, 0.4], 2)), abs=1e-8)
