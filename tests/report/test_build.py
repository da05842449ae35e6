"""The report framework: building, coverage of the paper, rendering and figure checks.

These tests use small fake sections (no science) so that they are fast and can fail on
purpose; the real sections are run in ``tests/cli/test_reproduce_quick.py``.
"""

from __future__ import annotations

import json
import re
import types
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure

import ftdesign.report.build as build
from ftdesign.report import (
    PAPER_FIGURES,
    PUBLISHED_RESULTS,
    FigureRef,
    ReportContext,
    ResultRow,
    SectionResult,
    build_report,
    coverage,
    lint_figure,
    row_close,
    select_sections,
)
from ftdesign.report._format import gap_text
from ftdesign.report.coverage import section_matches
from ftdesign.report.render_html import markdown_to_html

# --------------------------------------------------------------------------- fakes


def clean_figure(title: str = "a clean figure") -> Figure:
    fig = Figure(figsize=(4, 3))
    ax = fig.subplots()
    x = np.linspace(0, 1, 20)
    ax.plot(x, x, label="equal p")
    ax.plot(x, x**2, label="joint 1")
    ax.set_xlabel("l1 (normalized length)")
    ax.set_ylabel("sigma_min")
    ax.set_title(title)
    ax.legend()
    return fig


def cheap_figure(ctx: ReportContext, name: str, where: str) -> FigureRef:
    """A figure reference with tiny valid PNG and SVG files, without matplotlib."""
    from PIL import Image

    ctx.figure_dir.mkdir(parents=True, exist_ok=True)
    Image.new("RGB", (40, 30), (200, 220, 240)).save(ctx.figure_dir / f"{name}.png")
    (ctx.figure_dir / f"{name}.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg'/>")
    return FigureRef(name, f"cheap figure {name}", f"figures/{name}.png",
                     f"figures/{name}.svg", where=where)


def fake_section(sid: str, order: int, rows=(), figures=(), crash: Exception | None = None,
                 returns=None, cheap: bool = False):
    """A section module: ``rows`` are ResultRows, ``figures`` (name, where) pairs, drawn
    with matplotlib unless ``cheap``."""
    mod = types.ModuleType(f"fake_section_{sid.replace('.', '_')}")
    mod.SECTION_ID, mod.TITLE, mod.ORDER = sid, f"Fake section {sid}", order
    calls = []

    def run(ctx: ReportContext):
        calls.append(ctx)
        ctx.progress(1, 2)
        if crash is not None:
            raise crash
        if returns is not None:
            return returns
        figs = [cheap_figure(ctx, name, where) if cheap else
                ctx.save_figure(clean_figure(), name, f"fake figure {name}", where=where)
                for name, where in figures]
        ctx.progress(2, 2)
        return SectionResult(sid, mod.TITLE, text="Some `text`.", rows=list(rows),
                             figures=figs, parameters={"grid": 0.02, "n": 5})

    mod.run = run
    mod.calls = calls
    return mod


def passing_row(section: str, where: str, item: str = "value") -> ResultRow:
    return row_close(section, where, item, [1.0, 2.0], [1.0, 2.0 + 1e-13], 1e-12)


def complete_sections(cheap: bool = True):
    """Fake sections that cover every published result and figure, all passing; the
    figures are drawn with matplotlib unless ``cheap``."""
    rows = [passing_row(p.section, p.where.split(", ", 1)[1]) for p in PUBLISHED_RESULTS]
    figs = [(f"fig{f.number}", f.label) for f in PAPER_FIGURES]
    return [fake_section("III.B", 30, rows[:2], figs[:2], cheap=cheap),
            fake_section("III.C", 40, rows[2:3], cheap=cheap),
            fake_section("III.D", 50, rows[3:4], figs[2:3], cheap=cheap),
            fake_section("IV", 60, rows[4:], figs[3:], cheap=cheap)]


@pytest.fixture(scope="module")
def complete(tmp_path_factory):
    """A report of fake sections covering the whole paper, built once: (folder, doc)."""
    out = tmp_path_factory.mktemp("complete")
    mods = complete_sections(cheap=False)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(build, "discover_sections", lambda: mods)
        doc = build_report(out, mode="quick", seed=3)
    return out, doc


@pytest.fixture
def install(monkeypatch):
    """Replace the discovered sections by the given fake ones."""

    def _install(mods):
        monkeypatch.setattr(build, "discover_sections",
                            lambda: sorted(mods, key=lambda m: m.ORDER))
        return mods

    return _install


