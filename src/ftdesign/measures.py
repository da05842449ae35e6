"""Fault-tolerance measures of a Jacobian (Section II of Xie & Maciejewski 2018).

A locked joint removes its column from the Jacobian (eq. 2). The dexterity left after a
failure is measured by the smallest singular value of the reduced Jacobian, and the
fault tolerance of eq. (3) weights those values by the normalized joint failure
probabilities of eq. (4).

For ``k`` simultaneous failures each failure set ``S`` (a ``k``-subset of the joints) is
weighted as :func:`ftdesign.probabilities.failure_set_weights` defines.

All functions take stacks of Jacobians of shape ``(..., m, n)``. Singular values after a
failure come from the eigenvalues of the ``m x m`` Gram matrix ``J J^T - sum_S j_i j_i^T``,
which is several times faster than an SVD of each reduced Jacobian; any value whose square
falls below ``RTOL_GRAM_REFINE_NUMPY`` times the largest eigenvalue of ``J J^T`` is
recomputed from an SVD of the reduced Jacobian, so small singular values keep full accuracy
and every value is within 1e-10 relative of the SVD's.

Backends: the functions that compute post-failure values take ``backend`` (``"auto"``,
``"numba"`` or ``"numpy"``, :func:`ftdesign._compiled.resolve_backend`). The numpy route
above is the reference; ``"numba"`` (the ``fast`` extra) runs the compiled kernels of
:mod:`ftdesign._compiled.postfailure` (rank-one downdates of ``J J^T`` by the secular
equation, Rayleigh quotients for small values, the same SVD refinement), which agree with
it to ``1e-10`` relative. ``"auto"`` uses them for stacks of at least
:data:`ftdesign._compiled.AUTO_MIN_BATCH` Jacobians when numba is installed.

References
----------
B. Xie and A. A. Maciejewski, "Kinematic Design of Optimally Fault Tolerant Robots for
Different Joint Failure Probabilities", IEEE RA-L 3(2), 2018.

R. G. Roberts and A. A. Maciejewski, "A local measure of fault tolerance for kinematically
redundant manipulators", IEEE Trans. Robot. Autom. 12(4), 1996.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, is_dataclass, replace
from functools import cached_property
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._compiled import resolve_backend
from .checks import check_failures, check_jacobian
from .display import displayed
from .nullspace import optimal_fault_tolerance
from .probabilities import (
    failure_set_weights,
    failure_sets,
    probabilities_or_equal,
    weights_from_probabilities,
)
from .tolerances import RTOL_GRAM_REFINE, RTOL_GRAM_REFINE_NUMPY, RTOL_RANK

__all__ = [
    "FaultToleranceAnalysis",
    "analyze_jacobian",
    "per_row",
    "take_rows",
    "concatenate_rows",
    "reduced_jacobian",
    "singular_values",
    "null_space",
    "post_failure_singular_values",
    "post_failure_sigma_min",
    "fault_tolerance",
    "worst_case",
    "worst_case_possible",
    "min_over_possible_sets",
    "reduced_manipulability",
    "relative_manipulability",
    "manipulability",
]

#: Number of float64 values a chunk of the batched computation may hold at once (~64 MB).
_CHUNK_VALUES = 8_000_000

_Record = TypeVar("_Record")


def per_row(**kwargs: Any) -> Any:
    """A dataclass field that holds one entry per row of a stack (first axis).

    :func:`take_rows` and :func:`concatenate_rows` index and join exactly these fields
    (and, recursively, the fields of records held as fields), so a record states once,
    where it declares a field, whether the field follows the rows.
    """
    return field(metadata={"per_row": True}, **kwargs)


def _row_fields(record: Any) -> list[tuple[str, bool]]:
    """``(name, is_record)`` of the fields of ``record`` that follow its rows."""
    out = []
    for f in fields(record):
        if f.metadata.get("per_row"):
            out.append((f.name, False))
        else:
            value = getattr(record, f.name)
            if is_dataclass(value) and not isinstance(value, type) and _row_fields(value):
                out.append((f.name, True))
    return out


def take_rows(record: _Record, rows: ArrayLike) -> _Record:
    """The record restricted to ``rows`` (indices or a mask along the first axis).

    Every :func:`per_row` field is indexed, and every field that is itself such a record
    is restricted in turn; the other fields (probabilities, failure sets, task, names) are
    kept. Properties computed when first read are computed again for the rows.

    Examples
    --------
    >>> a = analyze_jacobian(np.stack([np.eye(2, 3), 2 * np.eye(2, 3)]))
    >>> take_rows(a, [1]).fault_tolerance.round(6).tolist()
    [0.666667]
    """
    idx = np.asarray(rows)
    return replace(record, **{  # type: ignore[type-var]
        name: take_rows(getattr(record, name), idx) if nested else getattr(record, name)[idx]
        for name, nested in _row_fields(record)})


def concatenate_rows(parts: list[_Record]) -> _Record:
    """One record of the rows of ``parts``, in order (the inverse of :func:`take_rows`).

    The fields that do not follow the rows are taken from ``parts[0]``; they must be the
    same in every part (the parts of one computation).
    """
    if not parts:
        raise ValueError("concatenate_rows needs at least one part")
    first = parts[0]
    return replace(first, **{  # type: ignore[type-var]
        name: (concatenate_rows([getattr(p, name) for p in parts]) if nested
               else np.concatenate([getattr(p, name) for p in parts]))
        for name, nested in _row_fields(first)})


def reduced_jacobian(J: ArrayLike, failed: int | ArrayLike) -> NDArray[np.float64]:
    """The Jacobian after the joints in ``failed`` lock: their columns removed (eq. 2).

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    failed : int or sequence of int
        0-based indices of the locked joints.

    Returns
    -------
    ndarray, shape (..., m, n - len(failed))

    Examples
    --------
    >>> reduced_jacobian([[1.0, 2.0, 3.0]], 1)
    array([[1., 3.]])
    """
    J = check_jacobian(J, redundant=False)
    n = J.shape[-1]
    idx = np.atleast_1d(np.asarray(failed))
    if idx.dtype.kind not in "iu" or idx.ndim != 1:
        raise TypeError(f"failed must be an int or a 1-D sequence of ints, got {failed!r}")
    if np.any(idx < 0) or np.any(idx >= n) or len(np.unique(idx)) != len(idx):
        raise ValueError(
            f"failed must hold distinct joint indices in [0, {n - 1}], got {idx.tolist()}"
        )
    keep = np.setdiff1d(np.arange(n), idx)
    return J[..., keep]


def singular_values(J: ArrayLike) -> NDArray[np.float64]:
    """Singular values of ``J``, in descending order.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Any matrix or stack of matrices (``m < n`` is not required).

    Returns
    -------
    ndarray, shape (..., min(m, n))

    Examples
    --------
    >>> singular_values([[3.0, 0.0, 0.0], [0.0, 0.0, 2.0]]).round(12).tolist()
    [3.0, 2.0]
    """
    J = check_jacobian(J, redundant=False)
    return np.linalg.svd(J, compute_uv=False)


def manipulability(J: ArrayLike) -> NDArray[np.float64]:
    """Yoshikawa manipulability ``sqrt(det(J J^T))``, the product of the singular values.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Zero manipulability means a singular configuration.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> round(float(manipulability([[3.0, 0.0, 0.0], [0.0, 0.0, 2.0]])), 12)
    6.0
    """
    with np.errstate(over="ignore", under="ignore"):  # degree m: may leave the double range
        return np.prod(singular_values(J), axis=-1)


def null_space(J: ArrayLike) -> NDArray[np.float64]:
    """Orthonormal null-space basis of ``J``.

    The basis spans the orthogonal complement of the ``m`` dominant right singular vectors,
    which is the null space whenever ``J`` has full row rank (a rank-deficient ``J`` has a
    larger null space: check :func:`singular_values`). For one degree of redundancy the
    sign is fixed so that the largest-magnitude component is positive.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Jacobian(s) with ``m < n``.

    Returns
    -------
    ndarray, shape (..., n, n - m)
        Orthonormal columns.

    Examples
    --------
    >>> null_space([[1.0, -1.0]]).round(6).ravel().tolist()
    [0.707107, 0.707107]
    """
    J = check_jacobian(J)
    m, n = J.shape[-2:]
    _, _, vh = np.linalg.svd(J, full_matrices=True)
    N = np.swapaxes(vh[..., m:, :], -1, -2).copy()
    if n - m == 1:
        v = N[..., 0]
        idx = np.argmax(np.abs(v), axis=-1)
        sign = np.sign(np.take_along_axis(v, idx[..., None], axis=-1))
        sign[sign == 0] = 1.0
        N *= sign[..., None]
    return N


def _chunk_size(per_item: int) -> int:
    return max(1, _CHUNK_VALUES // max(per_item, 1))


def _power_of_two_scale(J: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per matrix of a stack ``(..., m, n)``: the power of two at or above its largest
    ``|entry|`` (1 for a zero matrix), shape ``(..., 1, 1)``.

    Dividing by it is exact and brings every entry into [-1, 1], so the Gram matrix
    ``J J^T`` neither overflows (entries above about 1e154) nor underflows (below about
    1e-154) and every measure keeps full precision over the whole double range.
    """
    amax = np.max(np.abs(J), axis=(-2, -1), keepdims=True)
    return np.where(amax > 0, np.ldexp(1.0, np.frexp(amax)[1]), 1.0)


