"""Planar nR positioning kinematics used by the Section IV sweep.

A planar nR arm has link lengths ``l`` (SI units, the sweep normalizes them to sum to one)
and relative joint angles ``theta`` (radians): the absolute angle of link ``i`` is
``phi_i = theta_0 + ... + theta_i``. Joint ``i`` sits at the start of link ``i``, the end
effector at the end of the last link. The positioning Jacobian has rows (x, y); column
``i`` is ``z x (p_e - p_i)``, the perpendicular of the vector from joint ``i`` to the end
effector (Section IV of Xie & Maciejewski 2018).

The singular values of a 2 x k matrix with Gram matrix ``G = J J^T`` have a closed form:
with ``t = trace G`` and ``det G`` (for two columns ``a``, ``b``: ``t = |a|^2 + |b|^2``,
``det G = (a x b)^2``)::

    sigma_max + sigma_min = sqrt(t + 2 sqrt(det G))
    sigma_max - sigma_min = sqrt(t - 2 sqrt(det G))

so ``sigma_min = (sqrt(t + 2 s) - sqrt(t - 2 s)) / 2`` with ``s = sqrt(det G)``. This form
has no ``1 / sigma`` and no cancellation worse than ``eps * sigma_max`` in absolute terms.
"""

from __future__ import annotations

from functools import lru_cache
from math import comb

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_count, check_joint_angles, check_vector
from ..tolerances import RTOL_GRID_STEP

__all__ = [
    "MAX_GRID_DESIGNS",
    "design_count",
    "design_grid",
    "workspace_annulus",
    "workspace_points",
    "planar_joint_positions",
    "planar_jacobian",
    "sigma_min_from_gram",
    "SAMPLINGS",
]

#: Workspace samplings understood by :func:`workspace_points`.
SAMPLINGS = ("sunflower", "random")

#: Golden angle in radians: successive sunflower points turn by this angle.
GOLDEN_ANGLE = float(np.pi * (3.0 - np.sqrt(5.0)))


#: Largest link-length grid a sweep accepts: every design is a row of the result, so a grid
#: of tens of millions (e.g. 7 joints at step 0.02: 32 million) is refused up front with a
#: message instead of running for days.
MAX_GRID_DESIGNS = 2_000_000


