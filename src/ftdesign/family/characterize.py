"""Global measures of every member of a family, at one total length.

For each member (scaled to ``settings.total_length``, :func:`ftdesign.family.geometry.
scale_design`) :func:`characterize_member` computes

- ``pre_failure_area``: |W(C)|, the workspace with the physical ranges C (no artificial
  limits);
- ``ftw_area``: |FTW(A)| with the artificial limits A that maximize it, and
  ``expected_tolerant_area``: R(A) with the A that maximizes R (:mod:`ftdesign.ftw`);
- the distribution of F over the workspace and after each single failure
  (:mod:`ftdesign.family.local`);
- ``collision_free_fraction`` with capsule links of radius ``settings.link_radius``
  (:mod:`ftdesign.family.collision`);
- how |FTW| (at its A) and R (at its A) shrink when self-colliding configurations are
  banned before, after or both (:mod:`ftdesign.family.exclusion`);
- with physical joint limits, the same measures without them, and the ratios.

Artificial limits. Planar arms use :func:`ftdesign.ftw.planar.optimize_planar_limits` (seeded
multi-start differential evolution and Nelder-Mead); positioning and spatial members use
:func:`ftdesign.ftw.spatial.optimize_spatial_limits` (seeded multi-start differential
evolution over lock-lattice indices on a coarse voxel grid, a polish on a finer one), its
first start seeded with limits centred on the design configuration (the middle half-width
of ``settings.spatial_half_widths``); ``method`` says which.

:func:`characterize_family` runs the members in this process or through any
:class:`concurrent.futures.Executor` (local processes or a dask.distributed cluster, as
:func:`ftdesign.executor.make_executor` builds them); each member's answer depends
only on the member and the settings.
"""

from __future__ import annotations

import time
from concurrent.futures import Executor, as_completed
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..ftw import FailureTolerantWorkspace, LimitSearch, SpatialLimitSearch, limits_to_degrees
from ..ftw.planar import optimize_planar_limits, planar_ftw
from ..ftw.spatial import optimize_spatial_limits, spatial_workspace
from ..interop.dh import dh_chain
from ..kinematics.task import robot_task
from ..measures import analyze_jacobian
from ..progress import ProgressCallback, no_progress
from ..realize import RobotDesign
from .collision import CollisionMap, collision_map
from .enumeration import Family, Member
from .exclusion import ExclusionEffect, planar_exclusion, sampled_exclusion
from .geometry import check_joint_ranges, joint_box, scale_design
from .local import LocalDistribution, planar_distribution, sampled_distribution

__all__ = [
    "PRESETS",
    "FamilySettings",
    "LimitChoice",
    "MemberMeasures",
    "characterize_family",
    "characterize_member",
]

#: Settings presets: ``quick`` (tests, the report's quick mode), ``default``, ``full``.
PRESETS: dict[str, dict[str, Any]] = {
    "quick": dict(resolution=40, search_resolution=16, refine_resolution=24, starts=1,
                  maxiter=4, refine_iterations=8, lock_samples=24, points=300,
                  manifold_samples=48, exclusion_resolution=32, exclusion_lock_samples=12,
                  exclusion_samples=48, collision_resolution=96, spatial_resolution=10,
                  spatial_search_resolution=8, spatial_lock_samples=4,
                  spatial_half_widths=(60.0, 120.0), spatial_samples=1 << 12,
                  spatial_voxels=8, exclusion_spatial_samples=1 << 11),
    "default": dict(),
    "full": dict(resolution=128, search_resolution=40, refine_resolution=80, starts=4,
                 maxiter=40, refine_iterations=150, lock_samples=180, points=5000,
                 manifold_samples=360, exclusion_resolution=128, exclusion_lock_samples=90,
                 exclusion_samples=360, collision_resolution=None, spatial_resolution=24,
                 spatial_search_resolution=16, spatial_lock_samples=12,
                 spatial_half_widths=(15.0, 30.0, 45.0, 60.0, 90.0, 120.0, 180.0),
                 spatial_samples=1 << 16, spatial_voxels=16,
                 exclusion_spatial_samples=1 << 14),
}


