"""The failure-tolerant workspace on the 3-D page: an arm with its reliability map as a cloud.

:func:`workspace_cloud` turns a :class:`~ftdesign.ftw.result.FailureTolerantWorkspace` into
the cell centres of W(A) coloured by the reliability rho(x) = sum_i w_i [x in T_i(A)], so
the failure-tolerant workspace FTW(A) is the part of the cloud where every T_i holds.
:func:`write_workspace_html` writes the page of an arm together with that cloud, on the
fixed colour scale rho = 0 (dark) to rho = 1 (yellow), so that when every weight is
positive the yellow points are FTW(A); :func:`planar_arm` is the planar arm that
:func:`~ftdesign.ftw.planar.planar_ftw` measures, as a chain the page can draw.
:func:`write_workspaces_html` puts several arms with their workspaces on one page (the
members of a family), with a selector between them.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..kinematics import DHLink, DHRobot
from ..kinematics.chain import KinematicChain
from .page import write_html, write_members_html
from .scene import Scene, as_chain, scene_from

if TYPE_CHECKING:  # the ftw package is imported only when a workspace is drawn
    from ..ftw import FailureTolerantWorkspace

__all__ = ["MAX_CLOUD_POINTS", "MAX_PAGE_POINTS", "planar_arm", "workspace_cloud",
           "workspace_scene", "write_workspace_html", "write_workspaces_html"]

#: Most cells a page's cloud holds; beyond it a regular sub-lattice of the grid is shown
#: (the page stays small, and the browser colours the cloud in one pass).
MAX_CLOUD_POINTS = 20_000

#: Most cells the clouds of a several-arm page hold together (each arm gets an equal share,
#: at most :data:`MAX_CLOUD_POINTS` and at least :data:`MIN_SHARE_POINTS`).
MAX_PAGE_POINTS = 60_000
MIN_SHARE_POINTS = 2_000


def workspace_cloud(result: FailureTolerantWorkspace, max_points: int = MAX_CLOUD_POINTS
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Cell centres of W(A) and the reliability rho there.

    Parameters
    ----------
    result : FailureTolerantWorkspace
        A planar (2-D grid, placed in the plane z = 0) or spatial workspace.
    max_points : int
        At most this many points: above it, only the cells whose indices are all multiples
        of the smallest stride ``s`` that fits are kept (a regular sub-lattice, no sampling).

    Returns
    -------
    points : ndarray, shape (N, 3)
        Cell centres in the arm's world frame.
    rho : ndarray, shape (N,)
        Reliability at each point, in [0, 1].
    stride : int
        ``s`` (1: every cell of W(A) is shown).

    Examples
    --------
    >>> from ftdesign.ftw.planar import planar_ftw
    >>> r = planar_ftw([1.0, 1.0, 1.0], resolution=16)
    >>> pts, rho, s = workspace_cloud(r)
    >>> pts.shape == (int(r.pre_failure.sum()), 3), s, bool(np.all(pts[:, 2] == 0))
    (True, 1, True)
    """
    from ..ftw import FailureTolerantWorkspace

    if not isinstance(result, FailureTolerantWorkspace):
        raise TypeError(f"result must be a FailureTolerantWorkspace, got "
                        f"{type(result).__name__}")
    if int(max_points) < 1:
        raise ValueError(f"max_points must be at least 1, got {max_points}")
    inside = np.asarray(result.pre_failure, dtype=bool)
    stride = 1
    keep = inside
    while int(keep.sum()) > max_points:
        stride += 1
        lattice = np.zeros_like(inside)
        lattice[tuple(slice(None, None, stride) for _ in range(inside.ndim))] = True
        keep = inside & lattice
    idx = np.nonzero(keep)
    centres = np.stack([result.grid.axes()[k][idx[k]] for k in range(result.grid.dim)],
                       axis=-1).reshape(-1, result.grid.dim)
    points = np.zeros((len(centres), 3))
    points[:, :result.grid.dim] = centres
    return points, np.asarray(result.reliability, dtype=float)[idx], stride


