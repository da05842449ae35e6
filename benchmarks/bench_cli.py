"""Benchmark: the CLI end to end against the library and the straightforward peer (issue 21 §3).

Two commands, each timed end to end as a user runs it (a fresh process: start-up, file
reading, computing, printing), with the comparisons measured in the same run:

- **sweep**: ``ftdesign sweep --robot planar --joints 3 --step 0.02 --points 5000``
  against the same sweep through the library (``make_executor`` + ``run_sweep``, timed
  inside a fresh Python process, as ``bench_sweep.py`` times it) and against the
  straightforward reference of ``bench_sweep.py`` (explicit points, manifold samples and
  batched numpy SVDs) on ``--reference-designs`` designs, extrapolated to the whole sweep.
  The CLI's ``--json`` document must give the library's objective for every design (to
  the bit) and the reference's on the reference designs (within the sampling tolerance).
- **analyze**: ``ftdesign analyze --urdf panda.urdf --ee panda_hand --task full
  --configurations Q.csv`` on ``--n`` configurations (and the same from ``Q.npy``) against
  a pinocchio loop (``computeFrameJacobian`` per configuration) plus one batched
  ``numpy.linalg.svd`` of every reduced Jacobian, timed in this process on the
  configurations already in memory. The CLI's ``--json`` summary (min, max and mean of F,
  the best configuration) must agree with the reference's to 1e-9 relative.

The commands take turns ``--repeats`` times and the best time of each is kept, so that a
busy moment of a shared machine hits them alike; the ratios are of times from the same run.

Usage: ``python benchmarks/bench_cli.py [--only sweep|analyze] [--repeats 2]
[--n 100000] [--reference-designs 1]``
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

SWEEP_ARGS = ["sweep", "--robot", "planar", "--joints", "3", "--step", "0.02",
              "--points", "5000"]

#: The library run of the sweep, in a fresh process: prints its time and its objectives.
LIBRARY_SWEEP = """
import json, sys, time
import numpy as np
from ftdesign.executor import make_executor
from ftdesign.sweep import SweepSpec, run_sweep
t = time.perf_counter()
with make_executor() as ex:
    res = run_sweep(SweepSpec(n=3, step=0.02, points=5000), executor=ex)
