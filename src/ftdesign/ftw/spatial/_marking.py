"""Forward-kinematics sampling of W(A) and W_i(lambda) on a voxel grid (private).

A set is sampled as a product: the joints ``[0, s)`` give rigid motions ``(R, t)`` (the
*proximal* motions) and the joints ``[s, n)`` give a cloud of end-effector points with the
proximal joints at zero (the *distal* cloud, thinned to one point per cell of edge
``DEDUPE_FRACTION`` voxels). Every motion is applied to every cloud point, so ``M_p``
motions and ``M_d`` cloud points mark ``M_p * M_d`` points for the cost of a 3x3 product
each. The locked joint, at its lock angle, sits in whichever part holds it; the other part
is shared by all lock angles. Joint samples are scrambled Sobol points inside the bounds,
seeded, the same for every lock angle.

Each marked voxel remembers one sample that hit it (its *witness*). After a set is marked,
its voxels fall in three classes: *sure in* (the voxel and its 26 neighbours were hit),
*sure out* (neither the voxel nor a neighbour was hit) and *uncertain* (the rest). The
uncertain voxels that can still matter keep up to ``STARTS`` witnesses (their own and
their neighbours') as inverse-kinematics starts; :mod:`._spatial_ik` decides them later.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.stats import qmc

from ..._compiled import resolve_backend
from ..result import WorkspaceGrid
from ._kinematics import ScrewChain

__all__ = [
    "DEDUPE_FRACTION",
    "STARTS",
    "STARTS_UNHIT",
    "SetPlan",
    "UnitResult",
    "choose_split",
    "mark_unit",
    "neighbour_offsets",
]

#: Edge of the cells that thin the distal cloud, in voxel edges.
DEDUPE_FRACTION = 0.5

#: Inverse-kinematics starts kept per uncertain voxel (stored in half precision: a start
#: only has to be near a solution).
STARTS = 4

#: Of which the first this many are tried for a voxel that was not hit itself (its centre is
#: then usually outside, and more starts rarely change the answer).
STARTS_UNHIT = 2

#: Points transformed and marked per block (small blocks stay in the CPU cache).
BLOCK_POINTS = 1 << 16

#: At most this many proximal motions are stored (bounds memory: about 150 bytes each).
MAX_PROXIMAL = 1 << 20

_CUBE = np.ones((3, 3, 3), bool)


def neighbour_offsets() -> NDArray[np.intp]:
    """The voxel itself and its 26 neighbours, nearest first, shape (27, 3)."""
    o = np.array([(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)])
    order = np.lexsort((o[:, 2], o[:, 1], o[:, 0], np.abs(o).sum(axis=1)))
    return o[order]


@dataclass(frozen=True, eq=False)
class SetPlan:
    """How one family of sets is sampled: W(A) (``locked = -1``) or W_i(lambda).

    Attributes
    ----------
    locked : int
        The locked joint i, or -1 for the pre-failure workspace W(A).
    lock_values : ndarray, shape (K,)
        Lock angles (one dummy value for W(A)).
    split : int
        Joints ``[0, split)`` are proximal, ``[split, n)`` distal.
    bounds : ndarray, shape (n, 2)
        Sampling bounds of the free joints (finite).
    points : int
        Target number of marked points per lock angle.
    distal_samples : int
        Joint samples of the distal cloud before thinning.
    seed : int
    """

    locked: int
    lock_values: NDArray[np.float64]
    split: int
    bounds: NDArray[np.float64]
    points: int
    distal_samples: int
    seed: int


@dataclass(frozen=True, eq=False)
class UnitResult:
    """What marking some lock angles of one set family returns (all flat over the grid).

    Attributes
    ----------
    locked : int
    k : ndarray of int
        Indices (into the plan's lock values) this unit marked.
    sure, candidate : ndarray of bool, shape (n_cells,)
        AND over the unit's lock angles of "sure in" and of "not sure out".
    candidate_even : ndarray of bool, shape (n_cells,)
        AND of "not sure out" over the unit's lock angles of even index.
    hit_all, hit_even : ndarray of bool, shape (n_cells,)
        AND of the raw hits over all the unit's lock angles / over those of even index.
    pair_cell, pair_k : ndarray of int
        Uncertain (voxel, lock angle) pairs among the unit's candidates (of even index:
        among ``candidate_even``).
    pair_hit : ndarray of bool
        Whether the pair's voxel was hit at that lock angle.
    pair_starts : ndarray of float16, shape (m, STARTS, n)
        Their inverse-kinematics starts (full configurations, lock angle included; NaN
        rows where fewer witnesses exist).
    hits : ndarray of uint8, shape (len(k), ceil(n_cells / 8))
        The raw hits of each lock angle, bit-packed (``np.packbits``): what the margins of
        the adaptive lock sampling are measured on.
    stats : dict
        ``points`` marked, ``outside`` (points beyond the grid box, dropped),
        ``distal`` (cloud sizes), ``proximal`` (motions used).
    """

    locked: int
    k: NDArray[np.intp]
    sure: NDArray[np.bool_]
    candidate: NDArray[np.bool_]
    candidate_even: NDArray[np.bool_]
    hit_all: NDArray[np.bool_]
    hit_even: NDArray[np.bool_]
    pair_cell: NDArray[np.intp]
    pair_k: NDArray[np.intp]
    pair_hit: NDArray[np.bool_]
    pair_starts: NDArray[np.float16]
    hits: NDArray[np.uint8]
    stats: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class _Pairs:
    cell: NDArray[np.intp]
    k: NDArray[np.intp]
    hit: NDArray[np.bool_]
    starts: NDArray[np.float16]

    def keep(self, cand: NDArray[np.bool_]) -> _Pairs:
        m = cand[self.cell]
        return _Pairs(self.cell[m], self.k[m], self.hit[m], self.starts[m])


def _sobol(d: int, count: int, seed: int, stream: int, bounds: NDArray[np.float64]
           ) -> NDArray[np.float64]:
    """``count`` scrambled Sobol points in the box ``bounds (d, 2)`` (one point if d = 0)."""
    if d == 0:
        return np.zeros((1, 0))
    rng = np.random.default_rng(np.random.SeedSequence([seed, stream]))
    m = max(0, int(np.ceil(np.log2(max(count, 1)))))
    u = qmc.Sobol(d, scramble=True, seed=rng).random_base2(m)[:count]
    return bounds[:, 0] + u * (bounds[:, 1] - bounds[:, 0])


def _with_lock(q: NDArray[np.float64], cols: list[int], locked_col: int | None,
               value: float) -> NDArray[np.float64]:
    """Configurations of the joints ``cols`` from free samples ``q``, lock inserted."""
    out = np.empty((q.shape[0], len(cols)))
    free = [c for c in range(len(cols)) if c != locked_col]
    out[:, free] = q
    if locked_col is not None:
        out[:, locked_col] = value
    return out


def _thin(x: NDArray[np.float64], cell: float) -> NDArray[np.intp]:
    """Indices of the first point in each cell of edge ``cell`` (sorted by cell)."""
    key = np.floor(x / cell).astype(np.int64)
    key -= key.min(axis=0)
    span = key.max(axis=0) + 1
    flat = (key[:, 0] * span[1] + key[:, 1]) * span[2] + key[:, 2]
    _, first = np.unique(flat, return_index=True)
    return np.sort(first)


class _Marker:
    """Marks products of motions and cloud points on the grid (flat hit mask + witnesses)."""

    def __init__(self, grid: WorkspaceGrid):
        self.grid = grid
        self.origin = np.asarray(grid.origin)
        self.inv = 1.0 / grid.cell_size
        self.shape = np.asarray(grid.shape)

    def mark(self, R: NDArray[np.float64], t: NDArray[np.float64], X: NDArray[np.float64]
             ) -> tuple[NDArray[np.bool_], NDArray[np.int64], int]:
        nx, ny, nz = (int(v) for v in self.shape)
        shift = (t - self.origin) * self.inv  # (k, 3)
        Rs = R * self.inv
        if resolve_backend("auto", batch=R.shape[0] * X.shape[0]) == "numba":
            from ..._compiled.screw import screw_mark

            return screw_mark(Rs, shift, X, (nx, ny, nz))
        hit = np.zeros(nx * ny * nz, bool)
        wit = np.full(nx * ny * nz, -1, np.int64)
        m = X.shape[0]
        XT = np.ascontiguousarray(X.T)
        dblock = min(m, BLOCK_POINTS)
        pblock = max(1, BLOCK_POINTS // dblock)
        outside = 0
        for a in range(0, R.shape[0], pblock):
            for b in range(0, m, dblock):
                P = Rs[a:a + pblock] @ XT[:, b:b + dblock]  # (kp, 3, kd)
                P += shift[a:a + pblock, :, None]
                idx = np.floor(P, out=P).astype(np.intp)
                ok = ((idx >= 0) & (idx < self.shape[None, :, None])).all(axis=1)
                flat = (idx[:, 0] * ny + idx[:, 1]) * nz + idx[:, 2]
                code = (np.arange(a, a + idx.shape[0])[:, None] * m
                        + np.arange(b, b + idx.shape[2])[None, :])
                if not ok.all():
                    outside += int(ok.size - ok.sum())
                    flat, code = flat[ok], code[ok]
                hit[flat] = True
                wit[flat] = code
        return hit, wit, outside


def _starts(wit3: NDArray[np.int64], cells: NDArray[np.intp], shape: tuple[int, ...],
            q_prox: NDArray[np.float64], q_dist: NDArray[np.float64]) -> NDArray[np.float16]:
    """Up to STARTS witness configurations for each flat cell index, nearest first (up to
    STARTS_UNHIT for a cell that was not hit itself)."""
    m = cells.size
    n = q_prox.shape[1] + q_dist.shape[1]
    out = np.full((m, STARTS, n), np.nan, np.float16)
    if m == 0:
        return out
    padded = np.pad(wit3, 1, constant_values=-1)
    ijk = np.stack(np.unravel_index(cells, shape), axis=1) + 1
    offs = neighbour_offsets()
    codes = np.stack([padded[ijk[:, 0] + o[0], ijk[:, 1] + o[1], ijk[:, 2] + o[2]]
                      for o in offs], axis=1)  # (m, 27)
    valid = codes >= 0
    order = np.argsort(~valid, axis=1, kind="stable")[:, :STARTS]
    chosen = np.take_along_axis(codes, order, axis=1)
    nd = q_dist.shape[0]
    chosen[(codes[:, 0] < 0)[:, None] & (np.arange(STARTS) >= STARTS_UNHIT)[None, :]] = -1
    for s in range(STARTS):
        c = chosen[:, s]
        ok = c >= 0
        p_idx, d_idx = np.divmod(c[ok], nd)
        out[ok, s] = np.concatenate([q_prox[p_idx], q_dist[d_idx]], axis=1)
    return out


class _Parts:
    """The proximal motions and distal clouds of one plan (shared by its lock angles)."""

    def __init__(self, sc: ScrewChain, grid: WorkspaceGrid, plan: SetPlan):
        n = sc.n
        s = plan.split
        self.sc, self.plan = sc, plan
        self.prox_cols = list(range(s))
        self.dist_cols = list(range(s, n))
        self.p_lock = plan.locked if 0 <= plan.locked < s else None
        self.d_lock = plan.locked - s if plan.locked >= s else None
        self.p_free = [c for c in self.prox_cols if c != plan.locked]
        d_free = [c for c in self.dist_cols if c != plan.locked]
        self.cell = DEDUPE_FRACTION * grid.cell_size
        self.q_dist_free = _sobol(len(d_free), plan.distal_samples if d_free else 1,
                                  plan.seed, 2 * (plan.locked + 1), plan.bounds[d_free])
        self._fixed_dist = None if self.d_lock is not None else self._distal(0.0)
        self._q_prox_free = np.zeros((0, len(self.p_free)))
        self._fixed_motions: tuple[NDArray, NDArray] | None = None

    def _distal(self, value: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        q = _with_lock(self.q_dist_free, self.dist_cols, self.d_lock, value)
        if not self.dist_cols:
            return self.sc.tip[None, :].copy(), q
        x = self.sc.positions(q, joints=self.dist_cols)
        keep = _thin(x, self.cell)
        return x[keep], q[keep]

    def distal(self, value: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Distal cloud points ``(m, 3)`` and their joint values ``(m, n - split)``."""
        return self._fixed_dist if self._fixed_dist is not None else self._distal(value)

    def proximal(self, value: float, cloud_size: int) -> tuple[NDArray, NDArray, NDArray]:
        """Motions ``R (k, 3, 3)``, ``t (k, 3)`` and joint values ``(k, split)`` enough to
        mark about ``plan.points`` points with a cloud of ``cloud_size`` points."""
        plan = self.plan
        if not self.prox_cols:
            return np.eye(3)[None], np.zeros((1, 3)), np.zeros((1, 0))
        k = 1 if not self.p_free else int(min(MAX_PROXIMAL,
                                              max(1, -(-plan.points // cloud_size))))
        if self._q_prox_free.shape[0] < k:  # Sobol prefixes: a longer run extends a shorter
            self._q_prox_free = _sobol(len(self.p_free), k, plan.seed,
                                       2 * (plan.locked + 1) + 1, plan.bounds[self.p_free])
            self._fixed_motions = None
        q = _with_lock(self._q_prox_free[:k], self.prox_cols, self.p_lock, value)
        if self.p_lock is None:
            if self._fixed_motions is None or self._fixed_motions[0].shape[0] < k:
                self._fixed_motions = self.sc.motions(
                    _with_lock(self._q_prox_free, self.prox_cols, None, value), self.prox_cols)
            R, t = self._fixed_motions
            return R[:k], t[:k], q
        R, t = self.sc.motions(q, self.prox_cols)
        return R, t, q


def choose_split(sc: ScrewChain, grid: WorkspaceGrid, plan: SetPlan,
                 moving: NDArray[np.bool_]) -> int:
    """The split of ``plan`` (whose own ``split`` is ignored): the distal part is the
    shortest tail holding one moving joint besides the locked one, lengthened while its
    cloud is too small for ``MAX_PROXIMAL`` motions to mark ``plan.points`` points.

    A short tail keeps the distal cloud small and compact, so the many proximal motions
    spread it like independent samples of the whole chain (a large cloud moved by few
    motions leaves gaps along the boundary of the union).
    """
    n = sc.n
    start = 0
    for s in range(n - 1, -1, -1):
        if moving[s] and s != plan.locked:
            start = s
            break
    for s in range(start, -1, -1):
        trial = SetPlan(plan.locked, plan.lock_values, s, plan.bounds, plan.points,
                        plan.distal_samples, plan.seed)
        size = _Parts(sc, grid, trial).distal(float(plan.lock_values[0]))[0].shape[0]
        if size * MAX_PROXIMAL >= plan.points:
            return s
    return 0


def mark_unit(sc: ScrewChain, grid: WorkspaceGrid, plan: SetPlan,
              k_indices: NDArray[np.intp]) -> UnitResult:
    """Mark the sets of ``plan`` at the lock angles ``k_indices`` and classify the voxels.

    Parameters
    ----------
    sc : ScrewChain
    grid : WorkspaceGrid
    plan : SetPlan
    k_indices : ndarray of int
        Indices into ``plan.lock_values``.

    Returns
    -------
    UnitResult
    """
    n = sc.n
    shape = grid.shape
    marker = _Marker(grid)
    parts = _Parts(sc, grid, plan)
    n_cells = grid.n_cells
    sure = np.ones(n_cells, bool)
    cand = np.ones(n_cells, bool)
    cand_even = np.ones(n_cells, bool)
    hit_all = np.ones(n_cells, bool)
    hit_even = np.ones(n_cells, bool)
    pairs: list[_Pairs] = []
    packed = []
    stats: dict[str, Any] = {"points": 0, "outside": 0, "distal": [], "proximal": []}
    for k in np.asarray(k_indices, np.intp):
        value = float(plan.lock_values[k])
        X, q_dist = parts.distal(value)
        R, t, q_prox = parts.proximal(value, X.shape[0])
        hit, wit, outside = marker.mark(R, t, X)
        stats["points"] += int(R.shape[0] * X.shape[0])
        stats["outside"] += outside
        stats["distal"].append(int(X.shape[0]))
        stats["proximal"].append(int(R.shape[0]))
        packed.append(np.packbits(hit))
        hit3 = hit.reshape(shape)
        dil = ndimage.binary_dilation(hit3, _CUBE).reshape(-1)
        ero = ndimage.binary_erosion(hit3, _CUBE, border_value=0).reshape(-1)
        sure &= ero
        cand &= dil
        hit_all &= hit
        if k % 2 == 0:
            hit_even &= hit
            cand_even &= dil
        # a pair can matter for T_i (voxel still a candidate) or, at an even lock angle,
        # for T_i sampled on the even lock angles only (the lock-sampling error term)
        band = np.flatnonzero((cand if k % 2 else cand_even) & ~ero)
        pairs = [pr.keep(cand_even) for pr in pairs]
        pairs.append(_Pairs(band, np.full(band.size, k, np.intp), hit[band],
                            _starts(wit.reshape(shape), band, shape, q_prox, q_dist)))
    pairs = [pr.keep(cand_even) for pr in pairs]
    if not pairs:
        pairs = [_Pairs(np.zeros(0, np.intp), np.zeros(0, np.intp), np.zeros(0, bool),
                        np.zeros((0, STARTS, n), np.float16))]
    return UnitResult(plan.locked, np.asarray(k_indices, np.intp), sure, cand, cand_even,
                      hit_all, hit_even, np.concatenate([pr.cell for pr in pairs]),
                      np.concatenate([pr.k for pr in pairs]),
                      np.concatenate([pr.hit for pr in pairs]),
                      np.concatenate([pr.starts for pr in pairs]),
                      np.stack(packed) if packed else np.zeros((0, (n_cells + 7) // 8),
                                                               np.uint8), stats)