@dataclass(frozen=True)
class FamilySettings:
    """What a characterization depends on besides the members.

    Attributes
    ----------
    total_length : float
        Every member is scaled to this skeleton length.
    link_radius : float
        Capsule radius of the links, in the units of ``total_length``.
    joint_limits : tuple of (lo, hi), optional
        Physical ranges C of the member's joints 1..n (radians, relative joint angles for
        planar arms, the DH joint variable otherwise); ``None``: unlimited.
    resolution, search_resolution, refine_resolution, starts, maxiter, refine_iterations,
    lock_samples : int
        Planar artificial-limit optimization (:func:`ftdesign.ftw.planar.optimize_planar_limits`)
        and the final planar FTW grid.
    points, manifold_samples : int
        Planar F distribution.
    exclusion_resolution, exclusion_lock_samples, exclusion_samples : int
        Planar 3R collision ban (grid, lock angles, self-motion samples per turn).
    collision_resolution : int or None
        Cells per relevant joint of the collision grid (None: the module default).
    spatial_resolution, spatial_search_resolution, spatial_lock_samples : int
        Voxel grids of the final and the search evaluations, lock angles.
    spatial_half_widths : tuple of float
        Half-widths (degrees); limits centred on a spatial member's design configuration
        with the middle one seed the first start of its limit optimization.
    spatial_samples, spatial_voxels : int
        Spatial F distribution (Sobol configurations, voxels along the longest edge).
    exclusion_spatial_samples : int
        Sobol configurations per set of the marked collision ban.
    seed : int
    backend : {"auto", "numba", "numpy"}
    threads : int
        Threads of pinocchio's collision batches.
    """

    total_length: float = 1.0
    link_radius: float = 0.02
    joint_limits: tuple[tuple[float, float], ...] | None = None
    resolution: int = 96
    search_resolution: int = 28
    refine_resolution: int = 48
    starts: int = 2
    maxiter: int = 10
    refine_iterations: int = 25
    lock_samples: int = 90
    points: int = 2000
    manifold_samples: int = 180
    exclusion_resolution: int = 80
    exclusion_lock_samples: int = 48
    exclusion_samples: int = 144
    collision_resolution: int | None = 256
    spatial_resolution: int = 16
    spatial_search_resolution: int = 12
    spatial_lock_samples: int = 8
    spatial_half_widths: tuple[float, ...] = (30.0, 60.0, 90.0, 135.0)
    spatial_samples: int = 1 << 14
    spatial_voxels: int = 12
    exclusion_spatial_samples: int = 1 << 12
    seed: int = 0
    backend: str = "auto"
    threads: int = 1

    def __post_init__(self) -> None:
        L = float(self.total_length)
        if not np.isfinite(L) or L <= 0:
            raise ValueError(f"total_length must be positive and finite, got "
                             f"{self.total_length!r}")
        r = float(self.link_radius)
        if not np.isfinite(r) or r < 0:
            raise ValueError(f"link_radius must be finite and >= 0, got {self.link_radius!r}")
        if self.joint_limits is not None:
            lim = check_joint_ranges(self.joint_limits, len(self.joint_limits))
            object.__setattr__(self, "joint_limits", tuple(map(tuple, lim.tolist())))
        object.__setattr__(self, "spatial_half_widths",
                           tuple(float(h) for h in self.spatial_half_widths))
        if not self.spatial_half_widths or not all(0 < h <= 180 for h in
                                                   self.spatial_half_widths):
            raise ValueError(f"spatial_half_widths must be in (0, 180] degrees, got "
                             f"{self.spatial_half_widths}")

    @classmethod
    def preset(cls, name: str = "default", **overrides: Any) -> FamilySettings:
        """Settings of a preset of :data:`PRESETS`, with overrides.

        Examples
        --------
        >>> FamilySettings.preset("quick", link_radius=0.01).resolution
        40
        """
        if name not in PRESETS:
            raise ValueError(f"preset must be one of {', '.join(PRESETS)}, got {name!r}")
        return cls(**{**PRESETS[name], **overrides})

    def limits(self, n: int) -> NDArray[np.float64] | None:
        """C as an (n, 2) array, or None."""
        if self.joint_limits is None:
            return None
        return check_joint_ranges(self.joint_limits, n)

    def to_dict(self) -> dict[str, Any]:
        doc = asdict(self)
        doc["joint_limits"] = None if self.joint_limits is None else \
            np.degrees(np.asarray(self.joint_limits)).tolist()
        doc["spatial_half_widths"] = list(self.spatial_half_widths)
        return doc


