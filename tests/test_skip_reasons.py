"""A test skipped for a missing optional extra names the extra to install.

Every ``pytest.importorskip`` of the suite gives a ``reason`` that says which extra brings
the module (``"needs pip install ftdesign[urdf]"``, or ``reason(module)`` of
``tests._extras``), so that the skips listed on a base install say what to install.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
FILES = sorted(p for p in TESTS.rglob("*.py") if p.name != "test_skip_reasons.py")


def _importorskips(tree: ast.AST):
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                and node.func.attr == "importorskip"):
            yield node


def _names_the_extra(call: ast.Call) -> bool:
    reason = next((k.value for k in call.keywords if k.arg == "reason"), None)
    if isinstance(reason, ast.Constant) and isinstance(reason.value, str):
        return "ftdesign[" in reason.value
    return isinstance(reason, ast.Call) and getattr(reason.func, "id", "") == "reason"


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(TESTS)))
def test_importorskip_names_the_extra(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    bad = [f"line {c.lineno}" for c in _importorskips(tree) if not _names_the_extra(c)]
    assert not bad, (f"{path.name}: importorskip without reason='needs pip install "
                     f"ftdesign[EXTRA]' at {', '.join(bad)}")


def test_the_check_sees_a_bare_importorskip():
    call = ast.parse('pytest.importorskip("numba")').body[0].value
    named = ast.parse('pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")')
    assert not _names_the_extra(call) and _names_the_extra(named.body[0].value)
