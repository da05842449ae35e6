"""URDF export and roboticstoolbox conversion.

Oracles: pinocchio (frame Jacobian of the ``tool`` frame, LOCAL_WORLD_ALIGNED: rows
[v; omega] in world axes at the tool point) and yourdfpy (forward kinematics), both
independent URDF parsers.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign import isotropic_jacobian
from ftdesign.interop import rpy_from_rotation, to_rtb, urdf_string, write_urdf
from ftdesign.kinematics import DHLink, DHRobot, forward_kinematics, geometric_jacobian
from ftdesign.realize import realize_planar, realize_positioning, realize_spatial
from ftdesign.tolerances import ATOL_REALIZATION

#: Two double-precision kinematics implementations agree to this.
ATOL_ORACLE = 1e-10


def random_transform(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = Q, rng.normal(size=3)
    return T


def random_robot(rng, n):
    links = tuple(DHLink(rng.normal(), rng.uniform(-np.pi, np.pi), rng.normal(),
                         rng.uniform(-np.pi, np.pi)) for _ in range(n))
    return DHRobot(links, base=random_transform(rng), tool=random_transform(rng), name="r x")


def pinocchio_jacobian(text: str, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pin = pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    model = pin.buildModelFromXML(text)
    data = model.createData()
    assert model.nq == len(q) * 2 or model.nq == len(q)
    if model.nq == 2 * len(q):  # continuous joints: (cos, sin) per joint
        qp = np.ravel(np.column_stack([np.cos(q), np.sin(q)]))
    else:
        qp = q
    fid = model.getFrameId("tool")
    pin.computeJointJacobians(model, data, qp)
    pin.updateFramePlacements(model, data)
    J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    return np.asarray(J).reshape(6, -1), data.oMf[fid].homogeneous


@settings(max_examples=15, deadline=None)
@given(n=st.integers(1, 7), seed=st.integers(0, 2**32 - 1))
def test_urdf_matches_pinocchio(n, seed):
    rng = np.random.default_rng(seed)
    r = random_robot(rng, n)
    q = rng.uniform(-np.pi, np.pi, n)
    J, T = pinocchio_jacobian(urdf_string(r), q)
    np.testing.assert_allclose(J, geometric_jacobian(r, q), atol=ATOL_ORACLE)
    np.testing.assert_allclose(T, forward_kinematics(r, q), atol=ATOL_ORACLE)


@pytest.mark.parametrize("kind", ["planar", "positioning", "spatial"])
def test_design_urdf_file_loads_in_pinocchio_and_yourdfpy(kind, tmp_path):
    yourdfpy = pytest.importorskip("yourdfpy", reason="needs pip install ftdesign[test]")
    if kind == "planar":
        d = realize_planar(isotropic_jacobian(2, [0.2, 0.3, 0.5]))
    elif kind == "positioning":
        d = realize_positioning(isotropic_jacobian(3, [0.1, 0.2, 0.3, 0.4]))
    else:
        rng = np.random.default_rng(2)
        W = rng.normal(size=(3, 7))
        W /= np.linalg.norm(W, axis=0)
        d = realize_spatial(np.vstack([np.cross(W.T, -rng.normal(size=(7, 3))).T, W]))
    path = write_urdf(d, tmp_path / "robot.urdf")
    text = path.read_text()
    assert "design configuration q" in text
    J, _ = pinocchio_jacobian(text, d.q)
    np.testing.assert_allclose(J[list(d.task_rows)], d.jacobian, atol=ATOL_REALIZATION)
    model = yourdfpy.URDF.load(str(path))
    model.update_cfg(d.q)
    T = model.get_transform("tool", "world")
    np.testing.assert_allclose(T, forward_kinematics(d.robot, d.q), atol=ATOL_ORACLE)
    # finite-difference Jacobian through yourdfpy's forward kinematics
    h, Jfd = 1e-6, np.empty((3, d.n))
    for i in range(d.n):
        dq = np.zeros(d.n)
        dq[i] = h
        model.update_cfg(d.q + dq)
        p_plus = model.get_transform("tool", "world")[:3, 3]
        model.update_cfg(d.q - dq)
        Jfd[:, i] = (p_plus - model.get_transform("tool", "world")[:3, 3]) / (2 * h)
    np.testing.assert_allclose(Jfd, d.full_jacobian[:3], atol=1e-7)


def test_rpy_round_trip_including_gimbal_lock():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(0)
    mats = [random_transform(rng)[:3, :3] for _ in range(20)]
    mats += [Rotation.from_euler("ZYX", [0.3, s * np.pi / 2, 0.0]).as_matrix() for s in (1, -1)]
    for R in mats:
        roll, pitch, yaw = rpy_from_rotation(R)
        back = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
        np.testing.assert_allclose(back, R, atol=1e-12)


def test_to_rtb_matches():
    pytest.importorskip("roboticstoolbox", reason="needs pip install ftdesign[rtb]")
    rng = np.random.default_rng(7)
    r = random_robot(rng, 5)
    q = rng.normal(size=5)
    np.testing.assert_allclose(to_rtb(r).jacob0(q), geometric_jacobian(r, q), atol=ATOL_ORACLE)
    d = realize_planar(isotropic_jacobian(2, [1, 1, 1]))
    np.testing.assert_allclose(to_rtb(d).jacob0(d.q)[:2], d.jacobian, atol=ATOL_REALIZATION)


def test_to_rtb_without_the_extra_names_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "roboticstoolbox", None)
    r = DHRobot((DHLink(1.0, 0.0, 0.0),))
    with pytest.raises(ImportError, match=r"pip install ftdesign\[rtb\]"):
        to_rtb(r)


def test_export_type_errors():
    with pytest.raises(TypeError, match="expected a DHRobot or a RobotDesign"):
        urdf_string("robot")
    with pytest.raises(TypeError, match="expected a DHRobot or a RobotDesign"):
        to_rtb(3)


def test_urdf_name_is_sanitized():
    r = DHRobot((DHLink(1.0, 0.0, 0.0),), name='a "b" <c>')
    assert '<robot name="a__b___c_">' in urdf_string(r)
