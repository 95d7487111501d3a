r"""The comparison workflow: one scene rendered with several lobe models, measured against ``exact``.

What ``cubicbrdf render`` does, as a library call::

    from cubicbrdf.render.model_comparison import compare_models, open_backend
    from cubicbrdf.render.scene import builtin_scene

    with open_backend("auto", builtin_scene("default")) as backend:
        result = compare_models(builtin_scene("default"), ["exact", "combined", "schlick"], backend=backend)
    result.image          # the labelled grid with difference heat maps (uint8 sRGB)
    result.metrics        # per model: max/mean |d| linear, PSNR, FLIP against exact
    result.objects        # per object: its model, n or exponent map (source, convention, n range), pixels

Objects with an exponent map keep it whatever ``n`` says (``render --n`` sets
the others), and each model's metrics gain ``mapped_pixels``: the same
comparison over just the pixels of mapped objects.

A model is given as a name (``"combined"``), a ``MODEL:FORM`` name
(``"combined:monomial"``) or a pair ``(name, options)``; ``None`` keeps the
scene's own materials. The reference is ``exact`` (:math:`x^n`, the same
cosine), rendered first whenever there is something to compare.

Public objects: :class:`Backend`, :func:`open_backend`, :class:`Comparison`,
:func:`compare_models`, :func:`turntable`, :func:`model_label`, :func:`scene_for_model`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._optional import require

from ..lobes import model_key, parse_model_name
from .image_diff import compose_grid, difference_map, image_metrics, nice_ceiling, region_metrics
from .context import GLUnavailableError
from .tonemap import to_srgb8

__all__ = ["BACKENDS", "Backend", "Comparison", "compare_models", "model_label", "open_backend", "scene_for_model",
           "turntable"]

BACKENDS = ("auto", "gl", "cpu", "mitsuba")
REFERENCE = ("exact", {})
ModelSpec = tuple[str | None, Mapping[str, Any]]


def model_label(model: str | None, options: Mapping[str, Any] | None = None) -> str:
    """The label of a model in grids and metrics: its one spelling (:func:`~cubicbrdf.lobes.model_key`).

    Examples
    --------
    >>> model_label("combined", {"form": "monomial"}), model_label("exact"), model_label(None)
    ('combined:monomial', 'exact', 'scene materials')
    """
    return "scene materials" if model is None else model_key(model, options)


def _spec(model: Any) -> ModelSpec:
    if model is None:
        return (None, {})
    if isinstance(model, tuple):
        name, options = model
        return (None if name is None else str(name), dict(options))
    return parse_model_name(model)


class Backend:
    """One way to draw a scene: the GL renderer or the CPU ray-caster, one interface.

    Use :func:`open_backend`; ``close()`` (or ``with``) releases the GL objects.

    Attributes
    ----------
    kind : {"gl", "cpu", "mitsuba"}
    samples : int
        MSAA samples a pixel (1 on the CPU; Mitsuba's samples a pixel).
    device : str
        What draws: the GL renderer and version, or the CPU ray-caster.
    fallback : str or None
        Why the CPU stands in for GL, when ``open_backend("auto")`` found no GL.
    """

    def __init__(self, kind: str, samples: int = 4, fallback: str | None = None, *, spp: int = 64,
                 integrator: str = "direct", variant: str = "llvm_ad_rgb") -> None:
        self.kind, self.fallback, self.renderer = kind, fallback, None
        if kind == "mitsuba":  # the physical shading mode through Mitsuba 3 (render/mitsuba_backend.py)
            mitsuba = require("mitsuba", extra="mitsuba", feature="the mitsuba backend")
            from .mitsuba_backend import INTEGRATORS, MAX_SPP, VARIANTS

            if isinstance(spp, bool) or not isinstance(spp, int) or not 1 <= spp <= MAX_SPP:
                raise ValueError(f"spp must be an integer within 1..{MAX_SPP}, got {spp!r}")
            if integrator not in INTEGRATORS or variant not in VARIANTS:
                raise ValueError(f"integrator must be one of {INTEGRATORS} and variant one of {VARIANTS}, got "
                                 f"{integrator!r}, {variant!r}")
            self.spp, self.integrator, self.variant = spp, integrator, variant
            self.samples = spp
            self.device = f"Mitsuba {mitsuba.__version__} {variant}, {integrator} integrator, {spp} spp, box filter"
        elif kind == "gl":
            from .gl import Renderer

            self.renderer = Renderer(samples=samples)
            self.samples = self.renderer.samples
            dev = self.renderer.device
            self.device = f"{dev['renderer']} ({dev['version']})"
        else:
            self.samples = 1
            self.device = "numpy ray-caster (CPU)"

    def render(self, scene: Any, width: int, height: int) -> np.ndarray:
        """The linear float32 (H, W, 3) image of ``scene``."""
        return self.render_frame(scene, width, height)[0]

    def render_frame(self, scene: Any, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
        """The linear image and the (H, W) index of the object each pixel shows (-1: none, or several)."""
        if self.renderer is not None:
            frame = self.renderer.render(scene, width, height)
            return frame.linear, frame.object_index
        if self.kind == "mitsuba":
            from .mitsuba_backend import render_mitsuba

            frame = render_mitsuba(scene, width, height, spp=self.spp, integrator=self.integrator, variant=self.variant)
            return frame.linear, frame.object_index
        from .cpu import render_cpu

        frame = render_cpu(scene, width, height)
        return frame.linear, frame.object_index

    def close(self) -> None:
        """Release the GL renderer (and its context); safe to call twice."""
        if self.renderer is not None:
            self.renderer.release()
            self.renderer = None

    def __enter__(self) -> Backend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_backend(kind: str = "auto", scene: Any = None, samples: int = 4, **mitsuba: Any) -> Backend:
    """Open a backend for ``scene``.

    Parameters
    ----------
    kind : {"auto", "gl", "cpu", "mitsuba"}
        ``gl``: OpenGL or :class:`GLUnavailableError`; ``cpu``: the
        ray-caster, ``ValueError`` if ``scene`` has more than analytic
        spheres; ``auto``: GL, and without GL the CPU where it can draw
        ``scene`` (the reason is kept in :attr:`Backend.fallback`);
        ``mitsuba``: Mitsuba 3 (the physical shading mode only;
        :mod:`cubicbrdf.render.mitsuba_backend`).
    samples : int
        MSAA samples for GL (a power of two the context supports).
    **mitsuba
        ``spp``, ``integrator`` ("direct", "path"), ``variant`` for the mitsuba backend.
    """
    from .cpu import cpu_unsupported

    if kind not in BACKENDS:
        raise ValueError(f"backend must be one of {', '.join(map(repr, BACKENDS))}, got {kind!r}")
    if kind == "mitsuba":
        return Backend("mitsuba", **mitsuba)
    unsupported = cpu_unsupported(scene) if scene is not None else []
    if kind == "cpu":
        if unsupported:
            raise ValueError(f"the cpu backend draws analytic spheres only; scene {scene.name!r} also has "
                             f"{', '.join(map(repr, unsupported))} (use the gl backend, or the spheres scene)")
        return Backend("cpu")
    try:
        return Backend("gl", samples)
    except GLUnavailableError as exc:
        if kind == "gl":
            raise
        if unsupported:
            raise GLUnavailableError(f"{exc}; the CPU renderer cannot stand in: it draws analytic spheres only, and "
                                     f"scene {scene.name!r} has {', '.join(map(repr, unsupported))}") from None
        return Backend("cpu", fallback=str(exc))


@dataclass(frozen=True)
class Comparison:
    """The renders of one comparison and their metrics against ``exact``.

    Attributes
    ----------
    shown : list of str
        Labels of the requested models, in order.
    panels : list of str
        Labels in the grid: ``exact`` first when it was rendered, then the others.
    linear, images8 : dict
        Per label: the linear float32 image and its 8-bit sRGB version.
    differences : dict
        Per label other than ``exact``: :func:`~cubicbrdf.render.image_diff.difference_map` against it.
    metrics : dict
        Per label other than ``exact``: :func:`~cubicbrdf.render.image_diff.image_metrics`, plus
        ``mapped_pixels`` (:func:`~cubicbrdf.render.image_diff.region_metrics` over the pixels of
        objects with an exponent map) when the scene has any.
    render_ms : dict
        Per label: wall-clock milliseconds of its render (the first compiles shaders).
    objects : list of dict
        Per object of the scene: ``name``, ``shape``, ``scene_model`` (its own material's model), ``n`` (the exponent,
        or None where a map gives it), ``exponent_map`` (None, or its
        source, convention, size, r and n ranges) and ``pixels`` (how many
        pixels show only it, in the first render).
    """

    scene_name: str
    width: int
    height: int
    n: float | None
    tonemap: str
    exposure: float
    backend: str
    device: str
    samples: int
    shown: list[str]
    panels: list[str]
    linear: dict[str, np.ndarray]
    images8: dict[str, np.ndarray]
    differences: dict[str, np.ndarray] = field(default_factory=dict)
    metrics: dict[str, dict[str, Any]] = field(default_factory=dict)
    render_ms: dict[str, float] = field(default_factory=dict)
    objects: list[dict[str, Any]] = field(default_factory=list)

    @property
    def vmax(self) -> float:
        """The shared end of the heat maps' scale: :func:`nice_ceiling` of the largest difference."""
        return nice_ceiling(max((float(d.max()) for d in self.differences.values()), default=0.0))

    def grid(self, vmax: float | None = None) -> np.ndarray:
        """The labelled grid: every panel over its heat map against ``exact`` (uint8 sRGB)."""
        panels = [("exact (reference)" if label == "exact" else label, self.images8[label]) for label in self.panels]
        diffs = [None if label == "exact" else (f"|{label} - exact|", self.differences[label]) for label in self.panels]
        n_text = f"n = {self.n:g} everywhere" if self.n is not None else "n from the scene"
        title = (f"scene {self.scene_name!r}, {n_text}, {self.width}x{self.height}, "
                 f"{self.backend} ({self.device.split(' (')[0]})")
        return compose_grid(panels, diffs, self.vmax if vmax is None else vmax, title=title)

    @property
    def image(self) -> np.ndarray:
        """What ``cubicbrdf render`` writes: the grid for several models, else the one model's image."""
        return self.grid() if len(self.shown) > 1 else self.images8[self.shown[0]]

    def to_json(self) -> dict[str, Any]:
        """The metrics document of ``cubicbrdf render --metrics``."""
        return {
            "scene": self.scene_name, "size": [self.width, self.height], "backend": self.backend,
            "device": self.device, "samples": self.samples, "tonemap": self.tonemap, "exposure": self.exposure,
            "n": self.n, "reference": "exact", "models": self.metrics, "render_ms": self.render_ms,
            "objects": self.objects,
            "notes": "max_abs_linear/mean_abs_linear: linear images; psnr_db (null = identical) and flip: 8-bit sRGB images; "
                     "mapped_pixels: the same over the pixels of objects whose n comes from an exponent map "
                     "(no flip: it is an image metric); objects[].n: null where an exponent map gives n",
        }


def _plan(models: Sequence[Any], reference: bool) -> tuple[list[ModelSpec], list[ModelSpec], list[ModelSpec]]:
    """(shown, rendered, panels): the requested specs, those rendered (exact first) and the grid's."""
    shown: list[ModelSpec] = []
    for model in models:
        spec = _spec(model)
        if spec not in shown:
            shown.append(spec)
    if not shown:
        raise ValueError("models must name at least one model")
    rendered = list(shown)
    if reference or len(shown) > 1:
        if REFERENCE in rendered:
            rendered.remove(REFERENCE)
        rendered.insert(0, REFERENCE)
    panels = rendered if len(shown) > 1 else shown
    return shown, rendered, panels


def scene_for_model(scene: Any, model: Any, n: float | None = None, camera: Any = None) -> Any:
    """``scene`` with every object on ``model`` (as :func:`compare_models` takes it; None keeps the
    materials), exponent ``n`` (None keeps each material's) and, optionally, another camera."""
    name, options = _spec(model)
    s = scene.with_overrides(name, n, **options)
    return s if camera is None else s.with_camera(camera)


def compare_models(scene: Any, models: Sequence[Any], *, backend: Backend, width: int = 640, height: int = 360,
                   n: float | None = None, tonemap: str | None = None, exposure: float | None = None,
                   camera: Any = None, reference: bool = False) -> Comparison:
    """Render ``scene`` with each model and compare each with ``exact``.

    Parameters
    ----------
    scene : Scene
    models : sequence
        Model names, ``MODEL:FORM`` names, ``(name, options)`` pairs or
        ``None`` (the scene's materials); duplicates are dropped.
    backend : Backend
        From :func:`open_backend` (the caller closes it).
    width, height : int
        Size of one panel.
    n : float, optional
        Exponent for every object (default: each material's own).
    tonemap, exposure : optional
        Display transform of the 8-bit images (default: the scene's).
    camera : Camera, optional
        Another viewpoint (turntables).
    reference : bool, default False
        Render ``exact`` and the metrics even for one model (always done for several).

    Returns
    -------
    Comparison
    """
    shown, rendered, panels = _plan(models, reference)  # exponents beyond MAX_RENDER_N: the renderers refuse
    tonemap = scene.tonemap if tonemap is None else tonemap
    exposure = scene.exposure if exposure is None else exposure
    linear, times = {}, {}
    object_index = None
    for spec in rendered:
        label = model_label(*spec)
        t0 = time.perf_counter()
        linear[label], index = backend.render_frame(scene_for_model(scene, spec, n, camera), width, height)
        times[label] = (time.perf_counter() - t0) * 1e3
        object_index = index if object_index is None else object_index  # the geometry is the same for every model
    images8 = {label: to_srgb8(img, tonemap, exposure) for label, img in linear.items()}
    mapped = [i for i, obj in enumerate(scene.objects) if obj.mapped]
    mapped_mask = np.isin(object_index, mapped) if mapped else None
    differences, metrics = {}, {}
    if "exact" in linear:
        for spec in shown:
            label = model_label(*spec)
            if label == "exact":
                continue
            differences[label] = difference_map(linear["exact"], linear[label])
            metrics[label] = image_metrics(linear["exact"], linear[label], tonemap, exposure,
                                           images8["exact"], images8[label])
            if mapped_mask is not None:
                metrics[label]["mapped_pixels"] = region_metrics(linear["exact"], linear[label], mapped_mask,
                                                                 images8["exact"], images8[label])
    return Comparison(
        scene_name=scene.name, width=width, height=height, n=n, tonemap=tonemap, exposure=exposure,
        backend=backend.kind, device=backend.device, samples=backend.samples,
        shown=[model_label(*s) for s in shown], panels=[model_label(*s) for s in panels],
        linear=linear, images8=images8, differences=differences, metrics=metrics, render_ms=times,
        objects=_object_report(scene, n, object_index),
    )


def _object_report(scene: Any, n: float | None, object_index: np.ndarray) -> list[dict[str, Any]]:
    """Per object: what gives its exponent, and how many pixels show it."""
    from .scene.model import Sphere

    counts = np.bincount(object_index[object_index >= 0].ravel(), minlength=len(scene.objects))
    report = []
    for i, obj in enumerate(scene.objects):
        report.append({
            "name": obj.name, "shape": "sphere" if isinstance(obj.shape, Sphere) else "mesh",
            "scene_model": obj.material.label,
            "n": None if obj.mapped else (obj.material.n if n is None else float(n)),
            "exponent_map": obj.exponent_map.describe() if obj.mapped else None,
            "pixels": int(counts[i]),
        })
    return report


def turntable(scene: Any, models: Sequence[Any], frames: int, *, backend: Backend, width: int = 640,
              height: int = 360, n: float | None = None, tonemap: str | None = None, exposure: float | None = None,
              progress: Callable[[int, int], None] | None = None) -> tuple[list[np.ndarray], Comparison]:
    """``frames`` images of the camera orbiting the scene's target once (grids for several models).

    One heat-map scale for the whole animation, from its first frame.
    ``progress(done, frames)`` is called after each frame. Returns the uint8
    images and the last frame's :class:`Comparison`.
    """
    images: list[np.ndarray] = []
    vmax = None
    last = None
    for k in range(frames):
        last = compare_models(scene, models, backend=backend, width=width, height=height, n=n, tonemap=tonemap,
                              exposure=exposure, camera=scene.camera.orbit(360.0 * k / frames))
        if len(last.shown) > 1:
            vmax = last.vmax if vmax is None else vmax
            images.append(last.grid(vmax))
        else:
            images.append(last.image)
        if progress is not None:
            progress(k + 1, frames)
    return images, last
