"""Task completion of a planar 3R arm: evaluate a trajectory and plan one (issue 22).

The peer is :mod:`ftdesign.completion.reference`, a straightforward waypoint-by-waypoint
implementation in plain Python (two circles intersected per locked configuration, the
post-lock search walked one waypoint at a time). Every timed answer is checked against it
first: the same S_i(k) on the evaluated trajectory, and for the plan the same rewards on a
subset of its samples. The reference's plan time is extrapolated from the subset (it would
take hours).

Run::

    python benchmarks/bench_completion.py               # K = 500, 720 samples
    python benchmarks/bench_completion.py --growth      # plus the cost growth in K and samples
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ftdesign.completion import (
    check_path,
    check_tracking,
    evaluate_trajectory,
    plan_trajectory,
)
from ftdesign.completion import reference as ref
from ftdesign.completion.planar import prefailure_samples, track_after_lock

LENGTHS = np.array([1.0, 0.8, 0.5])
LIMITS = np.radians([[-170.0, 170.0], [-150.0, 150.0], [-150.0, 150.0]])
WEIGHTS = np.array([0.2, 0.3, 0.5])


def seam(K: int) -> np.ndarray:
    """A curved seam across the workspace, K waypoints."""
    s = np.linspace(0.0, 1.0, K)
    return np.stack([2.0 - 2.5 * s, 0.3 + 1.2 * np.sin(np.pi * s)], axis=1)


def best_of(fn, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--waypoints", type=int, default=500)
    ap.add_argument("--samples", type=int, default=720)
    ap.add_argument("--max-step", type=float, default=5.0, help="degrees")
    ap.add_argument("--reference-nodes", type=int, default=600,
                    help="plan samples whose rewards the reference recomputes")
    ap.add_argument("--growth", action="store_true")
    args = ap.parse_args()

    X = seam(args.waypoints)
    path = check_path(X, dim=2)
    track = check_tracking(LENGTHS, physical_limits=LIMITS, max_step=np.radians(args.max_step),
                           samples=args.samples)
    limits = [tuple(r) for r in LIMITS]
    # warm the compiled kernels (numba loads or compiles them once per process)
    small = check_path(seam(20), dim=2)
    plan_trajectory(check_tracking(LENGTHS, physical_limits=LIMITS,
                                   max_step=np.radians(20.0), samples=36), small, WEIGHTS)

    t_plan, plan = best_of(lambda: plan_trajectory(track, path, WEIGHTS), 1)
    q = plan.trajectory
    t_eval, ev = best_of(lambda: evaluate_trajectory(track, path, q, WEIGHTS), 3)
    t_np, ev_np = best_of(lambda: evaluate_trajectory(track, path, q, WEIGHTS,
                                                      backend="numpy"), 1)

    # the reference on the same trajectory: every (k, i)
    t0 = time.perf_counter()
    S_ref = np.ones_like(ev.recoverable)
    for k in range(path.size - 1):
        for i in range(3):
            S_ref[k, i] = ref.can_finish(LENGTHS, limits, track.max_step, X, q[k], i, k)[0] == 0
    t_ref_eval = time.perf_counter() - t0
    assert np.array_equal(S_ref, ev.recoverable), "evaluate disagrees with the reference"
    assert np.array_equal(ev_np.recoverable, ev.recoverable)
    assert abs(ev.probability - plan.probability) < 1e-12

    # the plan's rewards: the reference on a seeded subset of samples, extrapolated
    rng = np.random.default_rng(0)
    ks = rng.integers(0, path.size - 1, args.reference_nodes)
    nodes, kk = [], []
    for k in ks:
        qs, ok = prefailure_samples(track, X[k])
        idx = np.flatnonzero(ok)
        nodes.append(qs[rng.choice(idx)])
        kk.append(k)
    nodes, kk = np.array(nodes), np.array(kk)
    t0 = time.perf_counter()
    ref_status = np.array([[ref.can_finish(LENGTHS, limits, track.max_step, X, nodes[b], i,
                                           int(kk[b]))[0] for i in range(3)]
                           for b in range(len(kk))])
    t_ref_nodes = time.perf_counter() - t0
    ours = np.stack([track_after_lock(track, X, i, nodes, kk)[0] for i in range(3)], axis=1)
    assert np.array_equal(ours, ref_status), "post-lock search disagrees with the reference"
    total_nodes = sum(int(prefailure_samples(track, x)[1].sum()) for x in X[:-1])
    t_ref_plan = t_ref_nodes / len(kk) * total_nodes

    print(f"planar 3R, K = {path.size} waypoints, {args.samples} samples per waypoint "
          f"({2 * args.samples} with both branches), max step {args.max_step:g} deg")
    print(f"  evaluate: {t_eval:.3f} s (numpy route {t_np:.2f} s); reference "
          f"{t_ref_eval:.1f} s -> {t_ref_eval / t_eval:.0f}x (same S_i(k) on all "
          f"{3 * (path.size - 1)} locks); P = {ev.probability:.4f}")
    print(f"  plan:     {t_plan:.2f} s over {total_nodes} samples x 3 joints; reference "
          f"{t_ref_plan:.0f} s (extrapolated from {len(kk)} samples, {t_ref_nodes:.1f} s, same "
          f"statuses) -> {t_ref_plan / t_plan:.0f}x; planned P = {plan.probability:.4f}")

    if args.growth:
        print("cost growth of the plan (compiled route):")
        print("  K     samples  plan (s)")
        for K, S in ((125, 720), (250, 720), (500, 720), (500, 180), (500, 360)):
            tr = check_tracking(LENGTHS, physical_limits=LIMITS,
                                max_step=np.radians(args.max_step), samples=S)
            t, r = best_of(lambda tr=tr, K=K: plan_trajectory(tr, check_path(seam(K), dim=2),
                                                              WEIGHTS), 1)
            print(f"  {K:<5d} {S:<8d} {t:8.2f}   P = {r.probability:.4f}")
    print(f"(machine load: {' '.join(f'{v:.1f}' for v in _load())})")


def _load() -> tuple[float, ...]:
    try:
        import os

        return os.getloadavg()
    except OSError:  # pragma: no cover
        return (math.nan,)


if __name__ == "__main__":
    main()
