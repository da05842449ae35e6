"""optimize_at_pose maximizing the velocity-limited F_v (``--pose-objective velocity``)."""

from __future__ import annotations

import numpy as np
import pytest

from tests._extras import needs_example_robots


@pytest.fixture(scope="module")
def panda(panda_urdf):
    from ftdesign.interop.urdf import load_urdf

    return load_urdf(panda_urdf, "panda_hand_tcp")


@needs_example_robots
@pytest.mark.filterwarnings("ignore:optimize_at_pose stopped without converging")
def test_optimize_at_pose_maximizes_f_v(panda):
    from ftdesign.analysis import optimize_at_pose
    from ftdesign.kinematics import task_jacobian, task_space
    from ftdesign.velocity import analyze_velocity

    v = panda.velocity_limits
    target = (0.4, 0.1, 0.5)
    by_f = optimize_at_pose(panda, target, task="position", starts=0)
    # from the configuration that maximizes F at the pose: F_v can only improve on it
    by_v = optimize_at_pose(panda, target, task="position", starts=0, velocity_limits=v,
                            q0=by_f.configuration)
    J = task_jacobian(panda.jacobian(np.array([by_v.configuration, by_v.start,
                                               by_f.configuration])), task_space("position"))
    Fv = analyze_velocity(J, v).fault_tolerance_velocity
    assert by_v.fault_tolerance_velocity == pytest.approx(Fv[0], rel=1e-12)
    assert by_v.start_fault_tolerance_velocity == pytest.approx(Fv[1], rel=1e-12)
    assert Fv[0] >= Fv[1]
    assert Fv[0] >= Fv[2]  # F_v where it was maximized beats F_v where F was
    np.testing.assert_allclose(by_v.start, by_f.configuration, atol=1e-9)
    assert by_f.fault_tolerance_velocity is None and "objective" not in by_f.to_dict()
    d = by_v.to_dict()
    assert d["objective"] == "fault_tolerance_velocity" and by_v.position_error < 1e-8


