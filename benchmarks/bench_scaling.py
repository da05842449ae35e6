"""Benchmark: how the cost of ``analyze`` and of the Section IV sweep grows with the size.

``analyze`` (end to end, the CLI in a subprocess, summary only): the Franka Panda URDF
(example-robot-data, ``panda_hand_tcp``, full task) for 10^3 ... 10^6 sampled
configurations, and 10^7 when ``--analyze-max`` and the CLI's sample limit allow it (else
extrapolated with the fitted exponent, and marked so). Each timed command runs twice and the
faster run counts. The start-up (a run of 10 configurations) is measured too, and
the exponent is fitted to the time beyond it. Each run's answer is checked first: its
summary must equal :func:`ftdesign.analysis.analyze_configurations` of the same configurations
(done for the runs up to 10^5, where holding the whole analysis in this process is cheap).
The Dask path (``--scheduler`` on a local cluster of two single-threaded workers) and
``--workers 2`` are timed on the largest measured size, and their summaries must equal the
single-process one.

The sweep (``ftdesign sweep``, the CLI, default executor on all cores): n = 3 at steps 0.04,
0.02 and 0.01 measured end to end; n = 4 (manifold 360^2 samples per design) from the time
of a few designs evaluated in this process, scaled to the grid and divided by the cores
(extrapolated, and marked so). The n = 3 sweeps are checked against each other: a design
on a coarser grid must have the same objective in the finer sweep (the grids nest). Their
agreement with the straightforward reference is the business of ``bench_sweep.py``.

Time is wall-clock seconds; memory is the peak resident set size of the subprocess (its
largest process). Fitted exponent ``b`` of ``time ~ N^b`` by least squares in log-log.

Run: ``python benchmarks/bench_scaling.py [--analyze-max 1000000] [--sweep-max-step 0.01]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from ftdesign.interop.examples import example_urdf

PANDA = str(example_urdf("panda"))


#: GNU time reports the peak RSS of the command (Linux counts the pages a child held
#: before exec, so a child forked from this large process cannot report its own).
TIME = "/usr/bin/time"


def run(args: list[str], discard: bool = False) -> tuple[float, float, str]:
    """(wall seconds, peak RSS in MB of the largest process of its tree, stdout) of
    ``ftdesign ARGS`` in a subprocess (stdout thrown away with ``discard``)."""
    with tempfile.TemporaryFile() as err:
        t = time.perf_counter()
        proc = subprocess.run([TIME, "-f", "maxrss_kb=%M", sys.executable, "-m",
                               "ftdesign.cli.main", *args],
                              stdout=subprocess.DEVNULL if discard else subprocess.PIPE,
                              stderr=err, check=False)
        wall = time.perf_counter() - t
        err.seek(0)
        text = err.read().decode()
        if proc.returncode != 0:
            raise RuntimeError(f"ftdesign {' '.join(args)} failed: {text.strip()[-400:]}")
    peak = int(text.rsplit("maxrss_kb=", 1)[1].split()[0]) / 1024
    return wall, peak, "" if discard else proc.stdout.decode()


def exponent(sizes: list[float], times: list[float]) -> float:
    """Least-squares slope of log(time) against log(size)."""
    return float(np.polyfit(np.log(sizes), np.log(times), 1)[0])


def analyze_args(samples: int) -> list[str]:
    return ["analyze", "--urdf", PANDA, "--ee", "panda_hand_tcp", "--samples", str(samples),
            "--threshold", "0.02"]


#: Runs of each timed command; the fastest counts (the machine may be shared).
REPEATS = 2


def analyze_timed(samples: int, extra: tuple[str, ...] = ()) -> tuple[float, float]:
    """Wall time and peak memory of the summary-only run (the summary table printed), the
    fastest of :data:`REPEATS`."""
    runs = [run([*analyze_args(samples), *extra])[:2] for _ in range(REPEATS)]
    return min(w for w, _ in runs), max(p for _, p in runs)


def analyze_summary(samples: int, extra: tuple[str, ...] = ()) -> dict:
    """The summary of the ``--json`` run (checked, not timed: it streams every sample)."""
    return json.loads(run([*analyze_args(samples), "--json", *extra])[2])["summary"]


def check_against_library(samples: int, summary: dict) -> None:
    from ftdesign.analysis import analyze_configurations, sample_configurations, summarize
    from ftdesign.interop import load_urdf
    from ftdesign.outputs import to_jsonable

    chain = load_urdf(PANDA, "panda_hand_tcp")
    a = analyze_configurations(chain, sample_configurations(chain, samples, 0), task="full")
    ref = json.loads(json.dumps(to_jsonable(summarize(a, threshold=0.02).to_dict())))
    assert summary == ref, f"analyze --samples {samples}: summary differs"


def bench_analyze(max_n: int) -> None:
    print("analyze (Panda, full task, summary only, end to end):")
    w0, p0 = analyze_timed(300)  # 300 >= AUTO_MIN_BATCH: the compiled kernels are loaded
    print(f"  start-up (300 configurations): {w0:.2f} s, {p0:.0f} MB")
    sizes, walls = [], []
    from ftdesign.limits import MAX_CONFIGURATIONS

    for e in range(3, 8):
        N = 10**e
        if N > min(max_n, MAX_CONFIGURATIONS):
            break
        w, p = analyze_timed(N)
        if N <= 10**5:
            check_against_library(N, analyze_summary(N))
        sizes.append(N)
        walls.append(w)
        print(f"  N = 10^{e}: {w:8.2f} s ({w - w0:7.2f} s beyond start-up, "
              f"{N / max(w - w0, 1e-9):9.0f} configurations/s), peak {p:6.0f} MB"
              + ("  [summary checked against analyze_configurations]" if N <= 10**5 else ""))
    big = [(n, w - w0) for n, w in zip(sizes, walls, strict=True) if n >= 10**4]
    b = exponent([n for n, _ in big], [t for _, t in big]) if len(big) >= 2 else float("nan")
    print(f"  fitted exponent (time beyond start-up, N >= 10^4): {b:.2f}")
    if sizes[-1] < 10**7:
        n_last, t_last = big[-1] if big else (sizes[-1], walls[-1] - w0)
        t7 = t_last * (10**7 / n_last) ** b
        why = ("the CLI limits --samples to " + f"{MAX_CONFIGURATIONS:,}"
               if 10**7 > MAX_CONFIGURATIONS else "not run")
        print(f"  N = 10^7: {t7 + w0:8.1f} s extrapolated (exponent {b:.2f}; {why})")
    if 10**6 <= max_n:  # large outputs: streamed --json and the columnar --out
        wj, pj, _ = run([*analyze_args(10**6), "--json"], discard=True)
        with tempfile.TemporaryDirectory() as tmp:
            wo, po, _ = run([*analyze_args(10**6), "--out", os.path.join(tmp, "a.npz")])
            size = os.path.getsize(os.path.join(tmp, "a.npz")) / 1e6
        print(f"  N = 10^6 with --json (streamed, to /dev/null): {wj:.2f} s, peak {pj:.0f} MB; "
              f"with --out FILE.npz ({size:.0f} MB): {wo:.2f} s, peak {po:.0f} MB")
    from distributed import LocalCluster

    N = min(sizes[-1], 10**6)
    w1, p1 = analyze_timed(N)
    ww, pw = analyze_timed(N, ("--workers", "2"))
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cl:
        wd, pd = analyze_timed(N, ("--scheduler", cl.scheduler_address))
        same = analyze_summary(10**4, ("--scheduler", cl.scheduler_address))
    assert same == analyze_summary(10**4) == analyze_summary(10**4, ("--workers", "2")), \
        "parallel summaries differ"
    print(f"  N = {N}: single process {w1:.2f} s ({p1:.0f} MB); --workers 2 {ww:.2f} s "
          f"({pw:.0f} MB); --scheduler, local Dask cluster of 2 workers, {wd:.2f} s "
          f"({pd:.0f} MB, client side); summaries identical (checked at N = 10^4)")


def sweep_run(step: float, n: int = 3) -> tuple[float, float, dict]:
    wall, peak, out = run(["sweep", "--joints", str(n), "--step", str(step), "--json"])
    return wall, peak, json.loads(out)


def bench_sweep(max_step: float) -> None:
    print("sweep, n = 3 (5000 points, 360 samples, default executor, end to end):")
    sizes, walls, docs = [], [], {}
    for step in (0.04, 0.02, 0.01):
        if step < max_step:
            break
        w, p, doc = sweep_run(step)
        designs = len(doc["designs"])
        sizes.append(designs)
        walls.append(w)
        docs[step] = doc
        print(f"  step {step}: {designs} designs, {w:7.2f} s, peak {p:5.0f} MB")
    # the grids nest: a design on the coarser grid has the same value in the finer sweep
    by_step = {step: {tuple(np.round(np.asarray(d["link_lengths"]) / 0.01).astype(int)):
                      d["objective"]["value"] for d in doc["designs"]}
               for step, doc in docs.items()}
    steps = sorted(by_step, reverse=True)
    for coarse, fine in zip(steps, steps[1:], strict=False):
        shared = by_step[coarse].keys() & by_step[fine].keys()
        assert shared and all(by_step[coarse][k] == by_step[fine][k] for k in shared), \
            f"steps {coarse} and {fine} disagree on their shared designs"
        print(f"  steps {coarse} and {fine}: identical objectives on the {len(shared)} "
              f"shared designs")
    if len(sizes) >= 2:
        print(f"  fitted exponent (time vs designs): {exponent(sizes, walls):.2f}")
    from ftdesign.sweep import SweepSpec, evaluate_design

    print("sweep, n = 4 (5000 points, 360^2 manifold samples): extrapolated from designs "
          "evaluated in this process")
    for step in (0.04, 0.02, 0.01):
        spec = SweepSpec(n=4, step=step, points=5000, manifold_samples=360)
        designs = spec.designs()
        picks = designs[np.linspace(0, len(designs) - 1, 3).astype(int)]
        evaluate_design(picks[0], spec)  # load the kernels
        t = time.process_time()
        for d in picks:
            evaluate_design(d, spec)
        per = (time.process_time() - t) / len(picks)
        cores = len(os.sched_getaffinity(0))
        print(f"  step {step}: {len(designs)} designs x {per:.2f} s / {cores} cores = "
              f"{len(designs) * per / cores:9.0f} s extrapolated")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--analyze-max", type=float, default=1e6)
    ap.add_argument("--sweep-max-step", type=float, default=0.01,
                    help="smallest n = 3 sweep step run end to end")
    ap.add_argument("--only", choices=["analyze", "sweep"])
    args = ap.parse_args()
    if args.only != "sweep":
        bench_analyze(int(args.analyze_max))
    if args.only != "analyze":
        bench_sweep(args.sweep_max_step)


if __name__ == "__main__":
    main()
