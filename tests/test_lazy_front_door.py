"""The front door ``import ftdesign`` is cheap and complete (issue 21, section 2).

Every name of ``ftdesign.__all__`` resolves (imported from its subpackage on first use),
``import ftdesign`` alone imports none of numpy's heavy neighbours, and records still show
their HTML in Jupyter although nothing imported the viewer up front.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import ftdesign as ft

HEAVY = ("matplotlib", "scipy", "numba", "pinocchio", "mujoco", "numpy")


def _fresh(code: str) -> set[str]:
    probe = code + "\nimport json, sys\nprint(json.dumps(sorted({m.split('.')[0] for m in " \
                   "sys.modules})))"
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=60, check=True)
    return set(json.loads(proc.stdout.splitlines()[-1]))


def test_import_ftdesign_imports_nothing_heavy():
    assert _fresh("import ftdesign").isdisjoint(HEAVY)


def test_a_name_imports_only_what_it_needs():
    loaded = _fresh("import ftdesign as ft\nft.isotropic_jacobian(2, [1, 1, 1])")
    assert "numpy" in loaded
    assert loaded.isdisjoint({"matplotlib", "numba", "pinocchio", "mujoco"})


@pytest.mark.parametrize("name", ft.__all__)
def test_every_front_door_name_resolves_to_its_subpackage_object(name):
    value = getattr(ft, name)
    module = ft._WHERE[name]
    assert value is getattr(__import__(f"ftdesign.{module}", fromlist=[name]), name)
    assert name in dir(ft)


def test_star_import_and_version():
    namespace: dict = {}
    exec("from ftdesign import *", namespace)
    assert set(ft.__all__) <= set(namespace)
    assert isinstance(ft.__version__, str) and ft.__version__


def test_subpackages_and_missing_names():
    assert ft.sweep.run_sweep is ft.run_sweep
    with pytest.raises(AttributeError, match="no_such_name"):
        ft.no_such_name  # noqa: B018
    with pytest.raises(AttributeError):
        ft.__no_such_dunder__  # noqa: B018


def test_front_door_still_computes():
    design = ft.isotropic_design(2, [1, 1, 1])
    J = ft.isotropic_jacobian(2, [1, 1, 1])
    np.testing.assert_allclose(float(ft.fault_tolerance(J, [1, 1, 1])),
                               float(ft.optimal_fault_tolerance([1, 1, 1])), rtol=1e-12)
    assert design is not None


def test_records_show_html_without_an_eager_viewer_import():
    """In a fresh interpreter: a front-door record renders its HTML (the builders load lazily)."""
    code = ("import ftdesign as ft, sys\n"
            "assert 'ftdesign.viewer.notebook' not in sys.modules\n"
            "a = ft.analyze_jacobian(ft.isotropic_jacobian(2, [1, 1, 1]))\n"
            "html = a._repr_html_()\n"
            "assert html and '<table' in html, html\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr[-2000:]
