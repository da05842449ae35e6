"""xacro in: ROS robot descriptions with macros, expanded by the ``xacro`` package.

Needs the optional extras ``xacro`` (package ``xacro``) and ``urdf`` (pinocchio).

:func:`expand_xacro` runs xacro on a file with arguments ``NAME:=VALUE`` (as on xacro's
command line) and returns the URDF text; :func:`load_xacro` then reads it as
:func:`ftdesign.interop.load_urdf` does. ``$(find package)`` needs a ROS workspace and is
reported as xacro's error otherwise. An argument the file neither declares
(``<xacro:arg>``) nor uses (``$(arg NAME)``) is refused: a misspelt name would otherwise
leave the default in place without a word.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
from collections.abc import Iterable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from .matrix import check_input_file
from .urdf import UrdfChain, _captured_stderr, load_urdf

__all__ = ["expand_xacro", "load_xacro", "parse_xacro_args"]

_ARG = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*):=(.*)$", re.S)


def _xacro() -> Any:
    try:
        import xacro
    except ImportError as exc:
        raise ImportError(
            "expanding xacro files needs xacro: pip install 'ftdesign[xacro]'"
        ) from exc
    return xacro


def parse_xacro_args(items: Iterable[str] | Mapping[str, Any] | None) -> dict[str, str]:
    """xacro arguments as a dict, from ``["NAME:=VALUE", ...]`` or a mapping.

    Examples
    --------
    >>> parse_xacro_args(["length:=0.5", "prefix:=left_"])
    {'length': '0.5', 'prefix': 'left_'}
    >>> parse_xacro_args(["length=0.5"])
    Traceback (most recent call last):
    ...
    ValueError: xacro arguments must look like NAME:=VALUE, got 'length=0.5'
    """
    if items is None:
        return {}
    if isinstance(items, Mapping):
        out = {}
        for k, v in items.items():
            if not isinstance(k, str) or not _ARG.match(f"{k}:="):
                raise ValueError(f"xacro argument names must be identifiers, got {k!r}")
            out[k] = str(v)
        return out
    if isinstance(items, str):
        raise TypeError("xacro arguments must be a list of 'NAME:=VALUE' strings, not one str")
    out = {}
    for item in items:
        m = _ARG.match(item) if isinstance(item, str) else None
        if not m:
            raise ValueError(f"xacro arguments must look like NAME:=VALUE, got {item!r}")
        if m.group(1) in out:
            raise ValueError(f"xacro argument {m.group(1)!r} is given twice")
        out[m.group(1)] = m.group(2)
    return out


class _TrackedArgs(dict):
    """The argument table xacro reads and fills; remembers every name it asks about."""

    def __init__(self, given: Mapping[str, str]):
        super().__init__(given)
        self.asked: set[str] = set()

    def __contains__(self, key: object) -> bool:
        self.asked.add(str(key))
        return super().__contains__(key)

    def __getitem__(self, key: str) -> str:
        self.asked.add(str(key))
        return super().__getitem__(key)

    def get(self, key: str, default: Any = None) -> Any:
        self.asked.add(str(key))
        return super().get(key, default)


def expand_xacro(source: str | os.PathLike[str],
                 args: Iterable[str] | Mapping[str, Any] | None = None) -> str:
    """Expand a xacro file into URDF text.

    Parameters
    ----------
    source : path-like
        The ``.xacro`` (or ``.urdf.xacro``) file; includes are resolved from its folder.
    args : list of str or mapping, optional
        Arguments ``["NAME:=VALUE", ...]`` or ``{NAME: VALUE}``.

    Returns
    -------
    str
        URDF text.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        If xacro fails (its message is quoted) or an argument is neither declared nor used.
    ImportError
        If xacro is not installed.
    """
    xacro = _xacro()
    path = check_input_file(source)
    given = parse_xacro_args(args)
    table = _TrackedArgs(given)
    sink = io.StringIO()
    with _captured_stderr(), contextlib.redirect_stderr(sink), contextlib.redirect_stdout(sink):
        try:
            doc = xacro.process_file(str(path), mappings=table)
        except Exception as exc:  # xacro raises XacroException, XML and evaluation errors
            message = " ".join(str(exc).split()) or type(exc).__name__
            raise ValueError(f"{path}: xacro failed{_where(xacro, path)}: {message}") from None
    unused = sorted(set(given) - table.asked)
    if unused:
        declared = sorted(set(table) - set(given))
        raise ValueError(
            f"{path}: xacro argument(s) {', '.join(unused)} are neither declared nor used by "
            f"the file; it declares {', '.join(declared) if declared else 'no arguments'}")
    return doc.toxml()


def _where(xacro: Any, path: Path) -> str:
    """`` in the included file F`` when xacro failed inside an include of ``path``: its
    line and column count in F, not in ``path``."""
    stack = [str(f) for f in (getattr(xacro, "filestack", None) or []) if f]
    if not stack or Path(stack[-1]).resolve() == path.resolve():
        return ""
    return f" in the included file {stack[-1]}"


def load_xacro(source: str | os.PathLike[str], ee_frame: str,
               args: Iterable[str] | Mapping[str, Any] | None = None) -> UrdfChain:
    """Expand a xacro file (:func:`expand_xacro`) and load the chain to ``ee_frame`` as
    :func:`~ftdesign.interop.load_urdf` does; the chain's ``source`` is the xacro file.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> text = '''<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">
    ... <xacro:arg name="L" default="1"/><link name="a"/><link name="tip"/>
    ... <joint name="j1" type="continuous"><parent link="a"/><child link="tip"/>
    ...   <origin xyz="$(arg L) 0 0"/><axis xyz="0 0 1"/></joint></robot>'''
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     f = pathlib.Path(tmp) / "r.xacro"
    ...     _ = f.write_text(text)
    ...     chain = load_xacro(f, "tip", ["L:=2"])
    >>> chain.joint_names
    ('j1',)
    """
    urdf = expand_xacro(source, args)
    path = check_input_file(source)
    try:
        chain = load_urdf(urdf, ee_frame, text=True)
    except ValueError as exc:
        raise ValueError(str(exc).replace("URDF text", f"{path} (expanded by xacro)", 1)) \
            from None
    return replace(chain, source=str(path))
