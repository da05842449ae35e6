"""``ftdesign sweep``: JSON document, errors, dask.distributed, kill-and-resume."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from ftdesign._compiled import resolve_backend
from ftdesign.cli.main import main
from ftdesign.sweep import (
    Checkpoint,
    FailureCases,
    SweepSpec,
    eq30_cases,
    make_executor,
    manifold_samples,
    point_maxima,
    run_sweep,
)

SMALL = ["sweep", "--step", "0.1", "--points", "200", "--manifold-samples", "72",
         "--backend", "numpy", "--workers", "1"]


def _json(capsys, argv):
    assert main(argv + ["--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_document(capsys, tmp_path):
    doc = _json(capsys, SMALL + ["--out", str(tmp_path / "s.json")])
    assert set(doc) >= {"parameters", "designs", "best", "seconds", "cases"}
    assert doc["cases"] == ["equal", "joint 1", "joint 2", "joint 3"]
    assert doc["parameters"]["designs"] == len(doc["designs"]) == 66
    assert doc["parameters"]["variant"] == "same"
    d = doc["designs"][0]
    assert set(d) == {"link_lengths", "objective", "components", "configurations", "locations"}
    assert np.shape(d["components"]) == (4,) and np.shape(d["configurations"]) == (4, 3)
    assert doc["schema"] == "ftdesign/sweep/1"
    assert d["objective"] == {"kind": "eq30", "failures": 1, "value": d["objective"]["value"]}
    best = max(doc["designs"], key=lambda x: x["objective"]["value"])
    assert doc["best"] == best
    # the objective of eq. (30) is the sum of the components at one location
    for d in doc["designs"]:
        assert d["objective"]["value"] == pytest.approx(sum(d["components"]), abs=1e-12)
        assert np.ptp(np.array(d["locations"]), axis=0).max() == 0.0
    # configurations are in degrees and reach the reported location
    from ftdesign.sweep import planar_joint_positions

    q = np.radians(best["configurations"])
    pe = planar_joint_positions(best["link_lengths"], q)[:, -1]
    np.testing.assert_allclose(pe, best["locations"], atol=1e-12)
    assert json.loads((tmp_path / "s.json").read_text())["designs"] == doc["designs"]


def test_any_location_and_summary_and_plots(capsys, tmp_path):
    same = _json(capsys, SMALL)
    anyw = _json(capsys, SMALL + ["--any-location"])
    assert anyw["parameters"]["variant"] == "any"
    for a, s in zip(anyw["designs"], same["designs"], strict=True):
        assert a["objective"]["value"] >= s["objective"]["value"] - 1e-12
    assert main(SMALL + ["--plot", str(tmp_path / "plots")]) == 0
    out = capsys.readouterr().out
    assert "best designs" in out and "theta" in out
    names = sorted(p.name for p in (tmp_path / "plots").iterdir())
    assert names == ["best_configurations.png", "components.png", "objective.png"]


def test_custom_cases_and_joint_limits(capsys):
    doc = _json(capsys, SMALL + ["--probabilities", "0.5", "0.5", "0", "0", "0", "1",
                                 "--case-weights", "1", "2"])
    assert doc["cases"] == ["p = [0.5, 0.5, 0]", "joint 3"]
    d = doc["designs"][10]
    assert d["objective"]["value"] == pytest.approx(d["components"][0] + 2 * d["components"][1])
    lim = _json(capsys, SMALL + ["--joint-limits", "-90", "90", "0", "150", "-150", "0"])
    assert lim["parameters"]["joint_limits_deg"] == [[-90, 90], [0, 150], [-150, 0]]
    assert lim["parameters"]["backend"] == "numpy"
    for d in lim["designs"]:
        if d["objective"]["value"] is None:
            continue
        q = np.array(d["configurations"])
        assert np.all((q[:, 1] >= -1e-9) & (q[:, 1] <= 150 + 1e-9))
        assert np.all((q[:, 2] >= -150 - 1e-9) & (q[:, 2] <= 1e-9))


@pytest.mark.parametrize("extra, match", [
    (["--scheduler", "tcp://127.0.0.1:9"], "either --workers or --scheduler"),
    (["--joint-limits", "0", "1"], "2 values per joint"),
    (["--joint-limits", "10", "0", "0", "1", "0", "1"],
     "--joint-limits of joint 1 must have LO <= HI, got 10 0 (deg)"),
    (["--probabilities", "1", "0"], "3 values per case"),
    (["--probabilities", "-1", "1", "1"], "non-negative"),
    (["--case-weights", "1", "1"], "case_weights must have 4 values"),
    (["--step", "0.03"], "divide the total"),
    (["--points", "0"], "points must be a positive integer"),
    (["--manifold-samples", "2"], "at least 4"),
    (["--chunk-size", "0"], "chunk_size must be a positive integer"),
    (["--joints", "2"], "integer >= 3"),
    (["--robot", "spatial"], "spatial"),
    (["--joint-limits", "a", "b"], "must be numbers"),
])
def test_cli_errors_exit_2(capsys, extra, match):
    assert main(SMALL + extra) == 2
    err = capsys.readouterr().err
    assert err.startswith("ftdesign: error:") and len(err.strip().splitlines()) == 1
    assert match in err


def test_unreachable_scheduler_exit_2(capsys):
    pytest.importorskip("distributed", reason="needs pip install ftdesign[dask]")
    argv = [a for a in SMALL if a not in ("--workers", "1")]
    assert main(argv + ["--scheduler", "tcp://127.0.0.1:9"]) == 2
    assert "cannot reach the dask scheduler" in capsys.readouterr().err


def test_checkpoint_of_another_sweep_is_refused(capsys, tmp_path):
    cp = str(tmp_path / "cp")
    assert main(SMALL + ["--checkpoint", cp]) == 0
    assert len(list(Path(cp).glob("chunk-*.npz"))) == 5
    assert main(SMALL[:2] + ["0.2"] + SMALL[3:] + ["--checkpoint", cp]) == 2
    assert "holds a different sweep (parameters differ: designs, step)" in capsys.readouterr().err


@pytest.mark.parametrize("call, match", [
    (lambda: SweepSpec(n=2), "integer >= 3"),
    (lambda: SweepSpec(sampling="grid"), "sampling must be one of"),
    (lambda: SweepSpec(backend="cuda"), "backend must be one of"),
    (lambda: SweepSpec(joint_limits=((0, 1),)), "3 finite"),
    (lambda: SweepSpec(probabilities=((1, 1),)), "one value per joint"),
    (lambda: FailureCases.from_probabilities([[1, 0, 0]], labels=("a", "b")), "name each"),
    (lambda: eq30_cases(2), "integer >= 3"),
    (lambda: manifold_samples([0.5, -0.1, 0.6]), "non-negative"),
    (lambda: manifold_samples([0.5, 0.5]), "at least 3 links"),
    (lambda: manifold_samples([0.3, 0.3, 0.4], samples=3), "integer >= 4"),
    (lambda: point_maxima(manifold_samples([0.3, 0.3, 0.4], 8), [[0.5, 0], [0.1, 0]],
                          eq30_cases(3), backend="numpy"), "sorted by increasing radius"),
    (lambda: resolve_backend("gpu"), "backend must be one of"),
    (lambda: make_executor(0).__enter__(), "workers must be a positive integer"),
    (lambda: make_executor(2, "tcp://x:1").__enter__(), "either workers or scheduler"),
    (lambda: run_sweep(SweepSpec(step=0.5), variant="best"), "variant must be one of"),
])
def test_library_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_result_and_checkpoint_errors(tmp_path):
    res = run_sweep(SweepSpec(step=0.5, points=20, manifold_samples=8, backend="numpy"))
    with pytest.raises(ValueError, match="not on the sweep's grid"):
        res.find([0.2, 0.3, 0.5])
    with pytest.raises(ValueError, match="variant must be one of"):
        res.objective("both")
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="is not a folder"):
        Checkpoint(tmp_path / "file")
    spec = SweepSpec(step=0.5, points=20, manifold_samples=8, backend="numpy")
    ranges = [(0, 6)]
    cp = Checkpoint(tmp_path / "cp")
    cp.open(spec.parameters(), ranges, n=3, cases=4)
    (tmp_path / "cp" / "chunk-00000.npz").write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="unreadable"):
        cp.open(spec.parameters(), ranges, n=3, cases=4)
    (tmp_path / "cp" / "manifest.json").write_text("{")
    with pytest.raises(ValueError, match="not valid JSON"):
        cp.open(spec.parameters(), ranges, n=3, cases=4)


def test_process_pool_equals_in_process():
    spec = SweepSpec(step=0.1, points=150, manifold_samples=36, chunk_size=7, backend="numpy")
    serial = run_sweep(spec)
    with make_executor(2) as ex:
        pooled = run_sweep(spec, executor=ex)
    for key, value in serial.arrays.items():
        np.testing.assert_array_equal(value, pooled.arrays[key])


def test_dask_local_cluster(capsys):
    distributed = pytest.importorskip("distributed", reason="needs pip install ftdesign[dask]")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None, protocol="tcp") as cluster:
        argv = [a for a in SMALL if a not in ("--workers", "1")]
        doc = _json(capsys, argv + ["--scheduler", cluster.scheduler_address])
        # the chunks did run through the cluster's scheduler (7 chunks of 10 designs)
        assert cluster.scheduler.transition_counter >= 7
    local = _json(capsys, SMALL)
    assert doc["designs"] == local["designs"]
    assert doc["parameters"]["scheduler"].startswith("tcp://")


#: Run in a child process: the ftdesign CLI whose checkpoint holds (blocks) right after
#: writing its HOLD-th chunk, so that a test can kill it at a known point, whatever the
#: load of the machine: it cannot finish, nor write another chunk, before the kill.
HOLD_AFTER_CHUNKS = """
import sys, threading
from ftdesign.cli.main import main
from ftdesign.sweep.checkpoint import Checkpoint

