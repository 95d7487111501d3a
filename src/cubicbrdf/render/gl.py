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
  not tone mapped (that is :mod:`cubicbrdf.render.tonemap`'s job). A second
  attachment records which object each pixel shows (for per-object metrics).
- An object with an exponent map
  (:mod:`cubicbrdf.render.exponent_maps`) has no coefficient uniforms: its
  map is an R32F texture of the convention's parameter r (``LINEAR``
  filter, no mip-maps, ``REPEAT`` in u, ``CLAMP_TO_EDGE`` in v), and per
  fragment the shader samples r at the fragment's (u, v), turns it into n
  with the convention's function (``glsl/conventions.glsl``) and n into
  the lobe's coefficients with the model's ``from_n``
  (:func:`cubicbrdf.glsl.in_shader.from_n_call`). Meshes carry (u, v) per
  vertex; analytic spheres compute longitude/latitude from the ray-cast
  normal (:func:`~cubicbrdf.render.exponent_maps.sphere_uv`). The paper's
  monomial forms follow a map with their formulas as written, computed per
  fragment in float32 (no accuracy bound: that is what they show); a model
  registered without an in-shader ``from_n`` cannot: ``ValueError``.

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
from ..lobes import ResolvedModel
from .context import describe_context, supported_samples
from .limits import check_render_exponents, check_size
from .resources import GLResources, shader_file
from .meshes import Mesh, sphere_proxy_mesh
from .exponent_maps import ExponentMap
from .scene.model import MAX_LIGHTS, Material, Scene, Sphere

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
    object_index : numpy.ndarray, (H, W) int, optional
        Index into ``scene.objects`` of the object every sample of the pixel
        saw; -1 for the background and for pixels shared by several objects
        (or by an object and the background).
    """

    linear: np.ndarray
    alpha: np.ndarray
    object_index: np.ndarray | None = None


_INV_TWO_PI = 0.15915494309189535
_INV_PI = 0.3183098861837907


def _mapped_call(choice: ResolvedModel) -> tuple[str, tuple[str, ...]]:
    """The model's in-shader ``from_n`` call and the names of its free options (uniforms ``u_option_<name>``)."""
    from ..glsl.in_shader import from_n_call, from_n_options

    if not choice.shader.from_n:
        raise ValueError(f"model {choice.key!r} has no in-shader coefficients (from_n), so it cannot follow an exponent "
                         f"map on the GL renderer")
    return from_n_call(choice), tuple(from_n_options(choice))


SCALE_TABLE_SIZE = 128
SCALE_TABLE_OCTAVES = 17.0
"""Physical shading of a mapped object: ln(c_n / ((n + 2)/2 pi)) tabulated at log2 n = j 17/127 (n up to 2^17,
beyond the conventions' largest exponent 1e5) and interpolated linearly per fragment."""

_PAPER_ACCUMULATE = "colour += cubicbrdf_illumination(N, L, V, u_light_rgb[i].rgb, m, f);"
# physical shading: glsl/illumination.glsl's function (the microfacet BRDF; Phong materials: phong_brdf's)
_PHYSICAL_ACCUMULATE = (
    "vec3 irradiance = u_light_rgb[i].rgb * (lv.w > 0.5 ? 1.0 / dot(to_light, to_light) : 1.0);  // inverse-square\n"
    "        colour += cubicbrdf_physical_illumination(N, L, V, irradiance, m, f, c_n);")


def scale_table(lobe_key: str | ResolvedModel, options: Any = ()) -> np.ndarray:
    """The table of :data:`SCALE_TABLE_SIZE` values ln(c_n / ((n + 2)/2 pi)) a mapped object's physical shading reads.

    ``lobe_key`` is a method name (with ``options``) or a :class:`~cubicbrdf.lobes.ResolvedModel`.
    """
    from ..physical import normalization

    log2n = np.linspace(0.0, SCALE_TABLE_OCTAVES, SCALE_TABLE_SIZE)
    n = 2.0**log2n
    return np.log(normalization(n, lobe_key, **dict(options)) * (2 * np.pi) / (n + 2))


