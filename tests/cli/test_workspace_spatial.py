"""ftdesign workspace on a spatial arm, end to end."""

from __future__ import annotations

import json

import pytest

from ftdesign.ftw.spatial import spatial_workspace
from ftdesign.interop.dh import dh_chain
from tests.ftw.test_spatial import ARM_4R


def test_command_line_runs_a_dh_arm_through_the_spatial_code(capsys, tmp_path):
    """``ftdesign workspace --dh`` reaches spatial_workspace: the document validates and
    its volumes are the library's (same defaults, same seed)."""
    pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")  # validate
    from ftdesign.cli.main import main
    from ftdesign.schemas import validate

    path = tmp_path / "arm4r.json"
    path.write_text(json.dumps(ARM_4R.to_dict()))
    code = main(["workspace", "--dh", str(path), "--resolution", "8", "--probabilities",
                 "0.1", "0.2", "0.3", "0.4", "--plot", str(tmp_path / "figs"), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    lib = spatial_workspace(dh_chain(ARM_4R), [0.1, 0.2, 0.3, 0.4], resolution=8)
    assert doc["dimension"] == 3 and doc["estimate_direction"] == "two-sided"
    assert doc["tolerant_area"] == pytest.approx(lib.tolerant_measure.tolist())
    assert doc["pre_failure_area"] == pytest.approx(lib.pre_failure_measure)
    assert [p.rsplit("/", 1)[-1] for p in doc["plots"]] == ["workspace_sets.png",
                                                            "workspace_reliability.png"]
