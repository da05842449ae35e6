"""Revolute Jacobian columns from joint angles (Section III.C, eq. 20-23).

A revolute joint ``i`` moves the end effector with the twist ``j_i = [v_i; omega_i]``
(eq. 20): ``omega_i`` is the unit joint axis and ``v_i = a_i x p_i`` is orthogonal to it.
Eq. (22) writes such a column with three angles: ``alpha_i`` and ``beta_i`` (azimuth and
elevation of ``omega_i``) and ``gamma_i`` (direction of ``v_i`` in the plane orthogonal to
``omega_i``)::

    omega = [cos a cos b, sin a cos b, sin b]
    v     = ||v|| (cos g e1 + sin g e2),
    e1    = [cos a sin b, sin a sin b, -cos b],   e2 = [sin a, -cos a, 0].

``(e1, e2, omega)`` is a right-handed orthonormal frame, so every such column is revolute.

For an isotropic ``6 x n`` Jacobian ``J J^T = sigma^2 I`` whose angular rows have unit
columns, the trace of the angular block gives ``3 sigma^2 = n``: ``sigma = sqrt(n / 3)``
(``sqrt(7/3)`` for the 7R robot, eq. 21). The columns of ``U = [J / sigma; N^T]`` are unit
vectors, so column ``i`` of ``J`` has ``||j_i||^2 = sigma^2 (1 - nu_i^2)``, where ``nu_i`` is
the norm of row ``i`` of the orthonormal null-space basis ``N``; with ``||omega_i|| = 1``,
``||v_i||^2 = sigma^2 (1 - nu_i^2) - 1``. For ``n = 7`` and ``nu = w / ||w||`` this is
eq. (23), ``||v_i|| = sqrt(4/3 - 7 w_i^2 / (3 sum w^2))``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_vector, short_repr

__all__ = [
    "TASK_DIM",
    "spatial_sigma",
    "linear_velocity_norms",
    "columns_from_angles",
    "column_derivatives",
    "angles_from_columns",
    "revolute_defect",
]

#: Rows of a spatial Jacobian: three linear and three angular velocities.
TASK_DIM = 6


def spatial_sigma(n: int) -> float:
    """Singular value of an isotropic ``6 x n`` revolute Jacobian, ``sqrt(n / 3)``.

    The three angular rows hold ``n`` unit columns, so their squared Frobenius norm is
    ``n``; isotropy makes it ``3 sigma^2`` (eq. 21 for ``n = 7``).

    Parameters
    ----------
    n : int
        Number of joints, ``n >= 7`` (at least one degree of redundancy).

    Returns
    -------
    float

    Examples
    --------
    >>> round(spatial_sigma(7) ** 2, 12)
    2.333333333333
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise TypeError(f"n must be an integer number of joints, got {n!r}")
    if n <= TASK_DIM:
        raise ValueError(
            f"n must exceed the task dimension 6 (a redundant spatial robot), got {n}"
        )
    return float(np.sqrt(n / 3.0))


def linear_velocity_norms(row_norms: ArrayLike) -> NDArray[np.float64]:
    """Norms ``||v_i||`` of the linear parts of an isotropic revolute Jacobian (eq. 23).

    ``||v_i||^2 = sigma^2 (1 - nu_i^2) - 1`` with ``sigma^2 = n / 3``.

    Parameters
    ----------
    row_norms : array_like, shape (n,)
        Row norms ``nu_i`` of the orthonormal null-space basis (for one degree of
        redundancy ``nu = w / ||w||``, eq. 15).

    Returns
    -------
    ndarray, shape (n,)

    Raises
    ------
    ValueError
        If some ``nu_i^2 > 1 - 3 / n``: joint ``i`` would need ``||v_i||^2 < 0``, so no
        revolute isotropic Jacobian has this null space.

    Examples
    --------
    >>> linear_velocity_norms(np.full(7, 1 / np.sqrt(7))).round(12).tolist()
    [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    """
    nu = check_vector(row_norms, name="row_norms")
    n = nu.size
    s2 = spatial_sigma(n) ** 2
    sq = s2 * (1.0 - nu**2) - 1.0
    if np.any(sq < 0):
        bad = np.flatnonzero(sq < 0)
        raise ValueError(
            f"row_norms must satisfy nu_i^2 <= 1 - 3/n = {1 - 3 / n:.6g} for a revolute "
            f"column, got nu^2 = {short_repr(nu[bad] ** 2)} at joints "
            f"{[int(i) + 1 for i in bad]} (1-based)"
        )
    return np.sqrt(sq)


