"""An upper bound on the k-failure objectives of isotropic Jacobians.

For ``J = sigma Q`` with orthonormal null-space basis ``N`` (``n x r``) and a failure set
``S`` of ``k`` joints, let ``H_S = N_S N_S^T`` (``k x k``) so that
``sigma_min(S)^2 = sigma^2 lambda_min(H_S)`` (see :mod:`ftdesign.multifailure.objective`).
Two facts bound every design:

- ``lambda_min(H_S)^k <= det(H_S) =: d_S`` (all eigenvalues are at least the smallest);
- ``sum_{|S| = k} d_S = C(r, k)``: the sum of the principal ``k x k`` minors of the
  projector ``N N^T`` is the elementary symmetric function ``e_k`` of its eigenvalues
  (``r`` ones and ``n - r`` zeros).

So ``sigma_min(S) <= sigma d_S^q`` with ``q = 1 / (2k)``, and

- worst case: ``min_S sigma_min(S) <= sigma (C(r, k) / s)^q`` over the ``s`` sets that can
  occur;
- weighted: by Hoelder's inequality ``sum_S w_S d_S^q <= (sum_S w_S^(1/(1-q)))^(1-q)
  C(r, k)^q``.

Both are also at most ``sigma``. For ``k = 1`` the weighted bound is
``sigma sqrt(r sum w_i^2)``, the value of eq. (29) before any norm is clamped, so it is
attained whenever eq. (29) needs no clamping; for ``k >= 2`` it is generally not attained
(Fig. 3(a): 0.4908 against the bound 0.6389) and serves as a certificate of how far an
optimized design can be from the optimum.
"""

from __future__ import annotations

from math import comb

import numpy as np
from numpy.typing import ArrayLike

from ..probabilities import failure_set_weights
from .objective import check_failure_problem

__all__ = ["objective_upper_bound"]


def objective_upper_bound(
    task_dim: int,
    probabilities: ArrayLike,
    failures: int,
    *,
    objective: str = "weighted",
    sigma: float = 1.0,
) -> float:
    """Upper bound on the ``k``-failure objective of every isotropic ``m x n`` Jacobian.

    Parameters
    ----------
    task_dim : int
        Number of rows ``m`` of the Jacobians bounded.
    probabilities : array_like, shape (n,)
        Joint failure probabilities; they set the weights ``w_S`` of the failure sets
        (:func:`~ftdesign.probabilities.failure_set_weights`) and which sets can occur.
    failures : int
        ``k``, ``1 <= k <= n - m``.
    objective : {"weighted", "worst"}
        The objective bounded.
    sigma : float
        Singular value of the isotropic Jacobians (the bound scales with it).

    Returns
    -------
    float

    Examples
    --------
    >>> round(objective_upper_bound(2, [1, 1, 1, 1], 2), 4)  # Fig. 3(a) reaches 0.4908
    0.6389
    >>> round(objective_upper_bound(2, [1, 1, 1], 1), 6)  # eq. (15): 1/sqrt(3)
    0.57735
    """
    p, m, k, kind, s = check_failure_problem(task_dim, probabilities, failures,
                                             objective=objective, sigma=sigma)
    n = p.size
    w = failure_set_weights(p, n, k)
    w = w[w > 0]
    q = 1.0 / (2 * k)
    total = comb(n - m, k)
    if kind == "worst":
        bound = (total / w.size) ** q
    else:
        bound = float(np.sum(w ** (1.0 / (1.0 - q))) ** (1.0 - q) * total**q)
    return s * min(1.0, bound)
