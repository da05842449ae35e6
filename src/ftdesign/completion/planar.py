"""Planar 3R and 4R arms tracking a path, before and after a joint locks.

Angles are radians; the base is at the origin of the path's frame. A planar arm with
links ``l`` and joint angles ``q`` puts link ``j`` at the absolute angle
``phi_j = q_0 + ... + q_j``.

**Locking a joint** leaves a planar chain with one joint fewer (as in
``docs/workspace.md``): joint 0 locked at ``c`` moves the base to ``l_0 e(c)`` and turns it
by ``c``; joint ``i > 0`` locked merges links ``i - 1`` and ``i`` into one rigid link
``l_{i-1} + l_i e(c) = L e(delta)``, which turns the angle of joint ``i - 1`` by ``delta``
and that of joint ``i + 1`` by ``c - delta``. A 3R arm so becomes a 2R arm, with at most
two configurations (its elbow branches) at a point, in closed form; a 4R arm becomes a 3R
arm whose one-parameter self-motion is sampled by the absolute angle of its last link.

**Self-motion samples** are parameterized in the base frame: the absolute angles of the
last ``m - 2`` links of an ``m``-link chain on a uniform grid, each with both elbow
branches of the two links left. Rotating the base together with the path therefore leaves
every sample, and every probability, unchanged.

**Steps.** A joint whose range C is narrower than a turn moves inside its range, so its
step is the plain difference of the in-range angles; an unlimited joint's step is wrapped
to (-pi, pi]. A maximum step of pi (180 degrees) or more is no bound.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import resolve_backend
from ..tolerances import ATOL_COMPLETION_COS, ATOL_COMPLETION_STEP

__all__ = [
    "REASONS",
    "PlanarTracking",
    "forward_points",
    "locked_chain",
    "prefailure_samples",
    "recovery_trajectory",
    "track_after_lock",
]

TWO_PI = 2.0 * np.pi

#: Why a locked arm cannot finish, by status code (0 means it can). ``"not found"`` is
#: the spatial lower bound's: its search found no recovery, which proves nothing.
REASONS = ("completed", "out of reach", "joint limit", "step too large", "not found")

#: Bytes one batch of the post-lock search may use for its step tests.
_BATCH_BYTES = 1 << 26


@dataclass(frozen=True, eq=False)
class PlanarTracking:
    """A planar arm and how it may move along a path (checked by the caller).

    Attributes
    ----------
    lengths : ndarray, shape (n,)
        Link lengths, metres, all positive; ``n`` is 3 or 4.
    lower, upper : ndarray, shape (n,)
        Physical limits C, radians (``-inf``/``inf`` where unlimited).
    lower_pre, upper_pre : ndarray, shape (n,)
        The limits before a failure: A where given, else C.
    max_step : float
        Largest joint step between consecutive waypoints, radians.
    samples : int
        Self-motion samples per waypoint of the healthy arm (grid points of the last
        ``n - 2`` absolute link angles; each has two elbow branches).
    locked_samples : int
        Self-motion samples of a locked 4R arm (unused for 3R arms, whose locked arm has
        at most two configurations).
    """

    lengths: NDArray[np.float64]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    lower_pre: NDArray[np.float64]
    upper_pre: NDArray[np.float64]
    max_step: float
    samples: int = 720
    locked_samples: int = 72

    @property
    def n(self) -> int:
        return int(self.lengths.size)

    @property
    def bounded_steps(self) -> bool:
        """Whether :attr:`max_step` bounds anything (it is below pi)."""
        return self.max_step < np.pi


def forward_points(lengths: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """End-effector points of a planar arm at the origin.

    Parameters
    ----------
    lengths : array_like, shape (n,)
    q : array_like, shape (..., n)
        Joint angles, radians.

    Returns
    -------
    ndarray, shape (..., 2)

    Examples
    --------
    >>> forward_points([1, 1, 1], [0, np.pi / 2, 0]).round(12).tolist()
    [1.0, 2.0]
    """
    phi = np.cumsum(np.asarray(q, dtype=float), axis=-1)
    lens = np.asarray(lengths, dtype=float)
    return np.stack([(lens * np.cos(phi)).sum(-1), (lens * np.sin(phi)).sum(-1)], axis=-1)


def _wrap(a: NDArray[np.float64]) -> NDArray[np.float64]:
    return (a + np.pi) % TWO_PI - np.pi


def _represent(q: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64]
               ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Joint angles as the arm holds them: in ``[lo, hi]`` for a joint narrower than a
    turn, wrapped to [-pi, pi) otherwise; and whether each is inside its range."""
    limited = (hi - lo) < TWO_PI
    base = np.where(limited, lo, -np.pi)
    rep = base + np.mod(q - base + ATOL_COMPLETION_STEP, TWO_PI) - ATOL_COMPLETION_STEP
    inside = ~limited | (rep <= hi + ATOL_COMPLETION_STEP)
    return rep, inside


