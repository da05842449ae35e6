"""The ``ftdesign`` command group and its entry point.

The group starts at once: a command's module (and what it imports: numpy, scipy, numba,
matplotlib, pinocchio, ...) is imported only when that command runs or shows its help.
``ftdesign --help`` lists the commands from the summaries kept in :data:`COMMANDS`, and
``--version`` reads the installed metadata; neither imports numpy.
"""

from __future__ import annotations

import importlib
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, MutableMapping
from typing import Any

import click

from ..exceptions import ConvergenceWarning
from ._common import UsageFailure, one_line

#: name -> (module in this package, command attribute, summary). The summary is the first
#: sentence of the command's help (what ``ftdesign --help`` lists; a test keeps them equal).
COMMANDS: dict[str, tuple[str, str, str]] = {
    "feasibility-7r": (
        "feasibility", "feasibility_7r",
        "Sample failure weights and report which admit an exact optimally fault-tolerant "
        "isotropic 7R Jacobian (Section III.C's open problem), with the distance to the "
        "nearest realizable weights for the others."),
    "analyze": (
        "analyze", "analyze",
        "Fault tolerance of a Jacobian (Section II): post-failure sigma_min for every "
        "failure set, the measure F of eq."),
    "jacobian": (
        "jacobian", "jacobian",
        "Isotropic m x n Jacobian whose null space is optimal for the given probabilities "
        "(eq."),
    "reproduce": (
        "reproduce", "reproduce",
        "Reproduce the paper's results: writes DIR/report.html (self-contained), "
        "DIR/report.md, DIR/results.json and the figures as PNG and SVG."),
    "design": (
        "design", "design",
        "Design a robot whose Jacobian at its design configuration is optimally fault "
        "tolerant for the given joint failure probabilities (Sections III.A-III.D), and "
        "print its DH table (standard DH, SI units, radians) and design configuration."),
    "sweep": (
        "sweep", "sweep",
        "Design sweep of Section IV: evaluate every link-length design on a grid for "
        "several failure-probability cases (eq."),
    "workspace": (
        "workspace", "workspace",
        "Failure-tolerant workspace: the points an arm reaches before a failure (W(A)) "
        "and, whichever joint locks wherever it is, after it (T_i(A)); their intersection "
        "FTW(A); the reliability map rho(x) = sum_i w_i [x in T_i(A)] and its integral R(A)."),
    "task": (
        "task", "task",
        "Probability of finishing a path after one joint locks, and the trajectory that "
        "maximizes it."),
    "family": (
        "family", "family",
        "Characterize the optimal family of DESIGN.json (a 'ftdesign design --json' "
        "document, planar, positioning or spatial; or a 'ftdesign sweep --json' document, "
        "whose family is the level set of its best objective): every distinct member under "
        "column sign flips and joint orders, measured as a whole robot at one total length "
        "(workspace, failure-tolerant workspace and R with optimized artificial limits, F "
        "over the workspace, self-collision of capsule links, joint limits), then ranked."),
}


def load_command(name: str) -> click.Command:
    """The command ``name`` of :data:`COMMANDS`, importing its module now."""
    module, attr, _ = COMMANDS[name]
    return getattr(importlib.import_module(f"{__package__}.{module}"), attr)


class _LazyCommands(MutableMapping[str, click.Command]):
    """The group's commands: names known at once, each module imported on first use."""

    def __init__(self) -> None:
        self._loaded: dict[str, click.Command] = {}
        self._added: dict[str, click.Command] = {}

    def __getitem__(self, name: str) -> click.Command:
        if name in self._added:
            return self._added[name]
        if name not in COMMANDS:
            raise KeyError(name)
        if name not in self._loaded:
            self._loaded[name] = load_command(name)
        return self._loaded[name]

    def __setitem__(self, name: str, command: click.Command) -> None:
        self._added[name] = command

    def __delitem__(self, name: str) -> None:
        del self._added[name]

    def __iter__(self) -> Iterator[str]:
        yield from COMMANDS
        yield from (n for n in self._added if n not in COMMANDS)

    def __len__(self) -> int:
        return len(COMMANDS) + sum(n not in COMMANDS for n in self._added)


class LazyGroup(click.Group):
    """A click group whose commands are imported when they run or show their help."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.commands = _LazyCommands()

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The command list of ``--help``, from the summaries (no command is imported)."""
        names = self.list_commands(ctx)
        if not names:
            return
        limit = formatter.width - 6 - max(len(n) for n in names)
        rows = []
        for name in names:
            if name in COMMANDS:
                text = click.utils.make_default_short_help(COMMANDS[name][2], limit)
            else:
                text = self.commands[name].get_short_help_str(limit)
            rows.append((name, text))
        with formatter.section("Commands"):
            formatter.write_dl(rows)


