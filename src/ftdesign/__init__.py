"""ftdesign: fault-tolerant kinematic design of robot manipulators.

Reference implementation of B. Xie and A. A. Maciejewski, "Kinematic Design of Optimally
Fault Tolerant Robots for Different Joint Failure Probabilities", IEEE Robotics and
Automation Letters 3(2), 2018, and beyond.

Joints are numbered from 0 in this Python API and from 1 in the CLI and JSON output.
Spatial Jacobian rows are ``[v; omega]``, linear velocity first.

The top level holds the entry points of the README; everything else lives in its
subpackage (see ``docs/architecture.md``): :mod:`ftdesign.measures` (Section II),
:mod:`ftdesign.nullspace` and :mod:`ftdesign.isotropic` (III.A, III.D.1),
:mod:`ftdesign.kinematics`, :mod:`ftdesign.realize` (III.B), :mod:`ftdesign.spatial7r`
(III.C), :mod:`ftdesign.multifailure` (III.D.2), :mod:`ftdesign.sweep` (IV),
:mod:`ftdesign.analysis` (existing robots) and :mod:`ftdesign.interop` (files and
third-party libraries).

Examples
--------
>>> import ftdesign as ft
>>> J = ft.isotropic_jacobian(2, [1, 1, 1])
>>> round(float(ft.fault_tolerance(J, [1, 1, 1])), 12) == round(float(
...     ft.optimal_fault_tolerance([1, 1, 1])), 12)
True
"""

from __future__ import annotations

from importlib import metadata as _metadata

from .analysis import analyze_configurations
from .interop import load_dh, load_urdf, to_rtb, write_urdf
from .isotropic import isotropic_design, isotropic_jacobian
from .kinematics import task_space
from .measures import analyze_jacobian, fault_tolerance, post_failure_sigma_min
from .multifailure import design_multiple_failures
from .nullspace import optimal_fault_tolerance
from .realize import realize_planar, realize_positioning, realize_spatial
from .spatial7r import optimal_revolute_jacobian
from .sweep import SweepSpec, run_sweep
from .viewer import notebook as _notebook  # noqa: F401  (registers the Jupyter displays)

try:
    __version__ = _metadata.version("ftdesign")
except _metadata.PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "SweepSpec",
    "analyze_configurations",
    "analyze_jacobian",
    "design_multiple_failures",
    "fault_tolerance",
    "isotropic_design",
    "isotropic_jacobian",
    "load_dh",
    "load_urdf",
    "optimal_fault_tolerance",
    "optimal_revolute_jacobian",
    "post_failure_sigma_min",
    "realize_planar",
    "realize_positioning",
    "realize_spatial",
    "run_sweep",
    "task_space",
    "to_rtb",
    "write_urdf",
]
