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
