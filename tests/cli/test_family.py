"""``ftdesign family``: the JSON document against its schema, figures, user errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign import isotropic_jacobian
from ftdesign.cli.main import main
from ftdesign.family import FamilySettings, enumerate_family
from ftdesign.family.characterize import characterize_member
from ftdesign.realize import realize_planar
from ftdesign.schemas import validate

pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
jsonschema = pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")


@pytest.fixture(scope="module")
def design_file(tmp_path_factory):
    """The Fig. 1(c) design (joint 2 certain to fail): a family of three robots."""
    doc = realize_planar(isotropic_jacobian(2, [0, 1, 0])).to_dict()
    doc["probabilities"] = [0.0, 1.0, 0.0]
    path = tmp_path_factory.mktemp("family") / "design.json"
    path.write_text(json.dumps(doc))
    return path


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_document_follows_its_schema(capsys, design_file, tmp_path):
    code, out, err = run(capsys, "family", design_file, "--preset", "quick", "--workers", 1,
                         "--link-radius", 0.03, "--out", tmp_path / "f.json", "--json",
                         "--plot", tmp_path / "figs")
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    assert doc["schema"] == "ftdesign/family/1"
    assert doc["counts"] == {"combinations": 48, "gram_classes": 3, "robots": 3}
    assert doc["probabilities"] == [0.0, 1.0, 0.0] and doc["link_radius"] == 0.03
    m = doc["members"][0]
    for key in ("signs", "order", "dh", "link_lengths", "pre_failure_area", "ftw_area",
                "expected_tolerant_area", "collision_free_fraction", "fault_tolerance_mean",
                "fault_tolerance_p10"):
        assert key in m
    assert sum(m["link_lengths"]) == pytest.approx(1.0)
    assert min(min(mm["order"]) for mm in doc["members"]) == 1  # joints from 1
    assert [r["rank"] for r in doc["ranking"]["table"]] == [1, 2, 3]
    names = sorted(p.rsplit("/", 1)[-1] for p in doc["figures"])
    assert names == ["ftw_member1.png", "ftw_member2.png", "ftw_member3.png", "measures.png",
                     "members.png", "pareto.png"]
    saved = json.loads((tmp_path / "f.json").read_text())
    assert saved["figures"] == doc["figures"]
    broken = dict(doc, extra=1)
    with pytest.raises(jsonschema.ValidationError):
        validate(broken)


def test_summary_and_joint_limits(capsys, design_file):
    code, out, err = run(capsys, "family", design_file, "--preset", "quick", "--workers", 1,
                         "--joint-limits", -150, 150, -150, 150, -150, 150,
                         "--probabilities", 0.2, 0.6, 0.2)
    assert code == 0, err
    assert "recommended:" in out and "Gram class" in out


@pytest.mark.parametrize("args, message", [
    (["--joint-limits", "0", "90"], "2 values per joint"),
    (["--probabilities", "1", "2", "0"], "at most 1"),
    (["--workers", "1", "--scheduler", "tcp://x:1"], "either --workers or --scheduler"),
])
def test_user_errors(capsys, design_file, args, message):
    code, out, err = run(capsys, "family", design_file, *args)
    assert code == 2 and message in err and err.count("\n") == 1


def test_bad_files(capsys, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    code, _, err = run(capsys, "family", bad)
    assert code == 2 and "not a JSON document" in err
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"schema": "ftdesign/jacobian/1"}))
    code, _, err = run(capsys, "family", other)
    assert code == 2 and "expected the JSON document" in err
    code, _, err = run(capsys, "family", tmp_path / "missing.json")
    assert code == 2 and "no such file" in err


def test_positioning_member_through_the_spatial_route():
    fam = enumerate_family("positioning", isotropic_jacobian(3, [1, 1, 1, 1]))
    s = FamilySettings.preset("quick", spatial_resolution=8, spatial_search_resolution=6,
                              spatial_lock_samples=3, spatial_half_widths=(90.0,),
                              spatial_samples=1 << 11, exclusion_spatial_samples=1 << 9,
                              backend="numpy")
    m = characterize_member(fam.members[0], s)
    v = m.summary()
    assert v["pre_failure_area"] > 0 and v["expected_tolerant_area"] <= v["pre_failure_area"]
    assert 0 < v["collision_free_fraction"] < 1
    assert m.collision.joints == (1, 2, 3)  # the base segment lies on axis 1
    assert np.isfinite(v["fault_tolerance_mean"])
    assert "ftdesign.ftw.optimize_limits (spatial)" in m.ftw.method
    assert "coarse" not in m.ftw.method and "coarse" not in m.expected.method
    assert m.ftw.workspace.ftw_measure <= m.ftw.workspace.pre_failure_measure


def test_sweep_document_gives_its_level_set_family(capsys, tmp_path):
    sweep = tmp_path / "sweep.json"
    code, _, err = run(capsys, "sweep", "--step", 0.25, "--points", 60, "--manifold-samples",
                       24, "--workers", 1, "--backend", "numpy", "--out", sweep)
    assert code == 0, err
    code, out, err = run(capsys, "family", sweep, "--preset", "quick", "--workers", 1,
                         "--json")
    assert code == 0, err
    doc = json.loads(out)
    validate(doc)
    best = max(d["objective"]["value"] for d in json.loads(sweep.read_text())["designs"]
               if d["objective"]["value"] is not None)
    assert doc["source"] == "level set" and doc["jacobian"] is None
    assert all(best - m["objective"] <= 1e-3 for m in doc["members"])


def test_members_option_selects_members(capsys, design_file):
    code, out, err = run(capsys, "family", design_file, "--preset", "quick", "--workers", 1,
                         "--members", 3, 1, "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert [m["member"] for m in doc["members"]] == [3, 1]
    assert doc["counts"]["robots"] == 3  # the counts describe the whole family
    code, _, err = run(capsys, "family", design_file, "--members", 4)
    assert code == 2 and "--members must be numbers from 1 to 3" in err and "got 4" in err
