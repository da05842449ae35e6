"""Interactive views of robots: a self-contained 3-D page and notebook displays.

- :mod:`~ftdesign.viewer.scene` -- any chain (design, DH robot, URDF, MJCF, xacro) as the
  screws of a product of exponentials, which the page evaluates;
- :mod:`~ftdesign.viewer.page` -- the one-file HTML page (three.js embedded, no network):
  the robot with its joint axes, the design configuration, a slider per joint, the
  end-effector point and an optional point cloud; or several robots on one page, with a
  selector between them;
- :mod:`~ftdesign.viewer.ftw` -- the page of an arm with its failure-tolerant workspace
  (the cells of W(A) coloured by the reliability rho), or of several such arms (the
  members of a family);
- :mod:`~ftdesign.viewer.notebook` -- the HTML that result records show in Jupyter
  (``_repr_html_``).

Math modules never import this package at import time; records call it lazily.
"""

from .ftw import (
    planar_arm,
    workspace_cloud,
    workspace_scene,
    write_workspace_html,
    write_workspaces_html,
)
from .page import THREE_VERSION, html_page, members_page, write_html, write_members_html
from .scene import Scene, poe_forward, poe_points, scene_from

__all__ = ["THREE_VERSION", "Scene", "html_page", "members_page", "planar_arm", "poe_forward",
           "poe_points", "scene_from", "workspace_cloud", "workspace_scene", "write_html",
           "write_members_html", "write_workspace_html", "write_workspaces_html"]
