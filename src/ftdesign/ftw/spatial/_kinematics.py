"""Batched end-effector positions of a serial chain as a product of screw motions.

Any :class:`~ftdesign.kinematics.chain.KinematicChain` of revolute and prismatic joints has
the product-of-exponentials form ``f(q) = g_1(q_1) ... g_n(q_n) p_0``: ``g_j`` is the
screw motion of joint j about (or along) its axis as it lies at ``q = 0``, and ``p_0`` is
the end-effector point at ``q = 0``. The axes are read from the chain's own Jacobian at
``q = 0`` (for a revolute joint, column ``[v; omega]`` gives the direction ``omega`` and a
point ``p_0 - (v x omega) / |omega|^2`` on the axis; for a prismatic joint ``v`` is the
direction) and checked against the chain's own forward kinematics at random
configurations, so the form is exact, not a fit.

Positions then cost a few multiply-adds per joint and configuration, with no 4x4
matrices; the workspace sampler composes the proximal joints into rigid motions ``(R, t)``
and applies them to point clouds of the distal joints. With numba installed, batches of at
least ``AUTO_MIN_BATCH`` configurations take the compiled loops of
:mod:`ftdesign._compiled.screw` (the same expressions, equal to rounding; threaded for
large batches); :func:`ftdesign._compiled.use_backend` ``("numpy")`` keeps the numpy route,
which is the reference.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..._compiled import resolve_backend
from ...kinematics.chain import KinematicChain
from ...tolerances import ATOL_SCREW_FORM

__all__ = ["POSITION_CHUNK", "ScrewChain", "screw_chain"]

#: Configurations evaluated per block: blocks this small stay in the CPU cache, which makes
#: the per-joint array operations several times faster than on one large array.
POSITION_CHUNK = 4096


@dataclass(frozen=True, eq=False)
class ScrewChain:
    """Joint axes at ``q = 0`` and the end-effector point, world frame.

    Attributes
    ----------
    directions : ndarray, shape (n, 3)
        Unit axis directions.
    points : ndarray, shape (n, 3)
        A point on each revolute axis (zero for prismatic joints).
    revolute : ndarray of bool, shape (n,)
    tip : ndarray, shape (3,)
        End-effector point at ``q = 0``.
    """

    directions: NDArray[np.float64]
    points: NDArray[np.float64]
    revolute: NDArray[np.bool_]
    tip: NDArray[np.float64]

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.revolute.size)

    def move_points(self, x: NDArray[np.float64], j: int, q: ArrayLike) -> NDArray[np.float64]:
        """Apply joint j's screw motion ``g_j(q)`` to points ``x``.

        Parameters
        ----------
        x : ndarray, shape (..., 3)
        j : int
        q : array_like, broadcastable to ``x.shape[:-1]``

        Returns
        -------
        ndarray, shape (..., 3)
        """
        q = np.asarray(q, float)[..., None]
        w = self.directions[j]
        if not self.revolute[j]:
            return x + q * w
        r = x - self.points[j]
        c, s = np.cos(q), np.sin(q)
        wxr = _cross_const(w, r)
        wdr = (r @ w)[..., None]
        return self.points[j] + c * r + s * wxr + ((1.0 - c) * wdr) * w

    def positions(self, q: ArrayLike, joints: ArrayLike | None = None,
                  start: ArrayLike | None = None) -> NDArray[np.float64]:
        """End-effector positions ``g_j1(q_1) ... g_jm(q_m) start``.

        Parameters
        ----------
        q : array_like, shape (..., m)
            Values of ``joints`` (default: all n joints).
        joints : array_like of int, length m, increasing
            Which joints ``q`` moves; the others stay at zero.
        start : array_like, shape (3,) or (..., 3), optional
            The point moved (default :attr:`tip`).

        Returns
        -------
        ndarray, shape (..., 3)

        Examples
        --------
        >>> sc = ScrewChain(np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 3)), np.array([True]),
        ...                 np.array([1.0, 0.0, 0.0]))
        >>> sc.positions([[np.pi / 2]]).round(12).tolist()
        [[0.0, 1.0, 0.0]]
        """
        q = np.asarray(q, float)
        idx = np.arange(self.n) if joints is None else np.asarray(joints, int)
        if q.shape[-1] != idx.size:
            raise ValueError(f"q must have {idx.size} values per configuration, "
                             f"got shape {q.shape}")
        x0 = np.broadcast_to(self.tip if start is None else np.asarray(start, float),
                             (*q.shape[:-1], 3))
        lead = q.shape[:-1]
        qf = q.reshape(-1, idx.size)
        if resolve_backend("auto", batch=qf.shape[0]) == "numba":
            from ..._compiled.screw import screw_positions

            one = self.tip if start is None else np.asarray(start, float)
            return screw_positions(qf, idx, self.directions, self.points, self.revolute,
                                   one if one.ndim == 1 else x0.reshape(-1, 3)
                                   ).reshape(*lead, 3)
        xf = x0.reshape(-1, 3)
        out = np.empty((qf.shape[0], 3))
        for a in range(0, qf.shape[0], POSITION_CHUNK):  # small blocks stay in cache
            x = xf[a:a + POSITION_CHUNK].copy()
            for col in range(idx.size - 1, -1, -1):
                x = self.move_points(x, int(idx[col]), qf[a:a + POSITION_CHUNK, col])
            out[a:a + POSITION_CHUNK] = x
        return out.reshape(*lead, 3)

    def motions(self, q: ArrayLike, joints: ArrayLike) -> tuple[NDArray[np.float64],
                                                                 NDArray[np.float64]]:
        """Rigid motions ``g_j1(q_1) ... g_jm(q_m)`` as rotations and translations.

        Parameters
        ----------
        q : array_like, shape (k, m)
        joints : array_like of int, length m

        Returns
        -------
        R : ndarray, shape (k, 3, 3)
        t : ndarray, shape (k, 3)
            The motion maps ``x`` to ``R x + t``.
        """
        q = np.atleast_2d(np.asarray(q, float))
        idx = np.asarray(joints, int)
        k = q.shape[0]
        if resolve_backend("auto", batch=k) == "numba":
            from ..._compiled.screw import screw_motions

            return screw_motions(q, idx, self.directions, self.points, self.revolute)
        R = np.broadcast_to(np.eye(3), (k, 3, 3)).copy()
        t = np.zeros((k, 3))
        for col in range(idx.size):
            j = int(idx[col])
            Rj, tj = self._joint_motion(j, q[:, col])
            t = t + np.einsum("kab,kb->ka", R, tj)
            R = R @ Rj
        return R, t

    def _joint_motion(self, j: int, q: NDArray[np.float64]) -> tuple[NDArray[np.float64],
                                                                       NDArray[np.float64]]:
        w = self.directions[j]
        k = q.shape[0]
        if not self.revolute[j]:
            return np.broadcast_to(np.eye(3), (k, 3, 3)).copy(), q[:, None] * w
        K = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        c, s = np.cos(q)[:, None, None], np.sin(q)[:, None, None]
        R = np.eye(3) + s * K + (1.0 - c) * (K @ K)
        t = self.points[j] - R @ self.points[j]
        return R, t

    def positions_and_jacobians(
        self, q: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """End-effector positions and position Jacobians (world frame).

        With ``y_j = g_j(q_j) ... g_n(q_n) p_0`` (the point moved by the joints from j on),
        column j is ``R_<j (omega_j x (y_j - a_j))`` for a revolute joint and ``R_<j v_j``
        for a prismatic one, ``R_<j`` the rotation of the joints before j: one backward
        pass over the points and one forward pass over the rotations (kept as nine
        arrays, which is faster than stacks of 3x3 matrices).

        Parameters
        ----------
        q : array_like, shape (k, n)

        Returns
        -------
        p : ndarray, shape (k, 3)
        J : ndarray, shape (k, 3, n)

        Examples
        --------
        >>> sc = ScrewChain(np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 3)), np.array([True]),
        ...                 np.array([1.0, 0.0, 0.0]))
        >>> p, J = sc.positions_and_jacobians([[0.0]])
        >>> J[0, :, 0].tolist()
        [0.0, 1.0, 0.0]
        """
        q = np.atleast_2d(np.asarray(q, float))
        k, n = q.shape
        if resolve_backend("auto", batch=k) == "numba":
            from ..._compiled.screw import screw_positions_jacobians

            return screw_positions_jacobians(q, self.directions, self.points, self.revolute,
                                             self.tip)
        cols = np.empty((n, k, 3))
        y = np.broadcast_to(self.tip, (k, 3)).copy()
        for j in range(n - 1, -1, -1):
            y = self.move_points(y, j, q[:, j])
            w = self.directions[j]
            cols[j] = _cross_const(w, y - self.points[j]) if self.revolute[j] else w
        J = np.empty((k, 3, n))
        J[:, :, 0] = cols[0]
        R = None  # R_<j as nine arrays r[a][b], each (k,)
        for j in range(1, n):
            Rj = self._rotation_entries(j - 1, q[:, j - 1])
            R = Rj if R is None else [[R[a][0] * Rj[0][b] + R[a][1] * Rj[1][b]
                                       + R[a][2] * Rj[2][b] for b in range(3)]
                                      for a in range(3)]
            c = cols[j]
            for a in range(3):
                J[:, a, j] = R[a][0] * c[:, 0] + R[a][1] * c[:, 1] + R[a][2] * c[:, 2]
        return y, J

    def _rotation_entries(self, j: int, q: NDArray[np.float64]) -> list[list[Any]]:
        """Rotation of joint j (identity for a prismatic joint) as nine entries."""
        if not self.revolute[j]:
            one, zero = np.ones_like(q), np.zeros_like(q)
            return [[one if a == b else zero for b in range(3)] for a in range(3)]
        w = self.directions[j]
        c, s = np.cos(q), np.sin(q)
        v = 1.0 - c
        # R = c I + s [w]x + (1 - c) w w^T
        return [
            [c + v * (w[0] * w[0]), v * (w[0] * w[1]) - s * w[2], v * (w[0] * w[2]) + s * w[1]],
            [v * (w[1] * w[0]) + s * w[2], c + v * (w[1] * w[1]), v * (w[1] * w[2]) - s * w[0]],
            [v * (w[2] * w[0]) - s * w[1], v * (w[2] * w[1]) + s * w[0], c + v * (w[2] * w[2])],
        ]

    def reach_radii(self) -> NDArray[np.float64]:
        """Upper bounds on the distance from each revolute axis to the end-effector point.

        ``|d f / d q_j| <= r_j`` at every configuration. The bound for joint j is the
        distance from its axis point to the next joint's axis point plus the bounds beyond
        (joint axes and points move rigidly with the joints before them).

        Returns
        -------
        ndarray, shape (n,)
            For prismatic joints, 1 (a unit-speed translation).
        """
        nodes = np.vstack([self.points, self.tip])
        seg = np.linalg.norm(np.diff(nodes, axis=0), axis=1)
        r = np.cumsum(seg[::-1])[::-1]
        return np.where(self.revolute, r, 1.0)


def _cross_const(w: NDArray[np.float64], r: NDArray[np.float64]) -> NDArray[np.float64]:
    """``w x r`` for one vector ``w`` and points ``r`` of shape (..., 3)."""
    out = np.empty_like(r)
    out[..., 0] = w[1] * r[..., 2] - w[2] * r[..., 1]
    out[..., 1] = w[2] * r[..., 0] - w[0] * r[..., 2]
    out[..., 2] = w[0] * r[..., 1] - w[1] * r[..., 0]
    return out


def screw_chain(chain: KinematicChain, *, seed: int = 0, checks: int = 16) -> ScrewChain:
    """The screw form of ``chain``, verified against its own forward kinematics.

    Parameters
    ----------
    chain : KinematicChain
    seed : int
        Seed of the check configurations (uniform in ``[-pi, pi]`` per joint).
    checks : int
        Number of configurations at which the two forward kinematics must agree.

    Returns
    -------
    ScrewChain

    Raises
    ------
    ValueError
        If a joint type is not revolute or prismatic, or the screw form disagrees with the
        chain's forward kinematics by more than ``ATOL_SCREW_FORM`` times the chain's size
        (the chain is then not a serial chain of fixed joint axes).

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.interop.dh import dh_chain
    >>> sc = screw_chain(dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 2)))
    >>> sc.positions([[0.0, np.pi / 2]]).round(12).tolist()
    [[1.0, 1.0, 0.0]]
    """
    n = chain.n
    kinds = tuple(chain.joint_types)
    bad = [k for k in kinds if k not in ("revolute", "prismatic")]
    if bad:
        raise ValueError(f"joint types must be revolute or prismatic, got {bad[0]!r}")
    revolute = np.array([k == "revolute" for k in kinds])
    q0 = np.zeros(n)
    tip = np.asarray(chain.forward_kinematics(q0), float)[:3, 3]
    J = np.asarray(chain.jacobian(q0), float)
    v, w = J[:3].T, J[3:].T
    dirs = np.where(revolute[:, None], w, v)
    norms = np.linalg.norm(dirs, axis=1)
    if np.any(norms < 0.5):
        j = int(np.argmin(norms))
        raise ValueError(f"joint {j} of {chain.name or 'the chain'} has no axis direction in "
                         f"its Jacobian at q = 0 (norm {norms[j]:.3g})")
    dirs = dirs / norms[:, None]
    perp = np.cross(v, dirs)  # (v x w) / |w|^2 for a unit w
    pts = np.where(revolute[:, None], tip - perp, 0.0)
    sc = ScrewChain(dirs, pts, revolute, tip)
    for arr in (dirs, pts, revolute, tip):
        arr.setflags(write=False)
    q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (checks, n))
    q[:, ~revolute] *= 0.1
    ref = np.asarray(chain.forward_kinematics(q), float)[..., :3, 3]
    got = sc.positions(q)
    scale = max(1.0, float(np.abs(ref).max()), float(sc.reach_radii()[revolute].max(initial=0)))
    err = float(np.abs(got - ref).max())
    if err > ATOL_SCREW_FORM * scale:
        raise ValueError(
            f"{chain.name or 'the chain'}: its forward kinematics is not a product of fixed "
            f"joint screws (positions differ by {err:.3g} at random configurations)")
    return sc
