"""Reading matrices and writing results: the file edge of ftdesign.

Readers validate what they load and raise :class:`ValueError` naming the file on bad
content, or :class:`FileNotFoundError` for a missing file. Writers are atomic: a result
file is either absent or complete, never half written.
"""

from __future__ import annotations

import csv
import json
import math
import os
import tempfile
from collections.abc import Callable
from dataclasses import asdict, is_dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "check_input_file",
    "load_matrix",
    "load_jacobian",
    "to_jsonable",
    "dumps_json",
    "write_json_atomic",
    "write_text_atomic",
    "write_bytes_atomic",
    "atomic_path",
]


def _read_json_matrix(path: Path, key: str | None) -> Any:
    try:
        doc = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    if isinstance(doc, dict):
        if key is None or key not in doc:
            keys = ", ".join(sorted(doc)) or "none"
            raise ValueError(f"{path}: expected a list of rows or an object with key "
                             f"{key!r}, got an object with keys: {keys}")
        doc = doc[key]
    return doc


def _read_csv_matrix(path: Path) -> list[list[float]]:
    rows: list[list[float]] = []
    with path.open(newline="") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            cells = [c.strip() for c in row]
            if not cells or all(c == "" for c in cells) or cells[0].startswith("#"):
                continue
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                raise ValueError(f"{path}: line {lineno} is not a row of numbers: {row}") from None
    return rows


def check_input_file(path: str | os.PathLike[str]) -> Path:
    """An existing regular file to read, as a :class:`~pathlib.Path`.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    ValueError
        If ``path`` is not a regular file (a folder, say).
    """
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"{p}: no such file")
    if not p.is_file():
        raise ValueError(f"{p}: not a regular file")
    return p


def load_matrix(path: str | os.PathLike[str], key: str | None = None) -> NDArray[np.float64]:
    """Load a 2-D numeric array from ``.json``, ``.csv`` or ``.npy``.

    Parameters
    ----------
    path : path-like
        A ``.json`` file holding a list of rows (or an object whose ``key`` holds one), a
        ``.csv`` file with one row per line (lines starting with ``#`` are skipped), or a
        ``.npy`` file (loaded with ``allow_pickle=False``).
    key : str, optional
        Key to read in a JSON object.

    Returns
    -------
    ndarray, shape (rows, cols)

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        If the file cannot be parsed, has an unknown extension, or is not a finite 2-D
        numeric array.
    """
    p = check_input_file(path)
    ext = p.suffix.lower()
    try:
        if ext == ".json":
            raw: Any = _read_json_matrix(p, key)
        elif ext == ".csv":
            raw = _read_csv_matrix(p)
        elif ext == ".npy":
            try:
                raw = np.load(p, allow_pickle=False)
            except ValueError as exc:
                raise ValueError(f"{p}: cannot load .npy without pickle ({exc})") from None
        else:
            raise ValueError(f"{p}: unknown file type {ext!r}; expected .json, .csv or .npy")
    except (UnicodeDecodeError, OSError) as exc:
        raise ValueError(f"{p}: cannot read file ({exc})") from None
    try:
        arr = np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{p}: expected a rectangular numeric matrix") from None
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"{p}: expected a non-empty 2-D matrix, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{p}: matrix must be finite, got NaN or inf")
    return arr


def load_jacobian(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Load a Jacobian (shape (m, n)) with :func:`load_matrix`, JSON key ``"jacobian"``."""
    return load_matrix(path, key="jacobian")


def to_jsonable(obj: Any) -> Any:
    """Convert numpy arrays and scalars, dataclasses, tuples and paths to JSON types.

    Non-finite floats become ``None`` (JSON has no NaN).
    """
    if is_dataclass(obj) and not isinstance(obj, type):
        return to_jsonable(asdict(obj))
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, Path):
        return str(obj)
    return obj


def dumps_json(doc: Any) -> str:
    """Serialize ``doc`` (after :func:`to_jsonable`) as indented JSON text."""
    return json.dumps(to_jsonable(doc), indent=2, allow_nan=False)


class atomic_path:
    """Context manager giving a temporary path that replaces ``target`` on success.

    The temporary file lives in the target's directory so that :func:`os.replace` is atomic.
    On an exception the temporary file is removed and ``target`` is left untouched.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_path(d / "x.txt") as tmp:
    ...     _ = tmp.write_text("done")
    >>> (d / "x.txt").read_text()
    'done'
    """

    def __init__(self, target: str | os.PathLike[str]):
        self.target = Path(target)

    def __enter__(self) -> Path:
        self.target.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(
            prefix=f".{self.target.name}.", suffix=".tmp" + self.target.suffix,
            dir=self.target.parent,
        )
        os.close(fd)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(name, 0o666 & ~umask)  # mkstemp makes 0600; honour the umask like open()
        self.tmp = Path(name)
        return self.tmp

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            os.replace(self.tmp, self.target)
        else:
            self.tmp.unlink(missing_ok=True)


def _write_atomic(path: str | os.PathLike[str], writer: Callable[[Path], Any]) -> Path:
    with atomic_path(path) as tmp:
        writer(tmp)
    return Path(path)


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` atomically."""
    return _write_atomic(path, lambda tmp: tmp.write_text(text))


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    return _write_atomic(path, lambda tmp: tmp.write_bytes(data))


def write_json_atomic(path: str | os.PathLike[str], doc: Any) -> Path:
    """Write ``doc`` as JSON to ``path`` atomically."""
    return write_text_atomic(path, dumps_json(doc) + "\n")
