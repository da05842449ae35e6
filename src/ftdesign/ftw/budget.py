"""What a failure-tolerant workspace's error estimate is made of, and how it was computed.

Each back end fills one record of error terms and, for the sampled routes, one record of how
the run went:

- :class:`PlanarErrorBudget`: the planar grid terms and lock-sampling term
  (:func:`ftdesign.ftw.planar.planar_ftw`);
- :class:`SpatialErrorBudget` and :class:`SpatialRun`: the voxel terms, the first-order
  lock-sampling bound, and what the inverse kinematics decided
  (:func:`ftdesign.ftw.spatial.spatial_workspace`);
- :class:`ReferenceRun`: the straightforward references' timing and lock angles.

Areas in 2-D, volumes in 3-D, in the unit of the link lengths (squared or cubed). The
records' ``to_dict`` give the keys of the JSON document's ``details``, in this order.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

__all__ = [
    "LockRefinement",
    "PlanarErrorBudget",
    "ReferenceRun",
    "SpatialErrorBudget",
    "SpatialRun",
    "ThinSet",
    "VolumeIntervals",
    "VoxelCounts",
]


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if hasattr(value, "to_dict"):
        return value.to_dict()
    return value


def _as_dict(record: Any) -> dict[str, Any]:
    return {f.name: _plain(getattr(record, f.name)) for f in fields(record)}


@dataclass(frozen=True)
class ThinSet:
    """A reported set that may be thinner than a grid cell, so that counting its cells says
    little about its measure.

    Attributes
    ----------
    name : str
        ``"W"``, ``"FTW"`` or ``"W ∩ T_i"`` (joints from 1).
    inner_radius, outer_radius : float
        The closed-form annulus about the base that holds the set.
    bound : float
        The measure of that annulus: the set's true measure lies in ``[0, bound]``.
    counted : float
        The measure counted on the grid.
    error : float
        ``max(counted, bound - counted)``, the most the count can be wrong by.
    """

    name: str
    inner_radius: float
    outer_radius: float
    bound: float
    counted: float
    error: float

    def to_dict(self) -> dict[str, Any]:
        return _as_dict(self)


@dataclass(frozen=True)
class PlanarErrorBudget:
    """The terms of a planar result's ``error_estimate``.

    Attributes
    ----------
    pre_failure_method : str
        How W(A) was decided at the grid points.
    tolerant_methods : tuple of str
        How each T_i(A) was decided.
    sampling_error : float
        Largest change of an area between every second lock angle and all of them (0 where
        no lock angle was sampled).
    grid_error : float
        ``max(grid_error_halved, grid_error_statistical, thin_set_error)``.
    grid_error_halved : float
        Largest change of a reported area on the grid with half the cells a side.
    grid_error_statistical : float
        ``sqrt(B)`` cells, B the boundary cells of the largest set.
    thin_set_error : float
        The largest :attr:`ThinSet.error` (0 when no set is thinner than a cell).
    thin_sets : tuple of ThinSet
        The sets whose closed-form annulus is thinner than two cells.
    """

    pre_failure_method: str
    tolerant_methods: tuple[str, ...]
    sampling_error: float
    grid_error: float
    grid_error_halved: float
    grid_error_statistical: float
    thin_set_error: float = 0.0
    thin_sets: tuple[ThinSet, ...] = ()

    @property
    def total(self) -> float:
        """The error estimate: ``grid_error + sampling_error``."""
        return self.grid_error + self.sampling_error

    @property
    def thin_sets_matter(self) -> bool:
        """Whether a thin set raised the grid term (else the estimate is the one the grid
        alone gives, and the document keeps its keys)."""
        return self.thin_set_error > 0 and self.thin_set_error >= max(
            self.grid_error_halved, self.grid_error_statistical)

    def to_dict(self) -> dict[str, Any]:
        doc = _as_dict(self)
        if not self.thin_sets_matter:
            del doc["thin_set_error"], doc["thin_sets"]
        return doc


@dataclass(frozen=True)
class VoxelCounts:
    """A number of voxels per reported set: W(A), FTW(A) and each W(A) ∩ T_i(A)."""

    pre_failure: int
    ftw: int
    tolerant: tuple[int, ...]

    def largest(self) -> int:
        return max([self.pre_failure, self.ftw, *self.tolerant])

    def to_dict(self) -> dict[str, Any]:
        return {"pre_failure": self.pre_failure, "ftw": self.ftw,
                "tolerant": list(self.tolerant)}


@dataclass(frozen=True)
class LockRefinement:
    """What the adaptive lock sampling of a spatial result did.

    Attributes
    ----------
    levels : int
        Bisection levels run (at most the ``lock_refinement`` asked for).
    max_levels : int
        The levels asked for.
    lock_angles : tuple of int
        Lock angles sampled per joint in the end.
    added : tuple of int
        Of which added by bisection.
    min_gap : tuple of float
        The smallest gap per joint (radians or metres): the first gap over
        ``2 ** max_levels``.
    undecided_voxels : VoxelCounts
        Voxels of each counted set still doubtful at the minimum gap (counted only on the
        outer side of the intervals).
    """

    levels: int
    max_levels: int
    lock_angles: tuple[int, ...]
    added: tuple[int, ...]
    min_gap: tuple[float, ...]
    undecided_voxels: VoxelCounts

    def to_dict(self) -> dict[str, Any]:
        return _as_dict(self)


@dataclass(frozen=True)
class VolumeIntervals:
    """``[inner, outer]`` around each reported measure, with its terms.

    ``inner = V - (lock_excess + grid)`` and ``outer = V + (ik_allowance + grid)``, inner
    clipped at 0: lock sampling makes a T_i too large (its doubtful voxels lower inner),
    inverse-kinematics misses make it too small (they raise outer), grid counting is
    two-sided. Sets in the order W(A), FTW(A), W(A) ∩ T_i(A) per joint; R(A) = sum_i w_i
    |W ∩ T_i| gets the weighted sums.

    Attributes
    ----------
    pre_failure, ftw : (float, float)
    tolerant : tuple of (float, float)
    expected_tolerant : (float, float)
    lock_excess, ik_allowance, grid : tuple of float
        The terms per set (W, FTW, then each W ∩ T_i).
    ik_audit : tuple of (int, int)
        Per set (W, then each T_i), the inverse-kinematics failures re-checked by the
        per-point search and how many of them it reached.
    """

    pre_failure: tuple[float, float]
    ftw: tuple[float, float]
    tolerant: tuple[tuple[float, float], ...]
    expected_tolerant: tuple[float, float]
    lock_excess: tuple[float, ...]
    ik_allowance: tuple[float, ...]
    grid: tuple[float, ...]
    ik_audit: tuple[tuple[int, int], ...]

    def keys(self) -> dict[str, Any]:
        """The document's ``*_interval`` keys."""
        return {"pre_failure_area_interval": list(self.pre_failure),
                "tolerant_area_interval": [list(t) for t in self.tolerant],
                "ftw_area_interval": list(self.ftw),
                "expected_tolerant_area_interval": list(self.expected_tolerant)}

    def to_dict(self) -> dict[str, Any]:
        return _as_dict(self)


