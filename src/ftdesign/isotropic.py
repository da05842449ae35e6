"""Isotropic Jacobians with a prescribed null space (Section III.A.2 and III.D.1).

For one degree of redundancy the construction of eq. (18) (as corrected in the reading
notes) gives an ``(n - 1) x n`` Jacobian with ``J J^T = sigma^2 I`` whose null vector is
``+w / ||w||``. For several degrees of redundancy :func:`isotropic_frame` solves the
Schur-Horn-type problem exactly: starting from ``U = I`` it applies at most ``n - 1``
plane rotations to the columns of an orthogonal matrix until its last ``n - m`` rows have
the prescribed column norms ``nu_i``; those rows are then an orthonormal null-space basis
of the first ``m`` rows, whose column norms are ``sqrt(1 - nu_i^2)``. This is the Chan-Li / Givens
algorithm for matrices with prescribed diagonal and spectrum (Dhillon, Heath, Sustik and
Tropp, SIAM J. Matrix Anal. Appl. 27(1), 2005), applied to the projector ``J^T J``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import check_probabilities, check_sigma, check_task_dim, check_vector, check_weights
from .display import displayed
from .nullspace import optimal_null_space_row_norms
from .probabilities import weights_from_probabilities
from .tolerances import ATOL_ROW_NORMS, ATOL_ROW_NORMS_SUM

__all__ = [
    "IsotropicDesign",
    "isotropic_jacobian",
    "isotropic_design",
    "isotropic_jacobian_eq18",
    "isotropic_frame",
]


def isotropic_jacobian_eq18(weights: ArrayLike, sigma: float = 1.0) -> NDArray[np.float64]:
    """The isotropic ``(n-1) x n`` Jacobian of eq. (18) with null vector ``+w/||w||``.

    The weights are sorted ascending (columns permuted with them); with
    ``S_p = w_p^2 + ... + w_n^2`` row ``p`` (1-based, ``p = 1..n-1``) of the permuted matrix
    has ``j_pq = 0`` for ``q < p``, ``j_pp = -sqrt(S_{p+1}/S_p)`` and
    ``j_pq = w_p w_q / sqrt(S_p S_{p+1})`` for ``q > p``. The result is scaled by ``sigma``
    and its columns are permuted back.

    Parameters
    ----------
    weights : array_like, shape (n,)
        Non-negative weights (any scale, not all zero).
    sigma : float
        Singular value of the result.

    Returns
    -------
    ndarray, shape (n - 1, n)

    Examples
    --------
    >>> isotropic_jacobian_eq18([0, 0, 1]).tolist()
    [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]
    """
    w = check_weights(weights)
    s = check_sigma(sigma)
    n = w.size
    if n < 2:
        raise ValueError(f"weights must have at least 2 entries, got {n}")
    order = np.argsort(w, kind="stable")
    ws = w[order]
    S = np.cumsum((ws**2)[::-1])[::-1]  # S[p] = sum_{i >= p} ws_i^2 (0-based)
    m = n - 1
    Jp = np.zeros((m, n))
    for p in range(m):
        Jp[p, p] = -np.sqrt(S[p + 1] / S[p])
        Jp[p, p + 1 :] = ws[p] * ws[p + 1 :] / np.sqrt(S[p] * S[p + 1])
    J = np.empty_like(Jp)
    J[:, order] = Jp
    return s * J


def isotropic_frame(
    task_dim: int, row_norms: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Orthonormal ``m x n`` rows whose null-space basis has prescribed row norms.

    Parameters
    ----------
    task_dim : int
        Number of rows ``m``.
    row_norms : array_like, shape (n,)
        Prescribed row norms ``nu_i`` of the ``n x (n - m)`` null-space basis, each in
        [0, 1], with ``sum nu_i^2 = n - m``.

    Returns
    -------
    F : ndarray, shape (m, n)
        Rows orthonormal (``F F^T = I``); column ``i`` has norm ``sqrt(1 - nu_i^2)``.
    N : ndarray, shape (n, n - m)
        Orthonormal null-space basis of ``F`` with row norms ``nu``.

    Raises
    ------
    ValueError
        If a norm is outside [0, 1] or the squares do not sum to ``n - m``.

    Examples
    --------
    >>> F, N = isotropic_frame(3, [0.5, 0.5, 0.5, 0.5, 1.0])
    >>> bool(np.allclose(F @ F.T, np.eye(3)))
    True
    >>> np.linalg.norm(N, axis=1).round(12).tolist()
    [0.5, 0.5, 0.5, 0.5, 1.0]
    """
    nu = check_vector(row_norms, name="row_norms")
    n = nu.size
    m = check_task_dim(task_dim, n)
    r = n - m
    if np.any(nu < -ATOL_ROW_NORMS) or np.any(nu > 1 + ATOL_ROW_NORMS):
        raise ValueError(f"row_norms must lie in [0, 1], got {nu.tolist()}")
    if abs(np.sum(nu**2) - r) > ATOL_ROW_NORMS_SUM:
        raise ValueError(
            f"row_norms must have squares summing to n - m = {r}, got {np.sum(nu**2):.12g}"
        )
    # Work on the null-space rows U[m:], whose squared column norms must become nu^2, and
    # fix the smallest targets first: a rotation then sets a small norm to full relative
    # accuracy (working with 1 - nu^2, or fixing small targets last, would round it away).
    # Columns not yet fixed stay mutually orthogonal in U[m:] (true at U = I, and a plane
    # rotation of two of them leaves their inner products with the others zero), which is
    # what makes the closed-form angle below exact.
    target = np.clip(nu**2, 0.0, 1.0)
    U = np.eye(n)
    diag = np.r_[np.zeros(m), np.ones(r)]  # current squared column norms of U[m:]
    unfixed = list(range(n))
    joint_of_position = np.empty(n, dtype=int)
    for joint in np.argsort(target, kind="stable"):
        t = target[joint]
        if len(unfixed) == 1:
            p = unfixed[0]
        else:
            below = [i for i in unfixed if diag[i] <= t]
            p = (max(below, key=lambda i: diag[i]) if below
                 else min(unfixed, key=lambda i: diag[i]))  # rounding: t below them all
            if diag[p] != t:
                above = [i for i in unfixed if i != p and diag[i] >= t]
                q = (min(above, key=lambda i: diag[i]) if above
                     else max((i for i in unfixed if i != p), key=lambda i: diag[i]))
                _rotate_to(U, m, p, q, t, diag)
        unfixed.remove(p)
        joint_of_position[p] = joint
    out = np.empty_like(U)
    out[:, joint_of_position] = U
    return out[:m].copy(), out[m:].T.copy()