# --------------------------------------------------------------------------- building


def test_complete_report_passes_and_writes_all_files(complete):
    tmp_path, doc = complete
    assert doc["passed"] is True
    for name in ("report.html", "report.md", "results.json"):
        assert (tmp_path / name).is_file()
    for f in PAPER_FIGURES:
        assert (tmp_path / "figures" / f"fig{f.number}.png").is_file()
        assert (tmp_path / "figures" / f"fig{f.number}.svg").is_file()
    on_disk = json.loads((tmp_path / "results.json").read_text())
    assert on_disk["passed"] is True and len(on_disk["rows"]) == len(PUBLISHED_RESULTS)
    assert [e["status"] for e in on_disk["coverage"]] == ["pass"] * (
        len(PUBLISHED_RESULTS) + len(PAPER_FIGURES))
    env = on_disk["environment"]
    assert env["mode"] == "quick" and env["seed"] == 3 and env["numpy"] == np.__version__
    assert set(env["section run times (s)"]) == {"III.B", "III.C", "III.D", "IV"}


def test_sections_get_mode_seed_and_run_in_order(tmp_path, install):
    mods = install([fake_section("IV", 60, [passing_row("IV", "Fig. 4")]),
                    fake_section("III.B", 30, [passing_row("III.B.1", "Fig. 1")])])
    doc = build_report(tmp_path, mode="full", seed=11)
    assert [s["section"] for s in doc["sections"]] == ["III.B", "IV"]
    for m in mods:
        (ctx,) = m.calls
        assert (ctx.mode, ctx.seed, ctx.out_dir) == ("full", 11, tmp_path)


def test_failing_row_fails_report_and_keeps_its_gap(tmp_path, install):
    bad = row_close("IV", "Fig. 4", "optimal l3", 0.4, 0.43, 0.02)
    install([fake_section("IV", 60, [bad])])
    doc = build_report(tmp_path, only=["IV"])
    assert doc["passed"] is False
    (row,) = doc["rows"]
    assert row["passed"] is False and row["gap"] == pytest.approx(0.03)
    html = (tmp_path / "report.html").read_text()
    assert "class='row fail'" in html and "3.00e-02" in html and "do NOT match" in html
    assert "3.00e-02" in (tmp_path / "report.md").read_text()


def test_missing_published_result_fails_report(tmp_path, install):
    install([fake_section("IV", 60, [passing_row("IV", "Fig. 4")])])
    doc = build_report(tmp_path)
    assert doc["passed"] is False and all(r["passed"] for r in doc["rows"])
    status = {e["where"]: e["status"] for e in doc["coverage"]}
    assert status["IV, Fig. 4"] == "pass"
    assert status["IV, Fig. 5"] == "missing" and status["III.B.1, Fig. 1"] == "missing"


def test_only_marks_other_sections_not_run(tmp_path, install):
    install([fake_section("IV", 60, [passing_row("IV", f"Fig. {k}") for k in (4, 5, 6, 7)],
                          [("f4567", "Figs. 4, 5, 6 and 7")]),
             fake_section("III.B", 30, [passing_row("III.B.1", "Fig. 1")])])
    doc = build_report(tmp_path, only=["IV"])
    assert [s["section"] for s in doc["sections"]] == ["IV"]
    assert doc["passed"] is True
    status = {(e["kind"], e["where"]): e["status"] for e in doc["coverage"]}
    assert status[("result", "III.B.1, Fig. 1")] == "not run"
    assert status[("figure", "Fig. 1")] == "not run"
    assert status[("figure", "Fig. 7")] == "pass"


def test_crashing_section_is_a_failing_row_with_traceback(tmp_path, install):
    install([fake_section("III.C", 40, crash=RuntimeError("boom\nsecond line")),
             fake_section("IV", 60, [passing_row("IV", "Fig. 4")])])
    doc = build_report(tmp_path)
    assert doc["passed"] is False
    crashed = doc["sections"][0]
    assert "RuntimeError: boom" in crashed["error"]
    row = doc["rows"][0]
    assert row["passed"] is False and row["computed"] == "raised RuntimeError: boom second line"
    assert doc["rows"][1]["passed"] is True  # the next section still ran
    assert "This section raised an exception" in (tmp_path / "report.html").read_text()


