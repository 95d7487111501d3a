"""The three.js patch: its generator is :mod:`cubicbrdf.glsl.threejs`, beside the other export formats.

The explorer serves the vendored three.js; the module that patches it is an
export (``cubicbrdf export --format threejs``) and so is made by the code
generators. These names are those of :mod:`cubicbrdf.glsl.threejs`.

Examples
--------
>>> from cubicbrdf.explorer.threejs import THREE_RELEASE
>>> THREE_RELEASE
'0.187.0'
"""

from __future__ import annotations

from ..glsl.threejs import EXPECTED_POW, EXPECTED_SHININESS, THREE_RELEASE, threejs_module

__all__ = ["EXPECTED_POW", "EXPECTED_SHININESS", "THREE_RELEASE", "threejs_module"]
