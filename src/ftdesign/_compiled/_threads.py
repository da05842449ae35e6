"""When a compiled kernel may run on numba's threads (``parallel=True`` kernels).

Two hazards decide it, besides the batch size:

- *Forks.* With the GNU OpenMP threading layer, a process forked after its parent ran a
  parallel region terminates when it starts one itself ("fork() called from a process
  already using GNU OpenMP"). The local worker pools of ftdesign fork. So the threads run
  only in a process that is not a multiprocessing worker (such a worker is one of several
  already, and more threads would only oversubscribe the cores) and, for a process created
  by a bare ``os.fork``, only when this module did not start them before the fork.
- *Concurrent calls.* The ``workqueue`` layer (numba's fallback when neither OpenMP nor TBB
  is installed) aborts when two Python threads enter parallel regions at once. One lock
  is held while a kernel of ftdesign runs on threads; a second caller meanwhile runs the
  serial kernel instead of waiting.

With one numba thread (``NUMBA_NUM_THREADS=1``, or ``numba.set_num_threads(1)`` in the
calling thread) the serial kernel runs. The serial and the parallel kernel of a pair run the
same per-item arithmetic, so the choice never changes a value.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import threading
from collections.abc import Iterator

__all__ = ["PARALLEL_MIN_BATCH", "kernel_threads"]

#: Smallest batch (configurations) run on several threads: starting them costs tens of
#: microseconds, about the time of this many configurations on one core.
PARALLEL_MIN_BATCH = 4096

_LOCK = threading.Lock()
_THREADS_PID: list[int] = []  # the process that started the threads (at most one entry)


def _threads_allowed() -> bool:
    if multiprocessing.parent_process() is not None:
        return False
    return not _THREADS_PID or _THREADS_PID[0] == os.getpid()


def _one_thread() -> bool:
    """Whether numba may use one thread only (``NUMBA_NUM_THREADS=1`` or
    ``numba.set_num_threads(1)``): then the serial kernel runs, as if threads were refused."""
    import numba  # only here: the callers are compiled kernels, which import it anyway

    return numba.config.NUMBA_NUM_THREADS < 2 or numba.get_num_threads() < 2


@contextlib.contextmanager
def kernel_threads(batch: int) -> Iterator[bool]:
    """Whether the kernel of this call may run in parallel; held for the block.

    Parameters
    ----------
    batch : int
        Number of items (configurations) of the call.

    Yields
    ------
    bool
        True: run the ``parallel=True`` kernel (the lock is held until the block ends);
        False: run the serial one.

    Examples
    --------
    >>> with kernel_threads(1) as parallel:
    ...     parallel
    False
    """
    if batch < PARALLEL_MIN_BATCH or not _threads_allowed() or not _LOCK.acquire(False):
        yield False
        return
    if _one_thread():
        _LOCK.release()
        yield False
        return
    try:
        if not _THREADS_PID:
            _THREADS_PID.append(os.getpid())
        yield True
    finally:
        _LOCK.release()
