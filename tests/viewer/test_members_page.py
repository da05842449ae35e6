"""Several robots on one 3-D page (issue 21 §6): ``members_page``, ``write_workspaces_html``,
``family --html`` (every member, in rank order, opening on the recommended one), and the
selector in headless Chromium (switching shows the other member: its sliders, its design
configuration, its end effector and its cloud)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from ftdesign.ftw.planar import planar_ftw
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.viewer import (
    members_page,
    planar_arm,
    scene_from,
    workspace_scene,
    write_members_html,
    write_workspaces_html,
)
from ftdesign.viewer.ftw import MAX_CLOUD_POINTS, MIN_SHARE_POINTS
from tests.viewer.test_ftw_html import assert_self_contained, run
from tests.viewer.test_page import _canvas_box, _crop

#: Two planar 3R arms with different links, and the A (degrees) of their workspaces.
LINKS = ([1.0, 1.0, 1.0], [1.5, 0.9, 0.6])
LIMITS_DEG = [[-60, 60], [-90, 90], [-90, 90]]


def json_block(text: str, block: str):
    m = re.search(rf'<script type="application/json" id="{block}">(.*?)</script>', text, re.S)
    assert m, f"no {block} block in the page"
    return json.loads(m.group(1).replace("<\\/", "</"))


@pytest.fixture(scope="module")
def arms():
    """(label, arm, workspace) of the two arms."""
    out = []
    for k, links in enumerate(LINKS):
        result = planar_ftw(links, [0.2, 0.3, 0.5], artificial_limits=np.radians(LIMITS_DEG),
                            resolution=32)
        out.append((f"arm {k + 1}", planar_arm(links), result))
    return out


def three_link_scene(a: float, title: str):
    return scene_from(DHRobot((DHLink(a, 0.0, 0.0),) * 3), [0.0, 0.5, 0.5], title=title)


def test_members_page_holds_every_scene_once():
    scenes = [three_link_scene(a, f"robot {a}") for a in (1.0, 0.5, 0.25)]
    page = members_page([(f"m{k}", s) for k, s in enumerate(scenes)], initial=1)
    assert json_block(page, "ftdesign-scene") == json.loads(json.dumps(scenes[1].to_dict()))
    listing = json_block(page, "ftdesign-members")
    assert listing["initial"] == 1
    assert [m["label"] for m in listing["members"]] == ["m0", "m1", "m2"]
    assert listing["members"][1]["scene"] is None  # the initial one is the page's own scene
    for k in (0, 2):
        assert listing["members"][k]["scene"] == json.loads(json.dumps(scenes[k].to_dict()))
    options = re.findall(r'<option value="(\d+)"( selected)?>([^<]*)</option>', page)
    assert options == [("0", "", "m0"), ("1", " selected", "m1"), ("2", "", "m2")]
    assert '<h1 id="title">robot 0.5</h1>' in page


def test_one_robot_pages_have_no_selector(tmp_path):
    page = members_page([("only", three_link_scene(1.0, "one"))])
    assert page.count("<option") == 1
    from ftdesign.viewer import html_page

    single = html_page(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3), [0.0, 0.5, 0.5])
    assert 'id="member"' not in single and 'id="ftdesign-members"' not in single


def test_members_page_refuses_bad_input():
    s = three_link_scene(1.0, "x")
    with pytest.raises(ValueError, match="at least one member"):
        members_page([])
    with pytest.raises(ValueError, match="initial must be a member index from 0 to 1"):
        members_page([("a", s), ("b", s)], initial=2)
    with pytest.raises(TypeError, match=r"\(label, Scene\)"):
        members_page([("a", DHRobot((DHLink(1.0, 0.0, 0.0),)))])


def test_labels_and_titles_are_escaped(tmp_path):
    s = three_link_scene(1.0, "a <b> & </script>")
    path = write_members_html(tmp_path / "m.html", [("<i>x</i>", s), ("y", s)])
    text = path.read_text()
    assert "<i>x</i>" not in text and "&lt;i&gt;x&lt;/i&gt;" in text
    assert json_block(text, "ftdesign-scene")["title"] == "a <b> & </script>"
    assert_self_contained(path)


def test_workspaces_page_shares_the_cloud_budget(tmp_path, arms):
    path = write_workspaces_html(tmp_path / "w.html", arms, initial=1,
                                 titles=["first arm", "second arm"])
    text = path.read_text()
    first = json_block(text, "ftdesign-scene")
    assert first["title"] == "second arm"
    listing = json_block(text, "ftdesign-members")
    other = listing["members"][0]["scene"]
    assert other["title"] == "first arm"
    for scene, (_, arm, result) in ((other, arms[0]), (first, arms[1])):
        expected = workspace_scene(arm, result).to_dict()
        assert scene["cloud"] == expected["cloud"]
        assert scene["cloud_values"] == expected["cloud_values"]
        assert len(scene["cloud"]) == int(result.pre_failure.sum())
    # many arms: each cloud is thinned to an equal share of the page's budget
    share = write_workspaces_html(tmp_path / "many.html", [arms[0]] * 40, max_points=None)
    clouds = [m["scene"] for m in json_block(share.read_text(), "ftdesign-members")["members"]]
    sizes = {len(c["cloud"]) for c in clouds if c is not None}
    assert max(sizes) <= max(MIN_SHARE_POINTS, min(MAX_CLOUD_POINTS, 60_000 // 40))
    with pytest.raises(ValueError, match="one entry per arm"):
        write_workspaces_html(tmp_path / "x.html", arms, titles=["only one"])


@pytest.fixture(scope="module")
def family_page(tmp_path_factory):
    """``family --html`` of the Fig. 1(c) design: its document and its page."""
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign.isotropic import isotropic_jacobian
    from ftdesign.realize import realize_planar

    folder = tmp_path_factory.mktemp("family-members")
    doc = realize_planar(isotropic_jacobian(2, [0, 1, 0])).to_dict()
    doc["probabilities"] = [0.0, 1.0, 0.0]
    design = folder / "design.json"
    design.write_text(json.dumps(doc))
    page = folder / "family.html"
    return design, page


def test_family_html_holds_every_member_in_rank_order(capsys, family_page):
    design, page = family_page
    code, out, err = run(capsys, "family", design, "--preset", "quick", "--workers", 1,
                         "--html", page, "--json")
    assert code == 0, err
    doc = json.loads(out)
    text = page.read_text()
    listing = json_block(text, "ftdesign-members")
    members = listing["members"]
    assert len(members) == len(doc["members"]) > 1
    by_rank = sorted(doc["ranking"]["table"], key=lambda r: r["rank"])
    assert [m["label"].split(" (")[0] for m in members] == \
        [f"{r['rank']}. {r['label']}" for r in by_rank]
    initial = listing["initial"]
    assert by_rank[initial]["member"] == doc["recommended"]
    assert members[initial]["label"].endswith(", recommended)")
    for m, row in zip(members, by_rank, strict=True):  # each entry gives its R
        assert f"(R = {row['expected_tolerant_area']:.4g}" in m["label"]
    scenes = [json_block(text, "ftdesign-scene") if m["scene"] is None else m["scene"]
              for m in members]
    for scene, row in zip(scenes, by_rank, strict=True):
        member = doc["members"][row["member"] - 1]
        np.testing.assert_allclose([j["q0"] for j in scene["joints"]], member["q"], atol=1e-12)
        assert member["label"] in scene["title"]
        cell = 2 * doc["total_length"] / doc["settings"]["resolution"]
        assert len(scene["cloud"]) == round(member["expected"]["pre_failure_area"] / cell**2)
    assert len({json.dumps(s["joints"]) for s in scenes}) == len(scenes)  # distinct robots


def _member_state(browser):
    return browser.evaluate(
        "[document.body.dataset.member, document.getElementById('title').textContent, "
        "document.querySelectorAll('#joints input[type=range]').length, "
        "document.getElementById('ee-readout').dataset.q, "
        "document.getElementById('ee-readout').dataset.xyz, "
        "document.getElementById('cloud-name').textContent]")


def test_selector_switches_members_in_headless_chromium(browser, tmp_path, arms):
    path = write_workspaces_html(tmp_path / "members.html", arms, initial=0,
                                 titles=["first arm", "second arm"])
    browser.open_offline(path)
    outside = [u for u in browser.requested_urls()
               if not u.startswith(("file:", "blob:", "data:"))]
    assert not outside, outside
    box = _canvas_box(browser)
    member, title, sliders, q, xyz, cloud = _member_state(browser)
    assert (member, title, sliders) == ("0", "first arm", 3)
    scenes = [workspace_scene(arm, result) for _, arm, result in arms]
    np.testing.assert_allclose(np.array(q.split(","), float), scenes[0].q0, atol=1e-12)
    assert cloud == f"reliability rho on W(A) ({len(scenes[0].cloud)} points)"
    before = _crop(browser.screenshot(tmp_path / "first.png"), box)

    browser.evaluate("(() => { const s = document.getElementById('member'); s.value = '1'; "
                     "s.dispatchEvent(new Event('change')); })()")
    member, title, sliders, q, xyz, cloud = _member_state(browser)
    assert (member, title, sliders) == ("1", "second arm", 3)
    q = np.array(q.split(","), float)
    np.testing.assert_allclose(q, scenes[1].q0, atol=1e-12)
    tip = np.array(xyz.split(","), float)
    _, arm, _ = arms[1]
    np.testing.assert_allclose(tip, arm.forward_kinematics(q)[:3, 3], atol=1e-6)
    assert cloud == f"reliability rho on W(A) ({len(scenes[1].cloud)} points)"
    after = _crop(browser.screenshot(tmp_path / "second.png"), box)
    changed = np.mean(np.any(np.abs(after - before) > 0.1, axis=-1))
    assert changed > 0.005, f"switching members changed only {changed:.4%} of the canvas"

    # the toggles keep working after a switch, and switching back restores the first arm
    browser.evaluate("document.getElementById('show-cloud').click()")
    hidden = _crop(browser.screenshot(tmp_path / "second-hidden.png"), box)
    assert np.mean(np.any(np.abs(after - hidden) > 0.1, axis=-1)) > 0.005
    browser.evaluate("(() => { const s = document.getElementById('member'); s.value = '0'; "
                     "s.dispatchEvent(new Event('change')); })()")
    member, title, *_ = _member_state(browser)
    assert (member, title) == ("0", "first arm")
    assert browser.evaluate("document.body.dataset.error || ''") == ""
    print(f"\nscreenshots: {tmp_path / 'first.png'} and {tmp_path / 'second.png'}")
