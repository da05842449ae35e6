"""The ``ftdesign`` command group and its entry point."""

from __future__ import annotations

import sys

import click

from .. import __version__
from ._common import UsageFailure

# (module, command) pairs registered below, one module per command.
COMMANDS = [
    ("feasibility", "feasibility_7r"),
    ("analyze", "analyze"),
    ("jacobian", "jacobian"),
    ("reproduce", "reproduce"),
    ("design", "design"),
    ("sweep", "sweep"),
]


@click.group(context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, prog_name="ftdesign")
def cli() -> None:
    """Fault-tolerant kinematic design of robot manipulators.

    Measures how well a redundant arm copes with locked-joint failures, designs arms that
    cope optimally for given joint failure probabilities (Xie & Maciejewski 2018), and
    turns the designs into DH tables and URDF. Joints are numbered from 1.
    """


def _register() -> None:
    import importlib

    for module, attr in COMMANDS:
        mod = importlib.import_module(f"{__package__}.{module}")
        cli.add_command(getattr(mod, attr))


_register()

#: Exceptions that are the user's doing: one line on stderr, exit code 2.
USER_ERRORS = (ValueError, TypeError, FileNotFoundError, IsADirectoryError, PermissionError)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; user errors exit with code 2 and one line on stderr."""
    try:
        rv = cli.main(args=argv, prog_name="ftdesign", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.Abort:
        click.echo("ftdesign: aborted", err=True)
        return 130
    except UsageFailure as exc:
        exc.show()
        return exc.exit_code
    except click.UsageError as exc:
        msg = exc.format_message().splitlines()[0] if exc.format_message() else str(exc)
        click.echo(f"ftdesign: error: {msg}", err=True)
        return 2
    except click.ClickException as exc:
        click.echo(f"ftdesign: error: {exc.format_message()}", err=True)
        return exc.exit_code
    except USER_ERRORS as exc:
        text = str(exc) or exc.__class__.__name__
        click.echo(f"ftdesign: error: {' '.join(text.split())}", err=True)
        return 2
    except ImportError as exc:
        click.echo(f"ftdesign: error: {exc}", err=True)
        return 2
    return int(rv or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
