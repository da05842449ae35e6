"""Class 5 of issue 12: no orphans, and SIGTERM is as clean as Ctrl-C.

The worker processes of ``sweep --workers 2`` and of ``reproduce`` exit when their parent
dies, whatever kills it; SIGTERM unwinds like SIGINT (exit code 143, one line, completed
checkpoint chunks kept and resumable). Each test kills only the processes it started.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests._extras import reason

from ._helpers import run

psutil = pytest.importorskip("psutil", reason=reason("psutil"))

SWEEP = ["sweep", "--step", "0.05", "--points", "3000", "--manifold-samples", "360",
         "--backend", "numpy", "--chunk-size", "1"]


def _start(argv: list[str], cwd: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "ftdesign.cli.main", *map(str, argv)],
                            cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env=dict(os.environ, PYTHONUNBUFFERED="1"), start_new_session=True)


#: Seconds the workers get to be gone after their parent died. They go at once (the kernel
#: kills them); on a loaded machine init may take seconds to reap them, and a worker still
#: starting exits when its start-up finds the parent gone. Waiting ends as soon as all are.
EXIT_TIMEOUT_S = 30.0


def _wait_for_children(proc: subprocess.Popen, count: int, timeout: float = 60):
    """Wait until ``proc`` has ``count`` worker processes of its own (direct children: a
    worker's short-lived helper, e.g. the ldconfig that ctypes runs, is not one), then
    return all its descendants, helpers included."""
    parent = psutil.Process(proc.pid)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.stderr.read().decode()
        if len(parent.children()) >= count:
            return parent.children(recursive=True)
        time.sleep(0.05)
    raise AssertionError(f"fewer than {count} worker processes after {timeout} s")


def _survivors(kids: list[psutil.Process], seconds: float) -> list[psutil.Process]:
    _, alive = psutil.wait_procs(kids, timeout=seconds)
    out = []
    for p in alive:
        try:
            if p.status() != psutil.STATUS_ZOMBIE:
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


def _kill_all(proc: subprocess.Popen, kids: list[psutil.Process]) -> None:
    for p in kids:  # only the processes this test started, by pid
        try:
            p.kill()
        except psutil.NoSuchProcess:
            pass
    if proc.poll() is None:
        proc.kill()
    proc.wait(10)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM], ids=["SIGKILL", "SIGTERM"])
@pytest.mark.parametrize("command", ["sweep", "reproduce"])
def test_workers_exit_with_their_parent(tmp_path, sig, command):
    argv = (SWEEP + ["--workers", "2"] if command == "sweep"
            else ["reproduce", "--only", "IV", "--out", tmp_path / "rep"])
    proc = _start(argv, tmp_path)
    kids: list[psutil.Process] = []
    try:
        kids = _wait_for_children(proc, 2)
        proc.send_signal(sig)
        proc.wait(60)
        survivors = _survivors(kids, EXIT_TIMEOUT_S)
        assert not survivors, f"{len(survivors)} worker(s) outlived their parent: " \
                              f"{[p.pid for p in survivors]}"
    finally:
        _kill_all(proc, kids)


@pytest.mark.slow
@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "aborted"),
                                             (signal.SIGTERM, 143, "terminated")],
                         ids=["SIGINT", "SIGTERM"])
def test_sigterm_is_as_clean_as_sigint(tmp_path, capsys, sig, code, word):
    ck = tmp_path / "ck"
    argv = ["sweep", "--step", "0.1", "--points", "2000", "--manifold-samples", "180",
            "--backend", "numpy", "--workers", "1", "--chunk-size", "2", "--checkpoint", ck]
    proc = _start(argv + ["--out", tmp_path / "killed.json"], tmp_path)
    try:
        deadline = time.monotonic() + 60
        while len(list(ck.glob("chunk-*.npz"))) < 2:
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.02)
        proc.send_signal(sig)
        proc.wait(60)
        err = proc.stderr.read().decode()
    finally:
        _kill_all(proc, [])
    assert proc.returncode == code, (proc.returncode, err)
    assert err.strip().splitlines()[-1] == f"ftdesign: {word}" and "Traceback" not in err
    assert not (tmp_path / "killed.json").exists()
    kept = len(list(ck.glob("chunk-*.npz")))
    assert 2 <= kept < 33
    rc, out, err = run(capsys, argv + ["--json"])  # resumes from the kept chunks
    assert rc == 0, err
    assert len(json.loads(out)["designs"]) == 66