def _post_failure_sv_flat(J: NDArray[np.float64], sets: NDArray[np.intp]) -> NDArray[np.float64]:
    """Singular values after each failure set, ascending, for a flat stack ``(B, m, n)``.

    Each Jacobian is divided by :func:`_power_of_two_scale` before the Gram route and the
    values are multiplied back, so ``F(cJ) = c F(J)`` holds over the whole double range.
    """
    scale = _power_of_two_scale(J)  # (B, 1, 1)
    return _post_failure_sv_unit(J / scale, sets) * scale


def _post_failure_sv_unit(J: NDArray[np.float64], sets: NDArray[np.intp]) -> NDArray[np.float64]:
    """:func:`_post_failure_sv_flat` for Jacobians whose entries lie in [-1, 1]."""
    B, m, n = J.shape
    s = len(sets)
    out = np.empty((B, s, m))
    per_item = n * m * m + 2 * s * m * m
    step = _chunk_size(per_item)
    for start in range(0, B, step):
        Jc = J[start : start + step]
        G = Jc @ np.swapaxes(Jc, -1, -2)  # (b, m, m)
        outer = np.einsum("bin,bjn->bnij", Jc, Jc)  # (b, n, m, m)
        Gs = G[:, None] - outer[:, sets].sum(axis=2)  # (b, s, m, m)
        lam = np.linalg.eigvalsh(Gs)  # ascending
        scale = np.linalg.eigvalsh(G)[:, -1]  # largest eigenvalue of J J^T
        refine = lam[..., 0] < RTOL_GRAM_REFINE_NUMPY * scale[:, None]
        sv = np.sqrt(np.clip(lam, 0.0, None))
        if np.any(refine):
            bi, si = np.nonzero(refine)
            keep = np.ones((s, n), dtype=bool)
            keep[np.arange(s)[:, None], sets] = False
            cols = np.stack([np.flatnonzero(row) for row in keep])  # (s, n - k)
            Jr = np.take_along_axis(Jc[bi], cols[si][:, None, :], axis=-1)
            svr = np.linalg.svd(Jr, compute_uv=False)  # descending, length min(m, n-k)
            full = np.zeros((len(bi), m))
            full[:, m - svr.shape[-1] :] = svr[:, ::-1]
            sv[bi, si] = full
        out[start : start + len(Jc)] = sv
    return out


