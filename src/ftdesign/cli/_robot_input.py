"""The robot-file options of ``analyze``, ``workspace`` and ``task``: ``--urdf``, ``--mjcf``
and ``--xacro`` (with ``--xacro-arg``), each with ``--ee``. Their rules and the loading are
:func:`ftdesign.interop.arm.load_arm`'s, the one loader of every robot input."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import click

__all__ = ["ROBOT_FILE_OPTIONS", "robot_file_options"]

#: The options that name a robot file, each read to the frame given by ``--ee``.
ROBOT_FILE_OPTIONS = ("--urdf", "--mjcf", "--xacro")

_Command = TypeVar("_Command", bound=Callable[..., Any])


def robot_file_options(subject: str) -> Callable[[_Command], _Command]:
    """Decorator adding ``--urdf``, ``--mjcf``, ``--xacro``, ``--xacro-arg`` and ``--ee``
    (parameters ``urdf_file``, ``mjcf_file``, ``xacro_file``, ``xacro_args``, ``ee_frame``)
    to a command, in that order; the help of a file option starts with ``subject``."""
    options = [
        click.option("--urdf", "urdf_file", type=click.Path(dir_okay=False),
                     help=f"{subject}: a URDF file (needs pinocchio, extra 'urdf'); give --ee "
                          "too."),
        click.option("--mjcf", "mjcf_file", type=click.Path(dir_okay=False),
                     help=f"{subject}: an MJCF (MuJoCo) file (needs mujoco and pinocchio, "
                          "extra 'mjcf'); give --ee SITE_OR_BODY too."),
        click.option("--xacro", "xacro_file", type=click.Path(dir_okay=False),
                     help=f"{subject}: a xacro file, expanded with the xacro package (extra "
                          "'xacro') and read as URDF; give --ee too."),
        click.option("--xacro-arg", "xacro_args", multiple=True, metavar="NAME:=VALUE",
                     help="Argument of the --xacro file (repeat for several)."),
        click.option("--ee", "ee_frame", metavar="FRAME",
                     help="End-effector frame: URDF or xacro link or joint name, MJCF site or "
                          "body."),
    ]

    def decorate(command: _Command) -> _Command:
        for option in reversed(options):  # as stacked decorators: the first one on top
            command = option(command)
        return command

    return decorate
