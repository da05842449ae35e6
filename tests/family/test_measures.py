"""Global measures of family members: F over the workspace, the collision ban, ranking."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign import isotropic_jacobian
from ftdesign.family import enumerate_family
from ftdesign.family.characterize import FamilySettings, characterize_member
from ftdesign.family.collision import collision_map
from ftdesign.family.exclusion import planar_exclusion, sampled_exclusion
from ftdesign.family.geometry import scale_design, total_length
from ftdesign.family.local import planar_distribution, sampled_distribution
from ftdesign.family.ranking import pareto_front, rank_family
from ftdesign.family.study import family_from_document, study_family
from ftdesign.ftw.planar import planar_ftw
from ftdesign.kinematics import DHLink, DHRobot
from ftdesign.realize import realize_planar

pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

#: Small enough for a test (about a second per planar member).
TINY = FamilySettings.preset(
    "quick", resolution=32, search_resolution=14, refine_resolution=18, maxiter=3,
    refine_iterations=4, lock_samples=16, points=150, manifold_samples=36,
    exclusion_resolution=24, exclusion_lock_samples=8, exclusion_samples=36,
    collision_resolution=64)

A = np.radians([[-60, 60], [-100, 120], [-150, 90]])


def _free(q):
    return np.ones(np.shape(q)[:-1], bool)


def test_scaling_to_a_total_length():
    d = realize_planar(isotropic_jacobian(2, [1, 1, 1]))
    s = scale_design(d, 2.0)
    assert total_length(s) == pytest.approx(2.0)
    np.testing.assert_allclose(s.jacobian, d.jacobian * 2.0 / total_length(d))
    np.testing.assert_allclose(s.q, d.q)
    with pytest.raises(ValueError, match="positive"):
        scale_design(d, 0.0)


def test_planar_distribution_bounds():
    d = planar_distribution([0.3, 0.3, 0.4], points=300, samples=72)
    # F at a point is a w-weighted sum of post-failure sigma_min at one configuration, each
    # at most its own maximum: mean F <= w . mean of the maxima
    assert d.fault_tolerance_mean <= d.post_failure_mean.mean() + 1e-12
    assert 0 < d.fault_tolerance_p10 < d.fault_tolerance_mean
    assert d.points == 300
    # joint limits never raise the best F at a point
    lim = planar_distribution([0.3, 0.3, 0.4], None, np.radians([[-180, 180], [0, 90],
                                                                  [0, 90]]),
                              points=300, samples=72)
    assert lim.points < 300
    assert lim.fault_tolerance_mean <= d.fault_tolerance_mean + 0.02


def test_sampled_distribution_agrees_with_the_planar_kernel():
    arm = DHRobot(tuple(DHLink(v, 0.0, 0.0) for v in (0.3, 0.3, 0.4)))
    s = sampled_distribution(arm, "planar", samples=1 << 14, resolution=16, backend="numpy")
    p = planar_distribution([0.3, 0.3, 0.4], points=600, samples=180)
    assert s.fault_tolerance_mean == pytest.approx(p.fault_tolerance_mean, rel=0.1)
    np.testing.assert_allclose(s.post_failure_mean, p.post_failure_mean, rtol=0.12)


def test_exclusion_without_a_ban_matches_the_exact_ftw():
    L = [1 / 3, 1 / 3, 1 / 3]
    e = planar_exclusion(L, A, _free, resolution=48, lock_samples=60, samples=180)
    r = planar_ftw(L, artificial_limits=A, resolution=48)
    assert len(set(e.ftw_area.values())) == 1
    assert e.ftw_area["none"] == pytest.approx(r.ftw_measure, abs=2 * e.cell_measure)
    assert e.pre_failure_area["none"] == pytest.approx(r.pre_failure_measure, rel=0.01)
    assert e.expected_tolerant_area["none"] == pytest.approx(r.expected_tolerant_measure,
                                                             rel=0.01)


def test_the_ban_only_removes_and_both_routes_agree():
    L = [1 / 3, 1 / 3, 1 / 3]
    arm = DHRobot(tuple(DHLink(v, 0.0, 0.0) for v in L))
    cm = collision_map(arm, 0.03, resolution=128)
    e = planar_exclusion(L, A, cm.free, resolution=64, lock_samples=30, samples=90)
    for q in ("pre_failure_area", "ftw_area", "expected_tolerant_area"):
        v = getattr(e, q)
        assert v["both"] <= min(v["before"], v["after"]) + 1e-12
        assert max(v["before"], v["after"]) <= v["none"] + 1e-12
    assert e.kept("ftw_area", "after") < 0.9  # link 3 folding over link 1 matters here
    s = sampled_exclusion(arm, A, cm.free, dim=2, resolution=64, lock_samples=30,
                          samples=1 << 13)
    assert s.kept("ftw_area", "both") == pytest.approx(e.kept("ftw_area", "both"), abs=0.08)


def test_pareto_front():
    v = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.5, 0.5, 1.0], [0.4, 0.4, 1.0]])
    assert pareto_front(v).tolist() == [True, True, True, False]
    assert pareto_front(np.ones((3, 2))).tolist() == [True, True, True]
    with pytest.raises(ValueError, match="shape"):
        pareto_front([1.0, 2.0])


@pytest.fixture(scope="module")
def study():
    fam, p = family_from_document(realize_planar(isotropic_jacobian(2, [1, 1, 1])).to_dict())
    return study_family(fam, p, settings=TINY)


def test_study_members_and_ranking(study):
    assert len(study.measures) == 4
    for m in study.measures:
        assert total_length(m.design) == pytest.approx(1.0)
        v = m.summary()
        assert v["ftw_area"] <= v["pre_failure_area"] and v["expected_fraction"] <= 1
        assert 0 < v["collision_free_fraction"] <= 1
        # at total length 1 every member of this family reaches the whole disc
        assert v["pre_failure_area"] == pytest.approx(np.pi, rel=0.05)
    R = [r.values["expected_tolerant_area"] for r in study.ranking.rows]
    assert R == sorted(R, reverse=True)
    assert study.ranking.recommended in study.ranking.pareto
    assert study.ranking.rows[0].pareto  # the largest R is never dominated
    assert "Pareto" in study.ranking.reason
    # members of equal local fault tolerance (at sigma = 1) differ globally
    assert study.spread("ftw_area")["max"] > 1.2 * study.spread("ftw_area")["min"]
    table = study.ranking.table()
    assert table.count("\n") == 5 and "| 1 |" in table


def test_joint_limits_give_the_unlimited_reference_too():
    fam = enumerate_family("planar", isotropic_jacobian(2, [1, 1, 1]))
    lim = tuple((np.radians(-120.0), np.radians(120.0)) for _ in range(3))
    m = characterize_member(fam.members[2], FamilySettings.preset(
        "quick", **{**TINY.to_dict(), "joint_limits": lim, "resolution": 24,
                    "search_resolution": 10, "refine_resolution": 12, "maxiter": 2,
                    "refine_iterations": 2, "lock_samples": 8}))
    assert m.unlimited is not None and m.unlimited.unlimited is None
    doc = m.to_dict()
    assert doc["joint_limit_effect"]["pre_failure_area"] <= 1.0 + 1e-9
    # limits found inside C are admissible without C: the reference is never worse (up to
    # the sampled lock angles of the limited sets, an outer estimate)
    for key, a, b in (("ftw_area", m.ftw, m.unlimited.ftw),
                      ("expected_tolerant_area", m.expected, m.unlimited.expected)):
        slack = (a.workspace.error_estimate + b.workspace.error_estimate) / max(b.value, 1e-9)
        assert doc["joint_limit_effect"][key] <= 1.0 + slack
    assert doc["without_joint_limits"]["pre_failure_area"] >= doc["pre_failure_area"]


def test_settings_checks():
    with pytest.raises(ValueError, match="preset"):
        FamilySettings.preset("huge")
    with pytest.raises(ValueError, match="link_radius"):
        FamilySettings(link_radius=-1.0)
    with pytest.raises(ValueError, match="lo <= hi"):
        FamilySettings(joint_limits=((1.0, 0.0), (0.0, 1.0), (0.0, 1.0)))
    with pytest.raises(ValueError, match="at least one"):
        rank_family([])


def test_the_design_configuration_of_one_fig1a_member_crosses_itself(study):
    """[sqrt2, sqrt(2/3), sqrt(2/3)] at its optimal configuration: link 3 crosses link 1
    (the independent segment distance is zero), so it collides for any link radius."""
    from ftdesign.interop.collision import world_segments

    from .test_collision import segment_distance

    free = {m.label: m.design_configuration_free for m in study.measures}
    assert list(free.values()).count(False) == 1
    m = next(m for m in study.measures if not m.design_configuration_free)
    np.testing.assert_allclose(m.member.design.link_lengths,
                               [np.sqrt(2), np.sqrt(2 / 3), np.sqrt(2 / 3)])
    seg = world_segments(m.design.robot, m.design.q)
    assert segment_distance(*seg[0], *seg[2]) == pytest.approx(0.0, abs=1e-12)