def _show_version(ctx: click.Context, param: click.Parameter, value: bool) -> None:
    if not value or ctx.resilient_parsing:
        return
    from .. import __version__

    click.echo(f"ftdesign, version {__version__}")
    ctx.exit()


@click.group(cls=LazyGroup,
             context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.option("--version", is_flag=True, expose_value=False, is_eager=True,
              callback=_show_version, help="Show the version and exit.")
def cli() -> None:
    """Fault-tolerant kinematic design of robot manipulators.

    Measures how well a redundant arm copes with locked-joint failures, designs arms that
    cope optimally for given joint failure probabilities (Xie & Maciejewski 2018), and
    turns the designs into DH tables and URDF. Joints are numbered from 1.
    """


#: Exceptions that are the user's doing: one line on stderr, exit code 2. ``OSError`` covers
#: every file problem (missing, a folder, read-only filesystem, parent is a file, disk full).
USER_ERRORS = (ValueError, TypeError, OSError, MemoryError, RecursionError)


#: The options that set how much a command computes, named when it runs out of memory.
SIZE_OPTIONS = {
    "analyze": "--samples or a shorter --configurations file",
    "design": "--starts",
    "family": "--preset quick or --members",
    "feasibility-7r": "--samples or --starts",
    "jacobian": "a smaller m or n",
    "reproduce": "--quick or --only SECTION",
    "sweep": "--points, a larger --step or a smaller --chunk-size",
    "task": "--self-motion-samples or a shorter --path",
    "workspace": "--resolution or --lock-samples",
}


def _command_of(argv: list[str] | None) -> str | None:
    """The command named in ``argv`` (the first word that is one), if any."""
    words = sys.argv[1:] if argv is None else argv
    return next((w for w in words if w in COMMANDS), None)


def _error_text(exc: BaseException, command: str | None = None) -> str:
    from ..outputs import OutputError

    if isinstance(exc, MemoryError):
        sizes = SIZE_OPTIONS.get(command or "", "the sizes of the run")
        return f"out of memory; make the run smaller ({sizes})"
    if isinstance(exc, RecursionError):  # e.g. a JSON input nested 100,000 levels deep
        return "an input is nested too deeply to be read (RecursionError)"
    if isinstance(exc, OSError) and not isinstance(exc, OutputError) and exc.strerror \
            and exc.filename is not None:
        return f"{exc.filename}: {exc.strerror}"
    return str(exc) or exc.__class__.__name__


class _Terminated(KeyboardInterrupt):
    """SIGTERM, turned into the same clean unwinding as Ctrl-C."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise _Terminated()


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; user errors exit with code 2 and one line on stderr.

    SIGTERM unwinds like SIGINT (Ctrl-C): outputs stay untouched, completed checkpoint
    chunks are kept, and the exit code is 128 + the signal number (130 or 143).
    """
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return _main(argv)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _show_warning(message: Warning | str, category: type[Warning], filename: str,
                  lineno: int, file: Any = None, line: str | None = None) -> None:
    """A :class:`~ftdesign.exceptions.ConvergenceWarning` as one ``ftdesign: warning:``
    line on stderr; other warnings as Python shows them."""
    if issubclass(category, ConvergenceWarning):
        click.echo(one_line(str(message), prefix="ftdesign: warning: "), err=True)
        return
    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def _main(argv: list[str] | None) -> int:
    try:
        rv = cli.main(args=argv, prog_name="ftdesign", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.Abort as exc:
        cause = exc.__cause__ or exc.__context__
        if isinstance(cause, EOFError):  # click turns EOFError into Abort; it is no Ctrl-C
            click.echo(one_line(f"unexpected end of input ({cause or 'EOFError'})"), err=True)
            return 2
        if isinstance(cause, _Terminated):
            click.echo("ftdesign: terminated", err=True)
            return 128 + signal.SIGTERM
        click.echo("ftdesign: aborted", err=True)
        return 128 + signal.SIGINT
    except UsageFailure as exc:
        exc.show()
        return exc.exit_code
    except click.UsageError as exc:
        msg = exc.format_message().splitlines()[0] if exc.format_message() else str(exc)
        click.echo(one_line(msg), err=True)
        return 2
    except click.ClickException as exc:
        click.echo(one_line(exc.format_message()), err=True)
        return exc.exit_code
    except USER_ERRORS as exc:
        click.echo(one_line(_error_text(exc, _command_of(argv))), err=True)
        return 2
    except ImportError as exc:
        click.echo(one_line(str(exc)), err=True)
        return 2
    return int(rv or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
