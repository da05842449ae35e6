"""The help screens: what they say, and what they cost.

- ``--robot`` (robot kind) and ``--task`` (task preset): both help texts say how they relate.
- ``ftdesign --help``, ``--version`` and ``ftdesign COMMAND --help`` start at once: run in a
  fresh interpreter, they import none of the heavy libraries (issue 21, section 2).
"""

from __future__ import annotations

import json
import subprocess
import sys

import click
import pytest

from ftdesign.cli.main import COMMANDS, cli, main
from ftdesign.kinematics.task import ROBOT_KINDS, TASK_PRESETS


@pytest.mark.parametrize("command", ["design", "analyze"])
def test_help_maps_each_robot_kind_to_its_task(capsys, command):
    assert main([command, "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for kind, task in ROBOT_KINDS.items():
        assert task in TASK_PRESETS
        assert f"{kind} -> {task}" in text, (command, kind)


def test_choices_come_from_the_task_module(capsys):
    assert main(["design", "--help"]) == 0
    assert f"[{'|'.join(ROBOT_KINDS)}]" in capsys.readouterr().out
    assert main(["analyze", "--help"]) == 0
    assert f"[{'|'.join(TASK_PRESETS)}]" in capsys.readouterr().out


#: What a help or version screen must never import (each costs 0.1 s to seconds).
HEAVY = ("matplotlib", "scipy", "numba", "pinocchio", "mujoco")

_PROBE = """
import contextlib, io, json, sys
from ftdesign.cli.main import main
with contextlib.redirect_stdout(io.StringIO()) as out:
    code = main(sys.argv[1:])
print(json.dumps({"code": code, "out": out.getvalue(),
                  "modules": sorted({m.split(".")[0] for m in sys.modules})}))
"""


def _run_fresh(*args: str) -> dict:
    """``ftdesign ARGS`` in a fresh interpreter: exit code, stdout, top-level modules."""
    proc = subprocess.run([sys.executable, "-c", _PROBE, *args], capture_output=True,
                          text=True, timeout=60, check=True)
    return json.loads(proc.stdout)


@pytest.mark.parametrize("args", [["--help"], ["--version"], ["-h"]])
def test_top_level_help_and_version_import_no_numpy(args):
    run = _run_fresh(*args)
    assert run["code"] == 0
    assert run["out"].strip()
    loaded = set(run["modules"])
    assert loaded.isdisjoint({*HEAVY, "numpy", "rich"}), sorted(loaded & {*HEAVY, "numpy"})
    if args == ["--help"]:
        for name in COMMANDS:  # every command is listed, none was imported for it
            assert f"  {name}  " in run["out"]


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_command_help_imports_no_heavy_library(command):
    run = _run_fresh(command, "--help")
    assert run["code"] == 0
    assert f"Usage: ftdesign {command}" in run["out"]
    assert set(run["modules"]).isdisjoint(HEAVY), sorted(set(run["modules"]) & set(HEAVY))


def test_the_checker_sees_a_heavy_import():
    """The probe reports modules that a command really imports (it would catch a regression)."""
    run = _run_fresh("jacobian", "--task-dim", "2", "--probabilities", "1", "1", "1")
    assert run["code"] == 0
    assert "numpy" in run["modules"]


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_listed_summary_is_the_commands_own(name):
    """The summaries ``--help`` lists without importing are what each command would say."""
    command = cli.commands[name]
    for limit in (30, 45, 60, 80, 120, 400):
        assert click.utils.make_default_short_help(COMMANDS[name][2], limit) == \
            command.get_short_help_str(limit), (name, limit)


def test_version_is_the_installed_one(capsys):
    import ftdesign

    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"ftdesign, version {ftdesign.__version__}\n"
