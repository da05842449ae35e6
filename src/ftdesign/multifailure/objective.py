"""The k-failure fault-tolerance objectives on isotropic Jacobians, exact and smoothed.

An isotropic Jacobian is ``J = sigma Q`` with orthonormal rows, ``Q Q^T = I`` (``m x n``).
Complete ``Q`` to an orthogonal matrix ``[Q; N^T]``; ``N`` (``n x r``, ``r = n - m``) is
an orthonormal null-space basis. Its columns ``S`` are orthonormal, so
``Q_S^T Q_S + N_S N_S^T = I_k`` for the ``k`` failed joints ``S``, and the Gram matrix of
the remaining columns is ``Q_R Q_R^T = I - Q_S Q_S^T``. Hence, for every failure set,

    sigma_min(J without S) = sigma sqrt(1 - ||Q_S||_2^2) = sigma sigma_min(N_S),

where ``N_S`` is the ``k x r`` block of the null-space rows of the failed joints. For
``k = 1`` this is eq. (27), ``sigma ||n_i||``; for ``k >= 2`` the angles between the rows
``n_i, i in S`` matter too (Section III.D.2). The objective therefore needs only ``k x k``
eigenvalue problems, on the smaller of the two frames: ``X = N`` (``p = r``) when
``r <= m``, else ``X = Q^T`` (``p = m``).

Two objectives are offered, both over the failure sets that can occur (``w_S > 0``):

- ``"weighted"``: ``F = sum_S w_S sigma_min(S)``, eq. (3) with the set weights of
  :func:`ftdesign.probabilities.failure_set_weights`;
- ``"worst"``: ``min_S sigma_min(S)`` over the sets with ``w_S > 0``.

Both are non-smooth: ``sigma_min(S)`` has a kink where the smallest two singular values
of a reduced Jacobian cross, and the worst case has one where two sets tie. The smoothed
objective replaces each minimum by a soft minimum ``-mu log sum exp(-s / mu)``, which is
smooth, lies below the minimum by at most ``mu log(count)`` and tends to it as
``mu -> 0``; the optimizer follows a decreasing sequence of ``mu``. Where no minimum is
taken (``k = 1`` with the weighted objective) the smoothed objective is the exact one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_failures, check_probabilities, check_sigma, check_task_dim
from ..probabilities import failure_set_weights, failure_sets, normalized_weights
from ..tolerances import FLOOR_SIGMA_SQUARED

__all__ = [
    "OBJECTIVE_KINDS",
    "FailureObjective",
    "check_failure_problem",
    "check_objective_kind",
    "isotropic_post_failure_sigma_min",
]

#: The objectives: weighted sum (eq. 3 over k-sets) and worst case (max-min).
OBJECTIVE_KINDS = ("weighted", "worst")


def check_objective_kind(kind: str, name: str = "objective") -> str:
    """Validate an objective name, one of :data:`OBJECTIVE_KINDS`.

    Examples
    --------
    >>> check_objective_kind("worst")
    'worst'
    """
    if not isinstance(kind, str):
        raise TypeError(f"{name} must be one of {list(OBJECTIVE_KINDS)}, got {kind!r}")
    if kind not in OBJECTIVE_KINDS:
        raise ValueError(f"{name} must be one of {list(OBJECTIVE_KINDS)}, got {kind!r}")
    return kind


def check_failure_problem(
    task_dim: int,
    probabilities: ArrayLike,
    failures: int,
    *,
    objective: str = "weighted",
    sigma: float = 1.0,
) -> tuple[NDArray[np.float64], int, int, str, float]:
    """Validate a ``k``-failure design problem, as the design functions take it.

    Parameters
    ----------
    task_dim : int
        Task dimension ``m``.
    probabilities : array_like, shape (n,)
        Joint failure probabilities (:func:`~ftdesign.checks.check_probabilities`).
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - m``.
    objective : {"weighted", "worst"}
    sigma : float
        Singular value of the isotropic Jacobian, > 0.

    Returns
    -------
    p : ndarray, shape (n,)
    m, k : int
    kind : str
    sigma : float

    Examples
    --------
    >>> p, m, k, kind, s = check_failure_problem(2, [1, 1, 1, 1], 2, objective="worst")
    >>> p.size, m, k, kind, s
    (4, 2, 2, 'worst', 1.0)
    """
    p = check_probabilities(probabilities)
    m = check_task_dim(task_dim, p.size)
    k = check_failures(failures, p.size, m)
    return p, m, k, check_objective_kind(objective), check_sigma(sigma)


def isotropic_post_failure_sigma_min(Q: ArrayLike, failures: int = 2) -> NDArray[np.float64]:
    """Post-failure ``sigma_min`` of ``Q`` with orthonormal rows, from ``k x k`` problems.

    Uses ``sigma_min(Q without S) = sqrt(1 - ||Q_S||_2^2)`` (module docstring); equals
    :func:`ftdesign.measures.post_failure_sigma_min` for such ``Q`` and is cheaper when
    ``k`` is small.

    Parameters
    ----------
    Q : array_like, shape (..., m, n)
        Rows orthonormal (``Q Q^T = I``); scale the result by ``sigma`` for ``sigma Q``.
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - m``.

    Returns
    -------
    ndarray, shape (..., C(n, k))
        In the order of :func:`ftdesign.probabilities.failure_sets`.

    Examples
    --------
    >>> th = np.radians([0, 45, 90, 135])
    >>> Q = np.vstack([np.cos(th), np.sin(th)]) / np.sqrt(2)
    >>> isotropic_post_failure_sigma_min(Q, 2).round(6).tolist()
    [0.382683, 0.707107, 0.382683, 0.382683, 0.707107, 0.382683]
    """
    Q = np.asarray(Q, dtype=float)
    m, n = Q.shape[-2:]
    k = check_failures(failures, n, m)
    sets = failure_sets(n, k)
    Qs = np.moveaxis(Q[..., sets], -3, -2)  # (..., s, m, k)
    G = np.swapaxes(Qs, -1, -2) @ Qs  # (..., s, k, k)
    lam = np.linalg.eigvalsh(G)[..., -1]
    return np.sqrt(np.clip(1.0 - lam, 0.0, None))


@dataclass(frozen=True)
class FailureObjective:
    """The k-failure objective of an ``m x n`` isotropic Jacobian, as a function of a frame.

    Build it with :meth:`from_problem`. Values are for ``sigma = 1``; a Jacobian
    ``sigma Q`` has ``sigma`` times the value.

    Attributes
    ----------
    task_dim, n, failures : int
        ``m``, ``n`` and ``k``.
    kind : {"weighted", "worst"}
    sets : ndarray of int, shape (s, k)
        0-based failure sets that can occur (``w_S > 0``).
    weights : ndarray, shape (s,)
        Their weights (summing to one).
    frame : {"null", "range"}
        Whether the optimized frame ``X`` is the null-space basis ``N`` (``p = n - m``) or
        ``Q^T`` (``p = m``).
    """

    task_dim: int
    n: int
    failures: int
    kind: str
    sets: NDArray[np.intp]
    weights: NDArray[np.float64]
    frame: str

    @classmethod
    def from_problem(
        cls, task_dim: int, probabilities: ArrayLike | None, failures: int, kind: str,
        n: int | None = None,
    ) -> FailureObjective:
        """Objective for joint failure probabilities (``None``: equal, then give ``n``).

        Examples
        --------
        >>> obj = FailureObjective.from_problem(2, [1, 0, 1, 0], 2, "weighted")
        >>> obj.sets.tolist(), obj.weights.tolist()
        ([[0, 2]], [1.0])
        """
        if probabilities is None:
            if n is None:
                raise ValueError("give n when probabilities is None")
            p = None
        else:
            p = check_probabilities(probabilities)
            n = p.size
        m = check_task_dim(task_dim, n)
        k = check_failures(failures, n, m)
        kind = check_objective_kind(kind)
        sets = failure_sets(n, k)
        w = failure_set_weights(p, n, k)
        keep = w > 0
        frame = "null" if n - m <= m else "range"
        return cls(m, int(n), k, kind, sets[keep], normalized_weights(w[keep]), frame)

    @property
    def frame_dim(self) -> int:
        """Columns ``p`` of the optimized frame."""
        return self.n - self.task_dim if self.frame == "null" else self.task_dim

    def _gram(self, X: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        Xs = X[:, self.sets, :]  # (B, s, k, p)
        P = Xs @ np.swapaxes(Xs, -1, -2)  # (B, s, k, k)
        H = P if self.frame == "null" else np.eye(self.failures) - P
        return Xs, H

    def set_sigma_min(self, X: ArrayLike) -> NDArray[np.float64]:
        """Exact ``sigma_min`` after each failure set that can occur, for ``sigma = 1``.

        Parameters
        ----------
        X : array_like, shape (B, n, p)
            Frames with orthonormal columns.

        Returns
        -------
        ndarray, shape (B, s)
        """
        _, H = self._gram(np.asarray(X, dtype=float))
        return np.sqrt(np.clip(np.linalg.eigvalsh(H)[..., 0], 0.0, None))

    def value(self, X: ArrayLike) -> NDArray[np.float64]:
        """Exact objective for ``sigma = 1``, shape (B,)."""
        s = self.set_sigma_min(X)
        return s @ self.weights if self.kind == "weighted" else s.min(axis=-1)

    def smoothed(
        self, X: NDArray[np.float64], mu: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Smoothed objective and its Euclidean gradient with respect to ``X``.

        Parameters
        ----------
        X : ndarray, shape (B, n, p)
        mu : float
            Smoothing width (> 0); the soft minimum lies within ``mu log(count)`` below
            the minimum.

        Returns
        -------
        f : ndarray, shape (B,)
        G : ndarray, shape (B, n, p)
        """
        Xs, H = self._gram(X)
        lam, V = _eigh_small(H)  # ascending, (B, s, k), (B, s, k, k)
        sv = np.sqrt(np.clip(lam, FLOOR_SIGMA_SQUARED, None))
        if self.kind == "weighted":
            if self.failures == 1:
                f_set, pi = sv[..., 0], np.ones_like(sv)
            else:
                f_set, pi = _softmin(sv, mu, axis=-1)
            f = f_set @ self.weights
            coef = pi * self.weights[:, None]  # d f / d sv, (B, s, k)
        else:
            B, s, k = sv.shape
            f, pi = _softmin(sv.reshape(B, s * k), mu, axis=-1)
            coef = pi.reshape(B, s, k)
        # d sv_j / d H = v_j v_j^T / (2 sv_j); d <M, H> / d X_S = +-2 M X_S.
        M = (V * (coef / sv)[..., None, :]) @ np.swapaxes(V, -1, -2)
        dXs = M @ Xs if self.frame == "null" else -(M @ Xs)
        B, s, k, p = dXs.shape
        # Scatter the rows back to the joints (a joint in several sets adds up).
        G = self._incidence @ dXs.reshape(B, s * k, p)
        return f, G

    @cached_property
    def _incidence(self) -> NDArray[np.float64]:
        """``E`` of shape ``(n, s k)`` with ``E[j, (S, i)] = 1`` when ``S[i] = j``."""
        E = np.zeros((self.n, self.sets.size))
        E[self.sets.ravel(), np.arange(self.sets.size)] = 1.0
        return E

    def jacobian(self, X: ArrayLike) -> NDArray[np.float64]:
        """The ``m x n`` Jacobians with orthonormal rows described by frames ``X``.

        The task frame is fixed canonically: the leading ``m x m`` block of the result is
        upper triangular with a non-negative diagonal where that block is non-singular
        (the first joint's column points along the first task axis, and so on).

        Parameters
        ----------
        X : array_like, shape (B, n, p)

        Returns
        -------
        ndarray, shape (B, m, n)
        """
        X = np.asarray(X, dtype=float)
        if self.frame == "range":
            Q = np.swapaxes(X, -1, -2)
        else:
            full, _ = np.linalg.qr(X, mode="complete")  # (B, n, n)
            Q = np.swapaxes(full[..., self.frame_dim:], -1, -2)
        return canonical_task_frame(Q)

    def frame_of(self, J: ArrayLike) -> NDArray[np.float64]:
        """The frames ``X`` of isotropic Jacobians ``J`` (any ``sigma``), shape (B, n, p).

        Parameters
        ----------
        J : array_like, shape (B, m, n)
        """
        J = np.asarray(J, dtype=float)
        _, _, vh = np.linalg.svd(J, full_matrices=True)
        m = self.task_dim
        X = vh[..., m:, :] if self.frame == "null" else vh[..., :m, :]
        return np.swapaxes(X, -1, -2).copy()


