"""Task completion of a planar 3R arm: evaluate a trajectory and plan one (issue 22).

The peer is :mod:`ftdesign.completion.reference`, a straightforward waypoint-by-waypoint
implementation in plain Python (two circles intersected per locked configuration, the
post-lock search walked one waypoint at a time). Every timed answer is checked against it
first: the same S_i(k) on the evaluated trajectory, and for the plan the same S (the plan's
own route, with its forward and backward walks) and the same statuses on a subset of its
samples. The reference's plan time is extrapolated from the subset (it would
take hours).

Run::

    python benchmarks/bench_completion.py               # K = 500, 720 samples
    python benchmarks/bench_completion.py --growth      # plus the cost growth in K and samples
    python benchmarks/bench_completion.py --spatial-place   # the Panda's placement search
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np

from ftdesign.completion import (
    check_path,
    check_tracking,
    evaluate_trajectory,
    plan_trajectory,
)
from ftdesign.completion import reference as ref
from ftdesign.completion.planar import can_finish, prefailure_samples, track_after_lock

LENGTHS = np.array([1.0, 0.8, 0.5])
LIMITS = np.radians([[-170.0, 170.0], [-150.0, 150.0], [-150.0, 150.0]])
WEIGHTS = np.array([0.2, 0.3, 0.5])


def seam(K: int) -> np.ndarray:
    """A curved seam across the workspace, K waypoints."""
    s = np.linspace(0.0, 1.0, K)
    return np.stack([2.0 - 2.5 * s, 0.3 + 1.2 * np.sin(np.pi * s)], axis=1)


def timed(fn, repeat: int):
    """Every run's wall time and the last answer."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return times, out


def best_of(fn, repeat: int):
    times, out = timed(fn, repeat)
    return min(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--waypoints", type=int, default=500)
    ap.add_argument("--samples", type=int, default=720)
    ap.add_argument("--max-step", type=float, default=5.0, help="degrees")
    ap.add_argument("--reference-nodes", type=int, default=600,
                    help="plan samples whose rewards the reference recomputes")
    ap.add_argument("--growth", action="store_true")
    ap.add_argument("--spatial", action="store_true",
                    help="the Panda's position task instead (spatial_main below)")
    ap.add_argument("--spatial-place", action="store_true",
                    help="the placement search on the Panda's 30-waypoint seam of docs/task.md "
                         "(spatial_place_main below)")
    args = ap.parse_args()
    if args.spatial_place:
        spatial_place_main()
        return
    if args.spatial:
        spatial_main(args.growth)
        return

    X = seam(args.waypoints)
    path = check_path(X, dim=2)
    track = check_tracking(LENGTHS, physical_limits=LIMITS, max_step=np.radians(args.max_step),
                           samples=args.samples)
    limits = [tuple(r) for r in LIMITS]
    # warm the compiled kernels (numba loads or compiles them once per process)
    small = check_path(seam(20), dim=2)
    plan_trajectory(check_tracking(LENGTHS, physical_limits=LIMITS,
                                   max_step=np.radians(20.0), samples=36), small, WEIGHTS)

    plan_times, plan = timed(lambda: plan_trajectory(track, path, WEIGHTS), 3)
    t_plan = min(plan_times)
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

    # the plan's rewards: S at every sample the plan scores (can_finish, the plan's own
    # route), checked against the reference on a seeded subset, whose time is extrapolated
    samples, valid = prefailure_samples(track, X)
    kk_all, ss_all = np.nonzero(valid[:-1])
    nodes_all = samples[kk_all, ss_all]
    ours_all = np.stack([can_finish(track, X, i, nodes_all, kk_all) for i in range(3)], axis=1)
    rng = np.random.default_rng(0)
    pick = rng.choice(kk_all.size, args.reference_nodes, replace=False)
    nodes, kk = nodes_all[pick], kk_all[pick]
    t0 = time.perf_counter()
    ref_status = np.array([[ref.can_finish(LENGTHS, limits, track.max_step, X, nodes[b], i,
                                           int(kk[b]))[0] for i in range(3)]
                           for b in range(len(kk))])
    t_ref_nodes = time.perf_counter() - t0
    assert np.array_equal(ours_all[pick], ref_status == 0), "S disagrees with the reference"
    ours = np.stack([track_after_lock(track, X, i, nodes, kk)[0] for i in range(3)], axis=1)
    assert np.array_equal(ours, ref_status), "post-lock search disagrees with the reference"
    total_nodes = plan.settings["scored_samples"]
    t_ref_plan = t_ref_nodes / len(kk) * total_nodes

    print(f"planar 3R, K = {path.size} waypoints, {args.samples} samples per waypoint "
          f"({2 * args.samples} with both branches), max step {args.max_step:g} deg")
    print(f"  evaluate: {t_eval:.3f} s (numpy route {t_np:.2f} s); reference "
          f"{t_ref_eval:.1f} s -> {t_ref_eval / t_eval:.0f}x (same S_i(k) on all "
          f"{3 * (path.size - 1)} locks); P = {ev.probability:.4f}")
    print(f"  plan:     {t_plan:.2f} s (best of 3: "
          f"{', '.join(f'{t:.2f}' for t in plan_times)} s) over {total_nodes} samples x 3 "
          f"joints; reference "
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


# --- spatial arms (task-spatial): the Panda, position task ---------------------------------

PANDA_HOME = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.78])


