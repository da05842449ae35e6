"""Margins, doubtful lock-angle gaps and the volume intervals of the voxel route (private).

Between two sampled lock angles lambda_a < lambda_b of joint i the end-effector point of any
configuration moves at most ``speed_i * (lambda_b - lambda_a) / 2`` to reach the middle, so
a voxel whose centre lies deeper than that inside both W_i(lambda_a) and W_i(lambda_b) lies
in every W_i(lambda) between them (for sets that do not tear between neighbouring lock
angles). A voxel counted in T_i less deep at either end is *doubtful*: the gap is bisected
(:func:`doubtful_gaps`) until no counted voxel is doubtful or the gap is the minimum gap;
the voxels still doubtful then are *undecided* and count only on the outer side of the
interval (:func:`volume_intervals`).

Depths are measured on the voxel masks of each lock angle (:func:`member_mask`: the raw hits
of the forward-kinematics samples, corrected by the inverse-kinematics answers at the
centres) with a Euclidean distance transform (:func:`margins`): a member voxel whose
nearest non-member centre is e voxels away is taken ``(e - 1/2)`` voxels deep.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from ..grid import grid_error_estimate

__all__ = ["doubtful_gaps", "margins", "member_mask", "set_terms"]


def member_mask(hits: NDArray[np.uint8], n_cells: int, cells: NDArray[np.intp],
                ks: NDArray[np.intp], result: NDArray[np.int8], k: int) -> NDArray[np.bool_]:
    """The voxels taken as members of W_i(lambda_k), flat: hit by a sample or reached by
    inverse kinematics at their centre, and not refuted by it.

    Parameters
    ----------
    hits : ndarray of uint8
        The packed hits of lock angle k.
    n_cells : int
    cells, ks, result : ndarray, shape (m,)
        The set's (voxel, lock angle) pairs and their answers (1, 0, -1 untried).
    k : int
    """
    m = np.unpackbits(hits, count=n_cells).astype(bool)
    at = ks == k
    m[cells[at & (result == 1)]] = True
    m[cells[at & (result == 0)]] = False
    return m


def margins(member: NDArray[np.bool_], region: NDArray[np.intp], shape: tuple[int, ...],
            cell: float, pad: int) -> NDArray[np.float32]:
    """Depth of each voxel of ``region`` (flat indices) inside ``member``, in length units:
    ``(e - 1/2) * cell`` with e the distance in voxels to the nearest non-member centre
    (beyond the grid counts as outside), at least 0 (non-members get 0).

    Only the box of ``region`` grown by ``pad`` voxels is transformed, so depths beyond
    ``pad`` voxels are cut to ``pad``.
    """
    if region.size == 0:
        return np.zeros(0, np.float32)
    ijk = np.stack(np.unravel_index(region, shape), axis=1)
    lo = np.maximum(ijk.min(axis=0) - pad, 0)
    hi = np.minimum(ijk.max(axis=0) + pad + 1, shape)
    box = member.reshape(shape)[tuple(slice(a, b) for a, b in zip(lo, hi, strict=True))]
    edt = ndimage.distance_transform_edt(np.pad(box, 1, constant_values=False))[1:-1, 1:-1,
                                                                               1:-1]
    local = ijk - lo
    e = np.minimum(edt[local[:, 0], local[:, 1], local[:, 2]], pad)
    return (np.maximum(e - 0.5, 0.0) * cell).astype(np.float32)


def doubtful_gaps(lams: NDArray[np.float64], depth: list[NDArray[np.float32]],
                  alive: NDArray[np.bool_], speed: float, period: float | None
                  ) -> list[tuple[int, int, float, float, NDArray[np.bool_]]]:
    """The gaps between neighbouring lock angles that hold a doubtful voxel.

    Parameters
    ----------
    lams : ndarray, shape (K,)
        The lock angles sampled so far (any order).
    depth : list of ndarray, shape (m,)
        Per lock angle, the depth of each voxel of the region (:func:`margins`).
    alive : ndarray of bool, shape (m,)
        The region's voxels still counted in T_i.
    speed : float
        Largest end-effector speed per unit rate of the joint.
    period : float or None
        ``2 pi`` for a joint sampled over a whole turn (its last gap wraps to the first
        angle), else None.

    Returns
    -------
    list of (a, b, lambda_a, lambda_b, doubtful)
        The ends' indices into ``lams`` and their values; ``lambda_b - lambda_a`` is the gap
        (``lambda_b`` may exceed the range by the period on the wrapping gap); ``doubtful``
        flags the region's voxels less deep than ``speed * gap / 2`` at either end.

    Examples
    --------
    >>> deep = [np.array([0.5, 0.0], np.float32), np.array([0.5, 0.5], np.float32)]
    >>> [(a, b, d.tolist()) for a, b, _, _, d in doubtful_gaps(
    ...     np.array([0.0, 1.0]), deep, np.array([True, True]), 0.6, None)]
    [(0, 1, [False, True])]
    """
    order = np.argsort(lams)
    ends = [(order[j], order[j + 1], 0.0) for j in range(order.size - 1)]
    if period is not None and order.size > 1:
        ends.append((order[-1], order[0], period))
    out = []
    for a, b, wrap in ends:
        la, lb = float(lams[a]), float(lams[b]) + wrap
        d = speed * (lb - la) / 2
        doubt = alive & ((depth[a] < d) | (depth[b] < d))
        if doubt.any():
            out.append((int(a), int(b), la, lb, doubt))
    return out


def set_terms(counted: list[NDArray[np.bool_]], undecided: list[NDArray[np.bool_]],
              cell_measure: float) -> tuple[list[float], list[float]]:
    """Per reported set, its lock-sampling excess (its undecided voxels, counted only on
    the outer side) and its two-sided grid term
    (:func:`~ftdesign.ftw.grid.grid_error_estimate` of the set alone), in volume.

    Examples
    --------
    >>> m = np.zeros((4, 4, 4), bool); m[1:3, 1:3, 1:3] = True
    >>> u = np.zeros_like(m); u[1, 1, 1] = True
    >>> set_terms([m], [u], 1.0)
    ([1.0], [0.0])
    """
    excess = [float(u.sum()) * cell_measure for u in undecided]
    grid = [grid_error_estimate([c], cell_measure) for c in counted]
    return excess, grid