def _rotate_to(U: NDArray[np.float64], m: int, p: int, q: int, t: float,
               diag: NDArray[np.float64]) -> None:
    """Rotate columns ``p, q`` of ``U`` so that ``||U[m:, p]||^2 = t``; update ``diag``.

    The columns are orthogonal in ``U[m:]`` and ``diag[p] <= t <= diag[q]``, so the angle
    has the closed form ``sin^2 = (t - a) / (c - a)``.
    """
    a, c = diag[p], diag[q]
    span = c - a
    s2 = min(max((t - a) / span, 0.0), 1.0) if span > 0 else 0.0
    sn, cs = np.sqrt(s2), np.sqrt((c - t) / span if span > 0 else 1.0)
    cs = min(cs, 1.0)
    up, uq = U[:, p].copy(), U[:, q].copy()
    U[:, p] = cs * up + sn * uq
    U[:, q] = -sn * up + cs * uq
    diag[p] = t
    diag[q] = a + c - t


@displayed("isotropic_design")
@dataclass(frozen=True)
class IsotropicDesign:
    """An optimally fault-tolerant isotropic Jacobian and its null space.

    Attributes
    ----------
    jacobian : ndarray, shape (m, n)
        ``J J^T = sigma^2 I``.
    null_space : ndarray, shape (n, n - m)
        Orthonormal null-space basis.
    probabilities : ndarray, shape (n,)
    weights : ndarray, shape (n,)
        Normalized weights of eq. (4).
    row_norms : ndarray, shape (n,)
        Row norms of ``null_space`` (eq. 15 / 29).
    sigma : float
    post_failure_sigma_min : ndarray, shape (n,)
        ``sigma * row_norms``: the smallest singular value after each single failure.
    fault_tolerance : float
        ``F`` of eq. (3), equal to the optimum ``sigma * sum w_i nu_i``.
    """

    jacobian: NDArray[np.float64]
    null_space: NDArray[np.float64]
    probabilities: NDArray[np.float64]
    weights: NDArray[np.float64]
    row_norms: NDArray[np.float64]
    sigma: float
    post_failure_sigma_min: NDArray[np.float64]
    fault_tolerance: float

    def to_dict(self) -> dict:
        """JSON-ready dictionary: ``task_dim`` (``m``), ``sigma``, ``probabilities``,
        ``weights``, ``jacobian``, ``null_space``, ``null_space_row_norms``,
        ``singular_values`` (of ``jacobian``, descending: all ``sigma`` to rounding),
        ``post_failure_sigma_min`` and ``fault_tolerance``.

        Examples
        --------
        >>> d = isotropic_design(2, [1, 1, 1]).to_dict()
        >>> d["task_dim"], [round(x, 6) for x in d["null_space_row_norms"]]
        (2, [0.57735, 0.57735, 0.57735])
        """
        return {
            "task_dim": int(self.jacobian.shape[0]),
            "sigma": self.sigma,
            "probabilities": self.probabilities.tolist(),
            "weights": self.weights.tolist(),
            "jacobian": self.jacobian.tolist(),
            "null_space": self.null_space.tolist(),
            "null_space_row_norms": self.row_norms.tolist(),
            "singular_values": np.linalg.svd(self.jacobian, compute_uv=False).tolist(),
            "post_failure_sigma_min": self.post_failure_sigma_min.tolist(),
            "fault_tolerance": self.fault_tolerance,
        }


