"""Class 4 of issue 12: bounded memory and time.

Every size a user chooses is checked before anything is allocated: beyond its limit the
command exits 2 with one line giving the size (or the estimated memory) and the limit,
instead of a MemoryError, a hang, or a 2,900-character message.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ._helpers import assert_one_line_error, run

HUGE = "1000000000000"  # 1e12
#: The limits of ftdesign.limits that the messages below name (checked by the last test).
MAX_FAILURE_SETS, MAX_BYTES = 100_000, 2 * 1024**3


def _dh(tmp_path, n: int) -> str:
    path = tmp_path / f"r{n}.csv"
    path.write_text("a,alpha,d\n" + "0.1,0,0\n" * n)
    return str(path)


@pytest.fixture
def no_allocation(monkeypatch):
    """Any attempt to build more than 10^8 values is a failure of the up-front check."""
    real_empty, real_zeros = np.empty, np.zeros

    def guard(real):
        def wrapped(shape, *args, **kwargs):
            if int(np.prod(shape, dtype=float)) > 10**8:
                raise AssertionError(f"allocated {shape} before checking its size")
            return real(shape, *args, **kwargs)
        return wrapped

    monkeypatch.setattr(np, "empty", guard(real_empty))
    monkeypatch.setattr(np, "zeros", guard(real_zeros))


def test_analyze_samples(tmp_path, capsys, no_allocation):
    code, _, err = run(capsys, ["analyze", "--dh", _dh(tmp_path, 3), "--task", "planar",
                                "--samples", HUGE])
    assert_one_line_error(code, err, "samples", "1,000,000,000,000", "limit")


def test_analyze_failures_of_a_jacobian(tmp_path, capsys, no_allocation):
    J = np.random.default_rng(0).standard_normal((2, 30))
    (tmp_path / "J.json").write_text(json.dumps(J.tolist()))
    code, _, err = run(capsys, ["analyze", "--jacobian", tmp_path / "J.json", "--failures",
                                "10"])
    assert_one_line_error(code, err, "30,045,015", "failure sets", f"{MAX_FAILURE_SETS:,}")


def test_analyze_failures_of_a_robot(tmp_path, capsys, no_allocation):
    code, _, err = run(capsys, ["analyze", "--dh", _dh(tmp_path, 30), "--task", "planar",
                                "--failures", "10", "--samples", "10"])
    assert_one_line_error(code, err, "30,045,015", "failure sets", f"{MAX_FAILURE_SETS:,}")


def test_analyze_memory_estimate(tmp_path, capsys, no_allocation):
    # 220 failure sets of 3 among 12 joints, 2 values each, for 10^6 configurations, all
    # held at once because the figures read the whole analysis
    code, _, err = run(capsys, ["analyze", "--dh", _dh(tmp_path, 12), "--task", "planar",
                                "--failures", "3", "--samples", "1000000",
                                "--plot", tmp_path / "figures"])
    assert_one_line_error(code, err, "--samples", "GB", f"{MAX_BYTES / 1e9:.2g} GB")


def test_analyze_optimizer_starts(tmp_path, capsys, no_allocation):
    code, _, err = run(capsys, ["analyze", "--dh", _dh(tmp_path, 3), "--task", "planar",
                                "--samples", "5", "--optimize-pose", "0.1", "0.1", "0",
                                "--starts", HUGE])
    assert_one_line_error(code, err, "--starts", "limit")


@pytest.mark.parametrize("option, value", [("--manifold-samples", HUGE), ("--points", HUGE),
                                           ("--joints", "40")])
def test_sweep_sizes(capsys, no_allocation, option, value):
    argv = ["sweep", "--step", "0.5", "--points", "10", "--manifold-samples", "8",
            "--workers", "1", "--backend", "numpy"]
    i = argv.index(option) if option in argv else None
    if i is not None:
        argv[i + 1] = value
    else:
        argv += [option, value]
    code, _, err = run(capsys, argv)
    assert_one_line_error(code, err, "limit")


def test_sweep_tiny_step_is_one_short_line(capsys):
    code, _, err = run(capsys, ["sweep", "--step", "1e-300"])
    line = assert_one_line_error(code, err, "designs", "2,000,000")
    assert len(line) < 200


@pytest.mark.parametrize("option", ["--samples", "--starts", "--nearest-starts"])
def test_feasibility_sizes(capsys, no_allocation, option):
    argv = ["feasibility-7r", "--samples", "1", "--starts", "1", "--nearest-starts", "1"]
    argv[argv.index(option) + 1] = HUGE
    code, _, err = run(capsys, argv)
    assert_one_line_error(code, err, option, "limit")


@pytest.mark.parametrize("robot", [["--robot", "spatial", "--probabilities", *["1"] * 7],
                                   ["--robot", "planar", "--probabilities", *["1"] * 5,
                                    "--failures", "2"]], ids=["spatial", "multi"])
def test_design_starts(capsys, no_allocation, robot):
    code, _, err = run(capsys, ["design", *robot, "--starts", HUGE])
    assert_one_line_error(code, err, "--starts", "limit")


def test_design_failure_sets(capsys, no_allocation):
    code, _, err = run(capsys, ["design", "--robot", "planar", "--probabilities",
                                *["1"] * 30, "--failures", "10"])
    assert_one_line_error(code, err, "failure sets", f"{MAX_FAILURE_SETS:,}")


def test_the_limits_named_above_are_the_library_s():
    from ftdesign import limits

    assert (limits.MAX_FAILURE_SETS, limits.MAX_BYTES) == (MAX_FAILURE_SETS, MAX_BYTES)
