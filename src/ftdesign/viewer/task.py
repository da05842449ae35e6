"""The task on the 3-D page: the arm following its trajectory, and what happens after a lock.

:func:`task_page` draws the path of a :class:`~ftdesign.completion.TaskCompletion` as a
polyline whose waypoints are coloured by ``sum_i w_i S_i(k)`` (the chance of finishing when
a joint locks at waypoint ``k``) and animates the trajectory (planned or evaluated) along
it. A control of the page locks joint ``i`` at the current waypoint ``k``: where
``S_i(k) = 1`` the page plays the recovery motion, the other joints finishing the path
with joint ``i`` frozen; where ``S_i(k) = 0`` it marks the first waypoint the locked arm
cannot reach and says why (the record's ``first_failed`` and ``reasons``).

The recovery motions are computed here, in Python, with
:func:`~ftdesign.completion.recovery_trajectory` (planar arms) or taken from the record
(``recoveries``, spatial arms), and embedded in the page: one for every ``(i, k)`` with
``S_i(k) = 1``. A recovery from waypoint ``k`` has ``K - k`` rows, so all of them hold
about ``n K^2 / 2`` rows; above :data:`MAX_RECOVERY_ROWS` only the locks at every ``s``-th
waypoint are embedded (``s`` the smallest stride that fits; the page says so, and locks
the joint at the last embedded waypoint at or before the current one). The lock outcomes
(``S_i(k)``, the first failed waypoint and the reason) are embedded for every waypoint.

The script is ``viewer/assets/task.js``; three.js is embedded as on every page of
:mod:`ftdesign.viewer.page`. The page exposes ``window.ftdesignTask`` for tests and
scripts (``freeze(i, k)``, ``resume()``, ``seek(t)``, ``state()``; joints and waypoints
0-based there, 1-based in the panel).
"""

from __future__ import annotations

import html
import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..outputs import write_text_atomic
from .page import THREE_VERSION, _json_block, page_head, scripts
from .scene import scene_from

__all__ = ["MAX_RECOVERY_ROWS", "recovery_table", "task_page", "task_page_data",
           "write_task_html"]

#: Most configuration rows the embedded recoveries may hold together (about 25 bytes a
#: joint value in the page: 40 000 rows of a 3R arm are about 3 MB).
MAX_RECOVERY_ROWS = 40_000

#: Decimals of the joint values written into the page (1e-6 rad: micrometres at the tip).
DECIMALS = 6

TWO_PI = 2.0 * np.pi


def _unwrapped(q: NDArray[np.float64], wraps: NDArray[np.bool_]) -> NDArray[np.float64]:
    """The trajectory with the steps of full-turn revolute joints wrapped to (-pi, pi], so
    that the page's interpolation takes the short way round (as the step bound does)."""
    out = q.copy()
    out[:, wraps] = np.unwrap(q[:, wraps], axis=0)
    return out


def _stride(counts: NDArray[np.intp], K: int, max_rows: int) -> int:
    """Smallest stride ``s`` such that the recoveries at waypoints ``k = 0, s, 2s, ...``
    hold at most ``max_rows`` rows (``counts[k]`` recoverable joints at waypoint ``k``)."""
    rows = counts * (K - np.arange(counts.size))
    for s in range(1, max(counts.size, 1) + 1):
        if int(rows[::s].sum()) <= max_rows:
            return s
    return max(counts.size, 1)


def recovery_table(arm: Any, result: Any, path: Any = None, *,
                   max_rows: int = MAX_RECOVERY_ROWS
                   ) -> tuple[dict[tuple[int, int], NDArray[np.float64]], int]:
    """The recovery motions the page embeds, and their waypoint stride.

    Parameters
    ----------
    arm : Arm
        The arm of ``result`` (planar 3R/4R, or spatial with recoveries in the record).
    result : TaskCompletion
    path : TaskPath, optional
        Default ``result.path``.
    max_rows : int
        Most rows of all recoveries together (see the module notes).

    Returns
    -------
    recoveries : dict of (int, int) to ndarray, shape (K - k, n)
        For each embedded ``(i, k)`` with ``S_i(k) = 1`` (0-based, ``k <= K - 2``), the motion
        from the trajectory's ``q_k`` (unwrapped as the page draws it) to the last waypoint,
        with joint ``i`` frozen.
    stride : int
        The locks of waypoints ``0, s, 2s, ...`` are embedded (1: all of them).

    Raises
    ------
    ValueError
        If ``max_rows`` is below 1, or the record has no path.
    RuntimeError
        If a lock the record counts as recoverable has no recovery (an inconsistent record).
    """
    if int(max_rows) < 1:
        raise ValueError(f"max_rows must be at least 1, got {max_rows}")
    path = result.path if path is None else path
    if path is None:
        raise ValueError("the task page needs the path: give path, or a record that holds it")
    S = np.asarray(result.recoverable, dtype=bool)
    K, n = S.shape
    live = S[:-1] if K > 1 else np.zeros((0, n), dtype=bool)
    stride = _stride(live.sum(axis=1), K, int(max_rows))
    q = _unwrapped(np.asarray(result.trajectory, dtype=float), _wrapping(arm))
    out: dict[tuple[int, int], NDArray[np.float64]] = {}
    if not arm.is_planar:
        given = result.recoveries or {}
        for k, i in np.argwhere(live):
            if k % stride:
                continue
            rec = given.get((int(i), int(k)))
            if rec is None:
                raise RuntimeError(f"joint {i} locked at waypoint {k} is counted recoverable "
                                   "but the record holds no recovery")
            rows = _unwrapped(np.asarray(rec, dtype=float), _wrapping(arm))
            out[(int(i), int(k))] = rows - rows[0] + q[k]  # whole turns off, for wraps
        return out, stride
    from ..completion import check_tracking, recovery_trajectory

    track = check_tracking(arm.link_lengths, physical_limits=arm.physical_limits,
                           artificial_limits=arm.artificial_limits, max_step=result.max_step,
                           locked_samples=result.locked_samples or 72)
    points = np.asarray(path.waypoints, dtype=float)
    for k, i in np.argwhere(live):
        if k % stride:
            continue
        rec = recovery_trajectory(track, points, int(i), q[k], int(k))
        if rec is None:
            raise RuntimeError(f"joint {i} locked at waypoint {k} is counted recoverable "
                               "but no recovery motion was found")
        out[(int(i), int(k))] = rec
    return out, stride