def planar_arm(links: ArrayLike, joint_limits: ArrayLike | None = None) -> KinematicChain:
    """The planar arm of :func:`~ftdesign.ftw.planar.planar_ftw` as a DH chain.

    Parameters
    ----------
    links : array_like, shape (n,)
        Link lengths: ``a_i = l_i``, ``alpha_i = d_i = 0``, base at the origin, so the
        joint angles and the plane are those of the workspace grid.
    joint_limits : array_like, shape (n, 2), optional
        Physical ranges C, radians (``-inf``/``inf`` where unlimited).

    Returns
    -------
    KinematicChain

    Examples
    --------
    >>> arm = planar_arm([1.0, 0.5, 0.25])
    >>> arm.forward_kinematics([0.0, 0.0, 0.0])[:3, 3].tolist()
    [1.75, 0.0, 0.0]
    """
    from ..interop.dh import dh_chain

    lengths = np.asarray(links, dtype=float).ravel()
    robot = DHRobot(tuple(DHLink(float(v), 0.0, 0.0) for v in lengths), name="planar arm")
    if joint_limits is None:
        return dh_chain(robot)
    C = np.asarray(joint_limits, dtype=float).reshape(len(lengths), 2)
    return dh_chain(robot, C[:, 0], C[:, 1])


def workspace_scene(robot: object, result: FailureTolerantWorkspace,
                    q: ArrayLike | None = None, *, title: str | None = None,
                    max_points: int = MAX_CLOUD_POINTS) -> Scene:
    """The 3-D scene of an arm with its failure-tolerant workspace as a cloud.

    Parameters
    ----------
    robot : RobotDesign, DHRobot or KinematicChain
        The arm, in the frame of ``result`` (for a planar workspace, :func:`planar_arm`).
    result : FailureTolerantWorkspace
    q : array_like, shape (n,), optional
        Configuration shown first. Default: a design's own configuration, otherwise the
        middle of the artificial limits A (inside the chain's limits).
    title : str, optional
    max_points : int
        See :func:`workspace_cloud`.

    Returns
    -------
    Scene
        The cloud is W(A) coloured by rho on the fixed scale 0 to 1.
    """
    chain, design_q, _ = as_chain(robot)
    if chain.n != result.n:
        raise ValueError(f"the robot has {chain.n} joints but the workspace {result.n}")
    if q is None and design_q is None:
        mid = np.asarray(result.artificial_limits, dtype=float).mean(axis=1)
        q = np.clip(mid, chain.lower, chain.upper)
    points, rho, stride = workspace_cloud(result, max_points)
    label = "reliability rho on W(A)"
    if stride > 1:
        label += f", every {stride}-th cell along each axis"
    name = title if title is not None else (
        f"{getattr(chain, 'name', '') or 'arm'}: failure-tolerant workspace")
    return scene_from(robot, q, title=name, points=points, point_values=rho,
                      points_label=label, point_range=(0.0, 1.0))


def write_workspace_html(path: str | os.PathLike[str], robot: object,
                         result: FailureTolerantWorkspace, q: ArrayLike | None = None, *,
                         title: str | None = None, max_points: int = MAX_CLOUD_POINTS) -> Path:
    """Write the 3-D page of an arm with its failure-tolerant workspace as a cloud.

    Parameters
    ----------
    path : path-like
        The HTML file (written atomically).
    robot, result, q, title, max_points
        See :func:`workspace_scene`.

    Returns
    -------
    Path
    """
    return write_html(path, workspace_scene(robot, result, q, title=title,
                                            max_points=max_points))


def write_workspaces_html(path: str | os.PathLike[str],
                          arms: Sequence[tuple[str, object, FailureTolerantWorkspace]], *,
                          initial: int = 0, titles: Sequence[str] | None = None,
                          max_points: int | None = None) -> Path:
    """Write one 3-D page of several arms, each with its failure-tolerant workspace.

    The page opens on arm ``initial``; a selector in its panel shows any other (its robot,
    sliders and cloud), for example every member of a family.

    Parameters
    ----------
    path : path-like
        The HTML file (written atomically).
    arms : sequence of (str, robot, FailureTolerantWorkspace)
        The selector's label, the arm (see :func:`workspace_scene`) and its workspace.
    initial : int
        0-based index of the arm shown first.
    titles : sequence of str, optional
        Each arm's title (default: the arm's name).
    max_points : int, optional
        Most cloud points per arm. Default: an equal share of :data:`MAX_PAGE_POINTS`,
        between :data:`MIN_SHARE_POINTS` and :data:`MAX_CLOUD_POINTS`.

    Returns
    -------
    Path
    """
    arms = list(arms)
    if not arms:
        raise ValueError("write_workspaces_html needs at least one arm")
    if titles is not None and len(titles) != len(arms):
        raise ValueError(f"titles must have one entry per arm ({len(arms)}), got {len(titles)}")
    if max_points is None:
        max_points = min(MAX_CLOUD_POINTS, max(MIN_SHARE_POINTS, MAX_PAGE_POINTS // len(arms)))
    members = [(label, workspace_scene(robot, result, title=None if titles is None
                                       else titles[k], max_points=max_points))
               for k, (label, robot, result) in enumerate(arms)]
    return write_members_html(path, members, initial=initial)
