"""Figures of the Section IV sweep: heat maps over (l1, l2) and planar arms.

Heat maps show a planar 3R sweep over the link-length simplex (``l3 = 1 - l1 - l2``);
Figs. 4 and 5 of Xie & Maciejewski (2018). Arm drawings show a design in the configuration
that achieves each component (Figs. 6 and 7). Every function takes an optional ``ax`` and
returns it; figures are built with :class:`matplotlib.figure.Figure`, never pyplot.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from ..paper_data import FIG5B_SLOPE
from ..sweep.planar import planar_joint_positions
from ..sweep.result import DesignResult, SweepResult
from ..sweep.summaries import optimal_family
from ..tolerances import ATOL_SWEEP_FAMILY

__all__ = [
    "heat_map",
    "objective_map",
    "component_map",
    "objective_figure",
    "component_maps_figure",
    "draw_planar_arm",
    "configurations_figure",
]

_CASE_TITLES = {
    "equal": r"(a) equal: $\frac{1}{3}({}^1\sigma_m + {}^2\sigma_m + {}^3\sigma_m)$",
    "joint 1": r"(b) joint 1 fails: ${}^1\sigma_m$",
    "joint 2": r"(c) joint 2 fails: ${}^2\sigma_m$",
    "joint 3": r"(d) joint 3 fails: ${}^3\sigma_m$",
}


def _new_ax(ax: Any, size=(5.2, 4.4)) -> Any:
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot()


def _grid(result: SweepResult, values: ArrayLike):
    L = result.link_lengths
    if L.shape[1] != 3:
        raise ValueError(f"heat maps need a planar 3R sweep, got {L.shape[1]} joints")
    N = int(round(1.0 / result.parameters["step"]))
    img = np.full((N + 1, N + 1), np.nan)
    i = np.rint(L[:, 0] * N).astype(int)
    j = np.rint(L[:, 1] * N).astype(int)
    img[j, i] = np.asarray(values, dtype=float)
    return img, N


def heat_map(result: SweepResult, values: ArrayLike, ax: Any = None, *, label: str = "",
             title: str = "", cmap: str = "viridis") -> Any:
    """Values per design of a 3R sweep as a heat map over (l1, l2).

    Parameters
    ----------
    result : SweepResult
        A planar 3R sweep.
    values : array_like, shape (d,)
        One value per design, in the sweep's order.
    ax : matplotlib Axes, optional
    label : str
        Colour-bar label.
    title : str

    Returns
    -------
    matplotlib Axes
    """
    ax = _new_ax(ax)
    img, N = _grid(result, values)
    h = 0.5 / N
    im = ax.imshow(img, origin="lower", extent=(-h, 1 + h, -h, 1 + h), cmap=cmap,
                   interpolation="nearest", aspect="equal")
    ax.figure.colorbar(im, ax=ax, label=label, shrink=0.85)
    ax.set_xlabel(r"$l_1$ (fraction of total length)")
    ax.set_ylabel(r"$l_2$ (fraction of total length)")
    ax.set_xlim(-h, 1 + h)
    ax.set_ylim(-h, 1 + h)
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def _mark_family(ax: Any, result: SweepResult, values: ArrayLike, atol: float) -> None:
    fam = optimal_family(values, atol)
    L = result.link_lengths
    ax.plot(L[fam, 0], L[fam, 1], "o", ms=3.5, mfc="none", mec="red", mew=0.9,
            label=f"within {atol:g} of the best")


def objective_map(result: SweepResult, variant: str | None = None, ax: Any = None,
                  atol: float = ATOL_SWEEP_FAMILY) -> Any:
    """Fig. 4: the objective of eq. (30) over (l1, l2), the optimal family marked."""
    obj = result.objective(variant)
    v = result._variant(variant)
    where = "same location" if v == "same" else "each case anywhere"
    ax = heat_map(result, obj, ax, label=r"objective $\mathcal{F}$ (eq. 30)",
                  title=f"Fig. 4: objective of eq. (30), {where}")
    _mark_family(ax, result, obj, atol)
    x = np.array([0.0, 0.6])
    ax.plot(x, 0.6 - x, "--", color="magenta", lw=1.2, label=r"$l_3 = 0.4$ (paper)")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    return ax


def component_map(result: SweepResult, case: int, ax: Any = None,
                  variant: str = "any") -> Any:
    """One panel of Fig. 5: a component maximized on its own (``variant="any"``)."""
    comp = result.components(variant)[:, case]
    label = result.labels[case]
    ax = heat_map(result, comp, ax, label="best component value",
                  title=_CASE_TITLES.get(label, label))
    x = np.linspace(0, 1, 2)
    if label == "equal":
        ax.plot([0, 0.6], [0.6, 0], "--", color="magenta", lw=1.2, label=r"$l_1 + l_2 = 0.6$")
    elif label == "joint 1":
        ax.plot(1 - FIG5B_SLOPE * x, x, "--", color="magenta", lw=1.2,
                label=r"$l_1 = 1 - (\sqrt{2}/2 + 1)\, l_2$")
    if label in ("equal", "joint 1"):
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    _mark_family(ax, result, comp, ATOL_SWEEP_FAMILY)
    return ax


def objective_figure(result: SweepResult, variant: str | None = None) -> Figure:
    """Fig. 4 as a figure of its own."""
    fig = Figure(figsize=(5.6, 4.6), layout="constrained")
    objective_map(result, variant, fig.add_subplot())
    return fig


def component_maps_figure(result: SweepResult, variant: str = "any") -> Figure:
    """Fig. 5: the four components of eq. (30), each maximized on its own."""
    C = len(result.labels)
    cols = 2
    rows = int(np.ceil(C / cols))
    fig = Figure(figsize=(10.5, 4.3 * rows), layout="constrained")
    for c in range(C):
        component_map(result, c, fig.add_subplot(rows, cols, c + 1), variant)
    fig.suptitle("Fig. 5: components of eq. (30), each maximized over the workspace "
                 f"(red circles: within {ATOL_SWEEP_FAMILY:g} of the panel's best)", fontsize=11)
    return fig


def draw_planar_arm(link_lengths: ArrayLike, theta: ArrayLike, ax: Any = None, *,
                    color: str = "C0", label: str | None = None) -> Any:
    """Draw a planar arm: links as thick lines, joints as circles, base as a square.

    Parameters
    ----------
    link_lengths : array_like, shape (n,)
    theta : array_like, shape (n,)
        Relative joint angles in radians.
    ax : matplotlib Axes, optional
    color : str
    label : str, optional
        Legend label of the links.

    Returns
    -------
    matplotlib Axes
    """
    ax = _new_ax(ax, (4.5, 4.5))
    pos = planar_joint_positions(link_lengths, theta)
    ax.plot(pos[:, 0], pos[:, 1], "-", color=color, lw=3, solid_capstyle="round",
            label=label, zorder=2)
    ax.plot(pos[:-1, 0], pos[:-1, 1], "o", ms=7, mfc="white", mec="k", mew=1.2, zorder=3)
    ax.plot([0], [0], "s", ms=11, mfc="0.3", mec="k", zorder=1)
    ax.plot(pos[-1, 0], pos[-1, 1], "*", ms=12, color="k", zorder=4)
    ax.set_aspect("equal")
    return ax


def configurations_figure(design: DesignResult, labels: tuple[str, ...] | None = None,
                          title: str | None = None) -> Figure:
    """Figs. 6/7: a design drawn in the configuration achieving each component.

    Parameters
    ----------
    design : DesignResult
    labels : tuple of str, optional
        Case names (default: equal, joint 1, ...).
    title : str, optional
    """
    C, n = design.configurations.shape
    if labels is None:
        labels = ("equal",) + tuple(f"joint {i + 1}" for i in range(C - 1))
    fig = Figure(figsize=(3.1 * C, 3.7), layout="constrained")
    finite = np.all(np.isfinite(design.configurations), axis=1)
    pos = planar_joint_positions(design.link_lengths, design.configurations[finite])
    pts = np.concatenate([pos.reshape(-1, 2), [[0.0, 0.0]]])
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    half = 0.5 * float(np.ptp(pts, axis=0).max()) + 0.12 * float(np.sum(design.link_lengths))
    for c in range(C):
        ax = fig.add_subplot(1, C, c + 1)
        q = design.configurations[c]
        if c > 0 and finite[0]:
            ghost = planar_joint_positions(design.link_lengths, design.configurations[0])
            ax.plot(ghost[:, 0], ghost[:, 1], "-", color="0.6", lw=1.5, zorder=1,
                    label=f"{labels[0]} case")
        if finite[c]:
            draw_planar_arm(design.link_lengths, q, ax, color=f"C{c}", label=labels[c])
        deg = ", ".join(f"{x:.0f}" for x in np.degrees(q))
        ax.set_title(f"{labels[c]}: {design.components[c]:.4f}\n"
                     rf"$\theta$ = [{deg}] deg", fontsize=9)
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_xlabel("x (total length 1)")
        if c == 0:
            ax.set_ylabel("y (total length 1)")
        ax.grid(True, lw=0.3, alpha=0.5)
        if c > 0:
            ax.legend(loc="lower left", fontsize=7, framealpha=0.9)
    lengths = ", ".join(f"{x:.2f}" for x in design.link_lengths)
    fig.suptitle(title or f"l = [{lengths}]: optimal configuration of each component "
                 f"({'same location' if design.variant == 'same' else 'own locations'}; "
                 "star: end effector)", fontsize=10)
    return fig
