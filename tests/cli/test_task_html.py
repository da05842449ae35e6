"""ftdesign task --html: the page of a planned path, from the command line.

The arm, the seam path and the page checks are tests/viewer/test_task_html.py's.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.cli.main import main
from tests.viewer import test_task_html as pages
from tests.viewer.test_ftw_html import assert_self_contained

LINKS, LIMITS_DEG, MAX_STEP_DEG, seam = pages.LINKS, pages.LIMITS_DEG, pages.MAX_STEP_DEG, pages.seam
case = pages.case  # the fixture


def test_cli_writes_the_page(case, tmp_path, capsys):
    path_file = tmp_path / "seam.csv"
    np.savetxt(path_file, seam(30), delimiter=",")
    page = tmp_path / "task.html"
    code = main(["task", "--links", *map(str, LINKS), "--path", str(path_file),
                 "--probabilities", "0.2", "0.3", "0.5", "--joint-limits",
                 *[str(v) for pair in LIMITS_DEG for v in pair], "--max-step",
                 str(MAX_STEP_DEG), "--self-motion-samples", "90", "--html", str(page),
                 "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["html"] == str(page)
    assert_self_contained(page)
    text = page.read_text(encoding="utf-8")
    block = text.split('id="ftdesign-task">', 1)[1].split("</script>", 1)[0]
    data = json.loads(block)
    assert data["recoverable"] == doc["recoverable"]
    assert data["probability"] == pytest.approx(doc["probability_of_completion"])


def test_cli_refuses_a_bad_page_path_before_computing(tmp_path, capsys):
    (tmp_path / "taken").mkdir()
    code = main(["task", "--links", "1", "1", "1", "--path", str(tmp_path / "missing.csv"),
                 "--html", str(tmp_path / "taken")])
    _, err = capsys.readouterr()
    assert code == 2 and "--html" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