def _post_failure(J: NDArray[np.float64], sets: NDArray[np.intp], backend: str, *,
                  all_values: bool, with_singular_values: bool = False,
                  ) -> tuple[NDArray[np.float64] | None, NDArray[np.float64]]:
    """Dispatch on the backend for a flat stack ``(B, m, n)``: the singular values of ``J``
    (or None) and the post-failure values, ``(B, s, m)`` descending or ``(B, s)``."""
    if resolve_backend(backend, batch=len(J)) == "numba":
        from ._compiled.postfailure import evaluate

        return evaluate(J, sets, RTOL_GRAM_REFINE, all_values=all_values,
                        singular_values=with_singular_values)
    post = _post_failure_sv_flat(J, sets)[..., ::-1]
    sv = np.linalg.svd(J, compute_uv=False) if with_singular_values else None
    return sv, (post if all_values else post[..., -1])


def post_failure_singular_values(J: ArrayLike, failures: int = 1,
                                 backend: str = "auto") -> NDArray[np.float64]:
    """All singular values of each reduced Jacobian.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    failures : int
        Number ``k`` of simultaneous failures, ``1 <= k <= n - m``.
    backend : {"auto", "numba", "numpy"}
        See the module docstring.

    Returns
    -------
    ndarray, shape (..., C(n, k), m)
        Singular values in descending order for each failure set of :func:`failure_sets`.

    Examples
    --------
    >>> J = [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]
    >>> post_failure_singular_values(J)[2].round(6).tolist()
    [1.0, 1.0]
    """
    J = check_jacobian(J)
    m, n = J.shape[-2:]
    k = check_failures(failures, n, m)
    sets = failure_sets(n, k)
    lead = J.shape[:-2]
    _, sv = _post_failure(J.reshape(-1, m, n), sets, backend, all_values=True)
    return sv.reshape(*lead, len(sets), m)


