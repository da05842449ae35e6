"""The failure-tolerant workspace of planar 3R and 4R arms.

For a planar nR arm (n = 3 or 4) with link lengths l, physical joint ranges C and
artificial limits A (radians), :func:`planar_ftw` samples on a grid over the reach disc

- W(A), the points reachable with theta in A;
- T_i(A), the intersection over lambda in [a_i^lo, a_i^hi] of W_i(lambda), the points
  reachable with joint i locked at lambda and the other joints anywhere in C;
- FTW(A) = W(A) ∩ T_1(A) ∩ ... ∩ T_n(A), rho and R(A) (:mod:`ftdesign.ftw.result`).

How each set is decided at a grid point (``docs/workspace.md`` has the derivations):

W(A)
    n = 3: exact (:func:`ftdesign.ftw._chain.reach_member`: the rotation by A_1 of a set
    bounded by six circles). n = 4: joint 4 sampled, each sample exact: an inner estimate.
T_1(A)
    n = 3: exact; the set reached by links 2-3 is eroded by the rotations A_1, arc by arc.
    n = 4 with joints 2-4 unlimited: exact (distances from the point to the arc of joint-2
    positions have a closed-form minimum and maximum). Otherwise lambda is sampled.
T_i(A), i > 1, joint 1 unlimited
    W_i(lambda) is an annulus about the base, so T_i(A) is the annulus between the largest
    inner and the smallest outer radius over lambda. With the other healthy joints
    unlimited these radii depend on lambda only through the length of the merged link,
    which is extreme at the ends of [a_i^lo, a_i^hi] or at 0 / pi: exact. Otherwise
    lambda is sampled along one dimension only.
T_i(A) otherwise
    ``lock_samples`` lock angles over [a_i^lo, a_i^hi] (ends included), each W_i(lambda)
    exact (n = 3, and n = 4 after the lock): an outer estimate, since a point that
    survives the sampled angles may fail between them.

Examples
--------
>>> r = planar_ftw([1, 1, 1], artificial_limits=np.radians([[-60, 60], [-90, 90], [-90, 90]]),
...                resolution=64)
>>> r.estimate_direction
'exact'
>>> bool(r.ftw_measure <= r.tolerant_measure.min() <= r.pre_failure_measure)
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..._compiled import resolve_backend
from ...checks import check_joint_limits, short_repr
from ...probabilities import probabilities_or_equal, weights_from_probabilities
from ...progress import ProgressCallback, no_progress
from ...tolerances import ATOL_FTW_ANGLE, ATOL_FTW_LENGTH
from ..budget import PlanarErrorBudget, ThinSet
from ..grid import WorkspaceGrid, boundary_cells
from ..result import FailureTolerantWorkspace, TaskEvaluation
from ._chain import (
    TWO_PI,
    Chain,
    after_first_joint,
    is_full,
    lock_joint,
    radial_range,
    simplify,
)
from ._kernels import and_over, erode_points, or_over, reach_points

__all__ = [
    "CHUNK_POINTS",
    "LENGTH_SCALE_RANGE",
    "LOCK_METHODS",
    "PlanarArm",
    "check_length_scale",
    "check_planar_arm",
    "lock_angles",
    "planar_ftw",
    "planar_membership",
    "planar_tasks",
    "thin_sets",
]

#: The sizes of an arm (planar: the sum of its link lengths; spatial: its largest reach
#: radius) that the workspace code accepts. Inside it, squares, cubes and the products of
#: lengths in the membership tests stay normal floating-point numbers.
LENGTH_SCALE_RANGE = (1e-100, 1e100)

#: Grid points handled at once (bounds the memory of the membership tests).
CHUNK_POINTS = 32768

#: How T_i(A) is decided: ``"auto"`` (exactly wherever the geometry allows, else sampled
#: lock angles) or ``"sampled"`` (``lock_samples`` lock angles for every joint).
LOCK_METHODS = ("auto", "sampled")


@dataclass(frozen=True)
class PlanarArm:
    """A checked planar nR arm: link lengths, physical ranges C and artificial limits A.

    Attributes
    ----------
    lengths : ndarray, shape (n,)
    physical_limits : ndarray, shape (n, 2)
        C, radians; ``(-inf, inf)`` for an unlimited joint.
    artificial_limits : ndarray, shape (n, 2)
        A, radians, inside C.
    """

    lengths: NDArray[np.float64]
    physical_limits: NDArray[np.float64]
    artificial_limits: NDArray[np.float64]

    @property
    def n(self) -> int:
        return int(self.lengths.size)

    @property
    def reach(self) -> float:
        return float(self.lengths.sum())

    def chain(self, which: str) -> Chain:
        """The arm as a :class:`~ftdesign.ftw._chain.Chain` with ranges ``"A"`` or ``"C"``."""
        lim = self.artificial_limits if which == "A" else self.physical_limits
        return Chain.from_arrays(self.lengths, lim)


def _check_limits(limits: ArrayLike | None, n: int, name: str) -> NDArray[np.float64]:
    """:func:`~ftdesign.checks.check_joint_limits`; ``None`` is every joint unlimited."""
    if limits is None:
        return np.tile([-np.inf, np.inf], (n, 1))
    return check_joint_limits(limits, n, name)


def check_planar_arm(
    lengths: ArrayLike, *, physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
) -> PlanarArm:
    """Validate link lengths, C and A (radians) of a planar 3R or 4R arm.

    ``physical_limits=None`` means every joint is unlimited; ``artificial_limits=None`` means
    A = C (and then C must be finite, or a full turn is used for an unlimited joint).

    Examples
    --------
    >>> check_planar_arm([1, 1, 1]).artificial_limits[0].tolist()
    [-3.141592653589793, 3.141592653589793]
    >>> check_planar_arm([1, 1])
    Traceback (most recent call last):
    ...
    ValueError: links must give 3 or 4 link lengths (a planar 3R or 4R arm), got [1, 1]
    """
    ln = np.asarray(lengths, dtype=float).reshape(-1)
    if ln.size not in (3, 4):
        raise ValueError(
            f"links must give 3 or 4 link lengths (a planar 3R or 4R arm), got {short_repr(ln)}"
        )
    if not np.all(np.isfinite(ln)) or np.any(ln < 0) or not ln.sum() > 0:
        raise ValueError(
            f"links must be finite, non-negative and not all zero, got {short_repr(ln)}"
        )
    check_length_scale(float(ln.sum()), "links (their sum)")
    n = ln.size
    C = _check_limits(physical_limits, n, "physical_limits")
    if artificial_limits is None:
        A = C.copy()
        for i in range(n):
            if is_full(*C[i]):
                A[i] = (-np.pi, np.pi)
    else:
        A = _check_limits(artificial_limits, n, "artificial_limits")
        if not np.all(np.isfinite(A)):
            raise ValueError(f"artificial_limits must be finite, got {short_repr(A)}")
    for i in range(n):
        if is_full(*C[i]):
            continue
        if A[i, 0] < C[i, 0] - ATOL_FTW_ANGLE or A[i, 1] > C[i, 1] + ATOL_FTW_ANGLE:
            raise ValueError(
                f"artificial_limits of joint {i} must lie inside its physical_limits "
                f"[{C[i, 0]:.6g}, {C[i, 1]:.6g}], got [{A[i, 0]:.6g}, {A[i, 1]:.6g}]"
            )
    return PlanarArm(ln, C, A)


def check_length_scale(size: float, name: str) -> float:
    """Refuse an arm whose size lies outside :data:`LENGTH_SCALE_RANGE`.

    Areas scale as the square of the lengths and volumes as their cube, and the membership
    tests divide by products of lengths, so an arm of size 1e-300 would give a silent 0 (or
    a division by zero) and one of size 1e300 an overflow. Such an arm is given in an
    unsuitable unit; the message says so.

    Examples
    --------
    >>> check_length_scale(3.0, "links")
    3.0
    >>> check_length_scale(3e-300, "links")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: links must lie between 1e-100 and 1e+100 (...); give the lengths in ...
    """
    lo, hi = LENGTH_SCALE_RANGE
    if not lo <= size <= hi:
        raise ValueError(f"{name} must lie between {lo:g} and {hi:g} (areas and volumes scale "
                         "as its square and cube, which would under- or overflow); give the "
                         f"lengths in another unit, got {size:.6g}")
    return size


def lock_angles(lo: float, hi: float, samples: int) -> NDArray[np.float64]:
    """``samples`` lock angles over ``[lo, hi]``, both ends included (a full turn: evenly
    spaced, ``[-pi, pi)``).

    Examples
    --------
    >>> np.degrees(lock_angles(0.0, np.pi / 2, 3)).tolist()
    [0.0, 45.0, 90.0]
    """
    if int(samples) < 2:
        raise ValueError(f"lock_samples must be at least 2, got {samples!r}")
    if is_full(lo, hi):
        return np.linspace(-np.pi, np.pi, int(samples), endpoint=False)
    return np.linspace(lo, hi, int(samples))


def _critical_angles(lo: float, hi: float) -> NDArray[np.float64]:
    """The ends of [lo, hi] and the multiples of pi inside it (where a merged link
    ``|l_a + l_b e(lambda)|`` is longest or shortest)."""
    if is_full(lo, hi):
        return np.array([0.0, np.pi])
    ks = np.arange(np.ceil(lo / np.pi - 1e-15), np.floor(hi / np.pi + 1e-15) + 1)
    return np.unique(np.concatenate([[lo, hi], ks * np.pi]))


def _cos_range_vec(lo: NDArray[np.float64], hi: NDArray[np.float64]):
    """Vectorized minimum and maximum of cos over [lo, hi] (widths below 2 pi)."""
    cmin = np.minimum(np.cos(lo), np.cos(hi))
    cmax = np.maximum(np.cos(lo), np.cos(hi))
    # a multiple of 2 pi inside: the maximum 1; an odd multiple of pi: the minimum -1
    has_max = np.floor(hi / TWO_PI) >= np.ceil(lo / TWO_PI)
    has_min = np.floor((hi - np.pi) / TWO_PI) >= np.ceil((lo - np.pi) / TWO_PI)
    return np.where(has_min, -1.0, cmin), np.where(has_max, 1.0, cmax)


@dataclass
class _Membership:
    W: NDArray[np.bool_]
    T: NDArray[np.bool_]
    T_half: NDArray[np.bool_]
    w_method: str
    t_methods: list[str]
    t_directions: list[str]
    w_direction: str


def _tolerant_plan(arm: PlanarArm, i: int, lock_samples: int, lock_method: str):
    """Pick how T_i is decided: returns (kind, payload, method, direction)."""
    lo, hi = arm.artificial_limits[i]
    if lock_method == "sampled":
        lams = lock_angles(lo, hi, lock_samples)
        return "sampled", lams, f"{lams.size} sampled lock angles, each W_i(lambda) exact", \
            "outer"
    C = arm.physical_limits
    chain_c = arm.chain("C")
    healthy_full = all(is_full(*C[j]) for j in range(arm.n) if j != i)
    if i == 0:
        sub = simplify(after_first_joint(chain_c))
        if sub.k == 2 and arm.lengths[0] > 0:
            return "erode", sub, "exact: erosion by A_1 of the links 2-3 reach, arc by arc", "exact"
        if healthy_full and sub.k >= 2 and arm.lengths[0] > 0:
            rl, rh = radial_range(Chain(sub.lengths, sub.limits), lock_samples)
            return ("arc-annulus", (arm.lengths[0], rl, rh),
                    "exact: annuli about the arc of joint-2 positions", "exact")
    elif is_full(*C[0]):
        others_full = all(is_full(*C[j]) for j in range(1, arm.n) if j != i)
        if others_full:
            lams = _critical_angles(lo, hi)
            method = "exact: annulus, merged link extreme at the range ends or at 0/pi"
            return "radial", (lams, None), method, "exact"
        lams = np.unique(np.concatenate([lock_angles(lo, hi, lock_samples),
                                         _critical_angles(lo, hi)]))
        half = lock_angles(lo, hi, max(2, lock_samples // 2))
        sub_exact = arm.n == 3
        method = f"annulus radii over {lams.size} sampled lock angles (1-D)"
        if not sub_exact:
            method += f"; the last joint sampled at {lock_samples} angles"
        return "radial", (lams, half), method, "outer" if sub_exact else "two-sided"
    lams = lock_angles(lo, hi, lock_samples)
    method = f"{lams.size} sampled lock angles, each W_i(lambda) exact"
    return "sampled", lams, method, "outer"


def _tolerant_points(
    arm: PlanarArm, i: int, plan, pts: NDArray[np.float64], lock_samples: int,
    cache: dict, backend: str,
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    kind, payload = plan[0], plan[1]
    r = np.hypot(pts[:, 0], pts[:, 1])
    tol = ATOL_FTW_LENGTH * arm.reach
    chain_c = arm.chain("C")
    lo, hi = arm.artificial_limits[i]
    if kind == "erode":
        m = erode_points(payload, lo, hi, pts, backend)
        return m, m
    if kind == "arc-annulus":
        l1, rl, rh = payload
        phi = np.arctan2(pts[:, 1], pts[:, 0])
        if is_full(lo, hi):
            cmin, cmax = np.full(r.shape, -1.0), np.full(r.shape, 1.0)
        else:
            cmin, cmax = _cos_range_vec(lo - phi, hi - phi)
        dmin = np.sqrt(np.maximum(r * r + l1 * l1 - 2 * r * l1 * cmax, 0.0))
        dmax = np.sqrt(np.maximum(r * r + l1 * l1 - 2 * r * l1 * cmin, 0.0))
        m = (dmin >= rl - tol) & (dmax <= rh + tol)
        return m, m
    if kind == "radial":
        if i not in cache:
            lams, half = payload

            def bounds(angles):
                rr = np.array([radial_range(lock_joint(chain_c, i, float(t)), lock_samples)
                               for t in angles])
                return rr[:, 0].max(), rr[:, 1].min()

            full_b = bounds(lams)
            half_b = full_b if half is None else bounds(
                np.unique(np.concatenate([half, _critical_angles(lo, hi)])))
            cache[i] = (full_b, half_b)
        (rl, rh), (hl, hh) = cache[i]
        m = (r >= rl - tol) & (r <= rh + tol)
        mh = (r >= hl - tol) & (r <= hh + tol)
        return m, mh
    lams = payload
    if ("chains", i) not in cache:
        chains = [lock_joint(chain_c, i, float(t)) for t in lams]
        half = np.zeros(len(chains), bool)
        half[::2] = True
        half[-1] = True
        cache[("chains", i)] = (chains, half)
    chains, half = cache[("chains", i)]
    return and_over(chains, half, pts, backend)


def _membership(
    arm: PlanarArm, pts: NDArray[np.float64], lock_samples: int,
    progress: ProgressCallback = no_progress, lock_method: str = "auto",
    backend: str = "auto",
) -> _Membership:
    """W(A) and every T_i(A) at ``pts`` (shape (m, 2)), in chunks of ``CHUNK_POINTS``
    (sampled lock angles on the compiled backend: all points at once)."""
    n = arm.n
    m = pts.shape[0]
    W = np.zeros(m, bool)
    T = np.zeros((n, m), bool)
    T_half = np.zeros((n, m), bool)
    chain_a = simplify(arm.chain("A"))
    if chain_a.k <= 3:
        w_method, w_dir = "exact: rotation by A_1 of a set bounded by circles", "exact"
    else:
        w_method = f"joint 4 sampled at {lock_samples} angles, each sample exact"
        w_dir = "inner"
    if lock_method not in LOCK_METHODS:
        raise ValueError(f"lock_method must be one of {LOCK_METHODS}, got {lock_method!r}")
    backend = resolve_backend(backend)
    plans = [_tolerant_plan(arm, i, lock_samples, lock_method) for i in range(n)]
    if chain_a.k <= 3:
        w_chains = None
    else:
        lo4, hi4 = chain_a.limits[-1]
        w_chains = [lock_joint(chain_a, chain_a.k - 1, float(t))
                    for t in lock_angles(lo4, hi4, lock_samples)]
    chunks = [(s, min(s + CHUNK_POINTS, m)) for s in range(0, m, CHUNK_POINTS)]
    # the compiled loops over lock angles take all points at once (their memory does not
    # grow with the angles, and points of equal radius share work across chunks)
    whole = [i for i in range(n) if plans[i][0] == "sampled" and backend == "numba"]
    total = len(chunks) * (n + 1 - len(whole)) + len(whole)
    done = 0
    cache: dict = {}
    for i in whole:
        T[i], T_half[i] = _tolerant_points(arm, i, plans[i], pts, lock_samples, cache,
                                           backend)
        done += 1
        progress(done, total)
    for s, e in chunks:
        if w_chains is None:
            W[s:e] = reach_points(chain_a, pts[s:e], backend)
        else:
            W[s:e] = or_over(w_chains, pts[s:e], backend)
        done += 1
        progress(done, total)
        for i in range(n):
            if i in whole:
                continue
            T[i, s:e], T_half[i, s:e] = _tolerant_points(arm, i, plans[i], pts[s:e],
                                                         lock_samples, cache, backend)
            done += 1
            progress(done, total)
    return _Membership(W, T, T_half, w_method, [p[2] for p in plans], [p[3] for p in plans],
                       w_dir)


def _direction(mem: _Membership) -> str:
    dirs = set(mem.t_directions)
    if mem.w_direction == "exact" and dirs <= {"exact"}:
        return "exact"
    if mem.w_direction == "exact" and dirs <= {"exact", "outer"}:
        return "outer"
    if mem.w_direction == "inner" and dirs <= {"exact"}:
        return "inner"
    return "two-sided"


def planar_membership(
    lengths: ArrayLike, points: ArrayLike, *, physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None, lock_samples: int = 720,
    lock_method: str = "auto", backend: str = "auto",
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Whether each point is in W(A) and in each T_i(A).

    Parameters
    ----------
    lengths : array_like, shape (n,)
    points : array_like, shape (k, 2)
    physical_limits, artificial_limits : array_like, shape (n, 2), or None
        C and A, radians (see :func:`check_planar_arm`).
    lock_samples : int
    lock_method : {"auto", "sampled"}
    backend : {"auto", "numba", "numpy"}

    Returns
    -------
    in_w : ndarray of bool, shape (k,)
    in_t : ndarray of bool, shape (n, k)

    Examples
    --------
    >>> w, t = planar_membership([1, 1, 1], [[0.5, 0.0], [2.5, 0.0]])
    >>> w.tolist(), t[0].tolist()
    ([True, True], [True, False])
    """
    arm = check_planar_arm(lengths, physical_limits=physical_limits,
                           artificial_limits=artificial_limits)
    pts = np.asarray(points, float).reshape(-1, 2)
    mem = _membership(arm, pts, lock_samples, lock_method=lock_method, backend=backend)
    return mem.W, mem.T