@pytest.mark.parametrize("returns, match", [
    ({"rows": []}, "must return a SectionResult, got dict"),
    (SectionResult("IV", "t", rows=["not a row"]), "rows must be ResultRow"),
])
def test_malformed_section_result_is_a_failing_row(tmp_path, install, returns, match):
    install([fake_section("IV", 60, returns=returns)])
    doc = build_report(tmp_path)
    assert not doc["passed"] and match in doc["sections"][0]["error"]


def test_row_passed_beyond_its_tolerance_is_flagged(tmp_path, install):
    liar = ResultRow("IV", "Fig. 4", "l3", "0.4", "0.5", "abs 0.02", True, 0.1)
    nan = ResultRow("IV", "Fig. 4", "l3 nan", "0.4", "nan", "abs 0.02", True, float("nan"))
    honest = ResultRow("IV", "Fig. 4", "l3 ok", "0.4", "0.41", "abs 0.02", True, 0.01)
    install([fake_section("IV", 60, [liar, nan, honest])])
    doc = build_report(tmp_path)
    flagged = [r for r in doc["rows"] if r["item"].startswith("verdict of")]
    assert [r["item"] for r in flagged] == ["verdict of 'l3'", "verdict of 'l3 nan'"]
    assert not doc["passed"]


def test_progress_callbacks_per_section(tmp_path, install):
    install(complete_sections())
    seen, done = [], []

    def section_progress(sid, i, count):
        return lambda d, t: seen.append((sid, i, count, d, t))

    build_report(tmp_path, section_progress=section_progress,
                 section_done=lambda res, i, count: done.append((res.section, i, count)))
    assert ("III.B", 0, 4, 1, 2) in seen and ("IV", 3, 4, 2, 2) in seen
    assert done == [("III.B", 0, 4), ("III.C", 1, 4), ("III.D", 2, 4), ("IV", 3, 4)]


def test_build_report_validates_arguments(tmp_path, install):
    install(complete_sections())
    with pytest.raises(ValueError, match="mode must be one of quick, default, full, got 'fast'"):
        build_report(tmp_path, mode="fast")
    with pytest.raises(TypeError, match="seed must be an integer, got 1.5"):
        build_report(tmp_path, seed=1.5)
    with pytest.raises(ValueError, match=r"--only must name report sections .*got V"):
        build_report(tmp_path, only=["V"])


def test_select_sections_by_prefix():
    mods = complete_sections()
    ids = lambda only: [m.SECTION_ID for m in select_sections(mods, only)]  # noqa: E731
    assert ids(None) == ["III.B", "III.C", "III.D", "IV"]
    assert ids(["III"]) == ["III.B", "III.C", "III.D"]
    assert ids(["III.B.2"]) == ["III.B"]
    assert ids(["IV", "III.C"]) == ["III.C", "IV"]
    with pytest.raises(ValueError, match=r"got III\.E, II"):
        select_sections(mods, ["III.E", "II"])


def test_summary_rows_match_results_json(complete):
    tmp_path, doc = complete
    html = (tmp_path / "report.html").read_text()
    summary = re.search(r"<table id='summary-table'[^>]*>.*?<tbody>(.*?)</tbody>", html, re.S)
    assert summary.group(1).count("<tr ") == len(doc["rows"])
    md_rows = [line for line in (tmp_path / "report.md").read_text().splitlines()
               if re.match(r"\| \d+ \|", line)]
    assert len(md_rows) == len(doc["rows"])


def test_html_is_self_contained(complete):
    tmp_path, _ = complete
    html = (tmp_path / "report.html").read_text()
    assert html.count("src='data:image/png;base64,") == len(PAPER_FIGURES)
    assert "<script" not in html and "<link" not in html
    assert not re.search(r"src=['\"](?!data:)", html)  # every image is embedded


def test_missing_png_is_shown_not_hidden(tmp_path, install):
    class Gone(ReportContext):
        def save_figure(self, fig, name, caption, where=""):
            ref = super().save_figure(fig, name, caption, where)
            (self.out_dir / ref.png).unlink()
            return ref

    mod = fake_section("IV", 60, [passing_row("IV", "Fig. 4")], [("gone", "Fig. 4")])
    real_run = mod.run
    mod.run = lambda ctx: real_run(Gone(ctx.out_dir, ctx.mode, ctx.seed))
    install([mod])
    build_report(tmp_path)
    assert "PNG file figures/gone.png is missing or not a PNG" in (
        tmp_path / "report.html").read_text()


# --------------------------------------------------------------------------- coverage


