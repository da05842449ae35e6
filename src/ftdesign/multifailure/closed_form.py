"""Closed-form optimal isotropic Jacobians for simultaneous joint failures.

Three cases have an exact answer, used as fast paths by
:func:`ftdesign.multifailure.design_multiple_failures` and as test oracles:

- **Certain failures** (Section III.D.2, Fig. 3(b)). Let ``U`` be the joints with a
  non-zero failure probability. If ``|U| <= n - m`` then ``J = sigma [0_U  Q']`` with the
  columns of ``U`` zero and ``Q'`` (``m x (n - |U|)``) with orthonormal rows reaches
  ``sigma_min = sigma`` after every failure set that can occur. This is optimal for both
  objectives, because removing columns from ``sigma Q`` never leaves a singular value
  above ``sigma`` (interlacing), and it is the only kind of optimum: ``sigma_min(S) =
  sigma`` needs ``Q_R Q_R^T = I``, i.e. ``Q_S = 0``. A zero planar or positioning column
  ``z_i x (p_e - p_i)`` puts the end effector on joint ``i``'s axis.
- **One failure, weighted** (eq. 15 and 29): :func:`ftdesign.isotropic.isotropic_design`.
- **One failure, worst case**: the ``s`` joints that can fail get null-space row norms
  ``min(1, sqrt(r / s))``, i.e. eq. (29) with equal weights on them. The squared row
  norms sum to ``r`` and each is at most one, so the smallest of ``s`` of them is at most
  ``min(1, sqrt(r / s))``: no design has a larger worst case.

For the planar 4R robot with two simultaneous failures and equal probabilities (Fig. 3(a),
Roberts and Maciejewski 1996) :func:`roberts_maciejewski_4r` gives the optimum found by
the optimizer from every start tried: all four columns have norm ``sigma / sqrt(2)`` and
lie, as lines through the origin, 45 degrees apart. Each pair of remaining columns is then
either perpendicular (two of the six failure pairs, ``sigma_min = sigma / sqrt(2)``) or 45
degrees apart (four pairs, ``sigma_min = sigma sin(pi / 8)``).

Among designs with equal column norms it is optimal for both objectives, by this argument
(``sigma = 1``). Write column ``i`` as ``r_i (cos t_i, sin t_i)`` and let
``w_i = r_i^2 exp(2 i t_i)``. Isotropy is ``sum r_i^2 = 2`` and ``sum w_i = 0``. After the
pair ``{a, b}`` fails, ``sigma_min^2 = 1 - ||Q_ab||^2 = 1 - (r_a^2 + r_b^2 + |w_a + w_b|)
/ 2``. With equal norms, four complex numbers of modulus 1/2 that sum to zero form two
antipodal pairs, ``(e^{i alpha}, -e^{i alpha}, e^{i beta}, -e^{i beta}) / 2``. Their two
antipodal pairs leave ``sigma_min = 1/sqrt(2)``. With ``d = (alpha - beta) / 2``, two
pairs have ``|w_a + w_b| = |cos d|`` and two have ``|sin d|``. The worst case
``sqrt((1 - max(|cos d|, |sin d|)) / 2)`` is largest, ``sin(pi/8)``, when ``|cos d| =
|sin d|``. For ``d`` in ``[0, pi/2]`` the weighted objective is
``(sqrt(2) / 6) (1 + (sqrt(2) - 1) sin(d/2) + cos(d/2))``, which is largest at
``d = pi/4``. Both optima mean column lines 45 degrees apart. Designs with unequal column
norms are covered only numerically, by 200 random starts and by a brute-force grid in the
tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_probabilities, check_sigma, check_task_dim
from ..isotropic import isotropic_design
from .objective import check_failure_problem, check_objective_kind

__all__ = [
    "ClosedFormDesign",
    "RM4R_COLUMN_ANGLES_DEG",
    "RM4R_WEIGHTED",
    "RM4R_WORST",
    "roberts_maciejewski_4r",
    "certain_failure_jacobian",
    "closed_form_design",
    "single_failure_design",
]

#: Fig. 3(a): directions of the four columns of the Roberts-Maciejewski planar 4R optimum.
RM4R_COLUMN_ANGLES_DEG = (0.0, 45.0, 90.0, 135.0)
#: Its weighted two-failure objective for sigma = 1: (2 / sqrt(2) + 4 sin(pi/8)) / 6.
RM4R_WEIGHTED = float((np.sqrt(2.0) + 4.0 * np.sin(np.pi / 8)) / 6.0)
#: Its worst-case two-failure objective for sigma = 1: sin(pi / 8).
RM4R_WORST = float(np.sin(np.pi / 8))


@dataclass(frozen=True)
class ClosedFormDesign:
    """An exact optimum: the Jacobian and the rule that produced it.

    Attributes
    ----------
    jacobian : ndarray, shape (m, n)
    rule : str
        ``"certain failures"``, ``"single failure (eq. 15/29)"`` or
        ``"single failure, worst case"``.
    """

    jacobian: NDArray[np.float64]
    rule: str


def roberts_maciejewski_4r(sigma: float = 1.0) -> NDArray[np.float64]:
    """The planar 4R Jacobian of Fig. 3(a) (Roberts and Maciejewski 1996).

    Column ``i`` is ``sigma / sqrt(2) (cos t_i, sin t_i)`` with ``t = 0, 45, 90, 135``
    degrees; ``J J^T = sigma^2 I``.

    Parameters
    ----------
    sigma : float

    Returns
    -------
    ndarray, shape (2, 4)

    Examples
    --------
    >>> J = roberts_maciejewski_4r()
    >>> bool(np.allclose(J @ J.T, np.eye(2)))
    True
    """
    s = check_sigma(sigma)
    t = np.radians(RM4R_COLUMN_ANGLES_DEG)
    return s / np.sqrt(2.0) * np.vstack([np.cos(t), np.sin(t)])


def certain_failure_jacobian(
    task_dim: int, n: int, joints: ArrayLike, sigma: float = 1.0
) -> NDArray[np.float64]:
    """Isotropic Jacobian whose columns ``joints`` are zero (the end effector on their axes).

    The other columns are the equal-probability single-failure optimum of eq. (15)/(29)
    for the remaining ``n - len(joints)`` joints (the identity when exactly ``m`` remain),
    which is one choice among the optimal designs for the certain failures.

    Parameters
    ----------
    task_dim, n : int
        Size ``m x n`` of the Jacobian.
    joints : array_like of int
        0-based joints with zero columns, at most ``n - m`` of them.
    sigma : float

    Returns
    -------
    ndarray, shape (m, n)

    Examples
    --------
    >>> certain_failure_jacobian(2, 4, [0, 2]).tolist()
    [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    """
    s = check_sigma(sigma)
    m = check_task_dim(task_dim, n)
    U = np.unique(np.asarray(joints, dtype=int))
    if U.size and (U.min() < 0 or U.max() >= n):
        raise ValueError(f"joints must be in [0, {n - 1}], got {U.tolist()}")
    if U.size > n - m:
        raise ValueError(
            f"at most n - m = {n - m} columns can be zero in an isotropic {m} x {n} "
            f"Jacobian, got {U.size} joints"
        )
    rest = np.setdiff1d(np.arange(n), U)
    J = np.zeros((m, n))
    if rest.size == m:
        J[:, rest] = s * np.eye(m)
    else:
        J[:, rest] = isotropic_design(m, np.ones(rest.size), s).jacobian
    return J


def single_failure_design(
    task_dim: int,
    probabilities: ArrayLike,
    objective: str = "weighted",
    sigma: float = 1.0,
) -> ClosedFormDesign:
    """The optimal isotropic Jacobian for one failure, for either objective.

    ``"weighted"`` is eq. (15) / (29) for the probabilities as given. ``"worst"`` is the
    same construction with equal weights on the joints that can fail (``p_i > 0``) and zero
    on the others: their null-space row norms ``min(1, sqrt(r / s))`` make the worst case
    over the ``s`` failures that can occur as large as it can be (module docstring).

    Parameters
    ----------
    task_dim, probabilities, objective, sigma
        As for :func:`closed_form_design` (one failure: ``k = 1``).

    Returns
    -------
    ClosedFormDesign
        Rule ``"single failure (eq. 15/29)"`` or ``"single failure, worst case"``.

    Examples
    --------
    >>> d = single_failure_design(2, [0.7, 0.2, 0.0], "worst")
    >>> d.rule, np.linalg.norm(d.jacobian, axis=0).round(6).tolist()  # joint 3 never fails
    ('single failure, worst case', [0.707107, 0.707107, 1.0])
    """
    p = check_probabilities(probabilities)
    kind = check_objective_kind(objective)
    if kind == "weighted":
        return ClosedFormDesign(isotropic_design(task_dim, p, sigma).jacobian,
                                "single failure (eq. 15/29)")
    return ClosedFormDesign(isotropic_design(task_dim, (p > 0).astype(float), sigma).jacobian,
                            "single failure, worst case")


def closed_form_design(
    task_dim: int,
    probabilities: ArrayLike,
    failures: int,
    *,
    objective: str = "weighted",
    sigma: float = 1.0,
) -> ClosedFormDesign | None:
    """The exact optimum when one of the closed-form cases applies, else ``None``.

    Parameters
    ----------
    task_dim : int
        Task dimension ``m``.
    probabilities : array_like, shape (n,)
        Joint failure probabilities; the joints with ``p_i > 0`` are those that can fail.
    failures : int
        Number ``k`` of simultaneous failures.
    objective : {"weighted", "worst"}
    sigma : float
        Singular value of the isotropic Jacobian.

    Returns
    -------
    ClosedFormDesign or None

    Examples
    --------
    >>> closed_form_design(2, [1, 0, 1, 0], 2).rule
    'certain failures'
    >>> closed_form_design(2, [1, 1, 1, 1], 2) is None
    True
    """
    p, m, k, kind, s = check_failure_problem(task_dim, probabilities, failures,
                                             objective=objective, sigma=sigma)
    n = p.size
    U = np.flatnonzero(p > 0)
    if U.size < k:
        raise ValueError(
            f"probabilities must leave at least {k} joints with a non-zero failure "
            f"probability for {k} simultaneous failures, got {p.tolist()}"
        )
    if U.size <= n - m:
        return ClosedFormDesign(certain_failure_jacobian(m, n, U, s), "certain failures")
    if k == 1:
        return single_failure_design(m, p, kind, s)
    return None
