"""Benchmark: the Section IV sweep at the paper's resolution against the straightforward way.

Runs the full sweep (1,326 designs at step 0.02, 5000 workspace points, manifold sampled at
1 degree, both elbow branches) through the default executor (local processes on all
cores), then the straightforward reference (explicit points, explicit manifold samples by
the last link's absolute angle, explicit Jacobians, batched numpy SVD) on a few designs in
the same run. Asserts that both agree on those designs within the sampling tolerance,
prints the timings, the extrapolated speed ratio and the peak memory.

Usage: ``python benchmarks/bench_sweep.py [--reference-designs 2] [--workers N]
[--numpy]``
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

from ftdesign.sweep import (
    SweepSpec,
    eq30_cases,
    evaluate_design,
    make_executor,
    run_sweep,
    workspace_points,
)

#: Per-component agreement of workspace maxima at 1 degree sampling (tests/
#: test_sweep_reference.py states 2e-3 at 2 degrees; the error shrinks with the spacing).
SAMPLING_ATOL = 2e-3


def reference_design(lengths, points, samples):
    """(c, K) component maxima the straightforward way; loops over the points."""
    lengths = np.asarray(lengths, float)
    l1, l2, l3 = lengths
    weights = eq30_cases(3).weights
    phi3 = np.arange(samples) * 2 * np.pi / samples
    out = np.full((len(weights), len(points)), -np.inf)
    for k, p in enumerate(points):
        W = p - l3 * np.column_stack([np.cos(phi3), np.sin(phi3)])
        c2 = ((W ** 2).sum(1) - l1 * l1 - l2 * l2) / (2 * l1 * l2)
        ok = np.abs(c2) <= 1
        qs = []
        for sign in (1.0, -1.0):
            s2 = sign * np.sqrt(np.clip(1 - c2[ok] ** 2, 0, None))
            t2 = np.arctan2(s2, c2[ok])
            p1 = np.arctan2(W[ok, 1], W[ok, 0]) - np.arctan2(l2 * s2, l1 + l2 * c2[ok])
            qs.append(np.column_stack([p1, p1 + t2, phi3[ok]]))
        phi = np.concatenate(qs)
        if len(phi) == 0:
            continue
        links = lengths * np.stack([np.cos(phi), np.sin(phi)], -1).transpose(0, 2, 1)
        to_end = np.cumsum(links[:, :, ::-1], axis=2)[:, :, ::-1]  # (S, 2, 3)
        J = np.stack([-to_end[:, 1], to_end[:, 0]], axis=1)
        smin = np.stack([np.linalg.svd(np.delete(J, f, axis=-1), compute_uv=False)[:, -1]
                         for f in range(3)], -1)
        out[:, k] = (smin @ weights.T).max(axis=0)
    return out


def _cpu_seconds() -> float:
    """User + system CPU seconds of this process and its finished children."""
    total = 0.0
    for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN):
        use = resource.getrusage(who)
        total += use.ru_utime + use.ru_stime
    return total


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference-designs", type=int, default=2)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--numpy", action="store_true", help="also time the numpy backend")
    args = ap.parse_args()

    spec = SweepSpec(step=0.02, points=5000, manifold_samples=360)
    runs = [("numba" if spec.backend == "auto" else spec.backend, spec)]
    if args.numpy:
        runs.append(("numpy", SweepSpec(step=0.02, points=5000, manifold_samples=360,
                                        backend="numpy")))
    results = {}
    for name, s in runs:
        t0 = time.perf_counter()
        cpu0 = _cpu_seconds()
        with make_executor(args.workers) as ex:
            res = run_sweep(s, executor=ex)
        results[name] = (res, time.perf_counter() - t0)
        print(f"sweep ({name} kernel, backend {res.parameters['backend']}): {len(res)} designs "
              f"in {results[name][1]:.2f} s wall, {_cpu_seconds() - cpu0:.2f} s CPU "
              f"(all processes)")
    res, sweep_s = results[runs[0][0]]
    if args.numpy:
        other = results["numpy"][0]
        gap = max(np.nanmax(np.abs(res.arrays[k] - other.arrays[k]))
                  for k in ("same_objective", "any_components"))
        assert gap <= 1e-12, gap
        print(f"numba and numpy backends agree to {gap:.1e}")

    picks = [(0.3, 0.3, 0.4), (0.43, 0.29, 0.28), (0.2, 0.5, 0.3)][:args.reference_designs]
    t0 = time.perf_counter()
    gaps = []
    for lengths in picks:
        G = reference_design(lengths, workspace_points(lengths, 5000), 360)
        if np.allclose(np.round(np.asarray(lengths) / 0.02), np.asarray(lengths) / 0.02):
            i = res.find(lengths)
            ours_obj, ours_any = res.design(i).objective, res.design(i, "any").components
        else:  # off the grid: the engine evaluates the design directly
            out = evaluate_design(lengths, spec)
            ours_obj, ours_any = float(out["same_objective"]), out["any_components"]
        gap_obj = abs(G.sum(axis=0).max() - ours_obj)
        gap_comp = float(np.max(np.abs(G.max(axis=1) - ours_any)))
        gaps.append((lengths, gap_obj, gap_comp))
        assert gap_comp <= SAMPLING_ATOL and gap_obj <= 4 * SAMPLING_ATOL, (lengths, gaps[-1])
    ref_s = (time.perf_counter() - t0) / len(picks)
    for lengths, go, gc in gaps:
        print(f"reference vs sweep, l = {list(lengths)}: objective gap {go:.1e}, "
              f"component gap {gc:.1e}")
    print(f"reference: {ref_s:.2f} s per design -> {ref_s * len(res):.0f} s extrapolated to "
          f"{len(res)} designs")
    print(f"speed ratio (extrapolated reference / sweep): {ref_s * len(res) / sweep_s:.0f}x")
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"peak memory: this process {own:.0f} MB, largest worker process {kids:.0f} MB")


if __name__ == "__main__":
    main()
