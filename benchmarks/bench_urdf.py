"""Benchmark: fault tolerance of a 7-DOF URDF arm over sampled configurations.

For N configurations of example-robot-data's Franka Panda (URDF, end-effector frame
``panda_hand_tcp``), ``ftdesign.analysis.analyze_configurations`` computes the task Jacobians and
poses, the post-failure sigma_min of every failure set, the fault tolerance F of eq. (3),
the worst case and the optimal bound. It is timed on two backends in the same run:

- ``numba`` (the ``fast`` extra, the default when installed): batched compiled kinematics
  from the pinocchio model's joint placements and the compiled post-failure kernels;
- ``numpy`` (``ftdesign._compiled.use_backend("numpy")``, the route without numba):
  pinocchio's per-configuration Jacobians and the batched numpy measures.

Both are checked against a straightforward reference on the first ``--check``
configurations: a per-configuration loop of pinocchio ``computeFrameJacobian`` (unreduced
model, LOCAL_WORLD_ALIGNED) and ``numpy.linalg.svd`` of every reduced Jacobian; and against
each other on all N (``|a - b| <= 1e-10 |b| + 8 n eps sigma_1``, 1e-10 relative plus the
SVD's own rounding; for the numpy route, whose Gram eigenvalues just above its refinement
threshold are accurate to about ``1e-13 sigma_1``, ``1e-12 sigma_1``).

The numba route runs its large loops on numba's threads (all of them by default); it is
timed a second time on one thread (``numba.set_num_threads(1)``: the serial kernels) and
both runs must agree to the last bit. The wall time and the CPU time of the process are
both printed: on a machine shared with other jobs the CPU time is the better estimate of
the idle-machine speed (it counts every thread, of numba and of the numpy route's BLAS).

Run: ``python benchmarks/bench_urdf.py [--n 100000] [--task full|position] [--failures 1|2]``.
"""

from __future__ import annotations

import argparse
import itertools
import time

import numba
import numpy as np
import pinocchio as pin

from ftdesign._compiled import use_backend
from ftdesign.analysis import analyze_configurations, sample_configurations
from ftdesign.interop import load_urdf
from ftdesign.interop.examples import example_urdf

EPS = np.finfo(float).eps

#: The numpy route's Gram eigenvalues just above the refinement threshold (sigma^2 = 1e-6
#: sigma_1^2) carry an error of a few eps sigma_1^2 / sigma: about 1e-13 sigma_1.
NUMPY_ATOL = 1e-12


def reference_loop(path: str, q7: np.ndarray, rows: slice, k: int) -> np.ndarray:
    """Per configuration: pinocchio Jacobian, then one SVD per reduced Jacobian."""
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    fid = model.getFrameId("panda_hand_tcp")
    ref = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    sets = list(itertools.combinations(range(7), k))
    out = np.empty((len(q7), len(sets)))
    fingers = np.zeros(model.nq - 7)
    for b, q in enumerate(q7):
        J = pin.computeFrameJacobian(model, data, np.concatenate([q, fingers]), fid, ref)
        J = J[rows, :7]
        out[b] = [np.linalg.svd(np.delete(J, S, axis=1), compute_uv=False)[-1] for S in sets]
    return out


