"""Output files: atomic writes, checks of output locations, and the JSON encoding of results.

Every file ftdesign writes goes through :class:`atomic_path`, which guarantees:

- **atomic**: the data goes to a temporary file in the target's folder, is flushed and
  ``fsync``-ed, and only then renamed over the target, so a result file is either absent,
  the old one, or complete -- never half written, never empty after a crash;
- **only regular files are replaced**: a FIFO, a device node, a socket or a folder at the
  target is refused with :class:`ValueError`, never replaced;
- **symlinks are written through**: a symlink at the target stays, and the file it points to
  is replaced (atomically, in that file's folder), as the shell's ``>`` would write to it;
- **modes are kept**: a replaced file keeps its permission bits; a new file gets
  ``0o666`` minus the umask, like :func:`open` (the process umask is never changed);
- **errors are one line**: an :class:`OSError` while writing becomes :class:`OutputError`,
  whose message names the target and the reason.

:func:`check_output_path` checks an output location before the long work starts, and
:func:`write_json_or_keep` keeps a result that cannot be written where it says. Every JSON
document goes through :func:`to_jsonable` (numpy types, records with ``to_dict``, paths;
non-finite floats become ``null``).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import secrets
import stat
import tempfile
from collections.abc import Callable
from dataclasses import asdict, is_dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .exceptions import OutputError

__all__ = [
    "OutputError",
    "to_jsonable",
    "dumps_json",
    "write_json_atomic",
    "write_text_atomic",
    "write_bytes_atomic",
    "write_json_or_keep",
    "keep_result",
    "atomic_path",
    "check_output_path",
]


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


_KIND_NAMES = {stat.S_IFIFO: "a FIFO", stat.S_IFCHR: "a character device",
               stat.S_IFBLK: "a block device", stat.S_IFSOCK: "a socket",
               stat.S_IFDIR: "a folder", stat.S_IFREG: "a file"}


def _kind(mode: int) -> str:
    return _KIND_NAMES.get(stat.S_IFMT(mode), "not a regular file")


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc) or exc.__class__.__name__


def _fsync_folder(folder: Path) -> None:
    """Make a rename in ``folder`` durable; some filesystems cannot, which is harmless."""
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


class atomic_path:
    """Context manager giving a temporary path that replaces ``target`` on success.

    The guarantees are those of the module docstring: the temporary file lives in the
    final file's folder (so the rename is atomic) and is fsynced before the rename; only a
    regular file is replaced, keeping its mode; a symlink is written through. On an
    exception the temporary file is removed and ``target`` is left untouched.

    Raises
    ------
    ValueError
        If ``target`` (or the file a symlink points to) exists and is not a regular file.
    OutputError
        If the file cannot be written (read-only filesystem, a parent that is a file, no
        space left, ...); the message names ``target`` and the reason.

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
        if str(target) == "":
            raise ValueError("an output path must not be empty")
        self.target = Path(target)

    def __enter__(self) -> Path:
        final = self.target
        if final.is_symlink():  # write through to the file the link points to
            final = Path(os.path.realpath(final))
        try:
            st = os.stat(final)
        except FileNotFoundError:
            st = None
        except OSError as exc:
            raise OutputError(f"cannot write {self.target}: {_reason(exc)}") from None
        if st is not None and not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{self.target} is not a regular file ({_kind(st.st_mode)}); "
                             "refusing to replace it")
        self.final = final
        try:
            final.parent.mkdir(parents=True, exist_ok=True)
            for _ in range(100):
                name = final.parent / f".{final.name}.{secrets.token_hex(4)}.tmp{final.suffix}"
                try:
                    # mode 0o666 minus the umask, as open() gives; no umask query needed
                    fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC,
                                 0o666 if st is None else 0o600)
                except FileExistsError:
                    continue
                break
            else:  # pragma: no cover - 100 random names taken
                raise FileExistsError(f"no free temporary name next to {final}")
            try:
                if st is not None:
                    os.fchmod(fd, stat.S_IMODE(st.st_mode))
            finally:
                os.close(fd)
        except OSError as exc:
            raise OutputError(f"cannot write {self.target}: {_reason(exc)}") from None
        self.tmp = Path(name)
        return self.tmp

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self.tmp.unlink(missing_ok=True)
            if isinstance(exc, OSError) and not isinstance(exc, OutputError):
                raise OutputError(f"cannot write {self.target}: {_reason(exc)}") from exc
            return
        try:
            fd = os.open(self.tmp, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
            os.replace(self.tmp, self.final)
        except OSError as exc:
            self.tmp.unlink(missing_ok=True)
            raise OutputError(f"cannot write {self.target}: {_reason(exc)}") from None
        _fsync_folder(self.final.parent)


def _first_existing(path: Path) -> Path:
    """``path`` or its nearest ancestor that exists (following symlinks)."""
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def check_output_path(path: str | os.PathLike[str], option: str = "--out", *,
                      folder: bool = False) -> Path:
    """Check, before any long work, that ``path`` can be written; return it as a Path.

    A file path must be absent or a regular file (a symlink is followed, as
    :class:`atomic_path` writes through it); a folder path must be absent or a folder. The
    nearest existing ancestor must be a folder this process may write in. Nothing is
    created or changed.

    Parameters
    ----------
    path : path-like
    option : str
        The option or argument that named ``path``, for the message.
    folder : bool
        ``path`` names a folder that will receive files (``--checkpoint``, ``--plot DIR``).

    Raises
    ------
    ValueError
        One line naming ``option`` and ``path``, saying what is wrong.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> check_output_path(d / "new" / "out.json").name
    'out.json'
    >>> (d / "f").write_text("x")
    1
    >>> check_output_path(d / "f" / "out.json")
    Traceback (most recent call last):
    ...
    ValueError: --out .../f/out.json: .../f is not a folder
    """
    if path is None or str(path) == "":
        raise ValueError(f"{option} must not be empty")
    p = Path(path)
    target = Path(os.path.realpath(p)) if p.is_symlink() else p
    try:
        st = os.stat(target)
    except (FileNotFoundError, NotADirectoryError):
        st = None
    except OSError as exc:
        raise ValueError(f"{option} {p}: {_reason(exc)}") from None
    if st is not None:
        if folder and not stat.S_ISDIR(st.st_mode):
            raise ValueError(f"{option} {p} is {_kind(st.st_mode)}, not a folder")
        if not folder and not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{option} {p} is not a regular file ({_kind(st.st_mode)}); "
                             "refusing to replace it")
        where = target if folder else target.parent
    else:
        where = _first_existing(target.parent)
        if not where.is_dir():
            raise ValueError(f"{option} {p}: {where} is not a folder")
    if not os.access(where, os.W_OK | os.X_OK):
        reason = "read-only file system" if _read_only(where) else "permission denied"
        raise ValueError(f"{option} {p}: cannot write in {where} ({reason})")
    return p


