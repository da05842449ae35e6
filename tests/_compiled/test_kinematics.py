"""The threaded pose kernel of serial chains equals the reference routes.

:func:`ftdesign._compiled.kinematics.serial_poses` (joint axes turned to ``z``) against a
straightforward numpy product of 4 x 4 transforms and against the Jacobian kernel's poses
(:func:`~ftdesign._compiled.kinematics.serial_kinematics`), on hypothesis-generated chains:
random placements, unit axes (random or signed coordinate axes), prismatic joints mixed
in, angles up to hundreds of radians; its serial and threaded loops bit for bit, and so
for the Jacobian kernel's; and the Panda's poses against pinocchio, one configuration per
call.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")

from ftdesign._compiled import _threads  # noqa: E402
from ftdesign._compiled.kinematics import serial_kinematics, serial_poses  # noqa: E402

#: Agreement with the references, relative to the chain's size.
RTOL = 1e-12


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    Q, R = np.linalg.qr(rng.standard_normal((3, 3)))
    Q = Q * np.sign(np.diag(R))
    return Q if np.linalg.det(Q) > 0 else -Q


def random_chain(seed: int, n: int):
    """Placements, unit axes, prismatic flags and a tool of a random ``n``-joint chain."""
    rng = np.random.default_rng(seed)
    placements = np.tile(np.eye(4), (n, 1, 1))
    axes = np.empty((n, 3))
    for j in range(n):
        placements[j, :3, :3] = random_rotation(rng)
        placements[j, :3, 3] = rng.uniform(-0.5, 0.5, 3)
        if rng.random() < 0.5:  # a signed coordinate axis (the aligned frame is exact)
            axes[j] = np.eye(3)[rng.integers(3)] * rng.choice([-1.0, 1.0])
        else:
            a = rng.standard_normal(3)
            axes[j] = a / np.linalg.norm(a)
    prismatic = rng.random(n) < 0.3
    tool = np.eye(4)
    tool[:3, :3] = random_rotation(rng)
    tool[:3, 3] = rng.uniform(-0.3, 0.3, 3)
    return placements, axes, prismatic, tool


def reference_poses(q, placements, axes, prismatic, tool):
    """``T = prod_j P_j M_j(q_j) T_tool`` with 4 x 4 matrices (Rodrigues for revolute
    joints), vectorized over the configurations."""
    B, n = q.shape
    T = np.broadcast_to(np.eye(4), (B, 4, 4)).copy()
    for j in range(n):
        a = axes[j]
        M = np.broadcast_to(np.eye(4), (B, 4, 4)).copy()
        if prismatic[j]:
            M[:, :3, 3] = q[:, j, None] * a
        else:
            K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
            c, s = np.cos(q[:, j])[:, None, None], np.sin(q[:, j])[:, None, None]
            M[:, :3, :3] = np.eye(3) + s * K + (1.0 - c) * (K @ K)
        T = T @ placements[j] @ M
    return T @ tool


def scale_of(placements, q, prismatic) -> float:
    reach = float(np.abs(placements[:, :3, 3]).sum()) + 1.0
    return reach + float(np.abs(q[:, prismatic]).sum(axis=1).max(initial=0.0))


@given(st.integers(0, 2**32 - 1), st.integers(1, 9), st.sampled_from([1.0, 4.0, 300.0]),
       st.integers(1, 40))
def test_poses_and_positions_equal_the_references(seed, n, span, B):
    chain = random_chain(seed, n)
    rng = np.random.default_rng(seed + 1)
    q = rng.uniform(-span, span, (B, n))
    q[:, chain[2]] = np.clip(q[:, chain[2]], -2.0, 2.0)  # prismatic: metres
    scale = scale_of(chain[0], q, chain[2])
    T = serial_poses(q, *chain)
    np.testing.assert_allclose(T, reference_poses(q, *chain), rtol=0, atol=RTOL * scale)
    _, T_kernel = serial_kinematics(q, *chain, jacobian=False)
    np.testing.assert_allclose(T, T_kernel, rtol=0, atol=RTOL * scale)
    np.testing.assert_allclose(serial_poses(q, *chain, poses=False), T_kernel[:, :3, 3],
                               rtol=0, atol=RTOL * scale)
    assert np.array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (B, 1)))


@pytest.mark.parametrize("poses", [True, False])
def test_threaded_loop_equals_the_serial_loop_bit_for_bit(monkeypatch, poses):
    chain = random_chain(7, 7)
    q = np.random.default_rng(0).uniform(-4, 4, (3000, 7))
    monkeypatch.setattr(_threads, "PARALLEL_MIN_BATCH", 10**9)
    serial = serial_poses(q, *chain, poses=poses)
    monkeypatch.setattr(_threads, "PARALLEL_MIN_BATCH", 1)
    with _threads.kernel_threads(len(q)) as parallel:
        assert parallel
    threaded = serial_poses(q, *chain, poses=poses)
    assert np.array_equal(serial, threaded)


@given(st.integers(0, 2**32 - 1), st.integers(1, 9), st.sampled_from([1.0, 300.0]),
       st.sampled_from([1, 511, 1500]), st.booleans())
def test_threaded_jacobian_loop_equals_the_serial_loop_bit_for_bit(seed, n, span, B, poses):
    chain = random_chain(seed, n)
    q = np.random.default_rng(seed + 2).uniform(-span, span, (B, n))
    q[:, chain[2]] = np.clip(q[:, chain[2]], -2.0, 2.0)
    runs = []
    old = _threads.PARALLEL_MIN_BATCH
    try:
        for minimum in (10**12, 1):  # refused, then forced
            _threads.PARALLEL_MIN_BATCH = minimum
            with _threads.kernel_threads(B) as parallel:
                assert parallel == (minimum == 1)
            runs.append(serial_kinematics(q, *chain, poses=poses))
    finally:
        _threads.PARALLEL_MIN_BATCH = old
    (J0, T0), (J1, T1) = runs
    assert np.array_equal(J0.view(np.uint64), J1.view(np.uint64))  # signed zeros too
    if poses:
        assert np.array_equal(T0.view(np.uint64), T1.view(np.uint64))
    else:
        assert T0 is None and T1 is None


def test_one_joint_and_refusals():
    P = np.eye(4)[None]
    T = serial_poses(np.array([[np.pi / 2]]), P, np.array([[1.0, 0.0, 0.0]]),
                     np.zeros(1, bool), np.eye(4))
    np.testing.assert_allclose(T[0, :3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-15)
    with pytest.raises(ValueError, match="at least one joint"):
        serial_poses(np.zeros((3, 0)), P[:0], np.zeros((0, 3)), np.zeros(0, bool), np.eye(4))


def test_panda_poses_equal_pinocchio_on_the_threaded_route():
    pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")
    from ftdesign._compiled import use_backend
    from ftdesign.interop import load_urdf
    from tests._extras import example_urdf

    chain = load_urdf(example_urdf("panda"), "panda_hand_tcp")
    B = 2 * _threads.PARALLEL_MIN_BATCH
    q = np.random.default_rng(3).uniform(chain.lower, chain.upper, (B, chain.n))
    T = chain.forward_kinematics(q)  # the threaded pose kernel
    with use_backend("numpy"):  # pinocchio, one configuration per call
        ref = np.stack([chain.forward_kinematics(x) for x in q[::64]])
    np.testing.assert_allclose(T[::64], ref, rtol=0, atol=RTOL)
