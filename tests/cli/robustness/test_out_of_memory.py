"""Running out of memory: one line on stderr, exit code 2, and the options of the command
that was run that make it smaller (not a fixed list of some other command's options)."""

from __future__ import annotations

import pytest

import ftdesign.cli.main as cli_main
import ftdesign.ftw
from ftdesign.cli.main import COMMANDS, SIZE_OPTIONS, main


def test_every_command_names_its_own_size_options():
    assert set(SIZE_OPTIONS) == set(COMMANDS)


@pytest.mark.parametrize(("argv", "command"), [
    (["workspace", "--links", "1", "1", "1"], "workspace"),
    (["--no-color", "sweep", "--points", "10"], "sweep"),
    (["--version"], None),
])
def test_the_command_is_the_first_word_that_is_one(argv, command):
    assert cli_main._command_of(argv) == command


def test_a_memory_error_in_a_command_names_that_commands_options(capsys, monkeypatch):
    def exhausted(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(ftdesign.ftw, "failure_tolerant_workspace", exhausted)
    code = main(["workspace", "--links", "1", "1", "1"])
    _, err = capsys.readouterr()
    assert code == 2
    assert err.strip() == ("ftdesign: error: out of memory; make the run smaller "
                           "(--resolution or --lock-samples)")
    assert "--samples" not in err and "--points" not in err