def canonical_task_frame(Q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotate the task frame of ``Q`` (shape (..., m, n)) so its first block is triangular.

    The rotation is the orthogonal factor of a QR decomposition of ``Q[..., :m]`` (or a
    reflection of it: the sign of each row makes the diagonal non-negative), so the rows
    stay orthonormal and every post-failure singular value is unchanged.
    """
    m = Q.shape[-2]
    U, R = np.linalg.qr(Q[..., :m])
    d = np.sign(np.diagonal(R, axis1=-2, axis2=-1))
    d[d == 0] = 1.0
    return d[..., :, None] * (np.swapaxes(U, -1, -2) @ Q)


def _eigh_small(H: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Eigen-decomposition of a stack of small symmetric matrices, ascending.

    ``1 x 1`` and ``2 x 2`` stacks use the closed form (``numpy.linalg.eigh`` costs about a
    microsecond per tiny matrix); larger ones call ``eigh``.
    """
    k = H.shape[-1]
    if k == 1:
        return H[..., 0], np.ones_like(H)
    if k > 2:
        return np.linalg.eigh(H)
    a, b, c = H[..., 0, 0], H[..., 1, 1], H[..., 0, 1]
    mean, rad = 0.5 * (a + b), np.hypot(0.5 * (a - b), c)
    phi = 0.5 * np.arctan2(2.0 * c, a - b)  # (cos phi, sin phi): the larger eigenvalue's
    cs, sn = np.cos(phi), np.sin(phi)
    lam = np.stack([mean - rad, mean + rad], axis=-1)
    V = np.stack([np.stack([-sn, cs], axis=-1), np.stack([cs, sn], axis=-1)], axis=-1)
    return lam, V


def _softmin(values: NDArray[np.float64], mu: float, axis: int):
    """Soft minimum ``-mu log sum exp(-v / mu)`` and its weights (a softmax), stably."""
    vmin = values.min(axis=axis, keepdims=True)
    e = np.exp(-(values - vmin) / mu)
    total = e.sum(axis=axis, keepdims=True)
    f = vmin - mu * np.log(total)
    return np.squeeze(f, axis=axis), e / total
