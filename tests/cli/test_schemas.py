"""Every ``--json`` document validates against its published schema (``ftdesign.schemas``).

Each command is run in-process on a small input; its output is checked with the
``jsonschema`` package against ``src/ftdesign/schemas/<command>.json``. Broken documents
(the old objective string, a missing or unexpected key, a joint numbered from 0) must fail.
"""

from __future__ import annotations

import copy
import json
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from ftdesign.cli.main import main
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.schemas import COMMANDS, load_schema, schema_id, validate
from tests._extras import example_urdf
from tests.report.test_build import complete_sections, install  # noqa: F401

jsonschema = pytest.importorskip("jsonschema", reason="needs pip install ftdesign[test]")

P7 = ["0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"]


def run_json(capsys, *args):
    code = main([str(a) for a in args] + ["--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def check(doc, command):
    """Validate ``doc`` and the meaning of the common keys."""
    version = {"analyze": 2, "design": 2, "reproduce": 2, "workspace": 2}.get(command, 1)  # docs/json.md says what changed
    assert doc["schema"] == schema_id(command) == f"ftdesign/{command}/{version}"
    jsonschema.Draft202012Validator(load_schema(command)).validate(doc)
    validate(doc)  # the package helper agrees
    if "probabilities" in doc:
        assert all(0 <= p <= 1 for p in doc["probabilities"])
    if "weights" in doc and command != "feasibility-7r":
        assert sum(doc["weights"]) == pytest.approx(1.0, abs=1e-12)
    if "failure_sets" in doc:
        assert sum(f["weight"] for f in doc["failure_sets"]) == pytest.approx(1.0, abs=1e-12)
        assert all(min(f["joints"]) >= 1 for f in doc["failure_sets"])
    return doc


@pytest.fixture(scope="module")
def dh_file(tmp_path_factory):
    doc = DHRobot((DHLink(0.3, 0.0, 0.0), DHLink(0.3, 0.0, 0.0), DHLink(0.4, 0.0, 0.0)),
                  name="fig6").to_dict()
    for lk in doc["links"]:
        lk["qlim"] = [-3.0, 3.0]
    path = tmp_path_factory.mktemp("dh") / "fig6.json"
    path.write_text(json.dumps(doc))
    return path


# --- the schema files ---------------------------------------------------------------------

def test_one_schema_file_per_command_shipped_as_package_data():
    files = sorted(p.name for p in resources.files("ftdesign.schemas").iterdir()
                   if p.name.endswith(".json"))
    assert files == sorted(f"{c}.json" for c in COMMANDS)
    for command in COMMANDS:
        schema = load_schema(command)
        jsonschema.Draft202012Validator.check_schema(schema)
        assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
        assert schema["$id"] == schema_id(command)
        assert load_schema(schema_id(command)) == schema
    pyproject = tomllib.loads((Path(__file__).parents[2] / "pyproject.toml").read_text())
    assert "schemas/*.json" in pyproject["tool"]["setuptools"]["package-data"]["ftdesign"]


def test_shared_definitions_are_one_contract():
    """A definition used by several schemas (objective, failure_set, ...) is the same in all."""
    seen: dict[str, tuple[str, dict]] = {}
    for command in COMMANDS:
        for name, body in load_schema(command).get("$defs", {}).items():
            if name in seen:
                assert body == seen[name][1], f"$defs/{name}: {command} != {seen[name][0]}"
            else:
                seen[name] = (command, body)
    assert {"objective", "failure_set", "probabilities", "weights"} <= set(seen)


def test_top_level_keys_are_closed():
    for command in COMMANDS:
        schema = load_schema(command)
        bodies = [schema] if "properties" in schema else [
            schema["$defs"]["jacobian_analysis"], schema["$defs"]["robot_analysis"]]
        for body in bodies:
            assert body["additionalProperties"] is False
            assert "schema" in body["required"]


def test_bad_names_and_missing_schema_key():
    with pytest.raises(ValueError, match="command must be one of"):
        schema_id("plan")
    with pytest.raises(ValueError, match="this ftdesign writes .*ftdesign/design/2"):
        load_schema("ftdesign/design/3")
    with pytest.raises(ValueError, match="'schema' key"):
        validate({"robot": "planar"})


# --- every command ------------------------------------------------------------------------

def test_jacobian(capsys):
    check(run_json(capsys, "jacobian", "--task-dim", 3, "--probabilities", 0.9, 0.1, 0.1,
                   0.1, 0.1), "jacobian")


def test_analyze_jacobian_path(capsys, tmp_path):
    f = tmp_path / "J.json"
    f.write_text("[[1, 0, 0, 1, 1], [0, 1, 0, 1, -1], [0, 0, 1, 0, 1]]")
    doc = check(run_json(capsys, "analyze", "--jacobian", f), "analyze")
    assert doc["failures"] == 1 and len(doc["failure_sets"]) == 5
    doc = check(run_json(capsys, "analyze", "--jacobian", f, "--failures", 2,
                         "--probabilities", 1, 0, 1, 0, 1), "analyze")
    assert doc["failures"] == 2 and len(doc["failure_sets"]) == 10


def test_analyze_robot_path_dh(capsys, dh_file, tmp_path):
    doc = check(run_json(capsys, "analyze", "--dh", dh_file, "--task", "planar", "--samples",
                         40, "--threshold", 0.05, "--optimize-pose", 0.45, 0.35, 0,
                         "--starts", 2, "--top", 3, "--plot", tmp_path / "figs"), "analyze")
    assert doc["optimization"]["failures"] == 1 and len(doc["figures"]) == 3
    assert np.shape(doc["optimization"]["target"]) == (4, 4)
    check(run_json(capsys, "analyze", "--dh", dh_file, "--task-mask", "x,y", "--samples", 5,
                   "--mtbf", 1, 2, 3, "--mission-time", 1), "analyze")


def test_analyze_robot_path_urdf_two_failures(capsys):
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    doc = check(run_json(capsys, "analyze", "--urdf", example_urdf("panda"), "--ee",
                         "panda_hand_tcp", "--task", "position", "--failures", 2,
                         "--samples", 8, "--threshold", 0.05), "analyze")
    assert doc["optimal_fault_tolerance_per_sigma"] is None
    assert doc["summary"]["efficiency"]["median"] is None


@pytest.mark.parametrize("args", [
    ["--robot", "planar", "--probabilities", "0", "0", "1"],
    ["--robot", "planar", "--probabilities", "0.2", "0.3", "0.5", "--signs", "1", "-1", "1",
     "--order", "3", "1", "2"],
    ["--robot", "positioning", "--probabilities", "0.1", "0.3", "0.2", "0.4", "0",
     "--objective", "worst"],
    ["--robot", "planar", "--probabilities", "1", "0", "1", "0", "--failures", "2"],
    ["--robot", "positioning", "--probabilities", "0.1", "0.2", "0.3", "0.4", "0.5",
     "--failures", "2", "--starts", "2", "--objective", "worst"],
    ["--robot", "spatial", "--probabilities", *P7],
], ids=["planar", "family", "positioning-worst", "multi-closed-form", "multi-optimized",
        "spatial"])
def test_design(capsys, args):
    doc = check(run_json(capsys, "design", *args), "design")
    o = doc["objective"]
    assert isinstance(o, dict) and o["failures"] == doc["failures"]
    value = doc["fault_tolerance"] if o["kind"] == "weighted" else doc["worst_case_possible"]
    assert o["value"] == value
    assert doc["worst_case"] <= doc["worst_case_possible"]


def test_design_files(capsys, tmp_path):
    doc = check(run_json(capsys, "design", "--robot", "planar", "--probabilities", 1, 1, 1,
                         "--urdf", tmp_path / "r.urdf", "--plot", tmp_path / "r.svg"), "design")
    assert doc["urdf"].endswith("r.urdf") and doc["plot"].endswith("r.svg")


def test_sweep(capsys, tmp_path):
    doc = check(run_json(capsys, "sweep", "--step", 0.25, "--points", 40,
                         "--manifold-samples", 12, "--workers", 1, "--backend", "numpy",
                         "--out", tmp_path / "s.json"), "sweep")
    assert json.loads((tmp_path / "s.json").read_text()) == doc
    lim = check(run_json(capsys, "sweep", "--step", 0.25, "--points", 40,
                         "--manifold-samples", 12, "--workers", 1, "--backend", "numpy",
                         "--joint-limits", 0, 10, 0, 10, 0, 10), "sweep")
    assert any(d["objective"]["value"] is None for d in lim["designs"])


def test_feasibility_7r(capsys):
    check(run_json(capsys, "feasibility-7r", "--samples", 2, "--starts", 2,
                   "--nearest-starts", 1), "feasibility-7r")


def test_reproduce(capsys, tmp_path, install):  # noqa: F811
    install(complete_sections()[:1])
    doc = check(run_json(capsys, "reproduce", "--out", tmp_path, "--only", "III.B"),
                "reproduce")
    assert json.loads((tmp_path / "results.json").read_text()) == doc


# --- one meaning per key ------------------------------------------------------------------

def test_worst_case_means_the_same_in_design_and_analyze(capsys, tmp_path):
    """Issue 11: --probabilities 1 0 1 0 --failures 2 gave 1.0 in design and 0 in analyze.
    Both now report worst_case (all sets: 0) and worst_case_possible (sets that can occur:
    1) for the same Jacobian."""
    p = ["1", "0", "1", "0"]
    design = run_json(capsys, "design", "--robot", "planar", "--probabilities", *p,
                      "--failures", 2)
    (tmp_path / "J.json").write_text(json.dumps({"jacobian": design["jacobian"]}))
    analysis = run_json(capsys, "analyze", "--jacobian", tmp_path / "J.json",
                        "--probabilities", *p, "--failures", 2)
    for doc in (design, analysis):
        assert doc["worst_case"] == pytest.approx(0.0, abs=1e-12)
        assert doc["worst_case_possible"] == pytest.approx(1.0, abs=1e-12)
        assert doc["fault_tolerance"] == pytest.approx(1.0, abs=1e-12)
    assert [f["joints"] for f in design["failure_sets"]] == \
        [f["joints"] for f in analysis["failure_sets"]]


# --- broken documents fail ----------------------------------------------------------------

@pytest.fixture(scope="module")
def design_doc():
    from ftdesign.cli._design_options import DesignOptions
    from ftdesign.cli._design_single import run
    from ftdesign.outputs import dumps_json

    return json.loads(dumps_json(run(DesignOptions(robot="planar",
                                                   probabilities=(0.2, 0.3, 0.5)))))


@pytest.mark.parametrize("breakage, message", [
    (lambda d: d.__setitem__("objective", "weighted"), "is not of type 'object'"),
    (lambda d: d.pop("worst_case_possible"), "'worst_case_possible' is a required property"),
    (lambda d: d.__setitem__("failures_k", 1), "'failures_k' was unexpected"),
    (lambda d: d["failure_sets"][0].__setitem__("joints", [0]), "less than the minimum of 1"),
    (lambda d: d.__setitem__("probabilities", [0.2, 1.3, 0.5]), "greater than the maximum"),
    (lambda d: d.pop("link_lengths"), "'link_lengths' is a required property"),
    (lambda d: d.__setitem__("exact", True), "should not be valid"),
    (lambda d: d.__setitem__("schema", "ftdesign/analyze/2"), "robot"),
    (lambda d: d["objective"].__setitem__("kind", "mean"), "is not one of"),
], ids=["objective-string", "missing-key", "old-key", "joint-0", "probability>1",
        "planar-without-link-lengths", "spatial-key-on-planar", "other-schema", "bad-kind"])
def test_broken_document_fails(design_doc, breakage, message):
    validate(design_doc)  # the intact document passes
    doc = copy.deepcopy(design_doc)
    breakage(doc)
    with pytest.raises(jsonschema.ValidationError, match=message):
        validate(doc)


def test_docs_json_example_runs(capsys):
    """The Python example of docs/json.md runs as written (it calls the ftdesign script)."""
    import re
    import shutil

    if shutil.which("ftdesign") is None:
        pytest.skip("the ftdesign console script is not on PATH")
    text = (Path(__file__).parents[2] / "docs" / "json.md").read_text()
    code = "\n".join(re.findall(r"```python\n(.*?)```", text, re.S))
    scope: dict = {"__name__": "__docs__"}
    exec(compile(code, "docs/json.md", "exec"), scope)
    assert scope["doc"]["schema"] == "ftdesign/design/2" and scope["schema"]["$defs"]