def post_failure_sigma_min(J: ArrayLike, failures: int = 1,
                           backend: str = "auto") -> NDArray[np.float64]:
    """Smallest singular value after each failure set (``^f sigma_m`` of eq. 3).

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    failures : int
        Number ``k`` of simultaneous failures.
    backend : {"auto", "numba", "numpy"}
        See the module docstring.

    Returns
    -------
    ndarray, shape (..., C(n, k))

    Examples
    --------
    >>> post_failure_sigma_min([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]).round(6).tolist()
    [0.618034, 0.618034, 1.0]
    """
    J = check_jacobian(J)
    m, n = J.shape[-2:]
    sets = failure_sets(n, check_failures(failures, n, m))
    _, smin = _post_failure(J.reshape(-1, m, n), sets, backend, all_values=False)
    return smin.reshape(*J.shape[:-2], len(sets))


def fault_tolerance(
    J: ArrayLike, probabilities: ArrayLike | None = None, failures: int = 1
) -> NDArray[np.float64]:
    """Fault-tolerance measure ``F = sum_S w_S sigma_min(J without S)`` (eq. 3).

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities, which give the set weights ``w_S``; default all equal.
    failures : int
        Number ``k`` of simultaneous failures; the set weights are described in the module
        docstring.

    Returns
    -------
    ndarray, shape (...)
        ``F`` of each Jacobian.

    Examples
    --------
    >>> float(fault_tolerance([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]], [0.0, 0.0, 1.0]))
    1.0
    """
    J = check_jacobian(J)
    w = failure_set_weights(probabilities, J.shape[-1], failures)
    return _weighted(post_failure_sigma_min(J, failures), w)


def _weighted(smin: NDArray[np.float64], w: NDArray[np.float64]) -> NDArray[np.float64]:
    """``sum_S w_S smin_S`` per Jacobian. Not ``smin @ w``: BLAS rounds a row differently
    with the stack around it, and ``F`` of one Jacobian must not depend on the others."""
    return np.einsum("...s,s->...", smin, w)


