"""Progress reporting without printing.

Library functions that run long accept ``progress``: a callable ``progress(done, total)``
called with the number of finished work units and the total. The CLI turns it into a
progress bar; the library itself never prints.
"""

from __future__ import annotations

from collections.abc import Callable

ProgressCallback = Callable[[int, int], None]

__all__ = ["ProgressCallback", "no_progress"]


def no_progress(done: int, total: int) -> None:
    """A progress callback that does nothing."""
