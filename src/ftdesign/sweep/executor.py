"""Executors that run sweep chunks: local processes, or a dask.distributed cluster.

The sweep accepts any :class:`concurrent.futures.Executor`. :func:`make_executor` builds
the two the CLI offers; nothing here schedules work itself.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor

__all__ = ["make_executor", "default_workers", "SCHEDULER_TIMEOUT"]

#: Seconds to wait for a dask scheduler to answer before giving up.
SCHEDULER_TIMEOUT = 3


def default_workers() -> int:
    """Number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


@contextlib.contextmanager
def make_executor(workers: int | None = None,
                  scheduler: str | None = None) -> Iterator[Executor | None]:
    """An executor for :func:`ftdesign.sweep.engine.run_sweep`, closed on exit.

    Parameters
    ----------
    workers : int, optional
        Local worker processes (default: all cores). ``1`` yields ``None``: chunks run in
        this process.
    scheduler : str, optional
        Address of a dask.distributed scheduler (e.g. ``tcp://host:8786``); chunks then run
        on its workers through ``Client.get_executor()``. Needs the ``dask`` extra.

    Yields
    ------
    concurrent.futures.Executor or None
    """
    if scheduler is not None and workers is not None:
        raise ValueError("give either workers or scheduler, not both")
    if scheduler is not None:
        try:
            from distributed import Client
        except ImportError as exc:
            raise ImportError(f"--scheduler needs dask.distributed (pip install "
                              f"'ftdesign[dask]'): {exc}") from None
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except OSError as exc:
            raise ValueError(f"cannot reach the dask scheduler at {scheduler!r}: {exc}") from None
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    if workers is None:
        workers = default_workers()
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be a positive integer, got {workers!r}")
    if workers == 1:
        yield None
        return
    pool = ProcessPoolExecutor(max_workers=workers)
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