def _wrapping(arm: Any) -> NDArray[np.bool_]:
    C = np.asarray(arm.physical_limits, dtype=float)
    revolute = np.array([t == "revolute" for t in arm.joint_types])
    return revolute & ~((C[:, 1] - C[:, 0]) < TWO_PI)


def _robot(arm: Any) -> Any:
    if arm.is_planar:
        from .ftw import planar_arm

        return planar_arm(arm.link_lengths, arm.physical_limits)
    return arm.chain


def _rounded(a: Any) -> list:
    return np.round(np.asarray(a, dtype=float), DECIMALS).tolist()


def task_page_data(arm: Any, result: Any, *, path: Any = None, title: str | None = None,
                   max_recovery_rows: int = MAX_RECOVERY_ROWS) -> dict[str, Any]:
    """The JSON block ``ftdesign-task`` of the page (and the robot's scene).

    Parameters
    ----------
    arm : Arm
    result : TaskCompletion
    path : TaskPath, optional
        Default ``result.path`` (the placed path after a placement search).
    title : str, optional
    max_recovery_rows : int
        See :func:`recovery_table`.

    Returns
    -------
    dict
        ``scene`` (:meth:`~ftdesign.viewer.Scene.to_dict`, at the first waypoint),
        ``waypoints`` (K x 3, metres; planar paths at z = 0), ``trajectory`` (K x n,
        unwrapped), ``per_waypoint`` (``sum_i w_i S_i(k)``), ``weights``, ``per_joint``,
        ``recoverable`` (K x n, 0/1; for spatial arms the lower bound's, with
        ``recoverable_upper`` the upper bound's, else None), ``planar``, ``first_failed``
        (K x n, 0-based, -1 where the lock is recovered), ``reasons`` (K x n strings),
        ``recoveries`` (``[{"joint", "waypoint", "rows"}]``, 0-based), ``stride``,
        ``probability``, ``mode`` and, for spatial arms, ``probability_upper``.
    """
    from ..completion import REASONS

    path = result.path if path is None else path
    recoveries, stride = recovery_table(arm, result, path, max_rows=max_recovery_rows)
    X = np.asarray(path.waypoints, dtype=float)
    K = X.shape[0]
    points = np.zeros((K, 3))
    d = min(X.shape[1], 3)
    points[:, :d] = X[:, :d]
    q = _unwrapped(np.asarray(result.trajectory, dtype=float), _wrapping(arm))
    name = title if title is not None else (
        f"{arm.name}: task completion ({result.mode})")
    scene = scene_from(_robot(arm), q[0], title=name)
    reasons = np.asarray(result.reasons, dtype=int)
    data = {
        "scene": scene.to_dict(),
        "mode": result.mode,
        "probability": float(result.probability),
        "probability_upper": (None if result.probability_upper is None
                              else float(result.probability_upper)),
        "waypoints": _rounded(points),
        "trajectory": _rounded(q),
        "per_waypoint": _rounded(result.per_waypoint),
        "weights": _rounded(result.weights),
        "per_joint": _rounded(result.per_joint),
        "recoverable": np.asarray(result.recoverable, dtype=int).tolist(),
        "recoverable_upper": (None if result.recoverable_upper is None else
                              np.asarray(result.recoverable_upper, dtype=int).tolist()),
        "planar": bool(arm.is_planar),
        "first_failed": np.asarray(result.first_failed, dtype=int).tolist(),
        "reasons": [[REASONS[r] for r in row] for row in reasons],
        "recoveries": [{"joint": i, "waypoint": k, "rows": _rounded(rows)}
                       for (i, k), rows in sorted(recoveries.items(), key=lambda t: t[0][::-1])],
        "stride": int(stride),
        "max_step_deg": float(np.degrees(result.max_step)),
    }
    return data


