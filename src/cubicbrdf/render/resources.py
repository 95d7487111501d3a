"""The one owner of GL objects: every program, buffer, texture and framebuffer cubicbrdf makes.

The renderer (:class:`cubicbrdf.render.gl.Renderer`), the lobe evaluator
(:class:`cubicbrdf.render.evaluator.GLLobeEvaluator`) and the GL benchmark
(:func:`cubicbrdf.bench.bench_gl`) create their GL objects through a
:class:`GLResources`, which remembers each one and releases them together
(or one by one), unbinding first: moderngl re-binds the previous framebuffer
after making one, and a deleted one left bound is a GL_INVALID_OPERATION
for whoever shares the context next.

Shader sources are package files (``render/shaders/*``, ``glsl/*.glsl``,
``glsl/templates/*``), never Python strings: :func:`shader_file`.
"""

from __future__ import annotations

from importlib import resources
from typing import Any

from .context import create_context

__all__ = ["GLResources", "shader_file"]


def shader_file(name: str, package: str = __package__) -> str:
    """The text of a shader file of the package (``"fullscreen.vert"`` is ``render/shaders/fullscreen.vert``).

    Examples
    --------
    >>> shader_file("fullscreen.vert").splitlines()[0]
    '#version 330 core'
    """
    return resources.files(package).joinpath(f"shaders/{name}").read_text()


class GLResources:
    """GL objects of one context, made here and released together.

    Parameters
    ----------
    ctx : moderngl.Context, optional
        A context to share (not owned); default: a new one from
        :func:`~cubicbrdf.render.context.create_context`, released by
        :meth:`close`.

    Examples
    --------
    Needs a GL context, so not run as a doctest::

        with GLResources() as gl:
            prog = gl.fullscreen_program(fragment_source)
            colour = gl.texture((64, 64), 4, dtype="f4")
    """

    def __init__(self, ctx: Any = None) -> None:
        self.owns_ctx = ctx is None
        self.ctx = create_context() if ctx is None else ctx
        self._objects: list[Any] = []
        self.closed = False

    def _keep(self, obj: Any) -> Any:
        self._objects.append(obj)
        return obj

    # -- making -------------------------------------------------------------------------------
    def program(self, vertex_shader: str, fragment_shader: str) -> Any:
        """Compile and link a program (a compile error is moderngl's, with the driver's log)."""
        return self._keep(self.ctx.program(vertex_shader=vertex_shader, fragment_shader=fragment_shader))

    def fullscreen_program(self, fragment_shader: str) -> Any:
        """A program of ``fragment_shader`` run once per pixel (one viewport-covering triangle)."""
        return self.program(shader_file("fullscreen.vert"), fragment_shader)

    def buffer(self, data: bytes) -> Any:
        return self._keep(self.ctx.buffer(data))

    def texture(self, size: tuple[int, int], components: int, data: bytes | None = None, dtype: str = "f4") -> Any:
        return self._keep(self.ctx.texture(size, components, data, dtype=dtype))

    def renderbuffer(self, size: tuple[int, int], components: int = 4, samples: int = 0, dtype: str = "f4") -> Any:
        return self._keep(self.ctx.renderbuffer(size, components, samples=samples, dtype=dtype))

    def depth_renderbuffer(self, size: tuple[int, int], samples: int = 0) -> Any:
        return self._keep(self.ctx.depth_renderbuffer(size, samples=samples))

    def framebuffer(self, color_attachments: list[Any], depth_attachment: Any = None) -> Any:
        self.unbind()  # moderngl re-binds the previous framebuffer, which may be one released since
        return self._keep(self.ctx.framebuffer(color_attachments=color_attachments, depth_attachment=depth_attachment))

    def vertex_array(self, program: Any, content: list[Any], index_buffer: Any = None,
                     index_element_size: int = 4) -> Any:
        return self._keep(self.ctx.vertex_array(program, content, index_buffer=index_buffer,
                                                index_element_size=index_element_size))

    # -- releasing ----------------------------------------------------------------------------
    def unbind(self) -> None:
        """Bind the default framebuffer (0): never leave a deleted framebuffer bound."""
        self.ctx.detect_framebuffer(0).use()

    def release(self, *objects: Any) -> None:
        """Release some of the objects made here (framebuffers before their attachments)."""
        self.unbind()
        for obj in objects:
            if obj is None:
                continue
            obj.release()
            self._objects = [o for o in self._objects if o is not obj]

    def close(self) -> None:
        """Release every object made here, newest first, then the context if it is owned. Safe twice."""
        if self.closed:
            return
        if self._objects:
            self.unbind()
        for obj in reversed(self._objects):
            obj.release()
        self._objects.clear()
        if self.owns_ctx:  # a shared context stays usable: objects can be made again
            self.ctx.release()
            self.closed = True

    @property
    def count(self) -> int:
        """How many objects are alive (tests check that nothing leaks)."""
        return len(self._objects)

    def __enter__(self) -> GLResources:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
