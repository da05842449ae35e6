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

``import ftdesign`` is cheap: each name of the front door is imported from its subpackage
when first used (so the CLI and any script pay only for what they touch), and so are the
subpackages themselves (``ftdesign.sweep``). The Jupyter displays of the records
(:mod:`ftdesign.viewer.notebook`) are loaded by :mod:`ftdesign.display` the first time a
record is displayed.

Examples
--------
>>> import ftdesign as ft
>>> J = ft.isotropic_jacobian(2, [1, 1, 1])
>>> round(float(ft.fault_tolerance(J, [1, 1, 1])), 12) == round(float(
...     ft.optimal_fault_tolerance([1, 1, 1])), 12)
True
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the names below, for type checkers and readers; imported lazily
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

#: Where each name of the front door lives (the subpackage it is imported from on first use).
_WHERE = {
    "SweepSpec": "sweep",
    "analyze_jacobian": "measures",
    "analyze_configurations": "analysis",
    "design_multiple_failures": "multifailure",
    "fault_tolerance": "measures",
    "isotropic_design": "isotropic",
    "isotropic_jacobian": "isotropic",
    "load_dh": "interop",
    "load_urdf": "interop",
    "optimal_fault_tolerance": "nullspace",
    "optimal_revolute_jacobian": "spatial7r",
    "post_failure_sigma_min": "measures",
    "realize_planar": "realize",
    "realize_positioning": "realize",
    "realize_spatial": "realize",
    "run_sweep": "sweep",
    "task_space": "kinematics",
    "to_rtb": "interop",
    "write_urdf": "interop",
}

__all__ = [
    "SweepSpec",
    "analyze_jacobian",
    "analyze_configurations",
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


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("ftdesign")
    except metadata.PackageNotFoundError:  # a source tree that was never installed
        return "0+unknown"


def __getattr__(name: str) -> Any:
    """A front-door name, ``__version__`` or a subpackage, imported on first use."""
    if name in _WHERE:
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
    elif name == "__version__":
        value = _version()
    elif not name.startswith("_"):
        try:
            value = importlib.import_module(f".{name}", __name__)
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{name}":
                raise
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # the next access does not come here
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | {"__version__"})
