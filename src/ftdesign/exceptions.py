"""The errors and warnings ftdesign raises, in one place.

Every error ftdesign defines derives from :class:`FtdesignError`, so ``except
FtdesignError`` catches all of them. Each one also derives from the builtin it has always
been (``ValueError``, ``OSError``, ``RuntimeError``), so existing ``except`` clauses keep
catching it.

Checkers of user input (:mod:`ftdesign.checks`) raise plain ``ValueError`` and
``TypeError`` with a message that names the argument; the classes here are for failures
that a caller may want to tell apart.

:class:`ConvergenceWarning` is issued, never raised, by a solver that stops without
meeting its convergence criterion: the result is returned, but it is the best point found
rather than a converged one.

Examples
--------
>>> issubclass(RealizationError, FtdesignError), issubclass(RealizationError, ValueError)
(True, True)
>>> import warnings
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     warn_not_converged("the projection", "30 steps, residual 1.2e-03")
>>> str(caught[0].message)
'the projection stopped without converging: 30 steps, residual 1.2e-03'
"""

from __future__ import annotations

import warnings

__all__ = [
    "FtdesignError",
    "RealizationError",
    "CheckpointError",
    "JointLimitsError",
    "NearestSearchFailed",
    "OutputError",
    "ConvergenceWarning",
    "warn_not_converged",
]


class FtdesignError(Exception):
    """Base class of every error ftdesign defines."""


class RealizationError(FtdesignError, ValueError):
    """A generated robot does not reproduce its target Jacobian to ``ATOL_REALIZATION``
    relative to the Jacobian's largest entry."""


class CheckpointError(FtdesignError, ValueError):
    """A checkpoint file that cannot be trusted; the message names it and the fix."""


class JointLimitsError(FtdesignError, ValueError):
    """A joint range refused by :func:`ftdesign.checks.check_joint_limits` (or by a check
    of A inside C).

    Attributes
    ----------
    name : str
        The argument checked.
    joint : int or None
        The first joint (0-based) at fault, None when the whole argument is (its size).
    """

    def __init__(self, message: str, name: str, joint: int | None = None):
        super().__init__(message)
        self.name = name
        self.joint = joint


class NearestSearchFailed(FtdesignError, RuntimeError):
    """No start of :func:`ftdesign.spatial7r.nearest_realizable` ended at an exact design."""


class OutputError(FtdesignError, OSError):
    """An output file or folder could not be written; the message is one complete line."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else "cannot write the output"


class ConvergenceWarning(UserWarning):
    """A solver stopped without meeting its convergence criterion.

    The result it returned is the best point found, not a converged one; the message says
    which solver stopped and why (iteration limit, residual).
    """


def warn_not_converged(solver: str, detail: str, *, stacklevel: int = 3) -> None:
    """Issue a :class:`ConvergenceWarning` ``"<solver> stopped without converging: <detail>"``.

    Parameters
    ----------
    solver : str
        What stopped, e.g. ``"optimize_at_pose"``.
    detail : str
        Why, e.g. the iteration limit and the residual reached.
    stacklevel : int
        As for :func:`warnings.warn`; the default points at the caller of the solver.
    """
    warnings.warn(f"{solver} stopped without converging: {detail}", ConvergenceWarning,
                  stacklevel=stacklevel)
