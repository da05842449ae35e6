"""Class 8 of issue 12: every command over a table of hostile inputs.

Each case must exit with code 2 and exactly one stderr line (``ftdesign: error: ...``, at
most one wide terminal line), print no traceback, and leave every file in its folder as it
was: the FIFO, the device node, the symlink, the read-only-mode file and the existing
outputs below included. Every command registered in the CLI gets at least the generic
cases, so a new command cannot skip the table.
"""

from __future__ import annotations

import importlib.util
import json
import os
import stat
from pathlib import Path

import numpy as np
import pytest

from ftdesign.cli.main import COMMANDS, cli

from ._helpers import assert_one_line_error, run, snapshot

J_OK = [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]
URDF = ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="tip"/>'
        '<joint name="j1" type="continuous"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 1"/></joint><joint name="j2" type="continuous"><parent link="b"/>'
        '<child link="c"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>'
        '<joint name="j3" type="continuous"><parent link="c"/><child link="tip"/>'
        '<origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint></robot>')


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> Path:
    """A folder of hostile and ordinary inputs, and existing outputs that must survive."""
    d = tmp_path_factory.mktemp("hostile")
    (d / "J.json").write_text(json.dumps(J_OK))
    (d / "nan.json").write_text("[[1, NaN, 1], [0, 1, 1]]")
    (d / "bool.json").write_text("[[true, 0, 1], [0, 1, 1]]")
    (d / "ragged.json").write_text("[[1, 0, 1], [0, 1]]")
    (d / "deep.json").write_text("[" * 100_000 + "]" * 100_000)
    (d / "empty.json").write_text("")
    (d / "latin1.csv").write_bytes(b"a,alpha,d\n1,0,0\xe9\n")
    (d / "huge.json").write_text("[[1e999, 0, 1], [0, 1, 1]]")
    np.save(d / "complex.npy", np.array(J_OK) * (1 + 1j))
    np.save(d / "strings.npy", np.array([["1", "0", "1"], ["0", "1", "1"]]))
    (d / "truncated.npy").write_bytes(np.lib.format.magic(1, 0) + b"\x00")
    (d / "robot.csv").write_text("a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n")
    (d / "twice.csv").write_text("a,a,alpha,d\n1,1,0,0\n1,1,0,0\n1,1,0,0\n")
    (d / "unknown.json").write_text(json.dumps({"links": [{"a": 1, "alpha": 0, "d": 0}] * 3,
                                                "dh": "modified"}))
    (d / "robot.urdf").write_text(URDF)
    (d / "broken.urdf").write_text(URDF[:-20])
    (d / "zero.urdf").write_text(URDF.replace('<axis xyz="0 0 1"/></joint><joint name="j2"',
                                              '<axis xyz="0 0 0"/></joint><joint name="j2"'))
    (d / "qobj.json").write_text(json.dumps({"q": [[0, 0, 0]]}))
    (d / "design.json").write_text(json.dumps({"robot": "planar"}))
    (d / "kept.json").write_text('{"kept": true}\n')
    (d / "kept.json").chmod(0o600)
    (d / "plain").write_text("a file, not a folder")
    (d / "folder").mkdir()
    (d / "folder" / "inside.txt").write_text("untouched")
    (d / "ck").mkdir()
    (d / "ck" / "manifest.json").write_text("[1, 2]")
    os.mkfifo(d / "fifo")
    os.mkfifo(d / "fifo.png")
    (d / "link.json").symlink_to("fifo")
    try:
        os.mknod(d / "null.json", stat.S_IFCHR | 0o666, os.makedev(1, 3))
    except PermissionError:
        (d / "null.json").symlink_to("fifo")
    return d


SWEEP = ["sweep", "--step", "0.5", "--points", "10", "--manifold-samples", "8",
         "--workers", "1", "--backend", "numpy"]
DESIGN = ["design", "--robot", "planar", "--probabilities", "1", "1", "1"]
FEAS = ["feasibility-7r", "--samples", "1", "--starts", "1", "--nearest-starts", "1"]
JAC = ["jacobian", "--task-dim", "2", "--probabilities", "1", "1", "1"]
AJ = ["analyze", "--jacobian"]
AR = ["analyze", "--dh", "{d}/robot.csv", "--task", "planar", "--samples", "5"]

