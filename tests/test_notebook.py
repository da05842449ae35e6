"""The notebooks run from top to bottom in a fresh kernel (nbclient) with no error cell, and
records show themselves there (issue 21 §4).

- docs/tutorial.ipynb: its design output renders (the HTML that Jupyter shows is drawn in
  headless Chromium and the screenshot is not blank).
- tests/notebooks/records.ipynb: every front-door record (isotropic design, Jacobian
  analysis, realized robot, analysis of configurations, sweep, failure-tolerant workspace,
  task evaluation, limit optimization, family study) shows an HTML table of its headline
  numbers and a one-line ``repr`` with the same numbers.
"""

from __future__ import annotations

import html
import os
import re
from pathlib import Path

import numpy as np
import pytest

nbformat = pytest.importorskip("nbformat", reason="needs pip install ftdesign[test]")
nbclient = pytest.importorskip("nbclient", reason="needs pip install ftdesign[test]")

NOTEBOOK = Path(__file__).resolve().parent.parent / "docs" / "tutorial.ipynb"
RECORDS = Path(__file__).resolve().parent / "notebooks" / "records.ipynb"
#: Seconds a cell may take.
CELL_TIMEOUT_S = 300


def _execute(path, work):
    pytest.importorskip("ipykernel", reason="needs pip install ftdesign[notebook]")
    nb = nbformat.read(path, as_version=4)
    env = {"MPLBACKEND": "Agg"}
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        client = nbclient.NotebookClient(nb, timeout=CELL_TIMEOUT_S, kernel_name="python3",
                                         allow_errors=False,
                                         resources={"metadata": {"path": str(work)}})
        client.execute()
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return nb


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    work = tmp_path_factory.mktemp("notebook")
    return _execute(NOTEBOOK, work), work


def test_notebook_runs_without_error_cells(executed):
    nb, work = executed
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.output_type == "error"]
    assert not errors, errors
    for name in ("arm.urdf", "arm.xml", "arm.html"):
        assert (work / name).is_file(), name
    # the last cell: the MJCF read back through pinocchio has the designed Jacobian
    last = nb.cells[-1].outputs[-1]["data"]["text/plain"]
    assert float(last.removeprefix("np.float64(").rstrip(")")) < 1e-9
    isotropic = next(c for c in nb.cells if c.cell_type == "code"
                     and "ft.isotropic_design(" in c.source)
    assert "<b>isotropic design</b>" in _html_output(isotropic)


def _html_output(cell):
    for o in cell.get("outputs", []):
        if o.output_type == "execute_result" and "text/html" in o.get("data", {}):
            return o["data"]["text/html"]
    raise AssertionError(f"cell has no HTML output: {cell.source[:60]!r}")


def test_design_output_renders(executed, tmp_path):
    from tests.cli.test_reproduce_quick import screenshot

    nb, _ = executed
    cell = next(c for c in nb.cells if c.cell_type == "code"
                and c.source.strip().endswith("robot") and "realize_planar" in c.source)
    html = _html_output(cell)
    assert "DH table" in html and "<svg" in html
    page = tmp_path / "design-output.html"
    page.write_text(f"<!DOCTYPE html><html><body>{html}</body></html>")
    img = screenshot(page, tmp_path / "design-output.png", 700)
    assert float(np.std(img[..., :3])) > 0.02, "the rendered design output is blank"
    print(f"\nrendered design output: {tmp_path / 'design-output.png'}")
    analysis = next(c for c in nb.cells if c.cell_type == "code"
                    and c.source.strip().endswith("\nw"))
    shown = _html_output(analysis)
    assert "2000 configurations" in shown and "fault tolerance F" in shown  # table, histogram


# --- every record shows itself (tests/notebooks/records.ipynb) -----------------------------

#: Per record cell, in order: the class, a ``key=value`` of its repr whose value the HTML
#: shows too, and a phrase of the HTML.
RECORD_CELLS = [
    ("IsotropicDesign", "fault_tolerance", "null-space row norm"),
    ("FaultToleranceAnalysis", "fault_tolerance", "after 1 joint(s) lock"),
    ("RobotDesign", "kind", "DH table"),
    ("WorkspaceAnalysis", None, "300 configurations"),
    ("SweepResult", "best objective", "best designs"),
    ("FailureTolerantWorkspace", "pre_failure_area", "|W(A)|"),
    ("TaskEvaluation", "task_probability", "task points"),
    ("LimitOptimization", "value", "starts"),
    ("FamilyStudy", "recommended", "ranking by R"),
    ("TaskCompletion", "probability", "completion fraction"),
]


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    nb = _execute(RECORDS, tmp_path_factory.mktemp("records"))
    return [c for c in nb.cells if c.cell_type == "code"]


def _result(cell):
    out = [o for o in cell.get("outputs", []) if o.output_type == "execute_result"]
    assert len(out) == 1, f"cell shows no record: {cell.source[:60]!r}"
    return out[0]["data"]


@pytest.mark.slow
def test_every_record_shows_a_table_and_a_short_repr(records):
    errors = [o for c in records for o in c.get("outputs", []) if o.output_type == "error"]
    assert not errors, errors
    assert len(records) == len(RECORD_CELLS)
    for cell, (name, key, phrase) in zip(records, RECORD_CELLS, strict=True):
        data = _result(cell)
        text, shown = data["text/plain"], data.get("text/html", "")
        assert text.startswith(f"{name}(") and "\n" not in text and len(text) < 240, text
        assert "<table>" in shown and "<script" not in shown, (name, shown[:200])
        assert html.escape(phrase) in shown or phrase in shown, (name, phrase)
        if key is not None:
            value = re.search(rf"{key}=('[^']*'|[^,)\s]+)", text).group(1).strip("'")
            assert html.escape(value) in shown, (name, key, value)


@pytest.mark.slow
def test_record_numbers_are_the_records_own(records):
    """The numbers a notebook shows are those of the same record built here."""
    import ftdesign as ft

    design = ft.isotropic_design(2, [0.1, 0.1, 0.2])
    text = _result(records[0])["text/plain"]
    assert f"fault_tolerance={design.fault_tolerance:.4g}" in text
    assert f"worst_case={design.post_failure_sigma_min.min():.4g}" in text
    shown = _result(records[0])["text/html"]
    for s in design.post_failure_sigma_min:
        assert f"<td>{s:.4g}</td>" in shown
    reliability = _result(records[5])["text/html"]
    assert reliability.count('src="data:image/png;base64,') == 1  # the planar map
