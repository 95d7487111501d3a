"""Scene files: TOML or JSON documents read into a :class:`~cubicbrdf.render.scene.model.Scene`.

The format is documented in ``docs/rendering.md`` with an example in
``examples/scene.toml``. :func:`scene_from_mapping` builds a scene from a
parsed document, :func:`load_scene_file` reads, decodes and parses a file
first, and :func:`load_scene` takes a built-in scene's name or a file's path.
Unknown keys are errors, and every message is one line that says where in
the document the bad value is (``objects[2].material.n: ...``).

Public objects: :data:`SCENE_FILE_SUFFIXES`, :data:`MAX_SCENE_FILE_BYTES`,
:func:`scene_from_mapping`, :func:`load_scene_file`, :func:`load_scene`.
"""

from __future__ import annotations

import json
import os
import re
import sys
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ..._checks import check_choice
from ..exponent_maps import PATTERNS, ExponentMap, load_exponent_map, pattern_map
from ..meshes import load_mesh_file, plane_mesh, teapot_mesh, torus_mesh
from .builtin import SCENES, builtin_scene
from .model import (
    LIGHT_KINDS,
    Camera,
    Light,
    Material,
    Scene,
    SceneObject,
    Sphere,
    _integer,
    _number,
    _show,
    _transform,
    _vec3,
)

__all__ = ["MAX_SCENE_FILE_BYTES", "SCENE_FILE_SUFFIXES", "load_scene", "load_scene_file", "scene_from_mapping"]

SCENE_FILE_SUFFIXES = (".toml", ".json")
#: Largest scene file read (a scene file is a page of text; mesh data lives in mesh files).
MAX_SCENE_FILE_BYTES = 16 * 2**20

_TOP_KEYS = {"name", "camera", "lights", "objects", "background", "ambient", "tonemap", "exposure", "shading"}
_CAMERA_KEYS = {"eye", "target", "up", "fov", "near", "far"}
_LIGHT_KEYS = {"type", "position", "direction", "color", "intensity"}
_MATERIAL_KEYS = {"model", "n", "cosine", "k_a", "k_d", "k_s", "diffuse_color", "specular_color", "options"}
_MAP_FILE_KEYS = {"file", "convention", "channel"}
_MAP_PATTERN_KEYS = {"pattern", "convention", "low", "high", "count", "direction", "seed", "resolution"}
_SHAPE_KEYS = {
    "sphere": {"center", "radius"},
    "mesh": {"file", "translate", "rotate", "scale"},
    "teapot": {"height", "segments", "translate", "rotate", "scale"},
    "torus": {"major", "minor", "segments", "translate", "rotate", "scale"},
    "plane": {"size", "translate", "rotate", "scale"},
}


def _check_keys(where: str, table: Any, allowed: set[str], required: Sequence[str] = ()) -> Mapping[str, Any]:
    if not isinstance(table, Mapping):
        raise TypeError(f"{where} must be a table/object, got {type(table).__name__}")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; allowed: {', '.join(sorted(allowed))}")
    for key in required:
        if key not in table:
            raise ValueError(f"{where}: missing key {key!r}")
    return table


