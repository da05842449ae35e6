"""Acceptance of the reproduction report: ``ftdesign reproduce --out tmp --quick``.

The quick run is made once (module fixture) with the real sections, then checked:

- it completes, every row passes and every published result and figure of the paper is
  covered (rows and figures of the report are matched with the reading notes' table by
  :mod:`ftdesign.report.coverage`);
- every row states its tolerance. **Quick mode tolerances**: quick mode only coarsens
  resolutions (grids, sample counts, iterations); the tolerance each row is judged by is
  the one printed in its ``tolerance`` column (``results.json`` and the summary table), and
  :func:`test_quick_rows_state_their_tolerances` prints them all (``pytest -s``). Exact
  constructions are compared to about 1e-12, printed two-digit values to their rounding
  error, and sampled quantities to the resolution of their grid;
- every figure passes :func:`ftdesign.report.lint_figure` (titles, axis labels, legends,
  no overlapping text);
- headless Chromium renders ``report.html`` with every image decoded, its summary table has
  as many rows as ``results.json``, and a screenshot is taken and is not blank.

Chromium (Debian package ``chromium``) is installed by ``.ci/run``. Without it the browser
tests FAIL with a message saying so, unless ``FTDESIGN_SKIP_BROWSER=1`` is set explicitly.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

import ftdesign.report.build as build
from ftdesign.cli.main import main
from ftdesign.report import row_close
from tests.report.test_build import complete_sections, fake_section, passing_row

#: CPU seconds the quick report may take in total: a guard against a runaway section, not
#: a benchmark. A warm run takes about 45 CPU seconds on a 2-core machine; a fresh machine
#: also compiles every numba kernel once (its cache is empty), which took CI to 68 s. CPU
#: rather than wall-clock time, so that a loaded machine (or pytest-xdist's other worker)
#: does not fail the test.
QUICK_BUDGET_CPU_S = 120
#: Browser time-outs, seconds.
BROWSER_TIMEOUT_S = 120
#: Viewport width of the screenshot, CSS pixels; its height is the page height (capped).
SCREENSHOT_WIDTH = 1280
SCREENSHOT_MAX_HEIGHT = 32000

CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--hide-scrollbars",
                  "--mute-audio")

#: Injected into a copy of the page: after load, records what the browser decoded.
PROBE = """<script>
window.addEventListener('load', () => {
  const imgs = [...document.images];
  const ok = imgs.filter(i => i.complete && i.naturalWidth > 0).length;
  const m = document.createElement('div');
  m.id = 'ftdesign-probe';
  m.dataset.images = imgs.length;
  m.dataset.decoded = ok;
  m.dataset.summaryRows = document.querySelectorAll('#summary-table > tbody > tr').length;
  m.dataset.failRows = document.querySelectorAll('#summary-table > tbody > tr.fail').length;
  m.dataset.height = document.documentElement.scrollHeight;
  m.dataset.width = document.documentElement.scrollWidth;
  document.body.appendChild(m);
});
</script>"""


# --------------------------------------------------------------------------- browser


def chromium_binary() -> str:
    """The Chromium executable, or a failing test that says how to get one."""
    if os.environ.get("FTDESIGN_SKIP_BROWSER") == "1":
        pytest.skip("FTDESIGN_SKIP_BROWSER=1: browser rendering explicitly skipped")
    for name in (os.environ.get("FTDESIGN_CHROMIUM"), "chromium", "chromium-browser",
                 "google-chrome"):
        if name and shutil.which(name):
            return shutil.which(name)
    pytest.fail("headless Chromium is needed to check report.html but was not found: "
                "install the Debian package 'chromium' (.ci/run does), point "
                "FTDESIGN_CHROMIUM at a binary, or set FTDESIGN_SKIP_BROWSER=1 to skip")


def _chromium(args: list[str]) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory(prefix="ftdesign-chromium-") as profile:
        cmd = [chromium_binary(), *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=BROWSER_TIMEOUT_S,
                              check=False)


def probe_page(html_path: Path) -> dict[str, int]:
    """Load the page in headless Chromium and return what it decoded and counted."""
    probe = html_path.with_name(".probe-" + html_path.name)
    probe.write_text(html_path.read_text().replace("</body>", PROBE + "</body>"))
    try:
        res = _chromium([f"--window-size={SCREENSHOT_WIDTH},900", "--virtual-time-budget=10000",
                         "--dump-dom", probe.as_uri()])
    finally:
        probe.unlink()
    m = re.search(r'<div id="ftdesign-probe"([^>]*)>', res.stdout)
    assert m, f"Chromium did not render the page (exit {res.returncode}): {res.stderr[-800:]}"
    attrs = dict(re.findall(r'data-([a-z-]+)="(\d+)"', m.group(1)))
    return {k: int(v) for k, v in attrs.items()}


def screenshot(html_path: Path, png: Path, height: int) -> np.ndarray:
    """Screenshot of the whole page (width SCREENSHOT_WIDTH), as an RGB(A) array."""
    from matplotlib.image import imread

    height = min(max(height, 600), SCREENSHOT_MAX_HEIGHT)
    res = _chromium([f"--window-size={SCREENSHOT_WIDTH},{height}", f"--screenshot={png}",
                     html_path.as_uri()])
    assert png.is_file(), f"no screenshot (exit {res.returncode}): {res.stderr[-800:]}"
    return imread(png)


def check_rendered(out: Path) -> dict[str, int]:
    """Render out/report.html; assert images decoded and table rows; screenshot it."""
    doc = json.loads((out / "results.json").read_text())
    seen = probe_page(out / "report.html")
    n_figs = sum(len(s["figures"]) for s in doc["sections"])
    assert seen["images"] == n_figs, seen
    assert seen["decoded"] == seen["images"], f"images not decoded: {seen}"
    assert seen["summary-rows"] == len(doc["rows"]), seen
    assert seen["fail-rows"] == sum(not r["passed"] for r in doc["rows"]), seen
    assert seen["width"] <= SCREENSHOT_WIDTH, f"page wider than the window: {seen}"
    img = screenshot(out / "report.html", out / "report-screenshot.png", seen["height"])
    assert img.shape[1] == SCREENSHOT_WIDTH
    assert float(np.std(img[..., :3])) > 0.02, "the screenshot is blank"
    return seen


# --------------------------------------------------------------------------- the quick run


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """``ftdesign reproduce --out tmp --quick``, run once: (folder, exit code, doc, CPU s)."""
    out = tmp_path_factory.mktemp("reproduce-quick")
    t0 = time.process_time()
    code = main(["reproduce", "--out", str(out), "--quick"])
    seconds = time.process_time() - t0
    doc = json.loads((out / "results.json").read_text())
    return out, code, doc, seconds


def _failures(doc) -> str:
    lines = [f"{r['section']} {r['where']}: {r['item']}: paper {r['paper']}, ftdesign "
             f"{r['computed']}, gap {r['gap']}, tolerance {r['tolerance']}"
             for r in doc["rows"] if not r["passed"]]
    lines += [f"{e['status']} {e['kind']} {e['where']}" for e in doc["coverage"] if not e["ok"]]
    lines += [f"section {s['section']} raised:\n{s['error']}" for s in doc["sections"]
              if s["error"]]
    return "\n".join(lines)


def test_quick_report_completes_and_every_row_passes(quick):
    out, code, doc, seconds = quick
    for name in ("report.html", "report.md", "results.json"):
        assert (out / name).is_file()
    assert doc["rows"], "the report has no rows"
    assert all(r["passed"] for r in doc["rows"]), _failures(doc)
    assert code == 0 and doc["passed"], _failures(doc)
    assert seconds < QUICK_BUDGET_CPU_S, f"quick mode took {seconds:.1f} CPU seconds"


def test_quick_report_covers_every_published_result_and_figure(quick):
    """Every published result has passing rows; every figure is drawn, or (figures only)
    declared skipped in quick mode by its section (``SectionResult.figures_skipped``)."""
    _, _, doc, _ = quick
    missing = [f"{e['kind']} {e['where']}: {e['status']}" for e in doc["coverage"]
               if not (e["status"] == "pass" or (e["kind"] == "figure"
                                                 and e["status"] == "skipped (quick)"))]
    assert not missing, "\n".join(missing)


def test_quick_rows_state_their_tolerances(quick):
    _, _, doc, _ = quick
    for r in doc["rows"]:
        print(f"{r['section']:8} {r['where']:24} {r['tolerance']:20} {r['item']}")
        assert r["tolerance"].strip(), f"row without a tolerance: {r}"


def test_quick_figures_exist_and_are_readable(quick):
    out, _, doc, _ = quick
    figures = [f for s in doc["sections"] for f in s["figures"]]
    assert figures
    for f in figures:
        assert (out / f["png"]).is_file() and (out / f["svg"]).is_file()
    problems = [f"{f['name']}: {w}" for f in figures for w in f["warnings"]]
    assert not problems, "\n".join(problems)


def test_quick_report_renders_in_chromium(quick):
    out, _, doc, _ = quick
    seen = check_rendered(out)
    drawn = sum(e["kind"] == "figure" and e["status"] == "pass" for e in doc["coverage"])
    assert seen["images"] >= drawn  # at least one image per drawn figure of the paper


def test_failing_report_renders_its_failures(tmp_path, monkeypatch):
    """A report with a failing row, a crashed section and a missing result still renders,
    and the failing rows are marked as such in the browser."""
    mods = complete_sections(cheap=True)[:2] + [
        fake_section("IV", 60, [passing_row("IV", "Fig. 4")], [("f4", "Fig. 4")],
                     cheap=True),
        fake_section("III.D", 50, crash=RuntimeError("deliberate")),
    ]
    mods[1] = fake_section("III.C", 40, [row_close("III.C", "eq. (24)", "x", 1.0, 1.5, 0.1)])
    monkeypatch.setattr(build, "discover_sections", lambda: sorted(mods, key=lambda m: m.ORDER))
    assert main(["reproduce", "--out", str(tmp_path)]) == 1
    seen = check_rendered(tmp_path)
    assert seen["fail-rows"] == 2
