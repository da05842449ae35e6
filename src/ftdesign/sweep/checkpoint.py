"""Checkpoints of a sweep: completed chunks on disk, each one checked before it is trusted.

A checkpoint folder holds ``manifest.json`` and one ``chunk-NNNNN.npz`` per completed chunk.

- The manifest records the checkpoint format, the sweep's parameters and their digest
  (:func:`parameters_digest`, SHA-256 of the canonical JSON of the parameters).
- Each chunk holds, besides the per-design arrays of :data:`~ftdesign.sweep.result.FIELDS`,
  what it covers and what made it: ``meta_chunk_index``, ``meta_design_indices`` (the grid
  indices of its designs, in order), ``meta_digest`` (the digest of the parameters) and
  ``meta_format``.
- Every file is written through :class:`ftdesign.outputs.atomic_path`: to a temporary file,
  flushed and fsynced, then renamed into place. A killed sweep leaves only complete chunks,
  never an empty or half-written one.

On resume (:meth:`Checkpoint.open`) the manifest and every chunk on disk are checked: the
format, the digest, the chunk index, the design indices and the shape of every array. A
chunk that was copied over another one, that belongs to other parameters (even with the
manifest deleted), that is truncated or empty, or a manifest of the wrong shape, is
refused with :class:`CheckpointError`: one line naming the file and the fix (``--restart``,
or deleting the folder). Nothing is silently recomputed or mixed, so a resumed sweep equals
an uninterrupted one exactly, or stops. :meth:`Checkpoint.clear` is the ``--restart``.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import CheckpointError
from ..outputs import atomic_path, to_jsonable, write_json_atomic
from .result import FIELDS

__all__ = ["Checkpoint", "CheckpointError", "FORMAT", "parameters_digest", "check_chunk"]

#: Format tag of the manifest and of every chunk.
FORMAT = "ftdesign-sweep-checkpoint/2"

#: What the user can do about a checkpoint that cannot be trusted.
FIX = "rerun with --restart (or delete the folder)"

_CHUNK_NAME = re.compile(r"chunk-(\d+)\.npz")


def parameters_digest(parameters: dict[str, Any]) -> str:
    """SHA-256 (hex) of the canonical JSON of a sweep's parameters.

    Examples
    --------
    >>> parameters_digest({"b": 1, "a": 0.5}) == parameters_digest({"a": 0.5, "b": 1})
    True
    >>> len(parameters_digest({}))
    64
    """
    text = json.dumps(to_jsonable(parameters), sort_keys=True, separators=(",", ":"),
                      allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def check_chunk(arrays: dict[str, NDArray[np.float64]], start: int, stop: int, n: int,
                cases: int, where: str) -> dict[str, NDArray[np.float64]]:
    """Check that a chunk's arrays are those of designs ``start..stop-1``; return them.

    Every array of :data:`FIELDS` must be present, of float dtype, with ``stop - start``
    rows and the trailing shape given by ``n`` joints and ``cases`` cases.

    Raises
    ------
    ValueError
        Naming ``where`` and the first array that does not fit.
    """
    sizes = {"n": n, "c": cases}
    for key, trailing in FIELDS.items():
        if key not in arrays:
            raise ValueError(f"{where}: has no array {key!r}")
        a = np.asarray(arrays[key])
        want = (stop - start, *(sizes.get(t, t) for t in trailing))
        if a.shape != want or a.dtype.kind != "f":
            raise ValueError(f"{where}: array {key!r} has shape {a.shape} ({a.dtype}), "
                             f"expected {want} (float)")
    return arrays


class Checkpoint:
    """A folder of completed chunks of one sweep.

    Examples
    --------
    >>> import tempfile
    >>> from ftdesign.sweep.engine import SweepSpec, chunk_ranges, evaluate_chunk
    >>> spec = SweepSpec(step=0.5, points=10, manifold_samples=8, backend="numpy")
    >>> ranges = chunk_ranges(6, spec.chunk_size)
    >>> cp = Checkpoint(tempfile.mkdtemp())
    >>> cp.open(spec.parameters(), ranges, n=3, cases=4)
    {}
    >>> _ = cp.save(0, 0, 6, evaluate_chunk(spec, 0, 6))
    >>> list(cp.open(spec.parameters(), ranges, n=3, cases=4))
    [0]
    """

    def __init__(self, folder: str | os.PathLike[str]):
        if str(folder) == "":
            raise ValueError("checkpoint folder must not be empty")
        self.folder = Path(folder)
        if self.folder.exists() and not self.folder.is_dir():
            raise ValueError(f"checkpoint {self.folder} exists and is not a folder")
        self.digest: str | None = None

    @property
    def manifest(self) -> Path:
        return self.folder / "manifest.json"

    def chunk_path(self, index: int) -> Path:
        return self.folder / f"chunk-{index:05d}.npz"

    def _read_manifest(self) -> dict[str, Any] | None:
        if not self.manifest.exists():
            return None
        try:
            doc = json.loads(self.manifest.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            why = exc.strerror if isinstance(exc, OSError) else "not valid JSON"
            raise CheckpointError(f"checkpoint {self.manifest}: {why}; {FIX}") from None
        ok = (isinstance(doc, dict) and doc.get("format") == FORMAT
              and isinstance(doc.get("digest"), str) and isinstance(doc.get("parameters"), dict))
        if not ok:
            raise CheckpointError(f"checkpoint {self.manifest} is damaged or was written by "
                                  f"another ftdesign version; {FIX}")
        return doc

    def open(self, parameters: dict[str, Any], ranges: Sequence[tuple[int, int]], n: int,
             cases: int) -> dict[int, dict[str, NDArray[np.float64]]]:
        """Create the folder, or check it and load its chunks; returns them by index.

        Parameters
        ----------
        parameters : dict
            The sweep's parameters (:meth:`~ftdesign.sweep.engine.SweepSpec.parameters`).
        ranges : sequence of (start, stop)
            The design range of each chunk of this sweep.
        n, cases : int
            Joints and failure cases: the trailing shapes of the arrays.

        Raises
        ------
        CheckpointError
            If the manifest or any chunk on disk does not belong to this sweep or is
            damaged; the message names the file and the fix.
        """
        want = to_jsonable(parameters)
        digest = parameters_digest(want)
        self.folder.mkdir(parents=True, exist_ok=True)
        have = self._read_manifest()
        if have is not None and have["digest"] != digest:
            old = have["parameters"]
            diff = sorted(k for k in set(old) | set(want) if old.get(k) != want.get(k))
            shown = ", ".join(diff[:4]) + (", ..." if len(diff) > 4 else "") or "digest"
            raise CheckpointError(f"checkpoint {self.folder} holds a different sweep "
                                  f"(parameters differ: {shown}); use another folder or "
                                  f"--restart")
        self.digest = digest
        done: dict[int, dict[str, NDArray[np.float64]]] = {}
        for index, path in self._chunk_files():
            if index >= len(ranges):
                raise CheckpointError(f"checkpoint {path}: chunk {index} is beyond the "
                                      f"{len(ranges)} chunks of this sweep; {FIX}")
            done[index] = self.load(index, *ranges[index], n=n, cases=cases)
        if have is None:
            write_json_atomic(self.manifest, {"format": FORMAT, "digest": digest,
                                              "chunks": len(ranges), "parameters": want})
        return done

    def _chunk_files(self) -> list[tuple[int, Path]]:
        out = []
        for p in self.folder.glob("chunk-*.npz"):
            m = _CHUNK_NAME.fullmatch(p.name)
            if m is None:
                raise CheckpointError(f"checkpoint {p}: not a chunk name of ftdesign; {FIX}")
            out.append((int(m.group(1)), p))
        return sorted(out)

    def save(self, index: int, start: int, stop: int,
             arrays: dict[str, NDArray[np.float64]]) -> Path:
        """Write chunk ``index`` (designs ``start..stop-1``) atomically, with what it covers."""
        if self.digest is None:
            raise RuntimeError("open the checkpoint before saving chunks")
        target = self.chunk_path(index)
        meta = {"meta_format": np.array(FORMAT), "meta_digest": np.array(self.digest),
                "meta_chunk_index": np.array(index, dtype=np.int64),
                "meta_design_indices": np.arange(start, stop, dtype=np.int64)}
        with atomic_path(target) as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, **{k: arrays[k] for k in FIELDS}, **meta)
                fh.flush()
        return target

    def load(self, index: int, start: int, stop: int, n: int,
             cases: int) -> dict[str, NDArray[np.float64]]:
        """Chunk ``index``, checked to hold designs ``start..stop-1`` of this sweep.

        Raises
        ------
        CheckpointError
            If the file is unreadable, belongs to another sweep or another chunk, or its
            arrays do not have the shapes of this chunk.
        """
        if self.digest is None:
            raise RuntimeError("open the checkpoint before loading chunks")
        path = self.chunk_path(index)
        try:
            with np.load(path, allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
        except Exception as exc:  # zip, pickle, EOF and OS errors alike: the file is damaged
            why = exc.strerror if isinstance(exc, OSError) and exc.strerror else (
                str(exc) or type(exc).__name__)
            raise CheckpointError(f"checkpoint {path} is unreadable ({why}); {FIX}") from None
        meta = ("meta_format", "meta_digest", "meta_chunk_index", "meta_design_indices")
        if any(k not in arrays for k in meta) or str(arrays["meta_format"]) != FORMAT:
            raise CheckpointError(f"checkpoint {path} does not say what it covers (damaged "
                                  f"or from another ftdesign version); {FIX}")
        if str(arrays["meta_digest"]) != self.digest:
            raise CheckpointError(f"checkpoint {path} belongs to a sweep with other "
                                  f"parameters; {FIX}")
        got = int(arrays["meta_chunk_index"])
        if got != index:
            raise CheckpointError(f"checkpoint {path} holds chunk {got}, not chunk {index}; "
                                  f"{FIX}")
        if not np.array_equal(arrays["meta_design_indices"], np.arange(start, stop)):
            raise CheckpointError(f"checkpoint {path} holds other designs than "
                                  f"{start}..{stop - 1}; {FIX}")
        try:
            check_chunk(arrays, start, stop, n, cases, f"checkpoint {path}")
        except ValueError as exc:
            raise CheckpointError(f"{exc}; {FIX}") from None
        return {k: arrays[k] for k in FIELDS}

    def completed(self) -> list[int]:
        """Indices of the chunk files on disk (not checked; :meth:`open` checks them)."""
        return [i for i, _ in self._chunk_files()]

    def clear(self) -> None:
        """Remove this checkpoint's files (manifest, chunks, temporary files): a restart.

        Other files in the folder are left alone.
        """
        if not self.folder.is_dir():
            return
        for p in self.folder.iterdir():
            name = p.name
            ours = (name == "manifest.json" or _CHUNK_NAME.fullmatch(name) is not None
                    or (name.startswith((".manifest.json.", ".chunk-")) and ".tmp" in name))
            if ours and (p.is_file() or p.is_symlink()):
                p.unlink()
