"""Evaluate the GLSL lobe functions on a GL device and read the results back.

Used by the tests (numeric equivalence of shader and numpy models) and by
anyone who wants to see what a GPU or llvmpipe computes. The cosines go in
as an R32F texture read with ``texelFetch`` (bit-exact float32 inputs), the
lobe values come back from an R32F colour attachment.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import library_source, shader_lobe, shader_uniforms

__all__ = ["GLLobeEvaluator"]

_VERTEX = """#version 330 core
void main() {
    // one triangle that covers the viewport
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""

_FRAGMENT = """#version 330 core
{library}
uniform sampler2D u_x;
uniform {struct} u_lobe;
out float result;
void main() {{
    float x = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).r;
    result = {function}(x, u_lobe);
}}
"""


class GLLobeEvaluator:
    """Runs lobe functions on a moderngl context; owns its programs, ``release()`` frees them.

    Parameters
    ----------
    ctx : moderngl.Context
        From :func:`cubicbrdf.render.context.create_context` (not owned).
    width : int
        Row length of the textures the values are packed into.
    """

    def __init__(self, ctx: Any, width: int = 1024) -> None:
        self.ctx = ctx
        self.width = int(width)
        self._programs: dict[str, Any] = {}
        self._vao: dict[str, Any] = {}

    def _program(self, key: str) -> Any:
        if key not in self._programs:
            from . import SHADER_LOBES

            lobe = SHADER_LOBES[key]
            source = _FRAGMENT.format(library=library_source([key]), struct=lobe.struct, function=lobe.function)
            prog = self.ctx.program(vertex_shader=_VERTEX, fragment_shader=source)
            self._programs[key] = prog
            self._vao[key] = self.ctx.vertex_array(prog, [])
        return self._programs[key]

    def evaluate(self, x: Any, n: float, method: str = "combined", **options: Any) -> np.ndarray:
        """Evaluate ``method`` at float32 cosines ``x`` (any shape) for one exponent ``n``.

        Returns
        -------
        numpy.ndarray
            float32 values shaped like ``x``.
        """
        lobe = shader_lobe(method, **options)
        uniforms = shader_uniforms(method, n, **options)
        x = np.asarray(x, dtype=np.float32)
        flat = x.ravel()
        rows = max(1, -(-flat.size // self.width))
        packed = np.zeros(rows * self.width, np.float32)
        packed[: flat.size] = flat
        prog = self._program(lobe.key)
        for field, value in uniforms.items():
            name = f"u_lobe.{field}"
            if name in prog:  # a driver may drop a field the function does not read
                prog[name].value = float(value)
        src = self.ctx.texture((self.width, rows), 1, packed.tobytes(), dtype="f4")
        src.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
        dst = self.ctx.texture((self.width, rows), 1, dtype="f4")
        fbo = self.ctx.framebuffer(color_attachments=[dst])
        try:
            fbo.use()
            self.ctx.viewport = (0, 0, self.width, rows)
            src.use(0)
            if "u_x" in prog:
                prog["u_x"].value = 0
            self._vao[lobe.key].render(vertices=3)
            out = np.frombuffer(fbo.read(components=1, dtype="f4"), np.float32)
        finally:
            fbo.release()
            dst.release()
            src.release()
        return out[: flat.size].reshape(x.shape).copy()

    def release(self) -> None:
        """Release every program and vertex array this evaluator created."""
        for vao in self._vao.values():
            vao.release()
        for prog in self._programs.values():
            prog.release()
        self._vao.clear()
        self._programs.clear()

    def __enter__(self) -> GLLobeEvaluator:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()
