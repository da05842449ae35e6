"""Figures of the planar failure-tolerant workspace (:mod:`ftdesign.ftw.planar`).

- :func:`plot_workspace_sets`: the pre-failure workspace W(A) shaded, each T_i(A) outlined
  in its joint's colour, FTW(A) filled;
- :func:`plot_reliability_map`: rho over W(A) as a colour map, with the arm drawn at the
  middle of its artificial limits and each joint's limit wedge;
- :func:`plot_design_comparison`: FTW areas of several designs (the literature
  comparison of ``docs/workspace.md``).

Every ``plot_*`` function draws on a matplotlib ``Axes`` (a new
:class:`~matplotlib.figure.Figure` when ``ax`` is omitted) and returns it;
:func:`planar_workspace_figures` writes the standard pair through
:func:`ftdesign.plotting.save.save_figure`. Spatial results have their own figures in
:mod:`ftdesign.plotting.ftw_spatial`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Wedge
from numpy.typing import ArrayLike, NDArray

from ..ftw import FailureTolerantWorkspace
from .save import save_figures

__all__ = [
    "arm_points",
    "planar_workspace_figures",
    "plot_design_comparison",
    "plot_reliability_map",
    "plot_workspace_sets",
]

_W_COLOUR = "#dcdcdc"
_FTW_COLOUR = "#1f4e79"
_JOINT_COLOURS = ("#d62728", "#2ca02c", "#ff7f0e", "#9467bd")
_ARM_COLOUR = "0.15"
#: Radius of a limit wedge, as a fraction of the shorter adjacent link (or of the reach).
WEDGE_FRACTION = 0.35


def _check(result: FailureTolerantWorkspace) -> FailureTolerantWorkspace:
    if not isinstance(result, FailureTolerantWorkspace) or result.grid.dim != 2:
        raise TypeError("result must be a planar FailureTolerantWorkspace (a 2-D grid), "
                        f"got {type(result).__name__}")
    if result.link_lengths is None:
        raise ValueError("result has no link lengths (link_lengths); use planar_ftw")
    return result


def _axes(ax: Any, size: tuple[float, float] = (5.6, 5.0)) -> Any:
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot()


def _extent(r: FailureTolerantWorkspace) -> list[float]:
    (x0, y0), h, (nx, ny) = r.grid.origin, r.grid.cell_size, r.grid.shape
    return [x0, x0 + nx * h, y0, y0 + ny * h]


def _image(mask: NDArray) -> NDArray:
    return np.asarray(mask).T  # masks are indexed [ix, iy]; images [row = y, col = x]


def arm_points(lengths: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Joint positions and the end effector of a planar arm at relative angles ``q``.

    Returns
    -------
    ndarray, shape (n + 1, 2)

    Examples
    --------
    >>> arm_points([1.0, 1.0], [0.0, np.pi / 2]).round(12).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
    """
    ln = np.asarray(lengths, float)
    cum = np.cumsum(np.asarray(q, float))
    steps = np.stack([ln * np.cos(cum), ln * np.sin(cum)], axis=1)
    return np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])


def plot_workspace_sets(result: FailureTolerantWorkspace, ax: Any = None, *,
                        title: str | None = None) -> Any:
    """W(A) shaded, each T_i(A) outlined (its part outside W(A) dashed), FTW(A) filled."""
    r = _check(result)
    ax = _axes(ax)
    ext = _extent(r)
    ax.imshow(np.where(_image(r.pre_failure), 1.0, np.nan), origin="lower", extent=ext,
              cmap="Greys", vmin=0, vmax=4, interpolation="nearest")
    ax.imshow(np.where(_image(r.ftw), 1.0, np.nan), origin="lower", extent=ext,
              cmap=_single(_FTW_COLOUR), vmin=0, vmax=1, interpolation="nearest", alpha=0.85)
    xs, ys = r.grid.axes()
    handles: list[Any] = [Patch(color=_W_COLOUR, label=f"W(A)  {r.pre_failure_measure:.3g}"),
                          Patch(color=_FTW_COLOUR, label=f"FTW(A)  {r.ftw_measure:.3g}")]
    for i in range(r.n):
        colour = _JOINT_COLOURS[i % len(_JOINT_COLOURS)]
        t = r.tolerant[i].astype(float)
        if t.any() and not t.all():
            ax.contour(xs, ys, _image(t), levels=[0.5], colors=[colour], linewidths=1.4)
        handles.append(Line2D([], [], color=colour, lw=1.4,
                              label=f"T_{i + 1}(A), joint {i + 1} locked  "
                                    f"{r.tolerant_measure[i]:.3g} in W"))
    ax.set_aspect("equal")
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.85)
    ax.set_title(title or _caption(r), fontsize=9)
    return ax


def _single(colour: str) -> Any:
    from matplotlib.colors import ListedColormap

    return ListedColormap([colour])


def _middle_configuration(r: FailureTolerantWorkspace) -> NDArray[np.float64]:
    return r.artificial_limits.mean(axis=1)