def planar_ftw(
    lengths: ArrayLike,
    probabilities: ArrayLike | None = None,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    resolution: int = 256,
    lock_samples: int = 720,
    lock_method: str = "auto",
    backend: str = "auto",
    progress: ProgressCallback = no_progress,
) -> FailureTolerantWorkspace:
    """W(A), T_i(A), FTW(A), rho and R(A) of a planar 3R or 4R arm on a grid.

    Parameters
    ----------
    lengths : array_like, shape (n,)
        Link lengths, n = 3 or 4 (zeros allowed).
    probabilities : array_like, shape (n,), optional
        Joint failure probabilities (default equal); the weights are eq. (4).
    physical_limits : array_like, shape (n, 2), optional
        C, radians; ``-inf``/``inf`` or a width of 2 pi for an unlimited joint. Default:
        every joint unlimited.
    artificial_limits : array_like, shape (n, 2), optional
        A, radians. Default: A = C.
    resolution : int
        Grid cells along each axis of the square ``[-sum l, sum l]^2``.
    lock_samples : int
        Lock angles per joint where lambda is sampled (and samples of joint 4 for W(A)
        of a 4R arm).
    lock_method : {"auto", "sampled"}
        ``"auto"``: T_i exactly wherever the geometry allows (module docstring);
        ``"sampled"``: every T_i from ``lock_samples`` lock angles (an outer estimate,
        used to check the exact route).
    backend : {"auto", "numba", "numpy"}
        Compiled loops (the ``fast`` extra) or numpy; the answer does not depend on it.
    progress : callable
        ``progress(done, total)`` over chunks of grid points and sets.

    Returns
    -------
    FailureTolerantWorkspace
        ``error_estimate`` adds the grid term and, where lambda was sampled, the largest
        change of an area between every second lock angle and all of them. The grid term
        is the larger of the largest change of any reported area when the grid is halved
        (``resolution // 2`` cells a side) and ``sqrt(B)`` cells, B the boundary cells of
        the largest set (two standard deviations of B independent cell errors below one
        cell each). It is an estimate, not a bound (``docs/workspace.md`` has the table),
        except for a set that lies in an annulus thinner than a cell's diagonal
        (:func:`thin_sets`): its error is bounded by the annulus, the direction is then
        ``"two-sided"`` and ``warnings`` says to raise the resolution.

    Examples
    --------
    Unlimited 3R with A = C (full turns): T_2 and T_3 of l = [1, 1, 1] collapse to the circle
    r = 1, so the FTW has no area.

    >>> r = planar_ftw([1, 1, 1], resolution=64)
    >>> r.tolerant_measure[1:].tolist(), r.ftw_measure
    ([0.0, 0.0], 0.0)
    """
    if isinstance(resolution, bool) or not isinstance(resolution, (int, np.integer)) \
            or resolution < 2:
        raise ValueError(f"resolution must be an integer >= 2, got {resolution!r}")
    if isinstance(lock_samples, bool) or not isinstance(lock_samples, (int, np.integer)) \
            or lock_samples < 2:
        raise ValueError(f"lock_samples must be an integer >= 2, got {lock_samples!r}")
    arm = check_planar_arm(lengths, physical_limits=physical_limits,
                           artificial_limits=artificial_limits)
    w = weights_from_probabilities(probabilities_or_equal(probabilities, arm.n))
    grid = WorkspaceGrid.covering_disc(arm.reach, int(resolution))
    pts = grid.centers().reshape(-1, 2)
    mem = _membership(arm, pts, int(lock_samples), progress, lock_method, backend)
    W = mem.W.reshape(grid.shape)
    T = mem.T.reshape((arm.n, *grid.shape))
    budget = _planar_budget(arm, mem, grid, int(lock_samples), lock_method, backend)
    warnings = ()
    direction = _direction(mem)
    if budget.thin_sets_matter:
        names = ", ".join(t.name for t in budget.thin_sets if t.error > 0)
        warnings = (f"{names} thinner than a grid cell ({grid.cell_size:.3g}): the counted "
                    f"measures may be off by up to {budget.thin_set_error:.4g}; raise the "
                    "resolution",)
        direction = "two-sided"
    return FailureTolerantWorkspace.from_masks(
        grid, W, T, w, physical_limits=arm.physical_limits,
        artificial_limits=arm.artificial_limits,
        lock_samples=int(lock_samples) if any(d != "exact" for d in mem.t_directions) else 0,
        estimate_direction=direction, method="planar", error_estimate=budget.total,
        link_lengths=arm.lengths, budget=budget, warnings=warnings)


