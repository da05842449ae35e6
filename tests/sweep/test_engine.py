"""Sweep engine records: configurations achieve their components, progress, checkpoints."""

from __future__ import annotations

import numpy as np
import pytest

from ftdesign.sweep import (
    Checkpoint,
    SweepSpec,
    eq30_cases,
    evaluate_design,
    planar_jacobian,
    planar_joint_positions,
    run_sweep,
)
from ftdesign.sweep.engine import TIE_RTOL, TIE_RTOL_MAX
from ftdesign.sweep.result import sweep_document


def _explicit_components(lengths, q):
    J = planar_jacobian(lengths, q)
    n = len(lengths)
    smin = np.array([np.linalg.svd(np.delete(J[c], f, axis=-1), compute_uv=False)[-1]
                     for c in range(len(q)) for f in range(n)]).reshape(len(q), n)
    return np.einsum("cf,cf->c", eq30_cases(n).weights, smin)


@pytest.mark.parametrize("lengths", [(0.3, 0.3, 0.4), (0.43, 0.29, 0.28), (0.6, 0.1, 0.3),
                                     (0.3, 0.2, 0.25, 0.25)])
@pytest.mark.parametrize("variant", ["same", "any"])
def test_configurations_achieve_components_at_their_locations(lengths, variant):
    samples = 36 if len(lengths) == 4 else 180
    spec = SweepSpec(n=len(lengths), points=300, manifold_samples=samples, backend="numpy")
    out = evaluate_design(lengths, spec)
    q = out[f"{variant}_configurations"]
    comp = out[f"{variant}_components"]
    np.testing.assert_allclose(planar_joint_positions(lengths, q)[:, -1],
                               out[f"{variant}_locations"], atol=1e-12)
    explicit = _explicit_components(lengths, q)
    tie = min(TIE_RTOL * (2 * np.pi / samples) ** 2, TIE_RTOL_MAX)
    # the first case's configuration is its exact maximizer; the others are ties within
    # the sampling resolution, broken toward it
    assert explicit[0] == pytest.approx(comp[0], abs=1e-12)
    assert np.all(explicit <= comp + 1e-12)
    assert np.all(explicit >= comp * (1 - tie) - 1e-12)
    lam = np.ones(len(comp))
    assert float(out[f"{variant}_objective"]) == pytest.approx(lam @ comp, abs=1e-12)


def test_progress_random_sampling_and_checkpoint_reuse(tmp_path):
    spec = SweepSpec(step=0.25, points=80, manifold_samples=36, sampling="random", seed=7,
                     chunk_size=4, backend="numpy")
    calls = []
    res = run_sweep(spec, progress=lambda done, total: calls.append((done, total)))
    assert calls[0] == (0, 4) and calls[-1] == (4, 4)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    again = run_sweep(spec)
    np.testing.assert_array_equal(res.objective(), again.objective())
    other = run_sweep(SweepSpec(step=0.25, points=80, manifold_samples=36, sampling="random",
                                seed=8, chunk_size=4, backend="numpy"))
    assert not np.array_equal(res.objective(), other.objective())
    # a checkpoint holds every chunk; a rerun loads them all and computes nothing
    cp = Checkpoint(tmp_path / "cp")
    first = run_sweep(spec, checkpoint=cp)
    assert cp.completed() == [0, 1, 2, 3]
    calls.clear()
    second = run_sweep(spec, checkpoint=cp, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(4, 4)]
    for key, value in first.arrays.items():
        np.testing.assert_array_equal(value, second.arrays[key])


def test_sweep_result_records():
    res = run_sweep(SweepSpec(step=0.25, points=60, manifold_samples=36, backend="numpy"))
    doc = sweep_document(res, variant="any")
    assert doc["parameters"]["variant"] == "any"
    assert doc["best"] == res.best("any").to_dict()
    i = res.find((0.25, 0.25, 0.5))
    d = res.design(i)
    assert d.variant == "same" and d.link_lengths.tolist() == [0.25, 0.25, 0.5]
    np.testing.assert_allclose(d.to_dict()["configurations"], np.degrees(d.configurations))
    assert res.best_index() == int(np.nanargmax(res.objective()))
    with pytest.raises(ValueError, match="no design reaches any of its workspace points"):
        type(res)(res.parameters, res.labels,
                  dict(res.arrays, same_objective=np.full(len(res), np.nan))).best_index()


def test_oversized_grid_is_refused_up_front():
    """7 joints at step 0.02 would be 32 million designs: refused without building them."""
    import time

    from ftdesign.sweep import SweepSpec
    from ftdesign.sweep.planar import design_count

    assert design_count(3, 0.02) == 1326
    t = time.perf_counter()
    with pytest.raises(ValueError, match=r"7 joints at step 0.02 has 32,468,436 designs"):
        SweepSpec(n=7, step=0.02)
    assert time.perf_counter() - t < 1.0