def worst_case(J: ArrayLike, failures: int = 1) -> NDArray[np.float64]:
    """Worst case over *all* failure sets: the minimum post-failure ``sigma_min``.

    Every set of ``k`` joints counts, whatever its failure probability; compare
    :func:`worst_case_possible`, which counts only the sets that can occur.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    failures : int
        Size ``k`` of the failure sets; all ``C(n, k)`` of them count.

    Returns
    -------
    ndarray, shape (...)
        The smallest post-failure ``sigma_min`` of each Jacobian.

    Examples
    --------
    >>> J = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
    >>> float(worst_case(J, failures=2))  # joints 1 and 3 lock together: nothing is left
    0.0
    """
    return post_failure_sigma_min(J, failures).min(axis=-1)


def min_over_possible_sets(values: ArrayLike, set_weights: ArrayLike) -> NDArray[np.float64]:
    """Minimum of per-failure-set values over the sets that can occur (weight > 0).

    The one rule behind :func:`worst_case_possible` and every record's
    ``worst_case_possible``.

    Parameters
    ----------
    values : array_like, shape (..., s)
        One value per failure set, e.g. the post-failure ``sigma_min``.
    set_weights : array_like, shape (s,)
        Weight of each set (:func:`ftdesign.probabilities.failure_set_weights`); at least
        one is positive.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> float(min_over_possible_sets([0.0, 0.5, 1.0], [0.0, 0.4, 0.6]))
    0.5
    """
    v = np.asarray(values, dtype=float)
    can_occur = np.asarray(set_weights, dtype=float) > 0
    if can_occur.shape != v.shape[-1:] or not np.any(can_occur):
        raise ValueError(f"set_weights must hold {v.shape[-1]} values, at least one positive, "
                         f"got {np.asarray(set_weights).tolist()}")
    return v[..., can_occur].min(axis=-1)


def worst_case_possible(
    J: ArrayLike, probabilities: ArrayLike | None = None, failures: int = 1
) -> NDArray[np.float64]:
    """Worst case over the failure sets that *can occur*: the minimum post-failure
    ``sigma_min`` over the sets with weight ``w_S > 0``.

    A joint with failure probability 0 never fails, so the sets that contain it are left
    out. This is the worst-case objective that ``ftdesign design --objective worst``
    maximizes; with all probabilities positive it equals :func:`worst_case`.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities (default all equal); a set can occur when its weight
        ``w_S`` is positive.
    failures : int
        Size ``k`` of the failure sets.

    Returns
    -------
    ndarray, shape (...)
        The smallest post-failure ``sigma_min`` of each Jacobian over the sets that can
        occur.

    Examples
    --------
    >>> J = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
    >>> float(worst_case_possible(J, [1, 0, 1, 0], failures=2))  # only {1, 3} can occur
    0.0
    >>> float(worst_case_possible([[0, 1.0, 0, 0], [0, 0, 0, 1.0]], [1, 0, 1, 0], 2))
    1.0
    """
    J = check_jacobian(J)
    w = failure_set_weights(probabilities, J.shape[-1], failures)
    return min_over_possible_sets(post_failure_sigma_min(J, failures), w)


def reduced_manipulability(J: ArrayLike, failures: int = 1) -> NDArray[np.float64]:
    """Reduced manipulability ``sqrt(det(^S J ^S J^T))`` after each failure set.

    After Roberts & Maciejewski (1996). For an isotropic ``J`` with one degree of
    redundancy it equals ``sigma^m |n_i|`` (eq. 6).

    Parameters
    ----------
    J : array_like, shape (..., m, n)
    failures : int
        Number ``k`` of simultaneous failures.

    Returns
    -------
    ndarray, shape (..., C(n, k))
        One value per failure set of :func:`failure_sets`: the product of the singular
        values after the failure.
    """
    with np.errstate(over="ignore", under="ignore"):  # degree m: may leave the double range
        return np.prod(post_failure_singular_values(J, failures), axis=-1)


