"""Guaranteed task points of a spatial arm: in FTW(A) at every lock angle, not only sampled.

A point x is *guaranteed* when it lies in W(A) (reached with every joint inside A) and, for
every joint i, in W_i(lambda) for every lambda in A_i (joint i locked there, the others
inside C). "Every lambda" is a continuum, so the lock angles are sampled and the gaps
between them are covered by margins: between neighbouring samples lambda_a < lambda_b the
end effector moves at most ``speed_i (lambda_b - lambda_a) / 2`` to reach any angle of the
gap from the nearer end, so x lies in W_i(lambda) throughout the gap when its margin (its
distance to the boundary of the reachable set) at both ends is larger than that. A gap
that fails is bisected until it holds or the gap is ``2^-levels`` of the first one; a
point is guaranteed only when every gap holds.

The margin at a sample is estimated by probing: the points ``x + r u`` for ``DIRECTIONS``
unit vectors u and the radii ``r_max 2^-j`` (j = 0 .. ``RADII - 1``, ``r_max`` at least
``MARGIN_SCALE`` of the arm's size), each from the witness configuration that reached x;
the margin is the largest radius at which every probe is reached (0 if none). A probe that
is reachable but missed only lowers the margin, so the estimate errs towards refusing a
guarantee; a true boundary between the probe directions can make it too large, which is
why it is an estimate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...kinematics.chain import KinematicChain
from ...tolerances import TASK_RTOL
from ._arm import (
    DEFAULT_LOCK_SAMPLES,
    SpatialArm,
    check_spatial_arm,
    joint_speeds,
    lock_values,
    moving_joints,
)
from ._ik import solve
from ._pointwise import ESCALATION_POOL_FACTOR, _Pool, _reach, point_memberships

__all__ = ["DIRECTIONS", "PointGuarantee", "box_lattice", "guarantee_points"]

def box_lattice(box: tuple[float, ...] | list[float], points_per_edge: int
                ) -> tuple[NDArray[np.float64], list[float]]:
    """The points at which a required box is decided (``--require-box``): the
    ``k x k x k`` lattice of ``(x0, x1, y0, y1, z0, z1)``, corners included, and its spacing.

    Parameters
    ----------
    box : sequence of 6 float
        ``x0, x1, y0, y1, z0, z1``, metres, each ``lo <= hi``.
    points_per_edge : int
        ``k``, at least 2.

    Returns
    -------
    points : ndarray, shape (k**3, 3)
    spacing : list of 3 float
        The lattice spacing along x, y and z, metres.

    Examples
    --------
    >>> pts, spacing = box_lattice((0, 1, 0, 2, 0, 4), 3)
    >>> pts.shape, spacing
    ((27, 3), [0.5, 1.0, 2.0])
    """
    b = [float(v) for v in box]
    k = int(points_per_edge)
    if len(b) != 6 or k < 2 or not all(np.isfinite(b)) or any(b[2 * a] > b[2 * a + 1]
                                                               for a in range(3)):
        raise ValueError(f"a box is x0 x1 y0 y1 z0 z1 (finite, each lo <= hi) with at least "
                         f"2 points per edge, got {b} and {points_per_edge}")
    axes = [np.linspace(b[2 * a], b[2 * a + 1], k) for a in range(3)]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return pts, [(b[2 * a + 1] - b[2 * a]) / (k - 1) for a in range(3)]


#: Probe directions: the 6 axes and the 8 cube diagonals.
DIRECTIONS = np.concatenate([np.eye(3), -np.eye(3),
                             np.array([(a, b, c) for a in (-1, 1) for b in (-1, 1)
                                       for c in (-1, 1)]) / np.sqrt(3)])

#: Probe radii per sample: r_max, r_max / 2, ..., r_max / 2^(RADII - 1).
RADII = 6

#: r_max of joint i is the larger of speed_i * (first gap) / 2 (what the guarantee needs)
#: and this fraction of the arm's size (so that the reported margins say something even
#: for a narrow A_i); a margin equal to r_max means "at least r_max".
MARGIN_SCALE = 0.05


@dataclass(frozen=True, eq=False)
class PointGuarantee:
    """Which points are guaranteed, with their smallest margins.

    Attributes
    ----------
    points : ndarray, shape (k, 3)
    in_pre_failure : ndarray of bool, shape (k,)
    guaranteed : ndarray of bool, shape (k,)
    margin : ndarray, shape (k,)
        The smallest estimated margin over every joint and sampled lock angle (0 where a
        sample was not reached or a probe failed at every radius).
    failed_joint : ndarray of int, shape (k,)
        The first joint (0-based) whose lock range the point is not guaranteed for; -1 when
        guaranteed, ``n`` when the point is outside W(A).
    lock_angles : tuple of int
        The most lock angles any point needed per joint (after bisection).
    min_gap : tuple of float
        The smallest gap bisected to, per joint.
    """

    points: NDArray[np.float64]
    in_pre_failure: NDArray[np.bool_]
    guaranteed: NDArray[np.bool_]
    margin: NDArray[np.float64]
    failed_joint: NDArray[np.intp]
    lock_angles: tuple[int, ...]
    min_gap: tuple[float, ...]

    def to_dict(self) -> dict:
        """JSON-ready (joints from 1)."""
        n = len(self.lock_angles)
        return {"points": [
            {"point": self.points[j].tolist(), "guaranteed": bool(self.guaranteed[j]),
             "in_pre_failure": bool(self.in_pre_failure[j]), "margin": float(self.margin[j]),
             "failed_joint": None if self.failed_joint[j] < 0 or self.failed_joint[j] >= n
             else int(self.failed_joint[j]) + 1}
            for j in range(self.points.shape[0])],
            "lock_angles": list(self.lock_angles), "min_gap": list(self.min_gap)}


def _margins(arm: SpatialArm, x: NDArray[np.float64], q: NDArray[np.float64], joint: int,
             r_max: float, tol: float) -> NDArray[np.float64]:
    """Estimated margin of each point ``x (k, 3)`` reached by ``q (k, n)`` with ``joint``
    locked at its value in q (the others inside C): the largest probed radius at which all
    probes are reached."""
    k, n = q.shape
    if k == 0:
        return np.zeros(0)
    free = np.ones(n, bool)
    free[joint] = False
    C = np.asarray(arm.physical_limits)
    radii = r_max * 0.5 ** np.arange(RADII)
    D = DIRECTIONS.shape[0]
    targets = (x[:, None, None, :] + radii[None, :, None, None]
               * DIRECTIONS[None, None, :, :]).reshape(-1, 3)
    starts = np.repeat(q, RADII * D, axis=0)[:, None, :]
    ok = solve(arm.screw, targets, starts, free, C[:, 0], C[:, 1], tol)[0]
    all_ok = ok.reshape(k, RADII, D).all(axis=2)  # (k, RADII), largest radius first
    out = np.zeros(k)
    for j in range(RADII - 1, -1, -1):  # the largest radius whose probes all hold
        out = np.where(all_ok[:, j], radii[j], out)
    return out


def _reach_at(arm: SpatialArm, x: NDArray[np.float64], joint: int, lam: float,
              prev: NDArray[np.float64], seed: int, stream: int, tol: float
              ) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """Reach each point with ``joint`` locked at ``lam`` (continuation from ``prev``)."""
    n = arm.n
    free = np.ones(n, bool)
    free[joint] = False
    fixed = np.zeros(n)
    fixed[joint] = lam
    C = np.asarray(arm.physical_limits)
    S = np.asarray(arm.sampling_limits)
    pools = (_Pool(arm.screw, S, free, fixed, 4096, seed, stream),
             _Pool(arm.screw, S, free, fixed, ESCALATION_POOL_FACTOR * 4096, seed, stream + 1))
    first = prev.copy()
    first[:, joint] = lam
    return _reach(arm.screw, x, [first], pools, 8, free, np.where(free, C[:, 0], -np.inf),
                  np.where(free, C[:, 1], np.inf), tol)


def guarantee_points(
    chain: KinematicChain | SpatialArm,
    points: ArrayLike,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    lock_samples: int = DEFAULT_LOCK_SAMPLES,
    levels: int = 4,
    seed: int = 0,
) -> PointGuarantee:
    """Decide for each point whether it lies in FTW(A) at every lock angle (see module).

    Parameters
    ----------
    chain : KinematicChain or SpatialArm
    points : array_like, shape (k, 3)
    physical_limits, artificial_limits : array_like, shape (n, 2), optional
        C and A (radians or metres).
    lock_samples : int
        First lock angles per joint over A_i.
    levels : int
        Bisection levels of a gap whose margins do not cover it.
    seed : int

    Returns
    -------
    PointGuarantee

    Examples
    --------
    >>> from ftdesign.interop.dh import dh_chain
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> links = [DHLink(0.0, np.pi / 2, 0.0)] + [DHLink(a, 0.0, 0.0) for a in (0.5, 0.4, 0.1)]
    >>> A = [[-0.5, 0.5], [-0.5, 1.0], [-1.0, 1.0], [-0.6, 0.6]]
    >>> g = guarantee_points(dh_chain(DHRobot(tuple(links))), [[0.9, 0.0, 0.2]],
    ...                      artificial_limits=A, lock_samples=3, levels=2)
    >>> g.guaranteed.tolist(), g.failed_joint.tolist()  # joint 1 moves the arm's plane
    ([False], [0])
    """
    arm = chain if isinstance(chain, SpatialArm) else check_spatial_arm(
        chain, physical_limits=physical_limits, artificial_limits=artificial_limits, seed=seed)
    n = arm.n
    x = np.atleast_2d(np.asarray(points, float))
    if x.ndim != 2 or x.shape[1] != 3 or not np.all(np.isfinite(x)):
        raise ValueError(f"points must be finite, with 3 coordinates each (x y z), got shape "
                         f"{x.shape}")
    if isinstance(levels, bool) or int(levels) != levels or levels < 0:
        raise ValueError(f"levels must be an integer >= 0, got {levels!r}")
    k = x.shape[0]
    scale = float(arm.screw.reach_radii()[arm.screw.revolute].max(initial=0.0)) or 1.0
    tol = TASK_RTOL * scale
    moving = moving_joints(arm, seed)
    speeds = joint_speeds(arm, seed)
    lams0 = [lock_values(arm, i, lock_samples, moving) for i in range(n)]
    m = point_memberships(arm, x, lams0, 4096, 8, seed, tol, stop_early=True)
    alive = m.in_pre_failure.copy()
    failed = np.where(alive, -1, n)
    margin = np.full(k, np.inf)
    margin[~alive] = 0.0
    counts, gaps = [], []
    for i in range(n):
        lam = lams0[i]
        ok_i = m.reached[i].all(axis=0) & alive
        newly = alive & ~ok_i
        failed[newly & (failed < 0)] = i
        margin[newly] = 0.0
        alive &= ok_i
        gap0 = float(np.diff(lam).max()) if lam.size > 1 else 0.0
        gaps.append(gap0 / 2 ** int(levels))
        if lam.size < 2 or not alive.any():
            counts.append(int(lam.size))
            continue
        rows = np.flatnonzero(alive)
        r_max = max(float(speeds[i]) * gap0 / 2, MARGIN_SCALE * scale)
        # per point: its sorted samples (angle, witness, margin)
        samples = {int(r): [(float(lam[j]), m.witnesses[i][j, r],
                             0.0) for j in range(lam.size)] for r in rows}
        for j in range(lam.size):
            mg = _margins(arm, x[rows], m.witnesses[i][j, rows], i, r_max, tol)
            for a, r in enumerate(rows):
                lam_j, q_j, _ = samples[int(r)][j]
                samples[int(r)][j] = (lam_j, q_j, float(mg[a]))
        most = lam.size
        for level in range(int(levels) + 1):
            want: list[tuple[int, int]] = []  # (point, index of the gap's left sample)
            for r in rows:
                if not alive[r]:
                    continue
                s = samples[int(r)]
                for g in range(len(s) - 1):
                    d = float(speeds[i]) * (s[g + 1][0] - s[g][0]) / 2
                    if min(s[g][2], s[g + 1][2]) < d:
                        want.append((int(r), g))
            if not want:
                break
            if level == int(levels):
                for r, _ in want:
                    if alive[r]:
                        alive[r] = False
                        failed[r] = i if failed[r] < 0 else failed[r]
                break
            # bisect every wanted gap (right to left, so the indices stay valid)
            for r in sorted({r for r, _ in want}):
                gs = sorted({g for rr, g in want if rr == r}, reverse=True)
                s = samples[r]
                for g in gs:
                    mid = (s[g][0] + s[g + 1][0]) / 2
                    ok, q = _reach_at(arm, x[[r]], i, mid, s[g][1][None], seed,
                                      10 ** 7 + 1000 * i + g, tol)
                    if not ok[0]:
                        alive[r] = False
                        failed[r] = i if failed[r] < 0 else failed[r]
                        s.insert(g + 1, (mid, q[0], 0.0))
                        break
                    mg = _margins(arm, x[[r]], q, i, r_max, tol)
                    s.insert(g + 1, (mid, q[0], float(mg[0])))
                most = max(most, len(s))
        for r in rows:
            margin[r] = min(margin[r], min(t[2] for t in samples[int(r)]))
        counts.append(int(most))
    margin[~np.isfinite(margin)] = 0.0
    guaranteed = alive & (failed < 0)
    return PointGuarantee(x, m.in_pre_failure, guaranteed, margin, failed.astype(np.intp),
                          tuple(counts), tuple(gaps))
