"""Issue 23 item 3 at the command line: intervals and ``--lock-refinement``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.kinematics import DHLink, DHRobot

ARM_4R = DHRobot((DHLink(0.0, np.pi / 2, 0.0), DHLink(0.5, 0.0, 0.0), DHLink(0.4, 0.0, 0.0),
                  DHLink(0.1, 0.0, 0.0)), name="4R")


def test_spatial_document_has_intervals_and_the_refinement(tmp_path, capsys):
    path = tmp_path / "arm.json"
    path.write_text(json.dumps(ARM_4R.to_dict()))
    code = main(["workspace", "--dh", str(path), "--resolution", "8", "--lock-samples", "3",
                 "--artificial-limits", "-180", "180", "-60", "60", "-180", "180", "60", "230",
                 "--lock-refinement", "2", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["details"]["lock_refinement"]["max_levels"] == 2
    for key, value in (("pre_failure_area_interval", doc["pre_failure_area"]),
                       ("ftw_area_interval", doc["ftw_area"]),
                       ("expected_tolerant_area_interval", doc["expected_tolerant_area"])):
        lo, hi = doc[key]
        assert lo <= value <= hi, key
    for (lo, hi), v in zip(doc["tolerant_area_interval"], doc["tolerant_area"], strict=True):
        assert lo <= v <= hi
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")
    from ftdesign.schemas import validate

    validate(doc)


def test_lock_refinement_is_for_spatial_arms(capsys):
    code = main(["workspace", "--links", "1", "1", "1", "--lock-refinement", "1"])
    err = capsys.readouterr().err
    assert code == 2 and "--lock-refinement is for spatial arms" in err
