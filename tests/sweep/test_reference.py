"""The Section IV engine against a straightforward reference implementation.

The reference shares no code with :mod:`ftdesign.sweep` beyond numpy: it takes explicit
workspace points (with their polar angles), samples each self-motion manifold by the
*absolute* angles of links 3..n on a grid (the engine uses the *relative* angles of joints
3..n and the radius only), solves the first two links by 2R inverse kinematics (both elbow
branches), builds every Jacobian column as z x (p_e - p_i) from its own forward kinematics
and takes batched numpy SVDs of the reduced Jacobians.

Sampling tolerance: both implementations maximize the same continuous function over two
different samplings of the same manifolds, and each misses the true maximum. sigma_min is
1-Lipschitz in the Jacobian (Weyl) and a change of the sampled angles by h moves every
column by at most h times the total length (1), so per point the two agree within a
first-order bound PER_POINT_ATOL = sqrt(n - 1) * h (the maximum may sit on the boundary of a
manifold, where only reachability stops it; at 2 degrees the largest gap seen is 0.017, the
bound 0.049). The maxima over the workspace, which are what a sweep reports, are interior
smooth maxima, missed by about h^2 / 2: at 2 degrees we allow SAMPLING_ATOL = 2e-3 per
component (largest seen: 1e-3) and 4 * SAMPLING_ATOL for the objective, a sum of four, and
check that the gap shrinks when the sampling is refined.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ftdesign.sweep import (
    FailureCases,
    SweepSpec,
    configurations_from_samples,
    eq30_cases,
    evaluate_design,
    manifold_samples,
    point_maxima,
    sample_values,
    workspace_points,
)

#: Agreement of engine and reference maxima at 2 degree manifold sampling (see above).
SAMPLING_ATOL = 2e-3
#: The same computation through the numpy and the compiled loop.
BACKEND_ATOL = 1e-12


def reference_configurations(lengths, point, samples):
    """Explicit manifold samples of ``point``: joint angles, shape (S, n)."""
    lengths = np.asarray(lengths, float)
    n = lengths.size
    grid = np.arange(samples) * 2 * np.pi / samples
    absolute_rest = np.array(np.meshgrid(*[grid] * (n - 2), indexing="ij")).reshape(n - 2, -1).T
    rest = (lengths[2:] * np.stack([np.cos(absolute_rest), np.sin(absolute_rest)], -1)
            .transpose(2, 0, 1)).sum(-1).T  # (S, 2) sum of links 3..n
    W = np.asarray(point, float) - rest
    w2 = (W ** 2).sum(-1)
    l1, l2 = lengths[:2]
    c2 = (w2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    ok = np.abs(c2) <= 1
    out = []
    for sign in (1.0, -1.0):
        s2 = sign * np.sqrt(np.clip(1 - c2 ** 2, 0, None))
        t2 = np.arctan2(s2, c2)
        phi1 = np.arctan2(W[:, 1], W[:, 0]) - np.arctan2(l2 * s2, l1 + l2 * c2)
        phi = np.column_stack([phi1, phi1 + t2, absolute_rest])
        theta = np.diff(phi, axis=1, prepend=0.0)
        out.append(theta[ok])
    return np.concatenate(out)


def reference_jacobian(lengths, theta):
    phi = np.cumsum(theta, axis=-1)
    links = np.asarray(lengths) * np.stack([np.cos(phi), np.sin(phi)], -1).transpose(2, 0, 1)
    links = links.transpose(1, 2, 0)  # (S, n, 2)
    to_end = np.cumsum(links[:, ::-1], axis=1)[:, ::-1]  # p_e - p_i
    return np.stack([-to_end[..., 1], to_end[..., 0]], axis=1)  # (S, 2, n)


def reference_component_maxima(lengths, points, weights, samples, limits=None):
    """(c, K) maxima of each case's component over every point's manifold samples."""
    weights = np.asarray(weights, float)
    n = len(lengths)
    out = np.full((len(weights), len(points)), -np.inf)
    for k, p in enumerate(points):
        q = reference_configurations(lengths, p, samples)
        if limits is not None:
            lim = np.asarray(limits)
            inside = np.mod(q - lim[:, 0], 2 * np.pi) <= lim[:, 1] - lim[:, 0]
            q = q[np.all(inside, axis=1)]
        if len(q) == 0:
            continue
        J = reference_jacobian(lengths, q)
        smin = np.stack([np.linalg.svd(np.delete(J, f, axis=-1), compute_uv=False)[:, -1]
                         for f in range(n)], -1)
        out[:, k] = (smin @ weights.T).max(axis=0)
    return out


def assert_sampled_close(ref, got, samples, n, smooth_atol=SAMPLING_ATOL):
    """Per point within the first-order bound, workspace maxima within ``smooth_atol``."""
    both = np.isfinite(ref) & np.isfinite(got)
    per_point_atol = np.sqrt(n - 1) * 2 * np.pi / samples
    assert np.max(np.abs(ref[both] - got[both])) <= per_point_atol
    best_ref = np.where(both, ref, -np.inf).max(axis=1)
    best_got = np.where(both, got, -np.inf).max(axis=1)
    assert np.max(np.abs(best_ref - best_got)) <= smooth_atol


DESIGNS_3R = [(0.3, 0.3, 0.4), (0.43, 0.29, 0.28), (0.2, 0.6, 0.2), (0.6, 0.3, 0.1),
              (0.5, 0.5, 0.0), (0.1, 0.1, 0.8)]


@pytest.mark.parametrize("lengths", DESIGNS_3R)
def test_engine_matches_reference(lengths):
    samples = 180
    pts = workspace_points(lengths, 60)
    cases = eq30_cases(3)
    ref = reference_component_maxima(lengths, pts, cases.weights, samples)
    got = point_maxima(manifold_samples(lengths, samples), pts, cases, backend="numpy")
    # a point reached by one sampling is reached by the other
    assert np.array_equal(np.isfinite(ref), np.isfinite(got))
    both = np.isfinite(ref)
    per_point_atol = np.sqrt(2) * 2 * np.pi / samples
    assert np.max(np.abs(ref[both] - got[both])) <= per_point_atol
    # what a sweep reports: maxima over the workspace
    ref_best, got_best = ref.max(axis=1), got.max(axis=1)
    assert np.max(np.abs(ref_best - got_best)) <= SAMPLING_ATOL
    assert abs(ref.sum(axis=0).max() - got.sum(axis=0).max()) <= 4 * SAMPLING_ATOL


def test_gap_to_reference_shrinks_with_finer_sampling():
    lengths = (0.43, 0.29, 0.28)
    pts = workspace_points(lengths, 25)
    cases = eq30_cases(3)
    gaps = []
    for samples in (90, 360):
        ref = reference_component_maxima(lengths, pts, cases.weights, samples)
        got = point_maxima(manifold_samples(lengths, samples), pts, cases, backend="numpy")
        gaps.append(np.max(np.abs(ref - got)))
    assert gaps[1] < gaps[0] / 2


def test_design_objective_matches_reference_both_variants():
    lengths = (0.3, 0.3, 0.4)
    spec = SweepSpec(points=150, manifold_samples=180, backend="numpy")
    out = evaluate_design(lengths, spec)
    pts = workspace_points(lengths, 150)
    ref = reference_component_maxima(lengths, pts, eq30_cases(3).weights, 180)
    assert abs(out["same_objective"] - ref.sum(axis=0).max()) <= 4 * SAMPLING_ATOL
    assert np.max(np.abs(out["any_components"] - ref.max(axis=1))) <= SAMPLING_ATOL


def test_weighted_custom_cases_match_reference():
    lengths = (0.35, 0.25, 0.4)
    probs = [[0.5, 0.3, 0.2], [0.1, 0.0, 0.9]]
    cases = FailureCases.from_probabilities(probs, case_weights=[2.0, 0.5])
    pts = workspace_points(lengths, 40)
    ref = reference_component_maxima(lengths, pts, cases.weights, 180)
    got = point_maxima(manifold_samples(lengths, 180), pts, cases, backend="numpy")
    assert_sampled_close(ref, got, 180, 3)
    spec = SweepSpec(points=40, manifold_samples=180, probabilities=tuple(map(tuple, probs)),
                     case_weights=(2.0, 0.5), backend="numpy")
    out = evaluate_design(lengths, spec)
    assert out["same_objective"] == pytest.approx(np.max([2.0, 0.5] @ got), abs=1e-12)


def test_four_joints_match_reference():
    lengths = (0.3, 0.25, 0.25, 0.2)
    pts = workspace_points(lengths, 12)
    cases = eq30_cases(4)
    ref = reference_component_maxima(lengths, pts, cases.weights, 36)
    got = point_maxima(manifold_samples(lengths, 36), pts, cases, backend="numpy")
    # 10 degree sampling of a 2-D manifold: smooth tolerance scaled by (10/2)^2
    assert_sampled_close(ref, got, 36, 4, 25 * SAMPLING_ATOL)


def test_joint_limits_match_reference_and_break_rotation_symmetry():
    lengths = (0.4, 0.3, 0.3)
    limits = np.radians([[-60.0, 90.0], [0.0, 150.0], [-120.0, 30.0]])
    pts = workspace_points(lengths, 50)
    cases = eq30_cases(3)
    for samples in (720, 180):
        ms = manifold_samples(lengths, samples, mirror=False, limits=limits)
        got = point_maxima(ms, pts, cases, limits=limits)
        ref = reference_component_maxima(lengths, pts, cases.weights, samples, limits=limits)
        both = np.isfinite(ref) & np.isfinite(got)
        assert both[0].sum() >= 10
        # Limits cut the manifolds and the maxima sit on the cuts, where the two samplings
        # differ to first order: workspace maxima within the first-order bound ...
        best_ref = np.where(both, ref, -np.inf).max(axis=1)
        best_got = np.where(both, got, -np.inf).max(axis=1)
        assert np.max(np.abs(best_ref - best_got)) <= np.sqrt(2) * 2 * np.pi / samples
    # ... and every per-point maximum of the engine is realized by an admissible
    # configuration whose reference value (explicit Jacobian, SVD) is that maximum.
    for k in np.flatnonzero(both[0])[::4]:
        vals = sample_values(ms, pts[k], cases, limits=limits)
        for c in range(len(cases)):
            b, j = np.unravel_index(np.argmax(vals[c]), vals[c].shape)
            q = configurations_from_samples(ms, pts[k], j, b)
            assert np.all(np.mod(q - limits[:, 0], 2 * np.pi) <= np.ptp(limits, axis=1) + 1e-9)
            J = reference_jacobian(lengths, q[None])
            smin = [np.linalg.svd(np.delete(J, f, -1), compute_uv=False)[0, -1]
                    for f in range(3)]
            assert cases.weights[c] @ smin == pytest.approx(got[c, k], abs=1e-12)
    # rotating the points changes the answer under limits (and does not without)
    c, s = np.cos(2.0), np.sin(2.0)
    rotated = pts @ np.array([[c, s], [-s, c]])
    got_rot = point_maxima(ms, rotated, cases, limits=limits)
    assert not np.array_equal(np.isfinite(got), np.isfinite(got_rot))
    free = manifold_samples(lengths, 180)
    np.testing.assert_allclose(point_maxima(free, rotated, cases, backend="numpy"),
                               point_maxima(free, pts, cases, backend="numpy"), atol=1e-12)


@pytest.mark.parametrize("lengths", [(0.3, 0.3, 0.4), (0.0, 0.5, 0.5), (0.2, 0.0, 0.8),
                                     (0.25, 0.25, 0.25, 0.25), (0.0, 0.3, 0.3, 0.4)])
def test_numba_and_numpy_backends_agree(lengths):
    pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
    pts = workspace_points(lengths, 300)
    cases = eq30_cases(len(lengths))
    ms = manifold_samples(lengths, 72)
    a = point_maxima(ms, pts, cases, backend="numpy")
    b = point_maxima(ms, pts, cases, backend="numba")
    assert np.array_equal(np.isfinite(a), np.isfinite(b))
    fin = np.isfinite(a)
    assert np.max(np.abs(a[fin] - b[fin]), initial=0.0) <= BACKEND_ATOL


@pytest.mark.parametrize("lengths", [(0.4, 0.6, 0.0), (0.5, 0.0, 0.5), (0.3, 0.3, 0.4, 0.0),
                                     (0.3, 0.3, 0.4)])
def test_equal_samples_are_evaluated_once_to_the_same_maxima(lengths, monkeypatch):
    """A zero link makes the samples of a manifold equal (to the bit, or a few variants of
    rounding); the compiled route keeps one of each, and its maxima are those of all."""
    pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
    import ftdesign.sweep.kernel as kernel

    pts = workspace_points(lengths, 400)
    cases = eq30_cases(len(lengths))
    ms = manifold_samples(lengths, 180)
    prep = kernel._prepared(ms)
    _, _, fixed, arrays = prep.stacked()
    keep = kernel._distinct_samples(prep.rho2, fixed, *arrays)
    if len(lengths) == 3 and lengths[-1] == 0.0:  # the samples differ only by link 3
        assert keep is not None and keep.size <= 4
    if 0.0 not in lengths:
        assert keep is None
    once = point_maxima(ms, pts, cases, backend="numba")
    monkeypatch.setattr(kernel, "_distinct_samples", lambda *a: None)
    every = point_maxima(ms, pts, cases, backend="numba")
    np.testing.assert_array_equal(once, every)


@given(st.floats(0.05, 0.9), st.floats(0.05, 0.9), st.floats(0.0, 2 * np.pi))
def test_maxima_invariant_under_base_rotation(a, b, angle):
    if a + b >= 0.95:
        a, b = a / 2, b / 2
    lengths = (a, b, 1 - a - b)
    pts = workspace_points(lengths, 20)
    c, s = np.cos(angle), np.sin(angle)
    ms = manifold_samples(lengths, 60)
    cases = eq30_cases(3)
    np.testing.assert_allclose(point_maxima(ms, pts @ np.array([[c, s], [-s, c]]), cases,
                                            backend="numpy"),
                               point_maxima(ms, pts, cases, backend="numpy"), atol=1e-12)


def test_mirror_reduction_is_exact():
    lengths = (0.35, 0.4, 0.25)
    pts = workspace_points(lengths, 80)
    cases = eq30_cases(3)
    half = point_maxima(manifold_samples(lengths, 90, mirror=True), pts, cases,
                        backend="numpy")
    full = point_maxima(manifold_samples(lengths, 90, mirror=False), pts, cases,
                        backend="numpy")
    np.testing.assert_allclose(half, full, atol=1e-12)


def test_degenerate_designs_are_zero():
    # all links but one of zero length: every reduced Jacobian has rank <= 1
    for lengths in [(1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)]:
        out = evaluate_design(lengths, SweepSpec(points=20, manifold_samples=36))
        assert out["same_objective"] == 0.0
        assert np.all(out["any_components"] == 0.0)


@st.composite
def _designs(draw):
    """Link lengths (3 or 4 links, some possibly zero) and non-negative case rows."""
    n = draw(st.sampled_from([3, 3, 4]))
    lengths = [draw(st.sampled_from([0.0, 0.05, 0.2, 0.3, 0.5, 0.7])) for _ in range(n)]
    if sum(lengths[1:]) == 0.0:
        lengths[-1] = 0.4
    rows = draw(st.lists(st.lists(st.sampled_from([0.0, 0.0, 0.25, 0.5, 1.0]), min_size=n,
                                  max_size=n).filter(lambda r: sum(r) > 0),
                         min_size=1, max_size=5))
    samples = draw(st.sampled_from([24, 36, 90]))
    points = draw(st.integers(20, 700))
    return lengths, rows, samples, points


def _built(design):
    """The manifold samples, workspace points and cases of a drawn design."""
    lengths, rows, samples, points = design
    total = sum(lengths)
    lengths = [x / total for x in lengths]
    return (manifold_samples(lengths, samples), workspace_points(lengths, points),
            FailureCases.from_probabilities(rows))


@given(_designs())
def test_compiled_maxima_equal_the_numpy_route_to_the_last_bit(design):
    # the compiled loop skips samples by a Lipschitz bound and visits only reachable runs of
    # points; maxima are exact, so it must equal the numpy route's dense maxima bit for bit
    pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
    ms, pts, cases = _built(design)
    a = point_maxima(ms, pts, cases, backend="numpy")
    b = point_maxima(ms, pts, cases, backend="numba")
    assert np.array_equal(a, b)


@given(_designs(), st.integers(0, 2**32 - 1))
def test_compiled_sample_values_equal_the_numpy_route_to_the_last_bit(design, seed):
    # the configuration recovery reads these values for ties, so they must be identical
    pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
    from ftdesign.sweep.kernel import points_sample_values

    ms, pts, cases = _built(design)
    pick = pts[np.random.default_rng(seed).choice(len(pts), size=min(4, len(pts)))]
    a = points_sample_values(ms, pick, cases, backend="numpy")
    b = points_sample_values(ms, pick, cases, backend="numba")
    assert np.array_equal(a, b)


@given(_designs(), st.lists(st.sampled_from([0.0, 0.5, 1.0, 3.0]), min_size=5, max_size=5))
def test_compiled_objective_maxima_equal_the_table_reduction_to_the_last_bit(design, lam):
    # the compiled route finds both objectives' maxima without the whole table (a pruned
    # pass, then exact evaluation of the points that can still hold the "same" maximum);
    # points, values and the first-index tie rule must be those of reducing the table
    pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
    from ftdesign.sweep.kernel import design_maxima

    ms, pts, cases = _built(design)
    lam = lam[:len(cases)]
    if sum(lam) == 0.0:
        lam[0] = 1.0
    cases = FailureCases(weights=cases.weights, case_weights=np.array(lam),
                         labels=cases.labels)
    a = design_maxima(ms, pts, cases, backend="numpy")
    b = design_maxima(ms, pts, cases, backend="numba")
    assert (a is None) == (b is None)
    if a is None:
        return
    assert a.same_point == b.same_point
    assert list(a.any_points) == list(b.any_points)
    np.testing.assert_array_equal(a.same_values, b.same_values)
    np.testing.assert_array_equal(a.any_values, b.any_values)


def test_objective_maxima_at_paper_resolution_equal_the_table_reduction():
    # full size: 5000 points, 1 degree, the eq. (30) cases (where plateaus of near-equal
    # maxima are common), on designs of the grid's interior and edges
    pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
    from ftdesign.sweep.kernel import design_maxima

    cases = eq30_cases(3)
    for lengths in [(0.3, 0.3, 0.4), (0.46, 0.14, 0.4), (0.1, 0.1, 0.8), (0.02, 0.9, 0.08),
                    (0.5, 0.0, 0.5)]:
        ms = manifold_samples(lengths, 360, mirror=True)
        pts = workspace_points(lengths, 5000)
        G = point_maxima(ms, pts, cases, backend="numba")
        b = design_maxima(ms, pts, cases, backend="numba")
        total = cases.case_weights[0] * G[0]
        for c in range(1, len(cases)):
            total = total + cases.case_weights[c] * G[c]
        assert b.same_point == int(np.argmax(total))
        np.testing.assert_array_equal(b.same_values, G[:, b.same_point])
        assert list(b.any_points) == [int(np.argmax(g)) for g in G]
        np.testing.assert_array_equal(b.any_values, G.max(axis=1))
