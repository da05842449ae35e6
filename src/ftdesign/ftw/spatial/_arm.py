"""A chain with checked limits, its reachable box and its voxel grid (private).

Shared by :func:`ftdesign.ftw.spatial.spatial_workspace` and its straightforward reference
:func:`ftdesign.ftw.spatial.spatial_reference`, so that both decide the same voxels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.stats import qmc

from ...checks import check_joint_limits, short_repr
from ...kinematics.chain import KinematicChain
from ...tolerances import ATOL_FTW_ANGLE
from ..planar.workspace import check_length_scale, lock_angles
from ..result import WorkspaceGrid
from ._kinematics import ScrewChain, screw_chain

__all__ = [
    "DEFAULT_LOCK_SAMPLES",
    "DEFAULT_RESOLUTION",
    "SpatialArm",
    "check_spatial_arm",
    "joint_speeds",
    "lock_values",
    "moving_joints",
    "reachable_box",
    "spatial_grid",
]

#: Voxels along the longest edge of the grid box.
DEFAULT_RESOLUTION = 32

#: Lock angles per joint. An odd count samples the middle of a limited range, and counts
#: 2^m + 1 nest (the angles of 9 are among those of 17), so that the halving estimate
#: compares T_i on 9 angles with T_i on 17.
DEFAULT_LOCK_SAMPLES = 17

#: Joint samples used to find the reachable box (before the extremes are polished).
BOX_SAMPLES = 1 << 15

#: Shift of the voxel grid, in voxels along x, y, z (irrational-looking fractions, at most
#: half the one-voxel padding).
GRID_OFFSET = np.array([0.1931, 0.2767, 0.3541])

#: A joint whose position-Jacobian column stays below this (relative to the chain's size)
#: at random configurations does not move the end-effector point (its lock is harmless).
IDLE_RTOL = 1e-9


@dataclass(frozen=True, eq=False)
class SpatialArm:
    """A chain with checked limits, ready for sampling (built by :func:`check_spatial_arm`).

    Attributes
    ----------
    chain : KinematicChain
    screw : ScrewChain
        Its screw form (verified against the chain's forward kinematics).
    physical_limits : ndarray, shape (n, 2)
        C, radians (metres for prismatic joints); ``-inf`` / ``inf`` where unlimited.
    artificial_limits : ndarray, shape (n, 2)
        A, finite, inside C.
    sampling_limits : ndarray, shape (n, 2)
        C with an unlimited revolute joint taken as ``[-pi, pi]`` (the same set of poses).
    """

    chain: KinematicChain
    screw: ScrewChain
    physical_limits: NDArray[np.float64]
    artificial_limits: NDArray[np.float64]
    sampling_limits: NDArray[np.float64]

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.screw.n


def _limits(value: ArrayLike | None, n: int, name: str) -> NDArray[np.float64] | None:
    """:func:`~ftdesign.checks.check_joint_limits`; ``None`` stays ``None`` (the default)."""
    return None if value is None else check_joint_limits(value, n, name)


def check_spatial_arm(chain: KinematicChain, *, physical_limits: ArrayLike | None = None,
                      artificial_limits: ArrayLike | None = None, seed: int = 0) -> SpatialArm:
    """Validate a chain and its limits for :func:`spatial_workspace`.

    Parameters
    ----------
    chain : KinematicChain
    physical_limits : array_like, shape (n, 2), optional
        C in radians (metres for prismatic joints). Default: the chain's own limits
        (``chain.lower``, ``chain.upper``).
    artificial_limits : array_like, shape (n, 2), optional
        A. Default: A = C, with a full turn ``[-pi, pi]`` for an unlimited revolute joint.
    seed : int
        Seed of the configurations that verify the screw form.

    Returns
    -------
    SpatialArm

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.interop.dh import dh_chain
    >>> arm = check_spatial_arm(dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 2)))
    >>> np.degrees(arm.artificial_limits).tolist()
    [[-180.0, 180.0], [-180.0, 180.0]]
    """
    if not isinstance(chain, KinematicChain):
        raise TypeError(f"chain must be a KinematicChain (DH, URDF or design chain), "
                        f"got {type(chain).__name__}")
    n = chain.n
    sc = screw_chain(chain, seed=seed)
    size = float(sc.reach_radii()[sc.revolute].max(initial=0.0))
    if size > 0:
        check_length_scale(size, f"{chain.name or 'the chain'}'s reach")
    C = _limits(physical_limits, n, "physical_limits")
    if C is None:
        C = np.stack([np.asarray(chain.lower, float), np.asarray(chain.upper, float)], axis=1)
    S = C.copy()
    for i in range(n):
        if not np.all(np.isfinite(C[i])):
            if not sc.revolute[i]:
                raise ValueError(f"prismatic joint {i} needs finite physical limits, "
                                 f"got {C[i].tolist()}")
            if C[i, 1] - C[i, 0] >= 2 * np.pi or not np.all(np.isfinite(C[i])):
                S[i] = (-np.pi, np.pi)
        elif sc.revolute[i] and C[i, 1] - C[i, 0] >= 2 * np.pi:
            S[i] = (C[i, 0], C[i, 0] + 2 * np.pi)
    A = _limits(artificial_limits, n, "artificial_limits")
    if A is None:
        A = S.copy()
    elif not np.all(np.isfinite(A)):
        raise ValueError(f"artificial_limits must be finite, got {short_repr(A)}")
    for i in range(n):
        if A[i, 0] < C[i, 0] - ATOL_FTW_ANGLE or A[i, 1] > C[i, 1] + ATOL_FTW_ANGLE:
            raise ValueError(
                f"artificial_limits of joint {i} must lie inside its physical limits "
                f"[{C[i, 0]:.6g}, {C[i, 1]:.6g}], got [{A[i, 0]:.6g}, {A[i, 1]:.6g}]")
    for arr in (C, A, S):
        arr.setflags(write=False)
    return SpatialArm(chain, sc, C, A, S)


def _sobol_box(bounds: NDArray[np.float64], count: int, seed: int) -> NDArray[np.float64]:
    rng = np.random.default_rng(np.random.SeedSequence([seed, 977]))
    u = qmc.Sobol(bounds.shape[0], scramble=True, seed=rng).random_base2(
        int(np.ceil(np.log2(count))))
    return bounds[:, 0] + u * (bounds[:, 1] - bounds[:, 0])


#: Boxes already found, by the chain's screw data, the joint box, seed and samples: the
#: box is a pure function of them, and an optimizer or a report asks for the same one many
#: times (the Panda's section of the report, eight times per run).
_BOXES: dict[bytes, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}

#: Boxes kept at most (the oldest go first).
BOX_CACHE_SIZE = 64


def reachable_box(sc: ScrewChain, bounds: NDArray[np.float64], seed: int = 0,
                  samples: int = BOX_SAMPLES) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Bounding box of the end-effector points over the joint box ``bounds``.

    The extremes of ``samples`` Sobol configurations along each of the six axis directions
    are polished by projected gradient ascent (four starts each), so the box misses the
    true one only by what the local ascent cannot climb. The answer depends on nothing
    else, so it is remembered (:data:`BOX_CACHE_SIZE` boxes) and copied out.

    Returns
    -------
    lower, upper : ndarray, shape (3,)
    """
    bounds = np.asarray(bounds, dtype=float)
    key = b"".join(np.ascontiguousarray(a, dtype=float).tobytes() for a in (
        sc.directions, sc.points, sc.revolute, sc.tip, bounds, [seed, samples]))
    if key not in _BOXES:
        if len(_BOXES) >= BOX_CACHE_SIZE:
            _BOXES.pop(next(iter(_BOXES)))
        _BOXES[key] = _reachable_box(sc, bounds, seed, samples)
    lo, hi = _BOXES[key]
    return lo.copy(), hi.copy()


