"""Self-motion manifolds of a planar nR positioning arm, sampled for the sweep.

Let link ``a`` be the first link of non-zero length (``a = 0`` unless the arm starts with
zero-length links; joints ``0..a`` then sit at the base). Fix the relative angles of joints
``a+2 .. n-1`` (the *parameters*, ``n - a - 2`` of them, each on a grid of ``samples``
angles over a full turn): the links after link ``a`` form a rigid shape whose vector from
joint ``a+1`` to the end effector is ``V``, with ``rho = |V|``. An end-effector point at
radius ``r`` is then reached by the 2R inverse kinematics of the two "links" ``l_a`` and
``rho``: ``A . V = h = (r^2 - l_a^2 - rho^2) / 2`` and ``A x V = -s g`` with
``g = sqrt(l_a^2 rho^2 - h^2)`` and the elbow branch ``s = +-1``; the point is reachable
with those parameters iff ``g^2 >= 0``. Every configuration reaching the point is one
(parameters, branch) pair up to the base rotation, so the grid over the parameters times
the two branches samples every self-motion manifold of the point (for ``n = 3``: the
relative angle of joint 3 at ``samples`` values, both elbow branches of joints 1 and 2).

Everything is expressed in the frame of link ``a + 1`` so that a sample's columns
``V_i = p_e - p_i`` (``i > a``) do not depend on the point; the columns of joints
``0..a`` equal the end-effector position ``x``, which does.

Exact reductions (see docs/sweep.md): without joint limits a configuration's singular
values do not change under a base rotation, so a point matters only through its radius;
and the mirror image of a configuration (all angles negated) reaches the mirrored point
with the same singular values, so on a grid symmetric under negation only one
representative of each mirror pair of parameter vectors is kept (about half).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from itertools import product

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_vector
from ..tolerances import ATOL_JOINT_LIMIT, RHO_MIN

__all__ = ["ManifoldSamples", "manifold_samples", "configurations_from_samples",
           "RHO_MIN", "wrap_angle"]


def wrap_angle(theta: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles to ``(-pi, pi]``.

    Examples
    --------
    >>> wrap_angle([np.pi, -np.pi, 3 * np.pi / 2]).round(4).tolist()
    [3.1416, 3.1416, -1.5708]
    """
    t = np.asarray(theta, dtype=float)
    w = np.mod(t + np.pi, 2 * np.pi) - np.pi
    return np.where(w == -np.pi, np.pi, w)


@dataclass(frozen=True)
class ManifoldSamples:
    """Sampled self-motion data of one design, independent of the end-effector point.

    Attributes
    ----------
    link_lengths : ndarray, shape (n,)
    first : int
        Index ``a`` of the first non-zero link.
    params : ndarray, shape (J, n - a - 2)
        Relative angles of joints ``a+2 .. n-1`` of each sample (radians).
    columns : ndarray, shape (J, n - a - 1, 2)
        ``V_i = p_e - p_i`` for joints ``i = a+1 .. n-1`` in the frame of link ``a+1``.
    rho2 : ndarray, shape (J,)
        ``|V|^2`` with ``V = columns[:, 0]``; samples are sorted by decreasing ``rho2``.
    degenerate : bool
        True when no link after link ``a`` has length: every reduced Jacobian then has
        rank at most one and every post-failure sigma_min is zero.
    """

    link_lengths: NDArray[np.float64]
    first: int
    params: NDArray[np.float64]
    columns: NDArray[np.float64]
    rho2: NDArray[np.float64]
    degenerate: bool

    @property
    def n(self) -> int:
        return int(self.link_lengths.size)

    def __len__(self) -> int:
        return int(self.rho2.size)


@lru_cache(maxsize=16)
def _grid_indices(p: int, samples: int, mirror: bool) -> NDArray[np.int64]:
    """Grid indices of the parameters (read-only, shared by designs)."""
    idx = _grid_indices_uncached(p, samples, mirror)
    idx.setflags(write=False)
    return idx


def _grid_indices_uncached(p: int, samples: int, mirror: bool) -> NDArray[np.int64]:
    if p == 0:
        return np.zeros((1, 0), dtype=np.int64)
    idx = np.array(list(product(range(samples), repeat=p)), dtype=np.int64)
    if not mirror:
        return idx
    neg = np.mod(-idx, samples)
    # keep the lexicographically smaller of each mirror pair (self-mirrored ones once)
    differ = idx != neg
    first = np.argmax(differ, axis=1)
    rows = np.arange(len(idx))
    keep = ~differ.any(axis=1) | (idx[rows, first] < neg[rows, first])
    return idx[keep]