def relative_manipulability(J: ArrayLike, failures: int = 1) -> NDArray[np.float64]:
    """:func:`reduced_manipulability` divided by the pre-failure :func:`manipulability`.

    Takes the arguments of :func:`reduced_manipulability` and returns an array of the same
    shape, ``(..., C(n, k))``, with values in [0, 1] (``nan`` where ``J`` itself is
    singular).

    Examples
    --------
    >>> relative_manipulability([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]).round(6).tolist()
    [0.57735, 0.57735, 0.57735]
    """
    J = check_jacobian(J)
    return _relative(post_failure_singular_values(J, failures),
                     np.linalg.svd(J, compute_uv=False))


def _relative(sv_post: NDArray[np.float64], sv: NDArray[np.float64]) -> NDArray[np.float64]:
    """Reduced over pre-failure manipulability per failure set, from singular values.

    ``sv_post`` (..., s, m) and ``sv`` (..., m) are divided by the largest singular value
    first, so the ratio (scale-invariant) is computed even where the products themselves
    overflow or underflow. NaN where the pre-failure manipulability is 0.
    """
    top = sv[..., :1]
    top = np.where(top > 0, top, 1.0)
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        reduced = np.prod(sv_post / top[..., None], axis=-1)
        pre = np.prod(sv / top, axis=-1)
        return np.where(pre[..., None] > 0, reduced / pre[..., None], np.nan)


