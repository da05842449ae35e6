"""Compiled (numba) post-failure singular values: the ``numba`` backend of
:mod:`ftdesign.measures`.

The arithmetic follows the Gram route of :mod:`ftdesign.measures`, fused into one loop
over the Jacobians so that no ``(B, s, m, m)`` stack is ever built. For each Jacobian:

1. ``J`` is divided by a power of two (exact), as in :mod:`ftdesign.measures`, so that its
   largest entry lies in [0.5, 1); every result is multiplied back. Nothing overflows or
   underflows in ``J J^T`` anywhere in the double range.
2. ``G = J J^T = U diag(d) U^T`` (``d`` ascending): Householder reduction to tridiagonal
   form and implicit QR steps (:func:`ftdesign._compiled._kernels.eigh`).
3. Single failures (``k = 1``): the Gram matrix after joint ``i`` locks is the rank-one
   downdate ``G - j_i j_i^T = U (diag(d) - z z^T) U^T`` with ``z = U^T j_i``. Its
   eigenvalues are the roots of the secular equation ``1 - sum_k z_k^2 / (d_k - lambda)
   = 0`` (:mod:`ftdesign._compiled._kernels`): the smallest lies in
   ``[d_1 - ||z||^2, d_1)``, the others between consecutive poles, and components of ``z``
   at the rounding level deflate (their ``d_k`` stays an eigenvalue).
4. ``k >= 2`` simultaneous failures, and all singular values: each reduced Gram matrix
   ``sum_{c not in S} j_c j_c^T`` (a sum, so without cancellation) is diagonalized as in 2.
   With three task rows, ``sigma_min`` alone (any ``k``) comes from the characteristic
   polynomial of ``G - sum_{c in S} j_c j_c^T``: Newton's method rises monotonically to its
   smallest root from ``det / c1`` below it, the deflated quadratic gives the next one, and
   clusters closer than ``RAYLEIGH_GAP`` go to 2 instead.
5. An eigenvalue below ``RAYLEIGH_LEVEL * lambda_max(G)`` is replaced by the Rayleigh
   quotient of the reduced Jacobian at its eigenvector, ``sum_{c not in S} (j_c . v)^2``:
   its error is quadratic in the error of ``v`` and its rounding is that of ``J^T v``, so
   small values keep the accuracy of an SVD instead of the ``eps ||G|| / sigma^2``
   relative error of a Gram eigenvalue. Larger eigenvalues are within ``2e-11`` relative
   already and are used as they are.
6. Where the smallest eigenvalue after a failure falls below ``refine * lambda_max(G)``
   (``RTOL_GRAM_REFINE``), it stays a Rayleigh quotient if it is above
   ``RAYLEIGH_FLOOR * lambda_max`` and ``RAYLEIGH_GAP * lambda_max`` below the next one
   (then its eigenvector is accurate); otherwise the whole set of values is recomputed from
   an SVD of the reduced Jacobian, exactly as the numpy route does. Likewise for the
   singular values of ``J`` itself.

The loop over the stack runs on numba's threads for large stacks
(:func:`ftdesign._compiled._threads.kernel_threads`), in blocks with work arrays of their
own; each Jacobian's arithmetic is the serial loop's, so the values are the same to the
last bit. Compiled without ``fastmath`` (IEEE semantics) and cached on disk. Imported only
when the ``numba`` backend runs (:func:`ftdesign._compiled.resolve_backend`).

References
----------
J. R. Bunch, C. P. Nielsen and D. C. Sorensen, "Rank-one modification of the symmetric
eigenproblem", Numer. Math. 31, 1978.

R.-C. Li, "Solving secular equations stably and efficiently", LAPACK Working Note 89, 1994.
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

from ._kernels import (
    RAYLEIGH_LEVEL,
    failure_set_kernel,
    failure_set_parallel,
    single_failure_kernel,
    single_failure_parallel,
)
from ._threads import kernel_threads

__all__ = ["RAYLEIGH_LEVEL", "evaluate"]


def _keep_masks(n: int, sets: NDArray[np.intp]) -> NDArray[np.bool_]:
    keeps = np.ones((len(sets), n), dtype=bool)
    keeps[np.arange(len(sets))[:, None], sets] = False
    return keeps


def _is_single(n: int, sets: NDArray[np.intp]) -> bool:
    return sets.shape[1] == 1 and len(sets) == n and bool(np.all(sets[:, 0] == np.arange(n)))


def _unit_scale(J: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per matrix, the power of two above its largest ``|entry|`` (1 for a zero matrix),
    shape ``(B, 1, 1)``: the scale of :mod:`ftdesign.measures` and of the kernels."""
    amax = np.max(np.abs(J), axis=(-2, -1), keepdims=True)
    return np.where(amax > 0, np.ldexp(1.0, np.frexp(amax)[1]), 1.0)


