"""Benchmark: batched post-failure sigma_min against a loop of numpy.linalg.svd.

For N random 6x7 Jacobians, computes the smallest singular value after each of the 7
single-joint failures three ways and checks that they agree:

- reference: a Python loop of ``numpy.linalg.svd`` over every reduced Jacobian (7 N calls);
- batched SVD: one ``numpy.linalg.svd`` call on the stack of all reduced Jacobians;
- ftdesign: ``ftdesign.post_failure_sigma_min`` (Gram eigenvalues, SVD refinement of small
  values, chunked for bounded memory).

Run: ``python benchmarks/bench_measures.py [--n 100000] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import ftdesign as ft


def reference_loop(Js: np.ndarray) -> np.ndarray:
    N, m, n = Js.shape
    out = np.empty((N, n))
    for b in range(N):
        for f in range(n):
            out[b, f] = np.linalg.svd(np.delete(Js[b], f, axis=1), compute_uv=False)[-1]
    return out


def batched_svd(Js: np.ndarray) -> np.ndarray:
    n = Js.shape[-1]
    keep = np.array([[c for c in range(n) if c != f] for f in range(n)])
    reduced = Js[:, :, keep]  # (N, m, n, n-1)
    reduced = np.moveaxis(reduced, 2, 1)  # (N, n, m, n-1)
    return np.linalg.svd(reduced, compute_uv=False)[..., -1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="number of random 6x7 Jacobians")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    Js = np.random.default_rng(args.seed).standard_normal((args.n, 6, 7))

    t = time.perf_counter()
    ours = ft.post_failure_sigma_min(Js)
    t_ours = time.perf_counter() - t

    t = time.perf_counter()
    bsvd = batched_svd(Js)
    t_bsvd = time.perf_counter() - t

    t = time.perf_counter()
    ref = reference_loop(Js)
    t_ref = time.perf_counter() - t

    err = float(np.max(np.abs(ours - ref)))
    err_b = float(np.max(np.abs(bsvd - ref)))
    assert err < 1e-10, f"ftdesign disagrees with the SVD loop by {err:.3g}"
    assert err_b < 1e-10, f"batched SVD disagrees with the SVD loop by {err_b:.3g}"
    print(f"{args.n} random 6x7 Jacobians, 7 single failures each ({7 * args.n} reduced Jacobians)")
    print(f"  reference loop of numpy.linalg.svd : {t_ref:8.3f} s")
    print(f"  one batched numpy.linalg.svd call  : {t_bsvd:8.3f} s   ({t_ref / t_bsvd:6.1f}x faster than the loop)")
    print(f"  ftdesign.post_failure_sigma_min    : {t_ours:8.3f} s   ({t_ref / t_ours:6.1f}x faster than the loop, "
          f"{t_bsvd / t_ours:4.1f}x faster than batched SVD)")
    print(f"  max |difference| vs loop: ftdesign {err:.2e}, batched SVD {err_b:.2e}")


if __name__ == "__main__":
    main()