def test_published_results_and_figures_are_complete():
    assert [p.where for p in PUBLISHED_RESULTS] == [
        "III.B.1, Fig. 1", "III.B.2, Fig. 2", "III.C, eq. (24)", "III.D.2, Fig. 3",
        "IV, Fig. 4", "IV, Fig. 5", "IV, Fig. 6", "IV, Fig. 7"]
    assert [f.number for f in PAPER_FIGURES] == [1, 2, 3, 4, 5, 6, 7]


def test_published_results_match_reading_notes():
    """The coverage table lists exactly the rows of the notes' "Published results" table."""
    notes = Path(__file__).resolve().parents[2].parent / "shared" / "paper" / "NOTES.md"
    if not notes.is_file():
        pytest.skip("the reading notes are not next to this checkout")
    text = notes.read_text().split("## Published results to reproduce", 1)[1]
    text = text.split("\n## ", 1)[0]
    wheres = [line.split("|")[1].strip() for line in text.splitlines()
              if line.startswith("| ") and not line.startswith("| where")]
    assert wheres == [p.where for p in PUBLISHED_RESULTS]


@pytest.mark.parametrize("where, number, hit", [
    ("Fig. 1", 1, True), ("Fig. 1(a)", 1, True), ("Fig. 1 (b)-(d)", 1, True),
    ("Figs. 4-7", 7, True), ("Figs. 4-7", 6, False), ("Figs. 4 and 5", 5, True), ("Figure 5(c)", 5, True),
    ("Fig. 10", 1, False), ("Fig. 12", 2, False), ("eq. (15), Fig. 1", 1, True),
    ("Fig. 2", 1, False),
])
def test_figure_patterns(where, number, hit):
    pub = next(p for p in PUBLISHED_RESULTS if p.where.endswith(f"Fig. {number}"))
    assert bool(re.search(pub.pattern, where, flags=re.IGNORECASE)) is hit


def test_coverage_requires_matching_section():
    row = passing_row("III.A", "eq. (15), Fig. 1")  # Fig. 1 in another section
    entry = coverage([row], [])[0]
    assert entry.where == "III.B.1, Fig. 1" and entry.status == "missing"
    entry = coverage([passing_row("III.B", "Fig. 1(b)")], [])[0]
    assert entry.status == "pass" and entry.rows == (0,)


def test_coverage_fails_when_a_covering_row_fails():
    rows = [passing_row("III.C", "eq. (24)"),
            row_close("III.C", "eq. (24)", "x", 1.0, 2.0, 0.1)]
    entry = coverage(rows, [])[2]
    assert entry.status == "FAIL" and entry.rows == (0, 1) and not entry.ok


def test_coverage_of_figures_uses_where_then_caption():
    figs = [FigureRef("a", "anything", "a.png", "a.svg", where="Fig. 3"),
            FigureRef("b", "Reproduces Fig. 6 of the paper", "b.png", "b.svg")]
    status = {e.where: (e.status, e.figures) for e in coverage([], figs) if e.kind == "figure"}
    assert status["Fig. 3"] == ("pass", ("a",)) and status["Fig. 6"] == ("pass", ("b",))
    assert status["Fig. 1"] == ("missing", ())


@pytest.mark.parametrize("a, b, hit", [
    ("III.B.1", "III.B", True), ("III.B", "III", True), ("III", "III", True),
    ("III.B", "III.C", False), ("IV", "I", False), ("III.BB", "III.B", False),
])
def test_section_matches(a, b, hit):
    assert section_matches(a, b) is hit and section_matches(b, a) is hit


# --------------------------------------------------------------------------- rendering


def test_markdown_subset():
    html = markdown_to_html("Para one\ncontinues `x<y`.\n\n- a **b**\n  wrapped\n- c\nafter")
    assert html == ("<p>Para one continues <code>x&lt;y</code>.</p>\n"
                    "<ul><li>a <strong>b</strong> wrapped</li><li>c</li></ul>\n<p>after</p>")
    assert "<script>" not in markdown_to_html("<script>alert(1)</script>")


def test_gap_text_never_rounds_a_gap_to_zero():
    assert gap_text(4e-300) == "4.00e-300" and gap_text(0.0) == "0"
    assert gap_text(float("inf")) == "inf" and gap_text(None) == ""


def test_html_escapes_row_text(tmp_path, install):
    row = ResultRow("IV", "Fig. 4", "<b>evil</b> & co", "<i>", "x", "abs 1", True, 0.0)
    install([fake_section("IV", 60, [row])])
    build_report(tmp_path)
    html = (tmp_path / "report.html").read_text()
    assert "&lt;b&gt;evil&lt;/b&gt; &amp; co" in html and "<b>evil</b>" not in html


