"""Benchmark: batched forward kinematics of the Panda (7R), compiled threaded routes against
the routes they replace.

Franka Panda from example-robot-data (URDF, end-effector frame ``panda_hand_tcp``),
``--configs`` configurations (default 10^6) uniform inside the joint limits, seed 0.

Routes, each timed ``--repeat`` times after a warm-up call (best and median):

- *URDF chain, poses.* ``chain.forward_kinematics(q)``, now the threaded pass with the
  joint axes turned to ``z`` (:func:`ftdesign._compiled.kinematics.serial_poses`), against
  the route it replaces, the one-thread compiled pass of
  :func:`ftdesign._compiled.kinematics.serial_kinematics` (which still gives the
  Jacobians); also positions alone.
- *Screw form* (the failure-tolerant workspace sampler, :mod:`ftdesign.ftw.spatial`):
  ``ScrewChain.positions`` and ``ScrewChain.motions`` (the proximal rigid motions of the
  first four joints), compiled and threaded (:mod:`ftdesign._compiled.screw`), against
  their numpy route (``use_backend("numpy")``).

Before any timing every route is checked: the URDF routes against pinocchio itself, one
configuration per call, on the first ``--check`` configurations, and every route against
its reference on all configurations, to ``1e-12`` relative (the chain's size). The new
routes are also timed on one numba thread (per-core cost). The load average is printed
before and after: on a shared machine the timings move with it.

Run: ``python benchmarks/bench_fk.py [--configs 1000000] [--repeat 5] [--check 2000]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable

import numba
import numpy as np

from ftdesign._compiled import use_backend
from ftdesign._compiled.kinematics import serial_kinematics, serial_poses
from ftdesign.ftw.spatial._kinematics import screw_chain
from ftdesign.interop import load_urdf
from ftdesign.interop.examples import example_urdf

#: Target of issue 15: configurations per second on 2 cores.
TARGET_PER_S = 5e6

#: Agreement required of every route with its reference, relative to the chain's size.
RTOL = 1e-12

#: Proximal joints of the timed rigid motions.
PROXIMAL = 4


def timed(fn: Callable[[], object], repeat: int) -> tuple[float, float]:
    """Best and median wall time of ``fn`` over ``repeat`` calls, after one warm-up call."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times)


def load() -> str:
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def check(got: np.ndarray, ref: np.ndarray, scale: float, what: str) -> float:
    err = float(np.abs(got - ref).max())
    assert err <= RTOL * scale, f"{what}: differs from its reference by {err:.3g}"
    return err


def compare_routes(chain, n: int = 10**6, repeat: int = 5, n_check: int = 2000) -> None:
    """Check, then time, the forward-kinematics routes of ``chain`` on ``n`` configurations
    (see the module docstring) and print configurations per second."""
    q = np.random.default_rng(0).uniform(chain.lower, chain.upper, (n, chain.n))
    sc = screw_chain(chain)
    serial = chain._serial
    scale = max(1.0, float(sc.reach_radii().max()))
    prox = list(range(PROXIMAL))

    # --- checks ---------------------------------------------------------------------------
    qc = q[:n_check]
    with use_backend("numpy"):  # below the batch threshold too: pinocchio, one by one
        T_pin = np.stack([chain.forward_kinematics(x) for x in qc])
    T_new = chain.forward_kinematics(q)
    _, T_old = serial_kinematics(q, *serial, jacobian=False)
    with use_backend("numpy"):
        p_screw_np = sc.positions(q)
        R_np, t_np = sc.motions(q[:, :PROXIMAL], prox)
    p_screw = sc.positions(q)
    R_c, t_c = sc.motions(q[:, :PROXIMAL], prox)
    errs = {
        "poses vs pinocchio": check(T_new[:n_check], T_pin, scale, "poses vs pinocchio"),
        "previous route vs pinocchio": check(T_old[:n_check], T_pin, scale, "previous route"),
        "poses vs previous route": check(T_new, T_old, scale, "poses"),
        "positions vs previous route": check(serial_poses(q, *serial, poses=False),
                                             T_old[:, :3, 3], scale, "positions"),
        "screw positions vs numpy": check(p_screw, p_screw_np, scale, "screw positions"),
        "screw positions vs the chain": check(p_screw, T_old[:, :3, 3], scale,
                                              "screw form vs the chain"),
        "motions vs numpy": max(check(R_c, R_np, 1.0, "motion rotations"),
                                check(t_c, t_np, scale, "motion translations")),
    }
    del T_new, T_old, p_screw_np, R_np, t_np, p_screw, R_c, t_c
    print(f"{chain.name}, {chain.n} joints, {n} configurations; checks passed (largest "
          f"differences, m or 1):")
    for k, v in errs.items():
        print(f"  {k}: {v:.1e}")

    # --- timings --------------------------------------------------------------------------
    def numpy_route(fn: Callable[[], object]) -> Callable[[], object]:
        def run() -> object:
            with use_backend("numpy"):
                return fn()
        return run

    pairs = [
        ("URDF chain poses", lambda: serial_kinematics(q, *serial, jacobian=False),
         lambda: chain.forward_kinematics(q)),
        ("URDF chain positions", lambda: serial_kinematics(q, *serial, jacobian=False),
         lambda: serial_poses(q, *serial, poses=False)),
        ("screw-form positions", numpy_route(lambda: sc.positions(q)),
         lambda: sc.positions(q)),
        (f"screw-form motions ({PROXIMAL} joints)",
         numpy_route(lambda: sc.motions(q[:, :PROXIMAL], prox)),
         lambda: sc.motions(q[:, :PROXIMAL], prox)),
    ]
    threads = numba.get_num_threads()
    print(f"load average before timing: {load()}; numba threads: {threads} "
          f"({numba.threading_layer()} layer)")
    rates = {}
    for name, old, new in pairs:
        t_old, m_old = timed(old, repeat)
        t_new, m_new = timed(new, repeat)
        numba.set_num_threads(1)
        try:
            t_one, _ = timed(new, repeat)
        finally:
            numba.set_num_threads(threads)
        rates[name] = n / t_new
        print(f"  {name}: previous route {n / t_old / 1e6:.2f} M/s (median {n / m_old / 1e6:.2f}),"
              f" new {n / t_new / 1e6:.2f} M/s (median {n / m_new / 1e6:.2f}) on {threads} "
              f"threads, {n / t_one / 1e6:.2f} M/s on 1; {t_old / t_new:.1f}x")
    print(f"load average after timing: {load()}")
    best = rates["URDF chain poses"]
    print(f"URDF chain forward kinematics (full poses): {best / 1e6:.2f} M configurations/s; "
          f"target {TARGET_PER_S / 1e6:.0f} M/s on 2 cores: "
          f"{'met' if best >= TARGET_PER_S else 'NOT met'}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--configs", type=int, default=10**6)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--check", type=int, default=2000,
                    help="configurations checked against pinocchio one by one")
    args = ap.parse_args()
    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    compare_routes(chain, args.configs, args.repeat, args.check)


if __name__ == "__main__":
    main()