@cache
def _fragment_source(choice: ResolvedModel, sphere: bool, early_out: bool = False,
                     convention: str | None = None, shading: str = "paper") -> str:
    """The fragment shader of one lobe, its model resolved (a material's ``resolved``)."""
    from ..conventions import CONVENTION_FUNCTIONS
    from ..glsl import glsl_source
    from ..glsl.export import illumination_source
    from ..glsl.in_shader import from_n_library

    lobe = shader_lobe(choice)
    skip = early_out and lobe.support is not None
    library = library_source([choice.key])
    if convention is None:
        declarations = ""
        setup = f"{lobe.struct} lobe = {lobe.load}(u_lobe);"
    else:  # n from the exponent map, coefficients per fragment
        call, free = _mapped_call(choice)
        library += "\n" + from_n_library([call]) + "\n" + glsl_source("conventions")
        declarations = "uniform sampler2D u_exponent_map;   // r of the map's convention (LINEAR, u repeats, v clamps)\n"
        declarations += "".join(f"uniform float u_option_{name};\n" for name in free)
        # latitude as atan(N_y, |N_xz|), not asin(N_y): llvmpipe's asin is off by up to 3.9e-4 rad, its atan by
        # 3.4e-6 (measured), and at a map's sharp edge that error in v becomes an error in r
        uv = (f"vec2(0.5 + atan(N.x, N.z) * {_INV_TWO_PI}, 0.5 + atan(N.y, length(N.xz)) * {_INV_PI})"
              if sphere else "v_uv")
        options = "".join(f"float {name} = u_option_{name};\n    " for name in free)
        setup = (f"vec2 uv = {uv};  // the sphere's longitude/latitude, or the mesh's own\n"
                 f"    float n = {CONVENTION_FUNCTIONS[convention]}(texture(u_exponent_map, uv).r);\n"
                 f"    {options}{lobe.struct} lobe = {call};")
        if shading == "physical":  # c_n per fragment from the host's table (linear in log2 n)
            declarations += f"uniform float u_scale_table[{SCALE_TABLE_SIZE}];  // ln(c_n / ((n + 2) / 2 pi))\n"
            step = SCALE_TABLE_OCTAVES / (SCALE_TABLE_SIZE - 1)
            setup += (f"\n    float at = clamp(log2(n) / {step!r}, 0.0, {SCALE_TABLE_SIZE - 1.0!r});\n"
                      f"    int j = min(int(at), {SCALE_TABLE_SIZE - 2});\n"
                      f"    float c_n = (n + 2.0) * {_INV_TWO_PI} * exp(mix(u_scale_table[j], u_scale_table[j + 1], at - float(j)));")
    if shading == "physical" and convention is None:
        setup += "\n    float c_n = u_scale;"
    return Template(shader_file("scene.frag")).substitute(
        defines="#define CUBICBRDF_SPHERE 1" if sphere else "",
        library=library,
        illumination=illumination_source("glsl"),
        max_lights=MAX_LIGHTS,
        struct=lobe.struct,
        map_declarations=declarations,
        lobe_setup=setup,
        prologue=f"float support = {lobe.support}(lobe);  // the lobe is exactly 0 at x <= support" if skip else "",
        evaluate=(f"float f = 0.0;\n        if (x > support) f = {lobe.function}(x, lobe);" if skip
                  else f"float f = {lobe.function}(x, lobe);"),
        ambient="vec3(0.0)" if shading == "physical" else "m.ambient",
        accumulate=_PHYSICAL_ACCUMULATE if shading == "physical" else _PAPER_ACCUMULATE,
    )


def _f4(values: Any) -> bytes:
    return np.asarray(values, dtype=np.float32).tobytes()


