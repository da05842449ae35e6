"""The self-contained 3-D page: one HTML file with three.js, the viewer and the scene.

:func:`html_page` shows one robot; :func:`members_page` shows several (the members of a
family, say) on one page, with a selector that switches between them.

three.js (vendored from its npm package with its MIT licence, in
``viewer/assets/vendor/three``) and the viewer script (``viewer/assets/viewer.js``) are
embedded in the page, three.js gzipped and base64-encoded (the browser inflates it with
``DecompressionStream``), so the page opens from a file, offline, in any current browser
with WebGL. Nothing is fetched.
"""

from __future__ import annotations

import base64
import gzip
import html
import json
import os
from collections.abc import Sequence
from functools import lru_cache
from importlib import resources
from pathlib import Path

from numpy.typing import ArrayLike

from ..outputs import write_text_atomic
from .scene import Scene, scene_from

__all__ = ["THREE_VERSION", "html_page", "members_page", "write_html", "write_members_html",
           "asset_text"]

#: Version of the vendored three.js (``viewer/assets/vendor/three/SOURCE.txt``).
THREE_VERSION = "0.187.0"


def asset_text(name: str) -> str:
    """Text of a packaged viewer asset, by its path below ``viewer/assets``, such as
    ``"vendor/three/LICENSE"``."""
    return resources.files("ftdesign.viewer").joinpath("assets", *name.split("/")).read_text(
        encoding="utf-8")


@lru_cache(maxsize=4)
def _packed(name: str) -> str:
    """gzip (fixed time stamp, so pages are reproducible) and base64 of an asset."""
    data = gzip.compress(asset_text(name).encode("utf-8"), compresslevel=9, mtime=0)
    return base64.b64encode(data).decode("ascii")


def _wrap(b64: str, width: int = 120) -> str:
    return "\n".join(b64[i:i + width] for i in range(0, len(b64), width))


_STYLE = """
html, body { margin: 0; height: 100%; font: 14px/1.4 system-ui, sans-serif; color: #1a202c; }
body { display: flex; }
#view { flex: 1; height: 100%; display: block; min-width: 0; cursor: grab; }
#panel { width: 300px; padding: 14px 16px; overflow-y: auto; background: #fff;
         border-left: 1px solid #d0d5dc; box-sizing: border-box; }
h1 { font-size: 17px; margin: 0 0 4px; }
.hint, #ee-readout, #cloud-range { color: #4a5568; font-size: 12px; }
.joint { margin: 10px 0; }
.joint label { display: flex; align-items: center; gap: 6px; }
.joint .value { margin-left: auto; font-variant-numeric: tabular-nums; }
.joint input { width: 100%; }
.swatch { width: 10px; height: 10px; border-radius: 2px; display: inline-block; }
.toggles label { display: block; margin: 3px 0; }
.member { display: block; margin: 8px 0; }
.member select { width: 100%; margin-top: 3px; }
button { margin: 8px 0; }
#error { display: none; position: fixed; left: 20px; top: 20px; max-width: 60%;
         background: #fff5f5; border: 1px solid #c53030; padding: 12px; color: #c53030; }
"""


def _cloud_name(scene: Scene) -> str:
    """The cloud's legend in the panel (the page script writes the same for each member)."""
    if not len(scene.cloud):
        return "point cloud"
    return f"{scene.cloud_label or 'point cloud'} ({len(scene.cloud)} points)"


def _body(scene: Scene, labels: Sequence[str] = (), initial: int = 0) -> str:
    title = html.escape(scene.title)
    cloud = (f'<label><input type="checkbox" id="show-cloud" checked> <span id="cloud-name">'
             f'{html.escape(_cloud_name(scene))}</span></label><div id="cloud-range"></div>')
    selector = ""
    if labels:
        options = "".join(f'<option value="{k}"{" selected" if k == initial else ""}>'
                          f'{html.escape(label)}</option>' for k, label in enumerate(labels))
        selector = (f'\n  <label class="member">shown: <select id="member">{options}</select>'
                    f'</label>')
    return f"""<canvas id="view"></canvas>
<div id="panel">
  <h1 id="title">{title}</h1>{selector}
  <div class="hint">{scene.n} joints. Drag to turn, wheel to zoom, shift-drag to pan.
  The faint robot is the design configuration.</div>
  <div id="joints"></div>
  <button id="reset" type="button">back to the design configuration</button>
  <div id="ee-readout"></div>
  <div class="toggles">
    <label><input type="checkbox" id="show-axes" checked> joint axes</label>
    <label><input type="checkbox" id="show-design" checked> design configuration</label>
    {cloud}
  </div>
  <div class="hint">three.js {THREE_VERSION} (MIT licence, embedded).</div>
</div>
<div id="error"></div>"""


