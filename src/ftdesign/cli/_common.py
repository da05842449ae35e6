"""Shared pieces of the CLI: error handling, JSON output, progress.

Click parameter types and option parsing are in :mod:`ftdesign.cli._options`.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator, Mapping
from typing import Any

import click

from ..progress import ProgressCallback
from ..schemas import schema_id

__all__ = [
    "UsageFailure",
    "emit_json",
    "document",
    "check_plot_path",
    "check_figure_paths",
    "progress_bar",
    "console",
    "one_line",
    "ERROR_LINE_LIMIT",
    "read_json_document",
]

#: An error line, ``ftdesign: error:`` included, is at most this long (one wide terminal line).
ERROR_LINE_LIMIT = 240

#: The part of a long message kept after the ellipsis (where the fix is usually said).
_TAIL = 80

#: A path longer than this in an overlong message is shortened to its last two parts.
_LONG_PATH = 40


def _shorten_path(token: str) -> str:
    if len(token) <= _LONG_PATH or "/" not in token.strip("/"):
        return token
    parts = token.split("/")
    return ".../" + "/".join(parts[-2:])


def one_line(text: str, prefix: str = "ftdesign: error: ") -> str:
    """``prefix + text`` on one line of at most :data:`ERROR_LINE_LIMIT` characters.

    Whitespace runs become one space. An overlong message first has its long paths
    shortened to their last two parts, then keeps its start and its end.

    Examples
    --------
    >>> len(one_line("x" * 5000)) == ERROR_LINE_LIMIT
    True
    >>> one_line("/a/very/long/path/" * 4 + "f.json: not valid JSON " + "x" * 200)[:50]
    'ftdesign: error: .../path/f.json: not valid JSON x'
    """
    line = prefix + " ".join(str(text).split())
    if len(line) <= ERROR_LINE_LIMIT:
        return line
    line = " ".join(_shorten_path(t) for t in line.split(" "))
    if len(line) <= ERROR_LINE_LIMIT:
        return line
    head = ERROR_LINE_LIMIT - _TAIL - 5
    return f"{line[:head]} ... {line[-_TAIL:]}"


class UsageFailure(click.ClickException):
    """A user error: printed as one line on stderr, exit code 2."""

    exit_code = 2

    def show(self, file: Any = None) -> None:  # one line, no usage dump
        click.echo(one_line(self.format_message()), err=True)


def read_json_document(path: str, label: str | None = None) -> Any:
    """The decoded JSON document in the existing regular file ``path``.

    A file that is not JSON (or not UTF-8) is a :class:`UsageFailure`
    ``<label>: not a JSON document (<reason>)``; ``label`` defaults to the path.
    """
    import json

    from ..interop.matrix import check_input_file

    p = check_input_file(path)
    try:
        return json.loads(p.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise UsageFailure(f"{label or path}: not a JSON document ({exc})") from None


def emit_json(doc: Any) -> None:
    """Print one JSON document on stdout."""
    from ..outputs import dumps_json  # numpy: not at import (``ftdesign --help`` stays light)

    click.echo(dumps_json(doc))


def document(command: str, *parts: Mapping[str, Any]) -> dict[str, Any]:
    """The ``--json`` document of ``command``: its ``schema`` key, then the parts' keys.

    The parts are records' ``to_dict()`` output and the command's own keys (files written,
    where the input came from). A key found in several parts keeps its first value: the
    parts describe the same robot, so they agree on the keys they share (``jacobian``).

    Examples
    --------
    >>> document("jacobian", {"sigma": 1.0}, {"sigma": 2.0, "plot": "a.png"})
    {'schema': 'ftdesign/jacobian/1', 'sigma': 1.0, 'plot': 'a.png'}
    """
    doc: dict[str, Any] = {"schema": schema_id(command)}
    for part in parts:
        for key, value in part.items():
            doc.setdefault(key, value)
    return doc


def check_plot_path(path: str | None, option: str = "--plot") -> None:
    """Refuse a figure file whose extension names no format ``save_figure`` writes."""
    if path is None:
        return
    from ..plotting.save import FIGURE_FORMATS

    if not str(path).lower().endswith(tuple(f".{f}" for f in FIGURE_FORMATS)):
        raise UsageFailure(f"{option} must name a .png, .svg or .pdf file, got {path!r}")


def check_figure_paths(folder: str, stems: Any, option: str = "--plot", fmt: str = "png"
                       ) -> None:
    """Refuse, before any work, a figure folder where one of the figures ``<stem>.<fmt>``
    could not be written (a folder in its place, say), so that a refused run writes
    nothing."""
    from pathlib import Path

    from ..outputs import check_output_path

    for stem in stems:
        try:
            check_output_path(Path(folder) / f"{stem}.{fmt}", option)
        except ValueError as exc:
            raise UsageFailure(str(exc)) from None


def console() -> Any:
    """A rich console on stdout."""
    from rich.console import Console

    return Console()


@contextlib.contextmanager
def progress_bar(description: str, enabled: bool | None = None) -> Iterator[ProgressCallback]:
    """A rich progress bar on stderr, yielded as a ``progress(done, total)`` callback.

    The bar shows only when stderr is a terminal (or ``enabled`` is true).
    """
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    show = sys.stderr.isatty() if enabled is None else enabled
    if not show:
        yield lambda done, total: None
        return
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=False,
    ) as bar:
        task = bar.add_task(description, total=None)

        def update(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        yield update