def manifold_samples(
    link_lengths: ArrayLike,
    samples: int = 360,
    mirror: bool = True,
    limits: ArrayLike | None = None,
) -> ManifoldSamples:
    """Sample the self-motion parameters of a design (see the module docstring).

    Parameters
    ----------
    link_lengths : array_like, shape (n,)
        Non-negative, not all zero.
    samples : int
        Grid points per parameter over a full turn (spacing ``360 / samples`` degrees).
    mirror : bool
        Keep one representative per mirror pair (exact without joint limits; must be off
        with limits, which need not be symmetric).
    limits : array_like, shape (n, 2), optional
        Joint limits ``[lo, hi]`` in radians; samples whose parameters violate them are
        dropped.

    Returns
    -------
    ManifoldSamples

    Examples
    --------
    >>> m = manifold_samples([0.3, 0.3, 0.4], samples=360)
    >>> len(m), m.params.shape, m.first
    (181, (181, 1), 0)
    """
    lengths = check_vector(link_lengths, name="link_lengths")
    if np.any(lengths < 0) or not np.any(lengths > 0):
        raise ValueError(f"link_lengths must be non-negative and not all zero, got "
                         f"{lengths.tolist()}")
    n = lengths.size
    if n < 3:
        raise ValueError(f"link_lengths must describe at least 3 links, got {n}")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 4:
        raise ValueError(f"samples (manifold samples per turn) must be an integer >= 4, "
                         f"got {samples!r}")
    a = int(np.flatnonzero(lengths > 0)[0])
    total = float(lengths.sum())
    p = max(n - a - 2, 0)
    if a >= n - 1 or not np.any(lengths[a + 1:] > 0):
        empty = np.zeros((0, p))
        return ManifoldSamples(lengths, a, empty, np.zeros((0, max(n - a - 1, 0), 2)),
                               np.zeros(0), True)
    idx = _grid_indices(p, int(samples), mirror)
    params = idx * (2 * np.pi / samples)
    if limits is not None and p > 0:
        lim = np.asarray(limits, dtype=float)[a + 2:]
        inside = np.mod(params - lim[:, 0], 2 * np.pi) <= lim[:, 1] - lim[:, 0] + ATOL_JOINT_LIMIT
        ok = np.all(inside, axis=1)
        params = params[ok]
    # absolute angles of links a+1 .. n-1 in the frame of link a+1
    absolute = np.concatenate([np.zeros((len(params), 1)), np.cumsum(params, axis=1)], axis=1)
    link_vec = lengths[a + 1:, None] * np.stack([np.cos(absolute), np.sin(absolute)], -1)
    columns = np.cumsum(link_vec[:, ::-1], axis=1)[:, ::-1]
    rho2 = np.einsum("ji,ji->j", columns[:, 0], columns[:, 0])
    keep = rho2 > (RHO_MIN * total) ** 2
    order = np.argsort(-rho2[keep], kind="stable")
    return ManifoldSamples(
        link_lengths=lengths, first=a, params=params[keep][order],
        columns=columns[keep][order], rho2=rho2[keep][order], degenerate=False,
    )


def configurations_from_samples(
    ms: ManifoldSamples,
    points: ArrayLike,
    sample: ArrayLike,
    branch: ArrayLike,
) -> NDArray[np.float64]:
    """Joint angles that put the end effector on ``points`` with the given samples.

    Parameters
    ----------
    ms : ManifoldSamples
    points : array_like, shape (..., 2)
        End-effector points in the base frame.
    sample : array_like of int, shape (...)
        Index into ``ms`` of each configuration's parameters.
    branch : array_like of int, shape (...)
        Elbow branch, 0 for ``s = +1`` and 1 for ``s = -1``.

    Returns
    -------
    ndarray, shape (..., n)
        Relative joint angles in radians, wrapped to ``(-pi, pi]``; joints between
        zero-length links get angle zero. NaN where the point is out of reach.

    Examples
    --------
    >>> from ftdesign.sweep.planar import planar_joint_positions
    >>> ms = manifold_samples([0.3, 0.3, 0.4], samples=36)
    >>> q = configurations_from_samples(ms, [0.2, 0.5], 3, 0)
    >>> planar_joint_positions(ms.link_lengths, q)[-1].round(12).tolist()
    [0.2, 0.5]
    """
    pts = np.asarray(points, dtype=float)
    j = np.asarray(sample, dtype=np.int64)
    s = 1.0 - 2.0 * np.asarray(branch, dtype=float)
    n, a = ms.n, ms.first
    la = ms.link_lengths[a]
    r2 = pts[..., 0] * pts[..., 0] + pts[..., 1] * pts[..., 1]  # as in the kernel
    rho2 = ms.rho2[j]
    V = ms.columns[j, 0]
    h = 0.5 * (r2 - la * la - rho2)
    g2 = la * la * rho2 - h * h
    g = np.sqrt(np.where(g2 >= 0, g2, np.nan))
    alpha, beta = 1.0 + h / rho2, s * g / rho2
    Vp = np.stack([-V[..., 1], V[..., 0]], -1)
    x = alpha[..., None] * V + beta[..., None] * Vp  # end effector in the frame of link a+1
    A = x - V
    ang_A = np.arctan2(A[..., 1], A[..., 0])
    ang_x = np.arctan2(x[..., 1], x[..., 0])
    psi = np.arctan2(pts[..., 1], pts[..., 0])
    shape = np.broadcast_shapes(pts.shape[:-1], j.shape, s.shape)
    q = np.zeros(shape + (n,))
    q[..., 0] = ang_A - ang_x + psi
    q[..., a + 1] = -ang_A
    q[..., a + 2:] = ms.params[j]
    return wrap_angle(q)
