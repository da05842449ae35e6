"""Figures of post-failure velocity polytopes and the guaranteed speed
(:mod:`ftdesign.velocity`).

Every function draws on a matplotlib ``Axes`` (a new :class:`matplotlib.figure.Figure` when
``ax`` is omitted) and returns it; save with :func:`ftdesign.plotting.save.save_figure`.

- :func:`plot_planar_polytopes`: the polytopes ``P_i`` of a planar arm, each with the
  circle of its guaranteed speed about the origin and the limiting direction;
- :func:`plot_polytope_slices`: sections of a spatial arm's polytopes by a plane through
  the origin, with the section of each inscribed ball;
- :func:`plot_speed_against_sigma`: ``F_v`` against ``F`` over sampled configurations.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon
from numpy.typing import ArrayLike

from ..velocity import VelocityPolytope, polygon_vertices, polytope_slice

__all__ = ["plot_planar_polytopes", "plot_polytope_slices", "plot_speed_against_sigma"]

_COLORS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#da8bc3",
           "#8c8c8c", "#ccb974", "#64b5cd")


#: Dash length (points) of the inscribed circles.
_DASH = 4.0


def _axes(ax: Any, size: tuple[float, float] = (6.0, 5.6)) -> Any:
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot()


def _label(P: VelocityPolytope, n: int | None) -> str:
    locked = sorted(set(range(n)) - set(P.joints)) if n is not None else []
    head = ("joint " if len(locked) == 1 else "joints ") + ", ".join(
        str(j + 1) for j in locked) + " locked" if locked else "intact"
    return f"{head}: r = {P.guaranteed_speed:.3g}"


def _draw(ax: Any, outline: np.ndarray, r: float, direction: np.ndarray | None, color: str,
          label: str, slot: tuple[int, int] = (0, 1)) -> None:
    """One polygon (or segment), its circle of radius ``r`` and the limiting direction.

    ``slot = (k, count)``: the circle is the ``k``-th of ``count`` of equal radius, whose
    dashes interleave so that every colour shows (:func:`_slots`)."""
    if len(outline) >= 3:
        ax.add_patch(Polygon(outline, closed=True, facecolor=color, edgecolor=color,
                             alpha=0.18, lw=0))
        ax.add_patch(Polygon(outline, closed=True, fill=False, edgecolor=color, lw=1.6,
                             label=label))
    else:
        ax.plot(outline[:, 0], outline[:, 1], color=color, lw=2.4, label=label,
                solid_capstyle="round")
    if r > 0:
        k, count = slot
        dash = (k * _DASH, (_DASH, _DASH * max(count - 1, 1)))
        ax.add_patch(Circle((0.0, 0.0), r, fill=False, edgecolor=color, lw=1.4, ls=dash))
        if direction is not None:
            ax.annotate("", xy=r * direction, xytext=(0.0, 0.0),
                        arrowprops={"arrowstyle": "->", "color": color, "lw": 1.2})


def _slots(polytopes: Sequence[VelocityPolytope]) -> list[tuple[int, int]]:
    """``(k, count)`` per polytope: its place among the circles of (nearly) equal radius."""
    r = np.array([P.guaranteed_speed for P in polytopes])
    out = []
    for k in range(len(r)):
        same = np.flatnonzero(np.isclose(r, r[k], rtol=1e-6, atol=0.0)).tolist()
        out.append((same.index(k), len(same)))
    return out


def _finish(ax: Any, extent: float, xlabel: str, ylabel: str, title: str | None,
            legend: bool = True) -> Any:
    pad = 1.08 * extent if extent > 0 else 1.0
    ax.set_xlim(-pad, pad)
    ax.set_ylim(-pad, pad)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.8", lw=0.6, zorder=0)
    ax.axvline(0.0, color="0.8", lw=0.6, zorder=0)
    ax.plot([0.0], [0.0], "k+", ms=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    if legend:
        ax.legend(loc="best", fontsize=8, framealpha=0.9)
    return ax


def plot_planar_polytopes(polytopes: Sequence[VelocityPolytope], ax: Any = None, *,
                          joints: int | None = None, unit: str = "m/s",
                          title: str | None = None) -> Any:
    """Post-failure velocity polytopes of a planar task, with their inscribed circles.

    Parameters
    ----------
    polytopes : sequence of VelocityPolytope
        Two-dimensional polytopes, e.g. :func:`ftdesign.velocity.post_failure_polytopes`
        of a planar arm's ``2 x n`` Jacobian.
    ax : matplotlib.axes.Axes, optional
    joints : int, optional
        Number of joints of the arm, to name the locked ones in the legend.
    unit : str
        Unit of the velocities, for the axis labels.
    title : str, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    extent = 0.0
    slots = _slots(polytopes)
    for k, P in enumerate(polytopes):
        if P.m != 2:
            raise ValueError(f"plot_planar_polytopes draws 2-D polytopes, got m = {P.m}")
        color = _COLORS[k % len(_COLORS)]
        outline = polygon_vertices(P.vertices) if P.dimension == 2 else P.vertices
        _draw(ax, outline, P.guaranteed_speed, P.limiting_direction, color, _label(P, joints),
              slots[k])
        extent = max(extent, float(np.max(np.abs(P.vertices))))
    return _finish(ax, extent, f"ẋ ({unit})", f"ẏ ({unit})", title)


