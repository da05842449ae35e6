"""Closed forms of the planar 3R sets when every physical range is unlimited.

With C unlimited, W_i(lambda) is an annulus (about the base, or for joint 1 about the tip
of link 1), so with a full-turn lock interval every set is a union of annuli about the
base whose radii follow from the link lengths l = (l1, l2, l3) alone:

- W(C) = { max(0, 2 max l - sum l) <= r <= sum l };
- T_1: the circle |x| = r must lie in the annulus about l1 e(lambda) with radii
  |l2 - l3| and l2 + l3, for every lambda:  r + l1 <= l2 + l3 and |r - l1| >= |l2 - l3|;
- T_2: links 1-2 merge into one of length L in [|l1 - l2|, l1 + l2], and the annulus
  |L - l3| <= r <= L + l3 must hold for all of them:
  max(||l1 - l2| - l3|, |l1 + l2 - l3|) <= r <= |l1 - l2| + l3;
- T_3: links 2-3 merge into one of length L in [|l2 - l3|, l2 + l3]:
  max(|l1 - |l2 - l3||, |l1 - l2 - l3|) <= r <= l1 + |l2 - l3|.

T_2 has area iff l1 != l2 and l3 > min(l1, l2); otherwise it is the circle r = l3 (l1 =
l2: at lambda = pi links 1-2 fold to a point) or nothing. T_3 has area iff l2 != l3 and
l1 > min(l2, l3). The FTW with full turns never has area: T_1 lies inside
r <= l2 + l3 - l1 and T_3 outside it (for l1 <= l2 + l3; otherwise T_1 is empty). Hence
the artificial limits. The same radii with a lock interval [a, b] in place of the full
turn use the extreme merged lengths over [a, b] (:func:`merged_length_range`); see
``docs/workspace.md``.

Examples
--------
>>> sets = full_turn_annuli([1, 1, 1])
>>> sets["T"][1], sets["T"][2]  # joints 2 and 3: the circle r = 1
([(1.0, 1.0)], [(1.0, 1.0)])
>>> round(annuli_area(sets["T"][0]), 6) == round(np.pi, 6)  # joint 1: the unit disc
True
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._chain import arc_cos_range

__all__ = ["annuli_area", "full_turn_annuli", "merged_length_range", "tolerant_annulus"]

Intervals = list[tuple[float, float]]


def _interval(lo: float, hi: float) -> Intervals:
    return [(float(lo), float(hi))] if hi >= lo else []


def _intersect(a: Intervals, b: Intervals) -> Intervals:
    out = []
    for lo1, hi1 in a:
        for lo2, hi2 in b:
            lo, hi = max(lo1, lo2), min(hi1, hi2)
            if hi >= lo:
                out.append((lo, hi))
    return out


def annuli_area(intervals: Intervals) -> float:
    """Area of the union of disjoint annuli ``lo <= r <= hi`` about the origin."""
    return float(sum(np.pi * (hi * hi - lo * lo) for lo, hi in intervals))


def merged_length_range(a: float, b: float, lo: float, hi: float) -> tuple[float, float]:
    """Shortest and longest ``|a e(0) + b e(lambda)|`` over lambda in [lo, hi].

    Examples
    --------
    >>> merged_length_range(1.0, 1.0, -np.pi, np.pi)
    (0.0, 2.0)
    """
    cmin, cmax = arc_cos_range(lo, hi)
    f = lambda c: float(np.sqrt(max(a * a + b * b + 2 * a * b * c, 0.0)))  # noqa: E731
    return f(cmin), f(cmax)


def tolerant_annulus(lengths: ArrayLike, joint: int, lo: float, hi: float) -> Intervals:
    """T_i of a 3R arm with unlimited C, for joint 1 (``joint=1``) or 2 locked anywhere in
    [lo, hi] (radians; 0-based ``joint``), as radius intervals: exact for any [lo, hi]."""
    l1, l2, l3 = (float(v) for v in np.asarray(lengths, float).reshape(3))
    if joint == 1:
        Lmin, Lmax = merged_length_range(l1, l2, lo, hi)
        inner = max(abs(Lmin - l3), abs(Lmax - l3))
        return _interval(inner, Lmin + l3)
    if joint == 2:
        Lmin, Lmax = merged_length_range(l2, l3, lo, hi)
        inner = max(abs(l1 - Lmin), abs(l1 - Lmax))
        return _interval(inner, l1 + Lmin)
    raise ValueError(f"tolerant_annulus covers joints 1 and 2 (0-based), got {joint}")


def full_turn_annuli(lengths: ArrayLike) -> dict[str, object]:
    """W(C), every T_i and the FTW of a 3R arm with C unlimited and A = C (full turns).

    Returns
    -------
    dict
        ``"W"``, ``"FTW"``: radius intervals; ``"T"``: a list of three lists of intervals.
    """
    l1, l2, l3 = (float(v) for v in np.asarray(lengths, float).reshape(3))
    total = l1 + l2 + l3
    W = _interval(max(0.0, 2 * max(l1, l2, l3) - total), total)
    d = abs(l2 - l3)
    outer = l2 + l3 - l1
    T1 = [iv for iv in (_interval(0.0, min(l1 - d, outer)), _interval(l1 + d, outer)) if iv]
    T1 = [iv[0] for iv in T1]
    T2 = tolerant_annulus([l1, l2, l3], 1, -np.pi, np.pi)
    T3 = tolerant_annulus([l1, l2, l3], 2, -np.pi, np.pi)
    ftw = W
    for t in (T1, T2, T3):
        ftw = _intersect(ftw, t)
    return {"W": W, "T": [T1, T2, T3], "FTW": ftw}
