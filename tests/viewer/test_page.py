"""The 3-D page: its kinematics (the screws it evaluates) against the chains themselves,
its self-containment, and in headless Chromium: it loads offline, the WebGL canvas is not
blank, and dragging a slider moves the robot to where ftdesign's kinematics put it."""

from __future__ import annotations

import re

import numpy as np
import pytest

import ftdesign as ft
from ftdesign.interop import load_urdf
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.viewer import html_page, poe_forward, poe_points, scene_from, write_html
from ftdesign.viewer.page import asset_text
from ftdesign.viewer.scene import as_chain

#: The screenshot the last browser test wrote (look at it after a run: pytest -s prints it).
SCREENSHOT_NAME = "viewer-screenshot.png"


@pytest.fixture(scope="module")
def design():
    return ft.realize_positioning(ft.isotropic_jacobian(3, [0.1, 0.2, 0.3, 0.4]))


def urdf_arm():
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    text = """<robot name="mixed"><link name="b"/><link name="l1"/><link name="l2"/>
    <link name="l3"/><link name="tip"/>
    <joint name="j1" type="revolute"><parent link="b"/><child link="l1"/>
      <origin xyz="0.1 0 0.2" rpy="0.3 0 0"/><axis xyz="0 0 1"/>
      <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
      <origin xyz="0.4 0 0" rpy="0 0.5 0"/><axis xyz="1 0 0"/>
      <limit lower="0" upper="0.3" effort="1" velocity="1"/></joint>
    <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
      <origin xyz="0.3 0.1 0" rpy="0 0 0.2"/><axis xyz="0 0.6 0.8"/></joint>
    <joint name="t" type="fixed"><parent link="l3"/><child link="tip"/>
      <origin xyz="0.2 0 0"/></joint></robot>"""
    return load_urdf(text, "tip", text=True)


def _robots(design):
    rng = np.random.default_rng(4)
    links = tuple(DHLink(*rng.uniform(-1, 1, 4)) for _ in range(5))
    yield design
    yield DHRobot(links, name="random")
    yield urdf_arm()


def test_page_kinematics_equal_the_chains(design):
    """The product of exponentials the page evaluates gives each chain's own forward
    kinematics, and every skeleton point stays on its joint's axis."""
    for robot in _robots(design):
        scene = scene_from(robot)
        chain, _, _ = as_chain(robot)
        rng = np.random.default_rng(0)
        lo = np.where(np.isfinite(chain.lower), chain.lower, -3)
        hi = np.where(np.isfinite(chain.upper), chain.upper, 3)
        for q in rng.uniform(lo, hi, size=(5, chain.n)):
            np.testing.assert_allclose(poe_forward(scene, q), chain.forward_kinematics(q),
                                       atol=1e-12)
            pts = poe_points(scene, q)
            J = chain.jacobian(q)
            p_e = chain.forward_kinematics(q)[:3, 3]
            if "prismatic" in scene.joint_types:
                continue
            # all revolute: points 2i + 1 and 2i + 2 lie on axis i, where
            # omega_i x (p_e - p) = v_i (column i of the Jacobian)
            for i in range(chain.n):
                for k in (2 * i + 1, 2 * i + 2):
                    gap = np.abs(np.cross(J[3:, i], p_e - pts[k]) - J[:3, i]).max()
                    assert gap < 1e-9, f"{robot!r}: skeleton point {k} is off axis {i}"


def test_design_opens_at_its_configuration(design):
    scene = scene_from(design)
    np.testing.assert_array_equal(scene.q0, design.q)
    np.testing.assert_allclose(scene.home,
                               ft.kinematics.forward_kinematics(design.robot, design.q),
                               atol=1e-12)
    # no joint limits: each slider spans half a turn either side of the design angle
    assert scene.to_dict()["joints"][0] == {
        "name": "joint1", "type": "revolute", "q0": float(design.q[0]),
        "lower": float(design.q[0] - np.pi), "upper": float(design.q[0] + np.pi)}


def test_scene_refuses_bad_input(design):
    with pytest.raises(TypeError, match="expected a design, a DHRobot or a kinematic chain"):
        scene_from("robot")
    with pytest.raises(ValueError, match=r"points must be a finite array of shape \(N, 3\)"):
        scene_from(design, points=np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"point_values must have one value per point \(4\)"):
        scene_from(design, points=np.zeros((4, 3)), point_values=[1.0])
    with pytest.raises(ValueError, match=r"q must have one value per joint"):
        scene_from(design, q=[0.0])


