"""DH tables (JSON and CSV) and roboticstoolbox-python robots as chains."""

from __future__ import annotations

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ftdesign.analysis import analyze_configurations, sample_configurations
from ftdesign.interop.dh import dh_chain, load_dh
from ftdesign.interop.rtb import rtb_chain
from ftdesign.kinematics import (
    DHLink,
    DHRobot,
    KinematicChain,
    forward_kinematics,
    geometric_jacobian,
)

ROBOT = DHRobot((DHLink(0.0, -np.pi / 2, 0.34), DHLink(0.0, np.pi / 2, 0.0),
                 DHLink(0.0, np.pi / 2, 0.4), DHLink(0.0, -np.pi / 2, 0.0, 0.1),
                 DHLink(0.0, -np.pi / 2, 0.4), DHLink(0.0, np.pi / 2, 0.0),
                 DHLink(0.0, 0.0, 0.126)), name="iiwa-like")
LIMITS = np.radians([170, 120, 170, 120, 170, 120, 175])


def test_json_round_trip(tmp_path):
    doc = ROBOT.to_dict()
    for lk, lim in zip(doc["links"], LIMITS, strict=True):
        lk["qlim"] = [-lim, lim]
    (tmp_path / "r.json").write_text(json.dumps(doc))
    chain = load_dh(tmp_path / "r.json")
    assert isinstance(chain, KinematicChain)
    assert chain.robot == ROBOT and chain.name == "iiwa-like" and chain.n == 7
    assert_allclose(chain.upper, LIMITS) and assert_allclose(chain.lower, -LIMITS)
    q = sample_configurations(chain, 5, seed=0)
    assert np.all(np.abs(q) <= LIMITS)
    assert_allclose(chain.jacobian(q), geometric_jacobian(ROBOT, q), atol=0)
    assert_allclose(chain.forward_kinematics(q), forward_kinematics(ROBOT, q), atol=0)
    assert chain.joint_names[0] == "joint1" and set(chain.joint_types) == {"revolute"}


def test_json_without_limits_and_name(tmp_path):
    doc = ROBOT.to_dict()
    doc.pop("name")
    (tmp_path / "arm7.json").write_text(json.dumps(doc))
    chain = load_dh(tmp_path / "arm7.json")
    assert chain.name == "arm7" and np.all(np.isinf(chain.upper))


def test_csv(tmp_path):
    rows = ["# an iiwa-like arm", "a,alpha,d,offset,qmin,qmax"]
    rows += [f"{lk.a},{lk.alpha},{lk.d},{lk.offset},{-lim},{lim}"
             for lk, lim in zip(ROBOT.links, LIMITS, strict=True)]
    (tmp_path / "r.csv").write_text("\n".join(rows) + "\n")
    chain = load_dh(tmp_path / "r.csv")
    q = sample_configurations(chain, 4, seed=1)
    assert_allclose(chain.jacobian(q), geometric_jacobian(ROBOT, q), atol=1e-15)
    assert_allclose(chain.upper, LIMITS)
    (tmp_path / "s.csv").write_text("d,alpha,a\n0.5,0,0\n0,0,1\n")  # any column order
    s = load_dh(tmp_path / "s.csv")
    assert s.robot.links == (DHLink(0.0, 0.0, 0.5), DHLink(1.0, 0.0, 0.0))


@pytest.mark.parametrize("name, text, match", [
    ("a.csv", "", "empty DH table"),
    ("a.csv", "a,alpha\n1,0\n", "must name the columns a, alpha, d"),
    ("a.csv", "a,alpha,d,twist\n1,0,0,0\n", "must name the columns"),
    ("a.csv", "a,alpha,d\n", "has a header but no joints"),
    ("a.csv", "a,alpha,d\n1,0\n", "row 2 has 2 values, the header 3"),
    ("a.csv", "a,alpha,d\n1,x,0\n", "row 2 is not a row of numbers"),
    ("a.csv", "a,alpha,d,qmin,qmax\n1,0,0,1,-1\n", "lower <= upper"),
    ("a.json", "{", "not valid JSON"),
    ("a.json", "[1, 2]", "an object with a 'links' list"),
    ("a.json", '{"links": [{"a": 1, "alpha": 0}]}', "missing d"),
    ("a.json", '{"links": [{"a": 1, "alpha": 0, "d": 0, "qlim": 3}]}', r"qlim must be"),
    ("a.json", '{"links": [{"a": "x", "alpha": 0, "d": 0}]}', "must be a real number"),
    ("a.txt", "a,alpha,d\n", "unknown DH table type"),
])
def test_dh_file_errors(tmp_path, name, text, match):
    (tmp_path / name).write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        load_dh(tmp_path / name)
    assert name in str(info.value)


def test_dh_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        load_dh(tmp_path / "none.json")
    with pytest.raises(ValueError, match="not a regular file"):
        load_dh(tmp_path)


def test_dh_chain_errors():
    with pytest.raises(ValueError, match=r"one value per joint \(7\)"):
        dh_chain(ROBOT, [0.0], [1.0])
    with pytest.raises(TypeError, match="robot must be a DHRobot"):
        dh_chain("robot")


def test_roboticstoolbox_chain_matches_dh_path():
    """A roboticstoolbox DHRobot built from the same standard-DH table: its own jacob0
    against ftdesign.kinematics, through the analysis."""
    rtb = pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")

    r = rtb.DHRobot([rtb.RevoluteDH(a=lk.a, alpha=lk.alpha, d=lk.d, offset=lk.offset,
                                    qlim=[-lim, lim]) for lk, lim in zip(ROBOT.links, LIMITS,
                                                                         strict=True)],
                    name="iiwa-like")
    ours, theirs = dh_chain(ROBOT, -LIMITS, LIMITS), rtb_chain(r)
    assert_allclose(theirs.upper, LIMITS) and theirs.joint_types == ("revolute",) * 7
    q = sample_configurations(ours, 20, seed=2)
    a, b = analyze_configurations(ours, q, task="full"), analyze_configurations(theirs, q, task="full")
    assert_allclose(b.analysis.post_failure_sigma_min, a.analysis.post_failure_sigma_min, atol=1e-12)
    assert_allclose(b.poses, a.poses, atol=1e-12)


def test_rtb_chain_errors():
    with pytest.raises(TypeError, match="must be a roboticstoolbox-python robot"):
        rtb_chain(object())
