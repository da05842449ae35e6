"""Figures of :mod:`ftdesign.completion`: the path coloured by the chance of finishing it,
the strip chart of S_i(k), and P against the self-motion samples.

Each function takes an optional ``ax`` and returns it; :func:`task_figures` writes the
three into a folder through :func:`ftdesign.plotting.save.save_figures`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

from ..completion import REASONS, TaskCompletion, TaskPath
from .ftw import arm_points, plot_reliability_map
from .save import save_figures

__all__ = ["plot_completion_convergence", "plot_recoverable", "plot_task_path", "task_figures"]

#: Colours of the strip chart, by status: finishes, out of reach, joint limit, step.
_STATUS_COLOURS = ("#2ca02c", "#d62728", "#9467bd", "#ff7f0e", "#7f7f7f")


def _axes(ax: Any, size: tuple[float, float]) -> Any:
    return ax if ax is not None else Figure(figsize=size, layout="constrained").add_subplot()


def plot_task_path(result: TaskCompletion, path: TaskPath, ax: Any = None, *,
                   workspace: Any = None, lengths: Sequence[float] | None = None) -> Any:
    """The path, each waypoint coloured by ``sum_i w_i S_i(k)``, over the reliability map.

    Parameters
    ----------
    result : TaskCompletion
    path : TaskPath
        Planar waypoints.
    ax : matplotlib Axes, optional
    workspace : FailureTolerantWorkspace, optional
        A planar result whose reliability map is drawn underneath (with the arm at the
        first waypoint of the trajectory).
    lengths : sequence of float, optional
        Link lengths, to draw the arm when no workspace is given.
    """
    ax = _axes(ax, (6.6, 5.2))
    q0 = result.trajectory[0]
    if workspace is not None:
        plot_reliability_map(workspace, ax, q=q0, title="")
    elif lengths is not None:
        pts = arm_points(lengths, q0)
        ax.plot(pts[:, 0], pts[:, 1], "-o", color="0.2", lw=2.0, ms=4)
    X = path.waypoints
    ax.plot(X[:, 0], X[:, 1], "-", color="white", lw=3.0, zorder=3)
    ax.plot(X[:, 0], X[:, 1], "-", color="0.1", lw=0.8, zorder=3)
    sc = ax.scatter(X[:, 0], X[:, 1], c=result.per_waypoint, cmap="RdYlGn", vmin=0.0,
                    vmax=1.0, s=22, edgecolors="0.1", linewidths=0.4, zorder=4)
    cb = ax.figure.colorbar(sc, ax=ax, shrink=0.85, location="bottom", pad=0.08)
    cb.set_label("sum_i w_i S_i(k): chance of finishing if a joint locks at waypoint k")
    ax.annotate("start", X[0], xytext=(6, 6), textcoords="offset points", fontsize=8)
    ax.annotate("end", X[-1], xytext=(6, 6), textcoords="offset points", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{result.mode}: P(complete) = {result.probability:.3f} over "
                 f"{path.size} waypoints", fontsize=9)
    return ax


def plot_recoverable(result: TaskCompletion, ax: Any = None) -> Any:
    """Strip chart of S_i(k): joints against waypoints, coloured by why a lock is lost."""
    K, n = result.recoverable.shape
    ax = _axes(ax, (7.5, 1.2 + 0.45 * n))
    status = np.where(result.recoverable, 0, result.reasons).T
    cmap = ListedColormap(_STATUS_COLOURS)
    ax.imshow(status, aspect="auto", cmap=cmap, vmin=-0.5, vmax=len(_STATUS_COLOURS) - 0.5,
              interpolation="nearest",
              extent=[0.5, K + 0.5, n + 0.5, 0.5])
    ax.set_yticks(range(1, n + 1),
                  [f"joint {i + 1} ({f:.2f})" for i, f in enumerate(result.per_joint)])
    ax.set_xlabel("waypoint k at which the joint locks (1-based)")
    from matplotlib.patches import Patch

    present = sorted(set(status.ravel().tolist()))
    ax.legend(handles=[Patch(color=_STATUS_COLOURS[s], label=REASONS[s]) for s in present],
              loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)
    ax.set_title(f"S_i(k), with each joint's completion fraction: P(complete) = "
                 f"{result.probability:.3f}", fontsize=9)
    return ax


def plot_completion_convergence(samples: Sequence[int], probabilities: Sequence[float],
                                ax: Any = None, *,
                                upper: Sequence[float] | None = None) -> Any:
    """The planned P against the number of self-motion samples per waypoint.

    Parameters
    ----------
    samples : sequence of int
        Self-motion samples per waypoint of each plan.
    probabilities : sequence of float
        The planned P (a spatial arm's lower bound P_lower), one per entry of ``samples``.
    ax : matplotlib Axes, optional
    upper : sequence of float, optional
        A spatial arm's upper bound P_upper of the same plans: drawn too, with the bracket
        between the bounds shaded.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> ax = plot_completion_convergence([8, 16, 32], [0.62, 0.7, 0.7], upper=[0.9, 0.9, 0.95])
    >>> len(ax.lines)
    2
    """
    ax = _axes(ax, (5.0, 3.4))
    spatial = upper is not None
    ax.plot(samples, probabilities, "o-", color="#1f4e79",
            label="P_lower (verified recoveries)" if spatial else None)
    for s, p in zip(samples, probabilities, strict=True):
        ax.annotate(f"{p:.3f}", (s, p), xytext=(0, -11 if spatial else 6),
                    textcoords="offset points", ha="center", fontsize=7)
    values = list(probabilities)
    if spatial:
        ax.plot(samples, upper, "s--", color="#c55a11", ms=4,
                label="P_upper (locks proven lost only)")
        ax.fill_between(samples, probabilities, upper, color="#c55a11", alpha=0.12, lw=0)
        for s, p in zip(samples, upper, strict=True):
            ax.annotate(f"{p:.3f}", (s, p), xytext=(0, 6), textcoords="offset points",
                        ha="center", fontsize=7, color="#c55a11")
        values += list(upper)
        ax.legend(loc="best", fontsize=7, frameon=False)
    ax.set_xscale("log", base=2)
    ax.set_xticks(list(samples), [str(s) for s in samples])
    ax.minorticks_off()
    ax.set_xlabel("self-motion samples per waypoint" + (
        "" if spatial else " (grid points; x2 elbow branches)"))
    ax.set_ylabel("planned P(complete)" + (": bounds" if spatial else ""))
    lo, hi = min(values), max(values)
    pad = max(0.02, 0.1 * (hi - lo))
    if spatial:  # room for the labels of both bounds, no tick above P = 1
        ax.set_ylim(max(0.0, lo - pad) - 0.03, min(1.0, hi + pad) + 0.03)
        ax.set_yticks([t for t in ax.get_yticks()
                       if 0.0 <= t <= 1.0 + 1e-9 and t >= ax.get_ylim()[0]])
    else:
        ax.set_ylim(max(0.0, lo - pad), min(1.0, hi + pad) + 1e-9)
    ax.grid(alpha=0.3)
    ax.set_title("convergence of the plan with the discretization", fontsize=9)
    return ax


def task_figures(result: TaskCompletion, path: TaskPath,
                 directory: str | os.PathLike[str], *, workspace: Any = None,
                 convergence: tuple[Sequence[int], Sequence[float]]
                 | tuple[Sequence[int], Sequence[float], Sequence[float]] | None = None,
                 fmt: str = "png") -> list[Path]:
    """Write ``task_path``, ``task_recoverable`` and (given ``convergence``)
    ``task_convergence`` into ``directory``; returns the files.

    ``convergence`` is ``(samples, P)`` for a planar arm, ``(samples, P_lower, P_upper)``
    for a spatial one (:func:`plot_completion_convergence`)."""
    figures = {"path": plot_task_path(result, path, workspace=workspace).figure,
               "recoverable": plot_recoverable(result).figure}
    if convergence is not None:
        counts, lower, *upper = convergence
        figures["convergence"] = plot_completion_convergence(
            counts, lower, upper=upper[0] if upper else None).figure
    return save_figures(figures, directory, prefix="task", fmt=fmt)
