"""ftdesign.display: records reach the viewer's builders without importing the viewer; the
registry imports the builders itself on first use."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass

from ftdesign import display


def test_registry_returns_none_without_a_builder():
    assert display.html_for(object(), "a kind nobody registered") is None
    assert display.text_for(object(), "a kind nobody registered") == "object(...)"
    display.register_html("test kind", lambda obj: f"<i>{obj}</i>")
    display.register_text("test kind", lambda obj: f"T{obj}")
    assert display.html_for(7, "test kind") == "<i>7</i>"
    assert display.text_for(7, "test kind") == "T7"


def test_displayed_replaces_the_dataclass_repr():
    display.register_text("test pair", lambda p: f"Pair(total={p.a + p.b})")
    display.register_html("test pair", lambda p: f"<table><tr><td>{p.a}</td></tr></table>")

    @display.displayed("test pair")
    @dataclass(frozen=True)
    class Pair:
        a: int
        b: int

    assert repr(Pair(1, 2)) == "Pair(total=3)"
    assert Pair(4, 0)._repr_html_() == "<table><tr><td>4</td></tr></table>"
    assert Pair(1, 2) == Pair(1, 2)  # the dataclass's other methods stay


def _run(code: str) -> None:
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_importing_a_math_module_is_enough_for_the_displays():
    _run("import numpy as np\n"
         "from ftdesign.measures import analyze_jacobian\n"
         "a = analyze_jacobian(np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]))\n"
         "html = a._repr_html_()\n"
         "assert isinstance(html, str) and 'fault-tolerance analysis' in html, html[:200]\n"
         "assert repr(a).startswith('FaultToleranceAnalysis(') and len(repr(a)) < 200\n")


def test_the_registry_imports_the_builders_when_nobody_did():
    """With the viewer's module forgotten and the registry emptied, the first display
    imports the builders again (what a lazy front door leaves to the registry)."""
    _run("import sys\n"
         "import numpy as np\n"
         "from ftdesign import display\n"
         "from ftdesign.isotropic import isotropic_design\n"
         "sys.modules.pop('ftdesign.viewer.notebook', None)\n"
         "display._BUILDERS.clear(); display._TEXTS.clear(); display._loaded.clear()\n"
         "d = isotropic_design(2, [1, 1, 1])\n"
         "assert 'ftdesign.viewer.notebook' not in sys.modules\n"
         "assert repr(d).startswith('IsotropicDesign(m=2, n=3'), repr(d)\n"
         "assert 'ftdesign.viewer.notebook' in sys.modules\n"
         "assert '<table>' in d._repr_html_()\n")


def test_multiple_failure_design_shows_its_sets_worst_first():
    import ftdesign as ft

    d = ft.design_multiple_failures(2, [1, 1, 1, 1], failures=2, starts=2, seed=0)
    text = repr(d)
    assert text.startswith("MultiFailureDesign(m=2, n=4, failures=2,") and "\n" not in text
    assert f"weighted={d.weighted:.4g}" in text and f"worst={d.worst:.4g}" in text
    html = d._repr_html_()
    assert "failure sets, worst first" in html and html.count("<tr>") == 1 + 6  # C(4, 2)
    first = html.split("<td>")[3].split("</td>")[0]  # sigma_min of the first row
    assert first == f"{d.post_failure_sigma_min.min():.4g}"


def test_optimal_revolute_jacobian_shows_its_weights():
    """The builders read only the record's attributes; the class is decorated."""
    from types import SimpleNamespace

    import numpy as np

    from ftdesign.spatial7r import OptimalRevoluteJacobian

    record = SimpleNamespace(weights_target=np.full(7, 1 / 7), weights=np.full(7, 1 / 7),
                             exact=True, residual=3e-16, distance=0.0, starts=4)
    assert display.text_for(record, "optimal_revolute_jacobian") == (
        "OptimalRevoluteJacobian(n=7, exact=True, residual=3e-16, distance=0, starts=4)")
    html = display.html_for(record, "optimal_revolute_jacobian")
    assert "exact for the requested weights" in html and html.count("<td>0.1429</td>") == 14
    # the class's repr is the registry's, not the dataclass's field-by-field one
    assert "text_for" in OptimalRevoluteJacobian.__repr__.__code__.co_names
    assert "html_for" in OptimalRevoluteJacobian._repr_html_.__code__.co_names
