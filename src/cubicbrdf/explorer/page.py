r"""The explorer's site: every file of the page, made from the package's own sources.

:func:`site_files` returns the whole site as ``{relative path: bytes}``; the
server (:mod:`cubicbrdf.explorer.server`) and ``cubicbrdf explore --export``
write exactly these files, so the served page and the exported one are the
same. The site is:

=================================  ===============================================================
path                               what it is
=================================  ===============================================================
``index.html``, ``explorer.css``,  the page (package files in ``explorer/static/``)
``js/*.js``
``generated/cubicbrdf.js``         the lobe models as an ES module, generated now from the GLSL
                                   by the translator (:func:`cubicbrdf.glsl.javascript.javascript_module`)
``generated/three-patch.js``       the three.js ``MeshPhongMaterial`` patch
                                   (:func:`cubicbrdf.explorer.threejs.threejs_module`)
``generated/three-webgpu.js``      the models for three.js's WebGPU renderer (the views' WebGPU switch,
                                   :func:`cubicbrdf.explorer.threejs_webgpu.threejs_webgpu_module`)
``vendor/...``                     three.js 0.187.0 and uPlot 1.6.32 with their licences
                                   (``explorer/vendor/README.md``), resolved by the page's import map
``config.json``                    the registry's default selection and figure colours, and the
                                   GL costs of a ``cubicbrdf bench`` JSON (:func:`bench_costs`) or null
``cubicbrdf-explorer.json``        the manifest: the generator, its version and every file's sha256
                                   (how ``--export`` recognises a folder it wrote before)
=================================  ===============================================================

Nothing in ``config.json`` is a lobe value, an error or a coefficient: the
page computes every curve and number from the generated modules.

Public objects: :func:`site_files`, :func:`bench_costs`, :func:`is_previous_export`,
:data:`MANIFEST`, :data:`GENERATED_MODULES`.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

__all__ = ["GENERATED_MODULES", "MANIFEST", "bench_costs", "is_previous_export", "site_files"]

MANIFEST = "cubicbrdf-explorer.json"
"""The manifest's file name in the site's top folder."""

GENERATED = "cubicbrdf explore"

GENERATED_MODULES = {
    "generated/cubicbrdf.js": "cubicbrdf.glsl.javascript:javascript_module",
    "generated/three-patch.js": "cubicbrdf.explorer.threejs:threejs_module",
    "generated/three-webgpu.js": "cubicbrdf.explorer.threejs_webgpu:threejs_webgpu_module",
}
"""Site path of each generated module -> the function (``module:function``) that writes it."""

_BENCH_FIELDS = ("marginal_ms", "ratio_to_pow", "uniform_marginal_ms", "uniform_ratio_to_pow")
_DEFAULT_N = 25.0


def _package_tree(folder: str, skip: tuple[str, ...] = ()) -> dict[str, bytes]:
    """Every file under the package folder ``explorer/<folder>``, by path relative to it."""
    out: dict[str, bytes] = {}

    def walk(node: Any, prefix: str) -> None:
        for child in sorted(node.iterdir(), key=lambda c: c.name):
            rel = f"{prefix}{child.name}"
            if child.name.startswith((".", "__")) or rel in skip:
                continue
            if child.is_dir():
                walk(child, rel + "/")
            else:
                out[rel] = child.read_bytes()

    walk(resources.files(__package__) / folder, "")
    return out


def _generated(model: str) -> dict[str, bytes]:
    import importlib

    out = {}
    for path, where in GENERATED_MODULES.items():
        module, function = where.split(":")
        out[path] = getattr(importlib.import_module(module), function)(model).encode()
    return out


def _css_colour(name: str) -> str:
    from .._colours import to_hex  # matplotlib's names, without matplotlib

    return to_hex(name)


def _config(bench: Mapping[str, Any] | None) -> dict[str, Any]:
    from .. import __version__
    from ..lobes import model_key, models_tagged, registry

    colours = {}
    for name, model in registry().items():  # every model and form, in variants()' order and spelling
        for form in model.forms or ("",):
            colours[model_key(name, {"form": form})] = _css_colour(model.colour("" if form == "stable" else form))
    defaults = list(dict.fromkeys([*models_tagged("paper"), *models_tagged("recommended")]))
    return {
        "cubicbrdf": __version__,
        "defaults": {"n": _DEFAULT_N, "models": defaults, "scene": "sphere"},
        "colours": colours,
        "bench": None if bench is None else dict(bench),
    }


def site_files(bench: Mapping[str, Any] | None = None, model: str = "all") -> dict[str, bytes]:
    """Every file of the explorer's site, by path relative to its top folder.

    Parameters
    ----------
    bench : mapping, optional
        GL costs as :func:`bench_costs` returns them (embedded in ``config.json``).
    model : str
        Models in the generated modules (``"all"``: the whole registry).

    Returns
    -------
    dict
        ``{"index.html": b"...", "generated/cubicbrdf.js": b"...", ...}``,
        the manifest :data:`MANIFEST` included (its sha256 of every other file).

    Examples
    --------
    >>> files = site_files()
    >>> sorted(p for p in files if p.startswith("generated/"))
    ['generated/cubicbrdf.js', 'generated/three-patch.js', 'generated/three-webgpu.js']
    >>> b'type="importmap"' in files["index.html"], json.loads(files["config.json"])["bench"]
    (True, None)
    """
    from .. import __version__

    files: dict[str, bytes] = {}
    files.update(_package_tree("static"))
    files.update({f"vendor/{p}": b for p, b in _package_tree("vendor", skip=("README.md",)).items()})
    files["vendor/README.md"] = (resources.files(__package__) / "vendor" / "README.md").read_bytes()
    files.update(_generated(model))
    files["config.json"] = (json.dumps(_config(bench), indent=1, allow_nan=False) + "\n").encode()
    manifest = {
        "generator": GENERATED,
        "cubicbrdf": __version__,
        "files": {path: hashlib.sha256(body).hexdigest() for path, body in sorted(files.items())},
    }
    files[MANIFEST] = (json.dumps(manifest, indent=1) + "\n").encode()
    return files


def is_previous_export(folder: str | os.PathLike) -> tuple[bool, str]:
    """Whether ``folder`` holds a site written by ``cubicbrdf explore --export`` and nothing else.

    Returns ``(True, "")``, or ``(False, why)`` with the reason in words (no
    manifest, an unreadable one, or files the manifest does not list).

    Examples
    --------
    >>> import tempfile
    >>> is_previous_export(tempfile.mkdtemp())
    (False, 'it has no cubicbrdf-explorer.json')
    """
    folder = Path(folder)
    manifest = folder / MANIFEST
    if not manifest.is_file():
        return False, f"it has no {MANIFEST}"
    try:
        doc = json.loads(manifest.read_text())
        listed = set(doc["files"]) if doc.get("generator") == GENERATED else None
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        listed = None
    if listed is None:
        return False, f"its {MANIFEST} is not one that cubicbrdf explore wrote"
    extra = []
    for path in sorted(folder.rglob("*")):
        rel = path.relative_to(folder).as_posix()
        if path.is_symlink() or (not path.is_dir() and rel not in listed and rel != MANIFEST):
            extra.append(rel)
    if extra:
        shown = ", ".join(extra[:3]) + (f" and {len(extra) - 3} more" if len(extra) > 3 else "")
        return False, f"it holds files the export did not write ({shown})"
    return True, ""


def _finite(value: Any) -> bool:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:  # an int beyond float range (JSON allows any number of digits)
        return False


def bench_costs(doc: Any) -> dict[str, Any]:
    """The GL costs the page shows, read from a parsed ``cubicbrdf bench`` JSON, checked.

    Parameters
    ----------
    doc : object
        ``json.load`` of a file that ``cubicbrdf bench --json`` wrote. It
        must have a ``gl`` part (``bench --only gl`` or no ``--only``) whose
        rows are registry models with a finite ``marginal_ms``.

    Returns
    -------
    dict
        ``{"renderer", "size", "lights", "evaluations", "baseline_ms", "n",
        "models": {model: {"marginal_ms", "ratio_to_pow", ...}}}``: the
        measured numbers, copied, nothing computed.

    Raises
    ------
    ValueError
        Naming what is missing or wrong.

    Examples
    --------
    >>> doc = {"n": 25, "gl_size": [512, 512], "gl_lights": 64, "machine": {"gl": {"renderer": "llvmpipe"}},
    ...        "gl": {"evaluations": 16777216, "baseline_ms": 3.0, "exact": {"marginal_ms": 11.2, "ratio_to_pow": 1.0}}}
    >>> bench_costs(doc)["models"]
    {'exact': {'marginal_ms': 11.2, 'ratio_to_pow': 1.0}}
    >>> bench_costs({"cpu": {}})
    Traceback (most recent call last):
    ...
    ValueError: the bench JSON has no 'gl' part (run cubicbrdf bench without --only, or with --only gl)
    """
    from ..lobes import registry

    if not isinstance(doc, dict):
        raise ValueError(f"the bench JSON must be an object, got {type(doc).__name__}")
    gl = doc.get("gl")
    if gl is None:
        raise ValueError("the bench JSON has no 'gl' part (run cubicbrdf bench without --only, or with --only gl)")
    if not isinstance(gl, dict):
        raise ValueError(f"the bench JSON's 'gl' must be an object, got {type(gl).__name__}")
    known = registry()
    models: dict[str, dict[str, float]] = {}
    for name, row in gl.items():
        if not isinstance(row, dict):
            continue  # "evaluations", "baseline_ms": the run's own numbers, read below
        if name not in known:
            raise ValueError(f"the bench JSON's 'gl' has a model {name!r} that is not in the registry "
                             f"({', '.join(known)})")
        if not _finite(row.get("marginal_ms")):
            raise ValueError(f"the bench JSON's gl.{name}.marginal_ms must be a finite number, got "
                             f"{row.get('marginal_ms')!r}")
        entry = {}
        for key in _BENCH_FIELDS:
            if key in row:
                if not _finite(row[key]):
                    raise ValueError(f"the bench JSON's gl.{name}.{key} must be a finite number, got {row[key]!r}")
                entry[key] = float(row[key])
        models[name] = entry
    if not models:
        raise ValueError("the bench JSON's 'gl' part has no model rows")
    machine = doc.get("machine") if isinstance(doc.get("machine"), dict) else {}
    gl_machine = machine.get("gl") if isinstance(machine.get("gl"), dict) else {}
    out: dict[str, Any] = {"renderer": gl_machine.get("renderer") if isinstance(gl_machine.get("renderer"), str) else None}
    size, lights = doc.get("gl_size"), doc.get("gl_lights")
    out["size"] = list(size) if isinstance(size, list) and len(size) == 2 and all(_finite(v) for v in size) else None
    out["lights"] = lights if _finite(lights) else None
    out["evaluations"] = gl.get("evaluations") if _finite(gl.get("evaluations")) else None
    out["baseline_ms"] = gl.get("baseline_ms") if _finite(gl.get("baseline_ms")) else None
    out["n"] = doc.get("n") if _finite(doc.get("n")) else None
    out["models"] = models
    return out
