"""``sweep`` under joint limits that leave little or no motion (issue 25, item 4).

Limits that stop every joint, or all but one, leave a planar arm a point or a curve, which
no sampled workspace point lies on: they are refused. Narrow limits that no design can
satisfy at any workspace point are reported as such, with exit 2. A design that reaches no
point has a NaN objective and is never ranked, neither by the library nor in the table.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.sweep import SweepSpec, run_sweep

from ._helpers import assert_one_line_error, run

SMALL = ["sweep", "--points", "50", "--manifold-samples", "72", "--backend", "numpy",
         "--workers", "1"]


def deg_pairs(*pairs: tuple[float, float]) -> tuple[tuple[float, float], ...]:
    return tuple((float(np.radians(lo)), float(np.radians(hi))) for lo, hi in pairs)


@pytest.mark.parametrize("limits", [
    (0, 0, 0, 0, 0, 0),             # every joint stopped (the reported run)
    (-180, 180, 0, 0, 5, 5),        # one joint moves: a circle at most
    (30, 30, -90, 90, 10, 10),
])
def test_limits_that_leave_at_most_one_joint_moving_are_refused(capsys, limits):
    code, out, err = run(capsys, ["sweep", "--step", "0.25", "--points", "50",
                                  "--joint-limits", *limits])
    assert_one_line_error(code, err, "joint limits", "move")
    assert out == ""


def test_the_library_refuses_them_too():
    with pytest.raises(ValueError, match="joint limits let 0 joints move"):
        SweepSpec(step=0.25, points=50, joint_limits=deg_pairs((0, 0), (0, 0), (0, 0)))
    with pytest.raises(ValueError, match="joint limits let 1 joint move"):
        SweepSpec(step=0.25, points=50, joint_limits=deg_pairs((-90, 90), (0, 0), (0, 0)))
    SweepSpec(step=0.25, points=50, joint_limits=deg_pairs((-90, 90), (0, 0), (-5, 5)))


def test_limits_no_design_can_meet_anywhere_are_reported(capsys):
    # every joint within 1e-4 deg of 10 deg: no sampled point is reached by any design,
    # not even by the designs with one link (which reach a circle at every angle unlimited)
    narrow = ["--joint-limits", "10", "10.0001", "10", "10.0001", "10", "10.0001"]
    code, out, err = run(capsys, [*SMALL, "--step", "0.25", *narrow, "--json"])
    assert_one_line_error(code, err, "no design", "workspace point")
    assert out == ""
    spec = SweepSpec(step=0.25, points=50, manifold_samples=72, backend="numpy",
                     joint_limits=deg_pairs(*[(10, 10.0001)] * 3))
    with pytest.raises(ValueError, match="no design"):
        run_sweep(spec)


def test_one_link_designs_respect_the_limits():
    """A design with one link reaches the points whose direction its joints' ranges allow,
    with joint angles inside the limits (not every point of its circle, nor angles outside
    the limits)."""
    limits = deg_pairs((10, 40), (-180, 180), (0, 0))
    res = run_sweep(SweepSpec(step=0.5, points=50, manifold_samples=72, backend="numpy",
                              joint_limits=limits))
    lim = np.asarray(limits)
    for lengths in ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]):
        i = res.find(lengths)
        d = res.design(i)
        assert d.objective == 0.0
        q = d.configurations
        inside = (np.mod(q - lim[:, 0], 2 * np.pi) <= lim[:, 1] - lim[:, 0] + 1e-12)
        assert inside.all(), (lengths, np.degrees(q))
        # the configuration puts the end effector on the reported location
        a = int(np.flatnonzero(lengths)[0])
        angle = np.sum(q[: a + 1])
        np.testing.assert_allclose(d.locations[0], [np.cos(angle), np.sin(angle)],
                                   atol=1e-12)
    only_first = res.design(res.find([1.0, 0.0, 0.0]))
    direction = np.degrees(np.arctan2(only_first.locations[0, 1], only_first.locations[0, 0]))
    assert 10 - 1e-9 <= direction <= 40 + 1e-9


def test_designs_that_reach_no_point_are_never_ranked(capsys):
    # joint 3 stopped: the designs without a first link reach only their outer circle
    limits = ["--joint-limits", "-180", "180", "-180", "180", "0", "0"]
    res = run_sweep(SweepSpec(step=0.5, points=50, manifold_samples=72, backend="numpy",
                              joint_limits=deg_pairs((-180, 180), (-180, 180), (0, 0))))
    obj = res.objective()
    unreached = np.flatnonzero(np.isnan(obj))
    assert unreached.tolist() == [res.find([0.0, 0.5, 0.5])]
    ranked = res.ranking()
    assert set(ranked.tolist()) == set(np.flatnonzero(np.isfinite(obj)).tolist())
    assert np.all(np.diff(obj[ranked]) <= 0)
    assert res.best_index() == ranked[0]

    code, out, err = run(capsys, [*SMALL, "--step", "0.5", *limits])
    assert code == 0, err
    table = out.split("best designs", 1)[1]
    assert "nan" not in table.lower()
    assert "1 of 6 designs reach no workspace point" in " ".join(out.split())

    code, out, err = run(capsys, [*SMALL, "--step", "0.5", *limits, "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert doc["best"]["objective"]["value"] == pytest.approx(float(obj[ranked[0]]))
