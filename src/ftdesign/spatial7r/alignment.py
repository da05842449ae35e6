"""Comparing two spatial Jacobians up to a rigid rotation and column signs.

Two 7R Jacobians describe the same robot family when one is the other seen from a rotated
world frame (the same rotation applied to the ``v`` rows and to the ``omega`` rows) with
some joint directions reversed (column sign flips). :func:`align_jacobians` finds the
rotation by orthogonal Procrustes (Kabsch, with ``det R = +1``) over the sign patterns and
reports the remaining difference; used to compare a computed design with eq. (24).

Mirror images need no separate search: the point reflection ``-I`` applied to both blocks
is the same as flipping every column, so an improper rotation ``-R`` is covered by the
proper rotation ``R`` with the complementary sign pattern.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Alignment", "align_jacobians"]


@dataclass(frozen=True)
class Alignment:
    """Result of :func:`align_jacobians`.

    Attributes
    ----------
    rotation : ndarray, shape (3, 3)
        Proper rotation ``R`` applied to both blocks of ``J``.
    signs : ndarray, shape (n,)
        Column signs (+1/-1) applied to ``J``.
    aligned : ndarray, shape (6, n)
        ``blockdiag(R, R) @ J @ diag(signs)``.
    max_abs_gap : float
        ``max |aligned - reference|``.
    rms_gap : float
        Root mean square of ``aligned - reference``.
    """

    rotation: NDArray[np.float64]
    signs: NDArray[np.float64]
    aligned: NDArray[np.float64]
    max_abs_gap: float
    rms_gap: float


def _kabsch(A: NDArray[np.float64], B: NDArray[np.float64]) -> NDArray[np.float64]:
    """Proper rotation R minimizing ||R A - B||_F for 3 x k matrices."""
    U, _, Vt = np.linalg.svd(B @ A.T)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def align_jacobians(J: ArrayLike, reference: ArrayLike) -> Alignment:
    """Best rotation and column signs mapping ``J`` onto ``reference`` (least squares).

    All ``2^n`` sign patterns are tried (128 for seven joints), each with its Procrustes
    rotation of the stacked ``[v, omega]`` blocks.

    Parameters
    ----------
    J, reference : array_like, shape (6, n)

    Returns
    -------
    Alignment

    Examples
    --------
    >>> J = np.vstack([np.eye(3), np.eye(3)])[:, :3]
    >>> R = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])
    >>> ref = np.vstack([R @ J[:3], R @ J[3:]]) * [1, -1, 1]
    >>> round(align_jacobians(J, ref).max_abs_gap, 12)
    0.0
    """
    A = np.asarray(J, dtype=float)
    B = np.asarray(reference, dtype=float)
    if A.shape != B.shape or A.shape[0] != 6:
        raise ValueError(
            f"J and reference must both have shape (6, n), got {A.shape} and {B.shape}"
        )
    n = A.shape[1]
    Bs = np.hstack([B[:3], B[3:]])
    best: Alignment | None = None
    for pattern in itertools.product((1.0, -1.0), repeat=n):
        s = np.array(pattern)
        As = A * s
        R = _kabsch(np.hstack([As[:3], As[3:]]), Bs)
        aligned = np.vstack([R @ As[:3], R @ As[3:]])
        diff = aligned - B
        rms = float(np.sqrt(np.mean(diff**2)))
        if best is None or rms < best.rms_gap:
            best = Alignment(R, s, aligned, float(np.max(np.abs(diff))), rms)
    assert best is not None
    return best
