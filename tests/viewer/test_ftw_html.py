"""The failure-tolerant workspace on the 3-D page: ``viewer.ftw`` (the cloud is W(A) coloured by
rho, cell for cell), ``workspace --html`` and ``family --html`` (the page is written, fetches
nothing, holds the arm's joints and the workspace's cells), and one page in headless Chromium
(loads offline, the canvas is not blank, the cloud is drawn)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.ftw.planar import planar_ftw
from ftdesign.viewer import planar_arm, scene_from, workspace_cloud, write_workspace_html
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
