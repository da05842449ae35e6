"""Workspace analyses of many configurations: in chunks, in parallel, in bounded memory.

:func:`analyze_configurations` holds every per-configuration array of its result at once. For
millions of configurations :func:`analyze_in_chunks` evaluates consecutive chunks instead
(each an ordinary :class:`~ftdesign.analysis.WorkspaceAnalysis`), in this process or on an
executor: local processes or a dask.distributed cluster
(:func:`ftdesign.executor.make_executor`, as the sweep uses). The values do not
depend on the chunking or on where a chunk runs: every configuration is computed on its
own, and the backend is resolved once for the whole run (a chunk never falls back to
another route because it is small).

What is kept across chunks is small: :class:`SummaryAccumulator` holds, per
configuration, ``F``, the worst case, the singular values (the bound is ``sigma_1`` times a
constant) and the post-failure ``sigma_min`` of every failure set (``8 (s + m + 2)`` bytes;
the summary's percentiles and tolerant fractions need them), plus the rows of the best
candidates. The per-configuration results go out as they
come: :class:`ColumnWriter` streams them to a columnar ``.npz`` file, and
:func:`write_json_document` writes a JSON document whose ``samples`` list is streamed.

Examples
--------
>>> from ftdesign.interop.dh import dh_chain
>>> from ftdesign.kinematics import DHLink, DHRobot
>>> chain = dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3))
>>> q = np.random.default_rng(0).uniform(-3, 3, (10, 3))
>>> acc = SummaryAccumulator(top=2)
>>> for start, a in analyze_in_chunks(chain, q, task="planar", chunk=4):
...     acc.add(start, a)
>>> acc.summary_dict()["samples"], len(acc.summary_dict()["best"])
(10, 2)
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import tempfile
import zipfile
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.lib import format as npy_format
from numpy.typing import ArrayLike, NDArray

from .._compiled import resolve_backend
from ..checks import check_count
from ..kinematics.chain import KinematicChain
from ..kinematics.task import TaskSpace, task_space
from ..limits import MAX_CONFIGURATIONS
from ..measures import concatenate_rows, take_rows
from ..outputs import atomic_path, to_jsonable
from ..progress import ProgressCallback, no_progress
from .request import AnalysisRequest, check_analysis_request
from .workspace import WorkspaceAnalysis, measure_checked, summarize

__all__ = [
    "DEFAULT_CHUNK",
    "COLUMNS_SCHEMA",
    "SampledConfigurations",
    "analyze_in_chunks",
    "analyze_request",
    "concatenate",
    "SummaryAccumulator",
    "ColumnWriter",
    "write_json_document",
]

#: Configurations per chunk: about 20 MB of work arrays each (7 joints, 6 task rows).
DEFAULT_CHUNK = 16_384

#: Identifier stored in every columnar file (key ``schema``).
COLUMNS_SCHEMA = "ftdesign/analyze-columns/1"


class SampledConfigurations:
    """The configurations of :func:`~ftdesign.analysis.sample_configurations`, drawn chunk
    by chunk: the same values, without holding all of them.

    Parameters
    ----------
    chain : KinematicChain
    count : int
    seed : int
        As for :func:`~ftdesign.analysis.sample_configurations`.

    Examples
    --------
    >>> from ftdesign.analysis import sample_configurations
    >>> from ftdesign.interop.dh import dh_chain
    >>> from ftdesign.kinematics import DHLink, DHRobot
    >>> chain = dh_chain(DHRobot((DHLink(1.0, 0.0, 0.0),) * 3))
    >>> s = SampledConfigurations(chain, 5, seed=1)
    >>> rows = np.concatenate([s.take(2), s.take(5)])
    >>> bool(np.array_equal(rows, sample_configurations(chain, 5, 1)))
    True
    """

    def __init__(self, chain: KinematicChain, count: int, seed: int = 0):
        from .workspace import sample_configurations, sampling_limits

        sample_configurations(chain, 1, seed)  # the same checks of count-independent input
        self.count = check_count(count, "samples", maximum=MAX_CONFIGURATIONS)
        self.n = chain.n
        self._lo, self._hi = sampling_limits(chain)
        self._rng = np.random.default_rng(seed)
        self._next = 0

    def __len__(self) -> int:
        return self.count

    def take(self, stop: int) -> NDArray[np.float64]:
        """The rows from the last one taken up to ``stop`` (exclusive)."""
        stop = min(int(stop), self.count)
        rows = self._lo + (self._hi - self._lo) * self._rng.random((stop - self._next, self.n))
        self._next = stop
        return rows


def _chunk(chain: KinematicChain, q: NDArray[np.float64], task: TaskSpace,
           probabilities: NDArray[np.float64], failures: int,
           backend: str) -> WorkspaceAnalysis:
    """One chunk of a checked request on the resolved ``backend`` (in a worker, too)."""
    return measure_checked(chain, q, task, probabilities, failures, backend=backend)


def analyze_in_chunks(
    chain: KinematicChain, configurations: ArrayLike, *, task: TaskSpace | str = "full",
    probabilities: ArrayLike | None = None, failures: int = 1,
    chunk: int = DEFAULT_CHUNK, workers: int | None = None, scheduler: str | None = None,
    backend: str = "auto", progress: ProgressCallback | None = None,
) -> Iterator[tuple[int, WorkspaceAnalysis]]:
    """:func:`~ftdesign.analysis.analyze_configurations` of consecutive chunks, in order.

    The inputs are checked once, now (:func:`~ftdesign.analysis.request.
    check_analysis_request`), and the chunks are run by :func:`analyze_request`.

    Parameters
    ----------
    chain : KinematicChain
        Must pickle when chunks run in other processes (URDF, DH and MJCF chains do).
    configurations : array_like, shape (N, n), or SampledConfigurations
        The configurations, or a sampler that draws them chunk by chunk.
    task, probabilities, failures
        As for :func:`~ftdesign.analysis.analyze_configurations`.
    chunk, workers, scheduler, backend, progress
        As for :func:`analyze_request`.

    Returns
    -------
    iterator of (int, WorkspaceAnalysis)
        As for :func:`analyze_request`.
    """
    from ..arm import arm_from_chain

    task = task if isinstance(task, TaskSpace) else task_space(task)
    arm = arm_from_chain(chain, task=task, probabilities=probabilities)
    request = check_analysis_request(arm, configurations, failures=failures)
    return analyze_request(request, chunk=chunk, workers=workers, scheduler=scheduler,
                           backend=backend, progress=progress)


def analyze_request(
    request: AnalysisRequest, *, chunk: int = DEFAULT_CHUNK, workers: int | None = None,
    scheduler: str | None = None, backend: str = "auto",
    progress: ProgressCallback | None = None,
) -> Iterator[tuple[int, WorkspaceAnalysis]]:
    """The analysis of a checked request, chunk by chunk, in order; nothing is checked again.

    Parameters
    ----------
    request : AnalysisRequest
        From :func:`~ftdesign.analysis.request.check_analysis_request`. Its chain must
        pickle when chunks run in other processes (URDF, DH and MJCF chains do).
    chunk : int
        Configurations per chunk.
    workers : int or None
        Local worker processes; ``None`` (default) or ``1`` runs the chunks in this process.
    scheduler : str, optional
        Address of a dask.distributed scheduler (instead of ``workers``); needs the
        ``dask`` extra.
    backend : {"auto", "numba", "numpy"}
        Resolved once for all ``N`` configurations (:func:`ftdesign._compiled.resolve_backend`).
    progress : callable, optional
        ``progress(done, total)`` after each chunk.

    Yields
    ------
    start : int
        Index of the chunk's first configuration.
    analysis : WorkspaceAnalysis
        Of ``configurations[start:start + chunk]``.

    Notes
    -----
    At most two chunks per worker are in flight, so memory stays bounded whatever ``N``.
    """
    if isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise ValueError(f"chunk must be a positive integer, got {chunk!r}")
    resolved = resolve_backend(backend, batch=request.count)
    return _run(request, int(chunk), workers, scheduler, resolved, progress or no_progress)


def _run(request: AnalysisRequest, chunk: int, workers: int | None, scheduler: str | None,
         resolved: str, report: ProgressCallback) -> Iterator[tuple[int, WorkspaceAnalysis]]:
    from ..executor import make_executor

    chain, task, p, k = request.chain, request.task, request.probabilities, request.failures
    configurations, N = request.configurations, request.count

    def rows(start: int) -> NDArray[np.float64]:
        if request.sampled:
            return configurations.take(start + chunk)
        return configurations[start:start + chunk]

    starts = list(range(0, N, chunk))
    report(0, N)
    if workers is None and scheduler is None:
        workers = 1
    with make_executor(workers, scheduler) as pool:
        if pool is None:
            for start in starts:
                yield start, _chunk(chain, rows(start), task, p, k, resolved)
                report(min(start + chunk, N), N)
            return
        depth = 2 * max(1, int(workers or os.cpu_count() or 1))
        pending: deque = deque()
        queue = iter(starts)
        for start in queue:
            pending.append((start, pool.submit(_chunk, chain, rows(start), task, p, k,
                                               resolved)))
            if len(pending) >= depth:
                break
        while pending:
            start, future = pending.popleft()
            a = future.result()
            nxt = next(queue, None)
            if nxt is not None:
                pending.append((nxt, pool.submit(_chunk, chain, rows(nxt), task, p, k,
                                                 resolved)))
            yield start, a
            report(min(start + chunk, N), N)


def concatenate(parts: list[WorkspaceAnalysis]) -> WorkspaceAnalysis:
    """One analysis of the chunks ``parts`` (in order): what
    :func:`~ftdesign.analysis.analyze_configurations` returns for all their configurations
    (:func:`ftdesign.measures.concatenate_rows`)."""
    return concatenate_rows(parts)


def _thin(a: WorkspaceAnalysis) -> WorkspaceAnalysis:
    """``a`` without the rows the summary never reads (configurations, poses, Jacobians):
    empty ``(N, 0)`` and ``(N, 0, 0)`` arrays in their place."""
    N = len(a)
    return dataclasses.replace(
        a, configurations=np.empty((N, 0)), poses=np.empty((N, 0, 0)),
        analysis=dataclasses.replace(a.analysis, jacobian=np.empty((N, 0, 0))))


class SummaryAccumulator:
    """The summary of a chunked analysis, equal to that of the whole analysis.

    :meth:`add` each chunk (any order); :meth:`summary_dict` is
    ``summarize(analysis, threshold=threshold, top=top).to_dict()`` of the concatenated
    analysis, computed by that same code on the columns the summary reads, and
    :meth:`head_dict` the keys of ``WorkspaceAnalysis.to_dict()`` other than ``summary``
    and ``samples``.

    Parameters
    ----------
    top : int
        Number of best samples the summary lists.
    """

    def __init__(self, top: int = 5):
        self.top = max(int(top), 0)
        self._parts: list[tuple[int, WorkspaceAnalysis]] = []  # thin columns
        self._best: list[tuple[NDArray[np.intp], WorkspaceAnalysis]] = []
        self._first: WorkspaceAnalysis | None = None

    def add(self, start: int, a: WorkspaceAnalysis) -> None:
        """Take the chunk ``a`` whose first configuration has index ``start``."""
        if self._first is None:
            self._first = take_rows(a, np.arange(1))
        self._parts.append((start, _thin(a)))
        idx = a.best(self.top)  # the global best are among the chunks' best (stable order)
        self._best.append((start + idx, take_rows(a, idx)))

    @property
    def samples(self) -> int:
        """Configurations added so far."""
        return sum(len(p) for _, p in self._parts)

    def head_dict(self) -> dict[str, Any]:
        """The keys of :meth:`WorkspaceAnalysis.to_dict` besides ``summary`` and
        ``samples`` (task, probabilities, weights, failures, failure sets, optimum)."""
        if self._first is None:
            raise ValueError("no chunk was added")
        doc = self._first.to_dict()
        doc.pop("summary")
        doc.pop("samples")
        return doc

    def summary_dict(self, threshold: float | None = None) -> dict[str, Any]:
        """:meth:`WorkspaceSummary.to_dict` of the whole analysis."""
        if not self._parts:
            raise ValueError("no chunk was added")
        whole = concatenate_rows([p for _, p in sorted(self._parts, key=lambda t: t[0])])
        summary = summarize(whole, threshold=threshold, top=self.top)
        index = np.concatenate([i for i, _ in self._best])
        pool = concatenate_rows([b for _, b in self._best])
        where = {int(g): r for r, g in enumerate(index)}
        best = take_rows(pool, np.array([where[i] for i in summary.best], dtype=np.intp))
        return dataclasses.replace(summary, best_samples=best).to_dict()


class ColumnWriter:
    """A columnar ``.npz`` file of a chunked analysis, written chunk by chunk.

    Each per-configuration column goes to its own temporary ``.npy`` file as chunks
    arrive (memory: one chunk); :meth:`close` packs them with the metadata into the
    ``.npz`` (uncompressed, zip64) atomically. Read it with ``numpy.load``. Columns:
    ``configurations`` (N, n), ``poses`` (N, 4, 4), ``singular_values`` (N, m),
    ``post_failure_sigma_min`` (N, s), ``fault_tolerance``, ``worst_case``,
    ``worst_case_possible``, ``bound`` and ``efficiency`` (N,); metadata: ``schema``
    (:data:`COLUMNS_SCHEMA`), ``joint_names``, ``task_rows``, ``length_scale``,
    ``probabilities``, ``weights``, ``failures`` (k), ``failure_sets`` (s, k) with joints
    numbered from 1 as in the JSON document, and ``set_weights``. Chunks with velocity
    measures (:attr:`WorkspaceAnalysis.velocity`) add the columns ``guaranteed_speed``
    (N, s), ``fault_tolerance_velocity``, ``worst_case_velocity`` (N,) and
    ``limiting_direction`` (N, m), and the metadata ``velocity_lower`` and
    ``velocity_upper``.

    Parameters
    ----------
    path : path-like
        Target ``.npz`` file.
    count : int
        Number ``N`` of configurations that will be written.
    """

    COLUMNS = ("configurations", "poses", "singular_values", "post_failure_sigma_min",
               "fault_tolerance", "worst_case", "worst_case_possible", "bound", "efficiency")

    def __init__(self, path: str | os.PathLike[str], count: int):
        self.path = Path(path)
        self.count = int(count)
        self._tmp = tempfile.TemporaryDirectory(prefix=".ftdesign-columns-",
                                                dir=self.path.parent if self.path.parent.is_dir()
                                                else None)
        self._files: dict[str, IO[bytes]] = {}
        self._written = 0
        self._meta: dict[str, Any] | None = None
        self._names: tuple[str, ...] = self.COLUMNS

    def _open(self, name: str, tail: tuple[int, ...]) -> IO[bytes]:
        f = open(Path(self._tmp.name) / f"{name}.npy", "wb")  # noqa: SIM115 - closed in close()
        header = {"descr": npy_format.dtype_to_descr(np.dtype(np.float64)),
                  "fortran_order": False, "shape": (self.count, *tail)}
        npy_format.write_array_header_2_0(f, header)
        return f

    def add(self, start: int, a: WorkspaceAnalysis) -> None:
        """Append the chunk ``a`` (chunks must come in order, ``start`` = rows so far)."""
        if start != self._written:
            raise ValueError(f"chunks must be written in order: expected row {self._written}, "
                             f"got {start}")
        m = a.analysis
        cols = {"configurations": a.configurations, "poses": a.poses,
                "singular_values": m.singular_values,
                "post_failure_sigma_min": m.post_failure_sigma_min,
                "fault_tolerance": m.fault_tolerance, "worst_case": m.worst_case,
                "worst_case_possible": m.worst_case_possible, "bound": m.bound,
                "efficiency": m.efficiency}
        names = self.COLUMNS
        if a.velocity is not None:
            cols.update(a.velocity.sample_columns())
            names = self.COLUMNS + tuple(a.velocity.sample_columns())
        if self._meta is not None and names != self._names:
            raise ValueError("every chunk must have velocity measures, or none")
        if self._meta is None:
            self._meta = {
                "schema": np.array(COLUMNS_SCHEMA), "joint_names": np.array(a.joint_names),
                "task_rows": np.array(a.task.row_names), "length_scale": a.task.length_scale,
                "probabilities": m.probabilities, "weights": m.weights,
                "failures": np.int64(m.failures), "failure_sets": m.failure_sets + 1,
                "set_weights": m.set_weights}
            if a.velocity is not None:
                self._meta.update(velocity_lower=a.velocity.lower,
                                  velocity_upper=a.velocity.upper)
            self._names = names
        for name in self._names:
            arr = np.ascontiguousarray(cols[name], dtype=np.float64)
            if name not in self._files:
                self._files[name] = self._open(name, arr.shape[1:])
            self._files[name].write(arr.tobytes())
        self._written += len(a)

    def close(self) -> Path:
        """Pack the ``.npz`` (atomically) and remove the temporary files."""
        try:
            if self._written != self.count:
                raise ValueError(f"{self.count} configurations announced, {self._written} "
                                 f"written")
            for f in self._files.values():
                f.close()
            with atomic_path(self.path) as tmp, zipfile.ZipFile(
                    tmp, "w", zipfile.ZIP_STORED, allowZip64=True) as zf:
                for name in self._names:
                    zf.write(Path(self._tmp.name) / f"{name}.npy", f"{name}.npy")
                for name, value in (self._meta or {}).items():
                    with zf.open(f"{name}.npy", "w", force_zip64=True) as out:
                        np.lib.format.write_array(out, np.asarray(value), allow_pickle=False)
            return self.path
        finally:
            self.abort()

    def abort(self) -> None:
        """Remove the temporary files without writing the target."""
        for f in self._files.values():
            with contextlib.suppress(OSError):
                f.close()
        self._tmp.cleanup()


def _jsonable_column(values: NDArray[np.float64]) -> list:
    """``values.tolist()`` with non-finite numbers as None (as :func:`to_jsonable`)."""
    out = values.tolist()
    if np.all(np.isfinite(values)):
        return out
    return to_jsonable(out)


def _sample_lines(a: WorkspaceAnalysis) -> Iterator[str]:
    """One compact JSON text per sample: :meth:`WorkspaceAnalysis.sample_dict` of each,
    built from whole columns (one ``tolist`` per column instead of per value)."""
    N = len(a)
    if N == 0:
        return
    m = a.analysis
    columns = {"q": a.configurations, "fault_tolerance": m.fault_tolerance,
               "worst_case": m.worst_case, "worst_case_possible": m.worst_case_possible,
               "post_failure_sigma_min": m.post_failure_sigma_min, "bound": m.bound,
               "position": a.positions}
    if a.velocity is not None:
        columns.update(a.velocity.sample_columns())
    keys = list(a.sample_dict(0))  # the record's own keys, in its order
    lists = [_jsonable_column(np.asarray(columns[k])) for k in keys]
    dumps = json.JSONEncoder(allow_nan=False).encode
    for i in range(N):
        yield dumps(dict(zip(keys, (col[i] for col in lists), strict=True)))


def write_json_document(fp: IO[str], head: dict[str, Any], key: str,
                        chunks: Iterable[WorkspaceAnalysis],
                        tail: Callable[[], dict[str, Any]]) -> None:
    """Write one JSON document ``{**head, key: [samples...], **tail()}``, streaming the list.

    ``head`` and ``tail()`` are indented as :func:`ftdesign.outputs.dumps_json` does; the
    samples (:meth:`WorkspaceAnalysis.sample_dict` of every chunk, in order) are written
    one per line as they come, so memory holds one chunk. ``tail`` is called after the
    last chunk (the summary is known only then).
    """
    marker = "\u0000ftdesign-stream\u0000"
    text = json.dumps(to_jsonable({**head, key: marker}), indent=2, allow_nan=False)
    before, after = text.split(json.dumps(marker), 1)
    if not after.startswith("\n}"):
        raise ValueError(f"{key!r} must be the last key of head")
    fp.write(before)
    fp.write("[")
    first = True
    for a in chunks:
        for line in _sample_lines(a):
            fp.write("\n    " if first else ",\n    ")
            fp.write(line)
            first = False
    fp.write("\n  ]" if not first else "]")
    rest = json.dumps(to_jsonable(tail()), indent=2, allow_nan=False)
    if rest != "{}":
        fp.write(",\n" + rest[2:-2] + "\n")
    else:
        fp.write("\n")
    fp.write("}\n")
