"""Class 2 of issue 12: output paths never damage what is there and never lose a result.

Every output option is checked before the long work starts; anything that is not a regular
file is never replaced; a symlink is written through to its target; an existing file keeps
its mode; every OSError is one line; a result that cannot be written at the end is kept in
a file the message names. FIFOs, device nodes and symlinks are made in temporary folders.
"""

from __future__ import annotations

import errno
import json
import os
import stat
from pathlib import Path

import pytest

from ftdesign import outputs
from ftdesign.outputs import atomic_path, write_text_atomic

from ._helpers import assert_one_line_error, run, snapshot

SWEEP = ["sweep", "--step", "0.25", "--points", "20", "--manifold-samples", "8",
         "--backend", "numpy", "--workers", "1"]
DESIGN = ["design", "--robot", "planar", "--probabilities", "1", "1", "1"]
FEAS = ["feasibility-7r", "--samples", "1", "--starts", "1", "--nearest-starts", "1"]
DH_CSV = "a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n"


def _analyze(tmp: Path) -> list[str]:
    (tmp / "robot.csv").write_text(DH_CSV)
    return ["analyze", "--dh", str(tmp / "robot.csv"), "--task", "planar", "--samples", "5"]


#: (command, option, kind): every option that writes, the file or folder it names.
OUTPUTS = [
    (SWEEP, "--out", "file.json"),
    (SWEEP, "--checkpoint", "folder"),
    (SWEEP, "--plot", "folder"),
    (DESIGN, "--urdf", "file.urdf"),
    (DESIGN, "--plot", "file.png"),
    (FEAS, "--plot", "file.png"),
    (None, "--plot", "folder"),  # analyze --dh
    (["reproduce", "--quick", "--only", "III.A"], "--out", "folder"),
]
IDS = ["sweep-out", "sweep-checkpoint", "sweep-plot", "design-urdf", "design-plot",
       "feasibility-plot", "analyze-plot", "reproduce-out"]


def _argv(tmp: Path, command, option: str, target: Path) -> list[str]:
    base = _analyze(tmp) if command is None else list(command)
    return base + [option, str(target)]


@pytest.fixture
def no_long_work(monkeypatch):
    """Make the long part of every command fail loudly: options must be checked first."""
    def boom(*args, **kwargs):
        raise AssertionError("the long work started before the outputs were checked")

    import ftdesign.analysis.workspace as ws
    import ftdesign.report as report
    import ftdesign.spatial7r.feasibility as feas
    import ftdesign.sweep.engine as engine

    monkeypatch.setattr(engine, "run_sweep", boom)
    monkeypatch.setattr(ws, "analyze_configurations", boom)
    monkeypatch.setattr(feas, "feasibility_study", boom)
    monkeypatch.setattr(report, "build_report", boom)


@pytest.mark.parametrize("command, option, kind", OUTPUTS, ids=IDS)
def test_parent_is_a_file_is_one_line_before_the_work(tmp_path, capsys, no_long_work,
                                                      command, option, kind):
    (tmp_path / "plain").write_text("not a folder")
    name = "x" if kind == "folder" else "x." + kind.split(".")[1]
    argv = _argv(tmp_path, command, option, tmp_path / "plain" / name)
    before = snapshot(tmp_path)
    code, _, err = run(capsys, argv)
    assert_one_line_error(code, err, option, "plain")
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("command, option, kind", OUTPUTS, ids=IDS)
def test_fifo_is_never_replaced(tmp_path, capsys, no_long_work, command, option, kind):
    fifo = tmp_path / ("fifo" + ("" if kind == "folder" else "." + kind.split(".")[1]))
    os.mkfifo(fifo)
    code, _, err = run(capsys, _argv(tmp_path, command, option, fifo))
    assert_one_line_error(code, err, option, fifo.name)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


@pytest.mark.parametrize("command, option, kind", OUTPUTS[:1] + OUTPUTS[3:6],
                         ids=IDS[:1] + IDS[3:6])