@displayed("fault_tolerance_analysis")
@dataclass(frozen=True)
class FaultToleranceAnalysis:
    """Fault-tolerance analysis of one Jacobian, or of a stack of them.

    The null-space basis (:attr:`null_space`), the normalized joint weights
    (:attr:`weights`), the optimal bound (:attr:`bound`), and the post-failure singular
    values with the reduced and relative manipulabilities built from them, are computed
    when first read: a large stack (a workspace) that needs only ``sigma_min`` never
    holds the ``(..., s, m)`` array.

    For a stack, the fields that follow its rows (``jacobian``, ``singular_values``,
    ``post_failure_sigma_min``, ``fault_tolerance``, ``worst_case``) are declared with
    :func:`per_row`: :func:`take_rows` and :func:`concatenate_rows` select and join rows.

    Attributes
    ----------
    jacobian : ndarray, shape (..., m, n)
    probabilities : ndarray, shape (n,)
        Joint failure probabilities used (all equal when none were given).
    failures : int
        Number of simultaneous failures ``k``.
    failure_sets : ndarray of int, shape (s, k)
        0-based joint indices of each failure set, ``s = C(n, k)``.
    set_weights : ndarray, shape (s,)
        Weight of each failure set (sums to one).
    singular_values : ndarray, shape (..., m)
        Singular values of ``J``, descending.
    post_failure_singular_values : ndarray, shape (..., s, m)
    post_failure_sigma_min : ndarray, shape (..., s)
    fault_tolerance : ndarray, shape (...)
    worst_case : ndarray, shape (...)
        Minimum over all failure sets (:func:`worst_case`); see also
        :attr:`worst_case_possible`.
    reduced_manipulability : ndarray, shape (..., s)
    relative_manipulability : ndarray, shape (..., s)
    backend : str
        Backend of the post-failure values (see the module docstring).
    """

    jacobian: NDArray[np.float64] = per_row()
    probabilities: NDArray[np.float64]
    failures: int
    failure_sets: NDArray[np.intp]
    set_weights: NDArray[np.float64]
    singular_values: NDArray[np.float64] = per_row()
    post_failure_sigma_min: NDArray[np.float64] = per_row()
    fault_tolerance: NDArray[np.float64] = per_row()
    worst_case: NDArray[np.float64] = per_row()
    backend: str = "auto"

    @cached_property
    def post_failure_singular_values(self) -> NDArray[np.float64]:
        """All singular values after each failure set, descending, shape (..., s, m)
        (:func:`post_failure_singular_values`)."""
        return post_failure_singular_values(self.jacobian, self.failures, self.backend)

    @cached_property
    def reduced_manipulability(self) -> NDArray[np.float64]:
        """``sqrt(det(^S J ^S J^T))`` after each failure set, shape (..., s)."""
        with np.errstate(over="ignore", under="ignore"):  # degree m: may leave the range
            return np.prod(self.post_failure_singular_values, axis=-1)

    @cached_property
    def relative_manipulability(self) -> NDArray[np.float64]:
        """Reduced over pre-failure manipulability, shape (..., s); NaN where ``J`` is
        singular."""
        return _relative(self.post_failure_singular_values, self.singular_values)

    @cached_property
    def null_space(self) -> NDArray[np.float64]:
        """Orthonormal null-space basis of ``J``, shape (..., n, n - m) (:func:`null_space`)."""
        return null_space(self.jacobian)

    @property
    def weights(self) -> NDArray[np.float64]:
        """Normalized joint weights ``w = p / sum p`` of eq. (4), shape (n,)."""
        return weights_from_probabilities(self.probabilities)

    @cached_property
    def bound(self) -> NDArray[np.float64]:
        """Optimal bound ``sigma_1 F*(w, n - m)`` of ``F`` for single failures, shape (...).

        For any ``m x n`` Jacobian, ``F <= sigma_1 sum_i w_i ||n_i|| <= sigma_1 F*(w, r)``
        (interlacing, eq. 7, and the optimum of eq. 15 / 29,
        :func:`ftdesign.nullspace.optimal_fault_tolerance`): no Jacobian with the same
        largest singular value does better. NaN for ``k > 1``, where no optimum is proved.
        """
        m, n = self.singular_values.shape[-1], len(self.probabilities)
        sigma_1 = self.singular_values[..., 0]
        if self.failures > 1:
            return np.full(sigma_1.shape, np.nan)
        return sigma_1 * optimal_fault_tolerance(self.weights, 1.0, n - m)

    @property
    def efficiency(self) -> NDArray[np.float64]:
        """``F / bound`` in [0, 1], shape (...); NaN where ``J`` is zero or there is no
        bound (``k > 1``)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.bound > 0, self.fault_tolerance / self.bound, np.nan)

    @property
    def has_bound(self) -> bool:
        """Whether :attr:`bound` holds the proved optimum (single failures only)."""
        return bool(np.any(np.isfinite(self.bound)))

    def set_labels(self) -> tuple[str, ...]:
        """1-based labels of the failure sets, such as ``"2+4"``."""
        return tuple("+".join(str(int(j) + 1) for j in S) for S in self.failure_sets)

    @property
    def null_space_row_norms(self) -> NDArray[np.float64]:
        """Row norms of the null-space basis, shape (..., n) (eq. 12 and 27)."""
        return np.linalg.norm(self.null_space, axis=-1)

    @cached_property  # a record of many rows reads it row by row
    def worst_case_possible(self) -> NDArray[np.float64]:
        """Minimum over the failure sets that can occur (weight > 0), shape (...)
        (:func:`worst_case_possible`)."""
        return min_over_possible_sets(self.post_failure_sigma_min, self.set_weights)

    def to_dict(self) -> dict:
        """JSON-ready dictionary for a single Jacobian; joints numbered from 1.

        Keys: ``jacobian``, ``probabilities``, ``weights`` (``p / sum p``), ``failures``
        (``k``), ``singular_values``, ``rank``, ``null_space``, ``null_space_row_norms``,
        ``failure_sets`` (one ``{"joints", "weight", "sigma_min", "singular_values",
        "reduced_manipulability", "relative_manipulability"}`` per set),
        ``post_failure_sigma_min`` (in the order of ``failure_sets``), ``fault_tolerance``,
        ``worst_case`` (all sets) and ``worst_case_possible`` (sets with weight > 0).

        Examples
        --------
        >>> d = analyze_jacobian([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]).to_dict()
        >>> d["failures"], d["failure_sets"][2]["joints"], round(d["worst_case"], 6)
        (1, [3], 0.618034)
        """
        if self.jacobian.ndim != 2:
            raise ValueError("to_dict needs the analysis of a single Jacobian")
        return {
            "jacobian": self.jacobian.tolist(),
            "probabilities": self.probabilities.tolist(),
            "weights": self.weights.tolist(),
            "failures": self.failures,
            "singular_values": self.singular_values.tolist(),
            "rank": int(np.sum(self.singular_values > RTOL_RANK * self.singular_values[0])),
            "null_space": self.null_space.tolist(),
            "null_space_row_norms": self.null_space_row_norms.tolist(),
            "failure_sets": [
                {
                    "joints": [int(j) + 1 for j in s],
                    "weight": float(w),
                    "sigma_min": float(sm),
                    "singular_values": sv.tolist(),
                    "reduced_manipulability": float(rm),
                    "relative_manipulability": float(rr),
                }
                for s, w, sm, sv, rm, rr in zip(
                    self.failure_sets,
                    self.set_weights,
                    self.post_failure_sigma_min,
                    self.post_failure_singular_values,
                    self.reduced_manipulability,
                    self.relative_manipulability,
                    strict=True,
                )
            ],
            "post_failure_sigma_min": self.post_failure_sigma_min.tolist(),
            "fault_tolerance": float(self.fault_tolerance),
            "worst_case": float(self.worst_case),
            "worst_case_possible": float(self.worst_case_possible),
        }


def analyze_jacobian(
    J: ArrayLike, probabilities: ArrayLike | None = None, failures: int = 1,
    backend: str = "auto",
) -> FaultToleranceAnalysis:
    """Full fault-tolerance analysis of ``J``, or of a stack of Jacobians (Section II).

    Every measure is computed on the whole stack at once; this is also what
    :func:`ftdesign.analysis.analyze_configurations` and
    :func:`ftdesign.analysis.optimize_at_pose` evaluate at each configuration.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Jacobian(s), ``m < n``, checked by :func:`ftdesign.checks.check_jacobian`.
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities; default all equal.
    failures : int
        Number of simultaneous failures, ``1 <= k <= n - m``.
    backend : {"auto", "numba", "numpy"}
        See the module docstring.

    Returns
    -------
    FaultToleranceAnalysis

    Examples
    --------
    >>> from ftdesign import isotropic_jacobian
    >>> J = isotropic_jacobian(2, [1, 1, 1])
    >>> a = analyze_jacobian(J)
    >>> a.post_failure_sigma_min.round(6).tolist()
    [0.57735, 0.57735, 0.57735]
    >>> round(float(a.fault_tolerance), 6), round(float(a.bound), 6)  # isotropic: optimal
    (0.57735, 0.57735)
    >>> analyze_jacobian(np.stack([J, 2 * J])).fault_tolerance.round(6).tolist()
    [0.57735, 1.154701]
    """
    J = check_jacobian(J)
    m, n = J.shape[-2:]
    k = check_failures(failures, n, m)
    p = probabilities_or_equal(probabilities, n)
    wS = failure_set_weights(p, n, k)
    sets = failure_sets(n, k)
    sv, smin = _post_failure(J.reshape(-1, m, n), sets, backend, all_values=False,
                             with_singular_values=True)
    sv = sv.reshape(*J.shape[:-2], m)
    smin = smin.reshape(*J.shape[:-2], len(sets))
    return FaultToleranceAnalysis(
        jacobian=J,
        probabilities=p,
        failures=k,
        failure_sets=sets,
        set_weights=wS,
        singular_values=sv,
        post_failure_sigma_min=smin,
        fault_tolerance=_weighted(smin, wS),
        worst_case=smin.min(axis=-1),
        backend=backend,
    )
