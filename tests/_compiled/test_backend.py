"""The one backend policy: :func:`ftdesign._compiled.resolve_backend` and
:func:`~ftdesign._compiled.use_backend`, and the computations that follow it (the sweep's
kernels included, which resolve once per run and record the route they took)."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from ftdesign import _compiled
from ftdesign._compiled import AUTO_MIN_BATCH, numba_available
from ftdesign.sweep import SweepSpec, eq30_cases, manifold_samples, point_maxima, run_sweep

needs_numba = pytest.mark.skipif(not numba_available(),
                                 reason="needs pip install ftdesign[fast]")


@needs_numba
def test_resolve_backend(monkeypatch):
    assert _compiled.resolve_backend("numpy") == "numpy"
    assert _compiled.resolve_backend("auto", batch=1) == "numpy"
    assert _compiled.resolve_backend("auto", batch=10**6) == "numba"
    assert _compiled.resolve_backend("numba", batch=1) == "numba"
    with pytest.raises(ValueError, match="backend must be one of auto, numba, numpy, got 'gpu'"):
        _compiled.resolve_backend("gpu")
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "numba" else real(name, *a))
    assert _compiled.resolve_backend("auto", batch=10**6) == "numpy"
    with pytest.raises(ImportError, match=r"ftdesign\[fast\]"):
        _compiled.resolve_backend("numba")
    with pytest.raises(ImportError, match=r"ftdesign\[fast\]"):
        with _compiled.use_backend("numba"):
            pass


@needs_numba
def test_use_backend_sets_what_auto_means():
    with _compiled.use_backend("numpy"):
        assert _compiled.resolve_backend("auto", batch=10**6) == "numpy"
        with _compiled.use_backend("numba"):
            assert _compiled.resolve_backend("auto", batch=1) == "numba"
        assert _compiled.resolve_backend("numba") == "numba"  # explicit wins
    assert _compiled.resolve_backend("auto", batch=1) == "numpy"
    with pytest.raises(ValueError, match="backend must be one of"):
        with _compiled.use_backend("fast"):
            pass




def test_the_sweep_follows_use_backend_and_records_the_route():
    spec = SweepSpec(step=0.25, points=40, manifold_samples=36)
    with _compiled.use_backend("numpy"):
        assert spec.resolved_backend() == "numpy"
        numpy_run = run_sweep(spec)
    assert numpy_run.parameters["backend"] == "numpy"
    with_limits = SweepSpec(step=0.25, points=40, manifold_samples=36, backend="auto",
                            joint_limits=((-3.0, 3.0),) * 3)
    assert with_limits.resolved_backend() == "numpy"  # the limits' route has no kernel
    if numba_available():
        assert spec.resolved_backend() == "numba"
        compiled = run_sweep(spec)
        assert compiled.parameters["backend"] == "numba"
        for key, value in numpy_run.arrays.items():  # the route never changes a value
            np.testing.assert_array_equal(value, compiled.arrays[key])


def test_the_sweep_kernel_keeps_small_batches_on_numpy(monkeypatch):
    """``"auto"`` below :data:`AUTO_MIN_BATCH` (points x samples) runs the numpy route, as
    every other computation does: the compiled loop is never imported for it."""
    import sys

    ms = manifold_samples([0.3, 0.3, 0.4], samples=8)
    points = [[0.5, 0.0]]
    assert len(points) * len(ms) < AUTO_MIN_BATCH
    monkeypatch.setitem(sys.modules, "ftdesign._compiled.sweep", None)  # import would fail
    small = point_maxima(ms, points, eq30_cases(3))
    assert small.shape == (4, 1) and np.all(np.isfinite(small))
    with pytest.raises(ImportError):
        point_maxima(ms, points, eq30_cases(3), backend="numba")
