"""The Section IV sweep: every design of a link-length grid, evaluated chunk by chunk.

For each design (link lengths summing to one on a grid), the workspace is sampled
(:func:`ftdesign.sweep.planar.workspace_points`), every sampled point's self-motion
manifolds are sampled (:mod:`ftdesign.sweep.manifold`), and each failure case's component is
maximized over the configurations reaching the point (:mod:`ftdesign.sweep.kernel`). This
gives a table ``G[c, k]``; the two variants of Section IV are reductions of it:

- ``"same"`` (Fig. 4): all cases at the same location,
  ``F = max_k sum_c lambda_c G[c, k]``;
- ``"any"``: each case at its own location, ``F = sum_c lambda_c max_k G[c, k]``. Its
  components (each maximized on its own) are the panels of Fig. 5.

Both are computed in one pass, without the whole table where the compiled route runs
(:func:`ftdesign.sweep.kernel.design_maxima`: the same maxima, to the bit). Designs are
split into chunks of consecutive grid designs; chunks run through any
:class:`concurrent.futures.Executor` (see :mod:`ftdesign.executor`) and can be
checkpointed (:mod:`ftdesign.sweep.checkpoint`).
A chunk's answer depends only on the spec and the chunk, never on the worker or the order.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import Executor, Future, as_completed
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._compiled import check_backend, resolve_backend
from ..checks import check_count
from ..limits import MAX_MANIFOLD_GRID, MAX_WORKSPACE_POINTS, check_limit
from ..progress import ProgressCallback, no_progress
from ..tolerances import ATOL_JOINT_LIMIT, TIE_RTOL, TIE_RTOL_MAX, VALUE_ATOL
from .cases import FailureCases, eq30_cases
from .checkpoint import Checkpoint, check_chunk
from .kernel import design_maxima, points_sample_values, weighted_total
from .manifold import configurations_from_samples, manifold_samples, wrap_angle
from .planar import SAMPLINGS, design_count, design_grid, workspace_points
from .result import FIELDS, VARIANTS, SweepResult

__all__ = ["SweepSpec", "evaluate_design", "evaluate_chunk", "run_sweep", "chunk_ranges",
           "VALUE_ATOL", "TIE_RTOL", "TIE_RTOL_MAX"]


@dataclass(frozen=True)
class SweepSpec:
    """Everything that determines a sweep's answer.

    Attributes
    ----------
    n : int
        Number of joints (3 in the paper; 4 supported).
    step : float
        Link-length grid increment (paper: 0.02); lengths sum to one.
    points : int
        Workspace points per design (paper: 5000).
    manifold_samples : int
        Samples per full turn of each self-motion parameter (360: 1 degree).
    sampling : {"sunflower", "random"}
        Workspace sampling, see :func:`~ftdesign.sweep.planar.workspace_points`.
    seed : int
        Seed of the ``"random"`` sampling.
    probabilities : tuple of tuple of float, optional
        Failure-probability cases, one row per case; default the cases of eq. (30).
    case_weights : tuple of float, optional
        Weights of the cases in the objective; default all one.
    joint_limits : tuple of (lo, hi), optional
        Joint limits in radians for each joint (beyond the paper). Breaks the rotation
        and mirror symmetries; real workspace points are then evaluated.
    chunk_size : int
        Designs per chunk (a unit of work and of checkpointing).
    backend : {"auto", "numba", "numpy"}
        Kernel backend; the answer does not depend on it (see :meth:`resolved_backend`).
    """

    n: int = 3
    step: float = 0.02
    points: int = 5000
    manifold_samples: int = 360
    sampling: str = "sunflower"
    seed: int = 0
    probabilities: tuple[tuple[float, ...], ...] | None = None
    case_weights: tuple[float, ...] | None = None
    joint_limits: tuple[tuple[float, float], ...] | None = None
    chunk_size: int = 16
    backend: str = "auto"

    def __post_init__(self) -> None:
        if isinstance(self.n, bool) or not isinstance(self.n, (int, np.integer)) or self.n < 3:
            raise ValueError(f"n (number of joints) must be an integer >= 3, got {self.n!r}")
        for name in ("points", "manifold_samples", "chunk_size"):
            check_count(getattr(self, name), name)
        if self.manifold_samples < 4:
            raise ValueError(f"manifold_samples must be at least 4, got {self.manifold_samples}")
        check_limit(self.points, MAX_WORKSPACE_POINTS, "points", "workspace points per design")
        if self.sampling not in SAMPLINGS:
            raise ValueError(f"sampling must be one of {SAMPLINGS}, got {self.sampling!r}")
        check_backend(self.backend)
        design_count(self.n, self.step)  # validates the step and the grid size
        # samples^(n - 2) parameter vectors per design; as a logarithm, for any n
        log10_grid = (int(self.n) - 2) * math.log10(int(self.manifold_samples))
        if log10_grid > math.log10(MAX_MANIFOLD_GRID):
            raise ValueError(
                f"manifold_samples {self.manifold_samples} with n = {self.n} joints gives "
                f"about 10^{log10_grid:.1f} manifold samples per design (samples^(n - 2)); "
                f"the limit is {MAX_MANIFOLD_GRID:,}")
        self.cases()  # validates probabilities and case weights
        if self.joint_limits is not None:
            lim = np.asarray(self.joint_limits, dtype=float)
            if lim.shape != (self.n, 2) or not np.all(np.isfinite(lim)):
                raise ValueError(f"joint_limits must be {self.n} finite (lo, hi) pairs, got "
                                 f"{np.asarray(self.joint_limits).tolist()}")
            if np.any(lim[:, 1] < lim[:, 0]) or np.any(lim[:, 1] - lim[:, 0] > 2 * np.pi):
                raise ValueError("joint_limits must have lo <= hi <= lo + 2 pi for each joint, "
                                 f"got {np.degrees(lim).round(3).tolist()} deg")
            moving = int(np.count_nonzero(lim[:, 1] - lim[:, 0] > ATOL_JOINT_LIMIT))
            if moving < 2:
                raise ValueError(
                    f"joint limits let {moving} joint{'' if moving == 1 else 's'} move "
                    "(lo < hi): a planar arm then reaches a point or a curve, which no "
                    "sampled workspace point lies on; give at least two joints a range, got "
                    f"{np.degrees(lim).round(3).tolist()} deg")

    def resolved_backend(self) -> str:
        """The route of this sweep's kernels, ``"numba"`` or ``"numpy"``.

        ``"numpy"`` with joint limits; otherwise :func:`ftdesign._compiled.resolve_backend`
        of :attr:`backend` (which follows :func:`ftdesign._compiled.use_backend`), with one
        design's ``points x manifold_samples`` evaluations as the batch.

        Examples
        --------
        >>> SweepSpec(backend="numpy").resolved_backend()
        'numpy'
        """
        if self.joint_limits is not None:
            return "numpy"
        return resolve_backend(self.backend, batch=self.points * self.manifold_samples)

    def cases(self) -> FailureCases:
        """The failure cases of the objective."""
        if self.probabilities is None:
            base = eq30_cases(self.n)
            if self.case_weights is None:
                return base
            return FailureCases.from_probabilities(base.weights, self.case_weights,
                                                   base.labels)
        cases = FailureCases.from_probabilities(self.probabilities, self.case_weights)
        if cases.n != self.n:
            raise ValueError(f"probabilities must have one value per joint ({self.n}) in "
                             f"each case, got {cases.n}")
        return cases

    def designs(self) -> NDArray[np.float64]:
        """The link-length grid, shape (d, n) (read-only, built once per process)."""
        return _cached_grid(self.n, self.step)

    @property
    def limits(self) -> NDArray[np.float64] | None:
        return None if self.joint_limits is None else np.asarray(self.joint_limits, float)

    def parameters(self) -> dict[str, Any]:
        """JSON-ready parameters; also the fingerprint of a checkpoint."""
        cases = self.cases()
        return {
            "robot": "planar",
            "joints": self.n,
            "step": self.step,
            "designs": int(len(self.designs())),
            "points": self.points,
            "manifold_samples": self.manifold_samples,
            "sampling": self.sampling,
            "seed": self.seed,
            "cases": list(cases.labels),
            "case_probabilities": cases.weights.tolist(),
            "case_weights": cases.case_weights.tolist(),
            "joint_limits_deg": None if self.joint_limits is None
            else np.degrees(np.asarray(self.joint_limits)).tolist(),
            "chunk_size": self.chunk_size,
        }


@lru_cache(maxsize=8)
def _cached_grid(n: int, step: float) -> NDArray[np.float64]:
    grid = design_grid(n, step)
    grid.setflags(write=False)
    return grid


def _one_link_configuration(point: NDArray[np.float64], n: int, first: int,
                            limits: NDArray[np.float64] | None) -> NDArray[np.float64]:
    """A configuration of a design with one link (link ``first``, 0-based) that points it
    at ``point``: without limits the base joint alone turns it; with limits the joints
    ``0 .. first`` share the turn, each from its lower limit, and the joints after it (which
    turn links of length zero) take the angle of their range nearest zero."""
    q = np.zeros(n)
    direction = float(np.arctan2(point[1], point[0]))
    if limits is None:
        q[0] = direction
        return q
    lo, hi = limits[:, 0], limits[:, 1]
    q = np.clip(0.0, lo, hi)
    left = float(np.mod(direction - np.sum(lo[: first + 1]), 2 * np.pi))
    for j in range(first + 1):
        turn = min(left, float(hi[j] - lo[j]))
        q[j] = lo[j] + turn
        left -= turn
    return q


def evaluate_design(
    link_lengths: ArrayLike, spec: SweepSpec, cases: FailureCases | None = None
) -> dict[str, NDArray[np.float64]]:
    """Both variants for one design (one row of each array of :data:`FIELDS`).

    Examples
    --------
    >>> out = evaluate_design([0.3, 0.3, 0.4], SweepSpec(points=200, manifold_samples=90))
    >>> sorted(out)[:3]
    ['any_components', 'any_configurations', 'any_locations']
    >>> bool(out["any_objective"] >= out["same_objective"])
    True
    """
    lengths = np.asarray(link_lengths, dtype=float)
    cases = spec.cases() if cases is None else cases
    C, n = len(cases), spec.n
    limits = spec.limits
    ms = manifold_samples(lengths, spec.manifold_samples, mirror=limits is None,
                          limits=limits)
    pts = workspace_points(lengths, spec.points, spec.sampling, spec.seed)
    best = design_maxima(ms, pts, cases, limits=limits, backend=spec.backend)
    lam = cases.case_weights
    out: dict[str, NDArray[np.float64]] = {"link_lengths": lengths}
    if best is None:
        for v in VARIANTS:
            out[f"{v}_objective"] = np.array(np.nan)
            out[f"{v}_components"] = np.full(C, np.nan)
            out[f"{v}_configurations"] = np.full((C, n), np.nan)
            out[f"{v}_locations"] = np.full((C, 2), np.nan)
        return out
    k_same = best.same_point
    k_any = [int(k) for k in best.any_points]

    def configurations(groups: list[tuple[list[int], NDArray[np.float64]]]
                       ) -> list[NDArray[np.float64]]:
        """For each group ``(ks, values)``, the configuration reaching each case's maximum,
        case ``c`` at point ``ks[c]`` (where its maximum is ``values[c]``).

        The first case takes its exact maximum (the first such sample); every other case
        takes, among its samples within the tie tolerance of its maximum, the one closest
        to the first case's configuration. The samples of all groups' points are evaluated
        and turned into configurations in one batch.
        """
        if ms.degenerate:
            return [np.stack([_one_link_configuration(pts[k], n, ms.first, limits)
                              for k in ks]) for ks, _ in groups]
        uniq = sorted({k for ks, _ in groups for k in ks})
        vals = points_sample_values(ms, pts[uniq], cases, limits=limits,
                                    backend=spec.backend)  # (C, P, 2, J)
        at = {k: i for i, k in enumerate(uniq)}
        tol_rel = min(TIE_RTOL * (2 * np.pi / spec.manifold_samples) ** 2, TIE_RTOL_MAX)
        picks = []
        for ks, values in groups:
            for c, k in enumerate(ks):
                v = vals[c, at[k]]
                top = float(v.max())
                if abs(top - values[c]) > VALUE_ATOL:  # pragma: no cover - consistency
                    raise RuntimeError(f"recovered value {top} differs from maximum "
                                       f"{values[c]}")
                # the first case: its exact maximum; the others: near ties
                b, j = np.nonzero(v >= (top if c == 0 else top - tol_rel * abs(top)))
                picks.append((np.full(b.size, k), j, b))
        kk, jj, bb = (np.concatenate(x) for x in zip(*picks, strict=True))
        q_all = configurations_from_samples(ms, pts[kk], jj, bb)
        ends = np.cumsum([0] + [p[0].size for p in picks])
        result = []
        for g, (ks, _) in enumerate(groups):
            base = g * len(ks)
            first = q_all[ends[base]]
            rows = [first]
            for c in range(1, len(ks)):
                q = q_all[ends[base + c]:ends[base + c + 1]]
                if q.shape[0] == 1:
                    rows.append(q[0])
                    continue
                gap = np.abs(wrap_angle(q - first)).sum(axis=1)
                rows.append(q[int(np.argmin(gap))])
            result.append(np.stack(rows))
        return result

    q_same, q_any = configurations([([k_same] * C, best.same_values),
                                    (k_any, best.any_values)])
    out["same_objective"] = np.array(weighted_total(lam, best.same_values))
    out["same_components"] = best.same_values.copy()
    out["same_configurations"] = q_same
    out["same_locations"] = np.tile(pts[k_same], (C, 1))
    comp_any = best.any_values.copy()
    out["any_objective"] = np.array(weighted_total(lam, comp_any))
    out["any_components"] = comp_any
    out["any_configurations"] = q_any
    out["any_locations"] = pts[k_any]
    return out


def chunk_ranges(count: int, chunk_size: int) -> list[tuple[int, int]]:
    """Consecutive ``[start, stop)`` ranges of at most ``chunk_size`` designs.

    Examples
    --------
    >>> chunk_ranges(5, 2)
    [(0, 2), (2, 4), (4, 5)]
    """
    return [(s, min(count, s + chunk_size)) for s in range(0, count, chunk_size)]


def evaluate_chunk(spec: SweepSpec, start: int, stop: int) -> dict[str, NDArray[np.float64]]:
    """Evaluate designs ``start..stop-1`` of the grid; arrays stacked over those designs.

    A top-level function so that process pools and dask workers can run it.
    """
    designs = spec.designs()[start:stop]
    cases = spec.cases()
    rows = [evaluate_design(lengths, spec, cases) for lengths in designs]
    return {key: np.stack([r[key] for r in rows]) for key in FIELDS}


def _warm_up(spec: SweepSpec) -> None:
    """Compile (or load from cache) the numba loop once, before workers start."""
    if spec.limits is None and spec.backend == "numba":
        small = SweepSpec(n=spec.n, step=0.5, points=8, manifold_samples=8, backend="numba")
        evaluate_design(np.full(spec.n, 1.0 / spec.n), small)


def run_sweep(
    spec: SweepSpec,
    *,
    executor: Executor | None = None,
    checkpoint: Any = None,
    progress: ProgressCallback = no_progress,
    variant: str = "same",
    restart: bool = False,
) -> SweepResult:
    """Run a sweep and return all designs.

    Parameters
    ----------
    spec : SweepSpec
    executor : concurrent.futures.Executor, optional
        Where chunks run (e.g. from :func:`ftdesign.executor.make_executor`, or a
        ``dask.distributed.Client.get_executor()``). ``None`` runs them in this process.
    checkpoint : path-like or Checkpoint, optional
        Folder of completed chunks; chunks already there are checked and loaded, not
        recomputed (see :mod:`ftdesign.sweep.checkpoint`).
    progress : callable
        ``progress(done, total)`` in chunks.
    variant : {"same", "any"}
        The variant the result reports by default (both are computed).
    restart : bool
        Remove the checkpoint's chunks first and compute everything again.

    Returns
    -------
    SweepResult

    Raises
    ------
    ValueError
        If the checkpoint cannot be trusted
        (:class:`~ftdesign.sweep.checkpoint.CheckpointError`), the assembled result does
        not cover every design of the grid exactly once, or no design reaches any of its
        workspace points (joint limits too narrow): nothing could be ranked.

    Examples
    --------
    >>> res = run_sweep(SweepSpec(step=0.25, points=100, manifold_samples=36))
    >>> len(res), float(res.best().link_lengths.sum())
    (15, 1.0)
    """
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    t0 = time.perf_counter()
    params = spec.parameters()
    # one route for every chunk, chosen here (workers do not see this context's backend)
    spec = replace(spec, backend=spec.resolved_backend())
    ranges = chunk_ranges(params["designs"], spec.chunk_size)
    n, C = spec.n, len(spec.cases())
    store = None
    done: dict[int, dict[str, NDArray[np.float64]]] = {}
    if checkpoint is not None:
        store = checkpoint if isinstance(checkpoint, Checkpoint) else Checkpoint(checkpoint)
        if restart:
            store.clear()
        done = store.open(params, ranges, n=n, cases=C)
    total = len(ranges)
    progress(len(done), total)
    todo = [i for i in range(total) if i not in done]
    if todo:
        _warm_up(spec)

    def finish(i: int, arrays: dict[str, NDArray[np.float64]]) -> None:
        done[i] = check_chunk(arrays, *ranges[i], n, C, f"chunk {i}")
        if store is not None:
            store.save(i, *ranges[i], done[i])
        progress(len(done), total)

    if executor is None:
        for i in todo:
            finish(i, evaluate_chunk(spec, *ranges[i]))
    else:
        futures: dict[Future, int] = {
            executor.submit(evaluate_chunk, spec, *ranges[i]): i for i in todo
        }
        for fut in as_completed(futures):
            finish(futures[fut], fut.result())
    arrays = {key: np.concatenate([done[i][key] for i in range(total)]) for key in FIELDS}
    _check_covers_grid(arrays["link_lengths"], spec.designs())
    if not np.any(np.isfinite(arrays["same_objective"])):
        raise ValueError(
            f"no design of the grid reaches any of its {spec.points} workspace points "
            "within the joint limits, so none can be ranked; widen the limits, got "
            f"{np.degrees(np.asarray(spec.joint_limits, float)).round(4).tolist()} deg")
    params = dict(params, backend=spec.backend)
    return SweepResult(parameters=params, labels=spec.cases().labels, arrays=arrays,
                       variant=variant, seconds=time.perf_counter() - t0)


def _check_covers_grid(lengths: NDArray[np.float64], grid: NDArray[np.float64]) -> None:
    """The assembled designs must be the grid's, each once and in grid order."""
    if lengths.shape != grid.shape:
        raise ValueError(f"sweep result holds {len(lengths)} designs, the grid "
                         f"{len(grid)}; refusing an incomplete result")
    bad = np.flatnonzero(np.any(lengths != grid, axis=1))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"sweep result does not cover every design exactly once: design {i} "
                         f"has link lengths {np.round(lengths[i], 6).tolist()}, the grid "
                         f"{np.round(grid[i], 6).tolist()} ({bad.size} designs differ)")
