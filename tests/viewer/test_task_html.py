"""The task page (``viewer.task``, ``ftdesign task --html``): the embedded recoveries finish
the path with the joint frozen, a long path embeds a stride of them, and in headless
Chromium the freeze control plays the recovery of a recovered lock (its frames reach the
waypoints) and shows the first lost waypoint and the reason of a lost one."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.arm import arm_from_links
from ftdesign.completion import check_path, forward_points, task_completion
from ftdesign.viewer.task import recovery_table, task_page_data, write_task_html
from tests.viewer.test_page import _canvas_box, _crop

LINKS = [1.0, 0.8, 0.5]
LIMITS_DEG = [[-170, 170], [-150, 150], [-150, 150]]
MAX_STEP_DEG = 15.0


def seam(K):
    s = np.linspace(0.0, 1.0, K)
    return np.stack([2.0 - 2.5 * s, 0.3 + 1.2 * np.sin(np.pi * s)], axis=1)


@pytest.fixture(scope="module")
def case():
    arm = arm_from_links(LINKS, probabilities=[0.2, 0.3, 0.5],
                         physical_limits=np.radians(LIMITS_DEG))
    path = check_path(seam(30), dim=2)
    result = task_completion(arm, path, max_step=np.radians(MAX_STEP_DEG), samples=90,
                             backend="numpy")
    S = result.recoverable[:-1]
    assert S.any() and not S.all()  # the page has both kinds of lock to show
    return arm, path, result


@pytest.fixture(scope="module")
def spatial_case():
    """A 7R tracking poses along a trajectory of its own: some locks recovered (lower
    bound), the others not found (and not proven lost)."""
    from scipy.spatial.transform import Rotation

    from ftdesign.completion.spatial_plan import check_spatial_tracking, evaluate_spatial
    from ftdesign.report.sections.s7_task import SRS_MIDDLE, srs_arm

    arm = srs_arm()
    K = 10
    q = np.array(SRS_MIDDLE) + np.linspace(0, 1, K)[:, None] * np.radians(
        [30, 20, -30, 25, 30, -20, 30])
    T = arm.chain.forward_kinematics(q)
    path = check_path(np.hstack([T[:, :3, 3], Rotation.from_matrix(T[:, :3, :3]).as_rotvec()]),
                      dim=6)
    track = check_spatial_tracking(arm.chain, task="full", physical_limits=arm.physical_limits,
                                   artificial_limits=arm.limits_A, max_step=np.radians(10),
                                   samples=4, seed=0)
    result = evaluate_spatial(track, path, q, arm.weights)
    S = result.recoverable[:-1]
    assert S.any() and not S.all() and result.recoverable_upper.all()
    return arm, path, result


def test_spatial_recoveries_are_the_records(spatial_case):
    arm, path, result = spatial_case
    data = task_page_data(arm, result, path=path)
    assert data["planar"] is False and data["probability_upper"] == result.probability_upper
    embedded = {(r["joint"], r["waypoint"]): np.array(r["rows"]) for r in data["recoveries"]}
    assert set(embedded) == set(result.recoveries)
    for key, rows in embedded.items():
        np.testing.assert_allclose(rows, result.recoveries[key], atol=1e-6)
        T = arm.chain.forward_kinematics(rows)
        np.testing.assert_allclose(T[:, :3, 3], path.waypoints[key[1]:, :3], atol=1e-5)


def test_embedded_recoveries_finish_the_path(case):
    arm, path, result = case
    data = task_page_data(arm, result)
    K, n = result.recoverable.shape
    assert data["stride"] == 1
    embedded = {(r["joint"], r["waypoint"]): np.array(r["rows"]) for r in data["recoveries"]}
    assert set(embedded) == {(int(i), int(k)) for k, i in np.argwhere(result.recoverable[:-1])}
    q = np.array(data["trajectory"])
    np.testing.assert_allclose(forward_points(LINKS, q), path.waypoints, atol=1e-5)
    for (i, k), rows in embedded.items():
        assert rows.shape == (K - k, n)
        np.testing.assert_allclose(rows[0], q[k], atol=1e-6)
        np.testing.assert_allclose(rows[:, i], q[k, i], atol=1e-6)  # frozen
        np.testing.assert_allclose(forward_points(LINKS, rows), path.waypoints[k:], atol=1e-5)
        assert np.abs(np.diff(rows, axis=0)).max() <= np.radians(MAX_STEP_DEG) + 1e-5
        C = np.radians(LIMITS_DEG)
        assert np.all((rows >= C[:, 0] - 1e-6) & (rows <= C[:, 1] + 1e-6))
    assert data["first_failed"] == result.first_failed.tolist()
    np.testing.assert_allclose(data["per_waypoint"], result.per_waypoint, atol=1e-6)


def test_long_paths_embed_every_s_th_lock(case):
    arm, _, result = case
    full, _ = recovery_table(arm, result)
    total = sum(len(r) for r in full.values())
    budget = total // 3
    some, stride = recovery_table(arm, result, max_rows=budget)
    assert stride > 1 and sum(len(r) for r in some.values()) <= budget
    assert set(some) == {key for key in full if key[1] % stride == 0}
    for key, rows in some.items():
        np.testing.assert_array_equal(rows, full[key])
    # the smallest stride that fits: one less does not
    rows_at = {k: sum(len(r) for (i, kk), r in full.items() if kk == k) for k in range(30)}
    assert sum(v for k, v in rows_at.items() if k % (stride - 1) == 0) > budget
    data = task_page_data(arm, result, max_recovery_rows=budget)
    assert data["stride"] == stride and len(data["recoveries"]) == len(some)
    with pytest.raises(ValueError, match="max_rows must be at least 1, got 0"):
        recovery_table(arm, result, max_rows=0)






def _lock(browser, i, k):
    return browser.evaluate(f"window.ftdesignTask.freeze({i}, {k})")


def test_freeze_control_in_headless_chromium(browser, case, spatial_case, tmp_path):
    arm, path, result = case
    page = write_task_html(tmp_path / "task.html", arm, result)
    browser.call("Runtime.enable")
    browser.open_offline(page)
    outside = [u for u in browser.requested_urls()
               if not u.startswith(("file:", "blob:", "data:"))]
    assert not outside, outside
    browser.evaluate("window.ftdesignTask.pause()")
    K = path.size
    S = result.recoverable
    k_ok = int(np.argwhere(S[:-1, 2])[K // 3][0])
    i_lost, k_lost = (int(v) for v in np.argwhere(~S[:-1])[0][::-1])
    state = browser.evaluate(f"window.ftdesignTask.seek({k_ok})")
    assert state["mode"] == "trajectory"
    box = _canvas_box(browser)
    planned = _crop(browser.screenshot(tmp_path / "trajectory.png"), box)
    assert float(np.std(planned)) > 0.02, "the WebGL canvas is blank"

    # a recovered lock: the recovery plays, joint 3 frozen, its frames reach the waypoints
    state = _lock(browser, 2, k_ok)
    assert state["mode"] == "recovery" and state["joint"] == 2 and state["waypoint"] == k_ok
    assert state["frames"] == K - k_ok
    frozen = state["q"][2]
    for k in (k_ok + 1, (k_ok + K) // 2, K - 1):
        state = browser.evaluate(f"window.ftdesignTask.seek({k})")
        assert state["mode"] == "recovery"
        np.testing.assert_allclose(state["tip"][:2], path.waypoints[k], atol=1e-4)
        assert state["q"][2] == pytest.approx(frozen, abs=1e-9)
    recovered = _crop(browser.screenshot(tmp_path / "recovery.png"), box)
    assert np.mean(np.any(np.abs(recovered - planned) > 0.1, axis=-1)) > 0.002

    # a lost lock: the arm stays where it locked, the first lost waypoint and its reason
    state = _lock(browser, i_lost, k_lost)
    assert state["mode"] == "failed" and state["waypoint"] == k_lost
    assert state["first_failed"] == int(result.first_failed[k_lost, i_lost])
    from ftdesign.completion import REASONS

    assert state["reason"] == REASONS[int(result.reasons[k_lost, i_lost])]
    assert f"Waypoint {state['first_failed'] + 1} cannot be reached" in state["status"]
    np.testing.assert_allclose(state["tip"][:2], path.waypoints[k_lost], atol=1e-4)
    browser.screenshot(tmp_path / "lost.png")

    # the panel's control does the same as the hook, at the current waypoint
    browser.evaluate("window.ftdesignTask.resume()")
    browser.evaluate(f"window.ftdesignTask.seek({k_ok})")
    browser.evaluate("document.getElementById('joint').value = '2';"
                     "document.getElementById('freeze').click()")
    state = browser.evaluate("window.ftdesignTask.state()")
    assert state["mode"] == "recovery" and state["waypoint"] == k_ok
    assert browser.evaluate("document.getElementById('status').dataset.mode") == "recovery"
    assert browser.evaluate("window.ftdesignTask.resume()")["mode"] == "trajectory"
    errors = [e for e in browser.events if e.get("method") == "Runtime.exceptionThrown"
              or (e.get("method") == "Runtime.consoleAPICalled"
                  and e["params"].get("type") == "error")]
    assert not errors, errors
    print(f"\nscreenshots: {tmp_path / 'recovery.png'}, {tmp_path / 'lost.png'}")

    # a long path's page: a lock applies at the last embedded waypoint (same browser)
    full, _ = recovery_table(arm, result)
    budget = sum(len(r) for r in full.values()) // 3
    page = write_task_html(tmp_path / "strided.html", arm, result, max_recovery_rows=budget)
    browser.open_offline(page)
    stride = browser.evaluate("window.ftdesignTask.state().stride")
    assert stride > 1
    assert browser.evaluate("document.getElementById('stride-note') !== null")
    k = stride + 1
    state = _lock(browser, 2, k)
    assert state["waypoint"] == stride
    want = "recovery" if result.recoverable[stride, 2] else "failed"
    assert state["mode"] == want

    # a spatial arm's page: a recovered lock reaches the last pose, a lost one is the lower
    # bound's "not found", which the upper bound does not prove
    arm7, path7, result7 = spatial_case
    browser.open_offline(write_task_html(tmp_path / "spatial.html", arm7, result7, path=path7))
    browser.evaluate("window.ftdesignTask.pause()")
    K7 = path7.size
    k, i = (int(v) for v in np.argwhere(result7.recoverable[:-1])[0])
    state = _lock(browser, i, k)
    assert state["mode"] == "recovery" and state["frames"] == K7 - k
    state = browser.evaluate(f"window.ftdesignTask.seek({K7 - 1})")
    np.testing.assert_allclose(state["tip"], path7.waypoints[-1, :3], atol=1e-4)
    not_found = ~result7.recoverable[:-1] & (result7.reasons[:-1] == 4)  # REASONS[4]
    k, i = (int(v) for v in np.argwhere(not_found)[0])
    state = _lock(browser, i, k)
    assert state["mode"] == "failed" and state["reason"] == "not found"
    assert "the upper bound cannot prove it lost" in state["status"]
    browser.screenshot(tmp_path / "spatial.png")