def _prefixed(where: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
    """Call ``fn`` and put ``where`` in front of a ValueError/TypeError message."""
    try:
        return fn(*args, **kwargs)
    except (ValueError, TypeError) as exc:
        raise _in_context(exc, where) from exc
    except OverflowError as exc:  # an integer too large for float64 that a validator did not catch
        raise ValueError(f"{where}: a number is too large ({exc})") from exc


def _in_context(exc: Exception, where: str) -> Exception:
    """``exc`` with ``where: `` in front of its message, of the same type where the type allows it."""
    message = f"{where}: {exc}"
    try:
        new = type(exc)(message)
    except Exception:  # exception types with other constructors (UnicodeDecodeError, ...)
        new = ValueError(message) if isinstance(exc, ValueError) else TypeError(message)
    return new if str(new) == message else ValueError(message)


def _object_from_mapping(where: str, doc: Mapping[str, Any], base_dir: Path,
                         progress: Callable[[str, int, int], None] | None = None) -> SceneObject:
    shape_name = doc.get("shape") if isinstance(doc, Mapping) else None
    if shape_name not in _SHAPE_KEYS:
        raise ValueError(f"{where}: shape must be one of {', '.join(map(repr, _SHAPE_KEYS))}, got {shape_name!r}")
    _check_keys(where, doc, {"name", "shape", "material", "exponent_map"} | _SHAPE_KEYS[shape_name],
                ("center", "radius") if shape_name == "sphere" else ("file",) if shape_name == "mesh" else ())
    name = str(doc.get("name", shape_name))
    mat_doc = _check_keys(f"{where}.material", doc.get("material", {}), _MATERIAL_KEYS)
    material = _prefixed(f"{where}.material", Material, **mat_doc)
    exponent_map = None
    if "exponent_map" in doc:
        if "n" in mat_doc:
            raise ValueError(f"{where}: material.n and exponent_map both give the exponent; keep one")
        exponent_map = _exponent_map_from_mapping(f"{where}.exponent_map", doc["exponent_map"], base_dir)
    if shape_name == "sphere":
        return SceneObject(name, _prefixed(where, Sphere, doc["center"], doc["radius"]), material, exponent_map)
    matrix = _prefixed(where, _transform, _vec3(doc.get("translate", (0, 0, 0)), "translate"),
                       _vec3(doc.get("rotate", (0, 0, 0)), "rotate"), _scale(doc.get("scale", 1.0)))
    if shape_name == "mesh":
        file = doc["file"]
        if not isinstance(file, str):
            raise TypeError(f"{where}.file must be a path string, got {_show(file)}")
        path = Path(file) if Path(file).is_absolute() else base_dir / file
        try:
            mesh = load_mesh_file(path, progress=progress)
        except (ValueError, FileNotFoundError) as exc:  # MeshFileError is a ValueError
            raise _in_context(exc, f"{where}.file") from exc
    elif shape_name == "teapot":
        segments = _prefixed(where, _integer, doc.get("segments", 12), "segments", 1, 512)
        height = _prefixed(where, _number, doc.get("height", 1.0), "height", 0.0, low_open=True)
        mesh = _prefixed(where, teapot_mesh, segments, height)
    elif shape_name == "torus":
        major = _prefixed(where, _number, doc.get("major", 1.0), "major", 0.0, low_open=True)
        minor = _prefixed(where, _number, doc.get("minor", 0.35), "minor", 0.0, low_open=True)
        segments = _prefixed(where, _integer, doc.get("segments", 96), "segments", 3, 4096)
        mesh = _prefixed(where, torus_mesh, major, minor, segments)
    else:
        mesh = _prefixed(where, plane_mesh, _prefixed(where, _number, doc.get("size", 10.0), "size", 0.0, low_open=True))
    return SceneObject(name, mesh.transformed(matrix), material, exponent_map)


def _exponent_map_from_mapping(where: str, doc: Any, base_dir: Path) -> ExponentMap:
    """``exponent_map = { file = "...", convention, channel }`` or ``{ pattern = "...", convention, ... }``."""
    if not isinstance(doc, Mapping):
        raise TypeError(f"{where} must be a table/object with 'file' or 'pattern', got {_show(doc)}")
    if ("file" in doc) == ("pattern" in doc):
        raise ValueError(f"{where}: give exactly one of 'file' (a PNG) and 'pattern' ({', '.join(PATTERNS)})")
    convention = doc.get("convention", "alpha")
    if "file" in doc:
        _check_keys(where, doc, _MAP_FILE_KEYS)
        file = doc["file"]
        if not isinstance(file, str):
            raise TypeError(f"{where}.file must be a path string, got {_show(file)}")
        channel = doc.get("channel")
        if channel is not None and not isinstance(channel, str):
            raise TypeError(f"{where}.channel must be a string, got {_show(channel)}")
        path = Path(file) if Path(file).is_absolute() else base_dir / file
        try:
            return load_exponent_map(path, convention, channel)
        except (ValueError, TypeError, FileNotFoundError) as exc:
            key = "convention" if "convention" in str(exc) else "channel" if "channel" in str(exc) else "file"
            raise _in_context(exc, f"{where}.{key}") from exc
    _check_keys(where, doc, _MAP_PATTERN_KEYS)
    options = {k: doc[k] for k in ("low", "high", "count", "direction", "seed", "resolution") if k in doc}
    try:
        return pattern_map(doc["pattern"], convention, **options)
    except (ValueError, TypeError) as exc:
        text = str(exc)
        key = next((k for k in ("pattern", "convention", "direction", "resolution", "count", "seed", "low", "high")
                    if text.startswith(k) or f"unknown {k}" in text), "pattern")
        raise _in_context(exc, f"{where}.{key}") from exc


def _scale(value: Any) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.shape not in ((), (3,)) or not np.all(np.isfinite(arr)) or np.any(arr == 0):
        raise ValueError(f"scale must be a non-zero number or three of them, got {value!r}")
    return arr


def scene_from_mapping(doc: Mapping[str, Any], base_dir: str | os.PathLike = ".", *,
                       progress: Callable[[str, int, int], None] | None = None) -> Scene:
    """Build a :class:`Scene` from a parsed TOML/JSON document (see ``docs/rendering.md``).

    Unknown keys are errors; every message names where in the document the
    bad value is (``objects[2].material.n: ...``). Mesh paths are relative
    to ``base_dir``; ``progress`` is handed to
    :func:`~cubicbrdf.render.meshes.load_mesh_file` for each mesh file.

    Examples
    --------
    >>> doc = {"camera": {"eye": [0, 0, 4]}, "lights": [{"type": "directional", "direction": [0, 0, 1]}],
    ...        "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1,
    ...                     "material": {"model": "schlick", "n": 20}}]}
    >>> scene_from_mapping(doc).objects[0].material.model
    'schlick'
    """
    _check_keys("scene", doc, _TOP_KEYS, ("camera", "objects"))
    base = Path(base_dir)
    camera = _prefixed("camera", Camera, **_check_keys("camera", doc["camera"], _CAMERA_KEYS))
    lights = []
    light_docs = doc.get("lights", [])
    if not isinstance(light_docs, list):
        raise TypeError(f"lights must be a list, got {type(light_docs).__name__}")
    for i, ld in enumerate(light_docs):
        where = f"lights[{i}]"
        _check_keys(where, ld, _LIGHT_KEYS, ("type",))
        kind = _prefixed(where, check_choice, ld["type"], LIGHT_KINDS, what="light type")
        key = "position" if kind == "point" else "direction"
        if key not in ld:
            raise ValueError(f"{where}: a {kind} light needs {key!r}")
        other = "direction" if kind == "point" else "position"
        if other in ld:
            raise ValueError(f"{where}: a {kind} light takes {key!r}, not {other!r}")
        lights.append(_prefixed(where, Light, kind, ld[key], ld.get("color", (1.0, 1.0, 1.0)), ld.get("intensity", 1.0)))
    obj_docs = doc["objects"]
    if not isinstance(obj_docs, list):
        raise TypeError(f"objects must be a list, got {type(obj_docs).__name__}")
    objects = [_object_from_mapping(f"objects[{i}]", od, base, progress) for i, od in enumerate(obj_docs)]
    extra = {k: doc[k] for k in ("background", "ambient", "tonemap", "exposure", "shading") if k in doc}
    return _prefixed("scene", Scene, camera, tuple(lights), tuple(objects), name=str(doc.get("name", "scene")), **extra)


def _decode_scene_text(path: Path, data: bytes) -> str:
    """UTF-8 text (a UTF-8 BOM is allowed); UTF-16/32 and binary files are refused by name."""
    name = str(path)
    boms = {b"\xff\xfe\x00\x00": "UTF-32", b"\x00\x00\xfe\xff": "UTF-32", b"\xff\xfe": "UTF-16", b"\xfe\xff": "UTF-16"}
    for bom, encoding in boms.items():
        if data.startswith(bom):
            raise ValueError(f"scene file {name!r} is {encoding} text; scene files must be UTF-8")
    if len(data) >= 2 and (data[0] == 0) != (data[1] == 0) and data[:200].count(0) >= len(data[:200]) // 3:
        raise ValueError(f"scene file {name!r} looks like UTF-16 text without a BOM; scene files must be UTF-8")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"scene file {name!r} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                         f"{exc.start}); is it a binary file?") from None
    if "\x00" in text:
        raise ValueError(f"scene file {name!r} contains NUL characters; is it a binary file?")
    return text