@dataclass(frozen=True)
class LimitChoice:
    """Artificial limits chosen for one objective and the workspace they give.

    Attributes
    ----------
    objective : {"expected", "ftw"}
    artificial_limits : ndarray, shape (n, 2)
        Radians.
    workspace : FailureTolerantWorkspace
        On the final grid.
    spread : dict
        Best, median, worst and standard deviation over the starts (planar) or the
        candidate half-widths (spatial) of the objective.
    method : str
    """

    objective: str
    artificial_limits: NDArray[np.float64]
    workspace: FailureTolerantWorkspace
    spread: dict[str, float]
    method: str

    @property
    def value(self) -> float:
        ws = self.workspace
        return ws.ftw_measure if self.objective == "ftw" else ws.expected_tolerant_measure

    def to_dict(self) -> dict[str, Any]:
        ws = self.workspace
        return {"objective": self.objective, "value": self.value,
                "artificial_limits": limits_to_degrees(self.artificial_limits),
                "pre_failure_area": ws.pre_failure_measure, "ftw_area": ws.ftw_measure,
                "expected_tolerant_area": ws.expected_tolerant_measure,
                "tolerant_area": ws.tolerant_measure.tolist(),
                "error_estimate": ws.error_estimate,
                "estimate_direction": ws.estimate_direction, "spread": dict(self.spread),
                "method": self.method}


@dataclass(frozen=True, eq=False)
class MemberMeasures:
    """Every global measure of one member at the common total length.

    Attributes
    ----------
    member : Member
    design : RobotDesign
        The member scaled to the total length.
    design_fault_tolerance : float
        F (eq. 3) at the design configuration, at this length.
    pre_failure_area : float
        |W(C)|.
    pre_failure_error : float
        Its error estimate.
    ftw, expected : LimitChoice
        The best |FTW(A)| and the best R(A), each with its own A.
    local : LocalDistribution
    collision : CollisionMap
    exclusion_ftw, exclusion_expected : ExclusionEffect
        The collision ban at the A of ``ftw`` and of ``expected``.
    design_configuration_free : bool
        Whether the design configuration itself is free of self-collision (coal).
    unlimited : MemberMeasures or None
        With physical joint limits: the same member without them.
    seconds : float
    """

    member: Member
    design: RobotDesign
    design_fault_tolerance: float
    pre_failure_area: float
    pre_failure_error: float
    ftw: LimitChoice
    expected: LimitChoice
    local: LocalDistribution
    collision: CollisionMap
    exclusion_ftw: ExclusionEffect
    exclusion_expected: ExclusionEffect
    design_configuration_free: bool = True
    unlimited: MemberMeasures | None = None
    seconds: float = 0.0

    @property
    def label(self) -> str:
        """``"#k [l1, l2, l3]"`` with the scaled link lengths (planar), else the member's
        own label (joint order and signs)."""
        if self.design.link_lengths is None:
            return self.member.label
        lengths = ", ".join(f"{v:.3g}" for v in self.design.link_lengths)
        return f"#{self.member.index + 1} [{lengths}]"

    @property
    def ftw_area(self) -> float:
        return self.ftw.workspace.ftw_measure

    @property
    def expected_tolerant_area(self) -> float:
        return self.expected.workspace.expected_tolerant_measure

    @property
    def collision_free_fraction(self) -> float:
        return self.collision.fraction

    def summary(self) -> dict[str, float]:
        """The headline numbers (the keys of the ranking table). ``*_kept``: the share of
        |FTW| (at its A) and of R (at its A) left when self-colliding configurations are
        banned before and after the failure; ``*_collision_free``: the value times it."""
        return {
            "pre_failure_area": self.pre_failure_area,
            "ftw_area": self.ftw_area,
            "expected_tolerant_area": self.expected_tolerant_area,
            "expected_fraction": (self.expected_tolerant_area / self.pre_failure_area
                                  if self.pre_failure_area > 0 else 0.0),
            "collision_free_fraction": self.collision_free_fraction,
            "fault_tolerance_mean": self.local.fault_tolerance_mean,
            "fault_tolerance_p10": self.local.fault_tolerance_p10,
            "design_fault_tolerance": self.design_fault_tolerance,
            "ftw_kept": self.exclusion_ftw.kept("ftw_area", "both"),
            "ftw_area_collision_free":
                self.ftw_area * self.exclusion_ftw.kept("ftw_area", "both"),
            "expected_kept": self.exclusion_expected.kept("expected_tolerant_area", "both"),
            "expected_tolerant_area_collision_free": self.expected_tolerant_area
                * self.exclusion_expected.kept("expected_tolerant_area", "both"),
        }

    def to_dict(self) -> dict[str, Any]:
        """The member's record of the ``ftdesign family --json`` document."""
        doc = self.member.to_dict()
        doc["label"] = self.label
        design = self.design.to_dict()
        doc["dh"] = design["dh"]
        if "link_lengths" in design:
            doc["link_lengths"] = design["link_lengths"]
        doc["q"] = design["q"]
        doc["jacobian"] = design["jacobian"]
        doc.update(self.summary())
        doc.update({
            "pre_failure_error": self.pre_failure_error,
            "design_configuration_free": self.design_configuration_free,
            "post_failure_sigma_min_mean": self.local.post_failure_mean.tolist(),
            "post_failure_sigma_min_p10": self.local.post_failure_p10.tolist(),
            "local": self.local.to_dict(),
            "ftw": self.ftw.to_dict(),
            "expected": self.expected.to_dict(),
            "collision": self.collision.to_dict(),
            "collision_ban": {"ftw": self.exclusion_ftw.to_dict(),
                              "expected": self.exclusion_expected.to_dict()},
            "without_joint_limits": None,
            "joint_limit_effect": None,
            "seconds": round(self.seconds, 3),
        })
        if self.unlimited is not None:
            ref = self.unlimited.summary()
            doc["without_joint_limits"] = ref
            mine = self.summary()
            doc["joint_limit_effect"] = {
                k: (mine[k] / ref[k] if ref[k] > 0 else None)
                for k in ("pre_failure_area", "ftw_area", "expected_tolerant_area",
                          "collision_free_fraction", "fault_tolerance_mean",
                          "fault_tolerance_p10")}
        return doc


