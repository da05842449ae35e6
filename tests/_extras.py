"""Optional extras in the tests: skip, naming the extra, when one is not installed.

A test that needs an optional dependency is skipped on a base install
(``pip install -e .``), never failed. The reason names what to install.
"""

from __future__ import annotations

import importlib.util
from importlib import metadata

import pytest

#: Importable module -> the ftdesign extra that brings it.
EXTRA_OF = {
    "pinocchio": "urdf", "coal": "urdf", "mujoco": "mjcf", "xacro": "xacro",
    "roboticstoolbox": "rtb", "spatialmath": "rtb", "dask": "dask", "distributed": "dask",
    "numba": "fast", "jsonschema": "test", "nbclient": "test", "nbformat": "test",
    "ipykernel": "notebook", "psutil": "test", "yourdfpy": "test", "websockets": "test",
    "build": "test", "twine": "test", "mkdocs": "docs",
}


def reason(module: str) -> str:
    """The skip reason of a test that needs ``module``: what to install."""
    return f"needs pip install ftdesign[{EXTRA_OF[module]}] ({module})"


def has(module: str) -> bool:
    """Whether ``module`` is importable (found, not imported)."""
    return importlib.util.find_spec(module) is not None


def needs(*modules: str) -> pytest.MarkDecorator:
    """A skip marker for a test that needs every one of ``modules``."""
    missing = [m for m in modules if not has(m)]
    return pytest.mark.skipif(bool(missing), reason=reason(missing[0]) if missing else "")


def has_example_robots() -> bool:
    """Whether the example-robot-data distribution (URDF files only, no module) is installed."""
    try:
        metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return False
    return True


#: Skip reason of a test that needs the example-robot-data URDF files.
EXAMPLE_ROBOTS_REASON = "needs pip install ftdesign[test] (example-robot-data)"

#: Skip marker of a test that loads an example-robot-data arm with pinocchio.
needs_example_robots = pytest.mark.skipif(
    not (has_example_robots() and has("pinocchio")),
    reason=EXAMPLE_ROBOTS_REASON if not has_example_robots() else reason("pinocchio"))


def example_urdf(name: str) -> str:
    """Path of an example-robot-data arm's URDF, for a test that loads it with pinocchio.

    Called inside a test (never at import): skips it, naming what to install, when the
    example-robot-data files or pinocchio (``ftdesign[urdf]``) are missing.
    """
    if not has_example_robots():
        pytest.skip(EXAMPLE_ROBOTS_REASON)
    if not has("pinocchio"):
        pytest.skip(reason("pinocchio"))
    from ftdesign.interop.examples import example_urdf as lookup

    return str(lookup(name))
