"""The isotropy residual of a revolute Jacobian and its analytic derivatives (private).

With the column norms fixed by eq. (23), the Jacobian ``J(theta)`` of eq. (22) is an
optimally fault-tolerant isotropic revolute Jacobian exactly when
``R = J J^T / sigma^2 - I = 0`` (then ``J^T J / sigma^2`` is the projector onto the row
space, whose diagonal ``1 - nu_i^2`` fixes the null-space row norms ``nu_i``). The residual
is the upper triangle of ``R`` (21 entries). Three combinations of them vanish
identically on the parameterization (the traces of the linear block, of the angular block,
and of the linear-angular cross block), so at most 18 are independent.

A common rotation of the world frame maps solutions to solutions (a three-dimensional
gauge symmetry). It is fixed by holding one "gauge" joint at ``omega = z``,
``v || x``, i.e. at the angles :data:`GAUGE_ANGLES`; the other ``3 (n - 1)`` angles are
the unknowns.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._compiled import resolve_backend
from .parameterization import TASK_DIM, column_derivatives, columns_from_angles

#: Angles (alpha, beta, gamma) of the gauge joint: omega = z, v along x.
GAUGE_ANGLES = (0.0, np.pi / 2, 0.0)

_IU = np.triu_indices(TASK_DIM)

#: Entries of the residual, the upper triangle of a 6 x 6 matrix.
RESIDUAL_SIZE = _IU[0].size


class IsotropyProblem:
    """Residual ``J J^T / sigma^2 - I`` (upper triangle) as a function of the free angles.

    Parameters
    ----------
    n : int
        Number of joints.
    gauge : int
        Index of the joint held at :data:`GAUGE_ANGLES`.
    """

    def __init__(self, n: int, gauge: int):
        self.n = n
        self.gauge = gauge
        self.free = np.array([i for i in range(n) if i != gauge], dtype=np.intp)
        self.sigma2 = n / 3.0
        # compiled twins of the three methods below (the fast extra), the same values to
        # rounding; numpy's per-call overhead dominates these 6 x n evaluations
        self._kernels = None
        if resolve_backend("auto") == "numba":
            from .._compiled import spatial7r

            self._kernels = spatial7r
            self._consts = spatial7r.constants(gauge, GAUGE_ANGLES, self.sigma2)

    def angles(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        th = np.empty((self.n, 3))
        th[self.gauge] = GAUGE_ANGLES
        th[self.free] = x.reshape(-1, 3)
        return th

    def _compiled(self, fn: Any, x: NDArray[np.float64], v_norms: NDArray[np.float64],
                  shape: tuple[int, ...]) -> NDArray[np.float64]:
        out = np.empty(shape)
        fn(np.asarray(x, dtype=np.float64), np.asarray(v_norms, dtype=np.float64),
           *self._consts, out)
        return out

    def fit(self, x0: NDArray[np.float64], v_norms: NDArray[np.float64], tol: float,
            max_nfev: int, factor: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Compiled MINPACK ``lmder`` from ``x0`` (compiled residuals only): the end point
        and its residual, as :func:`ftdesign.spatial7r.solver.lm_fit` returns them."""
        x = np.array(x0, dtype=np.float64)
        fvec = np.empty(RESIDUAL_SIZE)
        self._kernels.fit_isotropy(x, np.ascontiguousarray(v_norms, dtype=np.float64),
                                   *self._consts, tol, int(max_nfev), factor, fvec)
        return x, fvec

    def residual(self, x: NDArray[np.float64], v_norms: NDArray[np.float64]) -> NDArray[np.float64]:
        if self._kernels is not None:
            return self._compiled(self._kernels.residual, x, v_norms, (_IU[0].size,))
        J = columns_from_angles(self.angles(x), v_norms)
        return (J @ J.T / self.sigma2 - np.eye(TASK_DIM))[_IU]

    def jacobian_angles(
        self, x: NDArray[np.float64], v_norms: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """d residual / d free angles, shape (21, 3 (n - 1))."""
        if self._kernels is not None:
            return self._compiled(self._kernels.jacobian_angles, x, v_norms, (_IU[0].size, x.size))
        th = self.angles(x)
        J = columns_from_angles(th, v_norms)
        D = column_derivatives(th[self.free], v_norms[self.free])  # (n-1, 3, 6)
        Jf = J[:, self.free].T  # (n-1, 6)
        outer = D[..., :, None] * Jf[:, None, None, :]  # (n-1, 3, 6, 6)
        sym = (outer + np.swapaxes(outer, -1, -2)) / self.sigma2
        return sym[..., _IU[0], _IU[1]].reshape(-1, _IU[0].size).T

    def jacobian_norms(
        self, x: NDArray[np.float64], v_norms: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """d residual / d ||v_i||, shape (21, n)."""
        if self._kernels is not None:
            return self._compiled(self._kernels.jacobian_norms, x, v_norms, (_IU[0].size, self.n))
        th = self.angles(x)
        J = columns_from_angles(th, v_norms)
        safe = np.where(v_norms > 0, v_norms, 1.0)
        dirs = J[:3] / safe  # unit directions of v_i (any unit vector where ||v_i|| = 0)
        dcol = np.zeros((self.n, TASK_DIM))
        dcol[:, :3] = dirs.T
        outer = dcol[:, :, None] * J.T[:, None, :]
        sym = (outer + np.swapaxes(outer, -1, -2)) / self.sigma2
        return sym[:, _IU[0], _IU[1]].T


def row_norms_from_weights(w: NDArray[np.float64], redundancy: int) -> NDArray[np.float64]:
    """Unclamped optimal row norms ``sqrt(r) w / ||w||`` (eq. 15 and 29 without clamping)."""
    return np.sqrt(redundancy) * w / np.linalg.norm(w)


def row_norms_derivative(w: NDArray[np.float64], redundancy: int) -> NDArray[np.float64]:
    """d nu / d w for :func:`row_norms_from_weights`, shape (n, n)."""
    norm = np.linalg.norm(w)
    u = w / norm
    return np.sqrt(redundancy) * (np.eye(w.size) - np.outer(u, u)) / norm