def plot_polytope_slices(polytopes: Sequence[VelocityPolytope], ax: Any = None, *,
                         plane: ArrayLike = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
                         axis_names: tuple[str, str] = ("ẋ", "ẏ"), joints: int | None = None,
                         unit: str = "m/s", title: str | None = None,
                         legend: bool = True) -> Any:
    """Sections of velocity polytopes by a plane through the origin.

    Parameters
    ----------
    polytopes : sequence of VelocityPolytope
        Polytopes of one task dimension ``m`` (e.g. a spatial arm's position task).
    ax : matplotlib.axes.Axes, optional
    plane : array_like, shape (2, m)
        Two orthonormal vectors spanning the plane (default the ``xy`` plane of ``R^3``).
    axis_names : tuple of str
        Names of the plane's two coordinates, for the axis labels.
    joints : int, optional
        Number of joints, to name the locked ones in the legend.
    unit : str
    title : str, optional
    legend : bool
        Whether to draw the legend (off for the second and later panels of a figure).

    Returns
    -------
    matplotlib.axes.Axes
        Each section with the circle of radius ``r_i`` (the inscribed ball's section; it
        touches the section only where the limiting direction lies in the plane).
    """
    ax = _axes(ax)
    B = np.asarray(plane, dtype=float)
    extent = 0.0
    slots = _slots(polytopes)
    for k, P in enumerate(polytopes):
        outline = polytope_slice(P, B)
        color = _COLORS[k % len(_COLORS)]
        _draw(ax, outline, P.guaranteed_speed, None, color, _label(P, joints),
              slots[k])
        if outline.size:
            extent = max(extent, float(np.max(np.abs(outline))))
    return _finish(ax, extent, f"{axis_names[0]} ({unit})", f"{axis_names[1]} ({unit})", title,
                   legend)


def plot_speed_against_sigma(fault_tolerance: ArrayLike, fault_tolerance_velocity: ArrayLike,
                             ax: Any = None, *, color: ArrayLike | None = None,
                             color_label: str | None = None,
                             bounds: tuple[float, float] | None = None,
                             sigma_unit: str = "m/rad", speed_unit: str = "m/s",
                             title: str | None = None) -> Any:
    """Scatter of the velocity-limited ``F_v`` against the paper's ``F`` over configurations.

    Parameters
    ----------
    fault_tolerance : array_like, shape (N,)
        ``F`` (weighted post-failure ``sigma_min``) of each configuration.
    fault_tolerance_velocity : array_like, shape (N,)
        ``F_v`` of the same configurations.
    ax : matplotlib.axes.Axes, optional
    color : array_like, shape (N,), optional
        A third quantity to colour the points by (with a colour bar).
    color_label : str, optional
    bounds : (float, float), optional
        Draw the lines ``F_v = c F`` for these two factors: with velocity limits
        ``+-v_j``, ``min_j v_j F <= F_v <= sqrt(n - 1) max_j v_j F``.
    sigma_unit, speed_unit : str
        Units of ``F`` and ``F_v``, for the axis labels.
    title : str, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, (6.4, 4.8))
    F = np.asarray(fault_tolerance, dtype=float).ravel()
    Fv = np.asarray(fault_tolerance_velocity, dtype=float).ravel()
    if F.shape != Fv.shape:
        raise ValueError(f"fault_tolerance and fault_tolerance_velocity must have the same "
                         f"length, got {F.size} and {Fv.size}")
    ok = np.isfinite(F) & np.isfinite(Fv)
    if color is None:
        ax.scatter(F[ok], Fv[ok], s=4, alpha=0.35, color=_COLORS[0], lw=0)
    else:
        c = np.asarray(color, dtype=float).ravel()
        points = ax.scatter(F[ok], Fv[ok], s=4, alpha=0.5, c=c[ok], cmap="viridis", lw=0)
        bar = ax.figure.colorbar(points, ax=ax)
        if color_label:
            bar.set_label(color_label)
    if bounds is not None and ok.any():
        x = np.array([0.0, float(F[ok].max())])
        for c, style in zip(bounds, ("-.", ":"), strict=True):
            ax.plot(x, c * x, "k" + style, lw=1.0, label=f"F_v = {c:.3g} F")
        ax.legend(loc="lower right", fontsize=8)
    if ok.sum() > 2:
        rho = np.corrcoef(np.argsort(np.argsort(F[ok])), np.argsort(np.argsort(Fv[ok])))[0, 1]
        ax.text(0.02, 0.97, f"{int(ok.sum()):,} configurations, Spearman ρ = {rho:.3f}",
                transform=ax.transAxes, va="top", fontsize=9)
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel(f"fault tolerance F, weighted post-failure σ_min ({sigma_unit})")
    ax.set_ylabel(f"F_v, weighted guaranteed speed ({speed_unit})")
    if title:
        ax.set_title(title)
    ax.grid(alpha=0.3)
    return ax
