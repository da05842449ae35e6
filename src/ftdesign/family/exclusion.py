"""How the failure-tolerant workspace shrinks when self-colliding configurations are banned.

With the symbols of ``docs/workspace.md`` (C the physical ranges, A the artificial limits,
W(A), W_i(lambda), T_i(A), FTW(A), R(A)) and F the set of configurations free of
self-collision (:mod:`ftdesign.family.collision`), a configuration in self-collision may
be banned

- *before* the failure: W(A) becomes f(A ∩ F), the tasks the healthy robot can do without
  touching itself;
- *after* the failure: W_i(lambda) becomes f({theta in C ∩ F : theta_i = lambda}), the
  motions the crippled robot may still make;
- *both*.

Each variant gives its own |W|, |FTW| and R; ``"none"`` is the same computation without
the ban, so the ratios compare like with like. Two routes:

- planar 3R (:func:`planar_exclusion`): on the grid of :func:`ftdesign.ftw.planar.planar_ftw`.
  A point is in W(A) when one of the sampled configurations of its self-motion
  (:func:`ftdesign.sweep.manifold.configurations_from_samples`, ``samples`` per turn, both
  elbow branches) lies in A (and in F): an inner estimate, exact up to the self-motion
  sampling. With joint ``i`` locked at ``lambda`` the other two joints have at most two
  solutions in closed form, so W_i(lambda) is decided exactly at the grid points (up to
  the lookup of F, see :meth:`ftdesign.family.collision.CollisionMap.free`); T_i(A) is
  the intersection over ``lock_samples`` lock angles (an outer estimate in lambda).
- any chain (:func:`sampled_exclusion`, used for planar 4R, positioning and spatial arms):
  scrambled Sobol configurations of A, and of C with the locked joint at each sampled
  lock angle, mark the grid cells their end effector hits; each marked set is closed
  morphologically (one cell) to fill sampling holes, then intersected. A marked set is an
  inner estimate of a set and its closing adds at most a cell along concave boundaries, so
  the areas carry an error of about the boundary cells; the banned and the unbanned
  variants use the same samples, so their ratio is the informative number.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..ftw.grid import WorkspaceGrid
from ..ftw.planar import lock_angles
from ..kinematics import DHRobot, forward_kinematics
from ..probabilities import normalized_weights
from ..sweep.manifold import configurations_from_samples, manifold_samples
from .geometry import joint_box

__all__ = ["MODES", "ExclusionEffect", "planar_exclusion", "sampled_exclusion"]

#: The variants: no ban, ban before the failure, after it, and both.
MODES = ("none", "before", "after", "both")

#: Grid points (planar) or configurations (sampled) handled at once.
CHUNK = 4096

FreeTest = Callable[[NDArray[np.float64]], NDArray[np.bool_]]


@dataclass(frozen=True)
class ExclusionEffect:
    """|W|, |FTW| and R with and without the ban on self-collision.

    Attributes
    ----------
    pre_failure_area, ftw_area, expected_tolerant_area : dict of str to float
        One value per mode of :data:`MODES`.
    cell_measure : float
        Area (volume) of one grid cell: the resolution of every value.
    method : str
    """

    pre_failure_area: dict[str, float]
    ftw_area: dict[str, float]
    expected_tolerant_area: dict[str, float]
    cell_measure: float
    method: str
    settings: dict[str, Any] = field(default_factory=dict)

    def kept(self, quantity: str, mode: str) -> float:
        """Share of ``quantity`` (``"ftw_area"``, ...) kept under ``mode``: its value
        divided by the value without the ban (1 when both are zero)."""
        values = getattr(self, quantity)
        ref = values["none"]
        return 1.0 if ref <= 0 else float(values[mode] / ref)

    def to_dict(self) -> dict[str, Any]:
        doc: dict[str, Any] = {"method": self.method, "cell_measure": self.cell_measure}
        for mode in MODES:
            doc[mode] = {
                "pre_failure_area": self.pre_failure_area[mode],
                "ftw_area": self.ftw_area[mode],
                "expected_tolerant_area": self.expected_tolerant_area[mode],
            }
        doc["ftw_kept"] = {m: self.kept("ftw_area", m) for m in MODES[1:]}
        doc["expected_tolerant_kept"] = {m: self.kept("expected_tolerant_area", m)
                                         for m in MODES[1:]}
        doc["settings"] = dict(self.settings)
        return doc


def _inside(q: NDArray[np.float64], box: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Angles inside their ranges (wrapped from the lower end), per joint."""
    width = box[:, 1] - box[:, 0]
    return np.mod(q - box[:, 0], 2 * np.pi) <= width + 1e-12