def test_device_node_is_never_replaced(tmp_path, capsys, no_long_work, command, option, kind):
    dev = tmp_path / ("null." + kind.split(".")[1])
    try:  # a character device like the null device, made here (needs root)
        os.mknod(dev, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    except PermissionError:
        pytest.skip("creating a device node needs root")
    code, _, err = run(capsys, _argv(tmp_path, command, option, dev))
    assert_one_line_error(code, err, option, "not a regular file")
    assert stat.S_ISCHR(os.lstat(dev).st_mode)


@pytest.mark.parametrize("argv", [SWEEP + ["--out", ""], SWEEP + ["--checkpoint", ""],
                                  SWEEP + ["--plot", ""], DESIGN + ["--urdf", ""],
                                  DESIGN + ["--plot", ""], FEAS + ["--plot", ""],
                                  ["reproduce", "--quick", "--only", "III.A", "--out", ""]],
                         ids=["sweep-out", "sweep-checkpoint", "sweep-plot", "design-urdf",
                              "design-plot", "feasibility-plot", "reproduce-out"])
def test_empty_output_path_is_refused(capsys, no_long_work, argv):
    code, _, err = run(capsys, argv)
    assert_one_line_error(code, err, "must not be empty")


def test_symlink_is_written_through_and_mode_is_kept(tmp_path, capsys):
    real = tmp_path / "real.json"
    real.write_text("{}")
    real.chmod(0o600)
    link = tmp_path / "link.json"
    link.symlink_to(real.name)
    code, _, err = run(capsys, SWEEP + ["--out", link])
    assert code == 0, err
    assert link.is_symlink() and os.readlink(link) == real.name
    assert json.loads(real.read_text())["parameters"]["designs"] == 15
    assert stat.S_IMODE(real.stat().st_mode) == 0o600
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.json", "real.json"]


def test_symlink_to_a_fifo_is_refused(tmp_path, capsys, no_long_work):
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "out.json").symlink_to("fifo")
    code, _, err = run(capsys, SWEEP + ["--out", tmp_path / "out.json"])
    assert_one_line_error(code, err, "--out", "not a regular file")
    assert stat.S_ISFIFO(os.lstat(tmp_path / "fifo").st_mode)


def test_existing_file_keeps_its_mode(tmp_path):
    target = tmp_path / "a.txt"
    target.write_text("old")
    target.chmod(0o640)
    write_text_atomic(target, "new")
    assert target.read_text() == "new" and stat.S_IMODE(target.stat().st_mode) == 0o640


def test_atomic_path_never_touches_the_umask(tmp_path, monkeypatch):
    old = os.umask(0o027)
    try:
        def no_umask(mask):
            raise AssertionError("atomic_path changed the process umask")

        monkeypatch.setattr(os, "umask", no_umask)
        write_text_atomic(tmp_path / "b.txt", "x")
    finally:
        monkeypatch.undo()
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "b.txt").stat().st_mode) == 0o640


def test_atomic_path_refuses_a_folder_target(tmp_path):
    (tmp_path / "d").mkdir()
    with pytest.raises(ValueError, match="not a regular file"):
        with atomic_path(tmp_path / "d"):
            pass
    assert (tmp_path / "d").is_dir()


def test_read_only_filesystem_is_one_line(tmp_path, capsys, monkeypatch):
    """EROFS at the final rename: one line, and the result is kept where it says."""
    real_replace = os.replace

    def replace(src, dst, **kw):
        if str(dst).endswith("out.json"):
            raise OSError(errno.EROFS, "Read-only file system", str(dst))
        return real_replace(src, dst, **kw)

    monkeypatch.setattr(os, "replace", replace)
    code, _, err = run(capsys, SWEEP + ["--out", tmp_path / "out.json"])
    line = assert_one_line_error(code, err, "--out", "Read-only file system", "kept in")
    kept = Path(line.rsplit("kept in ", 1)[1].split()[0].rstrip(";,"))
    assert json.loads(kept.read_text())["parameters"]["designs"] == 15
    kept.unlink()
    assert not (tmp_path / "out.json").exists()


@pytest.mark.parametrize("exc", [OSError(errno.ENOSPC, "No space left on device"),
                                 OSError(errno.EROFS, "Read-only file system"),
                                 FileExistsError(errno.EEXIST, "File exists"),
                                 NotADirectoryError(errno.ENOTDIR, "Not a directory")])
def test_every_oserror_of_a_writer_is_one_line(tmp_path, capsys, monkeypatch, exc):
    def fail(*args, **kwargs):
        raise exc

    monkeypatch.setattr(outputs.os, "replace", fail)
    code, _, err = run(capsys, DESIGN + ["--urdf", tmp_path / "r.urdf"])
    assert_one_line_error(code, err, "r.urdf")
