"""The compiled positions and Jacobians of a screw chain equal the numpy route's."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign._compiled import numba_available, use_backend
from ftdesign.ftw.spatial import check_spatial_arm
from ftdesign.ftw.spatial._kinematics import ScrewChain
from ftdesign.interop.dh import dh_chain
from ftdesign.kinematics import DHLink, DHRobot


def _chains():
    arm = DHRobot((DHLink(0.1, np.pi / 2, 0.3), DHLink(0.5, 0.0, 0.0, 0.2),
                   DHLink(0.0, -np.pi / 2, 0.1), DHLink(0.4, np.pi / 3, 0.0)))
    yield check_spatial_arm(dh_chain(arm)).screw
    w = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])
    yield ScrewChain(w, np.array([[0.0, 0, 0], [0.2, 0, 0.1], [0.0, 0, 0]]),
                     np.array([True, False, True]), np.array([0.5, 0.1, 0.2]))


@pytest.mark.skipif(not numba_available(), reason="needs numba")
@pytest.mark.parametrize("sc", list(_chains()), ids=["dh-4R", "RPR"])
def test_compiled_positions_and_jacobians_match_numpy(sc):
    from ftdesign._compiled.screw import screw_positions_jacobians

    q = np.random.default_rng(1).uniform(-3, 3, (600, sc.n))
    p, J = screw_positions_jacobians(q, sc.directions, sc.points, sc.revolute, sc.tip)
    with use_backend("numpy"):
        p0, J0 = sc.positions_and_jacobians(q)
    np.testing.assert_allclose(p, p0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(J, J0, rtol=0, atol=1e-14)
    _, J1 = sc.positions_and_jacobians(q)  # the route "auto" picks for 600 configurations
    np.testing.assert_allclose(J1, J0, rtol=0, atol=1e-14)
    # and the Jacobian is the derivative of the positions (central differences)
    h = 1e-6
    for j in range(sc.n):
        dq = np.zeros(sc.n)
        dq[j] = h
        fd = (sc.positions(q[:5] + dq) - sc.positions(q[:5] - dq)) / (2 * h)
        np.testing.assert_allclose(J[:5, :, j], fd, atol=1e-7)


@pytest.mark.skipif(not numba_available(), reason="needs numba")
def test_compiled_inverse_kinematics_decides_as_the_numpy_route():
    """Same rules, the 3x3 system solved by its adjugate instead of LAPACK: the decisions
    agree, the locked joint keeps its value and every reached point is within tol."""
    from ftdesign.ftw.spatial._ik import solve

    sc = next(_chains())
    C = np.array([[-2.5, 2.5]] * sc.n)
    rng = np.random.default_rng(2)
    q = C[:, 0] + rng.random((3000, sc.n)) * (C[:, 1] - C[:, 0])
    x = sc.positions(C[:, 0] + rng.random((3000, sc.n)) * (C[:, 1] - C[:, 0]))
    x += rng.normal(0.0, 0.05, x.shape)
    starts = (q + rng.normal(0.0, 0.3, q.shape))[:, None, :]
    free = np.array([True, False, True, True])
    ok, qs, err = solve(sc, x, starts, free, C[:, 0], C[:, 1], 1e-5)
    with use_backend("numpy"):
        ok0, _, _ = solve(sc, x, starts, free, C[:, 0], C[:, 1], 1e-5)
    assert (ok != ok0).mean() <= 0.002 and ok.any() and not ok.all()
    np.testing.assert_array_equal(qs[:, 1], starts[:, 0, 1])
    assert np.all((qs[:, free] >= -2.5) & (qs[:, free] <= 2.5))
    np.testing.assert_allclose(np.linalg.norm(sc.positions(qs[ok]) - x[ok], axis=1), 0,
                               atol=1e-5)


@pytest.mark.skipif(not numba_available(), reason="needs numba")
def test_compiled_marking_gives_the_numpy_marks_and_witnesses():
    from ftdesign._compiled.screw import screw_mark

    rng = np.random.default_rng(3)
    R = np.linalg.qr(rng.normal(size=(40, 3, 3)))[0] * 4.0
    t = rng.uniform(0, 8, (40, 3))
    X = rng.uniform(-1, 1, (300, 3))
    hit, wit, out = screw_mark(R, t, X, (8, 8, 8))
    P = np.floor(np.einsum("kab,mb->kma", R, X) + t[:, None, :]).astype(int).reshape(-1, 3)
    inside = np.all((P >= 0) & (P < 8), axis=1)
    flat = (P[:, 0] * 8 + P[:, 1]) * 8 + P[:, 2]
    assert out == int((~inside).sum())
    expect = np.zeros(512, bool)
    expect[flat[inside]] = True
    np.testing.assert_array_equal(hit, expect)
    last = np.full(512, -1)
    for code in np.flatnonzero(inside):  # the last point (motion-major order) is the witness
        last[flat[code]] = code
    np.testing.assert_array_equal(wit, last)
