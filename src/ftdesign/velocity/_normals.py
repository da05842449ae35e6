"""Facet normals of zonotopes ``{G t : |t|_inf <= 1}``, batched over stacks of generators.

Every facet of a full-dimensional zonotope in ``R^m`` is parallel to ``m - 1`` linearly
independent generators, so its normal is their generalized cross product, normalized to
length 1. This module computes one candidate normal per ``(m - 1)``-subset of the generators:

- ``m = 1``: the single direction ``+1`` (the empty subset);
- ``m = 2``: the generator turned by 90 degrees;
- ``m = 3``: the cross product of the pair;
- ``m >= 4``: the last column of a complete QR factorization of the ``m x (m - 1)`` subset,
  whose length before normalization is ``|det R|`` (the generalized cross product's).

A subset whose cross product is shorter than ``RTOL_FACET_NORMAL`` times the product of its
generators' lengths spans no hyperplane and is marked invalid.
"""

from __future__ import annotations

import math
from functools import lru_cache
from itertools import combinations

import numpy as np
from numpy.typing import NDArray

from ..tolerances import RTOL_FACET_NORMAL

__all__ = ["facet_normals", "subsets"]


@lru_cache(maxsize=64)
def _subsets_cached(n: int, size: int) -> NDArray[np.intp]:
    out = np.array(list(combinations(range(n), size)), dtype=np.intp).reshape(
        math.comb(n, size), size)
    out.setflags(write=False)
    return out


def subsets(n: int, size: int) -> NDArray[np.intp]:
    """All ``size``-subsets of ``range(n)``, lexicographic, shape ``(C(n, size), size)``.

    Examples
    --------
    >>> subsets(3, 2).tolist()
    [[0, 1], [0, 2], [1, 2]]
    >>> subsets(3, 0).shape
    (1, 0)
    """
    return _subsets_cached(int(n), int(size))


def facet_normals(G: NDArray[np.float64], sets: NDArray[np.intp]
                  ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Unit normals of the hyperplanes spanned by ``(m - 1)``-subsets of generators.

    The batch axis comes last, so that every operation runs over long contiguous rows
    (numpy is slow over the short inner axes of ``(B, m, n)`` stacks).

    Parameters
    ----------
    G : ndarray, shape (m, n, B)
        Generators (columns) of ``B`` zonotopes, batch last.
    sets : ndarray of int, shape (C, m - 1)
        Column indices of each subset (:func:`subsets`).

    Returns
    -------
    normals : ndarray, shape (m, C, B)
        Unit vectors orthogonal to every generator of the subset (arbitrary unit vectors
        where the subset is degenerate).
    valid : ndarray of bool, shape (C, B)
        Whether the subset spans a hyperplane.

    Examples
    --------
    >>> G = np.array([[1.0, 0.0, 1.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.0]])[..., None]
    >>> u, ok = facet_normals(G, subsets(3, 2))
    >>> u[:, 0, 0].tolist(), ok[:, 0].tolist()  # columns 1, 2 span the xy plane; 1, 3 parallel
    ([0.0, 0.0, 1.0], [True, False, True])
    """
    m, _, B = G.shape
    C = len(sets)
    if m == 1:
        return np.ones((1, C, B)), np.ones((C, B), dtype=bool)
    norms = np.sqrt(np.einsum("mnb,mnb->nb", G, G))  # (n, B)
    scale = np.prod(norms[sets], axis=1)  # (C, B)
    if m == 2:
        g = G[:, sets[:, 0]]  # (2, C, B)
        raw = np.stack([-g[1], g[0]])
    elif m == 3:
        a = G[:, sets[:, 0]]  # (3, C, B)
        b = G[:, sets[:, 1]]
        raw = np.empty((3, C, B))
        np.multiply(a[1], b[2], out=raw[0])
        raw[0] -= a[2] * b[1]
        np.multiply(a[2], b[0], out=raw[1])
        raw[1] -= a[0] * b[2]
        np.multiply(a[0], b[1], out=raw[2])
        raw[2] -= a[1] * b[0]
    else:
        A = np.moveaxis(G[:, sets], (0, 1, 2, 3), (2, 0, 3, 1))  # (C, B, m, m - 1)
        Q, R = np.linalg.qr(A, mode="complete")
        length = np.abs(np.prod(np.diagonal(R, axis1=-2, axis2=-1), axis=-1))  # (C, B)
        return np.moveaxis(Q[..., -1], -1, 0), length > RTOL_FACET_NORMAL * scale
    length = np.sqrt(np.einsum("mcb,mcb->cb", raw, raw))
    valid = length > RTOL_FACET_NORMAL * scale
    raw /= np.where(length > 0, length, 1.0)
    return raw, valid