def _read_only(folder: Path) -> bool:
    try:
        return bool(os.statvfs(folder).f_flag & os.ST_RDONLY)
    except (OSError, AttributeError):  # pragma: no cover - no statvfs
        return False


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


def write_json_or_keep(path: str | os.PathLike[str], doc: Any, option: str = "--out",
                       label: str = "result") -> Path:
    """Write ``doc`` to ``path``; if that fails, keep it in a new file and say where.

    For results that took long to compute: when ``path`` cannot be written at the end
    (the disk filled up, the folder became read-only, ...), the document is written to a
    new file ``ftdesign-<label>-*.json`` in the temporary folder (or, failing that, the
    working folder), and :class:`OutputError` names both files.

    Raises
    ------
    OutputError
        ``cannot write <option> <path> (<reason>); the result was kept in <file>``.
    """
    try:
        return write_json_atomic(path, doc)
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        if isinstance(exc, OutputError):
            reason = str(exc).rsplit(": ", 1)[-1]
        raise OutputError(f"cannot write {option} {path} ({reason}); "
                          f"{_kept_phrase(keep_result(doc, label))}") from None


def _kept_phrase(kept: Path | None) -> str:
    return f"the result was kept in {kept}" if kept else "the result could not be kept"


def keep_result(doc: Any, label: str = "result") -> Path | None:
    """Write ``doc`` as JSON to a new file ``ftdesign-<label>-*.json``; its path, or ``None``.

    The file goes to the temporary folder, or the working folder if that fails. For a
    result whose own output could not be written (see :func:`write_json_or_keep`).
    """
    text = dumps_json(doc) + "\n"
    for folder in (tempfile.gettempdir(), os.getcwd()):
        try:
            fd, name = tempfile.mkstemp(prefix=f"ftdesign-{label}-", suffix=".json", dir=folder)
            with os.fdopen(fd, "w") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError:
            continue
        return Path(name)
    return None