def _long_integer(text: str) -> tuple[int, str | None] | None:
    """Line and key of the first integer literal longer than Python's int-conversion limit, if any."""
    limit = sys.get_int_max_str_digits() if hasattr(sys, "get_int_max_str_digits") else 4300
    if limit <= 0:
        return None
    found = re.search(r"[0-9_]{%d,}" % (limit + 1), text)
    if found is None:
        return None
    line_no = text.count("\n", 0, found.start()) + 1
    line_start = text.rfind("\n", 0, found.start()) + 1
    before = text[line_start:found.start()]
    key = re.search(r"""(?:"([^"]+)"\s*:|([A-Za-z0-9_.\-"']+)\s*=)\s*[-+]?\s*$""", before)
    if key is None:
        return line_no, None
    return line_no, (key.group(1) or key.group(2)).strip("\"'")


def _parse_scene_text(path: Path, text: str) -> Any:
    name = str(path)
    try:
        return tomllib.loads(text) if path.suffix.lower() == ".toml" else json.loads(text)
    except RecursionError:
        raise ValueError(f"scene file {name!r} does not parse: nested too deeply (arrays or tables "
                         f"inside each other beyond Python's recursion limit)") from None
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"scene file {name!r} does not parse: {' '.join(str(exc).split())}") from exc
    except ValueError as exc:  # int() over sys.get_int_max_str_digits (both parsers), and the like
        where = _long_integer(text)
        if where is None:
            raise ValueError(f"scene file {name!r} does not parse: {' '.join(str(exc).split())}") from exc
        line_no, key = where
        digits = re.search(r"value has (\d+) digits", str(exc))
        size = f"{digits.group(1)} digits" if digits else "too many digits"
        at = f"line {line_no}" + (f", key {key!r}" if key else "")
        raise ValueError(f"scene file {name!r} does not parse: {at}: an integer of {size} (no scene value "
                         f"needs more than a few)") from None


