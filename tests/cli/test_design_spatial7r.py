"""ftdesign design --robot spatial: the 7R design from the command line (Section III.C)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.spatial7r import (
    ATOL_EXACT_7R,
)


def test_cli_design_spatial_json(capsys, tmp_path):
    urdf = tmp_path / "r.urdf"
    rc = main(["design", "--robot", "spatial", "--probabilities", "0.1", "0.2", "0.3", "0.4",
               "0.5", "0.6", "0.7", "--seed", "0", "--json", "--urdf", str(urdf)])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    for key in ("jacobian", "dh", "q", "base", "tool", "post_failure_sigma_min",
                "fault_tolerance", "weights", "weights_realized", "exact", "residual",
                "verification_error", "worst_case", "worst_case_possible", "objective"):
        assert key in doc
    assert doc["exact"] is True and doc["residual"] <= ATOL_EXACT_7R
    assert doc["objective"]["method"] == doc["method"] == "exact solve"
    assert doc["objective"]["value"] == doc["fault_tolerance"]
    w = np.arange(1, 8) / 28
    np.testing.assert_allclose(doc["weights"], w, atol=1e-15)
    np.testing.assert_allclose(doc["weights_realized"], w, atol=1e-15)
    assert doc["fault_tolerance"] == pytest.approx(w @ doc["post_failure_sigma_min"], abs=1e-12)
    assert doc["verification_error"] <= 1e-9 and urdf.exists()


def test_cli_design_spatial_equal_not_exact(capsys):
    rc = main(["design", "--robot", "spatial", "--probabilities"] + ["0.1"] * 7
              + ["--starts", "4", "--json"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["exact"] is False and doc["distance"] > 0.05
    assert doc["residual"] <= ATOL_EXACT_7R


@pytest.mark.parametrize("args, match", [
    (["--probabilities", "0.1", "0.1", "0.1", "0.1", "0.1", "0.1"], "more than 6 joints"),
    (["--probabilities"] + ["0.1"] * 7 + ["--sigma", "1"], "fixed at sqrt"),
    (["--probabilities"] + ["0.1"] * 7 + ["--starts", "0"], "at least 1"),
])
def test_cli_design_spatial_errors(capsys, args, match):
    rc = main(["design", "--robot", "spatial"] + args)
    assert rc == 2
    err = capsys.readouterr().err
    assert match in err and len(err.strip().splitlines()) == 1
