"""Validating converters, one per input kind.

Each checker converts its argument to a float array, validates it and returns it. A bad
input raises :class:`ValueError` or :class:`TypeError` with a message that names the
argument, says what was expected and shows what was received.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import JointLimitsError
from .tolerances import ATOL_HOMOGENEOUS_ROW, ATOL_JOINT_RANGE, ATOL_REVOLUTE, ATOL_ROTATION

__all__ = [
    "check_jacobian",
    "check_vector",
    "check_probabilities",
    "check_weights",
    "check_sigma",
    "check_failures",
    "check_count",
    "check_signs",
    "check_order",
    "check_task_dim",
    "check_joint_angles",
    "check_joint_limits",
    "check_velocity_limits",
    "JointLimitsError",
    "check_transform",
    "check_revolute_jacobian",
    "short_repr",
]


def short_repr(value: object, limit: int = 60) -> str:
    """Return a compact one-line representation of ``value`` for error messages."""
    try:
        arr = np.asarray(value)
        if arr.dtype.kind in "biuf" and arr.size <= 12:
            text = _format_nested(arr)
        elif arr.dtype.kind in "biufc":
            text = f"array of shape {arr.shape}"
        else:
            text = repr(value)
    except Exception:  # pragma: no cover - repr of exotic objects
        text = repr(value)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _format_nested(arr: np.ndarray) -> str:
    if arr.ndim == 0:
        return f"{float(arr):.4g}"
    return "[" + ", ".join(_format_nested(a) for a in arr) + "]"


def _as_float_array(value: ArrayLike, name: str) -> NDArray[np.float64]:
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a numeric array, got a string {short_repr(value)}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TypeError(
            f"{name} must be a numeric array, got {short_repr(value)} ({exc})"
        ) from None
    if not np.all(np.isfinite(arr)):
        bad = "NaN" if np.any(np.isnan(arr)) else "inf"
        raise ValueError(f"{name} must be finite, got {bad} in {short_repr(arr)}")
    return arr


def check_vector(v: ArrayLike, n: int | None = None, name: str = "vector") -> NDArray[np.float64]:
    """Validate a finite, non-empty 1-D float vector (of length ``n`` when given)."""
    arr = _as_float_array(v, name)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise ValueError(f"{name} must have {n} values, got {arr.size}: {short_repr(arr)}")
    return arr


def check_jacobian(
    J: ArrayLike, name: str = "J", *, redundant: bool = True, batched: bool = True
) -> NDArray[np.float64]:
    """Validate a Jacobian or a stack of Jacobians.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Jacobian(s). Rows are task coordinates, columns are joints.
    name : str
        Argument name used in error messages.
    redundant : bool
        If true (default), require ``m < n`` (at least one degree of redundancy).
    batched : bool
        If false, require exactly two dimensions.

    Returns
    -------
    ndarray, shape (..., m, n)
        ``J`` as a float array.

    Raises
    ------
    TypeError
        If ``J`` is not numeric.
    ValueError
        If ``J`` holds NaN or inf, has fewer than two dimensions, or ``m >= n``.

    Examples
    --------
    >>> check_jacobian([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]).shape
    (2, 3)
    """
    arr = _as_float_array(J, name)
    if arr.ndim < 2 or (not batched and arr.ndim != 2):
        want = "shape (m, n)" if not batched else "shape (..., m, n)"
        raise ValueError(f"{name} must have {want}, got an array of shape {arr.shape}")
    m, n = arr.shape[-2:]
    if m < 1 or n < 1:
        raise ValueError(f"{name} must have at least one row and one column, got shape {arr.shape}")
    if redundant and m >= n:
        raise ValueError(
            f"{name} must have fewer rows than columns (m < n, a redundant robot), "
            f"got m={m}, n={n}"
        )
    return arr


def check_probabilities(
    p: ArrayLike, n: int | None = None, name: str = "probabilities"
) -> NDArray[np.float64]:
    """Validate joint failure probabilities.

    Parameters
    ----------
    p : array_like, shape (n,)
        Failure probability of each joint, each in [0, 1], not all zero.
    n : int, optional
        Required number of joints.
    name : str
        Argument name used in error messages.

    Returns
    -------
    ndarray, shape (n,)

    Examples
    --------
    >>> check_probabilities([0.1, 0.2, 0.1], n=3)
    array([0.1, 0.2, 0.1])
    """
    arr = _as_float_array(p, name)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise ValueError(
            f"{name} must have one value per joint ({n}), got {arr.size}: {short_repr(arr)}"
        )
    if np.any(arr < 0) or not np.any(arr > 0):
        raise ValueError(f"{name} must be non-negative and not all zero, got {short_repr(arr)}")
    if np.any(arr > 1):
        raise ValueError(f"{name} must each be at most 1, got {short_repr(arr)}")
    return arr


def check_weights(w: ArrayLike, n: int | None = None, name: str = "weights") -> NDArray[np.float64]:
    """Validate non-negative weights, not all zero (any scale).

    Parameters
    ----------
    w : array_like, shape (n,)
    n : int, optional
        Required length.
    name : str
        Argument name used in error messages.

    Returns
    -------
    ndarray, shape (n,)
    """
    arr = _as_float_array(w, name)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D sequence, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise ValueError(f"{name} must have {n} values, got {arr.size}: {short_repr(arr)}")
    if np.any(arr < 0) or not np.any(arr > 0):
        raise ValueError(f"{name} must be non-negative and not all zero, got {short_repr(arr)}")
    return arr


def check_sigma(sigma: float, name: str = "sigma") -> float:
    """Validate a positive finite singular value.

    Examples
    --------
    >>> check_sigma(2)
    2.0
    """
    if isinstance(sigma, (bool, str, bytes)):
        raise TypeError(f"{name} must be a positive number, got {sigma!r}")
    try:
        value = float(sigma)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a positive number, got {sigma!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return value


def check_failures(k: int, n: int, m: int | None = None, name: str = "failures") -> int:
    """Validate a number of simultaneous joint failures ``1 <= k <= n - m``.

    The ``C(n, k)`` failure sets must not exceed :data:`ftdesign.limits.MAX_FAILURE_SETS`
    (every measure holds values per set).

    Parameters
    ----------
    k : int
        Number of joints that lock at once.
    n : int
        Number of joints.
    m : int, optional
        Task dimension; when given, ``k`` may not exceed the degree of redundancy ``n - m``.
    name : str
        Argument name used in error messages.

    Returns
    -------
    int
    """
    from .limits import MAX_FAILURE_SETS, check_limit

    if isinstance(k, bool) or not isinstance(k, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {k!r}")
    upper = n - m if m is not None else n - 1
    if not 1 <= k <= upper:
        what = f"the degree of redundancy n - m = {upper}" if m is not None else f"n - 1 = {upper}"
        raise ValueError(f"{name} must be between 1 and {what}, got {k}")
    check_limit(math.comb(int(n), int(k)), MAX_FAILURE_SETS, name,
                f"failure sets ({k} of {n} joints)")
    return int(k)


def check_count(value: int, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """Validate a count (starts, samples, points, ...): an integer ``>= minimum``.

    Parameters
    ----------
    value : int
    name : str
        Argument name used in error messages.
    minimum : int
        Smallest allowed value: 1 (default, "a positive integer") or 0 ("a non-negative
        integer").
    maximum : int, optional
        Largest allowed value, one of the size limits of :mod:`ftdesign.limits`.

    Returns
    -------
    int

    Raises
    ------
    TypeError
        If ``value`` is not an integer (``bool`` included).
    ValueError
        If ``value < minimum`` or ``value > maximum``.

    Examples
    --------
    >>> check_count(3, "starts"), check_count(0, "starts", minimum=0)
    (3, 0)
    >>> check_count(10**12, "starts", maximum=10_000)
    Traceback (most recent call last):
    ...
    ValueError: starts asks for 1,000,000,000,000; the limit is 10,000
    """
    what = {0: "a non-negative integer", 1: "a positive integer"}.get(
        minimum, f"an integer >= {minimum}")
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be {what}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be {what}, got {value!r}")
    if maximum is not None:
        from .limits import check_limit

        check_limit(int(value), maximum, name)
    return int(value)


def check_signs(signs: ArrayLike | None, n: int, name: str = "signs") -> NDArray[np.float64]:
    """Validate a sign pattern of ``n`` values, each +1 or -1; ``None`` gives all +1.

    Examples
    --------
    >>> check_signs([1, -1, 1], 3).tolist()
    [1.0, -1.0, 1.0]
    """
    if signs is None:
        return np.ones(n)
    s = np.asarray(signs)
    if s.dtype.kind not in "iuf" or s.ndim != 1:
        raise TypeError(f"{name} must be a 1-D sequence of +1 and -1, got {signs!r}")
    if s.size != n:
        raise ValueError(f"{name} must have one value per joint ({n}), got {s.size}")
    if not np.all(np.isin(s, (-1, 1))):
        raise ValueError(f"{name} must each be +1 or -1, got {s.tolist()}")
    return s.astype(float)


def check_order(order: ArrayLike | None, n: int, name: str = "order") -> NDArray[np.intp]:
    """Validate a 0-based joint order (a permutation of ``0..n-1``); ``None`` is identity.

    Examples
    --------
    >>> check_order([2, 0, 1], 3).tolist()
    [2, 0, 1]
    """
    if order is None:
        return np.arange(n)
    o = np.asarray(order)
    if o.dtype.kind not in "iu" or o.ndim != 1:
        raise TypeError(f"{name} must be a 1-D sequence of joint indices, got {order!r}")
    if o.size != n or not np.array_equal(np.sort(o), np.arange(n)):
        raise ValueError(f"{name} must be a permutation of 0..{n - 1}, got {o.tolist()}")
    return o.astype(np.intp)


def check_task_dim(m: int, n: int | None = None, name: str = "task_dim") -> int:
    """Validate a task-space dimension ``m >= 1`` (and ``m < n`` when ``n`` is given)."""
    if isinstance(m, bool) or not isinstance(m, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {m!r}")
    if m < 1:
        raise ValueError(f"{name} must be at least 1, got {m}")
    if n is not None and m >= n:
        raise ValueError(f"{name} must be smaller than the number of joints {n}, got {m}")
    return int(m)


def check_joint_angles(
    q: ArrayLike, n: int | None = None, name: str = "q"
) -> NDArray[np.float64]:
    """Validate joint angles of shape (..., n), in radians."""
    arr = _as_float_array(q, name)
    if arr.ndim < 1:
        raise ValueError(f"{name} must have shape (..., n), got a scalar")
    if n is not None and arr.shape[-1] != n:
        raise ValueError(
            f"{name} must have {n} joint values in its last axis, got shape {arr.shape}"
        )
    return arr


def check_joint_limits(limits: ArrayLike, n: int, name: str = "joint_limits", *,
                       finite: bool = False, max_width: float | None = None,
                       ) -> NDArray[np.float64]:
    """Validate joint ranges, one ``[lo, hi]`` pair per joint, as an ``(n, 2)`` array.

    An end may be infinite (an unlimited joint is ``[-inf, inf]``); NaN is refused, and each
    pair must have ``lo <= hi``. Units are the caller's: radians for revolute joints, metres
    for prismatic ones. The one checker of joint ranges: a computation that needs finite
    ranges asks for them with ``finite``.

    Parameters
    ----------
    limits : array_like, 2 n values
        ``[[lo_1, hi_1], ..., [lo_n, hi_n]]``, or the same values flat.
    n : int
        Number of joints.
    name : str
        Argument name for error messages.
    finite : bool
        Also refuse infinite ends and empty ranges (``lo < hi`` then): for computations
        that sample inside every range.
    max_width : float, optional
        Largest ``hi - lo`` allowed, up to :data:`~ftdesign.tolerances.ATOL_JOINT_RANGE`
        (for example 2 pi: a revolute range of more than one turn).

    Returns
    -------
    ndarray, shape (n, 2)

    Examples
    --------
    >>> check_joint_limits([0, 1, -np.inf, np.inf], 2).tolist()
    [[0.0, 1.0], [-inf, inf]]
    >>> check_joint_limits([[1.0, 0.0]], 1)
    Traceback (most recent call last):
    ...
    ftdesign.exceptions.JointLimitsError: joint_limits of joint 0 must have lo <= hi, got [1. 0.]
    """
    arr = np.asarray(limits, dtype=float)
    if arr.size != 2 * n:
        raise JointLimitsError(f"{name} must give one [lo, hi] pair per joint ({n} pairs), "
                               f"got {short_repr(arr)}", name)
    arr = arr.reshape(n, 2)
    nan = np.flatnonzero(np.isnan(arr).any(axis=1))
    if nan.size:
        raise JointLimitsError(f"{name} must not contain NaN, got {short_repr(arr)}", name,
                               int(nan[0]))
    bad = np.flatnonzero(arr[:, 0] > arr[:, 1])
    if bad.size:
        raise JointLimitsError(f"{name} of joint {bad[0]} must have lo <= hi, got "
                               f"{arr[bad[0]]}", name, int(bad[0]))
    if finite:
        bad = np.flatnonzero(~np.isfinite(arr).all(axis=1) | (arr[:, 0] >= arr[:, 1]))
        if bad.size:
            raise JointLimitsError(f"{name} of joint {bad[0]} must be a finite range with "
                                   f"lo < hi (this computation needs finite ranges), got "
                                   f"{arr[bad[0]]}", name, int(bad[0]))
    if max_width is not None:
        bad = np.flatnonzero(arr[:, 1] - arr[:, 0] > max_width + ATOL_JOINT_RANGE)
        if bad.size:
            raise JointLimitsError(f"{name} of joint {bad[0]} must be at most {max_width:.6g} "
                                   f"wide, got {arr[bad[0]]}", name, int(bad[0]))
    return arr


def check_velocity_limits(upper: ArrayLike, lower: ArrayLike | None = None, n: int | None = None,
                          name: str = "velocity_limits"
                          ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Validate joint velocity limits ``lower <= qdot <= upper`` with ``lower <= 0 <= upper``.

    Units are the caller's: rad/s for revolute joints, m/s for prismatic ones.

    Parameters
    ----------
    upper : float or array_like, shape (n,)
        Largest joint velocities, each finite and ``>= 0``; a scalar applies to every joint.
    lower : float or array_like, shape (n,), optional
        Smallest joint velocities, each finite and ``<= 0``; default ``-upper`` (symmetric).
    n : int, optional
        Number of joints (required when both limits are scalars).
    name : str
        Argument name used in error messages.

    Returns
    -------
    lower, upper : ndarray, shape (n,)

    Examples
    --------
    >>> check_velocity_limits([1.0, 2.0])
    (array([-1., -2.]), array([1., 2.]))
    >>> check_velocity_limits(1.0, -0.5, n=2)[0].tolist()
    [-0.5, -0.5]
    >>> check_velocity_limits([1.0, -2.0])
    Traceback (most recent call last):
    ...
    ValueError: velocity_limits must be >= 0 (the upper limits), got [1.0, -2.0]
    """
    hi = _as_float_array(upper, name)
    lo = -hi if lower is None else _as_float_array(lower, f"{name} (lower)")
    sizes = {a.size for a in (hi, lo) if a.ndim > 0}
    if hi.ndim > 1 or lo.ndim > 1 or len(sizes) > 1:
        raise ValueError(f"{name} must be a number or one value per joint, got upper "
                         f"{short_repr(hi)} and lower {short_repr(lo)}")
    size = sizes.pop() if sizes else n
    if size is None:
        raise ValueError(f"{name}: give the number of joints n when both limits are scalars")
    if n is not None and size != n:
        raise ValueError(f"{name} must have one value per joint ({n}), got {size}: "
                         f"{short_repr(hi)}")
    hi = np.broadcast_to(hi, (size,)).astype(float)
    lo = np.broadcast_to(lo, (size,)).astype(float)
    if np.any(hi < 0):
        raise ValueError(f"{name} must be >= 0 (the upper limits), got {hi.tolist()}")
    if np.any(lo > 0):
        raise ValueError(f"{name} lower limits must be <= 0, got {lo.tolist()}")
    return lo, hi


def check_transform(T: ArrayLike | None, name: str = "transform") -> NDArray[np.float64]:
    """Validate a 4x4 homogeneous rigid transform; ``None`` gives the identity."""
    if T is None:
        return np.eye(4)
    arr = _as_float_array(T, name)
    if arr.shape != (4, 4):
        raise ValueError(f"{name} must be a 4x4 homogeneous transform, got shape {arr.shape}")
    R = arr[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=ATOL_ROTATION) or np.linalg.det(R) < 0:
        raise ValueError(f"{name} must have a rotation in its upper-left 3x3 block")
    if not np.allclose(arr[3], [0.0, 0.0, 0.0, 1.0], atol=ATOL_HOMOGENEOUS_ROW):
        raise ValueError(f"{name} must have last row [0, 0, 0, 1], got {short_repr(arr[3])}")
    return arr


def check_revolute_jacobian(
    J: ArrayLike, name: str = "J", atol: float = ATOL_REVOLUTE
) -> NDArray[np.float64]:
    """Validate a ``6 x n`` spatial Jacobian whose columns are revolute joints.

    Rows are ``[v; omega]``. Column ``i`` is revolute when ``||omega_i|| = 1`` and
    ``v_i . omega_i = 0`` to ``atol``; it then fixes the joint axis as a line.

    Parameters
    ----------
    J : array_like, shape (6, n)
    name : str
        Argument name used in error messages.
    atol : float
        Absolute tolerance of both conditions.

    Returns
    -------
    ndarray, shape (6, n)

    Raises
    ------
    ValueError
        Naming the first non-revolute column, 1-based.

    Examples
    --------
    >>> check_revolute_jacobian([[0.0], [1.0], [0.0], [0.0], [0.0], [1.0]]).shape
    (6, 1)
    """
    arr = check_jacobian(J, name, redundant=False, batched=False)
    if arr.shape[0] != 6:
        raise ValueError(f"{name} must have 6 rows [v; omega], got shape {arr.shape}")
    norms = np.linalg.norm(arr[3:], axis=0)
    dots = np.einsum("in,in->n", arr[:3], arr[3:])
    for i in range(arr.shape[1]):
        if abs(norms[i] - 1.0) > atol:
            raise ValueError(
                f"{name} column {i + 1} is not revolute: ||omega|| must be 1 "
                f"(to {atol:g}), got {norms[i]:.12g}"
            )
        if abs(dots[i]) > atol:
            raise ValueError(
                f"{name} column {i + 1} is not revolute: v must be orthogonal to omega "
                f"(to {atol:g}), got v . omega = {dots[i]:.3g}"
            )
    return arr