def _reachable_box(sc: ScrewChain, bounds: NDArray[np.float64], seed: int, samples: int
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    q = _sobol_box(bounds, samples, seed)
    p = sc.positions(q)
    lo, hi = p.min(axis=0), p.max(axis=0)
    scale = float(sc.reach_radii()[sc.revolute].max(initial=0.0)) or 1.0
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u = np.zeros(3)
            u[axis] = sign
            best = np.argsort(-(p @ u))[:4]
            qb = q[best].copy()
            val = sc.positions(qb) @ u
            step = np.full(len(qb), 0.2)
            for _ in range(40):
                _, J = sc.positions_and_jacobians(qb)
                g = np.einsum("kan,a->kn", J, u)
                gn = np.linalg.norm(g, axis=1, keepdims=True)
                qn = np.clip(qb + step[:, None] * g / np.maximum(gn, 1e-12 * scale),
                             bounds[:, 0], bounds[:, 1])
                vn = sc.positions(qn) @ u
                up = vn > val
                qb[up], val[up] = qn[up], vn[up]
                step = np.where(up, step * 1.5, step * 0.3)
            if sign > 0:
                hi[axis] = max(hi[axis], float(val.max()))
            else:
                lo[axis] = min(lo[axis], -float(val.max()))
    return lo, hi


def moving_joints(arm: SpatialArm, seed: int = 0) -> NDArray[np.bool_]:
    """Which joints move the end-effector point (at 256 Sobol configurations inside C).

    A joint whose axis always passes through the point (a flange roll in front of a tool
    on its axis) does not: locking it anywhere leaves W_i(lambda) = W_i(any angle).
    """
    sc = arm.screw
    q = _sobol_box(np.asarray(arm.sampling_limits), 256, seed + 1)
    _, J = sc.positions_and_jacobians(q)
    scale = float(sc.reach_radii()[sc.revolute].max(initial=0.0)) or 1.0
    return np.abs(J).max(axis=(0, 1)) > IDLE_RTOL * scale


def joint_speeds(arm: SpatialArm, seed: int = 0, samples: int = 4096) -> NDArray[np.float64]:
    """Largest speed of the end-effector point per unit rate of each joint, over ``samples``
    Sobol configurations inside C (m/rad; m/m for a prismatic joint): how far the point can
    move when a lock angle changes by one radian. A sampled maximum, so an estimate from
    below of the true one."""
    q = _sobol_box(np.asarray(arm.sampling_limits), samples, seed + 2)
    _, J = arm.screw.positions_and_jacobians(q)
    return np.linalg.norm(J, axis=1).max(axis=0)


def lock_values(arm: SpatialArm, i: int, lock_samples: int,
                moving: NDArray[np.bool_]) -> NDArray[np.float64]:
    """The lock angles of joint i: ``lock_samples`` over ``[a_i^lo, a_i^hi]`` (ends included,
    a full turn without repeating its end: :func:`ftdesign.ftw.planar.lock_angles`), or the
    one angle ``a_i^lo`` for a joint that does not move the point or a point interval."""
    lo, hi = (float(v) for v in arm.artificial_limits[i])
    if not moving[i] or hi - lo <= 0:
        return np.array([lo])
    if arm.screw.revolute[i]:
        return lock_angles(lo, hi, lock_samples)
    return np.linspace(lo, hi, int(lock_samples))


def spatial_grid(arm: SpatialArm, resolution: int, seed: int = 0) -> WorkspaceGrid:
    """Cubic voxels over the reachable box of W(C), one voxel of padding on every side,
    ``resolution`` voxels along the longest edge (padding included).

    The box depends on C only, never on A, so the grids of two choices of A coincide. The
    grid is then shifted by ``GRID_OFFSET`` voxels, so that no plane of voxel centres lies
    on a symmetry plane of the arm (the box of a symmetric arm is symmetric): a set of zero
    volume lying in such a plane (a T_i that collapses to a surface) then covers no voxel
    centre, instead of a whole layer of them.

    Examples
    --------
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> from ftdesign.interop.dh import dh_chain
    >>> g = spatial_grid(check_spatial_arm(dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 2))), 8)
    >>> g.shape, round(g.cell_size, 6)
    ((8, 8, 2), 0.666667)
    """
    if isinstance(resolution, bool) or int(resolution) != resolution or resolution < 4:
        raise ValueError(f"resolution must be an integer of at least 4, got {resolution!r}")
    lo, hi = reachable_box(arm.screw, np.asarray(arm.sampling_limits), seed)
    ext = float((hi - lo).max())
    if not ext > 0:
        raise ValueError(f"{arm.chain.name or 'the chain'}: the end effector does not move")
    h = ext / (int(resolution) - 2)  # one voxel of padding on each side
    g = WorkspaceGrid.covering_box(lo - h, hi + h, int(resolution))
    return WorkspaceGrid(3, tuple(np.asarray(g.origin) + GRID_OFFSET * g.cell_size),
                         g.cell_size, g.shape)
