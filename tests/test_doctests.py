"""Run the docstring examples of every ftdesign module (numpydoc ``Examples`` sections)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil
import re

import numpy as np
import pytest

import ftdesign
from tests._extras import EXAMPLE_ROBOTS_REASON, EXTRA_OF, reason

MODULES = sorted(
    info.name
    for info in pkgutil.walk_packages(ftdesign.__path__, prefix="ftdesign.")
    if not info.name.split(".")[-1].startswith("__")
)


def missing_extra(exc: BaseException) -> str | None:
    """The skip reason when ``exc`` says that an optional extra is not installed, else None:
    a module of an extra not found, ftdesign's own "pip install 'ftdesign[EXTRA]'" message,
    or the example-robot-data files missing."""
    if isinstance(exc, ModuleNotFoundError) and (exc.name or "").split(".")[0] in EXTRA_OF:
        return reason(exc.name.split(".")[0])
    extra = re.search(r"pip install '?ftdesign\[(\w+)\]", str(exc))
    if isinstance(exc, ImportError) and extra:
        return f"needs pip install ftdesign[{extra.group(1)}]"
    if isinstance(exc, FileNotFoundError) and "example-robot-data" in str(exc):
        return EXAMPLE_ROBOTS_REASON
    return None


class _Runner(doctest.DocTestRunner):
    """Remembers why an example needed an extra that is not installed."""

    needs: str | None = None

    def report_unexpected_exception(self, out, test, example, exc_info):
        self.needs = self.needs or missing_extra(exc_info[1])
        super().report_unexpected_exception(out, test, example, exc_info)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    try:
        module = importlib.import_module(name)
    except ImportError as exc:  # an optional extra the module needs is not installed
        if missing_extra(exc):
            pytest.skip(missing_extra(exc))
        pytest.fail(f"{name} cannot be imported: {exc}")
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = _Runner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    globs = {"np": np, **vars(ftdesign)}
    for test in finder.find(module, name, globs=dict(globs, **vars(module))):
        runner.run(test)
    result = runner.summarize(verbose=False)
    if result.failed and runner.needs:  # the examples use an extra that is not installed
        pytest.skip(runner.needs)
    assert result.failed == 0, f"{result.failed} docstring example(s) failed in {name}"