def _steps_ok(prev: NDArray[np.float64], new: NDArray[np.float64], limited: NDArray[np.bool_],
              max_step: float) -> NDArray[np.bool_]:
    """Whether every joint steps at most ``max_step`` from ``prev (..., P, n)`` to
    ``new (..., Q, n)`` (held angles), as a ``(..., P, Q)`` table."""
    d = new[..., None, :, :] - prev[..., :, None, :]
    d = np.where(limited, d, _wrap(d))
    return np.all(np.abs(d) <= max_step + ATOL_COMPLETION_STEP, axis=-1)


def locked_chain(lengths: ArrayLike, i: int, c: ArrayLike):
    """The planar chain left when joint ``i`` locks at ``c``.

    Parameters
    ----------
    lengths : array_like, shape (n,)
    i : int
        The locked joint, 0-based.
    c : array_like, shape (B,)
        Lock angles, radians.

    Returns
    -------
    base : ndarray, shape (B, 2)
        Where the chain's first free joint sits.
    beta : ndarray, shape (B,)
        The absolute angle its zero points to.
    L : ndarray, shape (B, n - 1)
        Its link lengths (the merged link where joint ``i > 0`` locked).
    offset : ndarray, shape (B, n - 1)
        Chain angle minus joint angle, per free joint.
    free : ndarray, shape (n - 1,)
        The free joints, 0-based, in chain order.

    Examples
    --------
    >>> base, beta, L, off, free = locked_chain([1, 1, 1], 2, [0.0])
    >>> L.tolist(), free.tolist()
    ([[1.0, 2.0]], [0, 1])
    """
    lens = np.asarray(lengths, dtype=float)
    c = np.asarray(c, dtype=float).reshape(-1)
    n, B = lens.size, c.size
    free = np.array([j for j in range(n) if j != i], dtype=np.intp)
    L = np.broadcast_to(lens[free], (B, n - 1)).copy()
    off = np.zeros((B, n - 1))
    if i == 0:
        base = lens[0] * np.stack([np.cos(c), np.sin(c)], axis=-1)
        return base, c.copy(), L, off, free
    v = lens[i - 1] + lens[i] * np.exp(1j * c)
    delta = np.angle(v)
    L[:, i - 1] = np.abs(v)
    off[:, i - 1] = delta
    if i < n - 1:
        off[:, i] = c - delta
    return np.zeros((B, 2)), np.zeros(B), L, off, free


def tail_grid(counts: tuple[int, ...]) -> NDArray[np.float64]:
    """Absolute angles of the last links on a uniform grid, ``(prod(counts), len(counts))``,
    the last link's angle varying fastest; each axis holds ``-pi + 2 pi (t + 1/2) / N``."""
    axes = [-np.pi + TWO_PI * (np.arange(N) + 0.5) / N for N in counts]
    if not axes:
        return np.zeros((1, 0))
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.reshape(-1) for m in mesh], axis=-1)


