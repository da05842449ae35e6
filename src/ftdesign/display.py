"""How result records show themselves (Jupyter HTML and ``repr``), without the math
importing the viewer.

A record's ``_repr_html_`` is ``html_for(self, kind)`` and its ``__repr__`` is
``text_for(self, kind)``; the class decorator :func:`displayed` writes both. The builders
live above the mathematics, in :mod:`ftdesign.viewer.notebook`, and register themselves
here under their kind (:func:`register_html`, :func:`register_text`) when that module is
imported. This registry imports the modules named in :data:`BUILDER_MODULES` itself, by
name, the first time a kind has no builder: a record displays the same whether or not
anything imported the viewer before (the front door does not). A kind without an HTML
builder has no HTML form, and Jupyter shows the record's ``repr``; a kind without a text
builder has the short ``repr`` ``ClassName(...)``.

Examples
--------
>>> register_html("example", lambda obj: f"<b>{obj}</b>")
>>> html_for(3, "example")
'<b>3</b>'
>>> html_for(3, "no such kind") is None
True
>>> text_for(3, "no such kind")
'int(...)'
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any, TypeVar

__all__ = ["BUILDER_MODULES", "displayed", "html_for", "register_html", "register_text",
           "text_for"]

#: Modules that register builders when imported; imported (by name, once) on the first
#: lookup of a kind that has no builder yet.
BUILDER_MODULES = ("ftdesign.viewer.notebook", "ftdesign.viewer.velocity")

_BUILDERS: dict[str, Callable[[Any], str]] = {}
_TEXTS: dict[str, Callable[[Any], str]] = {}
_loaded: list[str] = []

_Record = TypeVar("_Record", bound=type)


def register_html(kind: str, builder: Callable[[Any], str]) -> None:
    """Make ``builder(record)`` the HTML form of the records of ``kind``."""
    _BUILDERS[kind] = builder


def register_text(kind: str, builder: Callable[[Any], str]) -> None:
    """Make ``builder(record)`` the ``repr`` of the records of ``kind`` (one short line)."""
    _TEXTS[kind] = builder


def _load_builders() -> None:
    """Import the modules of :data:`BUILDER_MODULES` not imported yet (an ImportError is
    raised, never swallowed: they need nothing beyond numpy)."""
    for name in BUILDER_MODULES:
        if name not in _loaded:
            importlib.import_module(name)
            _loaded.append(name)


def _builder(table: dict[str, Callable[[Any], str]], kind: str) -> Callable[[Any], str] | None:
    if kind not in table and len(_loaded) < len(BUILDER_MODULES):
        _load_builders()
    return table.get(kind)


def html_for(obj: Any, kind: str) -> str | None:
    """The HTML form of ``obj`` from the builder registered for ``kind``, or ``None``."""
    builder = _builder(_BUILDERS, kind)
    return None if builder is None else builder(obj)


def text_for(obj: Any, kind: str) -> str:
    """The short ``repr`` of ``obj`` from the text builder of ``kind``, else
    ``"ClassName(...)"``."""
    builder = _builder(_TEXTS, kind)
    return f"{type(obj).__name__}(...)" if builder is None else builder(obj)


def displayed(kind: str) -> Callable[[_Record], _Record]:
    """Class decorator: the records of ``kind`` get ``__repr__`` (:func:`text_for`) and
    ``_repr_html_`` (:func:`html_for`).

    Put it above ``@dataclass``; it replaces the dataclass's long field-by-field ``repr``.

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> register_text("pair", lambda p: f"Pair(sum={p.a + p.b})")
    >>> @displayed("pair")
    ... @dataclass(frozen=True)
    ... class Pair:
    ...     a: int
    ...     b: int
    >>> Pair(1, 2)
    Pair(sum=3)
    """
    def decorate(cls: _Record) -> _Record:
        def __repr__(self: Any) -> str:
            return text_for(self, kind)

        def _repr_html_(self: Any) -> str | None:
            """Jupyter display (the HTML builder of :mod:`ftdesign.viewer.notebook`)."""
            return html_for(self, kind)

        __repr__.__qualname__ = f"{cls.__qualname__}.__repr__"
        _repr_html_.__qualname__ = f"{cls.__qualname__}._repr_html_"
        cls.__repr__ = __repr__  # type: ignore[assignment]
        cls._repr_html_ = _repr_html_  # type: ignore[attr-defined]
        return cls

    return decorate
