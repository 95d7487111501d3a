"""The package's import structure: no import cycle, and no import that runs back up the layers.

Every ``import`` and ``from ... import`` in ``src/cubicbrdf`` (module level and
inside functions alike: both are dependencies) is read with :mod:`ast`. A
unit is a subpackage (``cubicbrdf.render``) or a top-level module
(``cubicbrdf.tables``); each unit may import only units on a lower layer of
:data:`LAYERS`, and no set of modules may import each other in a circle.
Imports by name at run time (``importlib.import_module``: the dispatcher's
kernel builder, a model registered from a file) are not seen here.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable
from pathlib import Path

import pytest

import cubicbrdf

ROOT = Path(cubicbrdf.__file__).parent

LAYERS: list[tuple[str, ...]] = [
    ("_checks", "_measured", "_optional"),  # _measured: the costs recommend() chooses by (data only)
    ("coefficients", "conventions", "geometry", "_colours"),
    ("tables", "lobes"),                  # the models: numpy only
    ("kernels", "analysis", "shading", "recommend"),  # the compiled backend takes the models' coefficients
    ("plotting",),
    ("physical",),
    ("glsl", "integrations"),             # code generation from the models' GLSL; Mitsuba
    ("render",),                          # GL devices and the renderers
    ("",),                                # the package itself: the public API
    ("explorer", "bench"),
    ("cli",),
    ("__main__",),
]
"""Units of ``cubicbrdf`` from the bottom up ("" is the package's ``__init__``); units of one layer import none of each other."""


def module_name(path: Path, root: Path = ROOT) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(root: Path = ROOT) -> dict[str, list[tuple[str, int]]]:
    """``{module: [(imported cubicbrdf module, line), ...]}`` for every module under ``root``."""
    paths = {module_name(p, root): p for p in sorted(root.rglob("*.py"))}
    top = root.name
    out: dict[str, list[tuple[str, int]]] = {}
    for name, path in paths.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        found = []
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                found += [(a.name, node.lineno) for a in node.names if a.name.split(".")[0] == top]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                if target.split(".")[0] != top:
                    continue
                for alias in node.names:  # `from . import kernels` imports the module cubicbrdf.kernels
                    sub = f"{target}.{alias.name}"
                    found.append((sub if sub in paths else target, node.lineno))
        out[name] = found
    return out


def unit(module: str) -> str:
    """``cubicbrdf.render.gl`` -> ``render``; ``cubicbrdf.tables`` -> ``tables``; ``cubicbrdf`` -> ``""``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def upward_imports(graph: dict[str, list[tuple[str, int]]], layers: list[tuple[str, ...]] = LAYERS) -> list[str]:
    """One line per import that does not go strictly down the layers (or names a unit not in them)."""
    level = {u: i for i, layer in enumerate(layers) for u in layer}
    bad = []
    for source, targets in sorted(graph.items()):
        for target, line in targets:
            a, b = unit(source), unit(target)
            if a == b:
                continue
            for u in (a, b):
                if u not in level:
                    bad.append(f"{source}:{line} imports {target}: unit {u!r} is not in LAYERS; add it to its layer")
                    break
            else:
                if level[b] >= level[a]:
                    how = "the same layer" if level[b] == level[a] else "a higher layer"
                    bad.append(f"{source}:{line} imports {target}: {b or 'cubicbrdf'!r} is on {how} than "
                               f"{a or 'cubicbrdf'!r}; move the shared piece down instead")
    return bad


def cycles(graph: dict[str, Iterable[tuple[str, int]]]) -> list[list[str]]:
    """The strongly connected sets of two or more modules (Tarjan), each sorted."""
    edges = {m: sorted({t for t, _ in ts if t != m and t in graph}) for m, ts in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


@pytest.fixture(scope="module")
def graph():
    return imports()


def test_no_import_runs_back_up_the_layers(graph):
    bad = upward_imports(graph)
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


def test_no_import_cycle(graph):
    found = cycles(graph)
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


def test_every_unit_has_a_layer(graph):
    units = {unit(m) for m in graph}
    named = [u for layer in LAYERS for u in layer]
    assert len(named) == len(set(named)), "a unit is on two layers"
    assert units <= set(named), f"units without a layer: {sorted(units - set(named))}"


def test_the_checks_catch_an_upward_import_and_a_cycle(tmp_path):
    # a throw-away package with one of each: the checks above can fail
    pkg = tmp_path / "cubicbrdf"
    (pkg / "lobes").mkdir(parents=True)
    (pkg / "glsl").mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "lobes" / "__init__.py").write_text("from .. import glsl\n")
    (pkg / "glsl" / "__init__.py").write_text("def f():\n    from ..lobes import x\n")
    (pkg / "glsl" / "a.py").write_text("from . import b\n")
    (pkg / "glsl" / "b.py").write_text("from .a import y\n")
    got = imports(pkg)
    assert got["cubicbrdf.lobes"] == [("cubicbrdf.glsl", 1)]
    assert got["cubicbrdf.glsl"] == [("cubicbrdf.lobes", 2)]  # inside a function: still a dependency
    assert upward_imports(got) == [
        "cubicbrdf.lobes:1 imports cubicbrdf.glsl: 'glsl' is on a higher layer than 'lobes'; "
        "move the shared piece down instead"]
    assert cycles(got) == [["cubicbrdf.glsl", "cubicbrdf.lobes"], ["cubicbrdf.glsl.a", "cubicbrdf.glsl.b"]]
    assert upward_imports({"cubicbrdf.newpkg.m": [("cubicbrdf.lobes", 3)]}) == [
        "cubicbrdf.newpkg.m:3 imports cubicbrdf.lobes: unit 'newpkg' is not in LAYERS; add it to its layer"]
