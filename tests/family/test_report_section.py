"""The report section "Beyond the paper: optimal families" (quick mode) and docs/family.md."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import pytest

from ftdesign.report.core import ReportContext
from ftdesign.report.sections import s6_family

pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

ROOT = Path(__file__).resolve().parents[2]


def test_section_quick(tmp_path):
    res = s6_family.run(ReportContext(out_dir=tmp_path, mode="quick"))
    assert res.section == "V.B" and s6_family.ORDER > 70
    assert res.rows and all(r.passed for r in res.rows)
    counts = [r for r in res.rows if "distinct robots" in r.item]
    assert [r.computed for r in counts] == ["4", "4"]
    assert all(r.where == "beyond the paper" for r in res.rows)
    assert {f.where for f in res.figures} == {"beyond the paper"}  # covers no paper figure
    for f in res.figures:
        assert (tmp_path / f.png).is_file() and (tmp_path / f.svg).is_file()
        assert not f.warnings, (f.name, f.warnings)
    assert "Do members with equal local fault tolerance differ globally?" in res.text
    assert "| rank | member | R |" in res.text  # the ranking table of the Fig. 1(a) family


def test_docs_python_example_runs(capsys):
    matplotlib.use("Agg")
    text = (ROOT / "docs" / "family.md").read_text()
    code = "\n".join(re.findall(r"```python\n(.*?)```", text, re.S))
    assert code.strip()
    exec(compile(code, "docs/family.md", "exec"), {"__name__": "__docs__"})
    out = capsys.readouterr().out
    assert "'robots': 4" in out and "| rank |" in out
