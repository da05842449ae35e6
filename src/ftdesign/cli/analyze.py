"""``ftdesign analyze``: fault tolerance of a Jacobian, or of a robot over its workspace."""

from __future__ import annotations

import click

from ..io import load_jacobian
from ..measures import analyze_jacobian
from ._common import UsageFailure, VariadicOption, console, emit_json, floats


@click.command("analyze")
@click.option("--jacobian", "jacobian_file", type=click.Path(dir_okay=False),
              help="Jacobian file: .json (list of rows, or object with key 'jacobian'), "
                   ".csv or .npy.")
@click.option("--probabilities", cls=VariadicOption,
              help="Joint failure probabilities P1 ... Pn (default: all equal).")
@click.option("--failures", type=int, default=1, show_default=True,
              help="Number of simultaneous joint failures k (1 <= k <= n - m).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document on stdout.")
def analyze(jacobian_file: str | None, probabilities: tuple[str, ...] | None, failures: int,
            as_json: bool) -> None:
    """Fault tolerance of a Jacobian (Section II): post-failure sigma_min for every failure
    set, the measure F of eq. (3), the worst case and the reduced manipulabilities."""
    if jacobian_file is None:
        raise UsageFailure("give --jacobian FILE")
    J = load_jacobian(jacobian_file)
    p = floats(probabilities, "--probabilities")
    result = analyze_jacobian(J, p, failures)
    doc = result.to_dict()
    if as_json:
        emit_json(doc)
        return
    _print_jacobian_analysis(doc)


def _print_jacobian_analysis(doc: dict) -> None:
    from rich.table import Table

    out = console()
    m, n = len(doc["jacobian"]), len(doc["jacobian"][0])
    sv = ", ".join(f"{s:.6g}" for s in doc["singular_values"])
    out.print(f"Jacobian {m} x {n}, rank {doc['rank']}; singular values: {sv}")
    norms = ", ".join(f"{x:.6g}" for x in doc["null_space_row_norms"])
    out.print(f"null-space row norms (joints 1..{n}): {norms}")
    table = Table(title=f"{doc['failures_k']} simultaneous failure(s)")
    table.add_column("failed joints")
    table.add_column("weight", justify="right")
    table.add_column("sigma_min", justify="right")
    table.add_column("relative manipulability", justify="right")
    for f in doc["failures"]:
        rel = f["relative_manipulability"]
        table.add_row(
            ", ".join(map(str, f["joints"])), f"{f['weight']:.4f}", f"{f['sigma_min']:.6g}",
            "n/a" if rel is None else f"{rel:.6g}",
        )
    out.print(table)
    out.print(f"fault tolerance F = {doc['fault_tolerance']:.6g}")
    out.print(f"worst case        = {doc['worst_case']:.6g}")
