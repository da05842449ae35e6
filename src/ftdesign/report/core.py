"""Records shared by the report sections."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from ..progress import ProgressCallback, no_progress

Mode = Literal["quick", "default", "full"]

__all__ = ["ResultRow", "FigureRef", "SectionResult", "ReportContext", "row_close", "Mode"]


@dataclass(frozen=True)
class ResultRow:
    """One published result compared with ftdesign's value.

    Attributes
    ----------
    section : str
        Paper section, e.g. ``"III.B.1"``.
    where : str
        Figure or equation in the paper, e.g. ``"Fig. 1(a)"``.
    item : str
        What is compared.
    paper : str
        The paper's value, as printed (or as corrected in the reading notes).
    computed : str
        ftdesign's value.
    tolerance : str
        The tolerance applied, e.g. ``"abs 1e-9"``.
    passed : bool
    gap : float or None
        The numeric gap between the two values, where one exists.
    """

    section: str
    where: str
    item: str
    paper: str
    computed: str
    tolerance: str
    passed: bool
    gap: float | None = None


@dataclass(frozen=True)
class FigureRef:
    """A figure written by a section: PNG and SVG files relative to the report folder."""

    name: str
    caption: str
    png: str
    svg: str


@dataclass
class SectionResult:
    """What one section contributes: explanation, result rows and figures."""

    section: str
    title: str
    text: str = ""
    rows: list[ResultRow] = field(default_factory=list)
    figures: list[FigureRef] = field(default_factory=list)
    parameters: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0


@dataclass
class ReportContext:
    """Settings and services handed to every section.

    Attributes
    ----------
    out_dir : Path
        Report folder; figures go to ``out_dir / "figures"``.
    mode : {"quick", "default", "full"}
        ``quick`` for CI, ``default`` for the README's command (under 2 minutes), ``full``
        for the paper's exact resolutions.
    seed : int
        Seed of every random choice.
    progress : callable
        ``progress(done, total)`` callback for the running section.
    """

    out_dir: Path
    mode: Mode = "default"
    seed: int = 0
    progress: ProgressCallback = no_progress

    @property
    def figure_dir(self) -> Path:
        return self.out_dir / "figures"

    def save_figure(self, fig: Any, name: str, caption: str) -> FigureRef:
        """Save a matplotlib figure as PNG and SVG and return its reference."""
        from ..io import atomic_path

        self.figure_dir.mkdir(parents=True, exist_ok=True)
        paths = {}
        for ext in ("png", "svg"):
            target = self.figure_dir / f"{name}.{ext}"
            with atomic_path(target) as tmp:
                fig.savefig(tmp, format=ext, dpi=130 if ext == "png" else None,
                            bbox_inches="tight")
            paths[ext] = str(target.relative_to(self.out_dir))
        return FigureRef(name=name, caption=caption, png=paths["png"], svg=paths["svg"])


def _fmt(value: ArrayLike, digits: int = 4) -> str:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return f"{float(arr):.{digits}g}"
    return "[" + ", ".join(f"{x:.{digits}g}" for x in arr.ravel()) + "]"


def row_close(
    section: str,
    where: str,
    item: str,
    paper: ArrayLike,
    computed: ArrayLike,
    atol: float,
    paper_text: str | None = None,
    digits: int = 4,
) -> ResultRow:
    """A row comparing two numbers or arrays to an absolute tolerance.

    The gap is the largest absolute difference; the row passes when it is at most ``atol``.
    """
    a = np.asarray(paper, dtype=float)
    b = np.asarray(computed, dtype=float)
    if a.shape != b.shape:
        return ResultRow(section, where, item, paper_text or _fmt(a, digits), _fmt(b, digits),
                         f"abs {atol:g}", False, None)
    gap = float(np.max(np.abs(a - b))) if a.size else 0.0
    return ResultRow(
        section=section,
        where=where,
        item=item,
        paper=paper_text or _fmt(a, digits),
        computed=_fmt(b, digits),
        tolerance=f"abs {atol:g}",
        passed=bool(gap <= atol),
        gap=gap,
    )


def rows_all_passed(rows: Sequence[ResultRow]) -> bool:
    """True when every row passed."""
    return all(r.passed for r in rows)
