"""Figures of ftdesign.plotting.velocity: drawn on the given axes, saved, with the right
outlines (a polygon per polytope, the inscribed circle of radius r) and refusals."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from ftdesign.plotting.save import save_figure
from ftdesign.plotting.velocity import (
    plot_planar_polytopes,
    plot_polytope_slices,
    plot_speed_against_sigma,
)
from ftdesign.velocity import post_failure_polytopes, velocity_polytope


def test_planar_polytopes_with_circles(tmp_path):
    J = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
    Ps = post_failure_polytopes(J, [1.0, 1.5, 2.0])
    ax = Figure().add_subplot()
    assert plot_planar_polytopes(Ps, ax, joints=3) is ax
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    assert sorted(c.radius for c in circles) == pytest.approx(
        sorted(P.guaranteed_speed for P in Ps))
    outlines = [p for p in ax.patches if isinstance(p, Polygon) and not p.get_fill()]
    assert len(outlines) == 3
    assert [t.get_text() for t in ax.get_legend().get_texts()][0].startswith("joint 1 locked")
    assert save_figure(ax.figure, tmp_path / "p.png").stat().st_size > 0


def test_a_segment_is_a_line():
    J = np.array([[-0.9, -0.4], [1.1, 0.3]])
    ax = plot_planar_polytopes(post_failure_polytopes(J, 1.0), joints=2)
    assert len(ax.lines) >= 2 and not [p for p in ax.patches if isinstance(p, Circle)]


def test_slices_and_refusals(tmp_path):
    rng = np.random.default_rng(0)
    J = rng.normal(size=(3, 5))
    Ps = (velocity_polytope(J, 1.0), *post_failure_polytopes(J, 1.0)[:2])
    ax = plot_polytope_slices(Ps, plane=[[1, 0, 0], [0, 0, 1]], axis_names=("x", "z"))
    assert len([p for p in ax.patches if isinstance(p, Circle)]) == 3
    assert ax.get_xlabel() == "x (m/s)"
    with pytest.raises(ValueError, match="2-D polytopes"):
        plot_planar_polytopes(Ps)
    with pytest.raises(ValueError, match="orthonormal"):
        plot_polytope_slices(Ps, plane=[[1, 0, 0], [1, 0, 0]])


def test_scatter(tmp_path):
    rng = np.random.default_rng(1)
    F = rng.uniform(0, 1, 50)
    ax = plot_speed_against_sigma(F, 2 * F + 0.01 * rng.normal(size=50), bounds=(1.0, 3.0),
                                  color=F)
    assert len(ax.collections[0].get_offsets()) == 50 and len(ax.lines) == 2
    save_figure(ax.figure, tmp_path / "s.png")
    with pytest.raises(ValueError, match="same length"):
        plot_speed_against_sigma(F, F[:3])
