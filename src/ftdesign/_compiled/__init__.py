"""Compiled kernels (numba, the ``fast`` extra) and the choice of backend.

numba is optional. Nothing here imports it at import time: :func:`resolve_backend` only
looks it up, and the kernels in :mod:`ftdesign._compiled.postfailure` are imported when a
computation runs on the ``numba`` backend. Without numba, ``"auto"`` selects the numpy
route of :mod:`ftdesign.measures`, which is the reference: both give the same values to
``1e-10`` relative (``tests/_compiled/test_postfailure.py`` checks it).

Backends
--------
``"auto"``
    numba when it is installed and the stack holds at least :data:`AUTO_MIN_BATCH`
    Jacobians (below that, compiling or loading the kernels costs more than it saves),
    numpy otherwise.
``"numba"``
    The compiled kernels; an ``ImportError`` naming the ``fast`` extra when numba is not
    installed.
``"numpy"``
    The batched numpy route.

Functions that take a ``backend`` argument use it; ``"auto"`` (their default) may be
overridden for a block of code with :func:`use_backend`, which also selects the route of
calls that have no ``backend`` argument (the batched kinematics of URDF chains and the
screw-form kinematics of the spatial failure-tolerant workspace). Large batches of
kinematics run on numba's threads where that is safe (:mod:`._threads`).

Examples
--------
>>> resolve_backend("numpy")
'numpy'
>>> resolve_backend("auto", batch=1)
'numpy'
>>> with use_backend("numpy"):
...     resolve_backend("auto", batch=10**6)
'numpy'
"""

from __future__ import annotations

import contextlib
import contextvars
import importlib.util
from collections.abc import Iterator
from typing import Any

__all__ = ["BACKENDS", "AUTO_MIN_BATCH", "numba_available", "resolve_backend", "check_backend",
           "use_backend", "load_kernels", "load_postfailure"]

_DEFAULT: contextvars.ContextVar[str] = contextvars.ContextVar("ftdesign_backend",
                                                               default="auto")

#: Backend names accepted by :func:`resolve_backend`.
BACKENDS = ("auto", "numba", "numpy")

#: Smallest stack of Jacobians for which ``"auto"`` uses the compiled kernels.
AUTO_MIN_BATCH = 256


def numba_available() -> bool:
    """Whether numba can be imported (looked up, not imported)."""
    return importlib.util.find_spec("numba") is not None


def check_backend(backend: str, name: str = "backend") -> str:
    """Validate a backend name (one of :data:`BACKENDS`) and return it.

    Raises
    ------
    ValueError
        For any other value.
    """
    if backend not in BACKENDS:
        raise ValueError(f"{name} must be one of {', '.join(BACKENDS)}, got {backend!r}")
    return backend


def resolve_backend(backend: str = "auto", batch: int | None = None) -> str:
    """The backend that runs: ``"numba"`` or ``"numpy"``.

    Parameters
    ----------
    backend : {"auto", "numba", "numpy"}
    batch : int, optional
        Number of Jacobians in the stack; ``"auto"`` keeps small stacks on numpy.

    Raises
    ------
    ValueError
        For an unknown backend name.
    ImportError
        For ``"numba"`` when numba is not installed (the message names the ``fast`` extra).
    """
    check_backend(backend)
    if backend == "auto":
        backend = _DEFAULT.get()
    if backend == "numpy":
        return "numpy"
    if backend == "numba":  # asked for by name: it must import (the kernels will next)
        try:
            if not numba_available():
                raise ModuleNotFoundError("No module named 'numba'", name="numba")
            import numba  # noqa: F401  (the statement, so that a broken install fails here)
        except ImportError as exc:
            raise ImportError(f"backend 'numba' needs numba: pip install 'ftdesign[fast]' "
                              f"({exc})") from exc
        return "numba"
    if batch is not None and batch < AUTO_MIN_BATCH:
        return "numpy"
    return "numba" if numba_available() else "numpy"


@contextlib.contextmanager
def use_backend(backend: str) -> Iterator[str]:
    """Within the block, ``"auto"`` means ``backend`` (checked, and for ``"numba"``
    resolved, on entry). Per thread and per asyncio task (a context variable).

    Yields
    ------
    str
        The backend.
    """
    check_backend(backend)
    if backend == "numba":
        resolve_backend("numba")
    token = _DEFAULT.set(backend)
    try:
        yield backend
    finally:
        _DEFAULT.reset(token)


def load_postfailure() -> Any:
    """The compiled post-failure module (imports numba; see :func:`resolve_backend`)."""
    return load_kernels("postfailure")


def load_kernels(name: str) -> Any:
    """The kernel module ``ftdesign._compiled.<name>``, imported now (it imports numba).

    Raises
    ------
    ImportError
        Naming the ``fast`` extra when numba cannot be imported.
    """
    try:
        return importlib.import_module(f"{__name__}.{name}")
    except ImportError as exc:
        if getattr(exc, "name", None) != "numba" and "numba" not in str(exc):
            raise
        raise ImportError(f"backend 'numba' needs numba: pip install 'ftdesign[fast]' "
                          f"({exc})") from exc
