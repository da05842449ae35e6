"""The failure-tolerant workspace on the 3-D page: ``viewer.ftw`` (the cloud is W(A) coloured by
rho, cell for cell), ``workspace --html`` and ``family --html`` (the page is written, fetches
nothing, holds the arm's joints and the workspace's cells), and one page in headless Chromium
(loads offline, the canvas is not blank, the cloud is drawn)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from ftdesign import isotropic_jacobian
from ftdesign.cli.main import main
from ftdesign.ftw.planar import planar_ftw
from ftdesign.realize import realize_planar
from ftdesign.schemas import validate
from ftdesign.viewer import planar_arm, scene_from, workspace_cloud, write_workspace_html
from tests.cli.test_html import page_scene
from tests.viewer.test_page import _canvas_box, _crop

#: A (degrees) of the planar 3R arm of these tests: FTW(A) is not empty.
LIMITS_DEG = [[-60, 60], [-90, 90], [-90, 90]]
RESOLUTION = 48


@pytest.fixture(scope="module")
def planar_result():
    return planar_ftw([1.0, 1.0, 1.0], [0.2, 0.3, 0.5], artificial_limits=np.radians(LIMITS_DEG),
                      resolution=RESOLUTION)


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def assert_self_contained(path):
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    assert "http://" not in text and "https://" not in text
    assert not re.search(r"<(script|link|img|iframe)[^>]*\b(src|href)=", text)


def test_cloud_is_w_coloured_by_rho(planar_result):
    r = planar_result
    assert r.ftw_measure > 0
    pts, rho, stride = workspace_cloud(r)
    assert stride == 1 and len(pts) == int(r.pre_failure.sum())
    np.testing.assert_array_equal(pts[:, 2], 0.0)
    idx, inside = r.grid.index_of(pts[:, :2])
    assert inside.all()
    cells = tuple(idx.T)
    assert r.pre_failure[cells].all()
    np.testing.assert_array_equal(rho, r.reliability[cells])
    # every weight is positive: FTW(A) is where rho = 1
    np.testing.assert_array_equal(r.ftw[cells], np.isclose(rho, 1.0))
    assert r.ftw[cells].sum() == r.ftw.sum()


def test_cloud_thinned_to_a_sub_lattice(planar_result):
    r = planar_result
    pts, rho, stride = workspace_cloud(r, max_points=200)
    assert stride > 1 and 0 < len(pts) <= 200
    idx, _ = r.grid.index_of(pts[:, :2])
    assert np.all(idx % stride == 0)
    every = workspace_cloud(r, max_points=10**9)[0]
    assert len(every) > 200 and len(workspace_cloud(r, max_points=len(every))[0]) == len(every)


def test_cloud_and_page_refuse_bad_input(planar_result, tmp_path):
    with pytest.raises(TypeError, match="must be a FailureTolerantWorkspace"):
        workspace_cloud({"pre_failure": []})
    with pytest.raises(ValueError, match="max_points must be at least 1"):
        workspace_cloud(planar_result, max_points=0)
    with pytest.raises(ValueError, match="the robot has 4 joints but the workspace 3"):
        write_workspace_html(tmp_path / "x.html", planar_arm([1, 1, 1, 1]), planar_result)
    assert not (tmp_path / "x.html").exists()
    with pytest.raises(ValueError, match=r"point_range must be two finite values lo < hi, "
                                         r"got \[1, 0\]"):
        scene_from(planar_arm([1, 1, 1]), points=np.zeros((1, 3)), point_values=[0.5],
                   point_range=(1, 0))


def test_planar_arm_is_the_grid_arm():
    lengths = np.array([0.7, 0.5, 0.3])
    arm = planar_arm(lengths, np.radians(LIMITS_DEG))
    q = np.random.default_rng(1).uniform(-2, 2, size=(6, 3))
    angles = np.cumsum(q, axis=1)
    tip = np.stack([np.cos(angles) @ lengths, np.sin(angles) @ lengths], axis=1)
    np.testing.assert_allclose(arm.forward_kinematics(q)[:, :2, 3], tip, atol=1e-12)
    np.testing.assert_allclose(np.degrees(arm.lower), [-60, -90, -90])


def test_workspace_html_planar(capsys, tmp_path, planar_result):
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


def test_workspace_page_in_headless_chromium(browser, tmp_path, planar_result):
    path = write_workspace_html(tmp_path / "ftw.html", planar_arm([1, 1, 1]), planar_result)
    browser.open_offline(path)
    outside = [u for u in browser.requested_urls()
               if not u.startswith(("file:", "blob:", "data:"))]
    assert not outside, outside
    assert browser.evaluate("document.querySelectorAll('#joints input[type=range]').length") == 3
    legend = browser.evaluate("document.getElementById('cloud-range').textContent")
    assert legend == "reliability rho on W(A): 0.000 (dark) to 1.000 (yellow)", legend
    box = _canvas_box(browser)
    shown = _crop(browser.screenshot(tmp_path / "ftw.png"), box)
    assert float(np.std(shown)) > 0.02, "the WebGL canvas is blank"
    # the cloud is drawn: hiding it changes the picture
    browser.evaluate("document.getElementById('show-cloud').click()")
    hidden = _crop(browser.screenshot(tmp_path / "ftw-hidden.png"), box)
    changed = np.mean(np.any(np.abs(shown - hidden) > 0.1, axis=-1))
    assert changed > 0.005, f"hiding the cloud changed only {changed:.4%} of the canvas"
    print(f"\nscreenshot: {tmp_path / 'ftw.png'}")
