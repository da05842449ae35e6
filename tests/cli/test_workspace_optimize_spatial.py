"""Issue 23 item 1 at the command line: ``workspace --optimize-limits`` for spatial arms.

The search settings are shrunk (the default search takes minutes) by replacing the default
``SpatialLimitSearch`` of the entry point; everything else is the command as typed.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.ftw import SpatialLimitSearch
from ftdesign.kinematics import DHLink, DHRobot

ARM_4R = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(0.5, 0.0, 0.0), DHLink(0.4, 0.0, 0.0),
                  DHLink(0.1, 0.0, 0.0)), name="4R")


@dataclass(frozen=True)
class _Small(SpatialLimitSearch):
    search_resolution: int = 8
    refine_resolution: int = 10
    lattice: int = 9
    popsize: int = 3
    maxiter: int = 3
    sweeps: int = 1
    lock_samples: int = 5


@pytest.fixture
def dh_file(tmp_path):
    path = tmp_path / "arm.json"
    path.write_text(json.dumps(ARM_4R.to_dict()))
    return path


def test_optimize_limits_runs_for_a_dh_arm_and_the_document_validates(dh_file, capsys,
                                                                      monkeypatch):
    monkeypatch.setattr("ftdesign.ftw.optimize.SpatialLimitSearch", _Small)
    code = main(["workspace", "--dh", str(dh_file), "--optimize-limits", "--resolution", "10",
                 "--starts", "2", "--probabilities", "0", "0", "0", "1", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    opt = doc["optimization"]
    assert opt["objective"] == "expected" and len(opt["starts"]) == 2
    assert doc["expected_tolerant_area"] == pytest.approx(opt["value"])
    lo, hi = doc["expected_tolerant_area_interval"]
    assert lo <= doc["expected_tolerant_area"] <= hi
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")
    from ftdesign.schemas import validate

    validate(doc)


def test_optimize_links_is_refused_for_a_spatial_arm(dh_file, capsys):
    code = main(["workspace", "--dh", str(dh_file), "--optimize-limits", "--optimize-links"])
    err = capsys.readouterr().err
    assert code == 2
    assert "--optimize-links is for planar arms" in err and "Traceback" not in err