#: (command line, a word the message must contain); "{d}" is the folder of the inputs.
CASES = [
    # jacobian
    (JAC + ["--sigma", "nan"], "sigma"), (JAC + ["--sigma", "inf"], "sigma"),
    (JAC + ["--sigma", "-1"], "sigma"), (JAC + ["--sigma", "1e400"], "sigma"),
    (["jacobian", "--task-dim", "0", "--probabilities", "1", "1"], "task"),
    (["jacobian", "--task-dim", "3", "--probabilities", "1", "1", "1"], "task"),
    (["jacobian", "--task-dim", "2", "--probabilities", "-1", "1", "1"], "probabilities"),
    (["jacobian", "--task-dim", "2", "--probabilities", "0", "0", "0"], "probabilities"),
    (["jacobian", "--task-dim", "2", "--probabilities", "a", "b", "c"], "probabilities"),
    (["jacobian", "--task-dim", "2", "--probabilities", "1e999", "1", "1"], "probabilities"),
    (["jacobian", "--task-dim", "2", "--probabilities", "nan", "1", "1"], "probabilities"),
    # analyze --jacobian
    (AJ + ["{d}/missing.json"], "missing.json"), (AJ + ["{d}/folder"], "folder"),
    (AJ + ["{d}/fifo"], "fifo"), (AJ + ["{d}/nan.json"], "nan.json"),
    (AJ + ["{d}/bool.json"], "true/false"), (AJ + ["{d}/ragged.json"], "ragged.json"),
    (AJ + ["{d}/deep.json"], "deep.json"), (AJ + ["{d}/empty.json"], "empty.json"),
    (AJ + ["{d}/huge.json"], "huge.json"), (AJ + ["{d}/complex.npy"], "complex"),
    (AJ + ["{d}/strings.npy"], "strings.npy"), (AJ + ["{d}/truncated.npy"], "truncated.npy"),
    (AJ + ["{d}/latin1.csv"], "latin1.csv"), (AJ + ["{d}/null.json"], "null.json"),
    (AJ + ["{d}/J.json", "--failures", "0"], "failures"),
    (AJ + ["{d}/J.json", "--failures", "2"], "failures"),
    (AJ + ["{d}/J.json", "--probabilities", "1", "1"], "probabilities"),
    (AJ + ["{d}/J.json", "--dh", "{d}/robot.csv"], "either"),
    (AJ + ["{d}/J.json", "--samples", "5"], "--samples"),
    # analyze a robot
    (AR[:2] + ["{d}/twice.csv", "--task", "planar"], "more than once"),
    (AR[:2] + ["{d}/unknown.json", "--task", "planar"], "'dh'"),
    (AR[:2] + ["{d}/fifo", "--task", "planar"], "fifo"),
    (["analyze", "--urdf", "{d}/robot.urdf", "--task", "planar"], "--ee"),
    (["analyze", "--urdf", "{d}/robot.urdf", "--ee", "nowhere", "--task", "planar"], "nowhere"),
    (["analyze", "--urdf", "{d}/broken.urdf", "--ee", "tip", "--task", "planar"], "broken.urdf"),
    (["analyze", "--urdf", "{d}/zero.urdf", "--ee", "tip", "--task", "planar"], "zero axis"),
    (AR + ["--samples", "0"], "--samples"), (AR + ["--samples", "-5"], "--samples"),
    (AR[:-2] + ["--samples", "1000000000000"], "samples"),
    (AR[:-2] + ["--configurations", "{d}/qobj.json"], "list of rows"),
    (AR + ["--threshold", "nan"], "--threshold"), (AR + ["--top", "-1"], "--top"),
    (AR + ["--length-scale", "0"], "length"), (AR + ["--length-scale", "nan"], "length"),
    (AR + ["--length-scale", "-1"], "length"),
    (AR + ["--task-mask", "q,w"], "task"), (AR + ["--task-mask", "111111"], "task"),
    (AR + ["--mission-time", "5"], "--mission-time"),
    (AR + ["--mtbf", "1", "1", "1"], "--mission-time"),
    (AR + ["--probabilities", "1", "1"], "--probabilities"),
    (AR + ["--failures", "3"], "--failures"),
    (AR + ["--optimize-pose", "nan", "0", "0"], "pose"),
    (AR + ["--optimize-pose", "0.5", "0", "0", "--starts", "1000000000000"], "--starts"),
    (AR + ["--plot", "{d}/plain"], "--plot"), (AR + ["--plot", "{d}/fifo"], "--plot"),
    # design
    (["design", "--robot", "planar", "--probabilities", "1", "1"], "redundant"),
    (DESIGN + ["--sigma", "nan"], "sigma"), (DESIGN + ["--sigma", "0"], "sigma"),
    (DESIGN + ["--sigma", "-1"], "sigma"), (DESIGN + ["--sigma", "1e305"], "--sigma"),
    (DESIGN + ["--signs", "2", "1", "1"], "--signs"), (DESIGN + ["--order", "1", "1", "2"], "--order"),
    (DESIGN + ["--failures", "0"], "--failures"), (DESIGN + ["--failures", "5"], "failures"),
    (DESIGN + ["--starts", "0"], "--starts"), (DESIGN + ["--starts", "1000000000000"], "--starts"),
    (DESIGN + ["--plot", "{d}/x.txt"], "--plot"), (DESIGN + ["--plot", "{d}/fifo.png"], "FIFO"),
    (DESIGN + ["--urdf", "{d}/folder"], "--urdf"), (DESIGN + ["--urdf", "{d}/fifo"], "FIFO"),
    (DESIGN + ["--urdf", "{d}/link.json"], "not a regular file"),
    (DESIGN + ["--urdf", "{d}/plain/r.urdf"], "not a folder"), (DESIGN + ["--urdf", ""], "empty"),
    (["design", "--robot", "spatial", "--probabilities", *["1"] * 6], "6"),
    (["design", "--robot", "spatial", "--probabilities", *["1"] * 9, "--starts", "1"], "8"),
    (["design", "--robot", "planar", "--probabilities", "nan", "1", "1"], "probabilities"),
    (["design", "--robot", "planar", "--probabilities", *["1"] * 30, "--failures", "10"],
     "failure sets"),
    # sweep
    (SWEEP + ["--step", "0"], "step"), (SWEEP + ["--step", "-1"], "step"),
    (SWEEP + ["--step", "nan"], "step"), (SWEEP + ["--step", "1e-300"], "designs"),
    (SWEEP + ["--step", "0.3"], "step"), (SWEEP + ["--points", "0"], "points"),
    (SWEEP + ["--points", "1000000000000"], "points"),
    (SWEEP + ["--manifold-samples", "3"], "manifold"),
    (SWEEP + ["--manifold-samples", "1000000000000"], "manifold"),
    (SWEEP + ["--joints", "2"], "joints"), (SWEEP + ["--joints", "100"], "manifold"),
    (SWEEP + ["--workers", "0"], "workers"), (SWEEP + ["--chunk-size", "0"], "chunk"),
    (SWEEP + ["--joint-limits", "a", "b"], "--joint-limits"),
    (SWEEP + ["--joint-limits", "0", "1"], "--joint-limits"),
    (SWEEP + ["--probabilities", "1", "1"], "--probabilities"),
    (SWEEP + ["--case-weights", "1"], "case"),
    (SWEEP + ["--checkpoint", "{d}/plain"], "--checkpoint"),
    (SWEEP + ["--checkpoint", "{d}/ck"], "manifest.json"),
    (SWEEP + ["--restart"], "--checkpoint"),
    (SWEEP + ["--out", "{d}/folder"], "--out"), (SWEEP + ["--out", ""], "empty"),
    (SWEEP + ["--out", "{d}/null.json"], "not a regular file"),
    (SWEEP + ["--out", "{d}/link.json"], "not a regular file"),
    (SWEEP + ["--step", "0", "--out", "{d}/kept.json"], "step"),
    (SWEEP + ["--plot", "{d}/plain"], "--plot"),
    # feasibility-7r
    (FEAS + ["--joints", "6"], "7"), (FEAS + ["--joints", "9"], "--joints"),
    (["feasibility-7r", "--samples", "0"], "samples"),
    (["feasibility-7r", "--samples", "1000000000000"], "--samples"),
    (FEAS + ["--starts", "0"], "starts"), (FEAS + ["--concentration", "0"], "concentration"),
    (FEAS + ["--concentration", "nan"], "concentration"),
    (FEAS + ["--plot", "{d}/x.txt"], "--plot"), (FEAS + ["--plot", "{d}/fifo.png"], "FIFO"),
    # reproduce
    (["reproduce", "--quick", "--full"], "--quick"),
    (["reproduce", "--only", "IV.Z", "--out", "{d}/rep"], "IV.Z"),
    (["reproduce", "--only", "III", "--out", "{d}/plain"], "--out"),
    (["reproduce", "--only", "III", "--out", "{d}/fifo"], "--out"),
    (["reproduce", "--only", "III", "--out", ""], "empty"),
    (["reproduce", "--seed", "-1"], "--seed"),
]


