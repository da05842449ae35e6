"""Reach shells of a serial chain, whole and with one joint locked: the proof behind the
upper bound of task completion for spatial arms (``docs/task.md``, "Spatial arms").

Choose a point ``a_j`` on every joint axis (for a revolute joint a point
of its axis is fixed in both links it joins). With ``p`` the end-effector point,
``p - a_0 = sum_j (a_{j+1} - a_j)`` (``a_n = p``), and every segment ``a_{j+1} - a_j`` is
fixed in link ``j``: its length is a constant for a revolute joint ``j`` and, for a
prismatic one, at most its length at the ends of the joint's range. So the end effector
stays in the shell ``r_in <= |p - a_0| <= r_out``, ``r_out`` the sum of the segment lengths
and ``r_in`` the longest one minus the others (the triangle inequality). With joint ``i``
frozen at ``c`` links ``i - 1`` and ``i`` are one body: segments ``i - 1`` and ``i`` merge
into ``a_{i+1} - a_{i-1}``, of a constant length that depends on ``c`` (when joint ``i - 1``
is revolute; else the sum of the two lengths is kept), and for ``i = 0`` the centre moves
to ``a_1``, now fixed. A later waypoint outside that shell (by more than
:data:`RTOL_COMPLETION_REACH`) is proven out of reach. The points are found from the
chain's Jacobian and forward kinematics alone: at a reference configuration ``r`` each
revolute column ``[v; w]`` gives the foot ``p + w x v`` of the perpendicular from ``p`` to
the axis, the ``a_j`` slide along their axes to shorten the sum, and a point fixed in link
``j - 1`` is carried to a configuration ``q`` (equal to ``r`` in joints ``j ...``) by
``T(q) T(r)^-1``, ``T`` the end-effector pose.

An inverse-kinematics miss proves nothing; a waypoint outside the shell is out of reach for
every configuration of the locked arm, so S_i(k) = 0 there is proven.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..kinematics.chain import KinematicChain
from ..tolerances import RTOL_COMPLETION_REACH

__all__ = ["ReachBound", "locked_reach", "outside_shell", "proven_out", "reach_bound",
           "upper_recoverable"]


@dataclass(frozen=True, eq=False)
class ReachBound:
    """Points on the joint axes at a reference configuration, for the reach shells.

    Attributes
    ----------
    reference : ndarray, shape (n,)
        The configuration ``r`` the points are taken at.
    pose_inverse : ndarray, shape (4, 4)
        ``T(r)^-1``.
    points : ndarray, shape (n + 1, 3)
        ``a_0 ... a_{n-1}`` and the end-effector point, world frame, at ``r``.
    longest, shortest : ndarray, shape (n,)
        Bounds of the length of segment ``a_{j+1} - a_j`` over the joint's range.
    revolute : ndarray of bool, shape (n,)
    """

    reference: NDArray[np.float64]
    pose_inverse: NDArray[np.float64]
    points: NDArray[np.float64]
    longest: NDArray[np.float64]
    shortest: NDArray[np.float64]
    revolute: NDArray[np.bool_]

    @property
    def radius(self) -> float:
        """The healthy arm's reach ``r_out`` (``inf`` with an unlimited prismatic joint)."""
        return float(self.longest.sum())


def reach_bound(chain: KinematicChain, lower: ArrayLike, upper: ArrayLike) -> ReachBound:
    """The axis points of the reach shells of ``chain`` (see the module notes).

    Parameters
    ----------
    chain : KinematicChain
    lower, upper : array_like, shape (n,)
        C (a prismatic joint's segment is bounded over this range).

    Returns
    -------
    ReachBound

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.interop.dh import dh_chain
    >>> b = reach_bound(dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3)), [-9] * 3, [9] * 3)
    >>> round(b.radius, 9)
    3.0
    """
    from scipy.optimize import minimize

    lo = np.asarray(lower, dtype=float)
    hi = np.asarray(upper, dtype=float)
    n = chain.n
    revolute = np.array([t == "revolute" for t in chain.joint_types])
    finite = np.isfinite(lo) & np.isfinite(hi)
    ref = np.where(finite, 0.5 * (np.where(finite, lo, 0.0) + np.where(finite, hi, 0.0)),
                   np.clip(0.0, lo, hi))
    J = np.asarray(chain.jacobian(ref), dtype=float)
    T = np.asarray(chain.forward_kinematics(ref), dtype=float)
    tip = T[:3, 3]
    w = J[3:].T
    v = J[:3].T
    feet = tip + np.cross(w, v)
    unit = w / np.maximum(np.linalg.norm(w, axis=1, keepdims=True), 1e-300)

    def nodes(t):
        pts = np.empty((n + 1, 3))
        pts[n] = tip
        for j in range(n - 1, -1, -1):
            pts[j] = feet[j] + t[j] * unit[j] if revolute[j] else pts[j + 1]
        return pts

    def total(t):
        seg = np.diff(nodes(t), axis=0)
        return float(np.sqrt((seg * seg).sum(axis=1) + 1e-18).sum())

    res = minimize(total, np.zeros(n), method="Powell")
    t = res.x if np.isfinite(res.fun) and res.fun <= total(np.zeros(n)) else np.zeros(n)
    pts = nodes(t)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    travel = np.maximum(np.abs(lo - ref), np.abs(hi - ref))
    longest = np.where(revolute, seg, travel)
    shortest = np.where(revolute, seg, 0.0)
    return ReachBound(ref, np.linalg.inv(T), pts, longest, shortest, revolute)


