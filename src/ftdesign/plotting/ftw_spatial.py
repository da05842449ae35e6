"""Figures of the spatial failure-tolerant workspace (:mod:`ftdesign.ftw.spatial`).

Slices of the voxel masks (W(A) shaded, each T_i(A) outlined, FTW(A) filled), slices of the
reliability map rho, and a 3-D view of the voxels of W(A) coloured by rho. Every ``plot_*``
function draws on a matplotlib ``Axes`` (a new :class:`~matplotlib.figure.Figure` when
``ax`` is omitted) and returns it; :func:`spatial_workspace_figures` writes the standard
set through :func:`ftdesign.plotting.save.save_figure`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import ArrayLike, NDArray

from ..ftw import FailureTolerantWorkspace
from .save import save_figures

__all__ = [
    "AXES",
    "plot_reliability_3d",
    "plot_reliability_slice",
    "plot_set_slice",
    "slice_point",
    "spatial_reliability_figure",
    "spatial_sets_figure",
    "spatial_workspace_figures",
]

#: Slice normals: the axis a slice is taken across, and the two axes it shows.
AXES = {"x": (0, (1, 2)), "y": (1, (0, 2)), "z": (2, (0, 1))}

#: At most this many voxels are drawn in the 3-D view (every k-th voxel beyond that).
MAX_SCATTER = 6000

_W_COLOUR = "#d9d9d9"
_FTW_COLOUR = "#1f4e79"
_JOINT_COLOURS = ("#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                  "#17becf", "#bcbd22", "#7f7f7f")


def _check(result: FailureTolerantWorkspace) -> FailureTolerantWorkspace:
    if not isinstance(result, FailureTolerantWorkspace) or result.grid.dim != 3:
        raise TypeError("result must be a spatial FailureTolerantWorkspace (a 3-D grid), "
                        f"got {type(result).__name__}")
    return result


def _axes(ax: Any, size: tuple[float, float] = (5.0, 4.4)) -> Any:
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot()


def slice_point(result: FailureTolerantWorkspace) -> NDArray[np.float64]:
    """Default point the slices pass through: the base axis (x = y = 0) at the height of
    the largest horizontal cross-section of W(A).

    Examples
    --------
    >>> from ftdesign.ftw import WorkspaceGrid
    >>> g = WorkspaceGrid(3, (-1.0, -1.0, 0.0), 0.5, (4, 4, 4))
    >>> W = np.zeros((4, 4, 4), bool); W[:, :, 1] = True
    >>> r = FailureTolerantWorkspace.from_masks(
    ...     g, W, W[None], [1.0], physical_limits=[[-2, 2]], artificial_limits=[[-1, 1]],
    ...     lock_samples=2, estimate_direction="outer")
    >>> slice_point(r).tolist()
    [0.0, 0.0, 0.75]
    """
    r = _check(result)
    z = r.grid.axes()[2]
    area = r.pre_failure.sum(axis=(0, 1))
    return np.array([0.0, 0.0, float(z[int(np.argmax(area))]) if area.any() else 0.0])


def _layer(result: FailureTolerantWorkspace, axis: str, value: float | None
           ) -> tuple[int, int, tuple[int, int], float]:
    if axis not in AXES:
        raise ValueError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    normal, shown = AXES[axis]
    g = result.grid
    v = float(slice_point(result)[normal] if value is None else value)
    k = int(np.floor((v - g.origin[normal]) / g.cell_size))
    if not 0 <= k < g.shape[normal]:
        raise ValueError(f"the {axis} = {v:.4g} slice lies outside the grid "
                         f"[{g.origin[normal]:.4g}, "
                         f"{g.origin[normal] + g.shape[normal] * g.cell_size:.4g}]")
    return normal, k, shown, g.origin[normal] + (k + 0.5) * g.cell_size


def _slice_axes(result: FailureTolerantWorkspace, axis: str, value: float | None, ax: Any,
                title: str) -> tuple[FailureTolerantWorkspace, Any, int, int, tuple[int, int]]:
    """Check ``result``, find the slice's voxel layer and set up the axes of a slice plot.

    The axes (new when ``ax`` is None) get the shown coordinates as labels and the title
    ``title`` followed by ``<axis> = <coordinate> m``; the slice is drawn on them with an
    equal aspect. Returns the checked result, the axes and the layer: the normal axis, the
    layer index ``k`` and the two shown axes.
    """
    r = _check(result)
    normal, k, shown, at = _layer(r, axis, value)
    ax = _axes(ax)
    names = "xyz"
    ax.set_xlabel(f"{names[shown[0]]} [m]")
    ax.set_ylabel(f"{names[shown[1]]} [m]")
    ax.set_title(f"{title}{axis} = {at:.3f} m")
    return r, ax, normal, k, shown


def _cut(mask: NDArray, normal: int, k: int) -> NDArray:
    """The slice as an image: rows = second shown axis, columns = first."""
    return np.take(mask, k, axis=normal).T


def _extent(result: FailureTolerantWorkspace, shown: tuple[int, int]) -> list[float]:
    g = result.grid
    a, b = shown
    return [g.origin[a], g.origin[a] + g.shape[a] * g.cell_size,
            g.origin[b], g.origin[b] + g.shape[b] * g.cell_size]


def plot_set_slice(result: FailureTolerantWorkspace, ax: Any = None, *, axis: str = "z",
                   value: float | None = None, legend: bool = True) -> Any:
    """One slice of W(A) (grey), FTW(A) (filled) and each T_i(A) (outlined).

    Parameters
    ----------
    result : FailureTolerantWorkspace
        A spatial result.
    axis : {"x", "y", "z"}
        The slice is the voxel layer across this axis containing ``value``.
    value : float, optional
        Coordinate of the slice (default :func:`slice_point`).
    ax : matplotlib Axes, optional
    legend : bool

    Returns
    -------
    matplotlib Axes
    """
    r, ax, normal, k, shown = _slice_axes(result, axis, value, ax, "")
    ext = _extent(r, shown)
    img = _cut(r.pre_failure, normal, k).astype(int) + _cut(r.ftw, normal, k).astype(int)
    cmap = ListedColormap(["white", _W_COLOUR, _FTW_COLOUR])
    ax.imshow(img, origin="lower", extent=ext, cmap=cmap, vmin=0, vmax=2,
              interpolation="nearest", aspect="equal")
    axes = r.grid.axes()
    handles: list[Any] = [Patch(color=_W_COLOUR, label="W(A)"),
                          Patch(color=_FTW_COLOUR, label="FTW(A)")]
    for i in range(r.n):
        cut = _cut(r.tolerant[i], normal, k)
        colour = _JOINT_COLOURS[i % len(_JOINT_COLOURS)]
        if cut.any() and not cut.all():
            ax.contour(axes[shown[0]], axes[shown[1]], cut.astype(float), levels=[0.5],
                       colors=[colour], linewidths=1.2)
        handles.append(Line2D([], [], color=colour, lw=1.2,
                              label=f"T_{i + 1}" + ("" if cut.any() else " (empty here)")))
    if legend:
        ax.legend(handles=handles, fontsize="x-small", loc="upper right", framealpha=0.8)
    return ax


def plot_reliability_slice(result: FailureTolerantWorkspace, ax: Any = None, *,
                           axis: str = "z", value: float | None = None,
                           colorbar: bool = True) -> Any:
    """One slice of the reliability map rho on W(A) (blank outside W(A)).

    Parameters
    ----------
    result : FailureTolerantWorkspace
    axis : {"x", "y", "z"}
    value : float, optional
        Coordinate of the slice (default :func:`slice_point`).
    ax : matplotlib Axes, optional
    colorbar : bool

    Returns
    -------
    matplotlib Axes
    """
    r, ax, normal, k, shown = _slice_axes(result, axis, value, ax, "rho, ")
    rho = np.where(_cut(r.pre_failure, normal, k), _cut(r.reliability, normal, k), np.nan)
    im = ax.imshow(rho, origin="lower", extent=_extent(r, shown), cmap="viridis", vmin=0.0,
                   vmax=1.0, interpolation="nearest", aspect="equal")
    if colorbar:
        ax.figure.colorbar(im, ax=ax, shrink=0.8, label="rho (probability a task survives)")
    return ax


def plot_reliability_3d(result: FailureTolerantWorkspace, ax: Any = None,
                        max_points: int = MAX_SCATTER, colorbar: bool = True) -> Any:
    """3-D scatter of the surface voxels of W(A), coloured by rho; the surface voxels of
    FTW(A) (where rho = 1) are drawn as larger dark markers.

    Only voxels with a face neighbour outside their set are drawn (the inside is hidden
    anyway); beyond ``max_points`` every k-th of them is kept, in grid order.

    Parameters
    ----------
    result : FailureTolerantWorkspace
    ax : matplotlib 3-D Axes, optional
    max_points : int
    colorbar : bool

    Returns
    -------
    matplotlib Axes (3-D)
    """
    r = _check(result)
    if ax is None:
        ax = Figure(figsize=(6.0, 5.0), layout="constrained").add_subplot(projection="3d")
    surface = _surface(r.pre_failure)
    centres = r.grid.centers()
    idx = np.flatnonzero(surface.reshape(-1))
    step = max(1, -(-idx.size // max(1, int(max_points))))
    idx = idx[::step]
    pts = centres.reshape(-1, 3)[idx]
    rho = r.reliability.reshape(-1)[idx]
    sc = ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], c=rho, cmap="viridis", vmin=0.0,
                    vmax=1.0, s=4, alpha=0.5, depthshade=False)
    f = np.flatnonzero(_surface(r.ftw).reshape(-1))
    f = f[::max(1, -(-f.size // max(1, int(max_points))))]
    if f.size:
        q = centres.reshape(-1, 3)[f]
        ax.scatter(q[:, 0], q[:, 1], q[:, 2], c=_FTW_COLOUR, s=10, label="FTW(A)")
        ax.legend(fontsize="x-small", loc="upper left")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ext = np.ptp(pts, axis=0) if pts.size else np.ones(3)
    ax.set_box_aspect(np.maximum(ext, 1e-9 + 0.05 * ext.max()))
    ax.set_title(f"W(A) surface coloured by rho; FTW {r.ftw_measure:.3g} m³"
                 f"{'' if f.size else ' (empty)'}")
    if colorbar:
        ax.figure.colorbar(sc, ax=ax, shrink=0.6, label="rho")
    return ax


def _surface(mask: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Voxels of ``mask`` with a face neighbour outside it (or on the grid's edge)."""
    inner = np.pad(mask, 1)
    core = inner[1:-1, 1:-1, 1:-1].copy()
    for a in range(3):
        for s in (0, 2):
            sl = [slice(1, -1)] * 3
            sl[a] = slice(s, s + mask.shape[a])
            core &= inner[tuple(sl)]
    return mask & ~core


