"""Issue 25 item 2: a prismatic joint's range is in metres wherever joint limits are shown or
taken (``workspace`` table and JSON ``joint_units``, ``--joint-limits`` and
``--artificial-limits`` per joint unit, ``analyze``'s joint table); revolute ranges stay in
degrees."""

from __future__ import annotations

import json

import pytest

from tests._extras import needs
from tests.arm.test_load_arm import PRISMATIC_URDF

from ._helpers import assert_one_line_error, run

pytestmark = needs("pinocchio")

FAST = ["--resolution", 8, "--lock-samples", 3]


@pytest.fixture()
def urdf(tmp_path):
    p = tmp_path / "rrpr.urdf"
    p.write_text(PRISMATIC_URDF)
    return p


def test_workspace_json_says_metres(urdf, capsys):
    code, out, err = run(capsys, ["workspace", "--urdf", urdf, "--ee", "tool", *FAST, "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert doc["schema"] == "ftdesign/workspace/2"
    assert doc["joint_units"] == ["deg", "deg", "m", "deg"]
    assert doc["joint_limits"][2] == pytest.approx([-0.1, 0.1])
    assert doc["artificial_limits"][2] == pytest.approx([-0.1, 0.1])
    assert doc["joint_limits"][0] == pytest.approx([-57.29577951, 57.29577951])


def test_workspace_table_says_metres(urdf, capsys):
    code, out, err = run(capsys, ["workspace", "--urdf", urdf, "--ee", "tool", *FAST])
    assert code == 0, err
    row = next(line for line in out.splitlines() if line.strip("│ ").startswith("3 "))
    assert " m " in row and "[-0.1, 0.1]" in row and "-5.7" not in row


def test_typed_limits_are_metres_for_the_prismatic_joint(urdf, capsys):
    code, out, err = run(capsys, ["workspace", "--urdf", urdf, "--ee", "tool", *FAST,
                                  "--joint-limits", -45, 45, -45, 45, -0.1, 0.1, -90, 90,
                                  "--artificial-limits", -30, 30, -30, 30, -0.05, 0.05, -60, 60,
                                  "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert doc["joint_limits"][2] == pytest.approx([-0.1, 0.1])  # not +-0.1 degree
    assert doc["artificial_limits"][2] == pytest.approx([-0.05, 0.05])
    assert doc["artificial_limits"][3] == pytest.approx([-60, 60])


def test_a_prismatic_range_outside_is_said_in_metres(urdf, capsys):
    code, _, err = run(capsys, ["workspace", "--urdf", urdf, "--ee", "tool", *FAST,
                                "--artificial-limits", -30, 30, -30, 30, -0.5, 0.05, -60, 60])
    assert_one_line_error(code, err, "--artificial-limits of joint 3 must lie inside its "
                                     "limits [-0.1, 0.1] in the robot file (m), got -0.5 0.05")


def test_analyze_table_says_metres(urdf, capsys):
    code, out, err = run(capsys, ["analyze", "--urdf", urdf, "--ee", "tool", "--task",
                                  "position", "--samples", 10])
    assert code == 0, err
    rows = [line for line in out.splitlines() if "j3" in line or "j1" in line]
    j1 = next(r for r in rows if "j1" in r)
    j3 = next(r for r in rows if "j3" in r)
    assert "-57.3" in j1 and "deg" in j1
    assert "-0.1" in j3 and " m " in j3


def test_library_records_give_metres_for_the_prismatic_joint(urdf):
    """The library's own ``to_dict`` (not only the command line) writes a prismatic joint's
    limits in metres and says so in ``joint_units``, for the workspace and its optimization."""
    from ftdesign.arm import arm_from_chain
    from ftdesign.ftw import SpatialLimitSearch, failure_tolerant_workspace, optimize_limits
    from ftdesign.interop import load_urdf

    arm = arm_from_chain(load_urdf(urdf, "tool"))
    doc = failure_tolerant_workspace(arm, resolution=8, lock_samples=3).to_dict()
    assert doc["joint_units"] == ["deg", "deg", "m", "deg"]
    assert doc["joint_limits"][2] == pytest.approx([-0.1, 0.1])
    assert doc["artificial_limits"][2] == pytest.approx([-0.1, 0.1])
    assert doc["joint_limits"][0] == pytest.approx([-57.29577951, 57.29577951])
    opt = optimize_limits(arm, search=SpatialLimitSearch(
        search_resolution=6, refine_resolution=6, resolution=6, lattice=3, starts=1,
        popsize=2, maxiter=1, sweeps=1, points_per_voxel=2, lock_samples=3))
    od = opt.to_dict()
    assert od["joint_units"] == ["deg", "deg", "m", "deg"]
    lo, hi = od["artificial_limits"][2]
    assert -0.1 - 1e-9 <= lo <= hi <= 0.1 + 1e-9  # metres inside C, not radians as degrees
