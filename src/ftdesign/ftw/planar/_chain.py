"""Planar serial chains with joint ranges, and exact membership of points in their reach.

A :class:`Chain` is a planar nR arm with base point ``base``, base direction ``heading``,
link lengths ``lengths`` and joint ranges ``limits``; its end effector is

    f(theta) = base + sum_j l_j e(heading + theta_1 + ... + theta_j),   theta_j in limits_j,

with ``e(a) = (cos a, sin a)``. A range of width >= 2 pi (``-inf, inf`` included) is a full
circle. Locking a joint (:func:`lock_joint`) gives a shorter chain of the same kind: the two
links on either side of the locked joint become one rigid link, whose angular offset moves
into the ranges of the neighbouring joints. Zero-length links are removed the same way
(:func:`drop_zero_links`), so the membership kernels see only positive lengths.

Membership (:func:`reach_member`) is exact at every query point for chains of up to three
links:

- one link: the arc of a circle (a set of measure zero);
- two links: closed-form inverse kinematics, both elbow branches, then the range checks;
- three links: the arm is the rotation, by the first joint's range, of the set S reached by
  links 2 and 3 with joint 1 at zero. S is bounded by at most six circles (the images of
  the range ends and of the folded and stretched elbow), so on the circle of radius |x|
  about the base, S is a union of arcs whose ends are intersections with those circles.
  Membership of x is the overlap of the arc [phi - a_hi, phi - a_lo] with S (a dilation);
  the same arcs decide whether the whole arc lies in S (an erosion, used for T_1).

Four-link chains are reduced to three-link chains by sampling one joint
(:func:`reach_member_sampled`), which gives an inner estimate of the reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...tolerances import ATOL_FTW_ANGLE, ATOL_FTW_LENGTH

TWO_PI = 2.0 * np.pi

__all__ = [
    "Chain",
    "after_first_joint",
    "arc_cos_range",
    "arc_test",
    "drop_zero_links",
    "in_arc",
    "is_full",
    "lock_joint",
    "radial_range",
    "reach_member",
    "reach_member_sampled",
    "simplify",
]


def is_full(lo: float, hi: float) -> bool:
    """Whether the range ``[lo, hi]`` covers a whole turn."""
    return bool(hi - lo >= TWO_PI - ATOL_FTW_ANGLE)


def in_arc(angle: NDArray[np.float64], lo: float, hi: float) -> NDArray[np.bool_]:
    """Whether ``angle`` (any branch, mod 2 pi) lies in ``[lo, hi]``, inclusive.

    Examples
    --------
    >>> in_arc(np.array([0.0, 3.0, -3.0, 7.0]), -1.0, 1.0).tolist()
    [True, False, False, True]
    """
    a = np.asarray(angle, float)
    if is_full(lo, hi):
        return np.ones(a.shape, bool)
    t = np.mod(a - lo, TWO_PI)
    width = hi - lo
    # t close to 2 pi is the point just below lo: inside within the tolerance
    return (t <= width + ATOL_FTW_ANGLE) | (t >= TWO_PI - ATOL_FTW_ANGLE)


def arc_cos_range(lo: float, hi: float) -> tuple[float, float]:
    """Minimum and maximum of ``cos`` over the angles ``[lo, hi]``.

    Examples
    --------
    >>> [round(v, 6) for v in arc_cos_range(-0.5, 0.5)]
    [0.877583, 1.0]
    >>> arc_cos_range(3.0, 3.5)[0]
    -1.0
    """
    if is_full(lo, hi):
        return -1.0, 1.0
    ends = [np.cos(lo), np.cos(hi)]
    k0 = np.ceil(lo / np.pi - 1e-15)
    has_max = has_min = False
    for k in np.arange(k0, np.floor(hi / np.pi + 1e-15) + 1):
        if int(k) % 2 == 0:
            has_max = True
        else:
            has_min = True
    cmin = -1.0 if has_min else float(min(ends))
    cmax = 1.0 if has_max else float(max(ends))
    return cmin, cmax


@dataclass(frozen=True)
class Chain:
    """A planar serial chain (see the module docstring for the convention).

    Attributes
    ----------
    lengths : tuple of float, length k
    limits : tuple of (float, float), length k
        Joint ranges, radians (``theta_1`` is absolute relative to ``heading``).
    base : tuple of float, length 2
    heading : float
    """

    lengths: tuple[float, ...]
    limits: tuple[tuple[float, float], ...]
    base: tuple[float, float] = (0.0, 0.0)
    heading: float = 0.0

    @classmethod
    def from_arrays(cls, lengths, limits, base=(0.0, 0.0), heading=0.0) -> Chain:
        ln = tuple(float(v) for v in np.asarray(lengths, float).reshape(-1))
        lim = tuple((float(a), float(b)) for a, b in np.asarray(limits, float).reshape(-1, 2))
        return cls(ln, lim, (float(base[0]), float(base[1])), float(heading))

    @property
    def k(self) -> int:
        return len(self.lengths)

    def local(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Points in the chain's base frame (base at the origin, heading along x)."""
        p = np.asarray(points, float) - np.asarray(self.base)
        if self.heading == 0.0:
            return p
        c, s = np.cos(self.heading), np.sin(self.heading)
        return np.stack([c * p[..., 0] + s * p[..., 1], -s * p[..., 0] + c * p[..., 1]], -1)


