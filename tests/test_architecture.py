"""The import graph of ftdesign follows docs/architecture.md.

Every module's imports (module-level and function-level) are read with ``ast``, without
importing anything, and checked against the layer table of the architecture page:

- no import cycles, between modules or between subpackages (top-level modules count as
  their own unit);
- no upward imports: a unit imports only units of its own layer or of lower layers;
- matplotlib only under ``plotting/`` and ``report/``; pinocchio, roboticstoolbox,
  spatialmath and mujoco only under ``interop/``;
- the kernel rule: numba only under ``_compiled/`` (every compiled kernel lives there, one
  module per package it serves), dask only in ``executor``; neither is imported at module
  level by a module outside those homes, nor by their front modules; one backend policy
  (``_compiled.resolve_backend``) and one executor factory (``executor.make_executor``);
- the front door ``ftdesign.__all__`` has at most 20 names.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "ftdesign"

#: The layers of docs/architecture.md, bottom first. A unit is a subpackage or a top-level
#: module of ftdesign; ``ftdesign`` itself is the front door (``__init__.py``).
LAYERS: tuple[tuple[str, ...], ...] = (
    ("checks", "tolerances", "probabilities", "outputs", "progress", "limits", "paper_data",
     "schemas", "display", "_compiled", "exceptions",
     "executor"),
    ("kinematics",),
    ("arm",),
    ("measures", "nullspace", "isotropic", "velocity"),
    ("realize", "spatial7r", "multifailure", "sweep", "analysis", "ftw", "completion"),
    ("interop",),
    ("family",),
    ("viewer",),
    ("ftdesign",),
    ("plotting",),
    ("report",),
    ("cli",),
)
LAYER_OF = {unit: i for i, units in enumerate(LAYERS) for unit in units}

#: Third-party libraries and the only places allowed to import them.
CONFINED = {
    "matplotlib": ("plotting", "report"),
    "pinocchio": ("interop",),
    "coal": ("interop",),
    "roboticstoolbox": ("interop",),
    "spatialmath": ("interop",),
    "mujoco": ("interop",),
    "pycapacity": ("interop",),
    "numba": ("_compiled",),
    "dask": ("executor",),
    "distributed": ("executor",),
}

#: Modules that may import an optional accelerator, but only inside a function: the
#: backend policy looks numba up without importing it, the executor imports dask when a
#: scheduler is given.
LAZY_HOMES = {"ftdesign._compiled": "numba", "ftdesign.executor": "distributed"}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def all_modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


MODULES = all_modules()


def resolve(target: str) -> str:
    """The longest ftdesign module that ``target`` (a module or a name in one) names."""
    while target and target not in MODULES:
        target = target.rpartition(".")[0]
    return target


def imports_of(name: str, path: Path) -> tuple[set[str], set[str]]:
    """ftdesign modules and third-party top-level packages imported by one module."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    internal: set[str] = set()
    external: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "ftdesign":
                    internal.add(resolve(alias.name))
                else:
                    external.add(alias.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module.split(".")[0] != "ftdesign":
                external.add(module.split(".")[0])
                continue
            for alias in node.names:  # ``from . import sub`` names a submodule
                sub = f"{module}.{alias.name}"
                internal.add(sub if sub in MODULES else resolve(module))
    internal.discard(name)
    return internal, external


GRAPH = {name: imports_of(name, path) for name, path in MODULES.items()}


def unit_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "ftdesign"


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_every_unit_has_a_layer():
    units = {unit_of(m) for m in MODULES}
    assert units - set(LAYER_OF) == set(), "add the new unit to LAYERS and docs/architecture.md"


def test_no_module_import_cycles():
    graph = {m: internal for m, (internal, _) in GRAPH.items()}
    # A package's __init__ importing its own submodules is how packages work; a cycle
    # through such an edge still needs a submodule importing back, which is reported.
    assert cycles(graph) == []


def test_no_cycles_between_units():
    units: dict[str, set[str]] = defaultdict(set)
    for m, (internal, _) in GRAPH.items():
        units[unit_of(m)] |= {unit_of(t) for t in internal} - {unit_of(m)}
    assert cycles(units) == []


def test_no_upward_imports():
    upward = sorted(
        (m, t)
        for m, (internal, _) in GRAPH.items()
        for t in internal
        if LAYER_OF[unit_of(t)] > LAYER_OF[unit_of(m)]
    )
    assert upward == []


@pytest.mark.parametrize("library", sorted(CONFINED))
def test_third_party_libraries_stay_in_their_packages(library):
    outside = sorted(m for m, (_, external) in GRAPH.items()
                     if library in external and unit_of(m) not in CONFINED[library])
    assert outside == []


def module_level_imports(path: Path) -> set[str]:
    """Top-level packages imported when a module is imported (its statements outside
    functions and classes, including ``if``, ``try`` and ``with`` blocks)."""
    found: set[str] = set()
    todo = list(ast.parse(path.read_text(encoding="utf-8")).body)
    while todo:
        node = todo.pop()
        if isinstance(node, ast.Import):
            found |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and not node.level:
            found.add((node.module or "").split(".")[0])
        elif isinstance(node, (ast.If, ast.Try, ast.With)):
            todo.extend(ast.iter_child_nodes(node))
    return found


def test_optional_accelerators_are_imported_lazily():
    eager = sorted(name for name, library in LAZY_HOMES.items()
                   if library in module_level_imports(MODULES[name]))
    assert eager == []


def test_kernel_modules_are_imported_only_where_a_kernel_runs():
    """A module that imports numba at import time is imported, outside ``_compiled/``,
    only inside the function that runs the kernel (so ``import ftdesign.sweep`` never
    loads numba)."""
    kernels = {m for m, p in MODULES.items() if "numba" in module_level_imports(p)}
    assert kernels and all(unit_of(m) == "_compiled" for m in kernels)
    eager = []
    for m, path in MODULES.items():
        if unit_of(m) == "_compiled":
            continue
        package = m if path.name == "__init__.py" else m.rpartition(".")[0]
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.Import):
                names = {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom):
                module = node.module or ""
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - node.level + 1]
                    module = ".".join(base + ([node.module] if node.module else []))
                names = {module} | {f"{module}.{alias.name}" for alias in node.names}
            else:
                continue
            eager += [(m, t) for t in sorted(names & kernels)]
    assert eager == []


