"""Benchmark: characterizing whole optimal families, checked against straightforward ways.

1. The Fig. 1(a) planar 3R family (equal probabilities, 4 members), total length 1, link
   radius 0.02, default settings, members on ``--workers`` local processes: the whole
   characterization (enumeration, |W|, |FTW| and R with optimized limits, F over the
   workspace, self-collision, the collision ban, ranking), timed. Target: 30 s on 2 cores.
   Checked before any time is printed:
   - the member count against all 48 combinations realized one by one and compared by
     their link lengths (the plain way to find distinct planar arms);
   - each member's collision-free fraction against a plain loop over random configurations
     with a closed-form segment distance (the loop is also timed against coal's batch);
   - each member's F statistics against a plain loop: every sampled configuration of a
     few points' self-motions, its reduced Jacobians by numpy SVD (same samples: equal
     maxima);
   - the collision ban's unbanned areas against the exact planar FTW of ``ftdesign.ftw``.
2. The Fig. 2(a) positioning 4R family (8 Gram classes, 4 robots), default settings: timed
   (target 5 minutes on 2 cores); collision-free fractions checked as above.
3. ``--dask``: the planar family again on a local dask.distributed cluster (the path for
   bigger families, ``ftdesign family --scheduler``), asserted identical to step 1.

Usage: ``python benchmarks/bench_family.py [--workers 2] [--skip-positioning] [--dask]``.
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np

from ftdesign import isotropic_jacobian
from ftdesign.executor import make_executor
from ftdesign.family import FamilySettings, enumerate_family, study_family
from ftdesign.ftw.planar import planar_ftw
from ftdesign.interop.collision import SelfCollisionModel, world_segments
from ftdesign.realize import realize
from ftdesign.sweep.manifold import configurations_from_samples, manifold_samples
from ftdesign.sweep.planar import planar_jacobian, workspace_points

LINK_RADIUS = 0.02


def plain_distinct_planar(J, w) -> int:
    """Distinct planar arms among all 2^n n! combinations: realize each, compare the link
    lengths and the weights in joint order (rounded to 1e-6)."""
    n = J.shape[1]
    seen = set()
    for order in itertools.permutations(range(n)):
        for signs in itertools.product((1, -1), repeat=n):
            d = realize("planar", J, signs=signs, order=order)
            key = tuple(np.round(d.link_lengths / d.link_lengths.max(), 6)) + tuple(
                np.round(np.asarray(w)[list(order)], 6))
            seen.add(key)
    return len(seen)


def segment_distance(p0, p1, q0, q1) -> float:
    u, v, w = p1 - p0, q1 - q0, p0 - q0
    a, b, c, d, e = u @ u, u @ v, v @ v, u @ w, v @ w
    det = a * c - b * b
    if det > 1e-14 * max(a * c, 1e-300):
        s, t = (b * e - c * d) / det, (a * e - b * d) / det
        if 0 <= s <= 1 and 0 <= t <= 1:
            return float(np.linalg.norm(w + s * u - t * v))

    def ps(p, x, y):
        dd = (y - x) @ (y - x)
        t = 0.0 if dd == 0 else min(max((p - x) @ (y - x) / dd, 0.0), 1.0)
        return float(np.linalg.norm(p - x - t * (y - x)))

    return min(ps(p0, q0, q1), ps(p1, q0, q1), ps(q0, p0, p1), ps(q1, p0, p1))


def plain_free_fraction(robot, radius, count, seed):
    """Share of random configurations without overlapping capsules, one at a time."""
    model = SelfCollisionModel(robot, radius)
    q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (count, robot.n))
    t = time.perf_counter()
    free = 0
    for qi in q:
        seg = world_segments(robot, qi)
        free += all(segment_distance(*seg[a], *seg[b]) >= 2 * radius for a, b in model.pairs)
    t_plain = time.perf_counter() - t
    t = time.perf_counter()
    coal = ~model.collisions(q)
    t_coal = time.perf_counter() - t
    return free / count, float(coal.mean()), t_plain, t_coal


def plain_point_maxima(lengths, w, points, samples):
    """Best F and post-failure sigma_min over the sampled self-motion, by numpy SVD."""
    ms = manifold_samples(lengths, samples, mirror=False)
    out = np.full((1 + len(lengths), len(points)), -np.inf)
    for k, p in enumerate(points):
        for j in range(len(ms)):
            for b in (0, 1):
                q = configurations_from_samples(ms, p, j, b)
                if not np.all(np.isfinite(q)):
                    continue
                J = planar_jacobian(lengths, q)
                s = np.array([np.linalg.svd(np.delete(J, f, axis=1), compute_uv=False)[-1]
                              for f in range(len(lengths))])
                out[0, k] = max(out[0, k], float(w @ s))
                out[1:, k] = np.maximum(out[1:, k], s)
    return out


def check_planar(study, family, settings):
    gaps = []
    assert len(family) == plain_distinct_planar(family.jacobian, family.weights) == 4
    for m in study.measures:
        L = m.design.link_lengths
        # collision-free fraction against the plain loop (2000 configurations)
        plain, coal, t_plain, t_coal = plain_free_fraction(m.design.robot, LINK_RADIUS, 2000,
                                                           m.member.index)
        assert plain == coal, (plain, coal)
        sd = 3 * np.sqrt(max(plain * (1 - plain), 1e-4) / 2000)
        assert abs(m.collision.fraction - plain) <= sd + m.collision.error_bound
        # F: the kernel's maxima at a few sunflower points against the plain loop
        from ftdesign.sweep.cases import FailureCases
        from ftdesign.sweep.kernel import point_maxima

        pts = workspace_points(L, 12)
        w = m.member.weights
        ref = plain_point_maxima(L, w, pts, settings.manifold_samples)
        cases = FailureCases.from_probabilities(np.vstack([w / w.max(), np.eye(3)]))
        ms = manifold_samples(L, settings.manifold_samples, mirror=False)
        got = point_maxima(ms, pts, cases, backend="numpy")
        assert np.allclose(got, ref, atol=1e-12), float(np.max(np.abs(got - ref)))
        # the collision ban's reference areas against the exact planar FTW
        e = m.exclusion_ftw
        r = planar_ftw(L, w, artificial_limits=m.ftw.artificial_limits,
                       resolution=settings.exclusion_resolution)
        gap = abs(e.ftw_area["none"] - r.ftw_measure)
        # W(A) from sampled self-motions (inner) and sampled lock angles (outer): a few
        # boundary cells, well within the grid's own error estimate
        assert gap <= max(r.error_estimate, 2 * e.cell_measure), (e.ftw_area["none"],
                                                                   r.ftw_measure)
        gaps.append(gap)
    return t_plain / 2000, t_coal / 2000, max(gaps)


def summary_rows(study):
    return [tuple(round(v, 12) for v in m.summary().values()) for m in study.measures]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-positioning", action="store_true")
    ap.add_argument("--dask", action="store_true")
    args = ap.parse_args()
    settings = FamilySettings(link_radius=LINK_RADIUS)

    # 1. the planar 3R family
    t = time.perf_counter()
    fam3 = enumerate_family("planar", isotropic_jacobian(2, [1, 1, 1]))
    with make_executor(args.workers) as ex:
        st3 = study_family(fam3, settings=settings, executor=ex)
    t3 = time.perf_counter() - t
    per_plain, per_coal, gap = check_planar(st3, fam3, settings)
    print(f"planar 3R family (Fig. 1(a), 4 members, default settings, {args.workers} "
          f"workers): {t3:.1f} s (target 30 s)")
    print(f"  members: {', '.join(f'{m.label} {m.seconds:.1f} s' for m in st3.measures)}")
    print(f"  self-collision check per configuration: coal batch {1e6 * per_coal:.2f} us, "
          f"plain closed-form loop {1e6 * per_plain:.1f} us ({per_plain / per_coal:.0f}x)")
    print(f"  checks passed: 4 distinct arms of 48 combinations, collision-free fractions, F "
          f"maxima equal to the SVD loop (1e-12), unbanned |FTW| within {gap:.2g} of the "
          f"exact planar FTW")
    print(st3.ranking.table())
    print("  recommended:", st3.ranking.reason)

    # 2. the positioning 4R family
    if not args.skip_positioning:
        t = time.perf_counter()
        fam4 = enumerate_family("positioning", isotropic_jacobian(3, [1, 1, 1, 1]))
        with make_executor(args.workers) as ex:
            st4 = study_family(fam4, settings=settings, executor=ex)
        t4 = time.perf_counter() - t
        for m in st4.measures:
            plain, coal, _, _ = plain_free_fraction(m.design.robot, LINK_RADIUS, 1000, 1)
            assert plain == coal
            sd = 3 * np.sqrt(max(plain * (1 - plain), 1e-4) / 1000)
            assert abs(m.collision.fraction - plain) <= sd + m.collision.error_bound
        print(f"positioning 4R family (Fig. 2(a), {fam4.counts['gram_classes']} Gram classes, "
              f"{len(fam4)} robots, default settings, {args.workers} workers): {t4:.1f} s "
              f"(target 300 s)")
        print(st4.ranking.table())

    # 3. the dask path gives the same answer
    if args.dask:
        from distributed import Client, LocalCluster

        with LocalCluster(n_workers=args.workers, threads_per_worker=1,
                          processes=True) as cluster, Client(cluster) as client:
            t = time.perf_counter()
            st_d = study_family(fam3, settings=settings, executor=client.get_executor())
            td = time.perf_counter() - t
        assert summary_rows(st_d) == summary_rows(st3), "dask and local results differ"
        print(f"planar 3R family on a local dask cluster ({args.workers} workers): "
              f"{td:.1f} s, identical results")


if __name__ == "__main__":
    main()
