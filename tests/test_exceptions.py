"""ftdesign.exceptions: one base error above the specific ones, and ConvergenceWarning.

Every specific error is still the builtin it always was (existing ``except`` clauses and
the CLI's user-error handling keep working); a solver that stops without converging
warns, and the command line shows that warning as one line.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from ftdesign import exceptions
from ftdesign.exceptions import (
    CheckpointError,
    ConvergenceWarning,
    FtdesignError,
    JointLimitsError,
    NearestSearchFailed,
    OutputError,
    RealizationError,
)


@pytest.mark.parametrize(("error", "builtin"), [
    (RealizationError, ValueError), (CheckpointError, ValueError),
    (JointLimitsError, ValueError),
    (NearestSearchFailed, RuntimeError), (OutputError, OSError)])
def test_every_error_is_an_ftdesign_error_and_its_old_builtin(error, builtin):
    assert issubclass(error, FtdesignError) and issubclass(error, builtin)
    args = ("boom", "joint_limits") if error is JointLimitsError else ("boom",)
    with pytest.raises(FtdesignError, match="boom"):
        raise error(*args)
    with pytest.raises(builtin):
        raise error(*args)


def test_old_import_paths_name_the_same_classes():
    from ftdesign.checks import JointLimitsError as joint_limits_error
    from ftdesign.outputs import OutputError as output_error
    from ftdesign.realize import RealizationError as realization_error
    from ftdesign.spatial7r.nearest import NearestSearchFailed as nearest_failed
    from ftdesign.sweep.checkpoint import CheckpointError as checkpoint_error

    assert (output_error, realization_error, nearest_failed, checkpoint_error,
            joint_limits_error) == (OutputError, RealizationError, NearestSearchFailed,
                                    CheckpointError, JointLimitsError)


def test_every_error_class_of_ftdesign_lives_in_exceptions():
    """No module defines a public exception class of its own (one home); private ones
    that never leave their module (control flow of a parser) may stay."""
    import ast
    from pathlib import Path

    src = Path(exceptions.__file__).parent
    found = []
    for path in src.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ClassDef) and any(
                    getattr(b, "id", getattr(b, "attr", "")).endswith(("Error", "Warning",
                                                                      "Exception"))
                    for b in node.bases):
                if not node.name.startswith("_"):
                    found.append(f"{path.relative_to(src)}:{node.name}")
    allowed = {"exceptions.py", "cli/_common.py", "cli/main.py"}  # the CLI's own signals
    assert [f for f in found if f.split(":")[0] not in allowed] == []


def test_output_error_message_is_the_line():
    assert str(OutputError("cannot write x")) == "cannot write x"


def test_stiefel_optimizer_warns_when_no_start_converges():
    from ftdesign.multifailure.stiefel import maximize_on_stiefel, random_stiefel

    A = np.diag([1.0, 3.0, 2.0])

    def f(X):
        return np.einsum("bip,ij,bjp->b", X, A, X), 2 * A @ X

    X0 = random_stiefel(3, 1, 2, np.random.default_rng(1))
    with pytest.warns(ConvergenceWarning, match="maximize_on_stiefel stopped without "
                                                "converging: none of the 2 starts"):
        res = maximize_on_stiefel(f, X0, maxiter=1)
    assert not np.any(res.converged)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        assert np.all(maximize_on_stiefel(f, X0).converged)  # converged: no warning


def test_7r_solver_warns_when_no_start_is_exact():
    from ftdesign.spatial7r.solver import solve_revolute_isotropic

    with pytest.warns(ConvergenceWarning, match=r"no start of 1 reached an exact design"):
        s = solve_revolute_isotropic([1] * 7, seed=0, starts=1)  # equal weights: none is
    assert not s.exact
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        assert solve_revolute_isotropic([1, 2, 3, 4, 5, 6, 7], seed=0).exact


def _planar_chain():
    from ftdesign.interop.dh import dh_chain
    from ftdesign.kinematics import DHLink, DHRobot

    return dh_chain(DHRobot(tuple(DHLink(a, 0.0, 0.0) for a in (0.4, 0.3, 0.3))))


def test_optimize_at_pose_warns_when_slsqp_stops_short(monkeypatch):
    import ftdesign.analysis.optimize as optimize

    chain = _planar_chain()
    monkeypatch.setattr(optimize, "MAX_ITER_SLSQP", 1)
    with pytest.warns(ConvergenceWarning, match="optimize_at_pose stopped without converging"):
        r = optimize.optimize_at_pose(chain, [0.5, 0.3, 0.0], task="planar", starts=1)
    assert r.fault_tolerance >= r.start_fault_tolerance - 1e-12  # still the best found