# --------------------------------------------------------------------------- figures


def test_save_figure_writes_png_svg_and_records_where(tmp_path):
    ctx = ReportContext(out_dir=tmp_path)
    ref = ctx.save_figure(clean_figure(), "fig4_sweep", "caption", where="Fig. 4")
    assert (ref.png, ref.svg, ref.where, ref.warnings) == (
        "figures/fig4_sweep.png", "figures/fig4_sweep.svg", "Fig. 4", ())
    assert (tmp_path / ref.png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / ref.svg).read_text().lstrip().startswith("<?xml")


@pytest.mark.parametrize("name", ["", "../x", "a/b", ".hidden", "a\\b"])
def test_save_figure_rejects_bad_names(tmp_path, name):
    with pytest.raises(ValueError, match="figure name must be a file stem"):
        ReportContext(out_dir=tmp_path).save_figure(clean_figure(), name, "c")


def test_lint_clean_figure():
    assert lint_figure(clean_figure()) == []


def test_lint_missing_title_labels_and_legend():
    fig = Figure()
    ax = fig.subplots()
    ax.plot([0, 1], label="a")
    ax.plot([1, 0], label="b")
    assert lint_figure(fig) == ["figure has no title", "axes 1: no x-axis label",
                                "axes 1: no y-axis label",
                                "axes 1: 2 labelled curves but no legend"]


def test_lint_overlapping_ticks_and_texts():
    fig = clean_figure()
    ax = fig.axes[0]
    ax.set_xticks(np.linspace(0, 1, 60))
    warnings = lint_figure(fig)
    assert warnings[0].startswith("overlapping text: axes 1 tick")
    assert re.match(r"\.\.\. and \d+ more overlapping text pairs", warnings[3])
    fig = clean_figure()
    fig.axes[0].text(0.5, 0.5, "SAME PLACE")
    fig.axes[0].text(0.51, 0.5, "SAME PLACE")
    assert lint_figure(fig) == [
        "overlapping text: axes 1 'SAME PLACE' and axes 1 'SAME PLACE'"]


def test_lint_text_over_another_panel():
    fig = Figure(figsize=(4, 2))
    for ax in fig.subplots(1, 2):
        ax.plot([0, 1], [0, 1e6])
        ax.set(xlabel="x (m)", ylabel="a long label on y", title="t")
    assert any(w.startswith("text over another panel: axes 2") for w in lint_figure(fig))


def test_lint_exemptions_and_shared_labels():
    fig = Figure(figsize=(8, 3))
    axs = fig.subplots(1, 3, sharey=True)
    for ax in axs:
        ax.plot([0, 1], [0, 1])
        ax.set_xlabel("l1")
    axs[0].set_ylabel("F")  # shared y: one label is enough
    axs[2].set_axis_off()
    fig.suptitle("title")
    assert lint_figure(fig) == []
    row = Figure(figsize=(8, 3))
    axs = row.subplots(1, 3)  # not shared, but same limits: the left label serves the row
    for ax in axs:
        ax.plot([0, 1], [0, 1])
        ax.set(xlim=(0, 1), ylim=(0, 1), xlabel="x (m)", title="panel")
    axs[0].set_ylabel("y (m)")
    assert lint_figure(row) == []
    axs[2].set_ylim(0, 2)
    assert lint_figure(row) == ["axes 3: no y-axis label"]
    fig3d = Figure()
    ax = fig3d.add_subplot(projection="3d")
    ax.plot([0, 1], [0, 1], [0, 1])
    ax.set(title="robot", xlabel="x (m)", ylabel="y (m)")
    assert lint_figure(fig3d) == ["axes 1: no z-axis label"]


def test_lint_colorbar_needs_label():
    fig = Figure(layout="constrained")
    ax = fig.subplots()
    im = ax.imshow(np.eye(3))
    ax.set(title="F", xlabel="l1", ylabel="l2")
    fig.colorbar(im, ax=ax)
    assert lint_figure(fig) == ["axes 2: colorbar has no label"]


def test_lint_empty_figure_and_broken_check():
    assert lint_figure(Figure()) == ["figure has no axes"]
    assert lint_figure(object())[0].startswith("figure check failed: AttributeError")


# --------------------------------------------------------------------------- properties


