"""Class 6 of issue 12: robot descriptions are never silently misread.

A URDF ``<mimic>`` joint on the chain, a revolute joint with a zero axis and a closed loop
are refused in one line naming the joint; a DH JSON with ``"mdh": true`` is read as
modified DH (Craig; roboticstoolbox's ``RevoluteMDH``), checked against roboticstoolbox;
unknown DH JSON keys, repeated CSV columns are refused; a UTF-8 BOM is accepted.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.interop.dh import load_dh

from ._helpers import assert_one_line_error, run

pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

LIMIT = '<limit lower="-3" upper="3" effort="1" velocity="1"/>'


def _urdf(joints: str, links: str = "l0 l1 l2 l3 tip") -> str:
    body = "".join(f'<link name="{n}"/>' for n in links.split())
    return f'<?xml version="1.0"?>\n<robot name="r">{body}\n{joints}</robot>\n'


def _rev(name: str, parent: str, child: str, extra: str = "", axis: str = "0 0 1",
         x: float = 1.0) -> str:
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{x} 0 0"/><axis xyz="{axis}"/>{LIMIT}'
            f'{extra}</joint>\n')


TIP = '<joint name="f" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="1 0 0"/></joint>\n'


def _analyze(tmp_path, capsys, text: str, ee: str = "tip"):
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    return run(capsys, ["analyze", "--urdf", path, "--ee", ee, "--task", "planar",
                        "--samples", "5"])


def test_plain_chain_is_read(tmp_path, capsys):
    code, _, err = _analyze(tmp_path, capsys, _urdf(_rev("j1", "l0", "l1", x=0)
                                                    + _rev("j2", "l1", "l2") + _rev("j3", "l2", "l3") + TIP))
    assert code == 0, err


def test_mimic_joint_on_the_chain_is_refused(tmp_path, capsys):
    mimic = '<mimic joint="j1" multiplier="2" offset="0.1"/>'
    code, _, err = _analyze(tmp_path, capsys, _urdf(_rev("j1", "l0", "l1", x=0)
                                                    + _rev("j2", "l1", "l2", mimic)
                                                    + _rev("j3", "l2", "l3") + TIP))
    assert_one_line_error(code, err, "'j2'", "mimic", "'j1'")


def test_mimic_joint_off_the_chain_is_fine(tmp_path, capsys):
    finger = ('<link name="finger"/><joint name="g" type="revolute"><parent link="l3"/>'
              f'<child link="finger"/><axis xyz="0 0 1"/>{LIMIT}<mimic joint="j3"/></joint>\n')
    code, _, err = _analyze(tmp_path, capsys, _urdf(_rev("j1", "l0", "l1", x=0)
                                                    + _rev("j2", "l1", "l2")
                                                    + _rev("j3", "l2", "l3") + TIP + finger))
    assert code == 0, err


@pytest.mark.parametrize("kind", ["revolute", "continuous", "prismatic"])
def test_zero_axis_is_refused(tmp_path, capsys, kind):
    bad = _rev("j2", "l1", "l2", axis="0 0 0").replace('type="revolute"', f'type="{kind}"')
    code, _, err = _analyze(tmp_path, capsys, _urdf(_rev("j1", "l0", "l1", x=0) + bad
                                                    + _rev("j3", "l2", "l3") + TIP))
    assert_one_line_error(code, err, "'j2'", "zero axis")


def test_closed_loop_is_refused_naming_the_joint(tmp_path, capsys):
    loop = _rev("j4", "l0", "l3", x=0.5)
    code, _, err = _analyze(tmp_path, capsys, _urdf(_rev("j1", "l0", "l1", x=0)
                                                    + _rev("j2", "l1", "l2")
                                                    + _rev("j3", "l2", "l3") + loop + TIP))
    assert_one_line_error(code, err, "closed", "'j4'")


def test_entity_declarations_are_refused(tmp_path, capsys):
    text = _urdf(_rev("j1", "l0", "l1", x=0) + _rev("j2", "l1", "l2") + _rev("j3", "l2", "l3")
                 + TIP).replace('<?xml version="1.0"?>\n', '<?xml version="1.0"?>\n<!DOCTYPE r ['
                                '<!ENTITY e SYSTEM "file:///nonexistent">]>\n')
    code, _, err = _analyze(tmp_path, capsys, text)
    assert_one_line_error(code, err, "ENTITY")


# --- DH tables ---------------------------------------------------------------------------

def _panda():
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    return rtb.models.DH.Panda()


def test_modified_dh_json_matches_roboticstoolbox(tmp_path):
    panda = _panda()
    assert panda.mdh
    doc = {"name": "panda", "mdh": True,
           "links": [{"a": lk.a, "alpha": lk.alpha, "d": lk.d, "offset": lk.offset,
                      "qlim": list(lk.qlim)} for lk in panda.links],
           "base": panda.base.A.tolist(), "tool": panda.tool.A.tolist()}
    (tmp_path / "panda.json").write_text(json.dumps(doc))
    chain = load_dh(tmp_path / "panda.json")
    q = np.random.default_rng(0).uniform(chain.lower, chain.upper, (6, 7))
    for qi, J, T in zip(q, chain.jacobian(q), chain.forward_kinematics(q), strict=True):
        np.testing.assert_allclose(J, panda.jacob0(qi), atol=1e-12)
        np.testing.assert_allclose(T, panda.fkine(qi).A, atol=1e-12)
    np.testing.assert_allclose(chain.lower, [lk.qlim[0] for lk in panda.links])


def test_standard_dh_json_is_not_modified(tmp_path):
    panda = _panda()
    doc = {"links": [{"a": lk.a, "alpha": lk.alpha, "d": lk.d} for lk in panda.links]}
    (tmp_path / "std.json").write_text(json.dumps(doc))
    (tmp_path / "mdh.json").write_text(json.dumps(dict(doc, mdh=True)))
    q = np.full(7, 0.3)
    assert not np.allclose(load_dh(tmp_path / "std.json").jacobian(q),
                           load_dh(tmp_path / "mdh.json").jacobian(q))


@pytest.mark.parametrize("doc, needle", [
    ({"links": [{"a": 1, "alpha": 0, "d": 0}] * 3, "convention": "craig"}, "'convention'"),
    ({"links": [{"a": 1, "alpha": 0, "d": 0, "theta": 1}] * 3}, "'theta'"),
    ({"links": [{"a": 1, "alpha": 0, "d": 0}] * 3, "mdh": "yes"}, "mdh"),
    ({"links": [{"a": True, "alpha": 0, "d": 0}] * 3}, "True"),
])
def test_bad_dh_json_is_refused_naming_the_key(tmp_path, capsys, doc, needle):
    (tmp_path / "r.json").write_text(json.dumps(doc))
    code, _, err = run(capsys, ["analyze", "--dh", tmp_path / "r.json", "--task", "planar",
                                "--samples", "5"])
    assert_one_line_error(code, err, "r.json", needle)


def test_dh_csv_repeated_column_is_refused(tmp_path, capsys):
    (tmp_path / "r.csv").write_text("a,a,alpha,d\n1,2,0,0\n1,2,0,0\n1,2,0,0\n")
    code, _, err = run(capsys, ["analyze", "--dh", tmp_path / "r.csv", "--task", "planar",
                                "--samples", "5"])
    assert_one_line_error(code, err, "r.csv", "'a'", "more than once")


def test_dh_csv_with_a_utf8_bom_is_read(tmp_path):
    (tmp_path / "r.csv").write_bytes("\ufeffa,alpha,d\n1,0,0\n1,0,0\n1,0,0\n".encode())
    chain = load_dh(tmp_path / "r.csv")
    assert chain.n == 3 and chain.robot.links[0].a == 1.0


def test_dh_json_with_a_utf8_bom_is_read(tmp_path):
    doc = {"links": [{"a": 1, "alpha": 0, "d": 0}] * 3}
    (tmp_path / "r.json").write_bytes(("\ufeff" + json.dumps(doc)).encode())
    assert load_dh(tmp_path / "r.json").n == 3
