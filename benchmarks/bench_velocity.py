"""Benchmark: the guaranteed speed after each single failure on 10^5 Panda configurations.

For N configurations of example-robot-data's Franka Panda (URDF, end-effector frame
``panda_hand_tcp``, the URDF's joint velocity limits, position task by default),
:func:`ftdesign.velocity.guaranteed_speed` computes the radius ``r_i`` of the largest ball
about the origin in each of the seven post-failure velocity polytopes, batched over the
whole stack (numpy, unit facet normals shared by the failure sets). The target of issue 24
is N = 10^5 in under 2 s on 2 cores.

In the same run, on the first ``--subset`` configurations, two per-polytope loops compute
the same speeds, are checked against the batched values (1e-9) and are timed per polytope;
their time for all N is extrapolated linearly:

- pycapacity's ``velocity_polytope`` (hyperplane shifting, then a half-space intersection
  by qhull), ``r = min_k d_k / ||H_k||``;
- scipy: qhull's facets of the ``2^(n-1)`` corner velocities (``ConvexHull``), then the
  Chebyshev-ball linear programme (``linprog``, HiGHS), whose radius is ``r`` for symmetric
  limits.

The wall time and the CPU time of the process are both printed: on a machine shared with
other jobs the CPU time is the better estimate of the idle-machine speed.

Run: ``python benchmarks/bench_velocity.py [--n 100000] [--subset 200] [--task position|full]``.
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np
from pycapacity.robot import velocity_polytope
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from ftdesign.analysis import sample_configurations
from ftdesign.interop import load_urdf
from ftdesign.interop.examples import example_urdf
from ftdesign.kinematics import task_jacobian, task_space
from ftdesign.velocity import analyze_velocity, guaranteed_speed

#: Batched speeds and the loops' speeds must agree to this (m/s).
ATOL = 1e-9


def pycapacity_loop(J: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """One pycapacity polytope per configuration and failure."""
    B, _, n = J.shape
    out = np.empty((B, n))
    for b in range(B):
        for i in range(n):
            keep = np.delete(np.arange(n), i)
            P = velocity_polytope(J[b][:, keep], hi[keep], -hi[keep])
            H, d = np.asarray(P.H), np.asarray(P.d).ravel()
            out[b, i] = np.min(d / np.linalg.norm(H, axis=1))
    return out


def scipy_loop(J: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """qhull facets of the corner velocities, then the Chebyshev-ball LP, per polytope."""
    B, m, n = J.shape
    signs = np.array(list(itertools.product([-1.0, 1.0], repeat=n - 1)))
    out = np.empty((B, n))
    for b in range(B):
        for i in range(n):
            keep = np.delete(np.arange(n), i)
            eq = ConvexHull((signs * hi[keep]) @ J[b][:, keep].T).equations
            A, d = eq[:, :-1], -eq[:, -1]
            res = linprog(np.r_[np.zeros(m), -1.0], A_ub=np.c_[A, np.linalg.norm(A, axis=1)],
                          b_ub=d, bounds=[(None, None)] * m + [(0, None)], method="highs")
            out[b, i] = res.x[-1]
    return out


def timed(f, *args):
    t, c = time.perf_counter(), time.process_time()
    out = f(*args)
    return out, time.perf_counter() - t, time.process_time() - c


def report(name: str, t: float, c: float, s: int, n: int, n_poly: int, wall: float,
           cpu: float, worst: float) -> None:
    """One line: per-polytope time of a loop, its extrapolation to N, the two ratios."""
    per, per_cpu = t / (s * n), c / (s * n)
    print(f"  {name}: {per * 1e3:.3f} ms per polytope ({per_cpu * 1e3:.3f} ms CPU) on {s} "
          f"configurations -> {per * n_poly:,.0f} s for N (extrapolated); ratio "
          f"{per * n_poly / wall:,.0f}x wall, {per_cpu * n_poly / cpu:,.0f}x CPU; largest "
          f"difference {worst:.2e}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="number of configurations")
    ap.add_argument("--subset", type=int, default=200,
                    help="configurations of the per-polytope loops (extrapolated to N)")
    ap.add_argument("--task", choices=["position", "full"], default="position")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs of the batched route")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()

    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    hi = np.asarray(chain.velocity_limits)
    q = sample_configurations(chain, args.n, args.seed)
    J6, t_jac, _ = timed(chain.jacobian, q)
    J = task_jacobian(J6, task_space(args.task))
    guaranteed_speed(J[:1000], hi)  # warm-up (imports, caches)

    runs = [timed(guaranteed_speed, J, hi) for _ in range(args.repeats)]
    r = runs[0][0]
    for other, _, _ in runs[1:]:
        np.testing.assert_array_equal(other, r)
    wall = min(t for _, t, _ in runs)
    cpu = min(c for _, _, c in runs)
    a, t_an, c_an = timed(analyze_velocity, J, hi)
    np.testing.assert_array_equal(a.guaranteed_speed, r)

    s = min(args.subset, args.n)
    if args.task == "position":
        pc, t_pc, c_pc = timed(pycapacity_loop, J[:s], hi)
        worst_pc = float(np.max(np.abs(pc - r[:s])))
        assert worst_pc <= ATOL, f"pycapacity differs by {worst_pc:.3g}"
    lp, t_lp, c_lp = timed(scipy_loop, J[:s], hi)
    worst_lp = float(np.max(np.abs(lp - r[:s])))
    assert worst_lp <= ATOL, f"scipy LP differs by {worst_lp:.3g}"

    n_poly = args.n * J.shape[-1]
    print(f"Panda, {args.task} task ({J.shape[-2]} x {J.shape[-1]}), N = {args.n:,} "
          f"configurations, {n_poly:,} post-failure polytopes, URDF velocity limits "
          f"{hi.tolist()}")
    print(f"  Jacobians (chain.jacobian, not in the timings below): {t_jac:.3f} s")
    print(f"  guaranteed_speed, batched: {wall:.3f} s wall, {cpu:.3f} s CPU "
          f"(best of {args.repeats}); {args.n / wall:,.0f} configurations/s; "
          f"target < 2 s: {'met' if wall < 2.0 else 'NOT met'}")
    print(f"  analyze_velocity (speeds, directions, F_v, worst case): {t_an:.3f} s wall, "
          f"{c_an:.3f} s CPU")
    if args.task == "position":
        report("pycapacity velocity_polytope loop", t_pc, c_pc, s, J.shape[-1], n_poly, wall,
               cpu, worst_pc)
    report("scipy ConvexHull + linprog loop", t_lp, c_lp, s, J.shape[-1], n_poly, wall, cpu,
           worst_lp)


if __name__ == "__main__":
    main()