def _frame(angles: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    a, b, g = angles[..., 0], angles[..., 1], angles[..., 2]
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    zero = np.zeros_like(a)
    omega = np.stack([ca * cb, sa * cb, sb], axis=-1)
    e1 = np.stack([ca * sb, sa * sb, -cb], axis=-1)
    e2 = np.stack([sa, -ca, zero], axis=-1)
    return omega, e1, e2, cg[..., None], sg[..., None], ca, sa, cb, sb


def columns_from_angles(angles: ArrayLike, v_norms: ArrayLike) -> NDArray[np.float64]:
    """Revolute Jacobian ``[v; omega]`` from the angles of eq. (22).

    Parameters
    ----------
    angles : array_like, shape (..., n, 3)
        ``(alpha_i, beta_i, gamma_i)`` of each joint, radians.
    v_norms : array_like, shape (..., n)
        ``||v_i||`` of each joint (eq. 23).

    Returns
    -------
    ndarray, shape (..., 6, n)
        Rows ``[v; omega]``, one column per joint.

    Examples
    --------
    >>> (columns_from_angles([[0.0, np.pi / 2, 0.0]], [2.0]).round(12) + 0.0).tolist()
    [[2.0], [0.0], [0.0], [0.0], [0.0], [1.0]]
    """
    th = np.asarray(angles, dtype=float)
    s = np.asarray(v_norms, dtype=float)
    omega, e1, e2, cg, sg, *_ = _frame(th)
    v = s[..., None] * (cg * e1 + sg * e2)
    return np.swapaxes(np.concatenate([v, omega], axis=-1), -1, -2)


def column_derivatives(angles: ArrayLike, v_norms: ArrayLike) -> NDArray[np.float64]:
    """Derivatives of each column of eq. (22) with respect to its three angles.

    Parameters
    ----------
    angles : array_like, shape (n, 3)
    v_norms : array_like, shape (n,)

    Returns
    -------
    ndarray, shape (n, 3, 6)
        ``out[i, k]`` is ``d j_i / d angles[i, k]``.
    """
    th = np.asarray(angles, dtype=float)
    s = np.asarray(v_norms, dtype=float)[..., None]
    omega, e1, e2, cg, sg, ca, sa, cb, sb = _frame(th)
    zero = np.zeros_like(ca)
    # d/d alpha: omega -> [-sa cb, ca cb, 0]; e1 -> [-sa sb, ca sb, 0]; e2 -> [ca, sa, 0].
    d_omega_a = np.stack([-sa * cb, ca * cb, zero], axis=-1)
    d_e1_a = np.stack([-sa * sb, ca * sb, zero], axis=-1)
    d_e2_a = np.stack([ca, sa, zero], axis=-1)
    # d/d beta: omega -> -e1 ... precisely [-ca sb, -sa sb, cb] = -e1; e1 -> omega; e2 -> 0.
    d_omega_b = -e1
    d_e1_b = omega
    v_a = s * (cg * d_e1_a + sg * d_e2_a)
    v_b = s * (cg * d_e1_b)
    v_g = s * (-sg * e1 + cg * e2)
    zeros3 = np.zeros_like(omega)
    da = np.concatenate([v_a, d_omega_a], axis=-1)
    db = np.concatenate([v_b, d_omega_b], axis=-1)
    dg = np.concatenate([v_g, zeros3], axis=-1)
    return np.stack([da, db, dg], axis=-2)


def angles_from_columns(J: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Invert eq. (22): angles and ``||v_i||`` of revolute columns.

    Parameters
    ----------
    J : array_like, shape (6, n)
        Columns ``[v; omega]`` with unit ``omega_i`` and ``v_i`` orthogonal to it (not
        checked here; see :func:`revolute_defect`).

    Returns
    -------
    angles : ndarray, shape (n, 3)
    v_norms : ndarray, shape (n,)

    Examples
    --------
    >>> th, s = angles_from_columns([[2.0], [0.0], [0.0], [0.0], [0.0], [1.0]])
    >>> th.round(12).tolist(), s.tolist()
    ([[0.0, 1.570796326795, 0.0]], [2.0])
    """
    A = np.asarray(J, dtype=float)
    v, omega = A[:3].T, A[3:].T
    omega = omega / np.linalg.norm(omega, axis=1, keepdims=True)
    beta = np.arcsin(np.clip(omega[:, 2], -1.0, 1.0))
    alpha = np.arctan2(omega[:, 1], omega[:, 0])
    th = np.stack([alpha, beta, np.zeros_like(alpha)], axis=1)
    _, e1, e2, *_ = _frame(th)
    s = np.linalg.norm(v, axis=1)
    gamma = np.arctan2(np.sum(v * e2, axis=1), np.sum(v * e1, axis=1))
    th[:, 2] = gamma
    return th, s


def revolute_defect(J: ArrayLike) -> float:
    """Largest violation of the revolute conditions ``||omega_i|| = 1``, ``v_i . omega_i = 0``.

    Parameters
    ----------
    J : array_like, shape (6, n)

    Returns
    -------
    float

    Examples
    --------
    >>> revolute_defect([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 1.0], [1.0, 0.0]])
    0.0
    """
    A = np.asarray(J, dtype=float)
    v, omega = A[:3], A[3:]
    return float(max(np.max(np.abs(np.linalg.norm(omega, axis=0) - 1.0)),
                     np.max(np.abs(np.sum(v * omega, axis=0)))))
