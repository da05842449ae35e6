"""Joint failure probabilities and the weights ftdesign derives from them.

Two words, two meanings, everywhere in ftdesign:

- ``probabilities`` ``p_i`` are joint failure probabilities, each in [0, 1]
  (:func:`ftdesign.checks.check_probabilities`);
- ``weights`` are non-negative and normalized by ftdesign: ``w_i = p_i / sum p`` for one
  failure (eq. 4, :func:`weights_from_probabilities`), and for ``k`` simultaneous failures
  each failure set ``S`` (a ``k``-subset of the joints) is weighted by the product of its
  joints' probabilities, normalized over all sets of size ``k``
  (:func:`failure_set_weights`)::

      w_S = prod_{i in S} p_i / sum_{|T| = k} prod_{i in T} p_i

  This is the probability that exactly the joints of ``S`` fail given that exactly ``k``
  joints fail, when joints fail independently and each probability is small (the odds
  ``p / (1 - p)`` are then close to ``p``). For ``k = 1`` it reduces to eq. (4).

When no probabilities are given, every joint is equally likely to fail: each gets
``1 / n`` (:func:`probabilities_or_equal`), which are also the weights.

Weights of any scale (a parameter named ``weights``) are normalized to sum to one by
:func:`normalized_weights`; probabilities become weights through
:func:`weights_from_probabilities`.

Probabilities from reliability data: with a constant failure rate ``lambda_i`` (the
exponential model of reliability engineering, MTBF ``= 1 / lambda_i``), the probability
that joint ``i`` fails during a mission of length ``t`` is::

    p_i = 1 - exp(-lambda_i t) = 1 - exp(-t / MTBF_i)

These are the ``p_i`` of eq. (4) of Xie & Maciejewski (2018); the measure only uses their
ratios ``w_i = p_i / sum p``. For short missions (``lambda t << 1``) the weights tend to
``lambda_i / sum lambda``, independent of ``t``; for long missions every ``p_i`` tends to
one and the weights become equal. Rates and MTBF must use the same time unit as ``t``.
"""

from __future__ import annotations

from functools import lru_cache
from itertools import combinations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import (
    check_failures,
    check_probabilities,
    check_sigma,
    check_vector,
    check_weights,
)

__all__ = [
    "failure_set_weights",
    "failure_sets",
    "normalized_weights",
    "probabilities_from_failure_rates",
    "probabilities_from_mtbf",
    "probabilities_or_equal",
    "weights_from_probabilities",
    "DEFAULT_CONCENTRATION",
]

#: Dirichlet concentration of sampled failure weights (the feasibility study of
#: :mod:`ftdesign.spatial7r.feasibility`): above 1 concentrates samples near equal weights,
#: the region the paper asks about.
DEFAULT_CONCENTRATION = 8.0


def probabilities_or_equal(
    probabilities: ArrayLike | None, n: int, name: str = "probabilities"
) -> NDArray[np.float64]:
    """Checked probabilities, or equal ones (``1 / n`` each) when ``probabilities`` is None.

    Parameters
    ----------
    probabilities : array_like, shape (n,), or None
        Joint failure probabilities, each in [0, 1]
        (:func:`~ftdesign.checks.check_probabilities`).
    n : int
        Number of joints.
    name : str
        Argument name used in error messages.

    Returns
    -------
    ndarray, shape (n,)
        ``probabilities`` as a float array, or ``1 / n`` for each joint.

    Examples
    --------
    >>> probabilities_or_equal(None, 4).tolist()
    [0.25, 0.25, 0.25, 0.25]
    >>> probabilities_or_equal([0.1, 0.2], 2).tolist()
    [0.1, 0.2]
    """
    if probabilities is None:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n (the number of joints) must be a positive integer, got {n!r}")
        return np.full(int(n), 1.0 / int(n))
    return check_probabilities(probabilities, n, name=name)


def normalized_weights(
    weights: ArrayLike, n: int | None = None, name: str = "weights"
) -> NDArray[np.float64]:
    """Non-negative weights of any scale, checked and scaled to sum to one.

    Parameters
    ----------
    weights : array_like, shape (n,)
        Non-negative, not all zero.
    n, name
        Required length and the argument name in error messages, as for
        :func:`~ftdesign.checks.check_weights`.

    Returns
    -------
    ndarray, shape (n,)
        ``w / sum w``.

    Examples
    --------
    >>> normalized_weights([1, 1, 2]).tolist()
    [0.25, 0.25, 0.5]
    """
    w = check_weights(weights, n, name=name)
    return w / w.sum()