@dataclass(frozen=True)
class SpatialErrorBudget:
    """The terms of a spatial result's error estimate and of its pessimistic bound.

    Attributes
    ----------
    grid_error : float
        :func:`~ftdesign.ftw.grid.grid_error_estimate` of the reported sets.
    lock_sampling_error : float
        The volume that the lock angles of odd index remove from T_i (and FTW) decided on
        the even ones alone: the halving estimate of the lock-sampling error.
    lock_sampling_voxels : tuple of int
        Those voxels per joint.
    lock_sampling_voxels_ftw : int
        Those voxels of FTW(A).
    lock_step : tuple of float
        Largest gap between neighbouring lock angles, per joint (radians or metres).
    lock_speed : tuple of float
        Largest sampled end-effector speed per unit rate of each joint.
    lock_sampling_bound_voxels : tuple of int
        The voxels of W(A) ∩ T_i(A) less deep than ``lock_speed * lock_step / 2``.
    lock_sampling_bound : float
        The largest such layer (and FTW's), in volume.
    error_bound_voxels : VoxelCounts
        Boundary voxels of each set plus its lock-sampling layer.
    volume_error_bound : float
        The largest of ``error_bound_voxels``, in volume: the pessimistic bound.
    intervals : VolumeIntervals, optional
        ``[inner, outer]`` of every reported volume.
    lock_refinement : LockRefinement, optional
        What the adaptive lock sampling did.
    """

    grid_error: float
    lock_sampling_error: float
    lock_sampling_voxels: tuple[int, ...]
    lock_sampling_voxels_ftw: int
    lock_step: tuple[float, ...]
    lock_speed: tuple[float, ...]
    lock_sampling_bound_voxels: tuple[int, ...]
    lock_sampling_bound: float
    error_bound_voxels: VoxelCounts
    volume_error_bound: float
    intervals: VolumeIntervals | None = None
    lock_refinement: LockRefinement | None = None

    @property
    def total(self) -> float:
        """The error estimate: ``grid_error + lock_sampling_error``."""
        return self.grid_error + self.lock_sampling_error

    def to_dict(self) -> dict[str, Any]:
        return _as_dict(self)


@dataclass(frozen=True)
class SpatialRun:
    """How a spatial run went: what inverse kinematics decided, sample counts, timings.

    Attributes
    ----------
    ik_decided_voxels : VoxelCounts
        Voxels decided by inverse kinematics (``ftw`` is not counted and stays 0).
    ik_problems : int
        (voxel, lock angle) problems solved.
    ik_pairs : int
        Uncertain (voxel, lock angle) pairs found.
    ik_tolerance : float
        The reach tolerance of a voxel centre.
    forward_kinematics_points : int
        Points marked by forward kinematics.
    points_outside_grid : int
    lock_angles : tuple of int
        Lock angles per joint (1 for a joint that does not move the point).
    idle_joints : tuple of int
        Joints (from 1) that do not move the end-effector point.
    timings : dict of str to float
        Seconds per phase.
    seed : int
    starts_per_voxel : int
    """

    ik_decided_voxels: VoxelCounts
    ik_problems: int
    ik_pairs: int
    ik_tolerance: float
    forward_kinematics_points: int
    points_outside_grid: int
    lock_angles: tuple[int, ...]
    idle_joints: tuple[int, ...]
    timings: dict[str, float]
    seed: int
    starts_per_voxel: int

    def to_dict(self) -> dict[str, Any]:
        doc = _as_dict(self)
        doc["ik_decided_voxels"] = {"pre_failure": self.ik_decided_voxels.pre_failure,
                                    "tolerant": list(self.ik_decided_voxels.tolerant)}
        doc["timings"] = dict(self.timings)
        return doc


@dataclass(frozen=True)
class ReferenceRun:
    """How a straightforward reference run went.

    Attributes
    ----------
    timings : dict of str to float
        ``{"total_s": seconds}``.
    lock_angles : tuple of int
        Lock angles per joint.
    """

    timings: dict[str, float]
    lock_angles: tuple[int, ...]

    def to_dict(self) -> dict[str, Any]:
        return {"timings": dict(self.timings), "lock_angles": list(self.lock_angles)}
