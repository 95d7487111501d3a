"""Count the places in src/ outside cubicbrdf.lobes that turn a model name into a model again.

A *resolution* is any of (found with :mod:`ast`, so comments and docstrings do not count):

- ``call``: a call of ``resolve_model``, ``resolved_model``, ``get_model`` or ``parse_model_name``
  (``cubicbrdf.lobes``' resolvers), however imported;
- ``lookup``: ``LOBE_METHODS[...]``, ``registry()[...]``, ``LOBE_METHODS.get(...)``,
  ``name in LOBE_METHODS`` and ``check_choice(..., LOBE_METHODS)``: a model looked up by name;
- ``table``: ``SHADER_LOBES[...]``, a derived table read by a model key;
- ``split``: ``.split(":")``, ``.partition(":")`` or ``.rpartition(":")``, a model name taken apart by
  hand (splits of text that is no model name, a ``module:function``, a ``host:port`` and a
  ``/proc/cpuinfo`` line, are left out by the name they split, :data:`NOT_MODEL_NAMES`).

Walking the registry (``LOBE_METHODS.items()``, ``variants()``, ``models_tagged``) enumerates models
and resolves no name: it is not counted. Run from the repository root::

    python scripts/count_model_resolutions.py          # the total and the count per file
    python scripts/count_model_resolutions.py --list   # every site, with its line
"""

from __future__ import annotations

import argparse
import ast
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "src" / "cubicbrdf"
RESOLVERS = {"resolve_model", "resolved_model", "get_model", "parse_model_name"}
REGISTRIES = {"LOBE_METHODS", "_REGISTRY"}
TABLES = {"SHADER_LOBES"}
NOT_MODEL_NAMES = {("explorer/page.py", "where"), ("explorer/server.py", "host"), ("bench/machine.py", "line")}


def _name(node: ast.AST) -> str | None:
    """The bare name a call or subscript goes through (``f``, ``mod.f`` -> ``f``)."""
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        return node.attr
    return None


def _is_registry(node: ast.AST) -> bool:
    """``LOBE_METHODS`` or ``registry()``."""
    if isinstance(node, ast.Call):
        return _name(node.func) == "registry" and not node.args
    return _name(node) in REGISTRIES


def _root(node: ast.AST) -> str | None:
    """The first name of an expression like ``host.strip()``."""
    while isinstance(node, (ast.Attribute, ast.Call, ast.Subscript)):
        node = node.func if isinstance(node, ast.Call) else node.value
    return node.id if isinstance(node, ast.Name) else None


def sites(path: Path) -> list[tuple[int, str, str]]:
    """Every resolution in one file: (line, kind, source text)."""
    text = path.read_text()
    rel = path.relative_to(ROOT).as_posix()
    found = []
    for node in ast.walk(ast.parse(text)):
        kind = None
        if isinstance(node, ast.Call):
            func = _name(node.func)
            if func in RESOLVERS:
                kind = "call"
            elif func == "get" and isinstance(node.func, ast.Attribute) and _is_registry(node.func.value):
                kind = "lookup"
            elif func == "check_choice" and any(_is_registry(a) for a in node.args[1:]):
                kind = "lookup"
            elif (func in ("split", "partition", "rpartition") and isinstance(node.func, ast.Attribute)
                  and node.args and isinstance(node.args[0], ast.Constant) and node.args[0].value == ":"
                  and (rel, _root(node.func.value)) not in NOT_MODEL_NAMES):
                kind = "split"
        elif isinstance(node, ast.Subscript):
            if _is_registry(node.value):
                kind = "lookup"
            elif _name(node.value) in TABLES:
                kind = "table"
        elif isinstance(node, ast.Compare):
            if any(isinstance(op, (ast.In, ast.NotIn)) for op in node.ops) and any(
                    _is_registry(c) for c in node.comparators):
                kind = "lookup"
        if kind is not None:
            found.append((node.lineno, kind, ast.get_source_segment(text, node).splitlines()[0]))
    return sorted(found)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--list", action="store_true", help="print every site")
    args = parser.parse_args()
    total, kinds = 0, Counter()
    for path in sorted(ROOT.rglob("*.py")):
        if path.relative_to(ROOT).parts[0] == "lobes":
            continue
        found = sites(path)
        if not found:
            continue
        rel = path.relative_to(ROOT).as_posix()
        total += len(found)
        kinds.update(kind for _, kind, _ in found)
        print(f"{len(found):4d}  {rel}")
        if args.list:
            for line, kind, source in found:
                print(f"        {line:5d} {kind:6s} {source}")
    print(f"{total:4d}  in all ({', '.join(f'{k} {v}' for k, v in sorted(kinds.items()))})")


if __name__ == "__main__":
    main()