def _svd(J: NDArray[np.float64]) -> NDArray[np.float64]:
    """``numpy.linalg.svd`` values of ``J / scale``, times ``scale`` (exact scaling, so the
    answer scales exactly with ``J`` and equals that of the numpy route)."""
    scale = _unit_scale(J)
    return np.linalg.svd(J / scale, compute_uv=False) * scale[..., 0]


def _svd_rows(J: NDArray[np.float64], keeps: NDArray[np.bool_], bi: NDArray[np.intp],
              si: NDArray[np.intp]) -> NDArray[np.float64]:
    """Singular values (descending, padded with zeros to ``m``) of the reduced Jacobians
    ``J[bi]`` without the joints of set ``si``, by ``numpy.linalg.svd`` (the scale is
    that of the whole ``J[bi]``, as in the numpy route)."""
    m = J.shape[1]
    cols = np.stack([np.flatnonzero(row) for row in keeps])  # (s, n - k)
    Jb = J[bi]
    scale = _unit_scale(Jb)
    Jr = np.take_along_axis(Jb / scale, cols[si][:, None, :], axis=-1)
    svr = np.linalg.svd(Jr, compute_uv=False) * scale[..., 0]
    full = np.zeros((len(bi), m))
    full[:, : svr.shape[-1]] = svr
    return full


def evaluate(
    J: NDArray[np.float64], sets: NDArray[np.intp], refine: float, *,
    all_values: bool = True, singular_values: bool = False,
) -> tuple[NDArray[np.float64] | None, NDArray[np.float64]]:
    """Post-failure singular values (and those of ``J``) of a flat stack, compiled.

    Parameters
    ----------
    J : ndarray, shape (B, m, n)
        Checked Jacobians (finite).
    sets : ndarray of int, shape (s, k)
        0-based failure sets (:func:`ftdesign.probabilities.failure_sets`).
    refine : float
        Relative threshold on the smallest eigenvalue below which the values are
        recomputed by an SVD (:data:`ftdesign.tolerances.RTOL_GRAM_REFINE`).
    all_values : bool
        All ``m`` singular values after each failure set, or only the smallest.
    singular_values : bool
        Also the singular values of ``J`` itself.

    Returns
    -------
    sv : ndarray, shape (B, m), or None
        Singular values of ``J``, descending (None unless ``singular_values``).
    values : ndarray, shape (B, s, m) or (B, s)
        Descending singular values after each failure set, or the smallest one.

    Examples
    --------
    >>> import numpy as np
    >>> J = np.array([[[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]])
    >>> sv, smin = evaluate(J, np.array([[0], [1], [2]]), 1e-6, all_values=False,
    ...                     singular_values=True)
    >>> smin.round(6).tolist(), sv.round(6).tolist()
    ([[0.618034, 0.618034, 1.0]], [[1.732051, 1.0]])
    """
    Jf = np.ascontiguousarray(J, dtype=np.float64)
    B, m, n = Jf.shape
    sets = np.asarray(sets, dtype=np.intp)
    keeps = _keep_masks(n, sets)
    s = len(sets)
    vals = np.empty((B, s, m if all_values else 1))
    flag = np.zeros((B, s), dtype=np.bool_)
    sv = np.empty((B, m) if singular_values else (0, m))
    sv_flag = np.zeros(B if singular_values else 0, dtype=np.bool_)
    # single failures by the secular equation, except sigma_min with three task rows,
    # which the characteristic polynomial of each 3 x 3 Gram matrix gives faster
    # (large stacks on numba's threads: the same per-Jacobian arithmetic, the same values)
    with kernel_threads(B) as parallel:
        before = numba.set_parallel_chunksize(1) if parallel else 0  # one block at a time
        try:
            if _is_single(n, sets) and (all_values or m != 3):
                (single_failure_parallel if parallel else single_failure_kernel)(
                    Jf, float(refine), all_values, singular_values, vals, flag, sv, sv_flag)
            else:
                (failure_set_parallel if parallel else failure_set_kernel)(
                    Jf, keeps, float(refine), all_values, singular_values, vals, flag, sv,
                    sv_flag)
        finally:
            if parallel:
                numba.set_parallel_chunksize(before)
    if flag.any():
        bi, si = np.nonzero(flag)
        exact = _svd_rows(Jf, keeps, bi, si)
        vals[bi, si] = exact if all_values else exact[:, -1:]
    values = vals if all_values else vals[..., 0]
    if not singular_values:
        return None, values
    if sv_flag.any():
        rows = np.flatnonzero(sv_flag)
        sv[rows] = _svd(Jf[rows])
    return sv, values