seconds = time.perf_counter() - t
np.save(sys.argv[1], res.objective())
print(json.dumps({"seconds": seconds}))
"""


def ftdesign_command() -> list[str]:
    """The installed console script, or ``python -m ftdesign.cli.main`` without one."""
    script = Path(sys.executable).with_name("ftdesign")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "ftdesign.cli.main"]


def _children_cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


class Best:
    """The best (smallest) wall and CPU seconds of several runs of one thing."""

    def __init__(self) -> None:
        self.wall = self.cpu = float("inf")

    def add(self, wall: float, cpu: float) -> None:
        self.wall, self.cpu = min(self.wall, wall), min(self.cpu, cpu)


def run_timed(argv: list[str], stdout: Path | None = None) -> tuple[float, float, str]:
    """Wall and CPU seconds (the process and everything it waited for: workers, threads)
    of one successful run of ``argv``, and its stdout (or "" when sent to ``stdout``)."""
    with open(stdout, "w") if stdout else open("/dev/null", "w") as out:  # noqa: SIM115
        cpu, t = _children_cpu(), time.perf_counter()
        run = subprocess.run(argv, stdout=out if stdout else subprocess.PIPE,
                             stderr=subprocess.PIPE, check=True, text=True)
        return time.perf_counter() - t, _children_cpu() - cpu, run.stdout or ""


def bench_sweep(args: argparse.Namespace, tmp: Path) -> None:
    sys.path.insert(0, str(HERE))
    from bench_sweep import SAMPLING_ATOL, reference_design

    from ftdesign.sweep import workspace_points

    ft = ftdesign_command()
    lib, lib_process, cli = Best(), Best(), Best()
    for _ in range(args.repeats):
        wall, cpu, out = run_timed([sys.executable, "-c", LIBRARY_SWEEP, str(tmp / "lib.npy")])
        lib.add(json.loads(out)["seconds"], float("inf"))
        lib_process.add(wall, cpu)
        cli.add(*run_timed([*ft, *SWEEP_ARGS])[:2])
    cli_json_s = run_timed([*ft, *SWEEP_ARGS, "--json"], tmp / "sweep.json")[0]

    doc = json.loads((tmp / "sweep.json").read_text())
    ours = np.array([d["objective"]["value"] for d in doc["designs"]], dtype=float)
    np.testing.assert_array_equal(ours, np.load(tmp / "lib.npy"),
                                  err_msg="CLI --json objectives vs library")

    picks = [(0.3, 0.3, 0.4), (0.44, 0.28, 0.28), (0.2, 0.5, 0.3)][:args.reference_designs]
    lengths = np.array([d["link_lengths"] for d in doc["designs"]])
    t, c = time.perf_counter(), time.process_time()
    for pick in picks:
        G = reference_design(pick, workspace_points(pick, 5000), 360)
        i = int(np.argmin(np.abs(lengths - pick).sum(axis=1)))
        gap = abs(G.sum(axis=0).max() - ours[i])
        assert gap <= 4 * SAMPLING_ATOL, (pick, gap)
        print(f"  reference vs CLI, l = {list(pick)}: objective gap {gap:.1e}")
    ref_s = (time.perf_counter() - t) / len(picks) * len(ours)
    ref_cpu = (time.process_time() - c) / len(picks) * len(ours)

    print(f"sweep, {len(ours)} designs, 5000 points, 1 deg (best of {args.repeats}, same run):")
    print(f"  library (make_executor + run_sweep, timed in a fresh process): {lib.wall:6.2f} s "
          f"(its whole process: {lib_process.wall:.2f} s wall, {lib_process.cpu:.2f} s CPU)")
    print(f"  CLI end to end `ftdesign {' '.join(SWEEP_ARGS)}`: {cli.wall:6.2f} s wall, "
          f"{cli.cpu:.2f} s CPU (with --json: {cli_json_s:.2f} s, one run)")
    print(f"  CLI - library: {cli.wall - lib.wall:+.2f} s (target <= 0.5 s); CLI - the "
          f"library's whole process: {cli.wall - lib_process.wall:+.2f} s wall, "
          f"{cli.cpu - lib_process.cpu:+.2f} s CPU")
    print(f"  straightforward reference: {ref_s / len(ours):.2f} s per design "
          f"({ref_cpu / len(ours):.2f} s CPU), {ref_s:.0f} s extrapolated to {len(ours)} "
          f"designs")
    print(f"  speed ratio, reference / CLI end to end: {ref_s / cli.wall:.0f}x wall "
          f"(target >= 3500x), {ref_cpu / cli.cpu:.0f}x CPU; reference / library: "
          f"{ref_s / lib.wall:.0f}x")


#: The straightforward peer as a user's script, end to end like the CLI: a fresh process that
#: imports numpy and pinocchio, reads Q.csv with numpy and runs :func:`reference_analysis`.
REFERENCE_SCRIPT = """
import sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from bench_cli import reference_analysis
path, ee, csv, out = sys.argv[2:6]
q = np.loadtxt(csv, delimiter=",", ndmin=2)
F, _ = reference_analysis(path, ee, q, np.full(q.shape[1], 1 / q.shape[1]))
np.save(out, F)
"""


def reference_analysis(path: str, ee: str, q: np.ndarray,
                       weights: np.ndarray) -> tuple[np.ndarray, float]:
    """F per configuration the straightforward way, and the seconds it took.

    A pinocchio loop (one ``computeFrameJacobian`` per configuration, LOCAL_WORLD_ALIGNED:
    rows [v; omega]), then one batched SVD of all the reduced Jacobians.
    """
    import pinocchio as pin

    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    fid = model.getFrameId(ee)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    n = q.shape[1]
    rest = np.zeros(model.nq - n)  # the fingers, held at zero
    t = time.perf_counter()
    J = np.empty((len(q), 6, n))
    for b, qb in enumerate(q):
        J[b] = pin.computeFrameJacobian(model, data, np.concatenate([qb, rest]), fid,
                                        frame)[:, :n]
    reduced = np.stack([np.delete(J, i, axis=2) for i in range(n)], axis=1)  # (N, n, 6, n-1)
    smin = np.linalg.svd(reduced, compute_uv=False)[..., -1]
    F = smin @ weights
    return F, time.perf_counter() - t


def bench_analyze(args: argparse.Namespace, tmp: Path) -> None:
    from ftdesign.analysis import sample_configurations
    from ftdesign.interop import load_urdf
    from ftdesign.interop.examples import example_urdf

    path = str(example_urdf("panda"))
    chain = load_urdf(path, "panda_hand")
    q = sample_configurations(chain, args.n, 0)
    np.savetxt(tmp / "Q.csv", q, delimiter=",", fmt="%.17g")
    np.save(tmp / "Q.npy", q)
    weights = np.full(chain.n, 1 / chain.n)

    ft = ftdesign_command()
    cmd = [*ft, "analyze", "--urdf", path, "--ee", "panda_hand", "--task", "full"]
    best = {"csv": Best(), "npy": Best(), "ref": Best(), "script": Best()}
    for _ in range(args.repeats):
        best["csv"].add(*run_timed([*cmd, "--configurations", str(tmp / "Q.csv")])[:2])
        best["npy"].add(*run_timed([*cmd, "--configurations", str(tmp / "Q.npy")])[:2])
        c = time.process_time()
        F, seconds = reference_analysis(path, "panda_hand", q, weights)
        best["ref"].add(seconds, time.process_time() - c)
        best["script"].add(*run_timed([sys.executable, "-c", REFERENCE_SCRIPT, str(HERE), path,
                                       "panda_hand", str(tmp / "Q.csv"),
                                       str(tmp / "ref.npy")])[:2])
    np.testing.assert_array_equal(np.load(tmp / "ref.npy"), F)
    json_s = run_timed([*cmd, "--configurations", str(tmp / "Q.csv"), "--json"],
                       tmp / "analyze.json")[0]

    s = json.loads((tmp / "analyze.json").read_text())["summary"]
    for key, value in (("min", F.min()), ("max", F.max()), ("mean", F.mean())):
        np.testing.assert_allclose(s["fault_tolerance"][key], value, rtol=1e-9,
                                   err_msg=f"F {key}: CLI vs reference")
    top = s["best"][0]
    assert top["sample_index"] == int(np.argmax(F)), (top["sample_index"], int(np.argmax(F)))
    np.testing.assert_allclose(top["fault_tolerance"], F.max(), rtol=1e-9)

    ref = best["ref"]
    print(f"analyze, Panda URDF (panda_hand, task full), {args.n} configurations "
          f"(best of {args.repeats}, same run):")
    print(f"  reference, pinocchio loop + batched SVD (in memory): {ref.wall:6.2f} s wall, "
          f"{ref.cpu:.2f} s CPU")
    script = best["script"]
    print(f"  the same as a script end to end (Python, imports, Q.csv read by numpy): "
          f"{script.wall:6.2f} s wall, {script.cpu:.2f} s CPU")
    for fmt in ("csv", "npy"):
        b = best[fmt]
        print(f"  CLI end to end from Q.{fmt}: {b.wall:6.2f} s wall, {b.cpu:.2f} s CPU;  "
              f"ratio reference / CLI {ref.wall / b.wall:.2f}x wall, {ref.cpu / b.cpu:.2f}x "
              f"CPU" + ("  (target >= 2.5x)" if fmt == "csv" else "")
              + f"; script / CLI {script.wall / b.wall:.2f}x wall, "
                f"{script.cpu / b.cpu:.2f}x CPU")
    print(f"  (with --json from Q.csv, one run: {json_s:.2f} s; summary F min/max/mean and "
          f"the best configuration agree with the reference to 1e-9)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", choices=["sweep", "analyze"])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--n", type=int, default=100_000, help="configurations of analyze")
    ap.add_argument("--reference-designs", type=int, default=1)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if args.only in (None, "sweep"):
            bench_sweep(args, Path(tmp))
        if args.only in (None, "analyze"):
            bench_analyze(args, Path(tmp))


if __name__ == "__main__":
    main()
