"""Sign-and-order variants of one Jacobian: column sign flips and joint reorders.

A *variant* is one sign pattern and one joint order applied to a Jacobian, realized as a
robot. Variants are told apart by their geometry as built (link lengths, relative joint
angles, weights in joint order), so a mirror image is a different variant. The robots
that are *the same* up to base rotation and mirror image are the members of a family,
:mod:`ftdesign.family` (whose ``gram_key`` identifies them).

Flipping the sign of column ``i`` (``J -> J diag(s)``) keeps ``J J^T``, hence isotropy,
and flips only the sign of null-space entry ``i``, so the null-space magnitudes (and every
post-failure singular value) are unchanged. Permuting the columns together with their
weights keeps both too. Each member is a different robot: the 7! robots of Xie and
Maciejewski (2017) are the orderings of one 7R Jacobian.

Convention: ``signs`` apply to the original columns, then ``order`` permutes them:
``J' = (J diag(s))[:, order]`` and ``w' = w[order]``, so new joint ``k`` is original joint
``order[k]`` (0-based here, 1-based in the CLI).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_jacobian, check_order, check_signs, check_weights
from ..kinematics.task import check_robot_kind
from ..probabilities import normalized_weights
from ..progress import ProgressCallback, no_progress
from ..tolerances import ATOL_INTERSECT, DECIMALS_DISTINCT
from ._design import RobotDesign
from .planar import planar_link_lengths, realize_planar
from .positioning import realize_positioning
from .spatial import realize_spatial

__all__ = [
    "SignOrderVariant",
    "apply_signs_and_order",
    "check_order",
    "check_signs",
    "planar_variants",
    "realize",
]


def apply_signs_and_order(
    J: ArrayLike,
    joint_values: ArrayLike | None = None,
    signs: ArrayLike | None = None,
    order: ArrayLike | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Family member ``J' = (J diag(s))[:, order]`` with per-joint values ``v[order]``.

    Parameters
    ----------
    J : array_like, shape (m, n)
    joint_values : array_like, shape (n,), optional
        Non-negative values that belong to the joints and travel with them, such as the
        failure probabilities or weights; returned reordered, not rescaled.
    signs : array_like, shape (n,), optional
        +1 or -1 per original column.
    order : array_like of int, shape (n,), optional
        0-based: new joint ``k`` is original joint ``order[k]``.

    Returns
    -------
    J2 : ndarray, shape (m, n)
    w2 : ndarray, shape (n,), or None

    Examples
    --------
    >>> J2, w2 = apply_signs_and_order([[1.0, 2.0, 3.0]], [0.2, 0.3, 0.5], [1, -1, 1], [2, 0, 1])
    >>> J2.tolist(), w2.tolist()
    ([[3.0, 1.0, -2.0]], [0.5, 0.2, 0.3])
    """
    J = check_jacobian(J, redundant=False, batched=False)
    n = J.shape[1]
    s = check_signs(signs, n)
    o = check_order(order, n)
    w = None if joint_values is None else check_weights(joint_values, n, "joint_values")[o]
    return (J * s)[:, o], w


_REALIZERS: dict[str, Callable[..., RobotDesign]] = {
    "planar": realize_planar,
    "positioning": realize_positioning,
    "spatial": realize_spatial,
}


def realize(
    kind: str,
    J: ArrayLike,
    *,
    signs: ArrayLike | None = None,
    order: ArrayLike | None = None,
    **options,
) -> RobotDesign:
    """Realize the family member of ``J`` given by ``signs`` and ``order``.

    Parameters
    ----------
    kind : {"planar", "positioning", "spatial"}
    J : array_like, shape (m, n)
    signs, order : see :func:`apply_signs_and_order`
    **options
        Passed to :func:`realize_planar`, :func:`realize_positioning` or
        :func:`realize_spatial`.

    Returns
    -------
    RobotDesign
        Its ``jacobian`` is the transformed ``J'``.
    """
    check_robot_kind(kind, "kind")
    J2, _ = apply_signs_and_order(J, None, signs, order)
    return _REALIZERS[kind](J2, **options)


