"""The planar 4R designs with equal column norms, and the geometry of Fig. 3(a).

A one-parameter curve of Jacobians (not a family of robots in the sense of
:mod:`ftdesign.family`, nor sign-and-order variants as in :mod:`ftdesign.realize.variants`).

For two simultaneous failures of a planar 4R robot the optimum of Fig. 3(a) (Roberts and
Maciejewski 1996, :func:`~ftdesign.multifailure.roberts_maciejewski_4r`) has four columns
of equal norm whose lines are 45 degrees apart. This module holds the pieces of the
argument that it is optimal among all designs with equal column norms (the proof is in the
docstring of :mod:`ftdesign.multifailure.closed_form`):

- **Doubled angles.** Write column ``i`` of ``J`` (``sigma = 1``) as
  ``r_i (cos t_i, sin t_i)`` and let ``w_i = r_i^2 exp(2 i t_i)``. Then
  ``J J^T = I`` is ``sum r_i^2 = 2`` and ``sum w_i = 0``: doubling the angles turns
  isotropy into four complex numbers that sum to zero.
- **The family.** With equal norms (``r_i^2 = 1/2``) four numbers of modulus 1/2 summing to
  zero form two antipodal pairs, ``w = (e^{i a}, -e^{i a}, e^{i b}, -e^{i b}) / 2``. Up to a
  rotation (``a``) and a renumbering of the joints, every equal-norm isotropic design is
  :func:`equal_norm_design` at one value of ``d = (a - b) / 2``, the angle between the
  lines of columns 1 and 3.
- **Its optimum.** :func:`equal_norm_best_spacing` samples ``d`` and returns where each
  objective is largest: ``pi / 4`` for both, lines 45 degrees apart
  (:func:`column_line_gaps`).
- **Its failure pairs.** Two of the six pairs leave perpendicular columns
  (``sigma_min = sigma / sqrt(2)``), the other four columns 45 degrees apart
  (``sigma_min = sigma sin(pi / 8)``): :func:`perpendicular_failure_pairs`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_sigma
from .closed_form import RM4R_WORST
from .design import objective_value
from .objective import check_objective_kind

__all__ = [
    "EQUAL_NORM_SAMPLES",
    "column_line_gaps",
    "equal_norm_best_spacing",
    "equal_norm_design",
    "perpendicular_failure_pairs",
]

#: Values of ``d`` in ``[0, pi/2]`` sampled by :func:`equal_norm_best_spacing` (a 0.5
#: degree spacing, so that ``pi / 4`` is a sample).
EQUAL_NORM_SAMPLES = 181


def equal_norm_design(d: ArrayLike, alpha: float = 0.0, sigma: float = 1.0) -> NDArray[np.float64]:
    """Planar 4R isotropic Jacobians with equal column norms, by the line spacing ``d``.

    Column ``i`` has angle ``t_i = angle(w_i) / 2`` for
    ``w = (e^{i alpha}, -e^{i alpha}, e^{i (alpha - 2 d)}, -e^{i (alpha - 2 d)}) / 2`` and norm
    ``sigma / sqrt(2)``, so that ``J J^T = sigma^2 I``. Columns 1 and 2 (and 3 and 4) are
    perpendicular; the lines of columns 1 and 3 are ``d`` apart.

    Parameters
    ----------
    d : array_like, shape (...)
        Angle between the lines of columns 1 and 3, radians.
    alpha : float
        Rotation: twice the angle of column 1.
    sigma : float
        The singular value.

    Returns
    -------
    ndarray, shape (..., 2, 4)

    Examples
    --------
    >>> J = equal_norm_design(np.pi / 4)
    >>> bool(np.allclose(J @ J.T, np.eye(2)))
    True
    >>> np.degrees(column_line_gaps(J)).round(9).tolist()
    [45.0, 45.0, 45.0, 45.0]
    >>> equal_norm_design([0.0, 0.1, 0.2]).shape
    (3, 2, 4)
    """
    s = check_sigma(sigma)
    d = np.asarray(d, dtype=float)
    first = np.exp(1j * float(alpha)) * np.ones_like(d)
    third = np.exp(1j * (float(alpha) - 2.0 * d))
    w = np.stack([first, -first, third, -third], axis=-1) / 2
    t = np.angle(w) / 2
    return s * np.stack([np.cos(t), np.sin(t)], axis=-2) / np.sqrt(2)


def column_line_gaps(J: ArrayLike) -> NDArray[np.float64]:
    """Angles between consecutive column lines of planar Jacobians, going round once.

    Each column ``j`` defines the line ``{c j}`` through the origin, at an angle in
    ``[0, pi)``. The angles are sorted, and the gaps between neighbours (the last one back
    to the first plus ``pi``) are returned; they sum to ``pi``.

    Parameters
    ----------
    J : array_like, shape (..., 2, n)

    Returns
    -------
    ndarray, shape (..., n)
        Radians.

    Examples
    --------
    >>> from ftdesign.multifailure import roberts_maciejewski_4r
    >>> np.degrees(column_line_gaps(roberts_maciejewski_4r())).round(9).tolist()
    [45.0, 45.0, 45.0, 45.0]
    >>> np.degrees(column_line_gaps([[1.0, 0.0, -1.0], [0.0, 1.0, 1.0]])).round(9).tolist()
    [90.0, 45.0, 45.0]
    """
    J = np.asarray(J, dtype=float)
    if J.ndim < 2 or J.shape[-2] != 2:
        raise ValueError(f"J must have shape (..., 2, n) for planar robots, got {J.shape}")
    ang = np.sort(np.arctan2(J[..., 1, :], J[..., 0, :]) % np.pi, axis=-1)
    return np.diff(np.concatenate([ang, ang[..., :1] + np.pi], axis=-1), axis=-1)


def equal_norm_best_spacing(objective: str = "weighted",
                            samples: int = EQUAL_NORM_SAMPLES) -> float:
    """The line spacing ``d`` at which an objective is largest among equal-norm designs.

    Evaluates the two-failure ``objective`` (equal probabilities) of
    :func:`equal_norm_design` at ``samples`` equally spaced ``d`` in ``[0, pi / 2]`` (the
    other spacings repeat these up to a renumbering of the joints) and returns the
    maximizer (the first of ties).

    Parameters
    ----------
    objective : {"weighted", "worst"}
    samples : int
        At least 2.

    Returns
    -------
    float
        Radians; ``pi / 4`` for both objectives.

    Examples
    --------
    >>> round(float(np.degrees(equal_norm_best_spacing("weighted"))), 9)
    45.0
    >>> round(float(np.degrees(equal_norm_best_spacing("worst"))), 9)
    45.0
    """
    kind = check_objective_kind(objective)
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
    d = np.linspace(0.0, np.pi / 2, int(samples))
    values = objective_value(equal_norm_design(d), None, 2, kind)
    return float(d[np.argmax(values)])


def perpendicular_failure_pairs(design: Any) -> NDArray[np.intp]:
    """Failure pairs of a Fig. 3(a) design that leave two perpendicular columns.

    In a design with four columns of norm ``sigma / sqrt(2)`` whose lines are 45 degrees
    apart, each failure pair leaves either two perpendicular columns (``sigma_min =
    sigma / sqrt(2)``) or two columns 45 degrees apart (``sigma_min = sigma sin(pi/8)``).
    A pair counts as perpendicular when its ``sigma_min`` lies above the midpoint of the
    two values. Which pairs they are depends on the joint numbering.

    Parameters
    ----------
    design : MultiFailureDesign
        A two-failure planar 4R design (its ``failure_sets``, ``post_failure_sigma_min``
        and ``sigma``).

    Returns
    -------
    ndarray of int, shape (p, 2)
        0-based joints of each such pair, in the order of ``design.failure_sets``.

    Examples
    --------
    >>> from ftdesign.multifailure import design_multiple_failures, roberts_maciejewski_4r
    >>> from ftdesign.measures import failure_sets, post_failure_sigma_min
    >>> from types import SimpleNamespace
    >>> J = roberts_maciejewski_4r()
    >>> d = SimpleNamespace(failure_sets=failure_sets(4, 2), sigma=1.0,
    ...                     post_failure_sigma_min=post_failure_sigma_min(J, 2))
    >>> perpendicular_failure_pairs(d).tolist()
    [[0, 2], [1, 3]]
    """
    sets = np.asarray(design.failure_sets)
    if sets.ndim != 2 or sets.shape[1] != 2:
        raise ValueError(f"design must be for two simultaneous failures, got failure sets "
                         f"of shape {sets.shape}")
    midpoint = 0.5 * design.sigma * (RM4R_WORST + 1 / np.sqrt(2))
    return sets[np.asarray(design.post_failure_sigma_min) > midpoint]
