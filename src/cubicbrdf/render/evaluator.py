"""Evaluate the GLSL lobe functions on a GL device and read the results back.

Used by the tests (numeric equivalence of shader and numpy models) and by
anyone who wants to see what a GPU or llvmpipe computes. The cosines go in
as an R32F texture read with ``texelFetch`` (bit-exact float32 inputs), the
lobe values come back from an R32F colour attachment. The shader is
:func:`cubicbrdf.glsl.device.evaluator_source`'s.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..glsl import shader_lobe, shader_uniforms
from ..glsl.device import evaluator_source
from .resources import GLResources

__all__ = ["GLLobeEvaluator"]


class GLLobeEvaluator:
    """Runs lobe functions on a moderngl context; owns its programs, ``release()`` frees them.

    Parameters
    ----------
    ctx : moderngl.Context
        From :func:`cubicbrdf.render.context.create_context` (not owned); its
        objects are made through a :class:`~cubicbrdf.render.resources.GLResources`.
    width : int
        Row length of the textures the values are packed into.
    """

    def __init__(self, ctx: Any, width: int = 1024) -> None:
        self.gl = GLResources(ctx)
        self.ctx = ctx
        self.width = int(width)
        self._programs: dict[str, Any] = {}

    def _program(self, key: str) -> Any:
        if key not in self._programs:
            self._programs[key] = self.gl.fullscreen_program(evaluator_source(key))
        return self._programs[key]

    def evaluate(self, x: Any, n: float, method: str = "combined", **options: Any) -> np.ndarray:
        """Evaluate ``method`` at float32 cosines ``x`` (any shape) for one exponent ``n``.

        Returns
        -------
        numpy.ndarray
            float32 values shaped like ``x``.
        """
        lobe = shader_lobe(method, **options)
        uniforms = {f"u_lobe.{k}": v for k, v in shader_uniforms(method, n, **options).items()}
        x = np.asarray(x, dtype=np.float32)
        out = self.run(self._program(lobe.key), x[..., None], 1, uniforms)
        return out[..., 0]

    def run(self, prog: Any, inputs: np.ndarray, out_components: int, uniforms: dict[str, Any]) -> np.ndarray:
        """Run a fragment program once per input texel and read its float outputs back.

        ``inputs`` has shape ``(..., c)`` with c in 1..4; texel i of the
        sampler ``u_x`` holds ``inputs[i]``. The program writes
        ``out_components`` floats per texel. Uniforms a driver optimised away
        are skipped.
        """
        inputs = np.asarray(inputs, dtype=np.float32)
        comps = inputs.shape[-1]
        flat = inputs.reshape(-1, comps)
        rows = max(1, -(-flat.shape[0] // self.width))
        packed = np.zeros((rows * self.width, comps), np.float32)
        packed[: flat.shape[0]] = flat
        for name, value in uniforms.items():
            if name in prog:
                prog[name].value = value
        gl = self.gl
        src = gl.texture((self.width, rows), comps, packed.tobytes(), dtype="f4")
        src.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
        dst = gl.texture((self.width, rows), out_components, dtype="f4")
        fbo = gl.framebuffer([dst])
        vao = gl.vertex_array(prog, [])
        try:
            fbo.use()
            self.ctx.viewport = (0, 0, self.width, rows)
            src.use(0)
            if "u_x" in prog:
                prog["u_x"].value = 0
            vao.render(vertices=3)
            raw = np.frombuffer(fbo.read(components=out_components, dtype="f4"), np.float32)
        finally:
            gl.release(vao, fbo, dst, src)
        out = raw.reshape(-1, out_components)[: flat.shape[0]]
        return out.reshape(inputs.shape[:-1] + (out_components,)).copy()

    def program(self, fragment_shader: str) -> Any:
        """Compile a fragment shader (with the full-screen vertex shader); owned by this evaluator."""
        key = f"custom:{hash(fragment_shader)}"
        if key not in self._programs:
            self._programs[key] = self.gl.fullscreen_program(fragment_shader)
        return self._programs[key]

    def release(self) -> None:
        """Release every program and vertex array this evaluator created."""
        self.gl.close()
        self._programs.clear()

    def __enter__(self) -> GLLobeEvaluator:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()