hold, save, saved = int(sys.argv.pop(1)), Checkpoint.save, []

def save_then_hold(self, *args, **kwargs):
    save(self, *args, **kwargs)
    saved.append(args)
    if len(saved) == hold:
        threading.Event().wait()  # until SIGKILL

Checkpoint.save = save_then_hold
sys.exit(main(sys.argv[1:]))
"""


def wait_for_chunks(folder: Path, count: int, proc: subprocess.Popen,
                    timeout: float = 120.0) -> None:
    """Return once ``folder`` holds ``count`` checkpoint chunks (the condition), polling."""
    deadline = time.monotonic() + timeout
    while len(list(folder.glob("chunk-*.npz"))) < count:
        assert proc.poll() is None, "the sweep ended before it could be killed"
        assert time.monotonic() < deadline, f"fewer than {count} chunks after {timeout} s"
        time.sleep(0.02)


def test_kill_and_resume(tmp_path):
    """SIGKILL a sweep once it holds exactly 3 checkpointed chunks, resume it, compare
    exactly."""
    cp = tmp_path / "cp"
    args = ["sweep", "--step", "0.1", "--points", "2000", "--manifold-samples", "180",
            "--backend", "numpy", "--workers", "1", "--chunk-size", "2",
            "--checkpoint", str(cp)]
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-c", HOLD_AFTER_CHUNKS, "3", *args,
                             "--out", str(tmp_path / "killed.json")],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for_chunks(cp, 3, proc)
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(10)
    assert proc.returncode == -signal.SIGKILL
    assert not (tmp_path / "killed.json").exists()
    kept = sorted(cp.glob("chunk-*.npz"))
    total = 33  # 66 designs in chunks of 2
    assert len(kept) == 3
    before = {p.name: p.read_bytes() for p in kept}
    assert main(args + ["--out", str(tmp_path / "resumed.json")]) == 0
    assert len(list(cp.glob("chunk-*.npz"))) == total
    # chunks written before the kill were loaded, not recomputed
    assert all((cp / name).read_bytes() == data for name, data in before.items())
    args_plain = [a for a in args if a not in ("--checkpoint", str(cp))]
    assert main(args_plain + ["--out", str(tmp_path / "plain.json")]) == 0
    resumed = json.loads((tmp_path / "resumed.json").read_text())
    plain = json.loads((tmp_path / "plain.json").read_text())
    assert resumed["designs"] == plain["designs"]
    assert resumed["best"] == plain["best"]


def test_four_joints(capsys, tmp_path):
    argv = ["sweep", "--joints", "4", "--step", "0.25", "--points", "60",
            "--manifold-samples", "12", "--workers", "1", "--backend", "numpy"]
    doc = _json(capsys, argv)
    assert doc["cases"] == ["equal", "joint 1", "joint 2", "joint 3", "joint 4"]
    assert len(doc["designs"]) == 35
    assert np.shape(doc["best"]["configurations"]) == (5, 4)
    assert main(argv + ["--plot", str(tmp_path / "p")]) == 0
    assert [p.name for p in (tmp_path / "p").iterdir()] == ["best_configurations.png"]


def test_cli_oversized_grid_exit_2(capsys):
    assert main(["sweep", "--joints", "7"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "use a coarser step or fewer joints" in err[0]