def test_page_is_self_contained(design):
    page = html_page(design, title="design <4R>")
    # nothing is loaded from elsewhere: no src/href attributes, no external URL in markup
    assert not re.search(r"<(script|link|img|iframe)[^>]*\b(src|href)=", page)
    markup = re.sub(r"<script[^>]*>.*?</script>", "", page, flags=re.S)
    assert "http" not in markup
    assert "design &lt;4R&gt;" in page
    assert "<\\/" not in asset_text("viewer.js")
    assert "MIT" in asset_text("vendor/three/LICENSE")


def test_three_js_is_the_vendored_version():
    from ftdesign.viewer import THREE_VERSION

    rev = THREE_VERSION.split(".")[1]
    assert re.search(rf"REVISION = '{rev}'", asset_text("vendor/three/three.core.js"))
    assert f"three.js {THREE_VERSION}" in asset_text("vendor/three/SOURCE.txt")


def _canvas_box(browser):
    return browser.evaluate("(() => { const r = document.getElementById('view')"
                            ".getBoundingClientRect(); return [r.left, r.top, r.width, "
                            "r.height]; })()")


def _crop(img, box):
    x, y, w, h = (int(round(v)) for v in box)
    return img[y:y + h, x:x + w, :3]


def test_page_in_headless_chromium(browser, design, tmp_path):
    rng = np.random.default_rng(0)
    cloud = design.robot.base[:3, 3] + rng.normal(scale=0.5, size=(400, 3))
    path = write_html(tmp_path / "design.html", design, title="positioning 4R",
                      points=cloud, point_values=rng.uniform(size=400), points_label="F")
    browser.open_offline(path)
    # loaded offline: nothing but the file itself (and blob URLs it made) was requested
    outside = [u for u in browser.requested_urls()
               if not u.startswith(("file:", "blob:", "data:"))]
    assert not outside, outside
    assert browser.evaluate("document.querySelectorAll('#joints input[type=range]').length") == 4
    box = _canvas_box(browser)
    before = _crop(browser.screenshot(tmp_path / "before.png"), box)
    assert before.shape[0] > 300 and before.shape[1] > 500
    assert float(np.std(before)) > 0.02, "the WebGL canvas is blank"
    # the picture holds more than the background: many distinct colours
    assert len(np.unique((before * 255).astype(int).reshape(-1, 3), axis=0)) > 50

    # the design configuration is shown first: the read-out is the design's end effector
    tip0 = np.array(browser.evaluate("document.getElementById('ee-readout').dataset.xyz")
                    .split(","), dtype=float)
    np.testing.assert_allclose(tip0, ft.kinematics.forward_kinematics(
        design.robot, design.q)[:3, 3], atol=1e-9)

    # drag the thumb of joint 2's slider to the right by a third of its width
    x, y, w, h, value = browser.evaluate(
        "(() => { const s = document.getElementById('joint-2'); const r = "
        "s.getBoundingClientRect(); return [r.left, r.top, r.width, r.height, "
        "(s.value - s.min) / (s.max - s.min)]; })()")
    x0 = x + 8 + value * (w - 16)  # the thumb's centre (its width is about 16 px)
    browser.drag(x0, y + h / 2, min(x0 + w / 3, x + w - 2), y + h / 2)
    q = np.array(browser.evaluate("document.getElementById('ee-readout').dataset.q")
                 .split(","), dtype=float)
    assert q[1] > design.q[1] + 0.5, f"the slider did not move: q = {q}"
    np.testing.assert_allclose(q[[0, 2, 3]], design.q[[0, 2, 3]], atol=1e-12)
    tip = np.array(browser.evaluate("document.getElementById('ee-readout').dataset.xyz")
                   .split(","), dtype=float)
    np.testing.assert_allclose(tip, ft.kinematics.forward_kinematics(design.robot, q)[:3, 3],
                               atol=1e-6)  # float32 matrices in three.js
    after = _crop(browser.screenshot(tmp_path / SCREENSHOT_NAME), box)
    changed = np.mean(np.any(np.abs(after - before) > 0.1, axis=-1))
    assert changed > 0.005, f"moving a slider changed only {changed:.4%} of the canvas"
    print(f"\nscreenshots: {tmp_path / 'before.png'} and {tmp_path / SCREENSHOT_NAME}")


def test_chain_page_in_headless_chromium(browser, tmp_path):
    """A URDF chain with a prismatic joint and limits: sliders span the limits."""
    chain = urdf_arm()
    path = write_html(tmp_path / "chain.html", chain)
    browser.open_offline(path)
    limits = browser.evaluate("[...document.querySelectorAll('#joints input')].map(s => "
                              "[Number(s.min), Number(s.max)])")
    np.testing.assert_allclose(limits[:2], [[-2, 2], [0, 0.3]])
    img = _crop(browser.screenshot(tmp_path / "chain.png"), _canvas_box(browser))
    assert float(np.std(img)) > 0.02
