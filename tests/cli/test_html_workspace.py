"""ftdesign workspace --html and family --html: self-contained pages of the arm and its W(A).

The planar result, its settings and the page checks are tests/viewer/test_ftw_html.py's.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign import isotropic_jacobian
from ftdesign.realize import realize_planar
from ftdesign.schemas import validate
from ftdesign.viewer import workspace_cloud
from tests.cli.test_html import page_scene
from tests.viewer import test_ftw_html as pages

LIMITS_DEG, RESOLUTION = pages.LIMITS_DEG, pages.RESOLUTION
run, assert_self_contained = pages.run, pages.assert_self_contained
planar_result = pages.planar_result  # the fixture


def test_workspace_html_planar(capsys, tmp_path, planar_result):
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")  # validate
    page = tmp_path / "ftw.html"
    code, out, err = run(capsys, "workspace", "--links", 1, 1, 1, "--artificial-limits",
                         *np.ravel(LIMITS_DEG), "--probabilities", 0.2, 0.3, 0.5,
                         "--resolution", RESOLUTION, "--html", page, "--json")
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    assert doc["html"] == str(page)
    assert_self_contained(page)
    scene = page_scene(page)
    assert len(scene["joints"]) == 3
    # the arm at the middle of A
    np.testing.assert_allclose([j["q0"] for j in scene["joints"]], 0.0, atol=1e-12)
    pts, rho, _ = workspace_cloud(planar_result)
    assert len(scene["cloud"]) == len(pts) == round(doc["pre_failure_area"]
                                                    / doc["grid"]["cell_size"] ** 2)
    np.testing.assert_allclose(scene["cloud"], np.round(pts, 6))
    np.testing.assert_allclose(scene["cloud_values"], rho)
    assert "rho" in scene["cloud_label"] and scene["cloud_range"] == [0.0, 1.0]


def test_workspace_html_text_output(capsys, tmp_path):
    page = tmp_path / "ftw.html"
    code, out, err = run(capsys, "workspace", "--links", 1, 1, 1, "--resolution", 16,
                         "--html", page)
    assert code == 0, err
    assert f"wrote {page}" in out.replace("\n", "") and page.stat().st_size > 10_000


def test_workspace_html_spatial(capsys, tmp_path):
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")  # validate
    dh = tmp_path / "arm.csv"
    dh.write_text("a,alpha,d,qmin,qmax\n0,1.5707963,0.3,-2,2\n0.4,0,0,-1.5,1.5\n"
                  "0.3,0,0,-2,2\n0.2,1.5707963,0,-2,2\n")
    page = tmp_path / "spatial.html"
    code, out, err = run(capsys, "workspace", "--dh", dh, "--resolution", 8, "--html", page,
                         "--json")
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    assert_self_contained(page)
    scene = page_scene(page)
    assert len(scene["joints"]) == 4 and [j["lower"] for j in scene["joints"]] == [
        -2, -1.5, -2, -2]
    assert len(scene["cloud"]) == round(doc["pre_failure_area"]
                                        / doc["grid"]["cell_size"] ** 3) > 0
    assert max(abs(c[2]) for c in scene["cloud"]) > 0  # a 3-D cloud
    assert all(0 <= v <= 1 for v in scene["cloud_values"])


@pytest.fixture(scope="module")
def family_design(tmp_path_factory):
    """The Fig. 1(c) design (joint 2 certain to fail): a family of three planar robots."""
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    doc = realize_planar(isotropic_jacobian(2, [0, 1, 0])).to_dict()
    doc["probabilities"] = [0.0, 1.0, 0.0]
    path = tmp_path_factory.mktemp("family") / "design.json"
    path.write_text(json.dumps(doc))
    return path


def test_family_html_shows_the_recommended_member(capsys, tmp_path, family_design):
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")  # validate
    page = tmp_path / "family.html"
    code, out, err = run(capsys, "family", family_design, "--preset", "quick", "--workers", 1,
                         "--html", page, "--json")
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    assert doc["html"] == str(page)
    assert_self_contained(page)
    scene = page_scene(page)
    best = doc["members"][doc["recommended"] - 1]
    assert len(scene["joints"]) == len(best["q"]) == 3
    assert best["label"] in scene["title"]
    np.testing.assert_allclose([j["q0"] for j in scene["joints"]], best["q"], atol=1e-12)
    # the cloud is W(A) of the member's best-R limits, on the final planar grid
    cell = 2 * doc["total_length"] / doc["settings"]["resolution"]
    assert len(scene["cloud"]) == round(best["expected"]["pre_failure_area"] / cell**2) > 0
    reach = np.linalg.norm(np.array(scene["cloud"])[:, :2], axis=1)
    assert reach.max() <= doc["total_length"] + cell
    # joint 2 is certain to fail: rho is 1 exactly on T_2
    assert set(np.unique(scene["cloud_values"])) <= {0.0, 1.0}
