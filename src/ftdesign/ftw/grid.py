"""The regular grid on which the failure-tolerant workspace is sampled, and how its
counts err.

A :class:`WorkspaceGrid` describes the grid (pixels in 2-D, voxels in 3-D);
:func:`boundary_cells` and :func:`grid_error_estimate` bound and estimate the counting error
of a set counted by cell centres.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["WorkspaceGrid", "boundary_cells", "grid_error_estimate"]


@dataclass(frozen=True)
class WorkspaceGrid:
    """A regular grid of square (2-D) or cubic (3-D) cells.

    Cell ``idx`` (a tuple of ``dim`` integers, ``0 <= idx[k] < shape[k]``) is the box
    ``origin + idx * cell_size + [0, cell_size]^dim`` and is represented by its centre.
    Axis k of a mask is coordinate k (x, y[, z]), so ``mask[ix, iy]`` is the cell at
    ``(x, y) = origin + ((ix, iy) + 0.5) * cell_size``.

    Attributes
    ----------
    dim : int
        2 (planar, areas) or 3 (spatial, volumes).
    origin : tuple of float, length dim
        Lower corner of the grid box, in metres (or the link-length unit).
    cell_size : float
        Edge length of a cell.
    shape : tuple of int, length dim
        Number of cells along each axis.

    Examples
    --------
    >>> g = WorkspaceGrid.covering_disc(1.0, 4)
    >>> g.shape, g.cell_size, g.cell_measure
    ((4, 4), 0.5, 0.25)
    >>> g.centers()[0, 0].tolist()
    [-0.75, -0.75]
    """

    dim: int
    origin: tuple[float, ...]
    cell_size: float
    shape: tuple[int, ...]

    def __post_init__(self) -> None:
        if self.dim not in (2, 3):
            raise ValueError(f"grid dim must be 2 or 3, got {self.dim!r}")
        origin = tuple(float(v) for v in self.origin)
        shape = tuple(int(v) for v in self.shape)
        if len(origin) != self.dim or len(shape) != self.dim:
            raise ValueError(
                f"grid origin and shape must have {self.dim} entries, "
                f"got origin {origin} and shape {shape}"
            )
        if not np.all(np.isfinite(origin)):
            raise ValueError(f"grid origin must be finite, got {origin}")
        if not (np.isfinite(self.cell_size) and self.cell_size > 0):
            raise ValueError(f"grid cell_size must be positive and finite, got {self.cell_size}")
        if min(shape) < 1:
            raise ValueError(f"grid shape must be positive, got {shape}")
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "shape", shape)
        object.__setattr__(self, "cell_size", float(self.cell_size))

    @classmethod
    def covering_disc(cls, radius: float, resolution: int, center: ArrayLike = (0.0, 0.0)):
        """A ``resolution x resolution`` grid over the square ``[-radius, radius]^2`` about
        ``center`` (the reach disc of a planar arm)."""
        return cls.covering_box(np.asarray(center, float) - radius,
                                np.asarray(center, float) + radius, resolution)

    @classmethod
    def covering_box(cls, lower: ArrayLike, upper: ArrayLike, resolution: int):
        """A grid of cubic cells over the box ``[lower, upper]`` with ``resolution`` cells
        along its longest edge (the other edges get as many cells as cover them)."""
        lo = np.asarray(lower, float)
        hi = np.asarray(upper, float)
        if lo.shape != hi.shape or lo.ndim != 1 or lo.size not in (2, 3):
            raise ValueError(f"box corners must both have 2 or 3 entries, got {lo} and {hi}")
        if int(resolution) < 1:
            raise ValueError(f"resolution must be a positive integer, got {resolution!r}")
        ext = hi - lo
        if not np.all(ext > 0):
            raise ValueError(f"box must have positive extent, got lower {lo} upper {hi}")
        h = float(ext.max()) / int(resolution)
        shape = tuple(max(1, int(np.ceil(e / h - 1e-9))) for e in ext)
        center = (lo + hi) / 2
        origin = center - np.asarray(shape) * h / 2
        return cls(lo.size, tuple(origin), h, shape)

    @property
    def cell_measure(self) -> float:
        """Area (2-D) or volume (3-D) of one cell."""
        return self.cell_size**self.dim

    @property
    def n_cells(self) -> int:
        return int(np.prod(self.shape))

    def axes(self) -> list[NDArray[np.float64]]:
        """Cell-centre coordinates along each axis, a list of ``dim`` arrays.

        Computed from the middle of the grid outwards, so that a grid centred on the
        origin is exactly symmetric: mirrored cells have negated coordinates, bit for bit
        (the planar kernels share work between points of equal radius).
        """
        out = []
        for k in range(self.dim):
            n = self.shape[k]
            middle = self.origin[k] + n * self.cell_size / 2
            out.append(middle + (np.arange(n) + 0.5 - n / 2) * self.cell_size)
        return out

    def centers(self) -> NDArray[np.float64]:
        """Cell centres, shape ``(*shape, dim)``."""
        return np.stack(np.meshgrid(*self.axes(), indexing="ij"), axis=-1)

    def index_of(self, points: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.bool_]]:
        """Cell index of each point, and whether the point lies inside the grid box.

        Parameters
        ----------
        points : array_like, shape (k, dim)

        Returns
        -------
        idx : ndarray of int, shape (k, dim)
            Clipped to the grid.
        inside : ndarray of bool, shape (k,)
        """
        p = np.atleast_2d(np.asarray(points, float))
        if p.shape[-1] != self.dim:
            raise ValueError(f"points must have {self.dim} coordinates, got shape {p.shape}")
        rel = (p - np.asarray(self.origin)) / self.cell_size
        idx = np.floor(rel).astype(np.intp)
        shape = np.asarray(self.shape)
        inside = np.all((idx >= 0) & (idx < shape), axis=-1)
        return np.clip(idx, 0, shape - 1), inside

    def to_dict(self) -> dict[str, Any]:
        return {
            "dim": self.dim,
            "origin": list(self.origin),
            "cell_size": self.cell_size,
            "shape": list(self.shape),
        }


def boundary_cells(mask: NDArray[np.bool_]) -> int:
    """Number of cells of ``mask`` with a face neighbour of the other value.

    The area of a set counted by cell centres can be wrong only in such cells, so
    ``boundary_cells(mask) * cell_measure`` bounds the counting error of a set whose
    boundary is resolved by the grid.

    Examples
    --------
    >>> m = np.zeros((5, 5), bool); m[1:4, 1:4] = True
    >>> boundary_cells(m)  # the 8 ring cells inside and the 12 face neighbours outside
    20
    """
    m = np.asarray(mask, bool)
    edge = np.zeros(m.shape, bool)
    for ax in range(m.ndim):
        d = np.diff(m, axis=ax)
        lo = [slice(None)] * m.ndim
        hi = [slice(None)] * m.ndim
        lo[ax] = slice(0, -1)
        hi[ax] = slice(1, None)
        edge[tuple(lo)] |= d
        edge[tuple(hi)] |= d
    return int(edge.sum())


def grid_error_estimate(masks: list[NDArray[np.bool_]], cell_measure: float) -> float:
    """Estimated counting error of the areas of ``masks``: the largest change of any area
    when it is counted on one of the ``2^dim`` sub-lattices of every second cell.

    A sub-lattice is a grid twice as coarse, shifted by a cell; its area differs from the
    full count by about the coarse grid's error, which is larger than the fine grid's
    (lattice counting errors of smooth sets fall like ``h^p`` with ``p >= 1``), so the
    estimate is conservative. It needs no knowledge of the true set.

    Examples
    --------
    >>> m = np.zeros((8, 8), bool); m[2:6, 2:6] = True
    >>> grid_error_estimate([m], 1.0)  # every sub-lattice sees 4 of the 16 cells
    0.0
    """
    worst = 0.0
    for mask in masks:
        m = np.asarray(mask, bool)
        full = float(m.sum()) * cell_measure
        scale = float(2**m.ndim)
        for offset in np.ndindex(*(2,) * m.ndim):
            sub = m[tuple(slice(o, None, 2) for o in offset)]
            worst = max(worst, abs(float(sub.sum()) * scale * cell_measure - full))
    return worst
