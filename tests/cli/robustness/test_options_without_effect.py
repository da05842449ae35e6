"""Issue 25 item 10: an option that has no effect in the mode chosen is refused, in every
command, instead of being accepted silently."""

from __future__ import annotations

import pytest

from ._helpers import assert_one_line_error, run

DH = "a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n"


@pytest.fixture()
def files(tmp_path):
    (tmp_path / "arm.csv").write_text(DH)
    (tmp_path / "q.csv").write_text("0,0.5,0.5\n")
    (tmp_path / "J.csv").write_text("1,0,1\n0,1,1\n")
    return tmp_path


CASES = [
    (["workspace", "--links", 1, 1, 1, "--starts", 3], "--starts counts the starts of "
                                                      "--optimize-limits"),
    (["workspace", "--links", 1, 1, 1, "--seed", 3], "--seed has no effect here"),
    (["workspace", "--links", 1, 1, 1, "--objective", "ftw"], "--objective is what "
                                                            "--optimize-limits maximizes"),
    (["workspace", "--links", 1, 1, 1, "--optimize-links"], "--optimize-links goes with "
                                                           "--optimize-limits"),
    (["workspace", "--links", 1, 1, 1, "--lock-samples", 9], "--lock-samples is for spatial"),
    (["workspace", "--links", 1, 1, 1, "--workers", 2], "--workers is for spatial"),
    (["analyze", "--dh", "{d}/arm.csv", "--task", "planar", "--starts", 3],
     "--starts counts the optimizer starts of --optimize-pose"),
    (["analyze", "--dh", "{d}/arm.csv", "--task", "planar", "--configurations", "{d}/q.csv",
      "--seed", 3], "--seed has no effect here"),
    (["analyze", "--dh", "{d}/arm.csv", "--task", "planar", "--task-mask", "x,y"],
     "give either --task or --task-mask"),
    (["analyze", "--dh", "{d}/arm.csv", "--task", "planar", "--strict-limits"],
     "--strict-limits checks --configurations"),
    (["analyze", "--jacobian", "{d}/J.csv", "--task", "position"], "--task need a robot"),
    (["analyze", "--jacobian", "{d}/J.csv", "--length-scale", 2], "--length-scale need a robot"),
    (["analyze", "--jacobian", "{d}/J.csv", "--seed", 1], "--seed need a robot"),
    (["analyze", "--jacobian", "{d}/J.csv", "--top", 2], "--top need a robot"),
    (["analyze", "--jacobian", "{d}/J.csv", "--starts", 2], "--starts need a robot"),
    (["sweep", "--step", 0.25, "--points", 20, "--seed", 4], "--seed seeds --sampling random"),
    (["design", "--robot", "planar", "--probabilities", 1, 1, 1, "--seed", 2],
     "--seed has no effect here: a planar design for one failure is a closed form"),
    (["design", "--robot", "positioning", "--probabilities", 1, 1, 1, 1, "--starts", 2],
     "--starts has no effect here"),
]


@pytest.mark.parametrize("argv, message", CASES, ids=[" ".join(map(str, c[0][:1] + c[0][-2:]))
                                                      for c in CASES])
def test_refused(files, capsys, argv, message):
    code, out, err = run(capsys, [str(a).format(d=files) for a in argv])
    assert_one_line_error(code, err, message)
    assert out == ""


@pytest.mark.parametrize("argv", [
    ["workspace", "--links", 1, 1, 1, "--optimize-limits", "--starts", 1, "--seed", 2,
     "--resolution", 16],
    ["analyze", "--dh", "{d}/arm.csv", "--task", "planar", "--samples", 20, "--seed", 3],
    ["analyze", "--jacobian", "{d}/J.csv", "--failures", 1],
    ["sweep", "--step", 0.25, "--points", 20, "--sampling", "random", "--seed", 4,
     "--workers", 1],
    ["design", "--robot", "planar", "--probabilities", 1, 1, 1, 1, "--failures", 2,
     "--starts", 2, "--seed", 1],
])
def test_the_same_options_with_effect_are_taken(files, capsys, argv):
    code, _, err = run(capsys, [str(a).format(d=files) for a in argv])
    assert code == 0, err
