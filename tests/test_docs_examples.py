"""The Python examples of README.md and docs/tutorial.md run, as written."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import pytest

ROOT = Path(__file__).resolve().parents[1]


def python_blocks(path: Path) -> str:
    return "\n".join(re.findall(r"```python\n(.*?)```", path.read_text(), re.S))


@pytest.mark.parametrize("name", ["README.md", "docs/tutorial.md"])
def test_examples_run(name, capsys):
    matplotlib.use("Agg")
    code = python_blocks(ROOT / name)
    assert code.strip(), f"{name} has no python example"
    exec(compile(code, name, "exec"), {"__name__": "__docs__"})
    assert capsys.readouterr().out  # the examples print what they show
