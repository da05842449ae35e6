"""Click parameter types and option values of the CLI: output paths, variadic numbers."""

from __future__ import annotations

from typing import Any

import click

from ._common import UsageFailure

__all__ = ["OutputPath", "VariadicOption", "floats", "ints", "typed_options"]


class OutputPath(click.ParamType):
    """Click type of an output option: checked when the command line is parsed.

    So every output location is checked before any long work starts, with
    :func:`ftdesign.outputs.check_output_path`: not empty, a regular file (or absent) for a
    file, a folder (or absent) for a folder, and an existing ancestor that is a writable
    folder. A bad one is a :class:`UsageFailure` naming the option.

    Parameters
    ----------
    folder : bool
        The option names a folder that receives files.
    """

    name = "path"

    def __init__(self, folder: bool = False):
        self.folder = folder

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        from ..outputs import check_output_path

        option = max(param.opts, key=len) if param is not None else "path"
        try:
            check_output_path(value, option, folder=self.folder)
        except ValueError as exc:
            raise UsageFailure(str(exc)) from None
        return str(value)


class VariadicOption(click.Option):
    """An option that takes one or more space-separated values: ``--probabilities 1 1 1``.

    The values end at the next token that starts with ``--`` (negative numbers such as
    ``-0.5`` are values, not options).
    """

    def __init__(self, *args: Any, **kwargs: Any):
        kwargs.setdefault("multiple", False)
        super().__init__(*args, **kwargs)
        self._previous_parser_process = None
        self._eat_all_parser = None

    def add_to_parser(self, parser: Any, ctx: click.Context) -> Any:
        def parser_process(value: Any, state: Any) -> None:
            values = [value]
            while state.rargs:
                nxt = state.rargs[0]
                if nxt.startswith("--") or (nxt.startswith("-") and not _is_number(nxt)):
                    break
                values.append(state.rargs.pop(0))
            self._previous_parser_process(tuple(values), state)

        retval = super().add_to_parser(parser, ctx)
        for name in self.opts:
            our_parser = parser._long_opt.get(name) or parser._short_opt.get(name)
            if our_parser:
                self._eat_all_parser = our_parser
                self._previous_parser_process = our_parser.process
                our_parser.process = parser_process
                break
        return retval

    def type_cast_value(self, ctx: click.Context, value: Any) -> Any:
        if value is None or value == ():
            return None
        if isinstance(value, str):
            value = (value,)
        return tuple(value)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def floats(values: tuple[str, ...] | None, name: str) -> list[float] | None:
    """Parse a tuple of strings from a :class:`VariadicOption` as floats."""
    if values is None:
        return None
    out = []
    for v in values:
        try:
            out.append(float(v))
        except ValueError:
            raise UsageFailure(f"{name} must be numbers, got {v!r}") from None
    return out


def ints(values: tuple[str, ...] | None, name: str) -> list[int] | None:
    """Parse a tuple of strings from a :class:`VariadicOption` as integers."""
    if values is None:
        return None
    out = []
    for v in values:
        try:
            out.append(int(v))
        except ValueError:
            raise UsageFailure(f"{name} must be integers, got {v!r}") from None
    return out


def typed_options(ctx: Any, values: dict[str, Any]) -> frozenset[str]:
    """The parameter names of ``values`` that the user typed (not defaults) in the click
    call ``ctx``: what an options record refuses when they have no effect."""
    return frozenset(name for name in values
                     if ctx.get_parameter_source(name) not in (
                         click.core.ParameterSource.DEFAULT, None))