def _frame_uniforms(scene: Scene, width: int, height: int) -> dict[str, bytes]:
    """The uniforms every program of a frame shares: camera, ambient light and the lights."""
    cam = scene.camera
    view_proj = (cam.projection_matrix(width / height) @ cam.view_matrix()).astype(np.float32)
    light_vec = np.zeros((MAX_LIGHTS, 4), np.float32)
    light_rgb = np.zeros((MAX_LIGHTS, 4), np.float32)
    for i, light in enumerate(scene.lights):
        light_vec[i] = (*light.vector, 1.0 if light.kind == "point" else 0.0)
        light_rgb[i, :3] = light.radiance
    return {
        "u_view_proj": view_proj.T.tobytes(),  # GLSL matrices are column-major
        "u_eye": _f4(cam.eye),
        "u_ambient": _f4(scene.ambient),
        "u_light_count": np.int32(len(scene.lights)).tobytes(),
        "u_light_vec": light_vec.tobytes(),
        "u_light_rgb": light_rgb.tobytes(),
    }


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
        self._programs: dict[tuple[str, bool, str | None], Any] = {}
        self._meshes: dict[Any, tuple[Mesh, Any, Any]] = {}
        self._vaos: dict[tuple[tuple[str, bool, str | None], Any], Any] = {}
        self._maps: dict[int, tuple[ExponentMap, Any]] = {}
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

    def _program(self, choice: ResolvedModel, sphere: bool, convention: str | None = None,
                 shading: str = "paper") -> Any:
        key = (choice.key, sphere, convention, shading)  # one program a form: other options are uniforms
        if key not in self._programs:
            self._programs[key] = self.gl.program(shader_file("scene.vert"),
                                                  _fragment_source(choice, sphere, self.early_out, convention, shading))
        return self._programs[key]

    def _map_texture(self, exponent_map: ExponentMap) -> Any:
        key = id(exponent_map)
        if key not in self._maps:
            h, w = exponent_map.values.shape
            data = np.ascontiguousarray(exponent_map.values[::-1], dtype=np.float32)  # GL's row 0 is v = 0
            tex = self.gl.texture((w, h), 1, data.tobytes(), dtype="f4")
            tex.filter = (self.ctx.LINEAR, self.ctx.LINEAR)
            tex.repeat_x, tex.repeat_y = True, False
            self._maps[key] = (exponent_map, tex)  # the map is kept so that id() stays unique
        return self._maps[key][1]

    def _mesh_buffers(self, key: Any, mesh: Mesh) -> tuple[Any, Any]:
        if key not in self._meshes:
            uvs = mesh.uvs if mesh.uvs is not None else np.zeros((len(mesh.positions), 2), np.float32)
            interleaved = np.hstack([mesh.positions, mesh.normals, uvs]).astype(np.float32)
            vbo = self.gl.buffer(interleaved.tobytes())
            ibo = self.gl.buffer(mesh.faces.astype(np.uint32).tobytes())
            self._meshes[key] = (mesh, vbo, ibo)  # the mesh is kept so that id(mesh) stays unique
        _, vbo, ibo = self._meshes[key]
        return vbo, ibo

    def _vao(self, prog_key: tuple[str, bool, str | None], mesh_key: Any, mesh: Mesh) -> Any:
        key = (prog_key, mesh_key)
        if key not in self._vaos:
            vbo, ibo = self._mesh_buffers(mesh_key, mesh)
            prog = self._programs[prog_key]
            # a compiler drops the attributes a program does not read (the sphere program computes
            # normals itself; only mapped mesh programs read in_uv): skip those bytes
            parts = [("3f", "3x4", "in_position"), ("3f", "3x4", "in_normal"), ("2f", "2x4", "in_uv")]
            fmt = " ".join(used if name in prog else skipped for used, skipped, name in parts)
            layout = (vbo, fmt, *(name for _, _, name in parts if name in prog))
            self._vaos[key] = self.gl.vertex_array(prog, [layout], index_buffer=ibo, index_element_size=4)
        return self._vaos[key]

    def _ensure_targets(self, width: int, height: int) -> None:
        if self._size == (width, height):
            return
        self._release_targets()
        gl = self.gl
        resolved = gl.renderbuffer((width, height), 4, dtype="f4")
        objects = gl.renderbuffer((width, height), 2, dtype="f4")
        self._targets.update(resolved=resolved, objects=objects)
        if self.samples > 1:
            colour = gl.renderbuffer((width, height), 4, samples=self.samples, dtype="f4")
            ms_objects = gl.renderbuffer((width, height), 2, samples=self.samples, dtype="f4")
            depth = gl.depth_renderbuffer((width, height), samples=self.samples)
            self._targets.update(ms_colour=colour, ms_objects=ms_objects, ms_depth=depth)
            self._targets["ms_fbo"] = gl.framebuffer([colour, ms_objects], depth)
            self._targets["fbo"] = gl.framebuffer([resolved, objects])
            self._targets["objects_fbo"] = gl.framebuffer([ms_objects])  # to clear the object ids to 0 alone
        else:
            depth = gl.depth_renderbuffer((width, height))
            self._targets["depth"] = depth
            self._targets["fbo"] = gl.framebuffer([resolved, objects], depth)
            self._targets["objects_fbo"] = gl.framebuffer([objects])
        self._readback = np.empty((height, width, 4), np.float32)
        self._object_readback = np.empty((height, width, 2), np.float32)
        self._size = (width, height)

    def _release_targets(self) -> None:
        self.gl.release(*(self._targets.pop(name, None)
                          for name in ("objects_fbo", "ms_fbo", "fbo", "ms_colour", "ms_objects", "ms_depth", "depth", "resolved",
                                       "objects")))
        self._size = None
        self._readback = None

    def _lobe_values(self, material: Material) -> dict[str, float]:
        """The lobe's coefficient uniforms (float64 on the host) at the material's n."""
        key = ("lobe", material.resolved, material.n)
        if key not in self._uniform_cache:
            self._uniform_cache[key] = shader_uniforms(material.resolved, material.n)
        return self._uniform_cache[key]

    def _physical_values(self, material: Material) -> dict[str, Any]:
        """Physical shading's per-object uniforms: c_n (float64 on the host), rho_d and F0 clipped to [0, 1]."""
        from ..physical import normalization

        key = ("scale", material.resolved, material.n)
        if key not in self._uniform_cache:
            self._uniform_cache[key] = float(normalization(material.n, material.resolved))
        return {"u_scale": self._uniform_cache[key], "u_k_d": 1.0, "u_k_s": 1.0,
                "u_diffuse": np.clip(np.multiply(material.k_d, material.diffuse_color), 0, 1),
                "u_specular": np.clip(np.multiply(material.k_s, material.specular_color), 0, 1)}

    def _scale_table(self, material: Material) -> bytes:
        key = ("table", material.resolved)
        if key not in self._uniform_cache:
            self._uniform_cache[key] = _f4(scale_table(material.resolved))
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
        # compile before touching framebuffers, so a shader error leaves nothing half done
        draws = self._plan_draws(scene)
        self._ensure_targets(width, height)
        frame_uniforms = _frame_uniforms(scene, width, height)
        self._clear_targets(scene, width, height)
        done: set[tuple[str, bool, str | None, str]] = set()
        for index, draw in enumerate(draws):
            prog_key, prog = draw[1], draw[2]
            if prog_key not in done:  # the frame's uniforms, once a program
                for name, data in frame_uniforms.items():
                    if name in prog:
                        prog[name].write(data)
                done.add(prog_key)
            self._draw_object(index, draw, scene.shading)
        return self._read_frame()

    def _plan_draws(self, scene: Scene) -> list[tuple[Any, ...]]:
        """Per object: (object, program key, program, lobe uniforms, mesh key, mesh), every program compiled."""
        draws = []
        for index, obj in enumerate(scene.objects):
            choice = obj.material.resolved
            values = self._lobe_values(obj.material)
            sphere = isinstance(obj.shape, Sphere)
            convention = obj.exponent_map.convention if obj.mapped else None
            try:
                prog = self._program(choice, sphere, convention, scene.shading)
            except ValueError as exc:  # a model without in-shader coefficients on a mapped object
                raise ValueError(f"scene {scene.name!r}: objects[{index}] {obj.name!r}: {exc}") from None
            if sphere:
                mesh_key = ("sphere", obj.shape.center, obj.shape.radius)
                mesh = self._meshes[mesh_key][0] if mesh_key in self._meshes else sphere_proxy_mesh(obj.shape.center, obj.shape.radius, SPHERE_SUBDIVISIONS)
            else:
                mesh_key, mesh = id(obj.shape), obj.shape
            draws.append((obj, (choice.key, sphere, convention, scene.shading), prog, values, mesh_key, mesh))
        return draws

    def _clear_targets(self, scene: Scene, width: int, height: int) -> None:
        """Bind the (multisampled) target, set the fixed state and clear colour, depth and object ids."""
        ctx = self.ctx
        target = self._targets["ms_fbo"] if self.samples > 1 else self._targets["fbo"]
        target.use()
        ctx.viewport = (0, 0, width, height)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE | ctx.BLEND)
        target.clear(*scene.background, 0.0, depth=1.0)
        self._targets["objects_fbo"].clear(0.0, 0.0, 0.0, 0.0)  # the background is object 0 - 1 = -1
        target.use()

    def _draw_object(self, index: int, draw: tuple[Any, ...], shading: str) -> None:
        """Set one object's material, exponent map or lobe uniforms and draw it."""
        obj, prog_key, prog, values, mesh_key, mesh = draw
        m = obj.material
        per_object = {
            "u_k_a": m.k_a, "u_k_d": m.k_d, "u_k_s": m.k_s,
            "u_diffuse": m.diffuse_color, "u_specular": m.specular_color,
            "u_phong": 1.0 if m.cosine == "phong" else 0.0,
            "u_object": float(index + 1),
        }
        if shading == "physical":
            per_object.update(self._physical_values(m))
        if prog_key[1]:
            per_object["u_sphere"] = (*obj.shape.center, obj.shape.radius)
        for name, value in per_object.items():
            if name in prog:
                prog[name].write(_f4(value))
        if obj.mapped:
            self._map_texture(obj.exponent_map).use(0)
            prog["u_exponent_map"].value = 0
            if shading == "physical":
                prog["u_scale_table"].write(self._scale_table(m))
            for name, value in m.resolved.options.items():  # with the model's defaults (power_k's k = 4)
                if f"u_option_{name}" in prog:
                    prog[f"u_option_{name}"].value = float(value)
        else:
            for field, value in values.items():
                name = f"u_lobe.{field}"
                if name in prog:  # a driver may drop a field the lobe does not read
                    prog[name].value = float(value)
        self._vao(prog_key, mesh_key, mesh).render()

    def _read_frame(self) -> RenderResult:
        """Resolve the samples and read the linear image, alpha and object index back (top row first)."""
        if self.samples > 1:
            self.ctx.copy_framebuffer(self._targets["fbo"], self._targets["ms_fbo"])
        self._targets["fbo"].read_into(self._readback, attachment=0, components=4, dtype="f4")
        self._targets["fbo"].read_into(self._object_readback, attachment=1, components=2, dtype="f4")
        flipped = self._readback[::-1]  # GL's row 0 is the bottom
        ids = self._object_readback[::-1]
        # every sample saw one object k + 1 exactly when the resolved mean of its square is the mean squared
        single = (ids[..., 0] >= 1) & (ids[..., 1] == ids[..., 0] * ids[..., 0]) & (ids[..., 0] == np.rint(ids[..., 0]))
        index = np.where(single, np.rint(ids[..., 0]).astype(np.int64) - 1, -1)
        return RenderResult(np.ascontiguousarray(flipped[..., :3]), np.ascontiguousarray(flipped[..., 3]), index)

    # -- lifetime -------------------------------------------------------------------------------

    def release(self) -> None:
        """Free every GL object this renderer made (and its context, if it made it). Safe to call twice."""
        if self._released:
            return
        self.gl.close()
        self._targets.clear()
        self._vaos.clear()
        self._meshes.clear()
        self._maps.clear()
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
