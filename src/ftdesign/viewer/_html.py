"""The pieces of the Jupyter HTML of records: style, number format, tables, histograms.

Plain HTML and SVG made with numpy (no matplotlib, no script), so that a saved notebook and
any HTML export keep them. :mod:`ftdesign.viewer.notebook` and
:mod:`ftdesign.viewer._notebook_results` build the records' HTML from these.
"""

from __future__ import annotations

import html

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["CSS", "histogram_svg", "num", "table"]

#: The style every record's HTML starts with (scoped to ``div.ftd``).
CSS = ("<style>.ftd{font-family:system-ui,sans-serif;font-size:13px}"
       ".ftd table{border-collapse:collapse;margin:4px 16px 8px 0}"
       ".ftd td,.ftd th{border:1px solid #ccd;padding:2px 7px;text-align:right}"
       ".ftd th{background:#eef0f4}.ftd caption{text-align:left;font-weight:600}"
       ".ftd .row{display:flex;flex-wrap:wrap;align-items:flex-start}"
       ".ftd tr.pick td{background:#fff6d5}</style>")


def num(x: float, digits: int = 4) -> str:
    """``x`` with ``digits`` significant digits; a dash for NaN or an infinity.

    Examples
    --------
    >>> num(2 / 3), num(float("nan")), num(-1e-17)
    ('0.6667', '&ndash;', '0')
    """
    x = float(x)
    if not np.isfinite(x):
        return "&ndash;"
    if abs(x) < 1e-12:  # rounding residue of an exact zero
        x = 0.0
    return f"{x + 0.0:.{digits}g}"


def table(caption: str, header: list[str], rows: list[list[str]], *,
          picked: int | None = None) -> str:
    """An HTML table (cells are inserted as given: escape text yourself); row ``picked``
    (0-based) is highlighted.

    Examples
    --------
    >>> table("t", ["a"], [["1"], ["2"]], picked=1).count('<tr class="pick">')
    1
    """
    head = "".join(f"<th>{h}</th>" for h in header)
    body = "".join(("<tr class=\"pick\">" if i == picked else "<tr>")
                   + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for i, r in enumerate(rows))
    return f"<table><caption>{caption}</caption><tr>{head}</tr>{body}</table>"


def histogram_svg(values: ArrayLike, *, label: str, bins: int = 24, width: int = 320,
                  height: int = 180, bars: list[str] | None = None) -> str:
    """A histogram of ``values`` (or, with ``bars``, one bar per value) as inline SVG.

    Parameters
    ----------
    values : array_like, shape (N,)
        NaN entries are left out.
    label : str
        Axis label of the values.
    bins : int
    width, height : int
        Pixels.
    bars : list of str, optional
        Draw one labelled bar per value instead of a histogram.

    Returns
    -------
    str
        An ``<svg>`` element.

    Examples
    --------
    >>> histogram_svg([0.1, 0.2, 0.2, 0.4], label="F").startswith("<svg")
    True
    """
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)] if bars is None else np.nan_to_num(v)
    left, bottom, top = 44, 34, 10
    w, h = width - left - 10, height - bottom - top
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}" role="img" aria-label="{html.escape(label)}">',
             f'<rect width="{width}" height="{height}" fill="white"/>']
    if bars is not None:
        heights, labels = v, bars
        edges = None
    else:
        if v.size == 0:
            return parts[0] + parts[1] + (f'<text x="{width / 2}" y="{height / 2}" '
                                          'text-anchor="middle">no finite values</text></svg>')
        lo, hi = float(v.min()), float(v.max())
        if hi <= lo:
            lo, hi = lo - 0.5 * max(abs(lo), 1e-3), hi + 0.5 * max(abs(hi), 1e-3)
        heights, edges = np.histogram(v, bins=bins, range=(lo, hi))
        labels = None
    peak = float(np.max(heights)) if len(heights) and np.max(heights) > 0 else 1.0
    count = len(heights)
    bw = w / max(count, 1)
    for k, c in enumerate(heights):
        bh = h * float(c) / peak
        parts.append(f'<rect x="{left + k * bw + 0.5:.1f}" y="{top + h - bh:.1f}" '
                     f'width="{max(bw - 1, 0.5):.1f}" height="{bh:.1f}" fill="#4c72b0"/>')
        if labels is not None:
            parts.append(f'<text x="{left + (k + 0.5) * bw:.1f}" y="{top + h + 13}" '
                         f'font-size="10" text-anchor="middle">{html.escape(labels[k])}</text>')
    parts.append(f'<line x1="{left}" y1="{top + h}" x2="{left + w}" y2="{top + h}" '
                 f'stroke="black"/><line x1="{left}" y1="{top}" x2="{left}" y2="{top + h}" '
                 f'stroke="black"/>')
    if edges is not None:
        for x, anchor in ((edges[0], "start"), (edges[-1], "end")):
            px = left if anchor == "start" else left + w
            parts.append(f'<text x="{px}" y="{top + h + 13}" font-size="10" '
                         f'text-anchor="{anchor}">{num(x, 3)}</text>')
    parts.append(f'<text x="{left - 4}" y="{top + 8}" font-size="10" text-anchor="end">'
                 f'{num(peak, 3)}</text>')
    ylab = "value" if bars is not None else "count"
    parts.append(f'<text x="{left + w / 2}" y="{height - 4}" font-size="11" '
                 f'text-anchor="middle">{html.escape(label)}</text>')
    parts.append(f'<text x="12" y="{top + h / 2}" font-size="11" text-anchor="middle" '
                 f'transform="rotate(-90 12 {top + h / 2})">{ylab}</text></svg>')
    return "".join(parts)
