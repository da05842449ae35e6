"""Benchmark: the planar 3R failure-tolerant workspace and the optimization of its limits.

1. FTW and R of a planar 3R on a 512 x 512 grid with 720 lock angles per joint (target
   under 2 s), two routes:
   - ``auto``: exact wherever the geometry allows (for unlimited C, every set);
   - ``sampled``: every T_i(A) from the 720 lock angles, each W_i(lambda) exact.
   Both are first checked, on a small grid, against the straightforward reference of
   :mod:`ftdesign.ftw.reference` (per point, per lock angle, an inverse-kinematics check)
   with the same lock angles; the reference is then timed on that grid and its time per
   point extrapolated to 512 x 512 for the speed ratio.
   The same arm with joints 2-3 physically limited (T_2, T_3 then sample lock angles along
   one dimension only), and with joint 1 limited too (which forces per-point lock-angle
   sampling of T_2 and T_3 in both routes).
2. ``optimize_limits`` of R(A) for an equal-probability planar 3R (target under 60 s); its
   best A is re-evaluated by the reference on a small grid, which must agree, and must beat
   A = C (full turns, whose FTW has no area).

Run: ``python benchmarks/bench_ftw_planar.py [--resolution 512] [--lock-samples 720]
[--check-resolution 48] [--backend auto]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ftdesign.ftw import LimitSearch
from ftdesign.ftw.planar import optimize_planar_limits, planar_ftw, reference_ftw

LINKS = [0.4, 0.35, 0.25]
A = np.radians([[-30.0, 30.0], [-110.0, 100.0], [-120.0, 115.0]])
C_DISTAL = np.radians([[-180.0, 180.0], [-170.0, 170.0], [-170.0, 170.0]])
C_LIMITED = np.radians([[-150.0, 150.0], [-170.0, 170.0], [-170.0, 170.0]])


def timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t0


def check(fast, ref, label: str) -> None:
    """The fast masks against the reference's: W exact vs an inner estimate, T_i alike."""
    dw = int((fast.pre_failure != ref.pre_failure).sum())
    dt = int((fast.tolerant != ref.tolerant).sum())
    cells = fast.pre_failure.size
    print(f"  check {label}: {dw} W and {dt} T_i cells of {cells} differ from the reference; "
          f"|FTW| {fast.ftw_measure:.5f} vs {ref.ftw_measure:.5f}, "
          f"R {fast.expected_tolerant_measure:.5f} vs {ref.expected_tolerant_measure:.5f}")
    assert not np.any(ref.pre_failure & ~fast.pre_failure), "reference W outside the exact W"
    assert dw <= 3 and dt <= 6, f"{label}: fast path disagrees with the reference"


def bench_grid(args, C, name: str, methods=("auto", "sampled")) -> None:
    print(f"\n== {name}: FTW and R, {args.resolution}^2 grid, {args.lock_samples} lock angles")
    small = args.check_resolution
    ref, t_ref = timed(reference_ftw, LINKS, physical_limits=C, artificial_limits=A,
                       resolution=small,
                       lock_samples=args.lock_samples, samples=args.lock_samples)
    per_point = t_ref / small**2
    t_ref_big = per_point * args.resolution**2
    print(f"  reference on {small}^2: {t_ref:.2f} s ({1e3 * per_point:.2f} ms per point), "
          f"extrapolated to {args.resolution}^2: {t_ref_big:.0f} s")
    for method in methods:
        kw = dict(lock_samples=args.lock_samples, lock_method=method, backend=args.backend,
                  physical_limits=C, artificial_limits=A)
        fast_small = planar_ftw(LINKS, resolution=small, **kw)
        check(fast_small, ref, f"{method} on {small}^2")
        planar_ftw(LINKS, resolution=64, **kw)  # compile / warm the caches
        r, t = timed(planar_ftw, LINKS, resolution=args.resolution, **kw)
        verdict = "meets" if t < 2.0 else "misses"
        print(f"  {method:7s}: {t:.2f} s ({verdict} the 2 s target), |FTW| = {r.ftw_measure:.5f}, "
              f"R = {r.expected_tolerant_measure:.5f} +- {r.error_estimate:.1e} "
              f"({r.estimate_direction}); speed ratio vs reference {t_ref_big / t:.0f}x")


def bench_optimize(args) -> None:
    print("\n== optimize_limits, objective R(A), equal probabilities, planar 3R")
    opt, t = timed(optimize_planar_limits, LINKS, objective="expected",
                   search=LimitSearch(resolution=128, seed=0), backend=args.backend)
    verdict = "meets" if t < 60.0 else "misses"
    print(f"  {t:.1f} s ({verdict} the 60 s target), {opt.evaluations} evaluations, best R = "
          f"{opt.value:.5f}, spread {opt.spread()}")
    print(f"  A = {np.degrees(opt.artificial_limits).round(1).tolist()} deg")
    small = args.check_resolution
    fast = planar_ftw(LINKS, artificial_limits=opt.artificial_limits, resolution=small,
                      lock_samples=args.lock_samples, backend=args.backend)
    ref, t_ref = timed(reference_ftw, LINKS, artificial_limits=opt.artificial_limits,
                       resolution=small,
                       lock_samples=args.lock_samples, samples=args.lock_samples)
    check(fast, ref, f"optimum on {small}^2")
    full = planar_ftw(LINKS, resolution=128)
    assert opt.value > full.expected_tolerant_measure, "the optimum does not beat A = C"
    assert full.ftw_measure == 0.0
    per_eval = t_ref * (opt.settings["search_resolution"] / small) ** 2
    print(f"  A = C gives R = {full.expected_tolerant_measure:.5f} (FTW 0); one reference "
          f"evaluation at the search grid would take about {per_eval:.1f} s, so the "
          f"{opt.evaluations} evaluations {opt.evaluations * per_eval / 3600:.1f} h "
          f"(speed ratio about {opt.evaluations * per_eval / t:.0f}x)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=int, default=512)
    ap.add_argument("--lock-samples", type=int, default=720)
    ap.add_argument("--check-resolution", type=int, default=48)
    ap.add_argument("--backend", default="auto", choices=["auto", "numba", "numpy"])
    ap.add_argument("--skip-optimize", action="store_true")
    args = ap.parse_args()
    bench_grid(args, None, "C unlimited")
    bench_grid(args, C_DISTAL, "C limited on joints 2-3", methods=("auto",))
    bench_grid(args, C_LIMITED, "C limited (joint 1 too)", methods=("auto",))
    if not args.skip_optimize:
        bench_optimize(args)


if __name__ == "__main__":
    main()