def weights_from_probabilities(
    probabilities: ArrayLike, n: int | None = None, name: str = "probabilities"
) -> NDArray[np.float64]:
    """Normalized weights ``w_i = p_i / sum p`` of eq. (4).

    Parameters
    ----------
    probabilities : array_like, shape (n,)
        Joint failure probabilities, each in [0, 1], not all zero.
    n, name
        Required number of joints and the argument name in error messages, as for
        :func:`~ftdesign.checks.check_probabilities`.

    Returns
    -------
    ndarray, shape (n,)
        Weights summing to one.

    Examples
    --------
    >>> weights_from_probabilities([0.1, 0.1, 0.2])
    array([0.25, 0.25, 0.5 ])
    """
    p = check_probabilities(probabilities, n, name=name)
    return p / p.sum()


@lru_cache(maxsize=128)
def _failure_sets_cached(n: int, k: int) -> NDArray[np.intp]:
    sets = np.array(list(combinations(range(n), k)), dtype=np.intp).reshape(-1, k)
    sets.setflags(write=False)
    return sets


def failure_sets(n: int, k: int = 1) -> NDArray[np.intp]:
    """All sets of ``k`` joints out of ``n``, 0-based, in lexicographic order.

    Parameters
    ----------
    n : int
        Number of joints.
    k : int
        Number of simultaneous failures, ``1 <= k <= n - 1``.

    Returns
    -------
    ndarray of int, shape (C(n, k), k)

    Examples
    --------
    >>> failure_sets(3, 2).tolist()
    [[0, 1], [0, 2], [1, 2]]
    """
    k = check_failures(k, n)
    return _failure_sets_cached(int(n), k)


def failure_set_weights(
    probabilities: ArrayLike | None, n: int, k: int = 1
) -> NDArray[np.float64]:
    """Weight of each ``k``-joint failure set (see the module docstring).

    Parameters
    ----------
    probabilities : array_like, shape (n,), or None
        Joint failure probabilities; ``None`` means all joints equally likely to fail.
    n : int
        Number of joints.
    k : int
        Number of simultaneous failures.

    Returns
    -------
    ndarray, shape (C(n, k),)
        Non-negative weights summing to one, in the order of :func:`failure_sets`.

    Raises
    ------
    ValueError
        If no ``k``-set has a non-zero probability (fewer than ``k`` joints can fail).

    Examples
    --------
    >>> failure_set_weights([0.5, 0.5, 0.0], 3, 1)
    array([0.5, 0.5, 0. ])
    >>> failure_set_weights(None, 4, 2).round(4).tolist()
    [0.1667, 0.1667, 0.1667, 0.1667, 0.1667, 0.1667]
    """
    sets = failure_sets(n, k)
    if probabilities is None:
        return np.full(len(sets), 1.0 / len(sets))
    p = check_probabilities(probabilities, n)
    prod = np.prod(p[sets], axis=1)
    total = prod.sum()
    if total <= 0:
        raise ValueError(
            f"probabilities must leave at least {k} joints with a non-zero failure "
            f"probability for {k} simultaneous failures, got {p.tolist()}"
        )
    return prod / total


def probabilities_from_failure_rates(
    rates: ArrayLike, mission_time: float, n: int | None = None
) -> NDArray[np.float64]:
    """Failure probabilities ``p_i = 1 - exp(-lambda_i t)``.

    Parameters
    ----------
    rates : array_like, shape (n,)
        Constant failure rate of each joint, >= 0 (0: the joint never fails), per unit time.
    mission_time : float
        Mission length ``t`` > 0, in the same time unit.
    n : int, optional
        Required number of joints.

    Returns
    -------
    ndarray, shape (n,)

    Examples
    --------
    >>> probabilities_from_failure_rates([1e-4, 2e-4], 1000.0).round(6).tolist()
    [0.095163, 0.181269]
    """
    lam = check_vector(rates, n, "failure rates")
    if np.any(lam < 0):
        raise ValueError(f"failure rates must be non-negative, got {lam.tolist()}")
    t = check_sigma(mission_time, "mission time")
    p = -np.expm1(-lam * t)
    return check_probabilities(p, n, "probabilities from failure rates")


def probabilities_from_mtbf(
    mtbf: ArrayLike, mission_time: float, n: int | None = None
) -> NDArray[np.float64]:
    """Failure probabilities ``p_i = 1 - exp(-t / MTBF_i)``.

    Parameters
    ----------
    mtbf : array_like, shape (n,)
        Mean time between failures of each joint, > 0, in the time unit of
        ``mission_time``.
    mission_time, n
        As for :func:`probabilities_from_failure_rates`, which this calls with the rates
        ``1 / MTBF``.

    Returns
    -------
    ndarray, shape (n,)

    Examples
    --------
    >>> probabilities_from_mtbf([10_000.0, 5_000.0], 1000.0).round(6).tolist()
    [0.095163, 0.181269]
    """
    m = check_vector(mtbf, n, "MTBF")
    if np.any(m <= 0):
        raise ValueError(f"MTBF must be positive, got {m.tolist()}")
    return probabilities_from_failure_rates(1.0 / m, mission_time, n)