def assert_agree(a: np.ndarray, b: np.ndarray, sigma_1: np.ndarray, what: str,
                 atol: float = 8 * 7 * EPS) -> float:
    """``|a - b| <= 1e-10 |b| + atol sigma_1``; returns the largest ``|a - b| / sigma_1``."""
    tol = 1e-10 * np.abs(b) + atol * sigma_1.reshape((-1,) + (1,) * (b.ndim - 1))
    diff = np.abs(a - b)
    assert np.all(diff <= tol), f"{what}: worst excess {(diff - tol).max():.3g}"
    return float(np.max(diff / sigma_1.reshape((-1,) + (1,) * (b.ndim - 1))))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="number of configurations")
    ap.add_argument("--check", type=int, default=5_000,
                    help="configurations checked against the per-configuration reference")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--task", choices=["full", "position"], default="full")
    ap.add_argument("--failures", type=int, default=1, choices=[1, 2])
    args = ap.parse_args()
    path = str(example_urdf("panda"))
    chain = load_urdf(path, "panda_hand_tcp")
    q = sample_configurations(chain, args.n, args.seed)
    p = np.array([0.05, 0.1, 0.02, 0.2, 0.08, 0.03, 0.12])
    rows = slice(0, 6) if args.task == "full" else slice(0, 3)
    k = args.failures

    t = time.perf_counter()
    # loads the kernels (the threaded ones too) and touches the memory of all N once, so
    # that the two timed numba runs below start alike
    analyze_configurations(chain, q, task=args.task, probabilities=p, failures=k)
    t_load = time.perf_counter() - t

    t, c0 = time.perf_counter(), time.process_time()
    fast = analyze_configurations(chain, q, task=args.task, probabilities=p, failures=k)
    t_fast, c_fast = time.perf_counter() - t, time.process_time() - c0

    threads = numba.get_num_threads()
    numba.set_num_threads(1)  # the serial kernels (ftdesign._compiled._threads)
    try:
        t, c0 = time.perf_counter(), time.process_time()
        one = analyze_configurations(chain, q, task=args.task, probabilities=p, failures=k)
        t_one, c_one = time.perf_counter() - t, time.process_time() - c0
    finally:
        numba.set_num_threads(threads)
    for name in ("post_failure_sigma_min", "singular_values", "fault_tolerance", "poses",
                 "bound"):
        np.testing.assert_array_equal(getattr(one, name), getattr(fast, name),
                                      err_msg=f"{name}: one thread vs {threads}")

    with use_backend("numpy"):
        t, c0 = time.perf_counter(), time.process_time()
        slow = analyze_configurations(chain, q, task=args.task, probabilities=p, failures=k)
        t_slow, c_slow = time.perf_counter() - t, time.process_time() - c0

    c = min(args.check, args.n)
    t = time.perf_counter()
    ref = reference_loop(path, q[:c], rows, k)
    t_ref = (time.perf_counter() - t) * args.n / c

    s1 = slow.analysis.singular_values[:, 0]
    worst = {}
    for name, a, atol in (("numba", fast, 8 * 7 * EPS), ("numpy", slow, NUMPY_ATOL)):
        worst[name] = assert_agree(a.analysis.post_failure_sigma_min[:c], ref, s1[:c],
                                   f"{name} sigma_min vs reference", atol)
        w = a.analysis.set_weights
        np.testing.assert_allclose(a.analysis.fault_tolerance[:c], ref @ w, rtol=1e-10,
                                   atol=1e-13 * s1[:c].max())
        np.testing.assert_allclose(a.analysis.worst_case[:c], ref.min(axis=1), rtol=1e-10,
                                   atol=1e-13 * s1[:c].max())
    between = assert_agree(fast.analysis.post_failure_sigma_min, slow.analysis.post_failure_sigma_min, s1,
                           "numba vs numpy sigma_min", NUMPY_ATOL)
    assert_agree(fast.analysis.singular_values, slow.analysis.singular_values, s1, "numba vs numpy sigma")
    assert_agree(fast.analysis.fault_tolerance, slow.analysis.fault_tolerance, s1, "numba vs numpy F",
                 NUMPY_ATOL)
    np.testing.assert_allclose(fast.poses, slow.poses, rtol=0, atol=1e-12)
    bound = np.isfinite(slow.analysis.bound)
    np.testing.assert_array_equal(np.isfinite(fast.analysis.bound), bound)
    if bound.any():  # single failures only
        assert_agree(fast.analysis.bound[bound], slow.analysis.bound[bound], s1[bound], "numba vs numpy bound")

    print(f"Panda URDF (7 joints), task {args.task}, {args.n} configurations, "
          f"{len(fast.analysis.failure_sets)} failure sets of {k} joint(s) each")
    print(f"  reference: loop of pinocchio Jacobian + numpy SVDs (timed on {c}, scaled): "
          f"{t_ref:8.3f} s  {args.n / t_ref:9.0f} configurations/s")
    print(f"  analyze_configurations, backend numpy (pinocchio loop, numpy measures)        : "
          f"{t_slow:8.3f} s  {args.n / t_slow:9.0f} configurations/s  ({t_ref / t_slow:5.1f}x reference)")
    print(f"  analyze_configurations, backend numba (compiled kinematics and measures)      : "
          f"{t_fast:8.3f} s  {args.n / t_fast:9.0f} configurations/s  ({t_ref / t_fast:5.1f}x reference, "
          f"{t_slow / t_fast:4.1f}x backend numpy)")
    print(f"  analyze_configurations, backend numba on one thread (same values, to the bit)   : "
          f"{t_one:8.3f} s  {args.n / t_one:9.0f} configurations/s  ({threads} threads: "
          f"{t_one / t_fast:4.2f}x faster)")
    print(f"    (first call, loading the kernels and touching the memory: {t_load:.3f} s)")
    print(f"  CPU time of this process (all threads): numba {c_fast:.3f} s = "
          f"{args.n / c_fast:.0f} configurations per CPU-second ({threads} threads), one thread "
          f"{c_one:.3f} s = {args.n / c_one:.0f}, numpy {c_slow:.3f} s = "
          f"{args.n / c_slow:.0f}; ratio numpy / numba {c_slow / c_fast:.1f}x")
    print(f"  max |difference| / sigma_1: numba vs reference {worst['numba']:.1e}, numpy vs "
          f"reference {worst['numpy']:.1e}, numba vs numpy {between:.1e}")


if __name__ == "__main__":
    main()