def _planar_budget(arm: PlanarArm, mem: _Membership, grid: WorkspaceGrid, lock_samples: int,
                   lock_method: str, backend: str) -> PlanarErrorBudget:
    """The terms of a planar result's error estimate (:class:`PlanarErrorBudget`)."""
    W = mem.W.reshape(grid.shape)
    T = mem.T.reshape((arm.n, *grid.shape))
    Th = mem.T_half.reshape((arm.n, *grid.shape))
    cm = grid.cell_measure
    sampling = max(float((W & (Th[i] & ~T[i])).sum()) * cm for i in range(arm.n))
    sampling = max(sampling, float((W & Th.all(axis=0) & ~T.all(axis=0)).sum()) * cm)
    halved = _halved_grid_change(arm, mem, cm, max(grid.shape), lock_samples, lock_method,
                                 backend)
    counted = [W, W & T.all(axis=0)] + [W & T[i] for i in range(arm.n)]
    # each boundary cell miscounts by less than one cell, independently: two standard
    # deviations of the sum are at most sqrt(cells) cells
    statistical = float(np.sqrt(max(boundary_cells(m) for m in counted))) * cm
    thin = thin_sets(arm, counted, grid, lock_samples)
    thin_error = max((t.error for t in thin), default=0.0)
    return PlanarErrorBudget(
        pre_failure_method=mem.w_method,
        tolerant_methods=tuple(mem.t_methods),
        sampling_error=sampling,
        grid_error=max(halved, statistical, thin_error),
        grid_error_halved=halved,
        grid_error_statistical=statistical,
        thin_set_error=thin_error,
        thin_sets=thin,
    )