def isotropic_design(
    task_dim: int, probabilities: ArrayLike, sigma: float = 1.0
) -> IsotropicDesign:
    """Optimally fault-tolerant isotropic Jacobian for given failure probabilities.

    Parameters
    ----------
    task_dim : int
        Task dimension ``m``; the number of joints ``n`` is ``len(probabilities)``.
    probabilities : array_like, shape (n,)
        Joint failure probabilities (eq. 4 normalizes them).
    sigma : float
        Singular value of the Jacobian, default 1.

    Returns
    -------
    IsotropicDesign

    Examples
    --------
    >>> d = isotropic_design(2, [1/3, 1/3, 1/3])
    >>> d.post_failure_sigma_min.round(6).tolist()
    [0.57735, 0.57735, 0.57735]
    """
    p = check_probabilities(probabilities)
    n = p.size
    m = check_task_dim(task_dim, n)
    s = check_sigma(sigma)
    w = weights_from_probabilities(p)
    r = n - m
    nu = optimal_null_space_row_norms(w, r)
    if r == 1:
        J = isotropic_jacobian_eq18(w, s)
        N = (w / np.linalg.norm(w))[:, None]
    else:
        F, N = isotropic_frame(m, nu)
        J = s * F
    post = s * np.linalg.norm(N, axis=1)
    return IsotropicDesign(
        jacobian=J,
        null_space=N,
        probabilities=p,
        weights=w,
        row_norms=nu,
        sigma=s,
        post_failure_sigma_min=post,
        fault_tolerance=float(w @ post),
    )


def isotropic_jacobian(
    task_dim: int, probabilities: ArrayLike, sigma: float = 1.0
) -> NDArray[np.float64]:
    """The Jacobian of :func:`isotropic_design`.

    Parameters
    ----------
    task_dim : int
        Task dimension ``m``.
    probabilities : array_like, shape (n,)
        Joint failure probabilities.
    sigma : float
        Singular value of the Jacobian, default 1.

    Returns
    -------
    ndarray, shape (m, n)
        ``J J^T = sigma^2 I``.

    Examples
    --------
    >>> J = isotropic_jacobian(2, [1, 0, 0])
    >>> J.tolist()
    [[0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
    """
    return isotropic_design(task_dim, probabilities, sigma).jacobian
