"""Benchmark: the Section III.C 7R design, and the solver against a plain reference.

1. One Section III.C design (``optimal_revolute_jacobian`` with the printed weights, seed
   0, default starts), timed end to end, plus its robot realization; the acceptance bound
   is 5 s.
2. The same seeded Levenberg-Marquardt starts solved two ways:
   - reference: ``scipy.optimize.least_squares`` on the paper's formulation written out
     plainly (``U = [J / sigma; n^T]`` built column by column from eq. 22 and 23, the 21
     off-diagonal entries of ``U^T U``, finite-difference Jacobian);
   - ftdesign: the ``J J^T / sigma^2 - I`` residual with its analytic Jacobian.
   Both must find exact designs, and every exact design of either is checked by the plain
   reference test (``U`` orthogonal, columns revolute).
3. The equal-probability design (all 256 starts of the exact solve fail, then the
   nearest-weights search), timed with the compiled residuals and Levenberg-Marquardt
   (numba, the ``fast`` extra; best of three runs) and with the numpy reference in the
   same run; both must reach the nearest realizable weights at distance 0.0861, with a
   design exact for them (plain reference test). Then its 256 exact-solve starts two ways
   on the same compiled residuals: scipy's ``leastsq`` (the reference) and the compiled
   ``lmder``, which must end at the same points bit for bit.

Run: ``python benchmarks/bench_7r.py [--starts 120] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import least_squares

from ftdesign._compiled import use_backend
from ftdesign.paper_data import EQ24_WEIGHTS
from ftdesign.realize import realize_spatial
from ftdesign.spatial7r import ATOL_EXACT_7R
from ftdesign.spatial7r._residual import IsotropyProblem, row_norms_from_weights
from ftdesign.spatial7r.design import optimal_revolute_jacobian
from ftdesign.spatial7r.parameterization import linear_velocity_norms
from ftdesign.spatial7r.solver import (
    DEFAULT_STARTS,
    LM_FACTOR,
    LM_MAX_NFEV_PER_UNKNOWN,
    LM_TOL,
    lm_fit,
    solve_angles,
)


def reference_columns(theta: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Eq. (22) and (23) written out, one column at a time."""
    cols = []
    for i, (a, b, g) in enumerate(theta):
        vn = np.sqrt(4 / 3 - 7 * w[i] ** 2 / (3 * np.sum(w**2)))
        v = vn * np.array([np.cos(a) * np.sin(b) * np.cos(g) + np.sin(a) * np.sin(g),
                           np.sin(a) * np.sin(b) * np.cos(g) - np.cos(a) * np.sin(g),
                           -np.cos(b) * np.cos(g)])
        om = np.array([np.cos(a) * np.cos(b), np.sin(a) * np.cos(b), np.sin(b)])
        cols.append(np.concatenate([v, om]))
    return np.array(cols).T


def reference_U(theta: np.ndarray, w: np.ndarray) -> np.ndarray:
    J = reference_columns(theta, w)
    return np.vstack([J / np.sqrt(7 / 3), w / np.linalg.norm(w)])


