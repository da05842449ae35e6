"""``ftdesign feasibility-7r``: which failure weights admit an optimal 7R design (sampled)."""

from __future__ import annotations

import click
import numpy as np

from ..limits import MAX_FEASIBILITY_SAMPLES, MAX_JOINTS_7R, MAX_STARTS, check_limit
from ..probabilities import DEFAULT_CONCENTRATION
from ..tolerances import ATOL_EXACT_7R
from ._common import check_plot_path, console, document, emit_json, progress_bar
from ._options import OutputPath


@click.command("feasibility-7r")
@click.option("--samples", type=int, default=20, show_default=True,
              help="Number of sampled weight vectors.")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Seed of everything random.")
@click.option("--joints", type=int, default=7, show_default=True,
              help=f"Number of joints n, 7 to {MAX_JOINTS_7R}.")
@click.option("--starts", type=int, default=32, show_default=True,
              help="Random starts of the exact solve per sample.")
@click.option("--nearest-starts", "nearest_starts", type=int, default=2, show_default=True,
              help="Random starts of the nearest-weights search per sample.")
@click.option("--concentration", type=float, default=DEFAULT_CONCENTRATION, show_default=True,
              help="Dirichlet concentration of the samples (1: uniform on the simplex).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document on stdout.")
@click.option("--plot", type=OutputPath(), help="Write the plot (.png/.svg/.pdf).")
def feasibility_7r(samples: int, seed: int, joints: int, starts: int, nearest_starts: int,
                   concentration: float, as_json: bool, plot: str | None) -> None:
    """Sample failure weights and report which admit an exact optimally fault-tolerant
    isotropic 7R Jacobian (Section III.C's open problem), with the distance to the nearest
    realizable weights for the others. "Not found" is not a proof of non-existence."""
    for value, limit, option, what in (
            (samples, MAX_FEASIBILITY_SAMPLES, "--samples", "weight vectors"),
            (joints, MAX_JOINTS_7R, "--joints", "joints (the spatial solver's limit)"),
            (starts, MAX_STARTS, "--starts", "solver starts per sample"),
            (nearest_starts, MAX_STARTS, "--nearest-starts", "solver starts per sample")):
        check_limit(value, limit, option, what)
    check_plot_path(plot)
    from ..spatial7r.feasibility import feasibility_study  # scipy: only when the study runs

    with progress_bar("feasibility samples") as bar:
        st = feasibility_study(samples, n=joints, seed=seed, starts=starts,
                               nearest_starts=nearest_starts, concentration=concentration,
                               progress=bar)
    files: dict[str, str] = {}
    if plot:
        from ..paper_data import EQ24_WEIGHTS
        from ..plotting.save import save_figure
        from ..plotting.spatial7r import plot_feasibility

        ref = {"eq. (24) weights": EQ24_WEIGHTS} if joints == 7 else {}
        axes = plot_feasibility(st, reference=ref)
        files["plot"] = str(save_figure(axes[0].figure, plot))
    doc = document("feasibility-7r", st.to_dict(), files)
    if as_json:
        emit_json(doc)
        return
    out = console()
    out.print(f"{samples} samples (n = {joints}, seed {seed}): {st.exact.sum()} exactly "
              f"realizable ({100 * st.fraction_exact:.0f} %), tolerance {ATOL_EXACT_7R:g}")
    if np.any(st.norm_bound_violated):
        out.print(f"{st.norm_bound_violated.sum()} samples violate the closed-form bound "
                  f"nu_i^2 <= 1 - 3/n (eq. 23): certainly not realizable")
    if np.any(st.failed):
        out.print(f"{st.failed.sum()} samples: neither search ended at an exact design")
    miss = ~st.exact & ~st.failed
    if np.any(miss):
        d = st.distance[miss]
        out.print(f"not found: distance to nearest realizable weights min {d.min():.4g}, "
                  f"median {np.median(d):.4g}, max {d.max():.4g} (upper bounds)")
    if plot:
        out.print(f"plot: {plot}")
