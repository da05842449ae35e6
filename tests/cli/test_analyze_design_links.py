"""``ftdesign analyze --design F`` and ``--links L1 .. Ln`` (issue 20: every command that
takes a robot reads every robot input through the one loader).

A design document's robot is analysed with the task of its kind (planar -> x, y,
positioning -> x, y, z, spatial -> full) unless --task is typed, and at the document's own
configuration it reaches the optimal bound (efficiency 1: the design is isotropic and
optimally fault tolerant there). A planar arm of --links is the standard-DH chain
a = L_i, with the planar task; its Jacobians equal the closed form of the planar nR arm.
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ftdesign.cli.main import main
from tests._extras import needs
from tests.cli.test_analyze_robot import run, run_json


@pytest.fixture(scope="module")
def designs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("designs")
    out = {}
    for kind, p in (("planar", [1, 1, 1]), ("positioning", [1, 1, 1, 1])):
        path = folder / f"{kind}.json"
        text = io.StringIO()
        with contextlib.redirect_stdout(text):
            assert main(["design", "--robot", kind, "--probabilities", *map(str, p),
                         "--json"]) == 0
        path.write_text(text.getvalue())
        out[kind] = path
    return out


@pytest.mark.parametrize(("kind", "task", "rows"), [("planar", "planar", ["x", "y"]),
                                                    ("positioning", "position",
                                                     ["x", "y", "z"])])
def test_design_takes_the_task_of_its_kind_and_reaches_the_bound_at_its_q(
        capsys, tmp_path, designs, kind, task, rows):
    design = json.loads(designs[kind].read_text())
    q = tmp_path / "q.csv"
    np.savetxt(q, np.atleast_2d(design["q"]), delimiter=",")
    doc = run_json(capsys, "analyze", "--design", designs[kind], "--configurations", q)
    assert doc["task"]["name"] == task and doc["task"]["rows"] == rows
    assert doc["robot"]["format"] == "design" and doc["robot"]["file"] == str(designs[kind])
    best = doc["summary"]["best"][0]
    assert best["efficiency"] == pytest.approx(1.0, abs=1e-9)
    assert best["fault_tolerance"] == pytest.approx(design["fault_tolerance"], rel=1e-9)
    assert doc["weights"] == pytest.approx(design["weights"])  # the document's probabilities


def test_a_typed_task_overrides_the_designs(capsys, designs):
    doc = run_json(capsys, "analyze", "--design", designs["positioning"], "--task", "planar",
                   "--samples", 20)
    assert doc["task"]["name"] == "planar"


def test_links_are_a_planar_arm_with_the_closed_form_jacobian(capsys, tmp_path):
    L = np.array([0.5, 0.3, 0.2])
    q = np.array([[0.3, -0.7, 1.1], [2.0, 0.4, -0.2]])
    path = tmp_path / "q.csv"
    np.savetxt(path, q, delimiter=",")
    doc = run_json(capsys, "analyze", "--links", *L, "--configurations", path)
    assert doc["task"]["name"] == "planar" and doc["robot"]["format"] == "links"
    assert doc["robot"]["links"] == L.tolist() and doc["robot"]["file"] is None
    # the closed form: column j of J is the sum over links k >= j of L_k (-sin, cos)(phi_k)
    for row, best in ((q[b], b) for b in range(2)):
        phi = np.cumsum(row)
        J = np.stack([[-(L[j:] * np.sin(phi[j:])).sum(), (L[j:] * np.cos(phi[j:])).sum()]
                      for j in range(3)], axis=1)
        post = [np.linalg.svd(np.delete(J, i, axis=1), compute_uv=False)[-1]
                for i in range(3)]
        match = [b for b in doc["summary"]["best"] if b["sample_index"] == best]
        assert match, doc["summary"]["best"]
        assert_allclose(match[0]["post_failure_sigma_min"], post, rtol=1e-10, atol=1e-12)


def test_robot_inputs_are_refused_together_and_with_a_jacobian(capsys, designs, tmp_path):
    code, _, err = run(capsys, "analyze", "--links", 1, 1, 1, "--design", designs["planar"])
    assert code == 2 and "--links" in err and "--design" in err
    J = tmp_path / "J.json"
    J.write_text("[[1, 0, 1], [0, 1, 1]]")
    code, _, err = run(capsys, "analyze", "--jacobian", J, "--links", 1, 1, 1)
    assert code == 2 and "not both" in err
    code, _, err = run(capsys, "analyze", "--links", 1, 1, 1, "--task", "full")
    assert code == 2 and "6 rows" in err and "3 joints" in err


@needs("jsonschema")
def test_the_documents_follow_the_analyze_schema(capsys, designs):
    from ftdesign.schemas import validate

    for robot in (["--design", designs["positioning"]], ["--links", 1, 1, 1]):
        doc = run_json(capsys, "analyze", *robot, "--samples", 20)
        validate(doc)
        assert doc["schema"] == "ftdesign/analyze/2"
