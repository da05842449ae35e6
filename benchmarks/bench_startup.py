"""Benchmark: how fast the ``ftdesign`` command answers (``--version``, ``--help``).

Times, side by side in one run, ``python -c "import numpy"`` (the yardstick: a Python
process that loads numpy and nothing else), ``ftdesign --version``, ``ftdesign --help`` and
``ftdesign COMMAND --help`` for every command. Each process is started ``--repeats`` times,
the commands taking turns (so that a busy moment of a shared machine hits them alike), and
the best wall time of each is kept. Prints every time and its ratio to the yardstick; exits
with status 1 if a ratio is above ``--limit`` (1.5, issue 21).

The ``ftdesign`` console script installed next to this Python is run directly (a version
manager's shim, pyenv's say, would add its own start-up to every command).

Usage: ``python benchmarks/bench_startup.py [--repeats 5] [--limit 1.5]``
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

from ftdesign.cli.main import COMMANDS


def ftdesign_command() -> list[str]:
    """The installed console script, or ``python -m ftdesign.cli.main`` without one."""
    script = Path(sys.executable).with_name("ftdesign")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "ftdesign.cli.main"]


def wall_seconds(argv: list[str]) -> float:
    """Wall time of one run of ``argv`` (output discarded); the run must succeed."""
    t = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - t


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="runs of each command (best kept)")
    ap.add_argument("--limit", type=float, default=1.5,
                    help="largest ratio to `python -c \"import numpy\"` accepted")
    args = ap.parse_args()

    ft = ftdesign_command()
    runs = {"python -c \"import numpy\"": [sys.executable, "-c", "import numpy"],
            "ftdesign --version": [*ft, "--version"],
            "ftdesign --help": [*ft, "--help"]}
    runs.update({f"ftdesign {name} --help": [*ft, name, "--help"] for name in sorted(COMMANDS)})
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(args.repeats):
        for label, argv in runs.items():
            best[label] = min(best[label], wall_seconds(argv))

    base = best["python -c \"import numpy\""]
    print(f"best of {args.repeats} runs each, same run, taking turns; ftdesign = "
          f"{' '.join(ft)}")
    print("| command | best wall time | ratio to `python -c \"import numpy\"` |")
    print("|---|---|---|")
    worst = 0.0
    for label, seconds in best.items():
        ratio = seconds / base
        if not label.startswith("python"):
            worst = max(worst, ratio)
        print(f"| `{label}` | {seconds * 1000:.0f} ms | {ratio:.2f}x |")
    verdict = "met" if worst <= args.limit else "NOT met"
    print(f"largest ratio {worst:.2f}x (limit {args.limit}x): {verdict}")
    return 0 if worst <= args.limit else 1


if __name__ == "__main__":
    sys.exit(main())