def reference_is_exact(J: np.ndarray, w: np.ndarray, atol: float = 1e-9) -> bool:
    """U = [J / sigma; |n|^T] orthogonal (after column signs) and revolute columns."""
    _, _, vt = np.linalg.svd(J)
    s = np.sign(vt[-1])
    Js = J * s
    U = np.vstack([Js / np.sqrt(7 / 3), w / np.linalg.norm(w)])
    rev = max(np.max(np.abs(np.linalg.norm(Js[3:], axis=0) - 1)),
              np.max(np.abs(np.sum(Js[:3] * Js[3:], axis=0))))
    return bool(np.max(np.abs(U.T @ U - np.eye(7))) < atol and rev < atol)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--starts", type=int, default=120)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    w = EQ24_WEIGHTS / EQ24_WEIGHTS.sum()

    # 1. One Section III.C design.
    t = time.perf_counter()
    d = optimal_revolute_jacobian(EQ24_WEIGHTS, seed=0)
    t_design = time.perf_counter() - t
    t = time.perf_counter()
    robot = realize_spatial(d.jacobian)
    t_robot = time.perf_counter() - t
    assert d.exact and reference_is_exact(d.jacobian, w), "Section III.C design not exact"
    assert robot.verification_error < 1e-9
    print(f"Section III.C design (seed 0): exact after {d.starts} starts in {t_design:.2f} s; "
          f"robot realization {t_robot * 1e3:.1f} ms; total {t_design + t_robot:.2f} s "
          f"(bound 5 s: {'ok' if t_design + t_robot < 5 else 'EXCEEDED'})")

    # 2. Reference formulation vs ftdesign on the same starts.
    rng = np.random.default_rng(args.seed)
    nu = row_norms_from_weights(w, 1)
    s = linear_velocity_norms(nu)
    g = int(np.argmax(s))
    problem = IsotropyProblem(7, g)
    free = problem.free
    x0s = rng.uniform(-np.pi, np.pi, size=(args.starts, 18))
    iu = np.triu_indices(7, 1)

    def ref_res(x: np.ndarray) -> np.ndarray:
        th = np.empty((7, 3))
        th[g] = (0.0, np.pi / 2, 0.0)
        th[free] = x.reshape(6, 3)
        U = reference_U(th, w)
        return (U.T @ U)[iu]

    t = time.perf_counter()
    ref_exact = []
    for x0 in x0s:
        f = least_squares(ref_res, x0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15,
                          max_nfev=LM_MAX_NFEV_PER_UNKNOWN * 18 * 19)  # same iteration budget
        if np.max(np.abs(f.fun)) <= ATOL_EXACT_7R:
            th = np.empty((7, 3))
            th[g] = (0.0, np.pi / 2, 0.0)
            th[free] = f.x.reshape(6, 3)
            ref_exact.append(reference_columns(th, w))
    t_ref = time.perf_counter() - t
    t = time.perf_counter()
    ours_exact = []
    for x0 in x0s:
        x, res = solve_angles(problem, x0, s)
        if res <= ATOL_EXACT_7R:
            from ftdesign.spatial7r.parameterization import columns_from_angles

            ours_exact.append(columns_from_angles(problem.angles(x), s))
    t_ours = time.perf_counter() - t
    assert all(reference_is_exact(J, w) for J in ref_exact + ours_exact)
    assert ours_exact, "ftdesign found no exact design from these starts"
    print(f"{args.starts} starts, printed weights:")
    print(f"  reference (U^T U, finite differences): {t_ref:.2f} s, {len(ref_exact)} exact, "
          f"{t_ref / args.starts * 1e3:.1f} ms/start")
    print(f"  ftdesign  (J J^T, analytic Jacobian):  {t_ours:.2f} s, {len(ours_exact)} exact, "
          f"{t_ours / args.starts * 1e3:.1f} ms/start")
    print(f"  speed ratio {t_ref / t_ours:.1f}x; exact designs per 100 starts: reference "
          f"{100 * len(ref_exact) / args.starts:.1f}, ftdesign {100 * len(ours_exact) / args.starts:.1f}")

    # 3. Equal probabilities, the default search (256 starts, then the nearest search),
    # with the compiled residuals (numba) and with the numpy reference, in the same run.
    optimal_revolute_jacobian(np.ones(7), seed=0, starts=2, nearest_starts=1)  # load kernels
    runs, walls = {}, {}
    for backend, repeats in (("numba", 3), ("numpy", 1)):
        times = []
        with use_backend(backend):
            for _ in range(repeats):
                t, c = time.perf_counter(), time.process_time()
                e = optimal_revolute_jacobian(np.ones(7), seed=0)
                times.append((time.perf_counter() - t, time.process_time() - c))
        runs[backend] = (e, *min(times))
        walls[backend] = [w for w, _ in times]
        assert not e.exact and e.residual <= ATOL_EXACT_7R
        assert reference_is_exact(e.jacobian, e.weights), f"{backend}: design not exact"
        assert round(e.distance, 4) == 0.0861, f"{backend}: distance {e.distance}"
    (ef, tf, cf), (en, tn, cn) = runs["numba"], runs["numpy"]
    assert abs(ef.distance - en.distance) < 1e-5
    print(f"equal probabilities ({ef.starts} starts + nearest search), exact {ef.exact}:")
    print(f"  numpy residuals : {tn:.2f} s wall, {cn:.2f} s CPU, distance {en.distance:.6f}")
    print(f"  numba residuals : {tf:.2f} s wall, {cf:.2f} s CPU, distance {ef.distance:.6f}  "
          f"({tn / tf:.1f}x wall, {cn / cf:.1f}x CPU; best of "
          f"{', '.join(f'{w:.2f}' for w in walls['numba'])} s)")

    # The same 256 exact-solve starts (the design's: seed 0), compiled residuals both ways:
    # scipy's leastsq calling them (reference) and the compiled lmder, bit for bit.
    s_eq = linear_velocity_norms(row_norms_from_weights(np.full(7, 1 / 7), 1))
    with use_backend("numba"):
        prob = IsotropyProblem(7, int(np.argmax(s_eq)))
    starts_eq = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(DEFAULT_STARTS, 18))
    nfev = LM_MAX_NFEV_PER_UNKNOWN * 18
    t = time.perf_counter()
    ref_ends = [lm_fit(prob.residual, prob.jacobian_angles, x0, (s_eq,), nfev)[0]
                for x0 in starts_eq]
    t_scipy = time.perf_counter() - t
    t = time.perf_counter()
    ends = [prob.fit(x0, s_eq, LM_TOL, nfev, LM_FACTOR)[0] for x0 in starts_eq]
    t_lmder = time.perf_counter() - t
    assert all(np.array_equal(a, b) for a, b in zip(ends, ref_ends, strict=True)),\
        "lmder != leastsq"
    print(f"  its {DEFAULT_STARTS} exact-solve starts: scipy leastsq {t_scipy:.2f} s, compiled "
          f"lmder {t_lmder:.2f} s, same end points bit for bit ({t_scipy / t_lmder:.1f}x)")


if __name__ == "__main__":
    main()