def panda_seam(chain, K: int, total: int = 100) -> np.ndarray:
    """The first K of ``total`` positions along a curved seam (about 1.1 m) from the
    Panda's tool point at PANDA_HOME: the spacing stays that of ``total`` waypoints."""
    s = np.linspace(0.0, 1.0, total)[:K]
    x0 = chain.forward_kinematics(PANDA_HOME)[:3, 3]
    return x0 + np.stack([0.3 * s, 0.2 * np.sin(2 * np.pi * s), -0.1 * s], axis=1)


def spatial_main(growth: bool, K: int = 100, samples: int = 32) -> None:
    """Panda, position task, K waypoints: evaluate a trajectory and plan one (issue 22:
    evaluate < 10 s, plan < 2 min on 2 cores). Checked first: lower <= upper bound, every
    recovery verified by the chain's FK (verify_recovery), the plan >= the trajectory it
    was given. The peer is the same search run lock by lock (batch of one), timed on a
    seeded subset of locks and extrapolated; its decisions must agree."""
    from ftdesign.arm import arm_from_chain
    from ftdesign.completion.spatial import (
        search_recoveries,
        targets_from_path,
        verify_recovery,
    )
    from ftdesign.completion.spatial_plan import (
        check_spatial_tracking,
        evaluate_spatial,
        plan_spatial,
        self_motion_samples,
    )
    from ftdesign.interop import load_urdf
    from ftdesign.interop.examples import example_urdf

    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    arm = arm_from_chain(chain, task="position")

    def track_of(S):
        return check_spatial_tracking(chain, task="position",
                                      physical_limits=arm.physical_limits,
                                      artificial_limits=arm.limits_A,
                                      max_step=np.radians(10.0), samples=S)

    def setup(K, S):
        X = panda_seam(chain, K)
        return X, check_path(X, dim=3), targets_from_path(X, full=False), track_of(S)

    # warm the compiled kernels
    Xw, pw, tw, trw = setup(6, 2)
    plan_spatial(trw, pw, arm.weights)

    X, path, targets, track = setup(K, samples)
    given = self_motion_samples(replace(track, samples=1), targets)[0][:, 0]
    t_eval, ev = best_of(lambda: evaluate_spatial(track, path, given, arm.weights), 2)
    assert ev.probability <= ev.probability_upper + 1e-12
    assert np.all(ev.recoverable <= ev.recoverable_upper)
    for (i, k), rec in ev.recoveries.items():
        assert verify_recovery(track, targets, ev.trajectory[k], i, k, rec) == -1
    t_plan, plan = best_of(lambda: plan_spatial(track, path, arm.weights, extra=given), 1)
    assert plan.probability >= ev.probability - 1e-12
    assert abs(plan.probability - plan.settings["plan_value"]) < 1e-9

    # the peer: one lock at a time, on a seeded subset
    rng = np.random.default_rng(0)
    picks = rng.choice((K - 1) * 7, 40, replace=False)
    t0 = time.perf_counter()
    single = [search_recoveries(track, targets, ev.trajectory[b % (K - 1)][None], [b // (K - 1)],
                                [b % (K - 1)], keep=False, diagnose=False)[0][0] for b in picks]
    t_single = (time.perf_counter() - t0) / len(picks) * 7 * (K - 1)
    S_sub = ev.recoverable[picks % (K - 1), picks // (K - 1)]
    agree = np.mean((np.array(single) == 0) == S_sub)
    print(f"Panda, position task, K = {K} waypoints, max step 10 deg")
    print(f"  evaluate: {t_eval:.2f} s for {7 * (K - 1)} locks; lock by lock "
          f"{t_single:.1f} s (extrapolated from {len(picks)}, {100 * agree:.0f}% same S) -> "
          f"{t_single / t_eval:.1f}x; P in [{ev.probability:.4f}, {ev.probability_upper:.4f}],"
          f" {len(ev.recoveries)} recoveries verified")
    print(f"  plan:     {t_plan:.1f} s with {samples} samples per waypoint; planned P in "
          f"[{plan.probability:.4f}, {plan.probability_upper:.4f}] (given trajectory "
          f"{ev.probability:.4f})")
    if growth:
        print("cost growth (compiled route):")
        print("  K     samples  evaluate (s)  plan (s)  planned P")
        for K2, S2 in ((25, 32), (50, 32), (100, 32), (100, 8), (100, 16)):
            X2, p2, t2, tr2 = setup(K2, S2)
            q2 = self_motion_samples(replace(tr2, samples=1), t2)[0][:, 0]
            te, _ = best_of(lambda tr2=tr2, p2=p2, q2=q2: evaluate_spatial(tr2, p2, q2,
                                                                           arm.weights), 1)
            tp, r = best_of(lambda tr2=tr2, p2=p2: plan_spatial(tr2, p2, arm.weights), 1)
            print(f"  {K2:<5d} {S2:<8d} {te:12.2f}  {tp:8.1f}  {r.probability:.4f}")
    print(f"(machine load: {' '.join(f'{v:.1f}' for v in _load())})")


def spatial_place_main(K: int = 30) -> None:
    """The spatial placement search with its defaults (4 starts, 24 coarse plans of 8
    samples, 32 samples at full resolution) on the seam of docs/task.md: the Panda's tool
    point at q = (0, -0.3, 0, -2.2, 0, 2.0, 0.78) moved by (0.3, 0.1, -0.1) m over K
    waypoints. Checked first: the placed path keeps its shape, the planned trajectory
    reaches it, P_lower is at least the plan at the given placement (the baseline, planned
    again here with the same seed), and a second run gives the same placement."""
    from ftdesign.arm import arm_from_chain
    from ftdesign.completion import task_completion
    from ftdesign.interop import load_urdf
    from ftdesign.interop.examples import example_urdf

    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    arm = arm_from_chain(chain, task="position")
    q0 = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.78])
    X = chain.forward_kinematics(q0)[:3, 3] + np.linspace(0.0, 1.0, K)[:, None] * [0.3, 0.1,
                                                                                 -0.1]
    path = check_path(X, dim=3)
    kw = {"max_step": np.radians(10.0)}
    task_completion(arm, check_path(X[:6], dim=3), samples=2, **kw)  # warm the kernels
    t_plan, plan = best_of(lambda: task_completion(arm, path, **kw), 1)
    t_place, placed = best_of(lambda: task_completion(arm, path, place=True, **kw), 1)
    again = task_completion(arm, path, place=True, **kw)
    pl = placed.placement
    assert pl.baseline == plan.probability and placed.probability >= plan.probability
    np.testing.assert_array_equal(again.placement.centre, pl.centre)
    W = placed.path.waypoints
    np.testing.assert_allclose(np.linalg.norm(W[:, None] - W[None], axis=-1),
                               np.linalg.norm(X[:, None] - X[None], axis=-1), atol=1e-12)
    assert np.abs(chain.forward_kinematics(placed.trajectory)[:, :3, 3] - W).max() <= 1e-6
    print(f"Panda, position task, K = {K} waypoints, max step 10 deg, 32 samples")
    print(f"  plan at the given placement: {t_plan:.1f} s, P in [{plan.probability:.4f}, "
          f"{plan.probability_upper:.4f}]")
    print(f"  placement search: {t_place:.1f} s ({len(pl.starts)} starts, {pl.evaluations} "
          f"coarse plans of {pl.budget} at {pl.coarse_samples} samples, seed {pl.seed}): "
          f"P_lower {pl.baseline:.4f} -> {pl.probability:.4f}, centroid to "
          f"({', '.join(f'{v:.4f}' for v in pl.centre)}), yaw "
          f"{np.degrees(pl.rotation):.1f} deg")
    print(f"(machine load: {' '.join(f'{v:.1f}' for v in _load())})")


def _load() -> tuple[float, ...]:
    try:
        import os

        return os.getloadavg()
    except OSError:  # pragma: no cover
        return (math.nan,)


if __name__ == "__main__":
    main()
