"""The Python examples of docs/velocity.md run as written (in a temporary folder, with 2,000
of the figure's 20,000 configurations)."""

from __future__ import annotations

import re
from pathlib import Path

from tests._extras import needs_example_robots

DOC = Path(__file__).resolve().parents[2] / "docs" / "velocity.md"


@needs_example_robots
def test_velocity_page_examples_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for block in re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S):
        block = block.replace("size=(20000, 7)", "size=(2000, 7)")
        exec(compile(block, str(DOC), "exec"), {"__name__": "__docs__"})
    assert (tmp_path / "planar3r_polytopes.png").stat().st_size > 0
    assert (tmp_path / "panda_Fv_vs_F.png").stat().st_size > 0