def _radial_band(chain: Chain, samples: int) -> tuple[float, float]:
    """An annulus about the base holding the reach of ``chain``: :func:`radial_range`,
    exact for up to two links or full distal ranges, else widened by what its sampling of
    the distal joints can miss (between two samples of a joint, the links after it move the
    tip by at most their length times half the gap, ``pi / (samples - 1)``)."""
    c = simplify(chain)
    rl, rh = radial_range(c, samples)
    if c.k <= 2 or all(is_full(*lim) for lim in c.limits[1:]):
        return rl, rh
    slack = float(sum(c.lengths[2:])) * np.pi / (samples - 1)
    return max(0.0, rl - slack), rh + slack


def _tolerant_band(arm: PlanarArm, i: int, samples: int) -> tuple[float, float]:
    """An annulus about the base holding T_i(A) (the intersection of the annuli of W_i at
    a few lock angles, the extremes of the merged link among them)."""
    lo, hi = arm.artificial_limits[i]
    if i == 0:  # W_1(lambda) is centred at the tip of link 1, at distance l_1 from the base
        rl, rh = _radial_band(simplify(after_first_joint(arm.chain("C"))), samples)
        return max(0.0, rl - arm.lengths[0]), rh + arm.lengths[0]
    lams = np.unique(np.concatenate([lock_angles(lo, hi, 5), _critical_angles(lo, hi)]))
    bands = np.array([_radial_band(lock_joint(arm.chain("C"), i, float(t)), samples)
                      for t in lams])
    return float(bands[:, 0].max()), float(bands[:, 1].min())