def _effect(W: dict[bool, NDArray[np.bool_]], T: dict[bool, NDArray[np.bool_]],
            weights: NDArray[np.float64], cm: float, method: str,
            settings: dict[str, Any]) -> ExclusionEffect:
    """Areas of every mode from W[banned] (k,) and T[banned] (n, k)."""
    pre, ftw, exp = {}, {}, {}
    for mode, (wb, tb) in zip(MODES, [(False, False), (True, False), (False, True),
                                      (True, True)], strict=True):
        Wm, Tm = W[wb], T[tb]
        pre[mode] = float(Wm.sum()) * cm
        ftw[mode] = float((Wm & Tm.all(axis=0)).sum()) * cm
        exp[mode] = float(weights @ (Tm & Wm).sum(axis=1)) * cm
    return ExclusionEffect(pre, ftw, exp, cm, method, settings)


def _two_joint_solutions(lengths: NDArray[np.float64], lock: int, lam: NDArray[np.float64],
                         pts: NDArray[np.float64]) -> tuple[NDArray[np.float64],
                                                            NDArray[np.bool_]]:
    """Configurations of a planar 3R with joint ``lock`` at ``lam`` reaching ``pts``.

    The two free joints a < b form a 2R chain of rigid vectors ``u`` (joint a to joint b,
    in the frame of link a) and ``v`` (joint b to the end effector, in the frame of link
    b): ``x - P = R(alpha) u + R(alpha + beta) v``.

    Parameters
    ----------
    lam : ndarray, shape (m,)
    pts : ndarray, shape (k, 2)

    Returns
    -------
    q : ndarray, shape (m, k, 2, 3)
        Relative joint angles of both solutions (zeros where invalid).
    valid : ndarray of bool, shape (m, k, 2)
    """
    l0, l1, l2 = lengths
    lam = np.asarray(lam, float)[:, None]
    e = np.stack([np.cos(lam), np.sin(lam)], -1)  # (m, 1, 2)
    one = np.broadcast_to(np.array([1.0, 0.0]), e.shape)
    zero = np.zeros_like(e)
    if lock == 0:
        P, phi, u, v = l0 * e, lam, l1 * one, l2 * one
    elif lock == 1:
        P, phi, u, v = zero, np.zeros_like(lam), l0 * one + l1 * e, l2 * one
    else:
        P, phi, u, v = zero, np.zeros_like(lam), l0 * one, l1 * one + l2 * e
    d = pts[None] - P  # (m, k, 2)
    nu, nv = np.hypot(u[..., 0], u[..., 1]), np.hypot(v[..., 0], v[..., 1])
    rho2 = d[..., 0] ** 2 + d[..., 1] ** 2
    denom = 2 * nu * nv
    with np.errstate(divide="ignore", invalid="ignore"):
        c = (rho2 - nu**2 - nv**2) / denom
    scale = (l0 + l1 + l2) ** 2
    ok = (denom > 1e-12 * scale) & (np.abs(c) <= 1.0 + 1e-12)
    acos = np.arccos(np.clip(np.where(ok, c, 0.0), -1.0, 1.0))
    ang_u = np.arctan2(u[..., 1], u[..., 0])
    ang_v = np.arctan2(v[..., 1], v[..., 0])
    ang_d = np.arctan2(d[..., 1], d[..., 0])
    q = np.zeros((*d.shape[:2], 2, 3))
    for s, sign in enumerate((1.0, -1.0)):
        beta = ang_u - ang_v + sign * acos
        w = u + np.stack([np.cos(beta) * v[..., 0] - np.sin(beta) * v[..., 1],
                          np.sin(beta) * v[..., 0] + np.cos(beta) * v[..., 1]], -1)
        alpha = ang_d - np.arctan2(w[..., 1], w[..., 0])
        if lock == 0:
            q[:, :, s] = np.stack(np.broadcast_arrays(lam, alpha - phi, beta), -1)
        elif lock == 1:
            q[:, :, s] = np.stack(np.broadcast_arrays(alpha, lam, beta - lam), -1)
        else:
            q[:, :, s] = np.stack(np.broadcast_arrays(alpha, beta, lam), -1)
    valid = np.broadcast_to(ok[..., None], q.shape[:3])
    return q, valid


