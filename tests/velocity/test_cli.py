"""``--velocity-limits`` on the command line: the velocity keys of the documents, their
schemas, and one-line refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from ftdesign.cli.main import cli
from ftdesign.velocity import analyze_velocity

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