def locked_reach(bound: ReachBound, chain: KinematicChain, i: int, c: ArrayLike
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The reach shell of the arm with joint ``i`` frozen at each of ``c (B,)``.

    Returns
    -------
    centre : ndarray, shape (B, 3)
    r_out, r_in : ndarray, shape (B,)
        The end effector stays within ``r_in <= |p - centre| <= r_out``.
    """
    c = np.asarray(c, dtype=float).reshape(-1)
    B, n = c.size, bound.revolute.size
    q = np.tile(bound.reference, (B, 1))
    q[:, i] = c
    M = np.asarray(chain.forward_kinematics(q), dtype=float) @ bound.pose_inverse
    nxt = bound.points[i + 1]
    moved = M[:, :3, :3] @ nxt + M[:, :3, 3]
    lengths = np.tile(bound.longest, (B, 1))
    short = np.tile(bound.shortest, (B, 1))
    if i == 0:
        centre = moved
        lengths, short = lengths[:, 1:], short[:, 1:]
    else:
        centre = np.tile(bound.points[0], (B, 1))
        if bound.revolute[i - 1]:
            merged = np.linalg.norm(moved - bound.points[i - 1], axis=1)
            merged_short = merged
        else:
            merged = lengths[:, i - 1] + lengths[:, i]
            merged_short = np.zeros(B)
        keep = [j for j in range(n) if j not in (i - 1, i)]
        lengths = np.column_stack([lengths[:, keep], merged])
        short = np.column_stack([short[:, keep], merged_short])
    r_out = lengths.sum(axis=1)
    r_in = np.maximum(0.0, (short - (r_out[:, None] - lengths)).max(axis=1, initial=0.0))
    return centre, r_out, r_in


def proven_out(bound: ReachBound, centre: NDArray[np.float64], r_out: NDArray[np.float64],
               r_in: NDArray[np.float64], points: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Whether each of ``points (P, 3)`` lies outside each shell ``(B,)``, ``(B, P)``, by
    more than the rounding margin."""
    d = np.linalg.norm(points[None, :, :] - centre[:, None, :], axis=-1)
    return outside_shell(d, r_out[:, None], r_in[:, None])


def outside_shell(d: ArrayLike, r_out: ArrayLike, r_in: ArrayLike) -> NDArray[np.bool_]:
    """Whether distances ``d`` from a shell's centre lie outside it by more than the
    rounding margin."""
    margin = RTOL_COMPLETION_REACH * (1.0 + np.where(np.isfinite(r_out), r_out, 0.0))
    return (d > r_out + margin) | (d < r_in - margin)


def upper_recoverable(chain: KinematicChain, bound: ReachBound, targets: NDArray[np.float64],
                      q: NDArray[np.float64]) -> tuple[NDArray[np.bool_], NDArray[np.intp]]:
    """S_i(k) of the upper bound along a trajectory ``q (K, n)``, and the first waypoint
    proven out of reach (``-1``), both ``(K, n)``."""
    K, n = q.shape
    S = np.ones((K, n), dtype=bool)
    first = np.full((K, n), -1, dtype=np.intp)
    later = np.arange(K)[None, :] > np.arange(K)[:, None]
    for i in range(n):
        centre, r_out, r_in = locked_reach(bound, chain, i, q[:, i])
        out = proven_out(bound, centre, r_out, r_in, targets[:, :3, 3]) & later
        lost = out.any(axis=1)
        S[:, i] = ~lost
        first[lost, i] = np.argmax(out[lost], axis=1)
    return S, first
