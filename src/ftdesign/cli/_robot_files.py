"""The robot files that ``design`` and ``analyze`` write on request: MJCF and the 3-D page."""

from __future__ import annotations

from typing import Any


def design_model_files(robot: Any, mjcf: str | None, html: str | None, title: str) -> dict:
    """Write ``--mjcf`` and ``--html`` for a designed robot; the JSON keys of the files."""
    files: dict[str, str] = {}
    if mjcf:
        from ..interop.mjcf import write_mjcf

        files["mjcf"] = str(write_mjcf(robot, mjcf))
    if html:
        from ..viewer import write_html

        files["html"] = str(write_html(html, robot, title=title))
    return files


def analysis_page(path: str, chain: Any, analysis: Any, threshold: float | None) -> str:
    """Write the ``analyze --html`` page: the chain at its most fault-tolerant sampled
    configuration, with the sampled end-effector positions as a cloud coloured by ``F``
    (only the failure-tolerant ones when ``--threshold`` is given)."""
    from ..viewer import write_html

    best = int(analysis.best(1)[0])
    keep = (analysis.tolerant(threshold) if threshold is not None
            else slice(None))
    label = ("fault tolerance F, failure-tolerant samples" if threshold is not None
             else "fault tolerance F")
    return str(write_html(path, chain, analysis.configurations[best],
                          title=f"{chain.name or 'robot'} (best sampled configuration)",
                          points=analysis.positions[keep],
                          point_values=analysis.analysis.fault_tolerance[keep],
                          points_label=label))