def html_page(robot: object, q: ArrayLike | None = None, *, title: str | None = None,
              points: ArrayLike | None = None, point_values: ArrayLike | None = None,
              points_label: str = "", point_range: ArrayLike | None = None) -> str:
    """The 3-D page of a robot, as HTML text.

    Parameters
    ----------
    robot : RobotDesign, DHRobot, KinematicChain or Scene
        A design opens at its design configuration.
    q : array_like, shape (n,), optional
        Configuration shown first (see :func:`~ftdesign.viewer.scene_from`).
    title : str, optional
    points : array_like, shape (N, 3), optional
        Point cloud, for example the failure-tolerant workspace positions.
    point_values : array_like, shape (N,), optional
        Values colouring the cloud.
    points_label : str
        Legend of the cloud.
    point_range : array_like, shape (2,), optional
        Values at the dark and the yellow end of the colour scale (default: the values'
        own range).

    Returns
    -------
    str
        One self-contained HTML document (about 0.6 MB: three.js is embedded).

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> page = html_page(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3), [0.0, 0.5, 0.5])
    >>> page.startswith("<!DOCTYPE html>"), "http" in page.split("<script")[0]
    (True, False)
    """
    scene = robot if isinstance(robot, Scene) else scene_from(
        robot, q, title=title, points=points, point_values=point_values,
        points_label=points_label, point_range=point_range)
    return _document(scene)


def members_page(members: Sequence[tuple[str, Scene]], *, initial: int = 0) -> str:
    """One 3-D page of several robots, with a selector that switches between them.

    Parameters
    ----------
    members : sequence of (str, Scene)
        A label (the selector's entry) and the scene of each robot, in the selector's order.
    initial : int
        0-based index of the robot shown when the page opens (its scene is also the page's
        ``ftdesign-scene`` block, as on a one-robot page).

    Returns
    -------
    str
        One self-contained HTML document. The other members' scenes are in the JSON block
        ``ftdesign-members`` (``{"initial": k, "members": [{"label", "scene"}, ...]}``,
        ``scene`` null for the initial one).

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.viewer import scene_from
    >>> a = scene_from(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3), [0.0, 0.5, 0.5], title="a")
    >>> b = scene_from(DHRobot((DHLink(0.5, 0.0, 0.0),) * 3), [0.0, 0.5, 0.5], title="b")
    >>> page = members_page([("first", a), ("second", b)], initial=1)
    >>> '<option value="1" selected>second</option>' in page
    True
    """
    members = list(members)
    if not members:
        raise ValueError("members_page needs at least one member")
    for label, scene in members:
        if not isinstance(label, str) or not isinstance(scene, Scene):
            raise TypeError("each member must be a (label, Scene) pair, got "
                            f"({type(label).__name__}, {type(scene).__name__})")
    if not 0 <= int(initial) < len(members):
        raise ValueError(f"initial must be a member index from 0 to {len(members) - 1}, "
                         f"got {initial}")
    initial = int(initial)
    listing = {"initial": initial,
               "members": [{"label": label, "scene": None if k == initial else scene.to_dict()}
                           for k, (label, scene) in enumerate(members)]}
    return _document(members[initial][1], listing, [label for label, _ in members])


def page_head(title: str) -> str:
    """The start of every page, to its ``<title>`` (``title`` is escaped here)."""
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="ftdesign">
<title>{html.escape(title)}</title>"""


def scripts(name: str) -> str:
    """The scripts that end every page: three.js (gzip + base64, unpacked by the page) and
    the page's own script ``name``, after the helpers of ``common.js`` it shares."""
    script = asset_text("common.js") + "\n" + asset_text(name)
    if "</script" in script.lower():  # pragma: no cover - guarded for future edits
        raise RuntimeError(f"{name} and common.js must not contain '</script'")
    return f"""<script type="application/octet-stream" id="three-core">
{_wrap(_packed("vendor/three/three.core.js"))}
</script>
<script type="application/octet-stream" id="three-module">
{_wrap(_packed("vendor/three/three.module.js"))}
</script>
<script type="module">
{script}
</script>"""


def _json_block(obj: object) -> str:
    data = json.dumps(obj, allow_nan=False, separators=(",", ":"))
    return data.replace("</", "<\\/")  # no "</script>" inside a JSON block


def _document(scene: Scene, listing: dict | None = None, labels: Sequence[str] = ()) -> str:
    data = _json_block(scene.to_dict())
    members = ("" if listing is None else '<script type="application/json" '
               f'id="ftdesign-members">{_json_block(listing)}</script>\n')
    return f"""{page_head(f"{scene.title} - ftdesign 3-D view")}
<style>{_STYLE}</style>
</head>
<body>
{_body(scene, labels, 0 if listing is None else listing["initial"])}
<script type="application/json" id="ftdesign-scene">{data}</script>
{members}{scripts("viewer.js")}
</body>
</html>
"""


def write_html(path: str | os.PathLike[str], robot: object, q: ArrayLike | None = None,
               **options) -> Path:
    """Write :func:`html_page` to ``path`` atomically and return the path.

    ``options`` are those of :func:`html_page` (``title``, ``points``, ``point_values``,
    ``points_label``, ``point_range``).
    """
    return write_text_atomic(path, html_page(robot, q, **options))


def write_members_html(path: str | os.PathLike[str], members: Sequence[tuple[str, Scene]], *,
                       initial: int = 0) -> Path:
    """Write :func:`members_page` to ``path`` atomically and return the path."""
    return write_text_atomic(path, members_page(members, initial=initial))