def load_scene_file(path: str | os.PathLike, *, progress: Callable[[str, int, int], None] | None = None) -> Scene:
    """Read a scene file (``.toml`` or ``.json``); mesh paths are relative to the file.

    A scene file is UTF-8 text (a byte-order mark is allowed) of at most
    :data:`MAX_SCENE_FILE_BYTES`. ``progress`` is handed to
    :func:`~cubicbrdf.render.meshes.load_mesh_file` for each mesh file.

    Raises
    ------
    FileNotFoundError
        When the file (or a mesh it names) does not exist.
    ValueError, TypeError
        For a file that is not UTF-8 text, does not parse (nesting beyond
        the recursion limit and integers beyond Python's digit limit
        included), or describes an invalid scene: a ValueError for a bad
        value, a TypeError for a value of the wrong kind, a
        :class:`~cubicbrdf.render.meshes.MeshFileError` for a bad mesh file.
        Every message starts with ``scene file '<path>'`` and says where in
        it (``objects[2].material.n: ...``); each is one line.
    """
    path = Path(path)
    name = str(path)
    suffix = path.suffix.lower()
    if suffix not in SCENE_FILE_SUFFIXES:
        raise ValueError(f"scene file {name!r} must end in .toml or .json")
    if not path.is_file():
        if path.exists():  # a folder, FIFO or device: reading a FIFO would wait for a writer forever
            raise ValueError(f"scene file {name!r} is not a regular file")
        raise FileNotFoundError(f"scene file {name!r} does not exist")
    size = path.stat().st_size
    if size > MAX_SCENE_FILE_BYTES:
        raise ValueError(f"scene file {name!r} is {size} bytes; the limit is {MAX_SCENE_FILE_BYTES} bytes "
                         f"(MAX_SCENE_FILE_BYTES): mesh data belongs in mesh files")
    doc = _parse_scene_text(path, _decode_scene_text(path, path.read_bytes()))
    try:
        scene = scene_from_mapping(doc, path.parent, progress=progress)
    except (ValueError, TypeError, FileNotFoundError) as exc:
        raise _in_context(exc, f"scene file {name!r}") from exc
    except RecursionError:
        raise ValueError(f"scene file {name!r}: nested too deeply") from None
    except OverflowError as exc:
        raise ValueError(f"scene file {name!r}: a number is too large ({exc})") from exc
    return scene if "name" in doc else replace(scene, name=path.stem)


def load_scene(spec: str | os.PathLike, *, progress: Callable[[str, int, int], None] | None = None) -> Scene:
    """A built-in scene by name, or a scene file by path (``progress`` as for :func:`load_scene_file`).

    Examples
    --------
    >>> load_scene("default").name
    'default'
    >>> load_scene("nosuch")
    Traceback (most recent call last):
    ...
    ValueError: unknown scene 'nosuch'; built-in scenes: 'default', 'spheres', or a .toml/.json scene file
    """
    text = os.fspath(spec)
    if text.strip().lower() in SCENES:
        return builtin_scene(text)
    if Path(text).suffix.lower() in SCENE_FILE_SUFFIXES:
        return load_scene_file(text, progress=progress)
    raise ValueError(f"unknown scene {text!r}; built-in scenes: {', '.join(map(repr, SCENES))}, or a .toml/.json scene file")

