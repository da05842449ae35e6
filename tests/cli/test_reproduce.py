"""``ftdesign reproduce``: options, section filters, progress, JSON and exit codes.

Fake sections (from ``test_report_build``) keep these tests fast and let them fail on
purpose; the real quick run is in ``test_reproduce_quick.py``.
"""

from __future__ import annotations

import importlib.util
import json

import pytest

from ftdesign.cli.main import main
from ftdesign.report import row_close
from tests.report.test_build import complete_sections, fake_section, install  # noqa: F401


def run(capsys, *args):
    code = main(["reproduce", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_all_pass_exits_0(tmp_path, capsys, install):  # noqa: F811
    install(complete_sections()[:1])
    code, out, err = run(capsys, "--out", str(tmp_path), "--only", "III.B")
    assert code == 0, out + err
    assert out.startswith("2/2 results reproduced, 4/4 published results and figures covered")
    assert "report.html" in out
    assert "[1/1] section III.B ..." in err and "[1/1] section III.B: 2/2 rows pass" in err


def test_failing_row_exits_1_and_prints_gap(tmp_path, capsys, install):  # noqa: F811
    bad = row_close("IV", "Fig. 4", "optimal l3", 0.4, 0.43, 0.02)
    install([fake_section("IV", 60, [bad])])
    code, out, _ = run(capsys, "--out", str(tmp_path), "--only", "IV", "--quick")
    assert code == 1
    assert "FAIL IV Fig. 4: optimal l3: paper 0.4, ftdesign 0.43 (gap 0.03, tolerance abs 0.02)" \
        in out
    assert json.loads((tmp_path / "results.json").read_text())["passed"] is False


def test_crashing_section_exits_1(tmp_path, capsys, install):  # noqa: F811
    install([fake_section("III.C", 40, crash=ZeroDivisionError("division by zero"))])
    code, out, _ = run(capsys, "--out", str(tmp_path))
    assert code == 1
    assert "ftdesign raised ZeroDivisionError: division by zero" in out


def test_missing_coverage_exits_1(tmp_path, capsys, install):  # noqa: F811
    mods = complete_sections()
    mods[0] = fake_section("III.B", 30, [])
    install(mods)  # nothing covers III.B.1, III.B.2 and Figs. 1-2
    code, out, _ = run(capsys, "--out", str(tmp_path))
    assert code == 1
    assert "MISSING result III.B.1, Fig. 1:" in out and "MISSING figure Fig. 2:" in out
    assert "FAIL " not in out


def test_only_runs_the_selected_sections(tmp_path, capsys, install):  # noqa: F811
    mods = install(complete_sections())
    code, out, _ = run(capsys, "--out", str(tmp_path), "--only", "III.C", "--only", "IV",
                       "--json")
    doc = json.loads(out)
    assert [s["section"] for s in doc["sections"]] == ["III.C", "IV"]
    assert [len(m.calls) for m in mods] == [0, 1, 0, 1]
    assert code == 0
    code, out, _ = run(capsys, "--out", str(tmp_path), "--only", "III", "--json")
    assert [s["section"] for s in json.loads(out)["sections"]] == ["III.B", "III.C", "III.D"]


def test_json_is_one_document_matching_results_json(tmp_path, capsys, install):  # noqa: F811
    install(complete_sections()[:1])
    code, out, _ = run(capsys, "--out", str(tmp_path), "--only", "III.B", "--json",
                       "--seed", "7")
    doc = json.loads(out)
    assert code == 0 and doc == json.loads((tmp_path / "results.json").read_text())
    assert doc["environment"]["seed"] == 7
    assert doc["environment"]["command"].endswith("--only III.B --seed 7")


@pytest.mark.parametrize("flag, mode", [("--quick", "quick"), ("--full", "full"), (None, "default")])
def test_mode_flags(tmp_path, capsys, install, flag, mode):  # noqa: F811
    mods = install(complete_sections()[:1])
    args = ["--out", str(tmp_path), "--only", "III.B"] + ([flag] if flag else [])
    assert run(capsys, *args)[0] == 0
    assert mods[0].calls[0].mode == mode


@pytest.mark.parametrize("args, message", [
    (["--quick", "--full"], "--quick and --full exclude each other"),
    (["--only", "V"], "--only must name report sections"),
    (["--seed", "x"], "'x' is not a valid integer"),
    (["--bogus"], "No such option '--bogus'"),
])
def test_user_errors_exit_2(tmp_path, capsys, install, args, message):  # noqa: F811
    install(complete_sections())
    code, out, err = run(capsys, "--out", str(tmp_path), *args)
    assert code == 2 and out == ""
    assert err.startswith("ftdesign: error: ") and message in err
    assert len(err.strip().splitlines()) == 1


def test_out_is_a_file_exits_2(tmp_path, capsys, install):  # noqa: F811
    install(complete_sections())
    target = tmp_path / "file"
    target.write_text("x")
    code, _, err = run(capsys, "--out", str(target))
    assert code == 2 and "is a file" in err


def _needs_a_missing_extra(mod, sid: str = "V.B"):
    """``mod`` declaring an extra whose module is not installed (it must not run)."""
    mod.EXTRAS = {"urdf": ("ftdesign_no_such_module",)}
    mod.run = lambda ctx: pytest.fail(f"section {sid} ran without its extra")
    return mod


def test_section_without_its_extra_is_skipped_not_a_mismatch(tmp_path, capsys, install):  # noqa: F811
    beyond = _needs_a_missing_extra(fake_section("V.B", 80, [row_close(
        "V.B", "beyond the paper", "x", 1.0, 1.0, 0.1)]))
    install(complete_sections() + [beyond])
    code, out, err = run(capsys, "--out", str(tmp_path))
    assert code == 0, out + err
    assert "1 section(s) skipped" in out
    assert "SKIPPED V.B (Fake section V.B): skipped: needs `pip install ftdesign[urdf]`" in out
    assert "[5/5] section V.B: skipped: needs `pip install ftdesign[urdf]`" in err
    assert "FAIL" not in out and "MISSING" not in out
    doc = json.loads((tmp_path / "results.json").read_text())
    assert doc["schema"] == "ftdesign/reproduce/2" and doc["passed"] is True
    by_id = {s["section"]: s for s in doc["sections"]}
    assert by_id["V.B"]["skipped"] == "needs `pip install ftdesign[urdf]`"
    assert by_id["V.B"]["rows"] == 0 and by_id["IV"]["skipped"] is None
    assert all(r["section"] != "V.B" for r in doc["rows"])
    page = (tmp_path / "report.html").read_text()
    assert "skipped: needs <code>pip install ftdesign[urdf]</code>" in page
    assert "Section V.B skipped: needs `pip install ftdesign[urdf]` (not a mismatch)." in page
    md = (tmp_path / "report.md").read_text()
    assert "> skipped: needs `pip install ftdesign[urdf]`" in md
    if importlib.util.find_spec("jsonschema") is not None:
        from ftdesign.schemas import validate

        validate(doc)


def test_published_results_of_a_skipped_section_are_skipped_not_missing(tmp_path, capsys,
                                                                        install):  # noqa: F811
    mods = complete_sections()
    mods[0] = _needs_a_missing_extra(mods[0], "III.B")  # III.B.1, III.B.2, Figs. 1-2
    install(mods)
    code, out, err = run(capsys, "--out", str(tmp_path))
    assert code == 0, out + err
    cov = json.loads((tmp_path / "results.json").read_text())["coverage"]
    status = {e["where"]: (e["status"], e["reason"], e["ok"]) for e in cov}
    skipped = ("skipped (extra)", "needs `pip install ftdesign[urdf]`", True)
    assert status["III.B.1, Fig. 1"] == status["Fig. 2"] == skipped
    assert status["IV, Fig. 4"][0] == "pass"


def test_a_section_that_raises_for_an_undeclared_extra_still_fails(tmp_path, capsys,
                                                                   install):  # noqa: F811
    """Only a declared extra skips: an ImportError of a section is a crash, exit 1."""
    install([fake_section("V.B", 80, crash=ModuleNotFoundError("No module named 'coal'"))])
    code, out, _ = run(capsys, "--out", str(tmp_path), "--only", "V.B")
    assert code == 1 and "raised ModuleNotFoundError" in out
