"""P(success) of a mission from constant joint failure rates and P(complete)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..checks import check_sigma, check_vector

__all__ = ["NEGLECTED", "success_probability"]

#: What :func:`success_probability` leaves out, as the JSON states it.
NEGLECTED = (
    "two or more failures during the task are counted as a lost task",
    "which joint fails is weighted by p_i / sum p (eq. 4), not by the exact odds "
    "p_i / (1 - p_i) of exactly one failure",
    "the lock falls in segment k with weight tau_k: uniform, or proportional to the "
    "segment's duration when the path has times (constant rates lock uniformly in time)",
)


def success_probability(rates: ArrayLike, duration: float, completion: float
                        ) -> dict[str, Any]:
    """``P(success) = P(no failure) + P(exactly one failure) P(complete)``.

    Parameters
    ----------
    rates : array_like, shape (n,)
        Constant failure rate of each joint, per unit time, >= 0 (``inf``: fails surely).
    duration : float
        The task's duration, > 0, same time unit.
    completion : float
        P(complete), in [0, 1].

    Returns
    -------
    dict
        ``no_failure``, ``one_failure``, ``completion``, ``success`` and ``neglected``.

    Examples
    --------
    >>> d = success_probability([1e-3, 1e-3, 2e-3], 10.0, 0.5)
    >>> round(d["no_failure"], 6), round(d["success"], 6)
    (0.960789, 0.98015)
    """
    lam = check_vector(rates, None, "failure rates")
    if np.any(np.isnan(lam)) or np.any(lam < 0):
        raise ValueError(f"failure rates must be non-negative, got {lam.tolist()}")
    t = check_sigma(duration, "duration")
    if not 0.0 <= completion <= 1.0:
        raise ValueError(f"completion must be a probability, got {completion!r}")
    survive = np.exp(-lam * t)
    p0 = float(np.prod(survive))
    p1 = float(sum((1.0 - survive[i]) * np.prod(np.delete(survive, i))
                   for i in range(lam.size)))
    return {"no_failure": p0, "one_failure": p1, "completion": float(completion),
            "success": p0 + p1 * float(completion), "neglected": list(NEGLECTED)}
