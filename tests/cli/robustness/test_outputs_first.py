"""Issue 25 item 6 (and item 13's --out): every output path of a command is checked before
anything is computed, so a refused run writes nothing; a failed write names the user's path,
never a hidden temporary file."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from ._helpers import assert_one_line_error, run, snapshot

DH = "a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n"


@pytest.mark.parametrize("figure", ["workspace_sets.png", "workspace_reliability.png"])
def test_workspace_plot_folder_checked_first(tmp_path, capsys, figure):
    (tmp_path / "pd" / figure).mkdir(parents=True)
    before = snapshot(tmp_path)
    code, out, err = run(capsys, ["workspace", "--links", 1, 1, 1, "--resolution", 16,
                                  "--plot", tmp_path / "pd", "--html", tmp_path / "w.html",
                                  "--json"])
    assert_one_line_error(code, err, "--plot", figure)
    assert out == "" and snapshot(tmp_path) == before


@pytest.mark.parametrize("figure, extra", [
    ("measure_histogram.png", []), ("workspace_map.png", []),
    ("post_failure_sigma_min.png", []),
    ("along_configurations.png", ["--configurations", "{d}/q.csv"]),
])
def test_analyze_plot_folder_checked_first(tmp_path, capsys, figure, extra):
    (tmp_path / "arm.csv").write_text(DH)
    (tmp_path / "q.csv").write_text("0,0.5,0.5\n0,1,1\n")
    (tmp_path / "pd" / figure).mkdir(parents=True)
    before = snapshot(tmp_path)
    sampled = [] if extra else ["--samples", 20]
    code, out, err = run(capsys, ["analyze", "--dh", tmp_path / "arm.csv", "--task", "planar",
                                  *sampled, *[a.format(d=tmp_path) for a in extra],
                                  "--plot", tmp_path / "pd", "--out", tmp_path / "c.npz",
                                  "--html", tmp_path / "a.html", "--json"])
    assert_one_line_error(code, err, "--plot", figure)
    assert out == "" and snapshot(tmp_path) == before


def test_the_checked_figures_are_the_written_ones(tmp_path, capsys):
    """The names checked first are exactly the files --plot writes."""
    from ftdesign.cli.analyze import ANALYZE_FIGURES
    from ftdesign.cli.workspace import WORKSPACE_FIGURES

    (tmp_path / "arm.csv").write_text(DH)
    code, _, err = run(capsys, ["analyze", "--dh", tmp_path / "arm.csv", "--task", "planar",
                                "--samples", 20, "--plot", tmp_path / "a"])
    assert code == 0, err
    assert sorted(p.stem for p in (tmp_path / "a").iterdir()) == sorted(ANALYZE_FIGURES)
    code, _, err = run(capsys, ["workspace", "--links", 1, 1, 1, "--resolution", 16,
                                "--plot", tmp_path / "w"])
    assert code == 0, err
    assert sorted(p.stem for p in (tmp_path / "w").iterdir()) == sorted(WORKSPACE_FIGURES)


@pytest.mark.skipif(not sys.platform.startswith("linux") or not Path("/proc/self").exists(),
                    reason="needs a folder nobody can create files in (Linux /proc)")
def test_out_into_an_unwritable_place_names_the_users_path(tmp_path, capsys):
    (tmp_path / "arm.csv").write_text(DH)
    target = "/proc/ftdesign-columns.npz"
    code, _, err = run(capsys, ["analyze", "--dh", tmp_path / "arm.csv", "--task", "planar",
                                "--samples", 10, "--out", target])
    line = assert_one_line_error(code, err, f"--out {target}")
    assert ".ftdesign-" not in line
