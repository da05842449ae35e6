"""Figures of the robot analysis (ftdesign.plotting.analysis): drawn, readable, honest."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure
from numpy.testing import assert_allclose

from ftdesign.analysis import analyze_configurations, optimize_at_pose, sample_configurations
from ftdesign.interop import load_urdf
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot, task_space
from ftdesign.plotting.analysis import (
    analysis_figures,
    measure_unit,
    plot_efficiency_histogram,
    plot_measure_histogram,
    plot_post_failure_bars,
    plot_workspace_map,
)
from ftdesign.report.figure_lint import lint_figure
from tests._extras import example_urdf


@pytest.fixture(scope="module")
def planar_analysis():
    chain = dh_chain(DHRobot(tuple(DHLink(a, 0.0, 0.0) for a in (0.3, 0.3, 0.4))))
    q = sample_configurations(chain, 3000, seed=0)
    return chain, analyze_configurations(chain, q, task="planar", probabilities=[0.2, 0.5, 0.3])


@pytest.fixture(scope="module")
def panda_analysis():
    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    q = sample_configurations(chain, 800, seed=0)
    return chain, analyze_configurations(chain, q, task=task_space("full", 0.5))


def test_cli_figures_are_readable(planar_analysis, panda_analysis):
    chain, a = planar_analysis
    opt = optimize_at_pose(chain, [0.5, 0.3, 0.0], task="planar", probabilities=a.analysis.probabilities, starts=2)
    for figs in (analysis_figures(a, opt, threshold=0.05), analysis_figures(panda_analysis[1])):
        assert list(figs) == ["measure_histogram", "workspace_map", "post_failure_sigma_min"]
        for name, fig in figs.items():
            assert lint_figure(fig) == [], name


def test_trajectory_figures_are_readable(panda_analysis):
    """A trajectory: configurations along a straight joint-space line (an elongated map)."""
    chain, _ = panda_analysis
    t = np.linspace(0.0, 1.0, 120)[:, None]
    q = (1 - t) * np.array([0, -0.3, 0, -2.2, 0, 2.0, 0.8]) + t * np.array(
        [1.2, 0.6, -0.5, -1.2, 0.8, 1.4, -0.5])
    a = analyze_configurations(chain, q, task=task_space("full", 0.5))
    figs = analysis_figures(a, threshold=0.05, along=True)
    assert list(figs)[-1] == "along_configurations"
    for name, fig in figs.items():
        assert lint_figure(fig) == [], name
    line = figs["along_configurations"].axes[0].lines[1]
    assert_allclose(line.get_ydata(), a.analysis.fault_tolerance)


def test_planar_map_is_xy_and_shows_the_binned_maximum(planar_analysis):
    _, a = planar_analysis
    ax = plot_workspace_map(a, bins=12)
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    mesh = ax.collections[0]
    shown = np.ma.masked_invalid(mesh.get_array()).max()
    assert shown == pytest.approx(a.analysis.fault_tolerance.max())
    assert "m/rad" in ax.figure.axes[-1].get_ylabel()  # colour bar with unit


def test_spatial_map_is_radius_height(panda_analysis):
    _, a = panda_analysis
    ax = plot_workspace_map(a, measure="efficiency")
    assert ax.get_xlabel().startswith("radius") and ax.get_ylabel() == "z (m)"
    assert np.ma.masked_invalid(ax.collections[0].get_array()).max() <= 1.0
    xz = plot_workspace_map(a, plane="xz")
    assert xz.get_xlabel() == "x (m)"


def test_histograms_count_every_sample(planar_analysis):
    _, a = planar_analysis
    ax = plot_measure_histogram(a, threshold=0.05)
    heights = [sum(p.get_height() for p in c) for c in ax.containers]
    assert heights == [len(a.analysis.worst_case), len(a.analysis.fault_tolerance)]
    ax2 = plot_efficiency_histogram(a)
    assert sum(p.get_height() for p in ax2.containers[0]) == np.isfinite(a.analysis.efficiency).sum()


def test_bars_draw_values_and_optimum_on_given_axes():
    fig = Figure()
    ax = fig.add_subplot()
    out = plot_post_failure_bars({"a": [0.1, 0.2, 0.3], "b": [0.3, 0.2, 0.1]}, ax=ax,
                                 optimal=[0.4, 0.4, 0.4], weights=[0.2, 0.3, 0.5],
                                 unit="m/rad")
    assert out is ax
    bars = [p.get_height() for c in ax.containers for p in c]
    assert_allclose(bars, [0.1, 0.2, 0.3, 0.3, 0.2, 0.1])
    assert [t.get_text() for t in ax.get_xticklabels()][2] == "joint 3\nw=0.500"
    assert ax.get_ylim()[1] > 0.4 and "m/rad" in ax.get_ylabel()


def test_measure_units():
    assert measure_unit(task_space("position")) == "m/rad"
    assert measure_unit(task_space("rx,ry,rz")) == "rad/rad"
    assert measure_unit(task_space("full")) == "m/rad and rad/rad"
    assert measure_unit(task_space("x,y", 0.2)) == "linear rows / L, L = 0.2 m"


def test_plot_errors(planar_analysis):
    _, a = planar_analysis
    with pytest.raises(ValueError, match="plane must be 'xy', 'xz' or 'rz'"):
        plot_workspace_map(a, plane="yz")
    with pytest.raises(ValueError, match="measure must be one of fault_tolerance"):
        plot_workspace_map(a, measure="manipulability")