def plot_reliability_map(result: FailureTolerantWorkspace, ax: Any = None, *,
                         q: ArrayLike | None = None, title: str | None = None) -> Any:
    """rho(x) = sum_i w_i [x in T_i(A)] over W(A), with the arm and its limit wedges.

    Parameters
    ----------
    result : FailureTolerantWorkspace
    ax : matplotlib Axes, optional
    q : array_like, shape (n,), optional
        Relative joint angles (radians) of the drawn arm; default the middle of A.
    title : str, optional
    """
    r = _check(result)
    ax = _axes(ax, (6.2, 5.0))
    ext = _extent(r)
    rho = np.where(_image(r.pre_failure), _image(r.reliability), np.nan)
    im = ax.imshow(rho, origin="lower", extent=ext, cmap="viridis", vmin=0.0, vmax=1.0,
                   interpolation="nearest")
    cbar = ax.figure.colorbar(im, ax=ax, shrink=0.85)
    cbar.set_label("rho: probability of finishing a task after one failure")
    lengths = np.asarray(r.link_lengths, float)
    qq = _middle_configuration(r) if q is None else np.asarray(q, float)
    pts = arm_points(lengths, qq)
    heading = np.r_[0.0, np.cumsum(qq)]
    reach = float(lengths.sum())
    for i in range(r.n):
        lo, hi = r.artificial_limits[i]
        near = [lengths[j] for j in (i - 1, i) if 0 <= j < r.n and lengths[j] > 0]
        radius = WEDGE_FRACTION * (min(near) if near else reach)
        colour = _JOINT_COLOURS[i % len(_JOINT_COLOURS)]
        if hi - lo >= 2 * np.pi - 1e-9:
            theta1, theta2 = 0.0, 360.0
        else:
            theta1, theta2 = np.degrees(heading[i] + lo), np.degrees(heading[i] + hi)
        ax.add_patch(Wedge(pts[i], radius, theta1, theta2, facecolor=colour, alpha=0.35,
                           edgecolor=colour, lw=1.0))
    ax.plot(pts[:, 0], pts[:, 1], "-", color=_ARM_COLOUR, lw=2.5, solid_capstyle="round")
    ax.plot(pts[:-1, 0], pts[:-1, 1], "o", color="white", mec=_ARM_COLOUR, ms=6)
    ax.plot(pts[-1, 0], pts[-1, 1], "s", color=_ARM_COLOUR, ms=5)
    handles = [Patch(facecolor=_JOINT_COLOURS[i % len(_JOINT_COLOURS)], alpha=0.35,
                     label=f"joint {i + 1}: A = [{np.degrees(r.artificial_limits[i, 0]):.0f}, "
                           f"{np.degrees(r.artificial_limits[i, 1]):.0f}] deg, "
                           f"w = {r.weights[i]:.2f}")
               for i in range(r.n)]
    ax.legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.85)
    ax.set_aspect("equal")
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(title or f"reliability map: R(A) = {r.expected_tolerant_measure:.3g}, "
                          f"R/|W| = {r.expected_fraction:.2f}", fontsize=9)
    return ax


def plot_design_comparison(names: Sequence[str], areas: ArrayLike, ax: Any = None, *,
                           highlight: int | None = None, xlabel: str = "|FTW(A)|",
                           ylabel: str = "design", title: str | None = None) -> Any:
    """Horizontal bars of the FTW areas of named designs (``highlight`` one of them)."""
    a = np.asarray(areas, float)
    if a.shape != (len(names),):
        raise ValueError(f"areas must have one value per name ({len(names)}), got {a.shape}")
    ax = _axes(ax, (6.4, 0.9 + 0.32 * len(names)))
    colours = ["#8da0cb"] * len(names)
    if highlight is not None:
        colours[highlight] = _FTW_COLOUR
    pos = np.arange(len(names))[::-1]
    ax.barh(pos, a, color=colours)
    ax.set_yticks(pos, list(names), fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    top = float(a.max()) if a.size and a.max() > 0 else 1.0
    ax.set_xlim(0, 1.15 * top)
    for k, v in zip(pos, a, strict=True):
        ax.text(v + 0.01 * top, k, f"{v:.3f}", va="center", fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def _caption(r: FailureTolerantWorkspace) -> str:
    links = ", ".join(f"{v:.3g}" for v in r.link_lengths)
    return (f"l = [{links}]: |W| = {r.pre_failure_measure:.3g}, |FTW| = {r.ftw_measure:.3g} "
            f"(+- {r.error_estimate:.2g}, {r.estimate_direction})")


def planar_workspace_figures(result: FailureTolerantWorkspace,
                             directory: str | os.PathLike[str], prefix: str = "workspace",
                             fmt: str = "png") -> list[Path]:
    """Write the sets figure and the reliability map into ``directory``.

    Returns
    -------
    list of pathlib.Path
        ``<prefix>_sets.<fmt>`` (:func:`plot_workspace_sets`) and ``<prefix>_reliability.<fmt>``
        (:func:`plot_reliability_map`).
    """
    r = _check(result)
    return save_figures({"sets": plot_workspace_sets(r).figure,
                         "reliability": plot_reliability_map(r).figure}, directory,
                        prefix=prefix, fmt=fmt)
