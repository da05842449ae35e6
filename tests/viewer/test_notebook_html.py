"""``_repr_html_`` of the result records: what a Jupyter notebook shows."""

from __future__ import annotations

import re

import numpy as np

import ftdesign as ft
from ftdesign.analysis import analyze_configurations, sample_configurations, summarize
from ftdesign.interop import dh_chain
from ftdesign.viewer.notebook import histogram_svg, robot_svg


def cells(html):
    return re.findall(r"<td>([^<]*)</td>", html)


def test_design_shows_dh_table_measures_and_drawing():
    d = ft.realize_planar(ft.isotropic_jacobian(2, [0.1, 0.1, 0.2]))
    html = d._repr_html_()
    assert "DH table" in html and "<svg" in html and "<script" not in html
    values = cells(html)
    for lk, q in zip(d.robot.links, d.q, strict=True):
        assert f"{lk.a:.6g}" in values and f"{q:.6g}" in values
    a = ft.analyze_jacobian(d.jacobian)
    for s in a.post_failure_sigma_min:
        assert f"{s:.4g}" in values
    assert f"F = {float(a.fault_tolerance):.4g}" in html
    # a planar robot is drawn in its plane, with one circle per joint and the end effector
    assert "x-y plane" in html and html.count("<circle") == 4


def test_jacobian_analysis_shows_table_and_bars():
    p = [0.1, 0.2, 0.3, 0.4]
    a = ft.analyze_jacobian(ft.isotropic_jacobian(3, p), p)
    html = a._repr_html_()
    assert f"F = {float(a.fault_tolerance):.4g}" in html
    assert html.count("<tr>") == 1 + 4  # header and one row per failure set
    assert "<svg" in html


def test_stacked_analysis_and_workspace_show_histograms():
    rng = np.random.default_rng(0)
    a = ft.analyze_jacobian(rng.normal(size=(300, 2, 4)))
    html = a._repr_html_()
    assert "300 Jacobians" in html and "fault tolerance F" in html
    d = ft.realize_planar(ft.isotropic_jacobian(2, [1, 1, 1]))
    chain = dh_chain(d.robot, [-2] * 3, [2] * 3)
    w = analyze_configurations(chain, sample_configurations(chain, 200, 0), task="planar")
    html = w._repr_html_()
    assert "200 configurations" in html and "<svg" in html
    s = summarize(w)
    assert f"{s.fault_tolerance.median:.4g}" in cells(html)


def test_histogram_counts_every_finite_value():
    v = np.array([0.1, 0.2, 0.2, 0.4, np.nan])
    svg = histogram_svg(v, label="F", bins=3)
    heights = np.array(re.findall(r'height="([\d.]+)" fill="#4c72b0"', svg), dtype=float)
    counts, _ = np.histogram(v[np.isfinite(v)], bins=3)
    np.testing.assert_allclose(heights / heights.max(), counts / counts.max(), atol=0.01)
    assert "no finite values" in histogram_svg([np.nan], label="F")


def test_robot_svg_oblique_for_spatial_robots():
    d = ft.realize_positioning(ft.isotropic_jacobian(3, [0.1, 0.2, 0.3, 0.4]))
    svg = robot_svg(d)
    assert "oblique view" in svg and svg.count("<circle") == 5
