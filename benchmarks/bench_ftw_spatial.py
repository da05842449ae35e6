"""Benchmark: the spatial failure-tolerant workspace of a 7R arm (Panda, position task).

Franka Panda from example-robot-data (URDF, end-effector frame ``panda_hand_tcp``, the
end-effector point as the task), every joint failing alone, A = C unless ``--fraction``
shrinks A to that fraction of each physical range about its middle.

1. *Check on a coarse grid.* ``spatial_workspace`` against ``spatial_reference`` (inverse
   kinematics at every voxel centre and lock angle, no forward-kinematics marking) on the
   same grid and lock angles. Every volume must agree within the fast path's stated
   ``volume_error_bound``, and the voxels where W(A) or a W(A) ∩ T_i differ must number
   no more than the stated error in voxels of that set; then both times, their ratio, and
   the reference time extrapolated to the fine grid (it grows with the number of voxels).
2. *Forward kinematics.* ``compare_routes`` of ``benchmarks/bench_fk.py`` on
   ``--fk-configs`` configurations (default 10^6): the chain's own batched
   ``forward_kinematics`` (full poses, threaded compiled kernel when numba is installed)
   and the screw form the sampler uses (positions and proximal motions), each against
   the route it replaced, checked first, timed after a warm-up call.
3. *The fine grid.* ``spatial_workspace`` on a ``--resolution``^3 grid (default 64) with
   ``--workers`` local processes (default 2); the target is under 2 minutes on 2 cores.

Run: ``python benchmarks/bench_ftw_spatial.py [--resolution 64] [--lock-samples 17]
[--coarse 12] [--coarse-lock-samples 9] [--workers 2] [--fraction 1.0] [--skip-check]
[--fk-configs 1000000]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from bench_fk import compare_routes  # the script's own directory is on sys.path

from ftdesign.ftw.spatial import spatial_reference, spatial_workspace
from ftdesign.interop import load_urdf
from ftdesign.interop.examples import example_urdf

#: Target of issue 13 for the fine grid, seconds (2 cores).
TARGET_S = 120.0


def _limits(chain, fraction: float) -> np.ndarray:
    C = np.stack([chain.lower, chain.upper], axis=1)
    mid, half = C.mean(axis=1), (C[:, 1] - C[:, 0]) / 2 * fraction
    return np.stack([mid - half, mid + half], axis=1)


def _volumes(r) -> str:
    t = ", ".join(f"{v:.4f}" for v in r.tolerant_measure)
    return (f"|W(A)| = {r.pre_failure_measure:.4f} m^3, |W ∩ T_i| = [{t}] m^3, "
            f"|FTW| = {r.ftw_measure:.4f} m^3, R(A) = {r.expected_tolerant_measure:.4f} m^3")


def check_coarse(chain, A, resolution: int, lock_samples: int, workers: int,
                 fine_resolution: int, fine_lock_samples: int) -> None:
    t = time.perf_counter()
    fast = spatial_workspace(chain, artificial_limits=A, resolution=resolution,
                             lock_samples=lock_samples, workers=workers)
    t_fast = time.perf_counter() - t
    t = time.perf_counter()
    ref = spatial_reference(chain, artificial_limits=A, resolution=resolution,
                            lock_samples=lock_samples)
    t_ref = time.perf_counter() - t
    assert ref.grid == fast.grid, "the reference must use the fast path's grid"
    bound = fast.budget.volume_error_bound
    diffs = [abs(fast.pre_failure_measure - ref.pre_failure_measure),
             abs(fast.ftw_measure - ref.ftw_measure)]
    diffs += [abs(a - b) for a, b in zip(fast.tolerant_measure, ref.tolerant_measure, strict=True)]
    assert max(diffs) <= bound, (
        f"fast path and reference differ by {max(diffs):.4g} m^3, above the stated bound "
        f"{bound:.4g} m^3")
    mism = [int((fast.pre_failure ^ ref.pre_failure).sum())]
    mism += [int((fast.tolerant[i] & fast.pre_failure ^ ref.tolerant[i] & ref.pre_failure).sum())
             for i in range(fast.n)]
    allowed = [fast.budget.error_bound_voxels.pre_failure]
    allowed += list(fast.budget.error_bound_voxels.tolerant)
    assert all(m <= a for m, a in zip(mism, allowed, strict=True)), (
        f"mismatched voxels {mism} exceed the stated error in voxels {allowed}")
    n_cells = fast.grid.n_cells
    print(f"coarse check: {'x'.join(map(str, fast.grid.shape))} voxels, "
          f"{lock_samples} lock angles per joint")
    print(f"  fast     : {_volumes(fast)}")
    print(f"  reference: {_volumes(ref)}")
    print(f"  largest volume difference {max(diffs):.4f} m^3 <= stated bound {bound:.4f} m^3")
    print(f"  mismatched voxels of W, W ∩ T_1 .. W ∩ T_{fast.n}: {mism} (of {n_cells}); "
          f"stated error in voxels {allowed}")
    print(f"  time: reference {t_ref:.1f} s, fast {t_fast:.2f} s ({workers} workers): "
          f"{t_ref / t_fast:.1f}x")
    scale = (fine_resolution / resolution) ** 3 * fine_lock_samples / lock_samples
    print(f"  reference extrapolated to {fine_resolution}^3 and {fine_lock_samples} lock "
          f"angles: about {t_ref * scale / 60:.0f} min (voxels x lock angles)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=int, default=64)
    ap.add_argument("--lock-samples", type=int, default=17)
    ap.add_argument("--coarse", type=int, default=12)
    ap.add_argument("--coarse-lock-samples", type=int, default=9)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--fraction", type=float, default=1.0,
                    help="A as this fraction of each physical range (1: A = C)")
    ap.add_argument("--skip-check", action="store_true", help="skip the coarse reference check")
    ap.add_argument("--fk-configs", type=int, default=10**6,
                    help="configurations of the forward-kinematics comparison")
    args = ap.parse_args()
    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    A = _limits(chain, args.fraction)
    print(f"Panda (7 joints), position task, A = {args.fraction:g} x C about each middle")
    if not args.skip_check:
        check_coarse(chain, A, args.coarse, args.coarse_lock_samples, args.workers,
                     args.resolution, args.lock_samples)
    compare_routes(chain, args.fk_configs)
    t = time.perf_counter()
    r = spatial_workspace(chain, artificial_limits=A, resolution=args.resolution,
                          lock_samples=args.lock_samples, workers=args.workers)
    wall = time.perf_counter() - t
    e = r.details()
    print(f"fine grid: {'x'.join(map(str, r.grid.shape))} voxels "
          f"(edge {1000 * r.grid.cell_size:.1f} mm), {args.lock_samples} lock angles per "
          f"joint, {args.workers} workers")
    print(f"  {_volumes(r)}, R / |W| = {r.expected_fraction:.3f}")
    print(f"  error estimate {r.error_estimate:.4f} m^3 (grid {e['grid_error']:.4f}, lock "
          f"sampling {e['lock_sampling_error']:.4f}); bound {e['volume_error_bound']:.4f} m^3;"
          f" idle joints {e['idle_joints']}")
    fk_rate = e["forward_kinematics_points"] / e["timings"]["forward_kinematics_s"] / 1e6
    print(f"  {e['forward_kinematics_points'] / 1e6:.0f} M points marked ({fk_rate:.1f} M/s "
          f"with {args.workers} workers, products of motions and distal clouds), "
          f"{e['ik_problems']} IK problems ({e['ik_pairs']} uncertain pairs)")
    tm = e["timings"]
    print(f"  time {wall:.1f} s wall (forward kinematics {tm['forward_kinematics_s']:.1f} s, "
          f"inverse kinematics {tm['inverse_kinematics_s']:.1f} s); target {TARGET_S:.0f} s: "
          f"{'met' if wall <= TARGET_S else 'NOT met'}")


if __name__ == "__main__":
    main()