def _spread(values: NDArray[np.float64]) -> dict[str, float]:
    v = np.asarray(values, float)
    return {"best": float(v.max()), "median": float(np.median(v)), "worst": float(v.min()),
            "std": float(v.std())}


def _planar_limits(design: RobotDesign, weights, C, settings: FamilySettings,
                   objective: str) -> LimitChoice:
    search = LimitSearch(
        resolution=settings.resolution, search_resolution=settings.search_resolution,
        refine_resolution=settings.refine_resolution, starts=settings.starts,
        maxiter=settings.maxiter, refine_iterations=settings.refine_iterations,
        lock_samples=settings.lock_samples, seed=settings.seed)
    opt = optimize_planar_limits(design.link_lengths, weights, physical_limits=C,
                                 objective=objective, search=search, backend=settings.backend)
    method = (f"ftdesign.ftw.optimize_limits: {settings.starts} start(s) of differential "
              f"evolution and Nelder-Mead, final grid {settings.resolution}")
    return LimitChoice(objective, opt.artificial_limits, opt.workspace, opt.spread(), method)


def _centred_limits(q: NDArray[np.float64], half: float, C: NDArray[np.float64] | None
                    ) -> NDArray[np.float64]:
    """``q +- half`` per joint, inside C (q moved into C by whole turns first)."""
    A = np.column_stack([q - half, q + half])
    if C is None:
        return A
    out = np.empty_like(A)
    for i, (lo, hi) in enumerate(C):
        c = lo + np.mod(q[i] - lo, 2 * np.pi)
        if c > hi:
            c = 0.5 * (lo + hi)
        out[i] = (max(lo, c - half), min(hi, c + half))
    return out


