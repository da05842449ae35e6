"""Where chunks of work run: this process, local worker processes, or a dask cluster.

Every parallel computation of ftdesign (the sweep, the analysis of many configurations,
the spatial failure-tolerant workspace, the family study, the report) accepts any
:class:`concurrent.futures.Executor`; :func:`make_executor` builds the ones the CLI offers
(``--workers``, ``--scheduler``). Nothing here schedules work itself. This is the one
module of ftdesign that imports dask (``distributed``), lazily, when a scheduler is given.

Local worker processes never outlive the process that started them, whatever ends it
(SIGKILL included): each worker asks the kernel for SIGKILL when its parent dies
(``prctl(PR_SET_PDEATHSIG)`` on Linux) and, everywhere, watches its parent process id
from a thread every :data:`PARENT_POLL` seconds, exiting at once when it changes. Workers
restore the default SIGTERM action, so the CLI's SIGTERM handling (:mod:`ftdesign.cli.main`)
stays in the parent.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor

__all__ = ["make_executor", "default_workers", "SCHEDULER_TIMEOUT", "PARENT_POLL"]

#: Seconds to wait for a dask scheduler to answer before giving up.
SCHEDULER_TIMEOUT = 3

#: Seconds between two checks of a worker that its parent is still alive.
PARENT_POLL = 0.25

_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - exists, owned by someone else
        return True
    return True


def _exit_with_parent(owner: int, kernel_signal: bool) -> None:
    """Initializer of every local worker: exit when its parent dies (see module docstring).

    ``owner`` is the pid of the process that made the pool. It is the worker's parent, or,
    with the ``forkserver`` start method, the parent of the fork server, which ends with it;
    either way the worker watches its own parent. ``kernel_signal`` is false when the pool
    was created outside the main thread: Linux sends the parent-death signal when the
    creating *thread* ends, which there may be long before the process.
    """
    parent = os.getppid()
    if parent != owner and not _alive(owner):  # the owner died before this worker started
        os._exit(1)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if kernel_signal and sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError, TypeError):
            libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    if os.getppid() != parent:  # the parent died before the request above took effect
        os._exit(1)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os._exit(1)

    threading.Thread(target=watch, name="ftdesign-parent-watch", daemon=True).start()


def default_workers() -> int:
    """Number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


@contextlib.contextmanager
def make_executor(workers: int | None = None,
                  scheduler: str | None = None) -> Iterator[Executor | None]:
    """An executor for the chunked computations of ftdesign, closed on exit.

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
    in_main = threading.current_thread() is threading.main_thread()
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_exit_with_parent,
                               initargs=(os.getpid(), in_main))
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
