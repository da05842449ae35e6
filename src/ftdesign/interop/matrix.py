"""Matrix files (``.json``, ``.csv``, ``.npy``): Jacobians and configuration tables.

Readers validate what they load and raise :class:`ValueError` naming the file on bad
content, or :class:`FileNotFoundError` for a missing file.
"""

from __future__ import annotations

import csv
import json
import os
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["check_input_file", "load_matrix", "load_jacobian"]


def _reject_booleans(obj: Any, path: Path) -> None:
    """JSON ``true``/``false`` are not numbers (Python would read them as 1 and 0)."""
    if isinstance(obj, bool):
        raise ValueError(f"{path}: expected numbers, got JSON true/false")
    if isinstance(obj, list):
        for item in obj:
            _reject_booleans(item, path)


def _read_json_matrix(path: Path, key: str | None) -> Any:
    try:
        doc = json.loads(path.read_text(encoding="utf-8-sig"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    except RecursionError:
        raise ValueError(f"{path}: JSON nested too deeply to be a matrix") from None
    if isinstance(doc, dict):
        keys = ", ".join(sorted(doc)[:8]) + (", ..." if len(doc) > 8 else "") or "none"
        if key is None:
            raise ValueError(f"{path}: expected a list of rows ([[...], [...]]), got a JSON "
                             f"object (keys: {keys})")
        if key not in doc:
            raise ValueError(f"{path}: expected a list of rows or an object with key "
                             f"{key!r}, got an object with keys: {keys}")
        doc = doc[key]
    _reject_booleans(doc, path)
    return doc


#: A ``#`` with something other than blanks before it on its line (only a line's first cell
#: may open a comment): such a file is left to :func:`_read_csv_matrix`, which refuses it.
#: On the file's bytes: any non-ASCII byte counts as content (so a file this lets through
#: has, before each ``#``, only characters that ``str.strip`` removes too).
_HASH_AFTER_CONTENT = re.compile(rb"[^\s#][^\n#]*#")


def _read_csv_fast(path: Path) -> NDArray[np.float64] | None:
    """A CSV file of plain numbers, parsed by numpy's C reader; ``None`` for anything else.

    For speed only (10^5 rows in a fraction of a second): whatever this reads,
    :func:`_read_csv_matrix` reads to the same values, and whatever it does not (quoted
    cells, blank cells, indented or inline comments, numbers only Python's ``float``
    accepts, ragged rows, no rows) is left to that reader, which gives its values or its
    message naming the line.
    """
    raw = path.read_bytes()
    if b"#" in raw and _HASH_AFTER_CONTENT.search(raw):
        return None
    try:  # the file in text mode: universal newlines, as the csv reader reads it
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "input contained no data"
            arr = np.loadtxt(path, dtype=float, delimiter=",", comments="#", ndmin=2,
                             encoding="utf-8-sig")
    except ValueError:  # UnicodeDecodeError included: the csv reader says what is wrong
        return None
    return arr if arr.size else None


def _read_csv_matrix(path: Path) -> list[list[float]]:
    """Rows of numbers separated by commas, or by spaces and tabs (``1 2 3``)."""
    rows: list[list[float]] = []
    with path.open(newline="", encoding="utf-8-sig") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            cells = [c.strip() for c in row]
            if not cells or all(c == "" for c in cells) or cells[0].startswith("#"):
                continue
            if len(cells) == 1:  # no comma: numbers separated by whitespace
                cells = cells[0].split()
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                raise ValueError(f"{path}: line {lineno} is not a row of numbers (separated "
                                 f"by commas, or by spaces): {row}") from None
    return rows


#: The first bytes of every .npy file.
_NPY_MAGIC = b"\x93NUMPY"

#: The longest .npy header read (numpy's own default bound).
_NPY_MAX_HEADER = 10_000


def _read_npy(path: Path) -> NDArray[Any]:
    """The array of a .npy file, its header checked before any data is read.

    Whatever the bytes, a malformed file is one :class:`ValueError` naming ``path``: a bad
    header, an object (pickled) or non-numeric dtype, or data that does not match the
    header. Pickles are never loaded.
    """
    with path.open("rb") as fh:
        if fh.read(len(_NPY_MAGIC)) != _NPY_MAGIC:
            raise ValueError(f"{path}: not a .npy file (bad header)")
        fh.seek(0)
        try:
            version = np.lib.format.read_magic(fh)
            if version == (1, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(
                    fh, max_header_size=_NPY_MAX_HEADER)
            elif version in ((2, 0), (3, 0)):
                shape, fortran, dtype = np.lib.format.read_array_header_2_0(
                    fh, max_header_size=_NPY_MAX_HEADER)
            else:
                raise ValueError(f"unknown version {version}")
        except Exception:  # any malformed header: numpy raises several kinds  # noqa: BLE001
            raise ValueError(f"{path}: not a .npy file (bad header)") from None
        offset = fh.tell()
    if dtype.hasobject:
        raise ValueError(f"{path}: holds Python objects (dtype {dtype}); ftdesign reads only "
                         "numeric .npy files")
    if dtype.kind == "c":
        raise ValueError(f"{path}: holds complex values ({dtype}); a matrix must be real")
    if dtype.kind not in "iuf":
        raise ValueError(f"{path}: expected a numeric array, got dtype {dtype}")
    count = 1
    for dim in shape:
        count *= int(dim)
    size = path.stat().st_size - offset
    if count * dtype.itemsize != size:
        raise ValueError(f"{path}: not a .npy file (its header describes {count} values of "
                         f"{dtype.itemsize} bytes, the file holds {size} bytes of data)")
    try:
        return np.load(path, allow_pickle=False)
    except (ValueError, EOFError, OSError):
        raise ValueError(f"{path}: not a .npy file (its data does not match the header)"
                         ) from None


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
        ``.csv`` file with one row per line, the numbers separated by commas or by
        whitespace (lines starting with ``#`` are skipped), or a ``.npy`` file (its header
        checked first; never unpickled).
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
            fast = _read_csv_fast(p)
            raw = _read_csv_matrix(p) if fast is None else fast
        elif ext == ".npy":
            raw = _read_npy(p)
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