def thin_sets(arm: PlanarArm, counted: list[NDArray[np.bool_]], grid: WorkspaceGrid,
              samples: int = 720) -> tuple[ThinSet, ...]:
    """The reported sets that lie in an annulus about the base thinner than a cell's
    diagonal, where counting cell centres says little about their area.

    Each reported set lies in a closed-form annulus: W(A) in that of the arm with the
    ranges A, W(A) ∩ T_i(A) also in that of W_i at each lock angle, FTW(A) in all of them.
    When the annulus is thinner than a cell's diagonal the cell centres can miss the set
    entirely (or count it several times over), so the true area is only known to lie in
    [0, annulus area]: the set's error is ``max(counted, annulus - counted)``.

    Parameters
    ----------
    arm : PlanarArm
    counted : list of ndarray of bool
        W(A), FTW(A), then each W(A) ∩ T_i(A), on ``grid``.
    grid : WorkspaceGrid
    samples : int
        Samples of the last joint where a radial range is sampled.

    Returns
    -------
    tuple of ThinSet

    Examples
    --------
    >>> arm = check_planar_arm([1000, 1, 1])
    >>> g = WorkspaceGrid.covering_disc(arm.reach, 16)
    >>> empty = [np.zeros(g.shape, bool)] * 5
    >>> t = thin_sets(arm, empty, g)[0]
    >>> t.name, round(t.inner_radius, 2), round(t.outer_radius, 2), round(t.error, -1)
    ('W', 998.0, 1002.0, 25130.0)
    """
    w_band = _radial_band(simplify(arm.chain("A")), samples)
    t_bands = [_tolerant_band(arm, i, samples) for i in range(arm.n)]
    every = [w_band, *t_bands]
    bands = [w_band, (max(b[0] for b in every), min(b[1] for b in every))]
    bands += [(max(w_band[0], b[0]), min(w_band[1], b[1])) for b in t_bands]
    names = ["W", "FTW"] + [f"W ∩ T_{i + 1}" for i in range(arm.n)]
    diagonal = grid.cell_size * np.sqrt(2.0)
    out = []
    for name, (a, b), mask in zip(names, bands, counted, strict=True):
        if b - a >= diagonal:
            continue
        bound = float(np.pi * (b * b - a * a)) if b > a else 0.0
        got = float(mask.sum()) * grid.cell_measure
        out.append(ThinSet(name, float(a), float(max(a, b)), bound, got,
                           max(got, bound - got)))
    return tuple(out)