@given(st.floats(min_value=1e-300, max_value=1e300, allow_nan=False))
def test_gap_text_round_trips_to_three_digits(g):
    text = gap_text(g)
    assert text != "0" and abs(float(text) - g) <= 5e-3 * g


def _balanced(html: str) -> list[str]:
    """Unclosed or stray tags of an HTML page (void elements excepted)."""
    from html.parser import HTMLParser

    void = {"meta", "img", "br", "hr", "link", "input", "col"}
    stack, problems = [], []

    class P(HTMLParser):
        def handle_starttag(self, tag, attrs):
            if tag not in void:
                stack.append(tag)

        def handle_endtag(self, tag):
            if not stack or stack[-1] != tag:
                problems.append(f"</{tag}> closes {stack[-1] if stack else 'nothing'}")
            else:
                stack.pop()

    P().feed(html)
    return problems + [f"<{t}> never closed" for t in stack]


def test_html_tags_are_balanced(complete, tmp_path, install):
    assert _balanced((complete[0] / "report.html").read_text()) == []
    install([fake_section("III.C", 40, crash=RuntimeError("x")),
             fake_section("IV", 60, [row_close("IV", "Fig. 4", "l3", 0.4, 0.5, 0.01)])])
    build_report(tmp_path)
    assert _balanced((tmp_path / "report.html").read_text()) == []


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["III.A", "III.B", "III.B.1", "III.C", "III.D.2",
                                           "IV"]),
                          st.sampled_from(["Fig. 1", "Fig. 3(b)", "eq. (24)", "Fig. 5(c)",
                                           "Fig. 10", "eq. (18)"]),
                          st.booleans()), max_size=8))
def test_coverage_entries_are_consistent(specs):
    rows = [ResultRow(s, w, "x", "1", "1", "abs 1", ok, 0.0 if ok else 2.0)
            for s, w, ok in specs]
    for e in coverage(rows, []):
        if e.kind == "figure":
            assert e.status == "missing"
            continue
        pub = next(p for p in PUBLISHED_RESULTS if p.where == e.where)
        expected = tuple(i for i, r in enumerate(rows) if section_matches(r.section, pub.section)
                         and re.search(pub.pattern, r.where, re.I))
        assert e.rows == expected
        assert e.status == ("missing" if not expected else
                            "pass" if all(rows[i].passed for i in expected) else "FAIL")


@pytest.mark.parametrize("mode, status, passed", [("quick", "skipped (quick)", True),
                                                  ("default", "missing", False)])
def test_declared_skipped_figures(tmp_path, install, mode, status, passed):
    mods = complete_sections()
    declared = fake_section("III.B", 30, mods[0].run(ReportContext(tmp_path / "x")).rows,
                            [("fig2", "Fig. 2")], cheap=True)
    real_run = declared.run

    def run(ctx):
        res = real_run(ctx)
        res.figures_skipped = {"Fig. 1": "drawing skipped in quick mode"}
        return res

    declared.run = run
    install([declared, *mods[1:]])
    doc = build_report(tmp_path, mode=mode)
    (entry,) = [e for e in doc["coverage"] if e["where"] == "Fig. 1"]
    assert entry["status"] == status and doc["passed"] is passed
    assert entry["reason"] == "III.B: drawing skipped in quick mode"
    assert doc["sections"][0]["figures_skipped"] == {"Fig. 1": "drawing skipped in quick mode"}
    assert "drawing skipped in quick mode" in (tmp_path / "report.html").read_text()


def test_skip_declaration_does_not_hide_a_drawn_figure():
    figs = [FigureRef("a", "c", "a.png", "a.svg", where="Fig. 1")]
    (entry,) = [e for e in coverage([], figs, skipped={"Fig. 1": "x"}, mode="quick")
                if e.where == "Fig. 1"]
    assert (entry.status, entry.reason) == ("pass", "")


def test_duplicate_section_ids_fail_and_keep_unique_anchors(tmp_path, install):
    install([fake_section("IV", 60, [passing_row("IV", "Fig. 4")]),
             fake_section("IV", 61, [passing_row("IV", "Fig. 5")])])
    doc = build_report(tmp_path, only=["IV"])
    assert not doc["passed"]
    assert [r["item"].startswith("section id unique") for r in doc["rows"]] == [
        False, False, True]
    html = (tmp_path / "report.html").read_text()
    ids = re.findall(r"<section class='paper' id='([^']+)'", html)
    assert ids == ["sec-IV", "sec-IV-2"]