def _sum_ranges(a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
    if is_full(*a) or is_full(*b):
        return (-np.inf, np.inf)
    return (a[0] + b[0], a[1] + b[1])


def _shift(r: tuple[float, float], s: float) -> tuple[float, float]:
    return r if is_full(*r) else (r[0] + s, r[1] + s)


def drop_zero_links(chain: Chain) -> Chain:
    """Remove links of length 0 (below ``ATOL_FTW_LENGTH`` times the total length).

    A zero link j adds nothing to f; its joint angle adds to the next joint's angle, so the
    next range becomes the sum of both ranges (a zero last link is simply dropped).

    Examples
    --------
    >>> c = drop_zero_links(Chain((1.0, 0.0, 1.0), ((0, 1), (0, 1), (0, 1))))
    >>> c.lengths, c.limits
    ((1.0, 1.0), ((0, 1), (0, 2)))
    """
    lengths = list(chain.lengths)
    limits = list(chain.limits)
    tol = ATOL_FTW_LENGTH * max(sum(lengths), 1e-300)
    j = 0
    while j < len(lengths):
        if lengths[j] <= tol:
            if j + 1 < len(lengths):
                limits[j + 1] = _sum_ranges(limits[j], limits[j + 1])
            del lengths[j], limits[j]
        else:
            j += 1
    return Chain(tuple(lengths), tuple(limits), chain.base, chain.heading)


def simplify(chain: Chain) -> Chain:
    """Drop zero-length links and lock every joint whose range is a single angle (width at
    most ``ATOL_FTW_ANGLE``, locked at its midpoint), until neither is left.

    A rigid joint would make the set its successors reach a curve, which the arc-by-arc
    tests of :func:`arc_test` cannot see; merged into a link, it is exact again.

    Examples
    --------
    >>> simplify(Chain((1.0, 1.0, 1.0), ((-1, 1), (0.5, 0.5), (-1, 1)))).k
    2
    """
    c = drop_zero_links(chain)
    while True:
        rigid = [j for j, (lo, hi) in enumerate(c.limits) if hi - lo <= ATOL_FTW_ANGLE]
        if not rigid:
            return c
        lo, hi = c.limits[rigid[0]]
        c = lock_joint(c, rigid[0], 0.5 * (lo + hi))


def lock_joint(chain: Chain, i: int, lam: float) -> Chain:
    """The chain with joint ``i`` (0-based) locked at angle ``lam``.

    Joint 0 locked: link 0 becomes part of the ground (the base moves to its tip and turns
    by ``lam``). Joint i > 0 locked: links i-1 and i become one rigid link
    ``l_{i-1} e(0) + l_i e(lam) = L e(gamma)``; joint i-1's range shifts by ``+gamma`` and
    joint i+1's by ``lam - gamma``. Zero-length links are then dropped.

    Examples
    --------
    >>> c = lock_joint(Chain((1.0, 1.0, 1.0), ((-3, 3),) * 3), 2, 0.0)
    >>> c.lengths
    (1.0, 2.0)
    """
    if not 0 <= i < chain.k:
        raise ValueError(f"joint index must be in [0, {chain.k}), got {i}")
    L = list(chain.lengths)
    lim = list(chain.limits)
    if i == 0:
        bx, by = chain.base
        h = chain.heading
        base = (bx + L[0] * np.cos(h + lam), by + L[0] * np.sin(h + lam))
        return drop_zero_links(Chain(tuple(L[1:]), tuple(lim[1:]), base, h + lam))
    v = np.array([L[i - 1] + L[i] * np.cos(lam), L[i] * np.sin(lam)])
    merged = float(np.hypot(*v))
    gamma = float(np.arctan2(v[1], v[0])) if merged > 0 else 0.0
    new_lengths = L[: i - 1] + [merged] + L[i + 1:]
    new_limits = lim[: i - 1] + [_shift(lim[i - 1], gamma)]
    if i + 1 < chain.k:
        new_limits += [_shift(lim[i + 1], lam - gamma)] + lim[i + 2:]
    return drop_zero_links(Chain(tuple(new_lengths), tuple(new_limits), chain.base,
                                 chain.heading))


# --- membership kernels -------------------------------------------------------------------


def _member_1r(p: NDArray[np.float64], l1: float, lim1) -> NDArray[np.bool_]:
    r = np.hypot(p[..., 0], p[..., 1])
    on = np.abs(r - l1) <= ATOL_FTW_LENGTH * l1
    return on & in_arc(np.arctan2(p[..., 1], p[..., 0]), *lim1)


def _member_2r(p: NDArray[np.float64], l1: float, l2: float, lim1, lim2) -> NDArray[np.bool_]:
    """Exact membership in a 2R reach (base at the origin): both elbow branches."""
    x, y = p[..., 0], p[..., 1]
    d2 = x * x + y * y
    c = (d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    ok = (c >= -1.0 - ATOL_FTW_LENGTH) & (c <= 1.0 + ATOL_FTW_LENGTH)
    t2 = np.arccos(np.clip(c, -1.0, 1.0))
    s2 = np.sin(t2)
    heading = np.arctan2(y, x)
    k = l1 + l2 * c.clip(-1.0, 1.0)
    out = np.zeros(x.shape, bool)
    full1, full2 = is_full(*lim1), is_full(*lim2)
    for sign in (1.0, -1.0):
        th2 = sign * t2
        good = ok.copy()
        if not full2:
            good &= in_arc(th2, *lim2)
        if not full1:
            th1 = heading - np.arctan2(l2 * sign * s2, k)
            good &= in_arc(th1, *lim1)
        out |= good
    return out


def _boundary_circles(sub: Chain) -> list[tuple[float, float, float]]:
    """Circles (cx, cy, radius) that contain the boundary of the reach S of a two-link
    chain ``sub``: about its base, the stretched and folded elbow and the elbow range ends;
    about the elbow at the first joint's range ends, the second link."""
    (l2, l3), (lim2, lim3) = sub.lengths, sub.limits
    bx, by = sub.base
    circles = [(bx, by, l2 + l3), (bx, by, abs(l2 - l3))]
    if not is_full(*lim3):
        for t in lim3:
            circles.append((bx, by, float(np.sqrt(max(l2 * l2 + l3 * l3
                                                        + 2 * l2 * l3 * np.cos(t), 0.0)))))
    if not is_full(*lim2):
        for t in lim2:
            circles.append((bx + l2 * np.cos(sub.heading + t), by + l2 * np.sin(sub.heading + t),
                            l3))
    uniq: list[tuple[float, float, float]] = []
    tol = ATOL_FTW_LENGTH * (abs(bx) + abs(by) + l2 + l3)
    for c in circles:
        if not any(max(abs(c[0] - u[0]), abs(c[1] - u[1]), abs(c[2] - u[2])) <= tol
                   for u in uniq):
            uniq.append(c)
    return uniq


def arc_test(
    p: NDArray[np.float64], sub: Chain, lo: float, hi: float, mode: str
) -> NDArray[np.bool_]:
    """Dilation or erosion, by the rotations ``[lo, hi]`` about the origin, of the reach S
    of the two-link chain ``sub``.

    ``mode="dilate"``: is x in the union of R(t) S over t in [lo, hi]; ``mode="erode"``:
    is x in every R(t) S. On the circle |y| = |x|, S is a union of arcs whose ends lie on
    the circles of :func:`_boundary_circles`; the arcs between consecutive intersection
    angles are classified at their midpoints (exact inverse kinematics of ``sub``) and
    compared with the arc J = {R(-t) x : t in [lo, hi]}.

    Parameters
    ----------
    p : ndarray, shape (m, 2)
        Points in the frame of the rotation (its centre at the origin).
    sub : Chain
        Two links of positive length, expressed at rotation 0.
    lo, hi : float
    mode : {"dilate", "erode"}

    Returns
    -------
    ndarray of bool, shape (m,)
    """
    if sub.k != 2 or min(sub.lengths) <= 0:
        raise ValueError(f"arc_test needs a two-link chain of positive lengths, got {sub}")
    if mode not in ("dilate", "erode"):
        raise ValueError(f"mode must be 'dilate' or 'erode', got {mode!r}")
    m = p.shape[0]
    r = np.hypot(p[:, 0], p[:, 1])
    phi = np.arctan2(p[:, 1], p[:, 0])
    full = is_full(lo, hi)
    width = TWO_PI if full else hi - lo
    start = phi - (0.0 if full else hi)  # the arc J = [start, start + width]
    circles = _boundary_circles(sub)
    cx = np.array([c[0] for c in circles])
    cy = np.array([c[1] for c in circles])
    rho = np.array([c[2] for c in circles])
    dist = np.hypot(cx, cy)
    dir_ = np.arctan2(cy, cx)
    with np.errstate(divide="ignore", invalid="ignore"):
        cosd = (r[:, None] ** 2 + dist[None, :] ** 2 - rho[None, :] ** 2) / (
            2.0 * r[:, None] * dist[None, :]
        )
    valid = (np.abs(cosd) < 1.0) & (dist[None, :] > 0) & (r[:, None] > 0)
    delta = np.arccos(np.clip(cosd, -1.0, 1.0))
    ang = np.concatenate([dir_[None, :] + delta, dir_[None, :] - delta], axis=1)
    valid = np.concatenate([valid, valid], axis=1)
    t = np.where(valid, np.mod(ang - start[:, None], TWO_PI), np.inf)
    t.sort(axis=1)
    nb = valid.sum(axis=1)
    # segment k runs from t[k] to t[k+1]; the last valid one wraps round to t[0] + 2 pi
    idx = np.arange(t.shape[1])[None, :]
    a = t
    b = np.concatenate([t[:, 1:], np.full((m, 1), np.inf)], axis=1)
    b = np.where(idx == (nb - 1)[:, None], t[:, :1] + TWO_PI, b)
    seg_ok = idx < nb[:, None]
    # no breakpoint: one segment, the whole circle
    none = nb == 0
    seg_ok[none, 0] = True
    a = np.where(seg_ok, a, 0.0)
    b = np.where(seg_ok, b, TWO_PI)
    a[none, 0] = 0.0
    b[none, 0] = TWO_PI
    seg_ok &= (b - a) > ATOL_FTW_ANGLE
    mid = 0.5 * (a + b) + start[:, None]
    q = np.stack([r[:, None] * np.cos(mid), r[:, None] * np.sin(mid)], axis=-1)
    member = _member_2r(sub.local(q), sub.lengths[0], sub.lengths[1], *sub.limits)
    if full:
        overlap = np.ones(a.shape, bool)
    elif mode == "dilate":
        overlap = (a <= width + ATOL_FTW_ANGLE) | (b >= TWO_PI - ATOL_FTW_ANGLE)
    else:
        overlap = (a < width - ATOL_FTW_ANGLE) | (b > TWO_PI + ATOL_FTW_ANGLE)
    if mode == "dilate":
        out = np.any(seg_ok & member & overlap, axis=1)
    else:
        out = ~np.any(seg_ok & ~member & overlap, axis=1)
    # the centre itself: rotation does not move it
    at_centre = r <= ATOL_FTW_LENGTH * (sum(sub.lengths) + float(np.hypot(*sub.base)))
    if np.any(at_centre):
        q0 = sub.local(np.zeros((1, 2)))
        out[at_centre] = bool(_member_2r(q0, sub.lengths[0], sub.lengths[1], *sub.limits)[0])
    return out


def after_first_joint(chain: Chain) -> Chain:
    """Links 2.. of a chain, in its base frame with joint 1 at zero (the set that joint 1
    rotates)."""
    return Chain(chain.lengths[1:], chain.limits[1:], (chain.lengths[0], 0.0), 0.0)


def reach_member(chain: Chain, points: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Exact membership of ``points`` (shape (m, 2), world frame) in the reach of a chain of
    at most three links (after :func:`simplify`)."""
    c = simplify(chain)
    p = c.local(np.asarray(points, float).reshape(-1, 2))
    if c.k == 0:
        return np.hypot(p[:, 0], p[:, 1]) <= ATOL_FTW_LENGTH * max(sum(chain.lengths), 1.0)
    if c.k == 1:
        return _member_1r(p, c.lengths[0], c.limits[0])
    if c.k == 2:
        return _member_2r(p, c.lengths[0], c.lengths[1], c.limits[0], c.limits[1])
    if c.k == 3:
        return arc_test(p, after_first_joint(c), c.limits[0][0], c.limits[0][1], "dilate")
    raise ValueError(f"exact membership handles chains of up to 3 links, got {c.k}")


def reach_member_sampled(
    chain: Chain, points: NDArray[np.float64], samples: int
) -> NDArray[np.bool_]:
    """Membership in the reach of a chain of any length: chains of more than three links
    sample their last joint (``samples`` angles over its range, ends included) and merge the
    last two links, recursively; an inner estimate (exact for up to three links)."""
    c = simplify(chain)
    if c.k <= 3:
        return reach_member(c, points)
    lo, hi = c.limits[-1]
    if is_full(lo, hi):
        angles = np.linspace(-np.pi, np.pi, int(samples), endpoint=False)
    else:
        angles = np.linspace(lo, hi, int(samples))
    pts = np.asarray(points, float).reshape(-1, 2)
    out = np.zeros(pts.shape[0], bool)
    for t in angles:
        todo = ~out
        if not todo.any():
            break
        out[todo] = reach_member_sampled(lock_joint(c, c.k - 1, float(t)), pts[todo], samples)
    return out


def radial_range(chain: Chain, samples: int = 720) -> tuple[float, float]:
    """Smallest and largest distance from the base reached by a chain whose first joint has
    a full range (so the reach is the annulus between them).

    Exact for up to two links, and for any number of links whose joints after the first
    have full ranges (the classical annulus: outer radius the sum of the lengths, inner
    radius ``max(0, 2 max l - sum l)``). Otherwise the last joint is sampled (``samples``
    angles), which can only narrow the range.

    Examples
    --------
    >>> radial_range(Chain((1.0, 0.5), ((-np.inf, np.inf),) * 2))
    (0.5, 1.5)
    """
    c = simplify(chain)
    if c.k == 0:
        return 0.0, 0.0
    if c.k == 1:
        return c.lengths[0], c.lengths[0]
    if all(is_full(*lim) for lim in c.limits[1:]):
        total = float(sum(c.lengths))
        return max(0.0, 2.0 * max(c.lengths) - total), total
    if c.k == 2:
        l1, l2 = c.lengths
        cmin, cmax = arc_cos_range(*c.limits[1])
        rlo = np.sqrt(max(l1 * l1 + l2 * l2 + 2 * l1 * l2 * cmin, 0.0))
        rhi = np.sqrt(max(l1 * l1 + l2 * l2 + 2 * l1 * l2 * cmax, 0.0))
        return float(rlo), float(rhi)
    lo, hi = c.limits[-1]
    angles = (np.linspace(-np.pi, np.pi, samples, endpoint=False) if is_full(lo, hi)
              else np.linspace(lo, hi, samples))
    rl, rh = np.inf, -np.inf
    for t in angles:
        a, b = radial_range(lock_joint(c, c.k - 1, float(t)), samples)
        rl, rh = min(rl, a), max(rh, b)
    return float(rl), float(rh)
