"""Families of robots from one Jacobian: sign flips and joint reorders (issue item 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign import fault_tolerance, isotropic_design
from ftdesign.measures import null_space, post_failure_singular_values
from ftdesign.realize import (
    apply_signs_and_order,
    check_order,
    check_signs,
    planar_variants,
    realize,
)
from ftdesign.tolerances import ATOL_REALIZATION


@settings(max_examples=30, deadline=None)
@given(n=st.integers(4, 6), m=st.sampled_from([2, 3]), seed=st.integers(0, 2**32 - 1))
def test_signs_and_order_keep_isotropy_and_null_space_magnitudes(n, m, seed):
    rng = np.random.default_rng(seed)
    p = rng.uniform(0.05, 1.0, n)
    d = isotropic_design(m, p)
    s = rng.choice([-1, 1], n)
    o = rng.permutation(n)
    J2, w2 = apply_signs_and_order(d.jacobian, d.weights, s, o)
    np.testing.assert_allclose(J2 @ J2.T, d.sigma**2 * np.eye(m), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(null_space(J2), axis=1),
                               np.linalg.norm(d.null_space, axis=1)[o], atol=1e-10)
    np.testing.assert_allclose(post_failure_singular_values(J2),
                               post_failure_singular_values(d.jacobian)[o], atol=1e-10)
    np.testing.assert_allclose(fault_tolerance(J2, w2), d.fault_tolerance, atol=1e-12)
    kind = "planar" if m == 2 else "positioning"
    design = realize(kind, d.jacobian, signs=s, order=o)
    assert design.verification_error <= ATOL_REALIZATION
    np.testing.assert_array_equal(design.jacobian, J2)


def test_planar_designs_equal_case_counts_and_distinctness():
    d = isotropic_design(2, [1, 1, 1])
    members = planar_variants(d.jacobian, d.weights)
    assert 1 <= len(members) <= 4 * math.factorial(3)
    keys = {tuple(np.round(m.design.link_lengths, 9)) + tuple(np.round(m.design.q[1:], 9))
            for m in members}
    assert len(keys) == len(members)
    for m in members:
        assert m.signs[0] == 1
        assert m.design.verification_error <= ATOL_REALIZATION
        J2, _ = apply_signs_and_order(d.jacobian, None, m.signs, m.order)
        np.testing.assert_array_equal(m.design.jacobian, J2)
    # without reordering: the 4 sign patterns of an equal-probability 3R are all distinct
    assert len(planar_variants(d.jacobian, reorder=False)) == 4


def test_planar_designs_global_flip_is_congruent():
    """Flipping every column rotates the robot by pi: same link lengths and relative angles."""
    d = isotropic_design(2, [0.2, 0.3, 0.5])
    a = realize("planar", d.jacobian)
    b = realize("planar", d.jacobian, signs=[-1, -1, -1])
    np.testing.assert_allclose(a.link_lengths, b.link_lengths, atol=1e-12)
    np.testing.assert_allclose(np.angle(np.exp(1j * (a.q[1:] - b.q[1:]))), 0.0, atol=1e-12)


def test_planar_designs_progress_and_errors():
    calls = []
    planar_variants(isotropic_design(2, [1, 1, 1]).jacobian,
                   progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (24, 24)
    with pytest.raises(ValueError, match="2 rows"):
        planar_variants(np.ones((3, 4)))


def test_sign_and_order_checkers():
    with pytest.raises(ValueError, match=r"signs must each be \+1 or -1"):
        check_signs([1, 0, 1], 3)
    with pytest.raises(ValueError, match="one value per joint"):
        check_signs([1, 1], 3)
    with pytest.raises(TypeError, match="signs must be a 1-D sequence"):
        check_signs("++-", 3)
    with pytest.raises(ValueError, match=r"permutation of 0..2"):
        check_order([0, 0, 1], 3)
    with pytest.raises(TypeError, match="order must be a 1-D sequence of joint indices"):
        check_order([0.5, 1, 2], 3)
    with pytest.raises(ValueError, match="kind must be one of"):
        realize("prismatic", np.ones((2, 3)))
    np.testing.assert_array_equal(check_order(None, 3), [0, 1, 2])


@pytest.mark.parametrize("p", [[1, 1, 1], [0, 0, 1], [0.1, 0.2, 0.3, 0.4], [1, 1, 1, 1]])
def test_planar_designs_match_brute_force_dedupe(p):
    """Closed-form keys agree with deduplicating the realized robots themselves."""
    import itertools

    d = isotropic_design(2, p)
    n = len(p)
    brute = set()
    for order in itertools.permutations(range(n)):
        for rest in itertools.product((1, -1), repeat=n - 1):
            design = realize("planar", d.jacobian, signs=(1, *rest), order=order)
            rel = design.q[1:]
            brute.add(tuple(np.round(np.r_[design.link_lengths, np.cos(rel), np.sin(rel),
                                            d.weights[list(order)]], 9) + 0.0))
    assert len(planar_variants(d.jacobian, d.weights)) == len(brute)