def planar_exclusion(
    lengths: ArrayLike,
    artificial_limits: ArrayLike,
    free: FreeTest,
    joint_limits: ArrayLike | None = None,
    weights: ArrayLike | None = None,
    *,
    resolution: int = 96,
    lock_samples: int = 60,
    samples: int = 180,
) -> ExclusionEffect:
    """|W|, |FTW| and R of a planar 3R arm with and without banning self-collision.

    Parameters
    ----------
    lengths : array_like, shape (3,)
    artificial_limits : array_like, shape (3, 2)
        A, radians (finite, inside C).
    free : callable
        ``free(q)`` for configurations of shape ``(..., 3)`` (relative angles, rad):
        True where free of self-collision.
    joint_limits : array_like, shape (3, 2), optional
        C, radians (default unlimited).
    weights : array_like, shape (3,), optional
    resolution : int
        Cells along each axis of the square ``[-sum l, sum l]^2`` (as in
        :func:`ftdesign.ftw.planar.planar_ftw`).
    lock_samples : int
        Lock angles per joint.
    samples : int
        Self-motion samples per turn for W(A).

    Returns
    -------
    ExclusionEffect

    Examples
    --------
    Nothing is banned, so every mode agrees:

    >>> A = np.radians([[-60, 60], [-90, 90], [-90, 90]])
    >>> e = planar_exclusion([1, 1, 1], A, lambda q: np.ones(q.shape[:-1], bool),
    ...                      resolution=24, lock_samples=8, samples=36)
    >>> len(set(e.ftw_area.values())), e.ftw_area["none"] > 0
    (1, True)
    """
    L = np.asarray(lengths, dtype=float).reshape(-1)
    if L.size != 3:
        raise ValueError(f"planar_exclusion needs a planar 3R arm, got {L.size} links")
    A = np.asarray(artificial_limits, dtype=float).reshape(3, 2)
    C = joint_box(None if joint_limits is None else np.asarray(joint_limits, float), 3)
    w = normalized_weights(np.ones(3) if weights is None else weights, 3)
    grid = WorkspaceGrid.covering_disc(float(L.sum()), int(resolution))
    pts = grid.centers().reshape(-1, 2)
    pts = pts[np.hypot(pts[:, 0], pts[:, 1]) <= L.sum() * (1 + 1e-12)]
    k = len(pts)
    ms = manifold_samples(L, int(samples), mirror=False)
    a = ms.first
    # samples whose fixed parameters (joints a+2.., 0-based) leave A never reach W(A)
    useful = np.flatnonzero(np.all(_inside(ms.params, A[a + 2:]), axis=1)) \
        if ms.params.shape[1] else np.arange(len(ms))
    J = int(useful.size)
    W = {False: np.zeros(k, bool), True: np.zeros(k, bool)}
    chunk = max(1, (1 << 18) // max(J, 1))
    for s in range(0, k, chunk):
        p = pts[s:s + chunk]
        if J == 0:
            continue
        q = configurations_from_samples(ms, p[:, None, None, :], useful[None, :, None],
                                        np.arange(2)[None, None, :])
        ok = np.all(np.isfinite(q), axis=-1)
        inA = ok & np.all(_inside(np.where(ok[..., None], q, 0.0), A), axis=-1)
        fr = np.zeros_like(inA)
        fr[inA] = free(q[inA])
        W[False][s:s + chunk] = inA.reshape(len(p), -1).any(axis=1)
        W[True][s:s + chunk] = fr.reshape(len(p), -1).any(axis=1)
    T = {False: np.ones((3, k), bool), True: np.ones((3, k), bool)}
    lam_chunk = max(1, CHUNK * 16 // max(k, 1))
    for i in range(3):
        lams = lock_angles(A[i, 0], A[i, 1], int(lock_samples))
        for a in range(0, lams.size, lam_chunk):
            q, valid = _two_joint_solutions(L, i, lams[a:a + lam_chunk], pts)
            inC = valid & np.all(_inside(q, C), axis=-1)
            fr = np.zeros_like(inC)
            fr[inC] = free(q[inC])
            T[False][i] &= inC.any(axis=-1).all(axis=0)
            T[True][i] &= fr.any(axis=-1).all(axis=0)
    method = (f"planar 3R: W(A) from {len(ms)} self-motion samples x 2 branches per point, "
              f"W_i(lambda) in closed form at {lock_samples} lock angles per joint, on a "
              f"{resolution}x{resolution} grid")
    settings = {"resolution": int(resolution), "lock_samples": int(lock_samples),
                "samples": int(samples)}
    return _effect(W, T, w, grid.cell_measure, method, settings)


def _close(mask: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Morphological closing with the face-neighbour element (fills one-cell holes)."""
    from scipy.ndimage import binary_closing, generate_binary_structure

    if not mask.any():
        return mask
    padded = np.pad(mask, 1)
    out = binary_closing(padded, generate_binary_structure(mask.ndim, 1))
    return out[tuple(slice(1, -1) for _ in range(mask.ndim))] | mask


def sampled_exclusion(
    robot: DHRobot,
    artificial_limits: ArrayLike,
    free: FreeTest,
    joint_limits: ArrayLike | None = None,
    weights: ArrayLike | None = None,
    *,
    dim: int = 3,
    resolution: int = 24,
    lock_samples: int = 8,
    samples: int = 1 << 14,
    seed: int = 0,
) -> ExclusionEffect:
    """|W|, |FTW| and R of any chain with and without banning self-collision, by marking
    the cells hit by sampled configurations (module docstring).

    Parameters
    ----------
    robot : DHRobot
    artificial_limits : array_like, shape (n, 2)
        A, radians (finite).
    free : callable
        ``free(q)`` for ``q`` of shape ``(m, n)``.
    joint_limits : array_like, shape (n, 2), optional
    weights : array_like, shape (n,), optional
    dim : {2, 3}
        2 for a planar arm (x, y), 3 for the position of a spatial one.
    resolution : int
        Cells along the longest edge of the box of the sampled end-effector points.
    lock_samples : int
        Lock angles per joint.
    samples : int
        Sobol configurations for W(A) and for each W_i(lambda).
    seed : int

    Returns
    -------
    ExclusionEffect
    """
    from scipy.stats import qmc

    n = robot.n
    A = np.asarray(artificial_limits, dtype=float).reshape(n, 2)
    C = joint_box(None if joint_limits is None else np.asarray(joint_limits, float), n)
    w = normalized_weights(np.ones(n) if weights is None else weights, n)
    m = int(np.ceil(np.log2(max(int(samples), 2))))
    u = qmc.Sobol(n, scramble=True, seed=int(seed)).random_base2(m)

    def positions(q):
        return np.concatenate([forward_kinematics(robot, q[s:s + CHUNK])[:, :dim, 3]
                               for s in range(0, len(q), CHUNK)])

    qC = C[:, 0] + u * (C[:, 1] - C[:, 0])
    reach = positions(qC)
    lo, hi = reach.min(axis=0), reach.max(axis=0)
    span = float((hi - lo).max()) or 1.0
    pad = span / int(resolution)
    grid = WorkspaceGrid.covering_box(lo - pad, hi + pad, int(resolution))

    def marks(q):
        idx, inside = grid.index_of(positions(q))
        fr = free(q)
        out = {}
        for banned in (False, True):
            keep = inside & fr if banned else inside
            mask = np.zeros(grid.shape, bool)
            mask[tuple(idx[keep].T)] = True
            out[banned] = _close(mask)
        return out

    qA = A[:, 0] + u * (A[:, 1] - A[:, 0])
    W = {b: m.reshape(-1) for b, m in marks(qA).items()}
    T = {False: np.ones((n, grid.n_cells), bool), True: np.ones((n, grid.n_cells), bool)}
    for i in range(n):
        for lam in lock_angles(A[i, 0], A[i, 1], int(lock_samples)):
            q = qC.copy()
            q[:, i] = lam
            mk = marks(q)
            for b in (False, True):
                T[b][i] &= mk[b].reshape(-1)
    method = (f"marking: {len(u)} Sobol configurations for W(A) and for each of "
              f"{lock_samples} lock angles per joint, cells of edge {grid.cell_size:.3g} "
              f"(closed by one cell)")
    settings = {"resolution": int(resolution), "lock_samples": int(lock_samples),
                "samples": int(len(u)), "seed": int(seed)}
    return _effect(W, T, w, grid.cell_measure, method, settings)