def _chain_ik(base, beta, L, target, tails):
    """Configurations of chains reaching ``target``, with their last links at ``tails``.

    ``base (B, 2)``, ``beta (B,)``, ``L (B, m)``, ``target (2,)``, ``tails (T, m - 2)``:
    returns chain angles ``(B, T, 2, m)`` (elbow branches on axis 2) and whether each
    exists ``(B, T, 2)``.
    """
    B, m = L.shape
    T = tails.shape[0]
    w = np.broadcast_to(target - base, (B, 2))[:, None, :].repeat(T, axis=1)
    for d in range(m - 2):
        w = w - L[:, None, 2 + d, None] * np.stack(
            [np.cos(tails[:, d]), np.sin(tails[:, d])], axis=-1)[None]
    cb, sb = np.cos(beta)[:, None], np.sin(beta)[:, None]
    wx = cb * w[..., 0] + sb * w[..., 1]
    wy = -sb * w[..., 0] + cb * w[..., 1]
    L0, L1 = L[:, 0, None], L[:, 1, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        cos_e = (wx * wx + wy * wy - L0 * L0 - L1 * L1) / (2.0 * L0 * L1)
    ok = np.isfinite(cos_e) & (np.abs(cos_e) <= 1.0 + ATOL_COMPLETION_COS)
    elbow = np.arccos(np.clip(np.where(ok, cos_e, 0.0), -1.0, 1.0))
    th = np.empty((B, T, 2, m))
    for b, sign in enumerate((1.0, -1.0)):
        e = sign * elbow
        th[:, :, b, 1] = e
        th[:, :, b, 0] = np.arctan2(wy, wx) - np.arctan2(L1 * np.sin(e), L0 + L1 * np.cos(e))
        if m > 2:
            first = beta[:, None] + th[:, :, b, 0] + e
            th[:, :, b, 2] = tails[None, :, 0] - first
            for d in range(1, m - 2):
                th[:, :, b, 2 + d] = tails[None, :, d] - tails[None, :, d - 1]
    return th, np.repeat(ok[:, :, None], 2, axis=2)


def prefailure_samples(track: PlanarTracking, point: ArrayLike
                       ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """The healthy arm's self-motion samples at ``point``, inside the pre-failure limits.

    Parameters
    ----------
    track : PlanarTracking
    point : array_like, shape (2,) or (K, 2)
        One waypoint, or several (the samples of each, stacked).

    Returns
    -------
    q : ndarray, shape (S, n) or (K, S, n)
        Held joint angles (see the module notes), ``S = 2 * samples`` (rounded to the grid).
    valid : ndarray, shape (S,) or (K, S)
        Whether the sample reaches the point inside the pre-failure limits.

    Examples
    --------
    >>> t = PlanarTracking(np.ones(3), -np.full(3, np.inf), np.full(3, np.inf),
    ...                    -np.full(3, np.inf), np.full(3, np.inf), np.pi, samples=8)
    >>> q, ok = prefailure_samples(t, [[1.5, 0.0], [0.0, 2.0]])
    >>> q.shape, ok.shape
    ((2, 16, 3), (2, 16))
    """
    n = track.n
    X = np.asarray(point, dtype=float)
    pts = X.reshape(-1, 2)
    B = pts.shape[0]
    tails = tail_grid(_grid_counts(track.samples, n - 2))
    th, ok = _chain_ik(np.zeros((B, 2)), np.zeros(B), np.broadcast_to(track.lengths, (B, n)),
                       pts, tails)
    q = th.reshape(B, -1, n)
    rep, inside = _represent(q, track.lower_pre, track.upper_pre)
    valid = ok.reshape(B, -1) & inside.all(-1)
    if X.ndim == 1:
        return rep[0], valid[0]
    return rep, valid


def _grid_counts(samples: int, dims: int) -> tuple[int, ...]:
    if dims <= 0:
        return ()
    per = max(1, int(round(samples ** (1.0 / dims))))
    return (per,) * dims


def _locked_tails(track: PlanarTracking) -> NDArray[np.float64]:
    return tail_grid(_grid_counts(track.locked_samples, track.n - 3))


def _locked_configs(track: PlanarTracking, i: int, chain, target, tails):
    """Held configurations ``(B, P, n)`` of the locked arms at ``target`` and whether each
    exists ``(B, P)`` and lies inside C ``(B, P)``."""
    base, beta, L, off, free, c = chain
    th, ok = _chain_ik(base, beta, L, target, tails)
    B = base.shape[0]
    th = th.reshape(B, -1, track.n - 1)
    q = np.empty(th.shape[:2] + (track.n,))
    q[..., free] = th - off[:, None, :]
    q[..., i] = c[:, None]
    rep, inside = _represent(q, track.lower, track.upper)
    ok = ok.reshape(B, -1)
    return rep, ok, ok & inside.all(-1)


def _interleaved(B: int) -> NDArray[np.intp]:
    """An order of ``B`` locks that interleaves early and late ones, so that the compiled
    kernels' threads (each a contiguous share) get shares that cost alike."""
    return np.concatenate([np.arange(r, B, 64, dtype=np.intp) for r in range(64)])


def _unit_vectors_apply(track: PlanarTracking) -> bool:
    """Whether the compiled unit-vector kernel of 3R arms decides this arm's locks
    (:func:`ftdesign._compiled.completion_3r.applies`)."""
    from .._compiled import completion_3r

    return completion_3r.applies(track.lengths, track.lower, track.upper, track.max_step,
                                 ATOL_COMPLETION_STEP)


def track_after_lock(track: PlanarTracking, points: NDArray[np.float64], i: int,
                     q0: ArrayLike, k: ArrayLike, *, horizon: int | None = None,
                     backend: str = "auto") -> tuple[NDArray[np.int8], NDArray[np.intp]]:
    """Whether the arm, at ``q0`` on waypoint ``k`` when joint ``i`` locks, can finish.

    The locked arm must reach waypoints ``k + 1 ... K - 1`` in order, inside C, with every
    free joint stepping at most ``max_step``: reachability in the layered graph of its
    configurations at the later waypoints (two per waypoint for a 3R arm, exact; sampled
    for a 4R arm), starting from ``q0``.

    Parameters
    ----------
    track : PlanarTracking
    points : ndarray, shape (K, 2)
    i : int
        The locked joint, 0-based.
    q0 : array_like, shape (B, n)
        Held configurations when the joint locks (inside C).
    k : array_like, shape (B,)
        Their waypoints, each in ``0 .. K - 2``.
    horizon : int, optional
        Walk at most this many waypoints after ``k``: a lock that fails within them is
        lost (status > 0, exact); status 0 then means it survived them, an upper bound of
        S unless ``k + horizon >= K - 1``. Default: to the end.
    backend : {"auto", "numba", "numpy"}
        The compiled search (``fast`` extra) or the batched numpy one; both decide alike
        (``tests/completion/test_compiled.py``).

    Returns
    -------
    status : ndarray of int8, shape (B,)
        0 when the arm can finish, else the index into :data:`REASONS` of why not.
    first_failed : ndarray of intp, shape (B,)
        The first waypoint that cannot be reached, ``-1`` where the arm can finish.
    """
    q0 = np.asarray(q0, dtype=float).reshape(-1, track.n)
    k = np.asarray(k, dtype=np.intp).reshape(-1)
    B = q0.shape[0]
    status = np.zeros(B, dtype=np.int8)
    first = np.full(B, -1, dtype=np.intp)
    if B == 0:
        return status, first
    tails = _locked_tails(track)
    # the work is the waypoints each lock may walk, not the number of locks
    if resolve_backend(backend, batch=B * (points.shape[0] - int(k.min()))) == "numba":
        from .._compiled import completion as compiled
        from .._compiled import completion_3r

        order = _interleaved(B)
        if _unit_vectors_apply(track):
            st, ff = completion_3r.track_after_lock(
                track.lengths, track.lower, track.upper, track.max_step, points, i,
                q0[order], k[order], ATOL_COMPLETION_COS, ATOL_COMPLETION_STEP, horizon)
        else:
            st, ff = compiled.track_after_lock(
                track.lengths, track.lower, track.upper, track.max_step, points, i,
                q0[order], k[order], tails, ATOL_COMPLETION_COS, ATOL_COMPLETION_STEP,
                horizon)
        status[order], first[order] = st, ff
        return status, first
    P = 2 * tails.shape[0]
    chunk = max(1, _BATCH_BYTES // (8 * P * P * track.n + 1))
    order = np.argsort(k, kind="stable")
    for s in range(0, B, chunk):
        idx = order[s:s + chunk]
        st, ff = _track_batch(track, points, i, q0[idx], k[idx], tails,
                              points.shape[0] if horizon is None else int(horizon))
        status[idx], first[idx] = st, ff
    return status, first


def can_finish(track: PlanarTracking, points: NDArray[np.float64], i: int, q0: ArrayLike,
               k: ArrayLike, *, backend: str = "auto") -> NDArray[np.bool_]:
    """S only: whether the arm, at ``q0`` on waypoint ``k`` when joint ``i`` locks, can
    finish; the decisions of :func:`track_after_lock`, without the reasons.

    On the compiled route a 3R arm's locks each take the cheaper of a forward and a
    backward walk (:func:`ftdesign._compiled.completion_3r.can_finish`), which decide
    alike; elsewhere this is ``track_after_lock(...)[0] == 0``.

    Parameters
    ----------
    track : PlanarTracking
    points : ndarray, shape (K, 2)
    i : int
        The locked joint, 0-based.
    q0 : array_like, shape (B, n)
    k : array_like, shape (B,)
    backend : {"auto", "numba", "numpy"}

    Returns
    -------
    ndarray of bool, shape (B,)
    """
    q0 = np.asarray(q0, dtype=float).reshape(-1, track.n)
    k = np.asarray(k, dtype=np.intp).reshape(-1)
    B = q0.shape[0]
    if B and resolve_backend(backend, batch=B * (points.shape[0] - int(k.min()))) == "numba":
        from .._compiled import completion_3r

        if _unit_vectors_apply(track):
            order = _interleaved(B)
            out = np.empty(B, dtype=bool)
            out[order] = completion_3r.can_finish(
                track.lengths, track.lower, track.upper, track.max_step, points, i,
                q0[order], k[order], ATOL_COMPLETION_COS, ATOL_COMPLETION_STEP)
            return out
    return track_after_lock(track, points, i, q0, k, backend=backend)[0] == 0


def _track_batch(track, points, i, q0, k, tails, horizon):
    B, n = q0.shape
    K = points.shape[0]
    limited = (track.upper - track.lower) < TWO_PI
    c = q0[:, i]
    chain = locked_chain(track.lengths, i, c) + (c,)
    rep0, _ = _represent(q0, track.lower, track.upper)
    P = 2 * tails.shape[0]
    prev = np.zeros((B, P, n))
    mask = np.zeros((B, P), dtype=bool)
    status = np.zeros(B, dtype=np.int8)
    first = np.full(B, -1, dtype=np.intp)
    alive = np.ones(B, dtype=bool)
    for j in range(int(k.min()) + 1, min(K, int(k.max()) + 1 + horizon)):
        start = k == j - 1
        if start.any():
            prev[start] = rep0[start, None, :]
            mask[start] = False
            mask[start, 0] = True
        act = np.flatnonzero(alive & (k < j) & (j <= k + horizon))
        if act.size == 0:
            if not (alive & (k + horizon >= j)).any():
                break
            continue
        sub = tuple(a[act] for a in chain[:4]) + (chain[4], chain[5][act])
        rep, exists, inside = _locked_configs(track, i, sub, points[j], tails)
        if track.bounded_steps:
            edge = _steps_ok(prev[act], rep, limited, track.max_step)
            reach = np.any(mask[act][:, :, None] & edge, axis=1) & inside
        else:
            reach = inside & mask[act].any(axis=1, keepdims=True)
        dead = ~reach.any(axis=1)
        if dead.any():
            why = np.where(~exists[dead].any(1), 1, np.where(~inside[dead].any(1), 2, 3))
            status[act[dead]] = why
            first[act[dead]] = j
            alive[act[dead]] = False
        prev[act] = rep
        mask[act] = reach
    return status, first


def recovery_trajectory(track: PlanarTracking, points: NDArray[np.float64], i: int,
                        q0: ArrayLike, k: int) -> NDArray[np.float64] | None:
    """The motion that finishes the path after joint ``i`` locks at ``q0`` on waypoint
    ``k``: configurations ``(K - k, n)`` from ``q0`` to the last waypoint, radians, each
    step at most ``max_step`` (unwrapped, so consecutive rows differ by the step taken);
    ``None`` when the locked arm cannot finish."""
    q0 = np.asarray(q0, dtype=float).reshape(track.n)
    K = points.shape[0]
    limited = (track.upper - track.lower) < TWO_PI
    tails = _locked_tails(track)
    c = np.array([q0[i]])
    chain = locked_chain(track.lengths, i, c) + (c,)
    rep0, _ = _represent(q0[None], track.lower, track.upper)
    layers = [rep0]
    masks = [np.ones(1, dtype=bool)]
    parents = []
    for j in range(k + 1, K):
        rep, _, inside = _locked_configs(track, i, chain, points[j], tails)
        rep, inside = rep[0], inside[0]
        if track.bounded_steps:
            edge = _steps_ok(layers[-1], rep, limited, track.max_step)
        else:
            edge = np.ones((layers[-1].shape[0], rep.shape[0]), dtype=bool)
        edge &= masks[-1][:, None] & inside[None, :]
        reach = edge.any(axis=0)
        if not reach.any():
            return None
        parents.append(np.argmax(edge, axis=0))
        layers.append(rep)
        masks.append(reach)
    node = int(np.argmax(masks[-1]))
    path = [layers[-1][node]]
    for j in range(len(parents) - 1, -1, -1):
        node = int(parents[j][node])
        path.append(layers[j][node])
    path = np.array(path[::-1])
    steps = np.diff(path, axis=0)
    steps = np.where(limited, steps, _wrap(steps))
    return np.vstack([q0[None], q0[None] + np.cumsum(steps, axis=0)])
