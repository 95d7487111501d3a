"""The moderngl renderer: per-pixel shading with any lobe model, headless, MSAA, linear float output.

One :class:`Renderer` owns every GL object it makes (programs, buffers,
vertex arrays, framebuffers; the context too when it created it) and frees
them in :meth:`Renderer.release` or at the end of a ``with`` block. The
context comes from :func:`cubicbrdf.render.context.create_context`, the only
place one is made.

How a frame is drawn:

- Shaders are files in ``render/shaders/``; the fragment shader pastes the
  lobe function from :func:`cubicbrdf.glsl.library_source` (one GLSL source
  for every tool) and takes the lobe's coefficients as a uniform struct
  computed on the host in float64 (:func:`cubicbrdf.glsl.shader_uniforms`).
  One program per lobe model (and per kind of object), compiled on first use.
- Meshes are drawn with interpolated vertex normals. Analytic spheres are
  drawn as an enclosing icosphere and ray-cast per pixel, so their normals
  and depths are exact and agree with the CPU ray-caster.
- Colour goes to an RGBA32F multisampled buffer (alpha = coverage), is
  resolved to one sample a pixel and read back as float32: linear radiance,
  not tone mapped (that is :mod:`cubicbrdf.render.tonemap`'s job).

Public objects: :class:`Renderer`, :class:`RenderResult`, :func:`time_frames`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cache
from string import Template
from typing import Any

import numpy as np

from ..glsl import library_source, shader_lobe, shader_uniforms
from .context import describe_context, supported_samples
from .limits import check_render_exponents
from .resources import GLResources, shader_file
from .meshes import Mesh, sphere_proxy_mesh
from .scene import MAX_LIGHTS, Material, Scene, Sphere, check_size

__all__ = ["RenderResult", "Renderer", "time_frames"]

SPHERE_SUBDIVISIONS = 3


@dataclass(frozen=True)
class RenderResult:
    """A rendered frame.

    Attributes
    ----------
    linear : numpy.ndarray, (H, W, 3) float32
        Linear RGB radiance, row 0 at the top.
    alpha : numpy.ndarray, (H, W) float32
        Fraction of the pixel's samples covered by an object (1 inside, 0 on
        the background, between at anti-aliased edges).
    """

    linear: np.ndarray
    alpha: np.ndarray


@cache
def _fragment_source(lobe_key: str, sphere: bool, early_out: bool = False) -> str:
    from ..glsl import SHADER_LOBES
    from ..glsl.export import illumination_source

    lobe = SHADER_LOBES[lobe_key]
    skip = early_out and lobe.support is not None
    return Template(shader_file("scene.frag")).substitute(
        defines="#define CUBICBRDF_SPHERE 1" if sphere else "",
        library=library_source([lobe_key]),
        illumination=illumination_source("glsl"),
        max_lights=MAX_LIGHTS,
        struct=lobe.struct,
        load=lobe.load,
        prologue=f"float support = {lobe.support}(lobe);  // the lobe is exactly 0 at x <= support" if skip else "",
        evaluate=(f"float f = 0.0;\n        if (x > support) f = {lobe.function}(x, lobe);" if skip
                  else f"float f = {lobe.function}(x, lobe);"),
    )


def _f4(values: Any) -> bytes:
    return np.asarray(values, dtype=np.float32).tobytes()


class Renderer:
    """Draws :class:`~cubicbrdf.render.scene.Scene` objects into linear float images.

    Parameters
    ----------
    ctx : moderngl.Context, optional
        A context to draw with (not released by this renderer). Default: make
        one with :func:`~cubicbrdf.render.context.create_context` (raises
        :class:`~cubicbrdf.render.context.GLUnavailableError` when there is
        none) and own it.
    samples : int, default 4
        MSAA samples a pixel: a power of two (1 turns multisampling off) no
        larger than the context's maximum (``ctx.max_samples``; 4 on
        llvmpipe). Anything else is a ``ValueError`` naming the value and
        what the context supports; nothing is silently reduced.
    early_out : bool, default False
        For lobes that declare a support (a cosine below which they are
        exactly 0), skip the lobe's evaluation for lights below it. The image
        is the same; whether it is faster is measured (docs/performance.md).

    Examples
    --------
    Needs a GL context, so not run as a doctest::

        with Renderer() as r:
            frame = r.render(builtin_scene("default"), 1280, 720)
        png = to_srgb8(frame.linear)
    """

    def __init__(self, ctx: Any = None, *, samples: int = 4, early_out: bool = False) -> None:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
            raise ValueError(f"samples must be an integer >= 1, got {samples!r}")
        if samples & (samples - 1):
            raise ValueError(f"samples must be a power of two (1, 2, 4, ...), got {samples}")
        self.gl = GLResources(ctx)  # owns every GL object made here (and the context, when it made it)
        self.ctx = self.gl.ctx
        max_samples = supported_samples(self.ctx)
        if samples > max_samples:
            device = describe_context(self.ctx)["renderer"]
            self.gl.close()
            raise ValueError(f"samples={samples}: this OpenGL context ({device}) supports at most {max_samples} "
                             "samples a pixel")
        self.samples = int(samples)
        self.early_out = bool(early_out)
        self._programs: dict[tuple[str, bool], Any] = {}
        self._meshes: dict[Any, tuple[Mesh, Any, Any]] = {}
        self._vaos: dict[tuple[tuple[str, bool], Any], Any] = {}
        self._uniform_cache: dict[tuple, dict[str, float]] = {}
        self._targets: dict[str, Any] = {}
        self._size: tuple[int, int] | None = None
        self._readback: np.ndarray | None = None
        self._released = False

    # -- resources ---------------------------------------------------------------------------

    @property
    def device(self) -> dict[str, str]:
        """Renderer, vendor and version strings of the context."""
        return describe_context(self.ctx)

    def _program(self, lobe_key: str, sphere: bool) -> Any:
        key = (lobe_key, sphere)
        if key not in self._programs:
            self._programs[key] = self.gl.program(shader_file("scene.vert"),
                                                  _fragment_source(lobe_key, sphere, self.early_out))
        return self._programs[key]

    def _mesh_buffers(self, key: Any, mesh: Mesh) -> tuple[Any, Any]:
        if key not in self._meshes:
            interleaved = np.hstack([mesh.positions, mesh.normals]).astype(np.float32)
            vbo = self.gl.buffer(interleaved.tobytes())
            ibo = self.gl.buffer(mesh.faces.astype(np.uint32).tobytes())
            self._meshes[key] = (mesh, vbo, ibo)  # the mesh is kept so that id(mesh) stays unique
        _, vbo, ibo = self._meshes[key]
        return vbo, ibo

    def _vao(self, prog_key: tuple[str, bool], mesh_key: Any, mesh: Mesh) -> Any:
        key = (prog_key, mesh_key)
        if key not in self._vaos:
            vbo, ibo = self._mesh_buffers(mesh_key, mesh)
            prog = self._programs[prog_key]
            # the sphere program computes normals itself, and its compiler drops in_normal
            layout = (vbo, "3f 3f", "in_position", "in_normal") if "in_normal" in prog else (vbo, "3f 3x4", "in_position")
            self._vaos[key] = self.gl.vertex_array(prog, [layout], index_buffer=ibo, index_element_size=4)
        return self._vaos[key]

    def _ensure_targets(self, width: int, height: int) -> None:
        if self._size == (width, height):
            return
        self._release_targets()
        gl = self.gl
        resolved = gl.renderbuffer((width, height), 4, dtype="f4")
        self._targets["resolved"] = resolved
        if self.samples > 1:
            colour = gl.renderbuffer((width, height), 4, samples=self.samples, dtype="f4")
            depth = gl.depth_renderbuffer((width, height), samples=self.samples)
            self._targets.update(ms_colour=colour, ms_depth=depth)
            self._targets["ms_fbo"] = gl.framebuffer([colour], depth)
            self._targets["fbo"] = gl.framebuffer([resolved])
        else:
            depth = gl.depth_renderbuffer((width, height))
            self._targets["depth"] = depth
            self._targets["fbo"] = gl.framebuffer([resolved], depth)
        self._readback = np.empty((height, width, 4), np.float32)
        self._size = (width, height)

    def _release_targets(self) -> None:
        self.gl.release(*(self._targets.pop(name, None)
                          for name in ("ms_fbo", "fbo", "ms_colour", "ms_depth", "depth", "resolved")))
        self._size = None
        self._readback = None

    def _lobe_values(self, material: Material) -> tuple[str, dict[str, float]]:
        key = (material.model, material.n, tuple(sorted(material.options.items())))
        if key not in self._uniform_cache:
            lobe = shader_lobe(material.model, **material.options)
            self._uniform_cache[key] = (lobe.key, shader_uniforms(material.model, material.n, **material.options))
        return self._uniform_cache[key]

    # -- drawing -------------------------------------------------------------------------------

    def render(self, scene: Scene, width: int, height: int) -> RenderResult:
        """Render ``scene`` at ``width`` x ``height`` and read the linear image back.

        The size is checked (:func:`~cubicbrdf.render.scene.check_size`)
        before any buffer is allocated.
        """
        if self._released:
            raise RuntimeError("this Renderer has been released")
        if not isinstance(scene, Scene):
            raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
        width, height = check_size(width, height, samples=self.samples, backend="gl")
        check_render_exponents(scene)
        ctx = self.ctx
        # compile before touching framebuffers, so a shader error leaves nothing half done
        draws = []
        for obj in scene.objects:
            lobe_key, values = self._lobe_values(obj.material)
            sphere = isinstance(obj.shape, Sphere)
            prog = self._program(lobe_key, sphere)
            if sphere:
                mesh_key = ("sphere", obj.shape.center, obj.shape.radius)
                mesh = self._meshes[mesh_key][0] if mesh_key in self._meshes else sphere_proxy_mesh(obj.shape.center, obj.shape.radius, SPHERE_SUBDIVISIONS)
            else:
                mesh_key, mesh = id(obj.shape), obj.shape
            draws.append((obj, (lobe_key, sphere), prog, values, mesh_key, mesh))
        self._ensure_targets(width, height)

        cam = scene.camera
        view_proj = (cam.projection_matrix(width / height) @ cam.view_matrix()).astype(np.float32)
        light_vec = np.zeros((MAX_LIGHTS, 4), np.float32)
        light_rgb = np.zeros((MAX_LIGHTS, 4), np.float32)
        for i, light in enumerate(scene.lights):
            light_vec[i] = (*light.vector, 1.0 if light.kind == "point" else 0.0)
            light_rgb[i, :3] = light.radiance
        frame_uniforms = {
            "u_view_proj": view_proj.T.tobytes(),  # GLSL matrices are column-major
            "u_eye": _f4(cam.eye),
            "u_ambient": _f4(scene.ambient),
            "u_light_count": np.int32(len(scene.lights)).tobytes(),
            "u_light_vec": light_vec.tobytes(),
            "u_light_rgb": light_rgb.tobytes(),
        }

        target = self._targets["ms_fbo"] if self.samples > 1 else self._targets["fbo"]
        target.use()
        ctx.viewport = (0, 0, width, height)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE | ctx.BLEND)
        target.clear(*scene.background, 0.0, depth=1.0)
        done: set[tuple[str, bool]] = set()
        for obj, prog_key, prog, values, mesh_key, mesh in draws:
            if prog_key not in done:
                for name, data in frame_uniforms.items():
                    if name in prog:
                        prog[name].write(data)
                done.add(prog_key)
            m = obj.material
            per_object = {
                "u_k_a": m.k_a, "u_k_d": m.k_d, "u_k_s": m.k_s,
                "u_diffuse": m.diffuse_color, "u_specular": m.specular_color,
                "u_phong": 1.0 if m.cosine == "phong" else 0.0,
            }
            if prog_key[1]:
                per_object["u_sphere"] = (*obj.shape.center, obj.shape.radius)
            for name, value in per_object.items():
                if name in prog:
                    prog[name].write(_f4(value))
            for field, value in values.items():
                name = f"u_lobe.{field}"
                if name in prog:  # a driver may drop a field the lobe does not read
                    prog[name].value = float(value)
            self._vao(prog_key, mesh_key, mesh).render()
        if self.samples > 1:
            ctx.copy_framebuffer(self._targets["fbo"], self._targets["ms_fbo"])
        self._targets["fbo"].read_into(self._readback, components=4, dtype="f4")
        flipped = self._readback[::-1]  # GL's row 0 is the bottom
        return RenderResult(np.ascontiguousarray(flipped[..., :3]), np.ascontiguousarray(flipped[..., 3]))

    # -- lifetime -------------------------------------------------------------------------------

    def release(self) -> None:
        """Free every GL object this renderer made (and its context, if it made it). Safe to call twice."""
        if self._released:
            return
        self.gl.close()
        self._targets.clear()
        self._vaos.clear()
        self._meshes.clear()
        self._programs.clear()
        self._size = None
        self._readback = None
        self._released = True

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()


def time_frames(renderer: Any, scene: Scene, width: int, height: int, frames: int = 10) -> dict[str, float]:
    """Wall-clock time of ``frames`` renders including read-back, in milliseconds.

    ``renderer`` is a :class:`Renderer` or anything else with
    ``render(scene, width, height)`` (the CLI times the CPU backend with it).

    The first frame (which compiles shaders and uploads meshes) is reported
    apart from the rest. GL timer queries mean nothing on llvmpipe, so this
    uses :func:`time.perf_counter` around complete renders (the read-back
    waits for the GPU).

    Returns
    -------
    dict
        ``first_ms``, ``median_ms``, ``min_ms``, ``mean_ms`` (of frames 2..K)
        and ``frames``.
    """
    if frames < 2:
        raise ValueError(f"frames must be >= 2 (the first one is timed apart), got {frames}")
    times = []
    for _ in range(frames):
        t0 = time.perf_counter()
        renderer.render(scene, width, height)
        times.append((time.perf_counter() - t0) * 1e3)
    rest = np.asarray(times[1:])
    return {"first_ms": times[0], "median_ms": float(np.median(rest)), "min_ms": float(rest.min()),
            "mean_ms": float(rest.mean()), "frames": frames}
