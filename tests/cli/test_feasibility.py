"""The 7R feasibility study from the command line."""

from __future__ import annotations

import json

from ftdesign.cli.main import main


def test_cli_json_and_plot(capsys, tmp_path):
    png = tmp_path / "f.png"
    rc = main(["feasibility-7r", "--samples", "2", "--seed", "1", "--starts", "4",
               "--nearest-starts", "1", "--json", "--plot", str(png)])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["exact"]) == 2 and png.stat().st_size > 1000


def test_cli_errors(capsys):
    assert main(["feasibility-7r", "--samples", "0"]) == 2
    assert "samples must be a positive integer" in capsys.readouterr().err
    assert main(["feasibility-7r", "--samples", "1", "--plot", "x.txt"]) == 2
    assert "--plot must name" in capsys.readouterr().err
