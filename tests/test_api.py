"""The public API takes its options keyword-only, after the data (issue 20 §4).

``f(J, p, *, rows=..., seed=...)``: for every public function with five or more
parameters, each optional parameter is keyword-only unless it is one of the data
arguments below (an array or record the caller passes as data, such as ``probabilities``
or ``q``). Required parameters are the data. Public means: named in ``__all__`` of a
module whose dotted path has no private part. ``ftdesign.ftw`` (its own entry points) and
``ftdesign.cli`` (not an API) are left out.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import pytest

import ftdesign

#: Optional parameters that are data, not options: they may come positionally.
#: (``titles``: one per design drawn, a sequence that goes with the data.)
DATA_PARAMETERS = frozenset({
    "probabilities", "weights", "q", "configuration", "configurations", "joint_limits",
    "artificial_limits", "physical_limits", "lower", "upper", "titles",
})

#: matplotlib's convention: a plotting function takes the axes to draw on right after its
#: data, ``plot(data, ax=None, *, ...)``.
PLOTTING_PARAMETERS = frozenset({"ax"})

#: A checker names its argument right after the data: ``check_x(value, n, name)``.
CHECKER_PARAMETERS = frozenset({"name"})

LEFT_OUT = ("ftdesign.ftw", "ftdesign.cli")


def public_modules() -> list[str]:
    names = []
    for info in pkgutil.walk_packages(ftdesign.__path__, "ftdesign."):
        parts = info.name.split(".")
        if any(p.startswith("_") for p in parts) or info.name.startswith(LEFT_OUT):
            continue
        names.append(info.name)
    return names


def public_functions() -> list[tuple[str, object]]:
    seen: dict[object, str] = {}
    for name in public_modules():
        try:
            module = importlib.import_module(name)
        except ImportError:  # a module of an optional extra that is not installed
            continue
        for attr in getattr(module, "__all__", ()):
            obj = getattr(module, attr, None)
            if inspect.isfunction(obj) and obj not in seen and not obj.__module__.startswith(
                    LEFT_OUT):
                seen[obj] = f"{obj.__module__}.{obj.__name__}"
    return sorted(((qualname, f) for f, qualname in seen.items()), key=lambda t: t[0])


def positional_options(f) -> list[str]:
    """The optional parameters of ``f`` that can be passed positionally but are no data."""
    allowed = DATA_PARAMETERS | (CHECKER_PARAMETERS if f.__name__.startswith("check_")
                                 else frozenset())
    if f.__module__.startswith("ftdesign.plotting."):
        allowed |= PLOTTING_PARAMETERS
    return [p.name for p in inspect.signature(f).parameters.values()
            if p.kind is p.POSITIONAL_OR_KEYWORD and p.default is not p.empty
            and p.name not in allowed]


FUNCTIONS = [(q, f) for q, f in public_functions()
             if len(inspect.signature(f).parameters) >= 5]


def test_the_api_has_functions_to_check():
    assert len(FUNCTIONS) >= 40


@pytest.mark.parametrize(("qualname", "function"), FUNCTIONS, ids=[q for q, _ in FUNCTIONS])
def test_options_are_keyword_only_after_the_data(qualname, function):
    assert positional_options(function) == [], (
        f"{qualname}: put these options after `*`")


def test_the_rule_sees_a_violation():
    def bad(J, p, rows=None, seed=0, ax=None):
        return J

    def good(J, probabilities=None, *, rows=None, seed=0, ax=None):
        return J

    assert positional_options(bad) == ["rows", "seed", "ax"]  # ax: only in plotting
    assert positional_options(good) == []
