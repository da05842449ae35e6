"""Single velocity polytopes with their vertices and facets (H- and V-representations).

:func:`velocity_polytope` describes ``P = {J qdot : qdot_min <= qdot <= qdot_max}`` of one
Jacobian, and :func:`post_failure_polytopes` the polytopes ``P_S`` left after each failure
set. The batched speeds of :mod:`ftdesign.velocity.speed` need none of this; these records
are for drawing, for export (:mod:`ftdesign.interop.pycapacity`) and for checking.

A flat polytope (the generators span ``d < m`` dimensions) is described inside its span:
facets of the ``d``-dimensional zonotope, lifted to ``R^m``, and the pairs ``+-v`` of unit
vectors orthogonal to the span with offset 0, so that ``{x : A x <= b}`` is still the
polytope and ``min_k b_k`` (0 then) is still its guaranteed speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_failures, check_jacobian, check_velocity_limits
from ..display import displayed
from ..probabilities import failure_sets
from ..tolerances import ATOL_POLYTOPE, RTOL_RANK
from ._normals import facet_normals, subsets
from .speed import speed_and_direction

__all__ = ["MAX_GENERATORS", "VelocityPolytope", "polygon_vertices", "polytope_slice",
           "post_failure_polytopes", "velocity_polytope"]

#: Vertex enumeration visits the ``2^n`` sign patterns of the generators; more than this
#: many joints is refused (16 joints give 65,536 candidates).
MAX_GENERATORS = 16


@displayed("velocity_polytope")
@dataclass(frozen=True)
class VelocityPolytope:
    """The velocity polytope ``{J qdot : lower <= qdot <= upper}`` of one Jacobian.

    Attributes
    ----------
    jacobian : ndarray, shape (m, n')
        The columns that move (after a failure: ``J_{-S}``).
    joints : tuple of int
        0-based joint index of each column.
    lower : ndarray, shape (n',)
        Their smallest velocities (rad/s, m/s).
    upper : ndarray, shape (n',)
        Their largest velocities.
    centre : ndarray, shape (m,)
        ``J (upper + lower) / 2``.
    generators : ndarray, shape (m, n')
        ``J_j (upper_j - lower_j) / 2``: the polytope is ``centre + G [-1, 1]^n'``.
    dimension : int
        Dimension of the polytope (the rank of the generators).
    normals : ndarray, shape (F, m)
        Unit outward facet normals ``a_k``.
    offsets : ndarray, shape (F,)
        ``b_k``: the polytope is ``{x : normals @ x <= offsets}``.
    vertices : ndarray, shape (V, m)
    guaranteed_speed : float
        Radius of the largest ball about the origin inside, ``min_k b_k`` (0 when flat).
    limiting_direction : ndarray, shape (m,)
        Unit ``u`` with ``guaranteed_speed * u`` on the boundary.
    """

    jacobian: NDArray[np.float64]
    joints: tuple[int, ...]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    centre: NDArray[np.float64]
    generators: NDArray[np.float64]
    dimension: int
    normals: NDArray[np.float64]
    offsets: NDArray[np.float64]
    vertices: NDArray[np.float64]
    guaranteed_speed: float
    limiting_direction: NDArray[np.float64]

    @property
    def m(self) -> int:
        """Dimension of the task space."""
        return int(self.jacobian.shape[0])

    def contains(self, x: ArrayLike, tol: float = ATOL_POLYTOPE) -> NDArray[np.bool_]:
        """Whether points ``x`` (shape ``(..., m)``) lie in the polytope, up to ``tol``
        times its extent."""
        x = np.asarray(x, dtype=float)
        slack = x @ self.normals.T - self.offsets
        return np.all(slack <= tol * max(_extent(self.generators, self.centre), 1.0), axis=-1)

    def to_dict(self) -> dict:
        """JSON-ready dictionary; joints numbered from 1.

        Keys: ``joints``, ``lower``, ``upper``, ``centre``, ``dimension``, ``normals``,
        ``offsets``, ``vertices``, ``guaranteed_speed``, ``limiting_direction``.
        """
        return {
            "joints": [j + 1 for j in self.joints],
            "lower": self.lower.tolist(),
            "upper": self.upper.tolist(),
            "centre": self.centre.tolist(),
            "dimension": self.dimension,
            "normals": self.normals.tolist(),
            "offsets": self.offsets.tolist(),
            "vertices": self.vertices.tolist(),
            "guaranteed_speed": self.guaranteed_speed,
            "limiting_direction": self.limiting_direction.tolist(),
        }


def _extent(G: NDArray[np.float64], c: NDArray[np.float64]) -> float:
    """``||c|| + sum_j ||g_j||``: a bound on the size of the polytope."""
    return float(np.linalg.norm(c) + np.linalg.norm(G, axis=0).sum())


def _unique_rows(X: NDArray[np.float64], tol: float) -> NDArray[np.intp]:
    """Indices of the first of each group of rows closer than ``tol`` (max norm)."""
    keep: list[int] = []
    for i, x in enumerate(X):
        if not keep or np.min(np.max(np.abs(X[keep] - x), axis=-1)) > tol:
            keep.append(i)
    return np.array(keep, dtype=np.intp)


def _facets(Gp: NDArray[np.float64], cp: NDArray[np.float64]
            ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unit facet normals and offsets of the full-dimensional zonotope ``cp + Gp [-1, 1]^n``
    in ``R^d`` (``Gp`` has rank ``d``)."""
    d, n = Gp.shape
    U, valid = facet_normals(Gp[..., None], subsets(n, d - 1))
    U = U[..., 0].T[valid[:, 0]]  # (C', d)
    U = np.concatenate([U, -U])
    U = U[_unique_rows(U, ATOL_POLYTOPE)]
    b = U @ cp + np.abs(U @ Gp).sum(axis=-1)
    return U, b


def _vertices(Gp: NDArray[np.float64], cp: NDArray[np.float64], A: NDArray[np.float64],
              b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Vertices of ``cp + Gp [-1, 1]^n``: the sign patterns whose point lies on facets of
    full rank ``d``."""
    d, n = Gp.shape
    moving = np.flatnonzero(np.linalg.norm(Gp, axis=0) > 0)
    signs = 1.0 - 2.0 * ((np.arange(2 ** len(moving))[:, None] >> np.arange(len(moving))) & 1)
    points = cp + signs @ Gp[:, moving].T  # (2^n, d)
    tol = ATOL_POLYTOPE * max(_extent(Gp, cp), 1.0)
    active = (points @ A.T) >= b - tol  # (2^n, F)
    is_vertex = np.array([np.linalg.matrix_rank(A[row]) == d if row.sum() >= d else False
                          for row in active], dtype=bool)
    V = points[is_vertex]
    return V[_unique_rows(V, tol)]


def _polytope(J: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64],
              joints: tuple[int, ...], speed: float, direction: NDArray[np.float64]
              ) -> VelocityPolytope:
    m, n = J.shape
    centre = J @ (0.5 * (hi + lo))
    G = J * (0.5 * (hi - lo))
    lengths = np.linalg.norm(G, axis=0)
    if n:  # a column of rounding residue (an axis through the end effector) is no generator
        G[:, lengths <= RTOL_RANK * lengths.max()] = 0.0
    if n:
        Ub, sv, _ = np.linalg.svd(G, full_matrices=True)
        d = int(np.sum(sv > RTOL_RANK * sv[0])) if sv.size and sv[0] > 0 else 0
    else:
        Ub, d = np.eye(m), 0
    basis, null = Ub[:, :d], Ub[:, d:]
    if d == 0:
        A, b = np.zeros((0, m)), np.zeros(0)
        V = centre[None]
    else:
        Gp, cp = basis.T @ G, basis.T @ centre
        Ad, b = _facets(Gp, cp)
        V = _vertices(Gp, cp, Ad, b) @ basis.T
        A = Ad @ basis.T
    if d < m:
        A = np.concatenate([A, null.T, -null.T])
        b = np.concatenate([b, null.T @ centre, -(null.T @ centre)])
    for arr in (J, lo, hi, centre, G, A, b, V, direction):
        arr.setflags(write=False)
    return VelocityPolytope(jacobian=J, joints=joints, lower=lo, upper=hi, centre=centre,
                            generators=G, dimension=d, normals=A, offsets=b, vertices=V,
                            guaranteed_speed=speed, limiting_direction=direction)


def velocity_polytope(J: ArrayLike, upper: ArrayLike, lower: ArrayLike | None = None
                      ) -> VelocityPolytope:
    """The velocity polytope ``{J qdot : lower <= qdot <= upper}`` of one Jacobian.

    Parameters
    ----------
    J : array_like, shape (m, n)
        Task Jacobian, ``n <= MAX_GENERATORS``.
    upper, lower : float or array_like, shape (n,)
        Joint velocity limits ``lower <= 0 <= upper`` (``lower`` defaults to ``-upper``).

    Returns
    -------
    VelocityPolytope

    Examples
    --------
    >>> P = velocity_polytope([[1.0, 0.0], [0.0, 2.0]], 1.0)
    >>> P.guaranteed_speed, sorted(P.vertices.tolist())
    (1.0, [[-1.0, -2.0], [-1.0, 2.0], [1.0, -2.0], [1.0, 2.0]])
    """
    J = check_jacobian(J, redundant=False, batched=False)
    n = J.shape[1]
    lo, hi = check_velocity_limits(upper, lower, n)
    if n > MAX_GENERATORS:
        raise ValueError(f"velocity_polytope enumerates 2^n sign patterns: n must be at most "
                         f"{MAX_GENERATORS}, got {n}")
    r, u = speed_and_direction(J, hi, lo, sets=np.zeros((1, 0), dtype=np.intp))
    return _polytope(J.copy(), lo.copy(), hi.copy(), tuple(range(n)), float(r[0]), u[0])


def post_failure_polytopes(J: ArrayLike, upper: ArrayLike, lower: ArrayLike | None = None,
                           *, failures: int = 1) -> tuple[VelocityPolytope, ...]:
    """The polytopes ``P_S = {J_{-S} qdot}`` left after each failure set ``S``.

    Parameters
    ----------
    J : array_like, shape (m, n)
    upper, lower : float or array_like, shape (n,)
        Velocity limits of all ``n`` joints (the failed ones are dropped).
    failures : int
        Size ``k`` of the failure sets, ``1 <= k <= n - 1``.

    Returns
    -------
    tuple of VelocityPolytope
        In the order of :func:`ftdesign.probabilities.failure_sets`.

    Examples
    --------
    >>> Ps = post_failure_polytopes([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]], 1.0)
    >>> [round(P.guaranteed_speed, 6) for P in Ps], Ps[0].joints
    ([0.707107, 0.707107, 1.0], (1, 2))
    """
    J = check_jacobian(J, redundant=False, batched=False)
    m, n = J.shape
    lo, hi = check_velocity_limits(upper, lower, n)
    if n > MAX_GENERATORS:
        raise ValueError(f"post_failure_polytopes enumerates 2^n sign patterns: n must be at "
                         f"most {MAX_GENERATORS}, got {n}")
    sets = failure_sets(n, check_failures(failures, n))
    r, u = speed_and_direction(J, hi, lo, sets=sets)
    out = []
    for s, S in enumerate(sets):
        keep = np.setdiff1d(np.arange(n), S)
        out.append(_polytope(J[:, keep].copy(), lo[keep].copy(), hi[keep].copy(),
                             tuple(int(j) for j in keep), float(r[s]), u[s].copy()))
    return tuple(out)


def polygon_vertices(points: ArrayLike) -> NDArray[np.float64]:
    """Vertices of a convex polygon in the plane, counter-clockwise about their centroid.

    Parameters
    ----------
    points : array_like, shape (K, 2)
        The vertices, in any order (a 2-D polytope's :attr:`VelocityPolytope.vertices`).

    Returns
    -------
    ndarray, shape (K, 2)

    Examples
    --------
    >>> polygon_vertices([[1, 1], [-1, -1], [1, -1], [-1, 1]]).tolist()
    [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
    """
    P = np.asarray(points, dtype=float).reshape(-1, 2)
    c = P.mean(axis=0)
    return P[np.argsort(np.arctan2(P[:, 1] - c[1], P[:, 0] - c[0]), kind="stable")]


def polytope_slice(polytope: VelocityPolytope, plane: ArrayLike) -> NDArray[np.float64]:
    """The section of a polytope by a plane through the origin, as a polygon.

    Parameters
    ----------
    polytope : VelocityPolytope
    plane : array_like, shape (2, m)
        Two orthonormal vectors spanning the plane (for the ``xy`` plane of a position
        task, ``[[1, 0, 0], [0, 1, 0]]``).

    Returns
    -------
    ndarray, shape (K, 2)
        Polygon vertices in the plane's coordinates, counter-clockwise (:func:`polygon_vertices`).
        The disc of radius ``guaranteed_speed`` about the origin lies inside.

    Examples
    --------
    >>> cube = velocity_polytope(np.eye(3), 1.0)
    >>> polytope_slice(cube, [[1, 0, 0], [0, 1, 0]]).tolist()
    [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
    """
    B = np.asarray(plane, dtype=float)
    if B.shape != (2, polytope.m) or not np.allclose(B @ B.T, np.eye(2), atol=ATOL_POLYTOPE):
        raise ValueError(f"plane must be two orthonormal vectors of length {polytope.m}, got "
                         f"{B.tolist()}")
    A = polytope.normals @ B.T  # (F, 2)
    b = polytope.offsets
    keep = np.linalg.norm(A, axis=1) > ATOL_POLYTOPE  # a facet parallel to the plane: 0 <= b
    A, b = A[keep], b[keep]
    i, j = np.triu_indices(len(A), 1)
    det = A[i, 0] * A[j, 1] - A[i, 1] * A[j, 0]
    ok = np.abs(det) > ATOL_POLYTOPE
    i, j, det = i[ok], j[ok], det[ok]
    x = np.c_[(b[i] * A[j, 1] - b[j] * A[i, 1]) / det, (A[i, 0] * b[j] - A[j, 0] * b[i]) / det]
    tol = ATOL_POLYTOPE * max(_extent(polytope.generators, polytope.centre), 1.0)
    x = x[np.all(x @ A.T <= b + tol, axis=1)]
    return polygon_vertices(x[_unique_rows(x, tol)])
