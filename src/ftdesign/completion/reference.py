"""A straightforward per-waypoint reference for planar 3R task completion.

Written independently of :mod:`ftdesign.completion.planar`: the locked arm's
configurations come from intersecting two circles in Cartesian coordinates (not from the
elbow cosine), and the post-lock search walks the waypoints one by one in plain Python,
with the standard library's ``math``. It is the tests' oracle and the benchmark's peer
(``benchmarks/bench_completion.py``); it is slow on purpose.

Examples
--------
>>> can_finish([1, 1, 1], [(-math.inf, math.inf)] * 3, math.pi, [(3.0, 0.0), (2.0, 0.0)],
...            (0.0, 0.0, 0.0), 0, 0)
(0, -1)
"""

from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi


__all__ = ["can_finish", "circles", "held", "locked_configs", "probability", "wrap"]


def wrap(a: float) -> float:
    return (a + math.pi) % TWO_PI - math.pi


def held(a: float, lo: float, hi: float) -> tuple[float, bool]:
    """The angle as the joint holds it, and whether it is inside [lo, hi]."""
    if hi - lo >= TWO_PI:
        return wrap(a), True
    r = lo + ((a - lo + 1e-9) % TWO_PI) - 1e-9
    return r, r <= hi + 1e-9


def circles(c0, r0, c1, r1, *, slack=1e-9):
    """Intersections of two circles (0, 1 or 2 points, a tangent point twice)."""
    dx, dy = c1[0] - c0[0], c1[1] - c0[1]
    d = math.hypot(dx, dy)
    if d == 0.0 or d > r0 + r1 + slack or d < abs(r0 - r1) - slack:
        return []
    a = (r0 * r0 - r1 * r1 + d * d) / (2 * d)
    h = math.sqrt(max(r0 * r0 - a * a, 0.0))
    mx, my = c0[0] + a * dx / d, c0[1] + a * dy / d
    return [(mx - h * dy / d, my + h * dx / d), (mx + h * dy / d, my - h * dx / d)]


def locked_configs(lens, i, c, x):
    """Configurations (q0, q1, q2) of a 3R arm with joint i at c reaching x."""
    out = []
    if i == 0:
        p1 = (lens[0] * math.cos(c), lens[0] * math.sin(c))
        for p2 in circles(p1, lens[1], x, lens[2]):
            f1 = math.atan2(p2[1] - p1[1], p2[0] - p1[0])
            f2 = math.atan2(x[1] - p2[1], x[0] - p2[0])
            out.append((c, f1 - c, f2 - f1))
    elif i == 1:
        vx, vy = lens[0] + lens[1] * math.cos(c), lens[1] * math.sin(c)
        delta = math.atan2(vy, vx)
        for p2 in circles((0.0, 0.0), math.hypot(vx, vy), x, lens[2]):
            q0 = math.atan2(p2[1], p2[0]) - delta
            f2 = math.atan2(x[1] - p2[1], x[0] - p2[0])
            out.append((q0, c, f2 - q0 - c))
    else:
        vx, vy = lens[1] + lens[2] * math.cos(c), lens[2] * math.sin(c)
        delta = math.atan2(vy, vx)
        for p1 in circles((0.0, 0.0), lens[0], x, math.hypot(vx, vy)):
            q0 = math.atan2(p1[1], p1[0])
            f = math.atan2(x[1] - p1[1], x[0] - p1[0])
            out.append((q0, f - delta - q0, c))
    return out


def can_finish(lens, limits, max_step, points, q, i, k):
    """(status, first failed waypoint): 0 = finishes, 1 = out of reach, 2 = limit, 3 = step."""
    n = len(lens)
    current = [tuple(held(q[j], *limits[j])[0] for j in range(n))]
    for j in range(k + 1, len(points)):
        found = locked_configs(lens, i, q[i], points[j])
        if not found:
            return 1, j
        inside = []
        for cfg in found:
            hq = [held(cfg[m], *limits[m]) for m in range(n)]
            if all(ok for _, ok in hq):
                inside.append(tuple(v for v, _ in hq))
        if not inside:
            return 2, j
        nxt = []
        for new in inside:
            for old in current:
                steps = []
                for m in range(n):
                    d = new[m] - old[m]
                    if limits[m][1] - limits[m][0] >= TWO_PI:
                        d = wrap(d)
                    steps.append(abs(d))
                if max(steps) <= max_step + 1e-9:
                    nxt.append(new)
                    break
        if not nxt:
            return 3, j
        current = nxt
    return 0, -1


def probability(lens, limits, max_step, points, trajectory, weights, tau):
    """P(complete) of a trajectory, waypoint by waypoint and joint by joint."""
    total = 0.0
    for k in range(len(points) - 1):
        for i in range(len(lens)):
            status, _ = can_finish(lens, limits, max_step, points, trajectory[k], i, k)
            total += weights[i] * tau[k] * (status == 0)
    return total
