"""Joint failure probabilities from reliability data.

With a constant failure rate ``lambda_i`` (the exponential model of reliability
engineering, MTBF ``= 1 / lambda_i``), the probability that joint ``i`` fails during a
mission of length ``t`` is::

    p_i = 1 - exp(-lambda_i t) = 1 - exp(-t / MTBF_i)

These are the ``p_i`` of eq. (4) of Xie & Maciejewski (2018); the measure only uses their
ratios ``w_i = p_i / sum p``. For short missions (``lambda t << 1``) the weights tend to
``lambda_i / sum lambda``, independent of ``t``; for long missions every ``p_i`` tends to
one and the weights become equal. Rates and MTBF must use the same time unit as ``t``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_probabilities, check_sigma, check_vector

__all__ = ["probabilities_from_failure_rates", "probabilities_from_mtbf"]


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
        Mean time between failures of each joint, > 0.
    mission_time : float
        Mission length ``t`` > 0, in the same time unit.
    n : int, optional
        Required number of joints.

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