def _spatial_workspace(design: RobotDesign, weights, A, C, resolution: int,
                       settings: FamilySettings) -> FailureTolerantWorkspace:
    return spatial_workspace(dh_chain(design.robot), weights / weights.max(),
                             physical_limits=C, artificial_limits=A, resolution=resolution,
                             lock_samples=settings.spatial_lock_samples, seed=settings.seed)


def _spatial_limits(design: RobotDesign, weights, C, settings: FamilySettings
                    ) -> tuple[LimitChoice, LimitChoice]:
    search_res = max(4, settings.spatial_search_resolution)
    search = SpatialLimitSearch(
        search_resolution=search_res,
        refine_resolution=max(search_res, (search_res + settings.spatial_resolution) // 2),
        resolution=max(4, settings.spatial_resolution),
        lattice=int(min(17, max(5, 2 * settings.spatial_lock_samples + 1))),
        starts=settings.starts, popsize=4, maxiter=settings.maxiter, sweeps=1,
        lock_samples=max(2, settings.spatial_lock_samples), seed=settings.seed)
    # the first start's population holds limits centred on the design configuration
    half = settings.spatial_half_widths[len(settings.spatial_half_widths) // 2]
    first = _centred_limits(np.asarray(design.q), np.radians(half), C)
    out = []
    for objective in ("ftw", "expected"):
        opt = optimize_spatial_limits(dh_chain(design.robot), weights / weights.max(),
                                      physical_limits=C, artificial_limits=first,
                                      objective=objective, search=search)
        method = (f"ftdesign.ftw.optimize_limits (spatial): {search.starts} start(s) of "
                  f"differential evolution over {search.lattice}-point lock lattices on a "
                  f"{search.search_resolution}^3 grid, a polish on "
                  f"{search.refine_resolution}^3, final grid {search.resolution}^3")
        out.append(LimitChoice(objective, opt.artificial_limits, opt.workspace, opt.spread(),
                               method))
    return out[0], out[1]


def _measure(member: Member, design: RobotDesign, settings: FamilySettings,
             C: NDArray[np.float64] | None) -> MemberMeasures:
    t0 = time.perf_counter()
    w = member.weights
    kind = design.kind
    fault = float(analyze_jacobian(design.jacobian, w).fault_tolerance)
    cmap = collision_map(design.robot, settings.link_radius, C,
                         resolution=settings.collision_resolution, seed=settings.seed,
                         threads=settings.threads)
    if kind == "planar":
        base = planar_ftw(design.link_lengths, w, physical_limits=C, artificial_limits=C,
                          resolution=settings.resolution, lock_samples=2,
                          backend=settings.backend)
        ftw = _planar_limits(design, w, C, settings, "ftw")
        expected = _planar_limits(design, w, C, settings, "expected")
        samples = settings.manifold_samples if design.n == 3 else max(
            24, settings.manifold_samples // 4)
        local = planar_distribution(design.link_lengths, w, C, points=settings.points,
                                    samples=samples, backend=settings.backend)
        if design.n == 3:
            def ban(A):
                return planar_exclusion(
                    design.link_lengths, A, cmap.free, C, w,
                    resolution=settings.exclusion_resolution,
                    lock_samples=settings.exclusion_lock_samples,
                    samples=settings.exclusion_samples)
        else:
            def ban(A):
                return sampled_exclusion(
                    design.robot, A, cmap.free, C, w, dim=2,
                    resolution=settings.exclusion_resolution,
                    lock_samples=settings.exclusion_lock_samples,
                    samples=settings.exclusion_spatial_samples * 4, seed=settings.seed)
    else:
        base = _spatial_workspace(design, w, joint_box(C, design.n), C,
                                  settings.spatial_resolution,
                                  replace(settings, spatial_lock_samples=2))
        ftw, expected = _spatial_limits(design, w, C, settings)
        local = sampled_distribution(design.robot, kind, w, C,
                                     samples=settings.spatial_samples,
                                     resolution=settings.spatial_voxels, seed=settings.seed,
                                     backend=settings.backend)

        def ban(A):
            return sampled_exclusion(
                design.robot, A, cmap.free, C, w, dim=3,
                resolution=settings.spatial_resolution,
                lock_samples=settings.spatial_lock_samples,
                samples=settings.exclusion_spatial_samples, seed=settings.seed)
    return MemberMeasures(
        member=member, design=design, design_fault_tolerance=fault,
        pre_failure_area=base.pre_failure_measure, pre_failure_error=base.error_estimate,
        ftw=ftw, expected=expected, local=local, collision=cmap,
        exclusion_ftw=ban(ftw.artificial_limits),
        exclusion_expected=ban(expected.artificial_limits),
        design_configuration_free=not bool(cmap.model.collisions(design.q)),
        seconds=time.perf_counter() - t0)


def characterize_member(member: Member, settings: FamilySettings | None = None
                        ) -> MemberMeasures:
    """Every global measure of ``member`` (module docstring).

    Parameters
    ----------
    member : Member
    settings : FamilySettings, optional
        Default ``FamilySettings()``.

    Returns
    -------
    MemberMeasures
        With ``unlimited`` set when ``settings.joint_limits`` is given.
    """
    settings = FamilySettings() if settings is None else settings
    t0 = time.perf_counter()
    design = scale_design(member.design, settings.total_length)
    if robot_task(design.kind).m != design.jacobian.shape[0]:  # pragma: no cover - checked
        raise ValueError("the member's Jacobian does not match its kind")
    C = settings.limits(design.n)
    out = _measure(member, design, settings, C)
    if C is not None:
        ref = _measure(member, design, settings, None)
        # limits found inside C are admissible without C, and there every T_i can only
        # grow: the unlimited optimum is at least their value (a search may miss that)
        ref = replace(ref, ftw=_at_least(ref.ftw, out.ftw, design, settings),
                      expected=_at_least(ref.expected, out.expected, design, settings))
        out = replace(out, unlimited=ref)
    return replace(out, seconds=time.perf_counter() - t0)


def _at_least(choice: LimitChoice, limited: LimitChoice, design: RobotDesign,
              settings: FamilySettings) -> LimitChoice:
    """``choice`` (found without joint limits), or the limits of ``limited`` evaluated
    without joint limits when they do better."""
    w = limited.workspace.weights
    A = limited.artificial_limits
    if design.kind == "planar":
        ws = planar_ftw(design.link_lengths, w, artificial_limits=A,
                        resolution=settings.resolution, lock_samples=settings.lock_samples,
                        backend=settings.backend)
    else:
        ws = _spatial_workspace(design, w, A, None, settings.spatial_resolution, settings)
    value = ws.ftw_measure if choice.objective == "ftw" else ws.expected_tolerant_measure
    if value <= choice.value:
        return choice
    return LimitChoice(choice.objective, A, ws, choice.spread,
                       choice.method + "; beaten by the limits found with the joint limits, "
                       "which are admissible without them")


def characterize_family(
    family: Family,
    settings: FamilySettings | None = None,
    *,
    executor: Executor | None = None,
    progress: ProgressCallback = no_progress,
) -> tuple[MemberMeasures, ...]:
    """:func:`characterize_member` of every member, in family order.

    Parameters
    ----------
    family : Family
    settings : FamilySettings, optional
    executor : concurrent.futures.Executor, optional
        Where members run (local processes, or ``dask.distributed.Client.
        get_executor()``); ``None`` runs them here.
    progress : callable
        ``progress(done, total)`` over members.

    Returns
    -------
    tuple of MemberMeasures
    """
    settings = FamilySettings() if settings is None else settings
    if settings.joint_limits is not None and len(settings.joint_limits) != family.n:
        raise ValueError(f"joint_limits must give one [lo, hi] pair per joint "
                         f"({family.n}), got {len(settings.joint_limits)}")
    total = len(family.members)
    progress(0, total)
    results: list[MemberMeasures | None] = [None] * total
    if executor is None:
        for i, m in enumerate(family.members):
            results[i] = characterize_member(m, settings)
            progress(i + 1, total)
    else:
        futures = {executor.submit(characterize_member, m, settings): i
                   for i, m in enumerate(family.members)}
        for done, fut in enumerate(as_completed(futures), start=1):
            results[futures[fut]] = fut.result()
            progress(done, total)
    return tuple(r for r in results if r is not None)