def _areas(W: NDArray[np.bool_], T: NDArray[np.bool_], cm: float) -> NDArray[np.float64]:
    """|W|, |FTW| and every |W ∩ T_i| from flat masks."""
    WT = W & T
    return np.concatenate([[W.sum(), (W & T.all(axis=0)).sum()], WT.sum(axis=1)]) * cm


def _halved_grid_change(arm: PlanarArm, mem: _Membership, cm: float, resolution: int,
                        lock_samples: int, lock_method: str, backend: str) -> float:
    """Largest change of the areas between this grid and the one with half the cells."""
    # a 2- or 3-cell grid halves to one cell (still a finite estimate)
    coarse = WorkspaceGrid.covering_disc(arm.reach, max(1, resolution // 2))
    cmem = _membership(arm, coarse.centers().reshape(-1, 2), lock_samples,
                       lock_method=lock_method, backend=backend)
    fine = _areas(mem.W, mem.T, cm)
    return float(np.max(np.abs(_areas(cmem.W, cmem.T, coarse.cell_measure) - fine)))


def planar_tasks(
    lengths: ArrayLike,
    points: ArrayLike,
    probabilities: ArrayLike | None = None,
    *,
    physical_limits: ArrayLike | None = None,
    artificial_limits: ArrayLike | None = None,
    lock_samples: int = 720,
    lock_method: str = "auto",
    backend: str = "auto",
) -> TaskEvaluation:
    """rho, guarantees and P(X, A) for the task points X (shape (k, 2)), decided at the
    points themselves (not on a grid).

    Examples
    --------
    >>> ev = planar_tasks([1, 1, 1], [[2.0, 0.0], [2.2, 0.5], [2.9, 0.0]],
    ...                   artificial_limits=np.radians([[-60, 60], [-90, 90], [-90, 90]]))
    >>> ev.guaranteed.tolist(), ev.rho.round(3).tolist(), ev.task_probability
    ([True, False, False], [1.0, 0.667, 0.0], 0.0)
    """
    arm = check_planar_arm(lengths, physical_limits=physical_limits,
                           artificial_limits=artificial_limits)
    pts = np.asarray(points, float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] == 0 or not np.all(np.isfinite(pts)):
        raise ValueError(f"task points must be a (k, 2) array of finite x, y, got "
                         f"{short_repr(pts)}")
    w = weights_from_probabilities(probabilities_or_equal(probabilities, arm.n))
    mem = _membership(arm, pts, int(lock_samples), lock_method=lock_method, backend=backend)
    return TaskEvaluation.from_membership(pts, mem.W, mem.T, w)
