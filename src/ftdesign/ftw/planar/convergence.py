"""Convergence of the planar areas with the grid and with the lock-angle sampling.

:func:`area_convergence` recomputes one design on finer and finer grids (and, optionally,
compares with exact areas); :func:`lock_convergence` does the same with the number of
sampled lock angles of the sampled route (``lock_method="sampled"``), against the exact
route on the same grid. ``docs/workspace.md`` shows both tables and the report checks them.

Examples
--------
>>> rows = area_convergence([1, 1, 1], [16, 32])
>>> [r["resolution"] for r in rows]
[16, 32]
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .workspace import planar_ftw

__all__ = ["area_convergence", "lock_convergence"]


def _areas(r) -> dict[str, Any]:
    return {"pre_failure_area": r.pre_failure_measure,
            "tolerant_area": r.tolerant_measure.tolist(), "ftw_area": r.ftw_measure,
            "expected_tolerant_area": r.expected_tolerant_measure}


def area_convergence(
    lengths: ArrayLike, resolutions: Sequence[int], probabilities: ArrayLike | None = None, *,
    physical_limits: ArrayLike | None = None, artificial_limits: ArrayLike | None = None,
    exact: dict[str, Any] | None = None, **kw: Any,
) -> list[dict[str, Any]]:
    """Areas of one design at each grid resolution.

    Parameters
    ----------
    lengths, probabilities, physical_limits, artificial_limits
        As for :func:`~ftdesign.ftw.planar_ftw`.
    resolutions : sequence of int
    exact : dict, optional
        Exact areas (keys as in the rows: ``pre_failure_area``, ``tolerant_area``,
        ``ftw_area``); each row then has ``error``, the largest absolute deviation.
    **kw
        Passed to :func:`~ftdesign.ftw.planar_ftw`.

    Returns
    -------
    list of dict
        Per resolution: the areas, ``error_estimate``, ``seconds`` and (with ``exact``)
        ``error``.
    """
    rows = []
    for res in resolutions:
        t0 = time.perf_counter()
        r = planar_ftw(lengths, probabilities, physical_limits=physical_limits,
                       artificial_limits=artificial_limits, resolution=int(res), **kw)
        row = {"resolution": int(res), **_areas(r), "error_estimate": r.error_estimate,
               "seconds": time.perf_counter() - t0}
        if exact is not None:
            gaps = [abs(row[k] - exact[k]) for k in ("pre_failure_area", "ftw_area")
                    if k in exact]
            if "tolerant_area" in exact:
                gaps += np.abs(np.asarray(row["tolerant_area"])
                               - np.asarray(exact["tolerant_area"])).tolist()
            row["error"] = float(max(gaps))
        rows.append(row)
    return rows


def lock_convergence(
    lengths: ArrayLike, lock_samples: Sequence[int], *,
    physical_limits: ArrayLike | None = None, artificial_limits: ArrayLike | None = None,
    resolution: int = 128, **kw: Any,
) -> list[dict[str, Any]]:
    """The sampled route (every T_i from sampled lock angles) against the exact route.

    Returns
    -------
    list of dict
        Per number of lock angles: the areas, ``extra_cells`` (grid points the sampled
        T_i hold beyond the exact ones, summed over i), ``missing_cells`` (exact points the
        sampled sets lack: 0 for an outer estimate) and ``ftw_error``.
    """
    limits = {"physical_limits": physical_limits, "artificial_limits": artificial_limits}
    exact = planar_ftw(lengths, **limits, resolution=resolution, **kw)
    rows = []
    for m in lock_samples:
        s = planar_ftw(lengths, **limits, resolution=resolution, lock_samples=int(m),
                       lock_method="sampled", **kw)
        rows.append({"lock_samples": int(m), **_areas(s),
                     "extra_cells": int((s.tolerant & ~exact.tolerant).sum()),
                     "missing_cells": int((exact.tolerant & ~s.tolerant).sum()),
                     "ftw_error": s.ftw_measure - exact.ftw_measure})
    return rows
