"""Runner of ``ftdesign design --robot spatial``: the optimal 7R (nR) robot, Section III.C.

The isotropic revolute Jacobian is solved for the requested weights
(:func:`ftdesign.spatial7r.design.optimal_revolute_jacobian`); when no exact solution is
found the nearest realizable weights are used and the document says ``exact: false``
(``weights`` are the requested weights, ``weights_realized`` those the Jacobian is optimal
for). The Jacobian is realized as a robot by :func:`ftdesign.realize.realize_spatial` and
verified against roboticstoolbox-compatible forward kinematics (all six rows).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..checks import check_probabilities
from ..interop import write_urdf
from ..multifailure import MultiFailureDesign
from ..realize import apply_signs_and_order, realize_spatial
from ..spatial7r.design import optimal_revolute_jacobian, solve_dict
from ..spatial7r.nearest import DEFAULT_NEAREST_STARTS, NearestSearchFailed
from ..spatial7r.parameterization import spatial_sigma
from ..spatial7r.solver import DEFAULT_STARTS
from ._common import UsageFailure, document, progress_bar
from ._design_options import DesignOptions
from ._design_single import family, save_plot
from ._robot_files import design_model_files

#: ``--sigma`` may differ from ``sqrt(n / 3)`` by at most this (it is not a free choice).
ATOL_SIGMA_OPTION = 1e-9


def run(opts: DesignOptions) -> dict[str, Any]:
    """Design, write ``--urdf`` / ``--plot``, and return the JSON document."""
    if opts.robot != "spatial":
        raise ValueError(f"_design_spatial handles --robot spatial, got {opts.robot!r}")
    if opts.failures != 1:
        raise UsageFailure("--robot spatial supports --failures 1 only")
    if opts.objective != "weighted":
        raise UsageFailure("--robot spatial supports --objective weighted only")
    p = check_probabilities(opts.probabilities, name="--probabilities")
    n = p.size
    if n < 7:
        raise UsageFailure(f"--robot spatial needs at least 7 probabilities (joints), got {n}")
    sigma = spatial_sigma(n)
    if opts.sigma is not None and abs(opts.sigma - sigma) > ATOL_SIGMA_OPTION:
        raise UsageFailure(
            f"--sigma is fixed at sqrt(n/3) = {sigma:.12g} for a revolute spatial robot "
            f"(eq. 21), got {opts.sigma:g}"
        )
    starts = DEFAULT_STARTS if opts.starts is None else opts.starts
    if starts < 1:
        raise UsageFailure(f"--starts must be at least 1, got {starts}")
    try:
        with progress_bar("7R solve") as bar:
            result = optimal_revolute_jacobian(
                p, seed=opts.seed, starts=starts,  # weights proportional to p: eq. (4)
                nearest_starts=max(1, min(DEFAULT_NEAREST_STARTS, starts)), progress=bar,
            )
    except NearestSearchFailed as exc:
        raise UsageFailure(f"{exc} (use --starts with a larger value or another --seed)") from None
    order = None if opts.order is None else np.asarray(opts.order) - 1
    J, p_robot = apply_signs_and_order(result.jacobian, p, opts.signs, order)
    robot = realize_spatial(J)
    design = MultiFailureDesign.from_jacobian(J, p_robot, 1, "weighted", method=result.method,
                                              sigma=sigma, starts=result.starts, seed=opts.seed)
    files: dict[str, str] = {}
    if opts.urdf:
        files["urdf"] = str(write_urdf(robot, opts.urdf))
    if opts.plot:
        files["plot"] = str(save_plot(robot, p_robot, opts.plot))
    files.update(design_model_files(robot, opts.mjcf, opts.html,
                                    f"ftdesign {opts.robot} {robot.n}R design"))
    return document("design", robot.to_dict(), design.to_dict(), solve_dict(result, order=order),
                    family(opts, n), files)
