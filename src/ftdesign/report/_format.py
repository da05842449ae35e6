"""Text formatting shared by the Markdown and HTML renderers."""

from __future__ import annotations

import math
from typing import Any

CITATION = (
    'B. Xie and A. A. Maciejewski, "Kinematic Design of Optimally Fault Tolerant Robots for '
    'Different Joint Failure Probabilities", IEEE Robotics and Automation Letters 3(2), 2018.'
)
DOI = "10.1109/LRA.2018.2792691"

#: Digits shown for a gap: enough to compare it with its tolerance, never rounded to zero.
GAP_DIGITS = 3


def status_text(passed: bool) -> str:
    """``"pass"`` or ``"FAIL"``."""
    return "pass" if passed else "FAIL"


def gap_text(gap: float | None) -> str:
    """A gap in scientific notation (``"0"`` for an exact match, ``""`` for none).

    Examples
    --------
    >>> gap_text(0.0), gap_text(1.234e-13), gap_text(None), gap_text(float("nan"))
    ('0', '1.23e-13', '', 'nan')
    """
    if gap is None:
        return ""
    if not math.isfinite(gap):
        return str(gap)
    return "0" if gap == 0 else f"{gap:.{GAP_DIGITS - 1}e}"


def value_text(value: Any) -> str:
    """A parameter or environment value as short text."""
    if isinstance(value, dict):
        return ", ".join(f"{k}: {value_text(v)}" for k, v in value.items())
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(value_text(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def verdict_text(n_rows: int, n_failed: int, n_cov: int, n_uncovered: int) -> str:
    """One sentence saying whether the report reproduces the paper."""
    if n_failed == 0 and n_uncovered == 0:
        return (f"All {n_rows} results reproduced; all {n_cov} published results and "
                f"figures in scope are covered.")
    parts = []
    if n_failed:
        parts.append(f"{n_failed} of {n_rows} results do NOT match")
    if n_uncovered:
        parts.append(f"{n_uncovered} of {n_cov} published results or figures are failing "
                     f"or missing")
    return "; ".join(parts) + "."


def skipped_text(report: Any) -> str:
    """The sentence that follows the verdict when sections were skipped for a missing
    optional extra (empty when none was).

    Examples
    --------
    >>> from ftdesign.report.core import Report, SectionResult
    >>> s = SectionResult("V.B", "Families", skipped="needs `pip install ftdesign[urdf]`")
    >>> skipped_text(Report((s,), (), {}))
    ' Section V.B skipped: needs `pip install ftdesign[urdf]` (not a mismatch).'
    """
    return "".join(f" Section {s.section} skipped: {s.skipped} (not a mismatch)."
                   for s in report.skipped)
