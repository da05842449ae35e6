"""Shared helpers of the robustness suite: run the CLI in process, snapshot folders."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from ftdesign.cli.main import main

#: An error line (prefix included) is at most this long: one line of a wide terminal.
ERROR_LINE_LIMIT = 240


def run(capsys, argv: list[str]) -> tuple[int, str, str]:
    """Run ``ftdesign argv`` in this process; (exit code, stdout, stderr)."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code: int, err: str, *needles: str) -> str:
    """Exit code 2, one ``ftdesign: error:`` line of at most ERROR_LINE_LIMIT characters."""
    lines = err.strip().splitlines()
    assert code == 2, (code, err)
    assert len(lines) == 1, err
    assert lines[0].startswith("ftdesign: error: "), err
    assert len(lines[0]) <= ERROR_LINE_LIMIT, (len(lines[0]), lines[0])
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


def snapshot(folder: Path) -> dict[str, tuple]:
    """Every entry under ``folder``: kind, mode, size, mtime and content of regular files."""
    out: dict[str, tuple] = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = Path(root) / name
            st = os.lstat(p)
            data = p.read_bytes() if stat.S_ISREG(st.st_mode) else None
            out[str(p.relative_to(folder))] = (stat.S_IFMT(st.st_mode), stat.S_IMODE(st.st_mode),
                                              st.st_size, st.st_mtime_ns, data)
    return out