def design_count(n: int, step: float, total: float = 1.0) -> int:
    """Number of designs of :func:`design_grid`, validated, without building the grid.

    Raises
    ------
    ValueError
        If ``n < 3``, the step does not divide ``total`` evenly, or the grid has more than
        :data:`MAX_GRID_DESIGNS` designs.

    Examples
    --------
    >>> design_count(3, 0.02), design_count(4, 0.02)
    (1326, 23426)
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 3:
        raise ValueError(f"n (number of joints) must be an integer >= 3, got {n!r}")
    if not np.isfinite(step) or step <= 0 or step > total:
        raise ValueError(f"step must be in (0, {total:g}], got {step!r}")
    N = int(round(total / step))
    if abs(N * step - total) > RTOL_GRID_STEP * total:
        raise ValueError(f"step must divide the total length {total:g} evenly, got {step!r}")
    # log10 of the count first: an astronomically large grid (a step of 1e-300 gives about
    # 1e600 designs) is refused without computing its exact count
    log10_count = float(np.sum(np.log10(1.0 + N / np.arange(1, n, dtype=float))))
    count = comb(N + n - 1, n - 1) if log10_count < 15 else None
    if count is None or count > MAX_GRID_DESIGNS:
        mantissa, exponent = 10 ** (log10_count % 1), int(log10_count)
        shown = f"{count:,}" if count is not None else f"about {mantissa:.2f}e{exponent}"
        raise ValueError(
            f"a grid of {n} joints at step {step:g} has {shown} designs, more than the "
            f"{MAX_GRID_DESIGNS:,} a sweep accepts; use a coarser step or fewer joints"
        )
    return count


def design_grid(n: int, step: float, total: float = 1.0) -> NDArray[np.float64]:
    """All link-length vectors on a grid of ``step`` whose entries sum to ``total``.

    Lengths are ``total * c / N`` for the integer compositions ``c`` of ``N = total/step``
    into ``n`` non-negative parts (zero-length links included), in lexicographic order of
    ``(l_1, l_2, ...)``. Section IV uses ``n = 3``, ``step = 0.02``: 1,326 designs.

    Parameters
    ----------
    n : int
        Number of links, at least 3.
    step : float
        Grid increment; ``total / step`` must be a whole number.
    total : float
        Sum of the link lengths.

    Returns
    -------
    ndarray, shape (C(N + n - 1, n - 1), n)

    Examples
    --------
    >>> design_grid(3, 0.02).shape
    (1326, 3)
    >>> design_grid(3, 0.5).tolist()  # doctest: +NORMALIZE_WHITESPACE
    [[0.0, 0.0, 1.0], [0.0, 0.5, 0.5], [0.0, 1.0, 0.0],
     [0.5, 0.0, 0.5], [0.5, 0.5, 0.0], [1.0, 0.0, 0.0]]
    """
    count = design_count(n, step, total)
    N = int(round(total / step))
    out = np.empty((count, n), dtype=np.int64)
    row = 0

    def fill(prefix: list[int], left: int, slots: int) -> None:
        nonlocal row
        if slots == 1:
            out[row, :-1] = prefix
            out[row, -1] = left
            row += 1
            return
        for c in range(left + 1):
            fill(prefix + [c], left - c, slots - 1)

    fill([], N, n)
    return out * (total / N)


def workspace_annulus(link_lengths: ArrayLike) -> tuple[float, float]:
    """Inner and outer radius of the reachable workspace of a planar nR arm (no limits).

    Examples
    --------
    >>> workspace_annulus([0.3, 0.3, 0.4])
    (0.0, 1.0)
    >>> [round(r, 12) for r in workspace_annulus([0.7, 0.2, 0.1])]
    [0.4, 1.0]
    """
    lengths = check_vector(link_lengths, name="link_lengths")
    total = float(lengths.sum())
    return max(0.0, 2.0 * float(lengths.max()) - total), total


def workspace_points(
    link_lengths: ArrayLike,
    count: int,
    sampling: str = "sunflower",
    seed: int | np.random.Generator | None = 0,
) -> NDArray[np.float64]:
    """Points sampled uniformly by area in the reachable annulus ``r_min <= |x| <= r_max``.

    ``"sunflower"`` (default, deterministic): point ``k`` has radius
    ``sqrt(r_min^2 + (k + 1/2)/count * (r_max^2 - r_min^2))`` and polar angle ``k`` times
    the golden angle, so the radii are equally spaced in area and every radius is distinct.
    ``"random"``: independent uniform-area points from ``seed``.

    Parameters
    ----------
    link_lengths : array_like, shape (n,)
    count : int
        Number of points (Section IV: 5000).
    sampling : {"sunflower", "random"}
    seed : int or numpy.random.Generator, optional
        Only used by ``"random"``.

    Returns
    -------
    ndarray, shape (count, 2)
        Points in the base frame, ordered by increasing radius.

    Examples
    --------
    >>> p = workspace_points([0.3, 0.3, 0.4], 4)
    >>> np.round(np.hypot(p[:, 0], p[:, 1]) ** 2, 6).tolist()
    [0.125, 0.375, 0.625, 0.875]
    """
    count = check_count(count, "count (workspace points)")
    if sampling not in SAMPLINGS:
        raise ValueError(f"sampling must be one of {SAMPLINGS}, got {sampling!r}")
    r_min, r_max = workspace_annulus(link_lengths)
    if sampling == "sunflower":
        u, cos, sin = _sunflower(count)
    else:
        rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        u = np.sort(rng.random(count))
        angle = rng.random(count) * 2 * np.pi
        cos, sin = np.cos(angle), np.sin(angle)
    radius = np.sqrt(r_min**2 + u * (r_max**2 - r_min**2))
    return np.stack([radius * cos, radius * sin], axis=-1)


@lru_cache(maxsize=4)
def _sunflower(count: int) -> tuple[NDArray[np.float64], ...]:
    """Area fractions and direction cosines of the sunflower pattern (shared by designs)."""
    u = (np.arange(count) + 0.5) / count
    angle = np.mod(np.arange(count) * GOLDEN_ANGLE, 2 * np.pi)
    out = (u, np.cos(angle), np.sin(angle))
    for a in out:
        a.setflags(write=False)
    return out


def planar_joint_positions(link_lengths: ArrayLike, theta: ArrayLike) -> NDArray[np.float64]:
    """Positions of the joints and of the end effector.

    Parameters
    ----------
    link_lengths : array_like, shape (n,)
    theta : array_like, shape (..., n)
        Relative joint angles in radians.

    Returns
    -------
    ndarray, shape (..., n + 1, 2)
        Row ``i < n`` is joint ``i`` (0-based); row ``n`` is the end effector.

    Examples
    --------
    >>> planar_joint_positions([1.0, 1.0], [0.0, np.pi / 2]).round(12).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
    """
    lengths = check_vector(link_lengths, name="link_lengths")
    q = check_joint_angles(theta, lengths.size, name="theta")
    phi = np.cumsum(q, axis=-1)
    links = lengths * np.stack([np.cos(phi), np.sin(phi)], axis=-1).swapaxes(-1, -2)
    pos = np.cumsum(links, axis=-1).swapaxes(-1, -2)
    zero = np.zeros(pos.shape[:-2] + (1, 2))
    return np.concatenate([zero, pos], axis=-2)


def planar_jacobian(link_lengths: ArrayLike, theta: ArrayLike) -> NDArray[np.float64]:
    """Positioning Jacobian of a planar nR arm; column ``i`` is ``z x (p_e - p_i)``.

    Parameters
    ----------
    link_lengths : array_like, shape (n,)
    theta : array_like, shape (..., n)

    Returns
    -------
    ndarray, shape (..., 2, n)

    Examples
    --------
    >>> (planar_jacobian([1.0, 1.0], [0.0, np.pi / 2]).round(12) + 0.0).tolist()
    [[-1.0, -1.0], [1.0, 0.0]]
    """
    pos = planar_joint_positions(link_lengths, theta)
    rel = pos[..., -1:, :] - pos[..., :-1, :]
    return np.stack([-rel[..., 1], rel[..., 0]], axis=-2)


def sigma_min_from_gram(trace: ArrayLike, det: ArrayLike) -> NDArray[np.float64]:
    """Smallest singular value of a 2 x k matrix from the trace and determinant of its Gram.

    Parameters
    ----------
    trace, det : array_like, broadcastable
        ``trace(J J^T)`` and ``det(J J^T)`` (``det`` slightly negative from rounding is
        treated as zero).

    Returns
    -------
    ndarray
        ``sigma_min = (sqrt(t + 2 sqrt(det)) - sqrt(t - 2 sqrt(det))) / 2``.

    Examples
    --------
    >>> float(sigma_min_from_gram(1.0 + 4.0, (1.0 * 2.0) ** 2))  # columns (1, 0), (0, 2)
    1.0
    """
    t = np.asarray(trace, dtype=float)
    s = 2.0 * np.sqrt(np.maximum(np.asarray(det, dtype=float), 0.0))
    return 0.5 * (np.sqrt(t + s) - np.sqrt(np.maximum(t - s, 0.0)))
