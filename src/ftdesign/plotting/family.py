"""Figures of a characterized family (:mod:`ftdesign.family`).

- :func:`plot_pareto`: R against the collision-free fraction, marker area by the workspace
  area, the Pareto front joined and the recommended member starred;
- :func:`plot_measures`: every member's headline measures relative to the family's best;
- :func:`plot_level_set`: the same along a level-set family, against ``l1``;
- :func:`plot_member`: one member at its design configuration, links drawn as their
  capsules (planar) or as joint axes (spatial);
- :func:`members_figure`: the top members side by side;
- :func:`member_ftw_figure`: one member's failure-tolerant workspace (the sets at the
  limits that maximize |FTW| and the reliability map at those that maximize R);
- :func:`family_figures`: all of them, by file stem.

Every ``plot_*`` function draws on a matplotlib ``Axes`` (a new figure when ``ax`` is
omitted) and returns it; files are written by :func:`ftdesign.plotting.save.save_figure`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..family.characterize import MemberMeasures
from ..family.study import FamilyStudy
from ..interop.collision import world_segments
from .ftw import plot_reliability_map, plot_workspace_sets
from .ftw_spatial import plot_reliability_slice, plot_set_slice
from .realize import plot_spatial_design

__all__ = [
    "MEASURES",
    "family_figures",
    "member_ftw_figure",
    "members_figure",
    "plot_measures",
    "plot_member",
    "plot_level_set",
    "plot_pareto",
]

#: The measures of :func:`plot_measures`: summary key and label.
MEASURES = (
    ("expected_tolerant_area", "R"),
    ("expected_tolerant_area_collision_free", "R, collision\nbanned"),
    ("ftw_area", "|FTW|"),
    ("pre_failure_area", "|W(C)|"),
    ("collision_free_fraction", "collision-free\nfraction"),
    ("fault_tolerance_mean", "F mean"),
    ("fault_tolerance_p10", "F 10th\npercentile"),
)

#: Members drawn side by side by :func:`members_figure`.
TOP_MEMBERS = 4

_FRONT_COLOUR = "#1f4e79"
_OTHER_COLOUR = "#9aa5b1"
_LINK_COLOUR = "#5b6673"


def _axes(ax: Any, size: tuple[float, float] = (6.4, 4.8)) -> Any:
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot()


def _unit(study: FamilyStudy) -> tuple[str, str]:
    planar = study.family.kind == "planar"
    return ("area", "²") if planar else ("volume", "³")


def plot_pareto(study: FamilyStudy, ax: Any = None) -> Any:
    """R against the collision-free fraction for every member; marker area proportional to
    the pre-failure workspace, Pareto members dark and joined, the recommended one starred.
    """
    ax = _axes(ax)
    rows = sorted(study.ranking.rows, key=lambda r: r.member)
    R = np.array([r.values["expected_tolerant_area"] for r in rows])
    cf = np.array([r.values["collision_free_fraction"] for r in rows])
    W = np.array([r.values["pre_failure_area"] for r in rows])
    front = np.array([r.pareto for r in rows])
    size = 60 + 340 * W / max(float(W.max()), 1e-300)
    if (~front).any():
        ax.scatter(R[~front], cf[~front], s=size[~front], color=_OTHER_COLOUR,
                   edgecolors="k", linewidths=0.6, label="dominated", zorder=3)
    ax.scatter(R[front], cf[front], s=size[front], color=_FRONT_COLOUR, edgecolors="k",
               linewidths=0.6, label="Pareto front", zorder=3)
    order = np.argsort(R[front])
    ax.plot(R[front][order], cf[front][order], "-", color=_FRONT_COLOUR, lw=0.8, alpha=0.6,
            zorder=2)
    best = study.ranking.recommended
    ax.scatter([R[best]], [cf[best]], marker="*", s=260, color="#e0a100", edgecolors="k",
               linewidths=0.8, zorder=4, label="recommended")
    span_r = max(float(np.ptp(R)), 1e-3 * max(float(R.max()), 1e-12))
    span_c = max(float(np.ptp(cf)), 0.02)
    groups: dict[tuple[int, int], list[int]] = {}  # members drawn at one spot share a label
    for i in range(len(rows)):
        key = (int(round(R[i] / span_r * 40)), int(round(cf[i] / span_c * 40)))
        groups.setdefault(key, []).append(i)
    for members in groups.values():
        i = members[0]
        ax.annotate(",".join(f"#{rows[j].member + 1}" for j in members), (R[i], cf[i]),
                    xytext=(7, 6), textcoords="offset points", fontsize=8)
    ax.set_xlim(R.min() - 0.15 * span_r, R.max() + 0.25 * span_r)
    ax.set_ylim(max(cf.min() - 0.2 * span_c, 0.0), min(cf.max() + 0.25 * span_c, 1.02))
    word, power = _unit(study)
    ax.set_xlabel(f"R, expected failure-tolerant {word} (length{power})")
    ax.set_ylabel("collision-free fraction of the joint space")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8, framealpha=0.85,
              title=f"marker area ~ workspace {word}", title_fontsize=8)
    ax.set_title(f"{study.family.kind} family: {len(rows)} members, link radius "
                 f"{study.settings.link_radius:g}", fontsize=10)
    return ax


def plot_measures(study: FamilyStudy, ax: Any = None) -> Any:
    """Each member's measures divided by the family's largest value of that measure."""
    ax = _axes(ax, (9.0, 4.6))
    rows = sorted(study.ranking.rows, key=lambda r: r.member)
    k = len(rows)
    width = 0.8 / k
    x = np.arange(len(MEASURES))
    for j, r in enumerate(rows):
        vals = []
        for key, _ in MEASURES:
            top = max(row.values[key] for row in rows)
            vals.append(r.values[key] / top if top > 0 else 0.0)
        ax.bar(x + (j - (k - 1) / 2) * width, vals, width, label=f"#{r.member + 1}",
               color=f"C{j % 10}")
    ax.set_xticks(x, [label for _, label in MEASURES], fontsize=8)
    ax.set_xlabel("measure (every member at the same total length)")
    ax.set_ylabel("value / family's best")
    ax.set_ylim(0, 1.08)
    ax.grid(True, axis="y", lw=0.4, alpha=0.5)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="member",
              title_fontsize=7, frameon=False)
    ax.set_title("equal local fault tolerance, different robots: measures relative to the "
                 "best member", fontsize=10)
    return ax


def plot_level_set(study: FamilyStudy, ax: Any = None) -> Any:
    """Measures of a planar level-set family against ``l1`` (each relative to its largest
    value over the family): how the designs of one optimal objective differ."""
    ax = _axes(ax, (7.2, 4.6))
    ms = sorted(study.measures, key=lambda m: m.design.link_lengths[0])
    x = np.array([m.design.link_lengths[0] for m in ms])
    for j, (key, label) in enumerate(MEASURES):
        v = np.array([m.summary()[key] for m in ms], dtype=float)
        top = float(np.nanmax(v)) if np.any(v > 0) else 1.0
        ax.plot(x, v / top, "o-", ms=4, lw=1.4, color=f"C{j}", label=label.replace("\n", " "))
    best = study.recommended.design.link_lengths[0]
    ax.axvline(best, color="k", lw=0.8, ls="--", label="recommended")
    ax.set_xlabel("l1 (the other links follow the level set)")
    ax.set_ylabel("value / family's best")
    ax.set_ylim(0, 1.08)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.set_title(f"level-set family: {len(ms)} designs of equal objective", fontsize=10)
    return ax


def _planar_member(m: MemberMeasures, ax: Any, title: str) -> Any:
    design = m.design
    seg = world_segments(design.robot, design.q)
    radius = m.collision.radius
    for s in seg:
        ax.plot(s[:, 0], s[:, 1], "-", color=_LINK_COLOUR, lw=2.0, solid_capstyle="round",
                zorder=2)
    span = float(np.ptp(seg.reshape(-1, 3)[:, :2], axis=0).max()) if len(seg) else 1.0
    # capsule outlines: a thick translucent stroke of the right width in data units
    for s in seg:
        d = s[1, :2] - s[0, :2]
        nrm = np.hypot(*d)
        if nrm == 0:
            continue
        t = np.array([-d[1], d[0]]) / nrm * radius
        ang = np.linspace(0, np.pi, 16)
        a0 = np.arctan2(t[1], t[0])
        cap1 = s[0, :2] + radius * np.stack([np.cos(a0 + ang), np.sin(a0 + ang)], -1)
        cap2 = s[1, :2] + radius * np.stack([np.cos(a0 + np.pi + ang),
                                             np.sin(a0 + np.pi + ang)], -1)
        outline = np.vstack([cap1, cap2, cap1[:1]])
        ax.fill(outline[:, 0], outline[:, 1], color=_LINK_COLOUR, alpha=0.25, lw=0, zorder=1)
    from ..kinematics import joint_transforms

    pts = joint_transforms(design.robot, design.q)[:, :2, 3]
    ax.scatter(pts[:-1, 0], pts[:-1, 1], s=50, color="white", edgecolors="k", zorder=3)
    ax.plot(*pts[-1], marker="*", ms=13, color="k", zorder=4, linestyle="none")
    for i, p in enumerate(pts[:-1]):
        ax.annotate(str(i + 1), p, xytext=(5, 5), textcoords="offset points", fontsize=8)
    mid = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    half = 0.6 * max(span, 4 * radius, 1e-9) + radius
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.grid(True, lw=0.4, alpha=0.4)
    ax.set_title(title, fontsize=9)
    return ax


def plot_member(m: MemberMeasures, ax: Any = None, *, title: str | None = None) -> Any:
    """One member, scaled to the family's total length, at its design configuration.

    Planar members show their capsule links (shaded, of the family's link radius) and the
    joints; positioning and spatial ones their joint axes
    (:func:`ftdesign.plotting.realize.plot_spatial_design`, on a 3-D axes), drawn at the
    member's own scale (sigma = 1: the same shape, with round axis ticks).
    """
    v = m.summary()
    text = title or (f"{m.label}\nR = {v['expected_tolerant_area']:.3g}, "
                     f"|FTW| = {v['ftw_area']:.3g}, free {v['collision_free_fraction']:.2f}")
    if m.design.kind == "planar":
        return _planar_member(m, _axes(ax, (4.0, 4.0)), text)
    if ax is None:
        ax = Figure(figsize=(4.6, 4.6), layout="constrained").add_subplot(projection="3d")
    return plot_spatial_design(m.member.design, ax,
                               probabilities=m.member.weights / m.member.weights.max(),
                               title=text, legend=False, colorbar=False)


def members_figure(study: FamilyStudy, top: int = TOP_MEMBERS) -> Figure:
    """The ``top`` members by R, side by side."""
    rows = study.ranking.rows[:max(1, int(top))]
    planar = study.family.kind == "planar"
    fig = Figure(figsize=((3.9 if planar else 5.0) * len(rows), 4.4 if planar else 5.0),
                 layout="constrained")
    scale = "" if planar else " (drawn at sigma = 1)"
    for j, r in enumerate(rows):
        kw = {} if planar else {"projection": "3d"}
        ax = fig.add_subplot(1, len(rows), j + 1, **kw)
        m = study.measures[r.member]
        plot_member(m, ax, title=None)
        ax.set_title(f"rank {r.rank}: " + ax.get_title(), fontsize=8)
    fig.suptitle(f"top {len(rows)} members by R at total length "
                 f"{study.settings.total_length:g}, design configurations{scale}", fontsize=11)
    return fig


def member_ftw_figure(m: MemberMeasures) -> Figure:
    """One member's failure-tolerant workspace: the sets at the limits that maximize |FTW|,
    and the reliability map at the limits that maximize R (planar); z slices of both
    (spatial)."""
    fig = Figure(figsize=(12.0, 5.2), layout="constrained")
    a1, a2 = fig.subplots(1, 2)
    ftw, exp = m.ftw.workspace, m.expected.workspace
    if ftw.grid.dim == 2:
        plot_workspace_sets(ftw, ax=a1, title=f"limits maximizing |FTW|: {ftw.ftw_measure:.3g}")
        plot_reliability_map(exp, ax=a2, title=f"limits maximizing R: "
                                               f"{exp.expected_tolerant_measure:.3g}")
    else:
        plot_set_slice(ftw, axis="z", ax=a1)
        a1.set_title(f"limits maximizing |FTW| ({ftw.ftw_measure:.3g}): z slice", fontsize=9)
        plot_reliability_slice(exp, axis="z", ax=a2)
        a2.set_title(f"limits maximizing R ({exp.expected_tolerant_measure:.3g}): z slice",
                     fontsize=9)
    fig.suptitle(f"member {m.label}", fontsize=11)
    return fig


def family_figures(study: FamilyStudy, top: int = TOP_MEMBERS) -> dict[str, Figure]:
    """Every figure of a study, by file stem: ``pareto``, ``measures``, ``members`` and
    ``ftw_member<k>`` (1-based) for each member."""
    figs: dict[str, Figure] = {}
    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    plot_pareto(study, fig.add_subplot())
    figs["pareto"] = fig
    fig = Figure(figsize=(9.0, 4.6), layout="constrained")
    plot_measures(study, fig.add_subplot())
    figs["measures"] = fig
    figs["members"] = members_figure(study, top)
    for m in study.measures:
        figs[f"ftw_member{m.member.index + 1}"] = member_ftw_figure(m)
    return figs

