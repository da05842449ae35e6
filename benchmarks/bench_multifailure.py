"""Benchmark: time-to-solution of the multiple-failure design (Section III.D.2).

Two cases, both two simultaneous failures with the weighted objective:

- planar 4R with equal probabilities (Fig. 3(a)), whose optimum is known in closed form;
- a 6 x 9 isotropic Jacobian with unequal probabilities.

Each is solved two ways from the same random starts:

- reference: a straightforward approach, ``scipy.optimize.minimize(method="BFGS")`` with
  finite-difference gradients, one start at a time, on the smooth chart
  ``Q = [I 0] expm([[0, B], [-B^T, 0]])`` (every isotropic Jacobian up to a rotation of the
  task frame), evaluating the objective with ``ftdesign.measures`` (SVD route);
- ftdesign: :func:`ftdesign.multifailure.design_multiple_failures` (batched Riemannian BFGS
  on the Stiefel manifold with analytic gradients and soft-min continuation).

It asserts that ftdesign reaches the closed form of Fig. 3(a) to 1e-8 and that, in both
cases, ftdesign's best objective is at least the reference's best (minus 1e-9), then prints
timings, objectives and the speed ratio.

Run: ``python benchmarks/bench_multifailure.py [--starts 16] [--seed 0] [--ref-maxiter 300]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.linalg import expm
from scipy.optimize import minimize

from ftdesign.measures import failure_set_weights, post_failure_sigma_min
from ftdesign.multifailure import RM4R_WEIGHTED, design_multiple_failures, random_stiefel


def _chart(B: np.ndarray, m: int, n: int) -> np.ndarray:
    A = np.zeros((n, n))
    A[:m, m:] = B.reshape(m, n - m)
    A[m:, :m] = -A[:m, m:].T
    return expm(A)[:m]


def reference(m: int, p: np.ndarray, k: int, starts: int, seed: int,
              maxiter: int) -> np.ndarray:
    """Best objective of each start: scipy BFGS with finite differences, one by one."""
    n = p.size
    w = failure_set_weights(p, n, k)

    def negF(b):
        return -float(post_failure_sigma_min(_chart(b, m, n), k) @ w)

    rng = np.random.default_rng(seed)
    X0 = random_stiefel(n, m, starts, rng)  # random starting frames, moved to the chart
    out = np.empty(starts)
    for i in range(starts):
        # Start at the chart point nearest a Haar-random isotropic Jacobian: B from the
        # principal angles between span(X0[i]) and span([I 0]^T) (log map).
        b0 = _log_chart(X0[i], m, n)
        res = minimize(negF, b0, method="BFGS", options={"gtol": 1e-10, "maxiter": maxiter})
        out[i] = -res.fun
    return out


def _log_chart(X: np.ndarray, m: int, n: int) -> np.ndarray:
    """B with span(expm-chart(B)^T) = span(X): the Grassmann logarithm at [I 0]^T."""
    Y1, Y2 = X[:m], X[m:]
    U, s, Vt = np.linalg.svd(Y2 @ np.linalg.inv(Y1), full_matrices=False)
    theta = np.arctan(s)
    D = (U * theta) @ Vt  # (n - m) x m
    return D.T.ravel()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=16)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--ref-maxiter", type=int, default=300,
                    help="BFGS iterations per start of the reference")
    args = ap.parse_args()
    cases = [
        ("planar 4R, k = 2, equal p (Fig. 3(a))", 2, np.full(4, 0.25)),
        ("6 x 9, k = 2, p = linspace(0.05, 0.2, 9)", 6, np.linspace(0.05, 0.2, 9)),
    ]
    print(f"{args.starts} starts per case, seed {args.seed}; the machine may be shared.")
    for name, m, p in cases:
        t0 = time.perf_counter()
        ref = reference(m, p, 2, args.starts, args.seed, args.ref_maxiter)
        t_ref = time.perf_counter() - t0
        t0 = time.perf_counter()
        d = design_multiple_failures(m, p, failures=2, starts=args.starts, seed=args.seed)
        t_ft = time.perf_counter() - t0
        best_ref = float(ref.max())
        assert d.objective >= best_ref - 1e-9, (d.objective, best_ref)
        if m == 2:
            assert abs(d.objective - RM4R_WEIGHTED) <= 1e-8, d.objective
        reach_ft = int(np.sum(d.start_objectives >= d.objective - 1e-6))
        reach_ref = int(np.sum(ref >= d.objective - 1e-6))
        print(f"\n{name}", flush=True)
        print(f"  reference (scipy BFGS, finite differences): {t_ref:8.3f} s, best F = "
              f"{best_ref:.10f}, starts within 1e-6 of ftdesign's best: {reach_ref}/"
              f"{args.starts}")
        print(f"  ftdesign design_multiple_failures:          {t_ft:8.3f} s, best F = "
              f"{d.objective:.10f}, starts within 1e-6 of its best: {reach_ft}/"
              f"{args.starts}")
        print(f"  speed ratio reference / ftdesign: {t_ref / t_ft:.1f}x;  ftdesign best - "
              f"reference best = {d.objective - best_ref:.3g}", flush=True)


if __name__ == "__main__":
    main()