@dataclass(frozen=True, eq=False)
class SignOrderVariant:
    """One sign-and-order variant of a Jacobian: the sign pattern and joint order that
    produced a robot (mirror images are different variants).

    Attributes
    ----------
    signs : tuple of int
        +1/-1 per original column.
    order : tuple of int
        0-based: new joint ``k`` is original joint ``order[k]``.
    weights : ndarray, shape (n,), or None
        Failure weights in the new joint order (summing to one).
    design : RobotDesign
    """

    signs: tuple[int, ...]
    order: tuple[int, ...]
    weights: NDArray[np.float64] | None
    design: RobotDesign


def _relative_angles(J: NDArray[np.float64]) -> NDArray[np.float64]:
    """Relative joint angles ``q[1:]`` of :func:`realize_planar`, in closed form.

    Link ``i`` points along ``r_i - r_{i+1}`` (``r_i = (J[1, i], -J[0, i])``, ``r_{n+1} =
    0``); a zero-length link keeps the previous direction, as in the realization.
    """
    r = np.vstack([J[1], -J[0]])
    links = r - np.hstack([r[:, 1:], np.zeros((2, 1))])
    phi = np.arctan2(links[1], links[0])
    zero = np.linalg.norm(links, axis=0) < ATOL_INTERSECT
    if zero[0]:
        phi[0] = 0.0  # the base frame's x axis is world x
    for i in range(1, phi.size):
        if zero[i]:
            phi[i] = phi[i - 1]
    return np.angle(np.exp(1j * np.diff(phi)))


def _key(J: NDArray[np.float64], w: NDArray[np.float64] | None) -> tuple:
    rel = _relative_angles(J)  # compared through cos and sin: no wrap-around at +-pi
    parts = [planar_link_lengths(J), np.cos(rel), np.sin(rel)] + ([] if w is None else [w])
    return tuple(tuple(np.round(p, DECIMALS_DISTINCT) + 0.0) for p in parts)


def planar_variants(
    J: ArrayLike,
    weights: ArrayLike | None = None,
    *,
    reorder: bool = True,
    progress: ProgressCallback = no_progress,
) -> tuple[SignOrderVariant, ...]:
    """The distinct planar robots obtained from ``J`` by sign flips and joint reorders.

    Flipping every sign rotates the robot by 180 degrees (a congruent robot), so the
    first original column keeps sign +1. Two members are the same design when their link
    lengths, relative joint angles ``q[1:]`` and weights (in joint order) agree to
    ``DECIMALS_DISTINCT`` decimals; the first one found is kept. Mirror images count as
    distinct.

    Parameters
    ----------
    J : array_like, shape (2, n)
    weights : array_like, shape (n,), optional
        Failure weights of the original joints, any non-negative scale (normalized to sum
        to one); they travel with reordered joints and take part in the distinctness test.
    reorder : bool
        Also enumerate the ``n!`` joint orders (default); else only the ``2^(n-1)`` sign
        patterns.
    progress : callable
        ``progress(done, total)``.

    Returns
    -------
    tuple of SignOrderVariant
        At most ``2^(n-1) n!`` members (``2^(n-1)`` without reordering).

    Examples
    --------
    >>> from ftdesign import isotropic_jacobian
    >>> members = planar_variants(isotropic_jacobian(2, [1, 1, 1]), reorder=False)
    >>> [m.design.link_lengths.round(4).tolist() for m in members][:2]
    [[1.4142, 1.4142, 0.8165], [1.4142, 0.8165, 0.8165]]
    """
    J = check_jacobian(J, redundant=False, batched=False)
    if J.shape[0] != 2:
        raise ValueError(f"J must have 2 rows (x, y) for a planar robot, got shape {J.shape}")
    n = J.shape[1]
    w = None if weights is None else normalized_weights(weights, n)
    orders = list(itertools.permutations(range(n))) if reorder else [tuple(range(n))]
    sign_patterns = [(1, *rest) for rest in itertools.product((1, -1), repeat=n - 1)]
    total = len(orders) * len(sign_patterns)
    seen: dict[tuple, SignOrderVariant] = {}
    done = 0
    for order in orders:
        for signs in sign_patterns:
            J2, w2 = apply_signs_and_order(J, w, signs, order)
            key = _key(J2, w2)
            if key not in seen:
                seen[key] = SignOrderVariant(tuple(signs), tuple(order), w2, realize_planar(J2))
            done += 1
        progress(done, total)
    return tuple(seen.values())
