"""``--html FILE`` on ``design`` and ``analyze``: the page holds the robot the command made."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from ftdesign.cli.main import main


def page_scene(path):
    text = path.read_text()
    m = re.search(r'<script type="application/json" id="ftdesign-scene">(.*?)</script>',
                  text, re.S)
    assert m, "no scene in the page"
    return json.loads(m.group(1).replace("<\\/", "</"))


@pytest.mark.parametrize("args", [
    ["--robot", "planar", "--probabilities", "0.1", "0.2", "0.3"],
    ["--robot", "planar", "--probabilities", "1", "1", "1", "1", "--failures", "2"],
])
def test_design_html_opens_at_the_design_configuration(tmp_path, capsys, args):
    page = tmp_path / "design.html"
    assert main(["design", *args, "--html", str(page), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["html"] == str(page)
    scene = page_scene(page)
    np.testing.assert_allclose([j["q0"] for j in scene["joints"]], doc["q"], atol=0)
    assert scene["title"].startswith("ftdesign planar")


def test_analyze_html_shows_the_tolerant_workspace(tmp_path, capsys):
    dh = tmp_path / "arm.csv"
    dh.write_text("a,alpha,d,qmin,qmax\n0.5,0,0,-2,2\n0.4,0,0,-2,2\n0.3,0,0,-2,2\n")
    page = tmp_path / "analysis.html"
    assert main(["analyze", "--dh", str(dh), "--task", "planar", "--samples", "200",
                 "--threshold", "0.05", "--html", str(page), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["html"] == str(page)
    scene = page_scene(page)
    fraction = doc["summary"]["tolerant_fraction"]
    assert len(scene["cloud"]) == round(fraction * 200)
    assert 0 < len(scene["cloud"]) < 200
    assert [j["lower"] for j in scene["joints"]] == [-2, -2, -2]
    # the robot is shown at the most fault-tolerant sample
    best_q = max(doc["samples"], key=lambda s: s["fault_tolerance"])["q"]
    np.testing.assert_allclose([j["q0"] for j in scene["joints"]], best_q, atol=1e-12)


def test_html_needs_a_robot(tmp_path, capsys):
    J = tmp_path / "J.json"
    J.write_text("[[1, 0, 1], [0, 1, 1]]")
    assert main(["analyze", "--jacobian", str(J), "--html", str(tmp_path / "x.html")]) == 2
    assert "--html need a robot" in capsys.readouterr().err
