"""Figures of the spatial failure-tolerant workspace (synthetic records, no sampling)."""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest

from ftdesign.ftw import FailureTolerantWorkspace, WorkspaceGrid
from ftdesign.plotting.ftw_spatial import (
    plot_reliability_3d,
    plot_reliability_slice,
    plot_set_slice,
    slice_point,
    spatial_workspace_figures,
)


@pytest.fixture(scope="module")
def record():
    """A ball W, T_1 its upper half, T_2 a smaller ball: FTW is the upper half ball."""
    g = WorkspaceGrid(3, (-1.0, -1.0, -1.0), 0.1, (20, 20, 20))
    c = g.centers()
    r = np.linalg.norm(c, axis=-1)
    W = r <= 0.9
    T = np.stack([W & (c[..., 2] > 0), r <= 0.6])
    return FailureTolerantWorkspace.from_masks(
        g, W, T, [0.25, 0.75], physical_limits=[[-2, 2], [-2, 2]],
        artificial_limits=[[-1, 1], [-1, 1]], lock_samples=4, estimate_direction="two-sided")


def test_slice_point_is_the_largest_horizontal_section(record):
    p = slice_point(record)
    assert p[:2].tolist() == [0.0, 0.0]
    k = int(np.floor((p[2] - record.grid.origin[2]) / record.grid.cell_size))
    areas = record.pre_failure.sum(axis=(0, 1))
    assert areas[k] == areas.max()


def test_slices_show_the_masks_of_the_layer(record):
    ax = plot_set_slice(record, axis="y", value=0.0)
    img = ax.images[0].get_array()
    k = 10  # the layer y in [0, 0.1)
    expected = record.pre_failure[:, k, :].T.astype(int) + record.ftw[:, k, :].T.astype(int)
    assert np.array_equal(np.asarray(img), expected)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["W(A)", "FTW(A)", "T_1",
                                                                    "T_2"]
    rho = np.asarray(plot_reliability_slice(record, axis="z", value=0.35).images[0].get_array())
    assert np.nanmax(rho) == pytest.approx(1.0) and np.nanmin(rho) == pytest.approx(0.25)


def test_3d_view_draws_surface_voxels_coloured_by_rho(record):
    ax = plot_reliability_3d(record, max_points=500)
    w, ftw = ax.collections[0], ax.collections[1]
    assert 0 < len(w.get_offsets()) <= 500
    assert len(ftw.get_offsets()) > 0


def test_figures_are_written_as_png(record, tmp_path):
    paths = spatial_workspace_figures(record, tmp_path, prefix="ball")
    assert [p.name for p in paths] == ["ball_sets.png", "ball_reliability.png"]
    for p in paths:
        assert mpimg.imread(p).shape[0] > 300


def test_bad_arguments(record):
    with pytest.raises(ValueError, match="axis must be one of x, y, z"):
        plot_set_slice(record, axis="w")
    with pytest.raises(ValueError, match="outside the grid"):
        plot_set_slice(record, axis="z", value=5.0)
    g2 = WorkspaceGrid(2, (0.0, 0.0), 1.0, (2, 2))
    flat = FailureTolerantWorkspace.from_masks(
        g2, np.ones((2, 2), bool), np.ones((1, 2, 2), bool), [1.0], physical_limits=[[-1, 1]],
        artificial_limits=[[-1, 1]], lock_samples=2, estimate_direction="outer")
    with pytest.raises(TypeError, match="spatial FailureTolerantWorkspace"):
        plot_reliability_3d(flat)
