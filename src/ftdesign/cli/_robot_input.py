"""The robot-file options of ``analyze``, ``workspace`` and ``task``: ``--urdf``, ``--mjcf``
and ``--xacro`` (with ``--xacro-arg``), each with ``--ee``. Their rules and the loading are
:func:`ftdesign.interop.arm.load_arm`'s, the one loader of every robot input."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import click

from ._options import VariadicOption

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

    return _stacked(options)


def _stacked(options: list[Callable[[_Command], _Command]]) -> Callable[[_Command], _Command]:
    """One decorator applying ``options`` as if stacked in that order (the first on top)."""

    def decorate(command: _Command) -> _Command:
        for option in reversed(options):
            command = option(command)
        return command

    return decorate


def arm_options(*, dh_help: str, design_help: str, after_lock: str
                ) -> Callable[[_Command], _Command]:
    """Decorator adding every robot input of a command that takes a whole arm: ``--links``,
    ``--dh``, the robot files (:func:`robot_file_options`), ``--design``, then the physical
    and artificial limits ``--joint-limits`` and ``--artificial-limits`` (parameters
    ``links``, ``dh_file``, ..., ``design_file``, ``joint_limits``, ``artificial_limits``),
    so that ``workspace`` and ``task`` declare them once. ``after_lock`` ends the help of
    ``--joint-limits`` (what the healthy joints may use after a lock)."""
    return _stacked([
        click.option("--links", cls=VariadicOption,
                     help="Planar arm: link lengths L1 ... Ln (n = 3 or 4)."),
        click.option("--dh", "dh_file", type=click.Path(dir_okay=False), help=dh_help),
        robot_file_options("Spatial arm"),
        click.option("--design", "design_file", type=click.Path(dir_okay=False),
                     help=design_help),
        click.option("--joint-limits", cls=VariadicOption,
                     help="Physical joint ranges C: LO1 HI1 ... LOn HIn, degrees for a "
                          "revolute joint and metres for a prismatic one (default: "
                          f"unlimited, or the file's limits). {after_lock}"),
        click.option("--artificial-limits", cls=VariadicOption,
                     help="Artificial limits A inside C: LO1 HI1 ... LOn HIn, degrees "
                          "(revolute) or metres (prismatic); the arm stays inside them "
                          "before a failure (default: A = C, a full turn for an unlimited "
                          "joint)."),
    ])