@pytest.mark.parametrize(("function", "home"), [
    ("resolve_backend", "ftdesign._compiled"),
    ("use_backend", "ftdesign._compiled"),
    ("make_executor", "ftdesign.executor"),
    ("default_workers", "ftdesign.executor"),
])
def test_one_backend_policy_and_one_executor_factory(function, home):
    homes = sorted(m for m, path in MODULES.items()
                   for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
                   if isinstance(node, ast.FunctionDef) and node.name == function)
    assert homes == [home]


def test_math_never_imports_the_edges():
    edges = {"plotting", "viewer", "report", "cli"}
    math_units = {u for i, layer in enumerate(LAYERS) if i <= LAYER_OF["analysis"] for u in layer}
    bad = sorted((m, t) for m, (internal, _) in GRAPH.items() if unit_of(m) in math_units
                 for t in internal if unit_of(t) in edges)
    assert bad == []


def test_front_door_is_small():
    tree = ast.parse((PACKAGE / "__init__.py").read_text(encoding="utf-8"))
    names = next(ast.literal_eval(node.value) for node in tree.body
                 if isinstance(node, ast.Assign)
                 and any(getattr(t, "id", None) == "__all__" for t in node.targets))
    assert len(names) <= 20
    assert len(set(names)) == len(names)


def test_the_checker_sees_a_violation():
    """The graph reader and the cycle finder catch what they are meant to catch."""
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []
    internal, external = imports_of("ftdesign.measures", PACKAGE / "measures.py")
    assert "ftdesign.checks" in internal and "numpy" in external
    assert LAYER_OF[unit_of("ftdesign.measures")] < LAYER_OF[unit_of("ftdesign.plotting.save")]
