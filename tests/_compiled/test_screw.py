"""The compiled screw-form kinematics equal the numpy route of ``ScrewChain``.

:func:`ftdesign._compiled.screw.screw_positions` and
:func:`~ftdesign._compiled.screw.screw_motions` against the numpy route
(:func:`ftdesign._compiled.use_backend` ``("numpy")``) on hypothesis-generated screw chains:
random unit directions and axis points, prismatic joints mixed in, subsets of the joints,
one start point or one per configuration, angles up to hundreds of radians. Also: the
serial and threaded loops agree bit for bit, when threads are allowed
(:func:`~ftdesign._compiled._threads.kernel_threads`), and a worker process forked after
the parent ran a threaded kernel computes the same points instead of terminating.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")

from ftdesign._compiled import AUTO_MIN_BATCH, _threads, use_backend  # noqa: E402
from ftdesign._compiled.screw import screw_motions, screw_positions  # noqa: E402
from ftdesign.ftw.spatial._kinematics import ScrewChain  # noqa: E402

#: Agreement with the numpy route, relative to the chain's size.
RTOL = 1e-12


def random_screw_chain(seed: int, n: int) -> ScrewChain:
    rng = np.random.default_rng(seed)
    d = rng.standard_normal((n, 3))
    d[rng.random(n) < 0.3] = np.eye(3)[rng.integers(3)]  # some coordinate axes
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    revolute = rng.random(n) < 0.75
    points = np.where(revolute[:, None], rng.uniform(-1, 1, (n, 3)), 0.0)
    return ScrewChain(d, points, revolute, rng.uniform(-1, 1, 3))


def configurations(sc: ScrewChain, joints, B: int, span: float, seed: int) -> np.ndarray:
    q = np.random.default_rng(seed).uniform(-span, span, (B, len(joints)))
    prismatic = ~sc.revolute[np.asarray(joints, int)]
    q[:, prismatic] = np.clip(q[:, prismatic], -2.0, 2.0)
    return q


def scale_of(sc: ScrewChain) -> float:
    return 4.0 + 4.0 * sc.n  # |points|, |tip| <= sqrt(3) and prismatic travel <= 2 per joint


@st.composite
def cases(draw):
    seed = draw(st.integers(0, 2**32 - 1))
    n = draw(st.integers(1, 8))
    sc = random_screw_chain(seed, n)
    joints = sorted(draw(st.sets(st.integers(0, n - 1), min_size=1, max_size=n)))
    span = draw(st.sampled_from([1.0, 4.0, 300.0]))
    B = draw(st.sampled_from([AUTO_MIN_BATCH, AUTO_MIN_BATCH + 37]))
    return sc, joints, configurations(sc, joints, B, span, seed + 1), draw(st.booleans())


@given(cases())
def test_positions_equal_the_numpy_route(case):
    sc, joints, q, per_configuration = case
    start = (np.random.default_rng(0).uniform(-1, 1, (len(q), 3)) if per_configuration
             else None)
    got = sc.positions(q, joints=joints, start=start)  # compiled: B >= AUTO_MIN_BATCH
    direct = screw_positions(q, np.array(joints), sc.directions, sc.points, sc.revolute,
                             sc.tip if start is None else start)
    with use_backend("numpy"):
        ref = sc.positions(q, joints=joints, start=start)
    assert np.array_equal(got, direct)
    np.testing.assert_allclose(got, ref, rtol=0, atol=RTOL * scale_of(sc))


@given(cases())
def test_motions_equal_the_numpy_route(case):
    sc, joints, q, _ = case
    R, t = sc.motions(q, joints)
    with use_backend("numpy"):
        Rr, tr = sc.motions(q, joints)
    np.testing.assert_allclose(R, Rr, rtol=0, atol=RTOL * sc.n)
    np.testing.assert_allclose(t, tr, rtol=0, atol=RTOL * scale_of(sc))


def test_batched_shapes_are_kept():
    sc = random_screw_chain(1, 5)
    q = configurations(sc, range(5), 2 * AUTO_MIN_BATCH, 3.0, 0).reshape(2, AUTO_MIN_BATCH, 5)
    p = sc.positions(q)
    with use_backend("numpy"):
        ref = sc.positions(q)
    assert p.shape == (2, AUTO_MIN_BATCH, 3)
    np.testing.assert_allclose(p, ref, rtol=0, atol=RTOL * scale_of(sc))


def test_shape_refusals():
    d, a, r = np.eye(3)[:2], np.zeros((2, 3)), np.ones(2, bool)
    with pytest.raises(ValueError, match=r"q must have shape \(B, 2\)"):
        screw_positions(np.zeros((4, 3)), np.array([0, 1]), d, a, r, np.zeros(3))
    with pytest.raises(ValueError, match="start must have shape"):
        screw_positions(np.zeros((4, 2)), np.array([0, 1]), d, a, r, np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"q must have shape \(B, 1\)"):
        screw_motions(np.zeros(4), np.array([0]), d, a, r)


def test_threaded_loops_equal_the_serial_loops_bit_for_bit(monkeypatch):
    sc = random_screw_chain(5, 7)
    q = configurations(sc, range(7), 3000, 4.0, 2)
    idx = np.arange(7)

    def both():
        return (screw_positions(q, idx, sc.directions, sc.points, sc.revolute, sc.tip),
                *screw_motions(q, idx, sc.directions, sc.points, sc.revolute))

    monkeypatch.setattr(_threads, "PARALLEL_MIN_BATCH", 10**9)
    serial = both()
    monkeypatch.setattr(_threads, "PARALLEL_MIN_BATCH", 1)
    threaded = both()
    for a, b in zip(serial, threaded, strict=True):
        assert np.array_equal(a, b)


def test_kernel_threads_rules():
    big = _threads.PARALLEL_MIN_BATCH
    with _threads.kernel_threads(big - 1) as parallel:
        assert not parallel
    with _threads.kernel_threads(big) as outer:
        assert outer
        with _threads.kernel_threads(big) as inner:  # one caller at a time on threads
            assert not inner
    with _threads.kernel_threads(big) as again:
        assert again


def _worker_points(seed: int) -> tuple[bool, np.ndarray]:
    sc = random_screw_chain(seed, 7)
    q = configurations(sc, range(7), 2 * _threads.PARALLEL_MIN_BATCH, 3.0, seed)
    with _threads.kernel_threads(len(q)) as parallel:
        pass
    return parallel, sc.positions(q)


def test_forked_worker_after_threaded_kernel_runs_serially():
    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork start method")
    here = _worker_points(11)  # threads started in this process
    assert here[0]
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as ex:
        there = ex.submit(_worker_points, 11).result(timeout=120)
    assert not there[0]
    assert np.array_equal(here[1], there[1])