def spatial_sets_figure(result: FailureTolerantWorkspace,
                        point: ArrayLike | None = None) -> Figure:
    """Three orthogonal slices (x, y, z) of W(A), each T_i(A) and FTW(A) through ``point``
    (default :func:`slice_point`)."""
    r = _check(result)
    p = slice_point(r) if point is None else np.asarray(point, float)
    fig = Figure(figsize=(14.0, 4.8), layout="constrained")
    axs = fig.subplots(1, 3)
    for j, (axis, ax) in enumerate(zip("xyz", axs, strict=True)):
        plot_set_slice(r, axis=axis, value=float(p[AXES[axis][0]]), ax=ax, legend=j == 2)
    fig.suptitle(_caption(r))
    return fig


def spatial_reliability_figure(result: FailureTolerantWorkspace,
                               point: ArrayLike | None = None) -> Figure:
    """Three orthogonal slices of rho through ``point`` and the 3-D view."""
    r = _check(result)
    p = slice_point(r) if point is None else np.asarray(point, float)
    fig = Figure(figsize=(13.0, 10.0), layout="constrained")
    for j, axis in enumerate("xyz"):
        plot_reliability_slice(r, fig.add_subplot(2, 2, j + 1), axis=axis,
                               value=float(p[AXES[axis][0]]), colorbar=j == 2)
    plot_reliability_3d(r, ax=fig.add_subplot(2, 2, 4, projection="3d"))
    fig.suptitle(f"reliability map, R(A) = {r.expected_tolerant_measure:.3g} m³ "
                 f"({100 * r.expected_fraction:.1f} % of |W(A)|)")
    return fig


def _caption(r: FailureTolerantWorkspace) -> str:
    t = ", ".join(f"{v:.3g}" for v in r.tolerant_measure)
    return (f"|W(A)| = {r.pre_failure_measure:.3g} m³, |W ∩ T_i| = [{t}] m³, "
            f"|FTW| = {r.ftw_measure:.3g} m³ (grid {'x'.join(map(str, r.grid.shape))}, "
            f"error estimate {r.error_estimate:.2g} m³)")


def spatial_workspace_figures(result: FailureTolerantWorkspace,
                              directory: str | os.PathLike[str], prefix: str = "workspace",
                              fmt: str = "png") -> list[Path]:
    """Write the slices of the sets and the reliability figure into ``directory``.

    Returns
    -------
    list of pathlib.Path
        ``<prefix>_sets.<fmt>`` (:func:`spatial_sets_figure`) and ``<prefix>_reliability.<fmt>``
        (:func:`spatial_reliability_figure`).
    """
    r = _check(result)
    return save_figures({"sets": spatial_sets_figure(r),
                         "reliability": spatial_reliability_figure(r)}, directory,
                        prefix=prefix, fmt=fmt)