_TASK_STYLE = """
#panel { width: 330px; }
.row { display: flex; align-items: center; gap: 8px; margin: 6px 0; }
.row input[type=range] { flex: 1; }
#status { margin: 8px 0; padding: 6px 8px; border-radius: 4px; background: #eef0f4;
          font-size: 13px; }
#status[data-mode=recovery] { background: #e6f4ea; }
#status[data-mode=failed] { background: #fdecea; }
#strip { width: 100%; height: auto; cursor: crosshair; border: 1px solid #d0d5dc;
         image-rendering: pixelated; }
.bar { height: 10px; border-radius: 2px;
       background: linear-gradient(to right, #a50026, #f46d43, #fee08b, #a6d96a, #1a9850); }
.ends { display: flex; justify-content: space-between; font-size: 11px; color: #4a5568; }
table.joints { border-collapse: collapse; font-size: 12px; margin: 6px 0; }
table.joints td, table.joints th { border: 1px solid #d0d5dc; padding: 1px 6px;
                                   text-align: right; }
"""


def _panel(data: dict[str, Any]) -> str:
    n = len(data["weights"])
    K = len(data["waypoints"])
    title = html.escape(data["scene"]["title"])
    options = "".join(f'<option value="{i}">joint {i + 1} (w = {w:.3f})</option>'
                      for i, w in enumerate(data["weights"]))
    rows = "".join(f"<tr><td>{i + 1}</td><td>{w:.3f}</td><td>{f:.3f}</td></tr>"
                   for i, (w, f) in enumerate(zip(data["weights"], data["per_joint"],
                                                  strict=True)))
    if data["probability_upper"] is None:
        prob = f"P(complete) = {data['probability']:.4f}"
    else:
        prob = (f"P(complete) in [{data['probability']:.4f}, "
                f"{data['probability_upper']:.4f}] (lower: recoveries found and verified)")
    stride = "" if data["stride"] == 1 else (
        f'<div class="hint" id="stride-note">The page holds the recovery motions of the '
        f'locks at every {data["stride"]}-th waypoint (a long path); a lock applies at the '
        f'last such waypoint at or before the current one.</div>')
    return f"""<canvas id="view"></canvas>
<div id="panel">
  <h1 id="title">{title}</h1>
  <div class="hint">{data['mode']}: {prob} over {K} waypoints, max step
  {data['max_step_deg']:g}&deg;. Drag to turn, wheel to zoom, shift-drag to pan.</div>
  <div class="row"><button id="play" type="button">pause</button>
    <input type="range" id="time" min="0" max="{K - 1}" step="0.01" value="0">
    <span id="time-label"></span></div>
  <div class="row"><label>speed <select id="speed">
    <option value="2">2</option><option value="5">5</option>
    <option value="10" selected>10</option><option value="25">25</option></select>
    waypoints/s</label></div>
  <div class="row"><select id="joint">{options}</select>
    <button id="freeze" type="button">lock it here</button></div>
  <button id="resume" type="button">back to the {data['mode']}ned trajectory</button>
  <div id="status" data-mode="trajectory"></div>
  <div class="hint">S_i(k), joints (rows) against waypoints: green, a lock there is recovered;
  red, the task is lost. Click a cell to lock that joint at that waypoint.</div>
  <canvas id="strip" width="{max(K, 2)}" height="{n}"></canvas>
  <div class="hint">waypoints: chance of finishing if a joint locks there, sum_i w_i
  S_i(k)</div>
  <div class="bar"></div><div class="ends"><span>0</span><span>1</span></div>
  <table class="joints"><tr><th>joint</th><th>w</th><th>completion</th></tr>{rows}</table>
  {stride}
  <div class="hint">three.js {THREE_VERSION} (MIT licence, embedded).</div>
</div>
<div id="error"></div>"""


def task_page(arm: Any, result: Any, *, path: Any = None, title: str | None = None,
              max_recovery_rows: int = MAX_RECOVERY_ROWS) -> str:
    """The self-contained 3-D page of a task-completion result, as HTML text.

    Parameters
    ----------
    arm : Arm
        The arm of ``result``.
    result : TaskCompletion
    path : TaskPath, optional
        Default ``result.path``.
    title : str, optional
    max_recovery_rows : int
        See :func:`recovery_table`.

    Returns
    -------
    str
        One HTML document, three.js and ``task.js`` embedded; nothing is fetched.
    """
    from .page import _STYLE

    data = task_page_data(arm, result, path=path, title=title,
                          max_recovery_rows=max_recovery_rows)
    return f"""{page_head(f"{data['scene']['title']} - ftdesign task")}
<style>{_STYLE}{_TASK_STYLE}</style>
</head>
<body>
{_panel(data)}
<script type="application/json" id="ftdesign-task">{_json_block(data)}</script>
{scripts("task.js")}
</body>
</html>
"""


def write_task_html(file: str | os.PathLike[str], arm: Any, result: Any, *,
                    path: Any = None, **options: Any) -> Path:
    """Write :func:`task_page` to ``file`` atomically and return the path (``options``:
    ``title``, ``max_recovery_rows``)."""
    return write_text_atomic(file, task_page(arm, result, path=path, **options))
