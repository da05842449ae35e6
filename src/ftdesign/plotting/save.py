"""The one place where ftdesign writes a figure to disk.

Every figure file (CLI ``--plot``, the reproduction report) goes through
:func:`save_figure`: the format comes from the file extension, raster formats use
:data:`FIGURE_DPI`, the bounding box is tight, and the write is atomic (a figure file is
either absent or complete).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from matplotlib.figure import Figure

from ..outputs import atomic_path

__all__ = ["FIGURE_DPI", "FIGURE_FORMATS", "figure_format", "save_figure", "save_figures"]

#: Resolution of every raster figure ftdesign writes, dots per inch.
FIGURE_DPI = 130

#: File extensions :func:`save_figure` accepts.
FIGURE_FORMATS = ("png", "svg", "pdf")


def figure_format(path: str | os.PathLike[str], name: str = "--plot") -> str:
    """The figure format named by ``path``'s extension, one of :data:`FIGURE_FORMATS`.

    Examples
    --------
    >>> figure_format("arm.PNG")
    'png'
    """
    ext = Path(path).suffix.lstrip(".").lower()
    if ext not in FIGURE_FORMATS:
        raise ValueError(f"{name} must end in .{', .'.join(FIGURE_FORMATS)}, got {str(path)!r}")
    return ext


def save_figure(fig: Figure, path: str | os.PathLike[str], name: str = "--plot") -> Path:
    """Write ``fig`` to ``path`` atomically, in the format of its extension.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path-like
        Ends in ``.png``, ``.svg`` or ``.pdf``.
    name : str
        Name of the option or argument, for error messages.

    Returns
    -------
    pathlib.Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> fig = Figure()
    >>> _ = fig.add_subplot().plot([0, 1], [0, 1])
    >>> out = save_figure(fig, pathlib.Path(tempfile.mkdtemp()) / "line.png")
    >>> out.stat().st_size > 0
    True
    """
    fmt = figure_format(path, name)
    target = Path(path)
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format=fmt, dpi=FIGURE_DPI if fmt == "png" else None,
                    bbox_inches="tight")
    return target


def save_figures(figures: Mapping[str, Figure], directory: str | os.PathLike[str],
                 *, prefix: str = "", fmt: str = "png", name: str = "--plot") -> list[Path]:
    """Write named figures into ``directory`` with :func:`save_figure`, in mapping order.

    Parameters
    ----------
    figures : mapping of str to matplotlib.figure.Figure
        File stem of each figure: ``<stem>.<fmt>``, or ``<prefix>_<stem>.<fmt>`` with a
        ``prefix``.
    directory : path-like
        Folder of the files (created when absent).
    prefix : str
        Common start of the file names.
    fmt : {"png", "svg", "pdf"}
    name : str
        Name of the option or argument, for error messages.

    Returns
    -------
    list of pathlib.Path
        The files written.

    Examples
    --------
    >>> import tempfile
    >>> figs = {"a": Figure(), "b": Figure()}
    >>> [p.name for p in save_figures(figs, tempfile.mkdtemp(), prefix="run")]
    ['run_a.png', 'run_b.png']
    """
    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    lead = f"{prefix}_" if prefix else ""
    return [save_figure(fig, folder / f"{lead}{stem}.{fmt}", name)
            for stem, fig in figures.items()]
