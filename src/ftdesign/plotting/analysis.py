"""Figures of a robot's fault tolerance across its workspace (:mod:`ftdesign.analysis`).

Every function draws on a matplotlib ``Axes`` (a new :class:`matplotlib.figure.Figure` when
``ax`` is omitted) and returns it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from ..analysis.workspace import WorkspaceAnalysis, binned_maximum
from ..kinematics.task import TaskSpace
from ..nullspace import optimal_null_space_row_norms

__all__ = [
    "analysis_figures",
    "measure_unit",
    "plot_measure_histogram",
    "plot_efficiency_histogram",
    "plot_workspace_map",
    "plot_post_failure_bars",
    "plot_along_configurations",
]

#: The workspace map keeps true proportions only when its sides differ less than this.
MAX_EQUAL_ASPECT = 3.0

#: With more failure sets than this the post-failure bars are drawn horizontally.
MAX_VERTICAL_BARS = 10

_MEASURES = {
    "fault_tolerance": "fault tolerance F",
    "worst_case": "worst case min_i σ_min",
    "efficiency": "efficiency F / (σ₁ F*)",
}


def _axes(ax: Any, size: tuple[float, float] = (6.4, 4.4)) -> Any:
    if ax is not None:
        return ax
    fig = Figure(figsize=size, layout="constrained")
    return fig.add_subplot()


def measure_unit(task: TaskSpace) -> str:
    """Unit of a singular value of the task Jacobian, for axis labels.

    Examples
    --------
    >>> from ftdesign.kinematics import task_space
    >>> measure_unit(task_space("position"))
    'm/rad'
    >>> measure_unit(task_space("full", length_scale=0.5))
    'linear rows / L, L = 0.5 m'
    """
    linear = any(r < 3 for r in task.rows)
    angular = any(r >= 3 for r in task.rows)
    if linear and task.length_scale != 1.0:
        return f"linear rows / L, L = {task.length_scale:g} m"
    if linear and not angular:
        return "m/rad"
    if angular and not linear:
        return "rad/rad"
    return "m/rad and rad/rad"


def plot_measure_histogram(
    analysis: WorkspaceAnalysis, ax: Any = None, bins: int = 40,
    threshold: float | None = None,
) -> Any:
    """Histograms of the fault tolerance ``F`` and of the worst case over the samples.

    Parameters
    ----------
    analysis : WorkspaceAnalysis
    ax : matplotlib Axes, optional
    bins : int
    threshold : float, optional
        Drawn as a vertical line (the failure-tolerant workspace threshold).
    """
    ax = _axes(ax)
    F, W = analysis.analysis.fault_tolerance, analysis.analysis.worst_case
    hi = float(max(F.max(), W.max(), threshold or 0.0))
    edges = np.linspace(0.0, hi * 1.02 if hi > 0 else 1.0, bins + 1)
    m = analysis.analysis
    over = "joints" if m.failures == 1 else f"{len(m.failure_sets)} failure sets"
    ax.hist(W, bins=edges, alpha=0.6, color="tab:orange", label=f"worst case (min over {over})")
    ax.hist(F, bins=edges, alpha=0.6, color="tab:blue", label="fault tolerance F, eq. (3)")
    if threshold is not None:
        ax.axvline(threshold, color="k", ls="--", lw=1.2, label=f"threshold {threshold:g}")
    unit = measure_unit(analysis.task)
    ax.set_xlabel(f"post-failure σ_min measure ({unit})")
    ax.set_ylabel("samples")
    k = analysis.analysis.failures
    ax.set_title(f"Fault tolerance over {len(F)} configurations"
                 + ("" if k == 1 else f", {k} simultaneous failures"))
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_efficiency_histogram(analysis: WorkspaceAnalysis, ax: Any = None,
                              bins: int = 40) -> Any:
    """Histogram of ``F / (sigma_1 F*)``: how close each sample is to the optimum.

    Without a finite efficiency (``k > 1`` simultaneous failures, for which no optimum is
    proved) the panel says so instead of drawing an empty histogram.
    """
    ax = _axes(ax)
    e = analysis.analysis.efficiency
    e = e[np.isfinite(e)]
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel("efficiency F / (σ₁ F*(w))  (1 = optimally fault tolerant)")
    ax.set_ylabel("samples")
    ax.set_title("Distance from the optimal bound σ₁ F*(w)")
    if e.size == 0:
        k = analysis.analysis.failures
        why = (f"no proved optimal bound for k = {k}\nsimultaneous failures: "
               f"efficiency not defined" if k > 1
               else "no sample with a non-zero bound")
        ax.text(0.5, 0.5, why, transform=ax.transAxes, ha="center", va="center",
                fontsize="medium", color="0.3")
        ax.set_yticks([])
        return ax
    ax.hist(e, bins=np.linspace(0.0, 1.0, bins + 1), color="tab:green", alpha=0.8)
    ax.axvline(float(np.median(e)), color="k", ls="--", lw=1.2,
               label=f"median {np.median(e):.3f}")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def _plane_coordinates(positions: np.ndarray, plane: str) -> tuple[np.ndarray, str, str]:
    x, y, z = positions[:, 0], positions[:, 1], positions[:, 2]
    if plane == "xy":
        return np.column_stack([x, y]), "x (m)", "y (m)"
    if plane == "xz":
        return np.column_stack([x, z]), "x (m)", "z (m)"
    if plane == "rz":
        return np.column_stack([np.hypot(x, y), z]), "radius √(x² + y²) (m)", "z (m)"
    raise ValueError(f"plane must be 'xy', 'xz' or 'rz', got {plane!r}")


def plot_workspace_map(
    analysis: WorkspaceAnalysis, ax: Any = None, *, plane: str | None = None,
    bins: int = 30, measure: str = "fault_tolerance",
) -> Any:
    """Map of the best measure found at each end-effector position (binned maximum).

    Parameters
    ----------
    analysis : WorkspaceAnalysis
    ax : matplotlib Axes, optional
    plane : {"xy", "xz", "rz"}, optional
        Coordinates of the map: ``rz`` is the radius from the base z axis and the height
        (a section for arms whose first joint turns about z). Default ``xy`` for planar
        tasks (no z row), else ``rz``.
    bins : int
        Cells along each axis.
    measure : {"fault_tolerance", "worst_case", "efficiency"}
    """
    if measure not in _MEASURES:
        raise ValueError(f"measure must be one of {', '.join(_MEASURES)}, got {measure!r}")
    if measure == "efficiency" and not analysis.analysis.has_bound:
        raise ValueError(f"efficiency is not defined for {analysis.analysis.failures} simultaneous "
                         f"failures (no proved bound); map fault_tolerance or worst_case")
    if plane is None:
        plane = "xy" if 2 not in analysis.task.rows else "rz"
    ax = _axes(ax, (6.4, 5.0))
    pts, xl, yl = _plane_coordinates(analysis.positions, plane)
    values = getattr(analysis.analysis, measure)
    grid, xe, ye = binned_maximum(pts, values, bins)
    mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(grid), cmap="viridis", shading="flat")
    cbar = ax.figure.colorbar(mesh, ax=ax)
    unit = "" if measure == "efficiency" else f" ({measure_unit(analysis.task)})"
    cbar.set_label(f"best {_MEASURES[measure]}{unit}")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    spans = np.ptp(pts, axis=0)
    if np.all(spans > 0) and 1 / MAX_EQUAL_ASPECT <= spans[0] / spans[1] <= MAX_EQUAL_ASPECT:
        ax.set_aspect("equal", adjustable="box")  # true proportions unless very elongated
    ax.set_title(f"Best {_MEASURES[measure].split(' (')[0]} per position\n"
                 f"(max over {len(values)} samples per cell; blank: none)", fontsize="medium")
    return ax


def plot_post_failure_bars(
    values: Mapping[str, ArrayLike], ax: Any = None, *,
    optimal: ArrayLike | None = None, weights: ArrayLike | None = None,
    joint_labels: Sequence[str] | None = None, unit: str = "",
    failures: int = 1,
) -> Any:
    """Grouped bars of the post-failure ``sigma_min`` for each failure set.

    With more than ``MAX_VERTICAL_BARS`` sets (e.g. ``C(7, 2) = 21``) the bars are
    horizontal, one labelled row per set.

    Parameters
    ----------
    values : mapping of str to array_like, shape (s,)
        One bar series per labelled configuration (e.g. best sample, optimized), one value
        per failure set (``s = n`` joints for single failures).
    ax : matplotlib Axes, optional
    optimal : array_like, shape (n,), optional
        Per-joint values of the optimally fault-tolerant isotropic Jacobian with the same
        ``sigma_1`` (``sigma_1 ||n_i*||``, eq. 12 and 15), drawn as markers.
    weights : array_like, shape (n,), optional
        Failure weights, written under the joint labels.
    joint_labels : sequence of str, optional
        Labels of the failure sets; default ``joint 1`` ... ``joint n``.
    unit : str
        Unit of the values, for the axis label.
    failures : int
        Number ``k`` of simultaneous failures, for the title and axis labels.
    """
    series = {k: np.asarray(v, dtype=float) for k, v in values.items()}
    n = len(next(iter(series.values())))
    horizontal = n > MAX_VERTICAL_BARS
    ax = _axes(ax, (7.0, max(4.4, 0.28 * n + 1.6)) if horizontal else (7.0, 4.4))
    x = np.arange(n)
    width = 0.8 / max(len(series), 1)
    for i, (label, v) in enumerate(series.items()):
        shift = (i - (len(series) - 1) / 2) * width
        if horizontal:  # first set on top
            ax.barh(x + shift, v, width, label=label)
        else:
            ax.bar(x + shift, v, width, label=label)
    if optimal is not None:
        marker, xy = ("k|", (np.asarray(optimal, dtype=float), x)) if horizontal else (
            "k_", (x, np.asarray(optimal, dtype=float)))
        ax.plot(*xy, marker, ms=22 if not horizontal else 10, mew=2.5,
                label="optimum σ₁‖n_i*‖ (isotropic, same σ₁)")
    labels = list(joint_labels) if joint_labels is not None else [f"joint {i + 1}" for i in x]
    if weights is not None:
        w = np.asarray(weights, dtype=float)
        sep = "  " if horizontal else "\n"
        labels = [f"{lab}{sep}w={wi:.3f}" for lab, wi in zip(labels, w, strict=True)]
    what = ("failed (locked) joint" if failures == 1
            else f"failed (locked) joints, {failures} at once")
    value_label = f"σ_min after the failure{f' ({unit})' if unit else ''}"
    title = ("Post-failure σ_min for each single joint failure" if failures == 1 else
             f"Post-failure σ_min for each of the {n} sets of {failures} failed joints")
    ax.set_title(title)
    top = max([float(np.max(v)) for v in series.values()]
              + ([float(np.max(optimal))] if optimal is not None else []))
    if horizontal:
        ax.set_yticks(x, labels, fontsize="small")
        ax.invert_yaxis()
        ax.set_ylabel(what)
        ax.set_xlabel(value_label)
        ax.set_xlim(0.0, 1.15 * top if top > 0 else 1.0)
        # beside the axes: inside, it would cover the bars of the first or the last sets
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
        return ax
    ax.set_xticks(x, labels, fontsize="small")
    ax.set_xlabel(what)
    ax.set_ylabel(value_label)
    ax.set_ylim(0.0, 1.4 * top if top > 0 else 1.0)
    ax.legend(loc="upper center", fontsize="small", ncol=2)
    return ax


def plot_along_configurations(analysis: WorkspaceAnalysis, ax: Any = None,
                              threshold: float | None = None) -> Any:
    """``F``, the worst case and the bound along the configurations in input order.

    Meant for a trajectory (``--configurations FILE``): where along the motion a failure
    would hurt most.
    """
    ax = _axes(ax, (8.0, 4.2))
    k = np.arange(len(analysis.analysis.fault_tolerance))
    finite_bound = np.isfinite(analysis.analysis.bound)
    if np.any(finite_bound):
        ax.plot(k, analysis.analysis.bound, color="k", ls=":", lw=1.2, label="bound σ₁ F*(w)")
    ax.plot(k, analysis.analysis.fault_tolerance, color="tab:blue", lw=1.5,
            label="fault tolerance F, eq. (3)")
    ax.plot(k, analysis.analysis.worst_case, color="tab:orange", lw=1.2, label="worst case")
    if threshold is not None:
        ax.axhline(threshold, color="tab:red", ls="--", lw=1.0, label=f"threshold {threshold:g}")
    ax.set_xlabel("configuration (row of the input file)")
    ax.set_ylabel(f"post-failure σ_min measure ({measure_unit(analysis.task)})")
    ax.set_title("Fault tolerance along the given configurations" + (
        "" if analysis.analysis.failures == 1 else
        f"\n({analysis.analysis.failures} simultaneous failures; no proved bound)"))
    m = analysis.analysis
    curves = m.bound[finite_bound] if np.any(finite_bound) else m.fault_tolerance
    top = float(np.max(curves)) if len(k) else 1.0
    ax.set_ylim(0.0, 1.35 * max(top, threshold or 0.0) or 1.0)
    ax.legend(loc="upper center", fontsize="small", ncol=2)
    return ax


def _map_size(analysis: WorkspaceAnalysis, plane: str) -> tuple[float, float]:
    """Figure size fitting the aspect ratio of the workspace map (plus the colour bar)."""
    pts, _, _ = _plane_coordinates(analysis.positions, plane)
    du = float(np.ptp(pts[:, 0])) or 1.0
    dv = float(np.ptp(pts[:, 1])) or 1.0
    height = 5.4
    ratio = du / dv if 1 / MAX_EQUAL_ASPECT <= du / dv <= MAX_EQUAL_ASPECT else 1.3
    return float(np.clip(height * ratio + 1.8, 5.0, 11.0)), height


def analysis_figures(
    analysis: WorkspaceAnalysis, optimization: Any = None, threshold: float | None = None,
    along: bool = False,
) -> dict[str, Figure]:
    """The figures of ``ftdesign analyze --plot``, by file stem.

    Parameters
    ----------
    analysis : WorkspaceAnalysis
    optimization : PoseOptimization, optional
        Adds the optimized configuration to the per-joint bar chart.
    threshold : float, optional
        Drawn on the histogram.
    along : bool
        Also plot the measures along the configurations in input order (for a trajectory).

    Returns
    -------
    dict of str to Figure
        ``measure_histogram`` (F, worst case and efficiency), ``workspace_map`` (best F per
        end-effector position) and ``post_failure_sigma_min`` (bars per failure set at the
        best sample, and at the optimized configuration, against the isotropic optimum with
        the same sigma_1 for single failures); with ``along``, also
        ``along_configurations``. For ``k > 1`` failures the efficiency panel says that no
        bound is proved.
    """
    figs: dict[str, Figure] = {}
    fig = Figure(figsize=(12.0, 4.4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    plot_measure_histogram(analysis, ax=ax1, threshold=threshold)
    plot_efficiency_histogram(analysis, ax=ax2)
    figs["measure_histogram"] = fig
    plane = "xy" if 2 not in analysis.task.rows else "rz"
    fig = Figure(figsize=_map_size(analysis, plane), layout="constrained")
    plot_workspace_map(analysis, ax=fig.add_subplot(), plane=plane)
    figs["workspace_map"] = fig
    best = int(analysis.best(1)[0])
    r = analysis.configurations.shape[1] - analysis.task.m
    optimal = None
    if analysis.analysis.failures == 1:
        optimal = analysis.analysis.singular_values[best, 0] * optimal_null_space_row_norms(
            analysis.analysis.weights, r)
    series = {f"best sample (#{best}, F = {analysis.analysis.fault_tolerance[best]:.3g})":
              analysis.analysis.post_failure_sigma_min[best]}
    if optimization is not None:
        series[f"optimized at target (F = {optimization.fault_tolerance:.3g})"] = (
            optimization.post_failure_sigma_min)
    s = len(analysis.analysis.failure_sets)
    size = (8.0, 4.6) if s <= MAX_VERTICAL_BARS else (10.0, 0.25 * s * max(1, len(series) / 1.5)
                                                       + 2.0)
    labels = None if analysis.analysis.failures == 1 else [f"joints {lab}"
                                                  for lab in analysis.analysis.set_labels()]
    fig = Figure(figsize=size, layout="constrained")
    plot_post_failure_bars(series, ax=fig.add_subplot(), optimal=optimal,
                           weights=analysis.analysis.set_weights, unit=measure_unit(analysis.task),
                           joint_labels=labels, failures=analysis.analysis.failures)
    figs["post_failure_sigma_min"] = fig
    if along:
        fig = Figure(figsize=(8.0, 4.2), layout="constrained")
        plot_along_configurations(analysis, ax=fig.add_subplot(), threshold=threshold)
        figs["along_configurations"] = fig
    return figs
