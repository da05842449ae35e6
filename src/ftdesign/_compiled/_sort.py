"""The one insertion sort of the compiled kernels (a helper shared by several kernel files).

The kernels sort a handful of nearly sorted values at a time (the eigenvalues of a small
Gram matrix, the breakpoints of an arc, the starts of a few arcs), where an insertion sort
in place is far cheaper than ``ndarray.sort``. It is stable, so equal keys keep their order.

numba checks a cached kernel against its own source file only: a kernel cached in another
file keeps its compiled copy of this helper after an edit here. Clear numba's cache (the
``*.nbi`` and ``*.nbc`` files under ``__pycache__``, or point ``NUMBA_CACHE_DIR`` elsewhere)
after changing this module.
"""

from __future__ import annotations

from numba import njit

__all__ = ["sort_by_key"]


@njit(cache=True, nogil=True)
def sort_by_key(keys, values, n):  # pragma: no cover - compiled
    """Sort ``keys[:n]`` ascending in place, moving ``values[:n]`` along.

    Parameters
    ----------
    keys : ndarray, shape (>= n,)
    values : ndarray, shape (>= n,)
        Permuted like ``keys``; may be ``keys`` itself to sort one array.
    n : int
        How many leading entries to sort.
    """
    for i in range(1, n):
        k = keys[i]
        v = values[i]
        j = i - 1
        while j >= 0 and keys[j] > k:
            keys[j + 1] = keys[j]
            values[j + 1] = values[j]
            j -= 1
        keys[j + 1] = k
        values[j + 1] = v
