"""The three.js WebGPU module: its generator is :mod:`cubicbrdf.glsl.threejs_webgpu`, beside the other exports.

The explorer serves it to its WebGPU views; these names are those of
:mod:`cubicbrdf.glsl.threejs_webgpu`.

Examples
--------
>>> from cubicbrdf.explorer.threejs_webgpu import threejs_webgpu_module
>>> "MeshPhongNodeMaterial" in threejs_webgpu_module("combined")
True
"""

from __future__ import annotations

from ..glsl.threejs_webgpu import EXPECTED_DIRECT, threejs_webgpu_module

__all__ = ["EXPECTED_DIRECT", "threejs_webgpu_module"]
