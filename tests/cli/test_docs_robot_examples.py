"""The MJCF and xacro worked examples of docs/analyze-your-robot.md are real (issue 21 §6).

Each documented command runs, as written, and prints exactly the output the page shows;
the numbers the page quotes from the ``--json`` document are the document's; and the MJCF
chain's Jacobians are MuJoCo's own (``mj_jacSite``).
"""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import numpy as np
import pytest

from ftdesign.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "analyze-your-robot.md"
SCENE = ROOT / "docs" / "examples" / "mjcf" / "scene.xml"
XACRO = ROOT / "docs" / "examples" / "xacro" / "arm.urdf.xacro"


def section(heading: str) -> str:
    text = DOC.read_text(encoding="utf-8")
    start = text.index(heading)
    end = text.find("\n## ", start + len(heading))
    return text[start:end if end > 0 else None]


def example(heading: str) -> tuple[list[str], str]:
    """The first bash command of a section (without ``ftdesign``) and the text block after."""
    part = section(heading)
    command = re.search(r"```bash\n(.*?)```", part, re.S).group(1).replace("\\\n", " ")
    shown = re.search(r"```text\n(.*?)```", part, re.S).group(1)
    argv = shlex.split(command)
    assert argv[0] == "ftdesign"
    return argv[1:], shown


def run(capsys, monkeypatch, argv: list[str]) -> str:
    monkeypatch.setenv("COLUMNS", "80")  # the width of the page's text blocks
    monkeypatch.chdir(ROOT)
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 0, err
    return out


MJCF_HEADING = "## Worked example: an MJCF scene (MuJoCo)"
XACRO_HEADING = "## Worked example: a xacro file with arguments"


@pytest.mark.slow  # 20,000 configurations per run, a few seconds
def test_mjcf_example_prints_what_the_page_shows(capsys, monkeypatch):
    pytest.importorskip("mujoco", reason="needs pip install ftdesign[mjcf]")
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    argv, shown = example(MJCF_HEADING)
    assert run(capsys, monkeypatch, argv) == shown
    doc = json.loads(run(capsys, monkeypatch, [*argv, "--json"]))
    part = " ".join(section(MJCF_HEADING).split())  # prose lines wrap anywhere
    ignored = doc["robot"]["ignored_constraints"]
    assert [(c["kind"], c["type"], c["name"], c["joints"]) for c in ignored] == [
        ("equality", "joint", "fingers_together", ["grip_left", "grip_right"]),
        ("tendon", "fixed", "grip", ["grip_left", "grip_right"])]
    fractions = ", ".join(f"{j['fraction']:.3f}"
                          for j in doc["summary"]["tolerant_fraction_per_joint"])
    assert fractions in part
    s = doc["summary"]
    assert f"({100 * s['tolerant_fraction']:.1f} % ± " \
           f"{100 * s['tolerant_fraction_stderr']:.1f} %)" in part


def test_mjcf_example_jacobians_are_mujocos(monkeypatch):
    mujoco = pytest.importorskip("mujoco", reason="needs pip install ftdesign[mjcf]")
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign.interop.mjcf import load_mjcf

    chain = load_mjcf(SCENE, "tcp")
    assert chain.joint_names == tuple(f"a{i}" for i in range(1, 8))
    model = mujoco.MjModel.from_xml_path(str(SCENE))
    data = mujoco.MjData(model)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "tcp")
    joints = [model.joint(name) for name in chain.joint_names]
    rng = np.random.default_rng(3)
    for q in rng.uniform(chain.lower, chain.upper, size=(5, 7)):
        data.qpos[:] = model.qpos0
        for j, v in zip(joints, q, strict=True):
            data.qpos[j.qposadr[0]] = v
        mujoco.mj_forward(model, data)
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        dofs = [j.dofadr[0] for j in joints]
        expected = np.vstack([jacp[:, dofs], jacr[:, dofs]])
        np.testing.assert_allclose(chain.jacobian(q), expected, atol=1e-9)
        np.testing.assert_allclose(chain.forward_kinematics(q)[:3, 3], data.site_xpos[site],
                                   atol=1e-9)


@pytest.mark.slow  # 20,000 configurations per run, a few seconds
def test_xacro_example_prints_what_the_page_shows(capsys, monkeypatch):
    pytest.importorskip("xacro", reason="needs pip install ftdesign[xacro]")
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    argv, shown = example(XACRO_HEADING)
    assert run(capsys, monkeypatch, argv) == shown
    part = section(XACRO_HEADING)
    rows = re.findall(r"^\| (0\.\d\d) m \| (.*) \|$", part, re.M)
    assert [u for u, _ in rows] == ["0.40", "0.55"]
    for upper, row in rows:
        args = list(argv)
        args[args.index("--xacro-arg") + 1] = f"upper:={upper}"
        doc = json.loads(run(capsys, monkeypatch, [*args, "--json"]))
        assert doc["robot"]["xacro_args"] == {"upper": upper}
        s = doc["summary"]
        cells = [c.strip() for c in row.split("|")]
        assert cells[:3] == [f"{s['fault_tolerance'][k]:.4f}" for k in ("median", "max", "mean")]
        assert cells[3] == f"{100 * s['tolerant_fraction']:.1f} %"
        assert cells[4] == ", ".join(f"{j['fraction']:.3f}"
                                     for j in s["tolerant_fraction_per_joint"])
    # the default argument is the first row's
    default = [a for a in argv if a not in ("--xacro-arg", "upper:=0.55")]
    doc = json.loads(run(capsys, monkeypatch, [*default, "--json"]))
    assert f"{doc['summary']['fault_tolerance']['median']:.4f}" == rows[0][1].split(" | ")[0]