def _argv(case: list[str], d: Path) -> list[str]:
    return [a.replace("{d}", str(d)) for a in case]


@pytest.mark.parametrize("case, needle", CASES, ids=[" ".join(c[:4]) + f" #{i}"
                                                     for i, (c, _) in enumerate(CASES)])
def test_hostile_input(files, capsys, case, needle):
    if "--urdf" in case and "--ee" in case and importlib.util.find_spec("pinocchio") is None:
        needle = "pip install 'ftdesign[urdf]'"  # a base install: one line naming the extra
    before = snapshot(files)
    code, out, err = run(capsys, _argv(case, files))
    assert_one_line_error(code, err, needle.replace("{d}", str(files)))
    assert out == "" or "Traceback" not in out
    assert snapshot(files) == before


@pytest.mark.parametrize("command", sorted(cli.commands))
@pytest.mark.parametrize("extra", [["--no-such-option"], ["--json", "--json", "--nope", "1"]],
                         ids=["unknown-option", "unknown-after-flag"])
def test_every_command_refuses_unknown_options(files, capsys, command, extra):
    before = snapshot(files)
    code, _, err = run(capsys, [command, *extra])
    assert_one_line_error(code, err)
    assert snapshot(files) == before


def test_the_table_covers_every_command():
    covered = {c[0] for c, _ in CASES}
    registered = set(cli.commands)
    assert len(registered) == len(COMMANDS)
    # commands added after this table was written still get the generic cases above
    assert covered >= {"analyze", "design", "sweep", "feasibility-7r", "jacobian", "reproduce"}
