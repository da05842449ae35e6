"""A solver that stops without converging: the CLI shows its ConvergenceWarning as one line."""

from __future__ import annotations


def test_cli_shows_a_convergence_warning_as_one_line(monkeypatch, capsys, tmp_path):
    import ftdesign.analysis.optimize as optimize
    from ftdesign.cli.main import main

    dh = tmp_path / "arm.csv"
    dh.write_text("a,alpha,d\n0.4,0,0\n0.3,0,0\n0.3,0,0\n")
    monkeypatch.setattr(optimize, "MAX_ITER_SLSQP", 1)
    code = main(["analyze", "--dh", str(dh), "--task", "planar", "--samples", "20",
                 "--optimize-pose", "0.5", "0.3", "0", "--starts", "1", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("ftdesign: warning: optimize_at_pose stopped without "
                               "converging: SLSQP converged from none of the")
    assert out.lstrip().startswith("{")
