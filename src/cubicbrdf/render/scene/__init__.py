"""Scenes: the scene model, the built-in scenes and scene files, gathered in one public place.

Three modules, each with one job:

- :mod:`~cubicbrdf.render.scene.model`: the data both renderers read -- :class:`Camera`,
  :class:`Light`, :class:`Material`, :class:`Sphere`, :class:`SceneObject`, :class:`Scene` --
  validated when built, and the illumination model they describe;
- :mod:`~cubicbrdf.render.scene.builtin`: the built-in scenes (:data:`SCENES`,
  :func:`builtin_scene`);
- :mod:`~cubicbrdf.render.scene.files`: TOML/JSON scene files (:func:`load_scene_file`,
  :func:`scene_from_mapping`) and :func:`load_scene`, a built-in scene by name or a file by path.

Scene files are documented in ``docs/rendering.md`` with an example in ``examples/scene.toml``.

Public objects: :class:`Camera`, :class:`Light`, :class:`Material`, :class:`Sphere`,
:class:`SceneObject`, :class:`Scene`, :data:`SCENES`, :data:`LIGHT_KINDS`, :data:`SHADINGS`,
:data:`SCENE_FILE_SUFFIXES`, :data:`MAX_LIGHTS`, :data:`MAX_SIZE`, :data:`MAX_SCENE_FILE_BYTES`,
:func:`builtin_scene`, :func:`load_scene`, :func:`load_scene_file`, :func:`scene_from_mapping`,
:func:`check_size` and :func:`estimate_frame_bytes` (from :mod:`cubicbrdf.render.limits`).

Examples
--------
>>> from cubicbrdf.render.scene import load_scene
>>> [o.material.model for o in load_scene("spheres").objects][:2]
['combined', 'combined']
"""

from ..limits import MAX_SIZE, check_size, estimate_frame_bytes
from .builtin import SCENES, builtin_scene
from .files import (
    MAX_SCENE_FILE_BYTES,
    SCENE_FILE_SUFFIXES,
    load_scene,
    load_scene_file,
    scene_from_mapping,
)
from .model import (
    LIGHT_KINDS,
    MAX_LIGHTS,
    SHADINGS,
    Camera,
    Light,
    Material,
    Scene,
    SceneObject,
    Sphere,
)

__all__ = [
    "LIGHT_KINDS",
    "MAX_LIGHTS",
    "MAX_SCENE_FILE_BYTES",
    "MAX_SIZE",
    "SCENES",
    "SCENE_FILE_SUFFIXES",
    "SHADINGS",
    "Camera",
    "Light",
    "Material",
    "Scene",
    "SceneObject",
    "Sphere",
    "builtin_scene",
    "check_size",
    "estimate_frame_bytes",
    "load_scene",
    "load_scene_file",
    "scene_from_mapping",
]
