"""The ``render`` subcommand: scenes shaded with any lobe model, compared against ``exact``.

``cubicbrdf render`` with no arguments is the main job: the default scene
with ``exact``, ``combined`` and ``schlick`` as a labelled grid with
difference heat maps, written to ``./cubicbrdf-render.png``, and the metrics
printed. Every input and every output path is checked before anything is
rendered; the outputs are written under temporary names and renamed into
place together (:class:`cubicbrdf.cli._outputs.Outputs`), so a failure,
Ctrl-C or SIGTERM leaves every existing file as it was and nothing partial.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .._optional import require, require_extra
from ..render.limits import FPS_RANGE, MAX_BENCHMARK_FRAMES, MAX_FRAMES, MAX_RENDER_N
from ._common import UsageError, error_line, model_spec, number
from ._inputs import GuardedOutputs, Inputs, scene_inputs
from ._outputs import Outputs

DEFAULT_OUTPUT = "cubicbrdf-render.png"
DEFAULT_MODELS = ("exact", "combined", "schlick")
DEFAULT_SIZE = (640, 360)
IMAGE_SUFFIXES = (".png",)
ANIMATION_SUFFIXES = (".gif", ".mp4")
FLOAT_SUFFIXES = (".npy", ".exr")
MAX_SAMPLES = 64  # what any GL implementation offers at most; the context's own limit is checked too


def _err(message: str) -> None:
    print(f"cubicbrdf render: {message}", file=sys.stderr)


# -- argument checks (all before rendering) ----------------------------------------------------------


def _parse_size(text: str) -> tuple[int, int]:
    from ..render.scene import MAX_SIZE

    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text or "")
    if not m:
        raise UsageError(f"cubicbrdf render: --size must be WxH (e.g. 640x360), got {text!r}")
    w, h = int(m[1]), int(m[2])
    if not (1 <= w <= MAX_SIZE and 1 <= h <= MAX_SIZE):
        raise UsageError(f"cubicbrdf render: --size {text!r}: width and height must be within 1..{MAX_SIZE}")
    return w, h


def _parse_models(text: str | None) -> list[tuple[str, dict[str, Any]]] | None:
    """``"exact,combined:monomial"`` -> [("exact", {}), ("combined", {"form": "monomial"})]."""
    if text is None:
        return None
    specs = []
    for item in text.split(","):
        if not item.strip():
            raise UsageError(f"cubicbrdf render: --models has an empty name in {text!r}")
        spec = model_spec(item, "cubicbrdf render: --models")
        if spec not in specs:
            specs.append(spec)
    return specs


def _exr_writable() -> bool:
    """Whether the openexr package (a dependency, with wheels) is importable here."""
    try:
        import OpenEXR  # noqa: F401
        return True
    except ImportError:
        return False


def _mp4_backend() -> str | None:
    for module, name in (("imageio_ffmpeg", "ffmpeg"), ("av", "pyav")):
        try:
            __import__(module)
            return name
        except ImportError:
            continue
    return None


# -- writers (each writes the temporary file it is given) ------------------------------------------------


def _png_writer(image: np.ndarray):
    Image = require("PIL.Image", extra="render", feature="PNG output")

    return lambda tmp: Image.fromarray(image).save(tmp, format="PNG")


def _float_writer(path: Path, linear: np.ndarray):
    data = np.ascontiguousarray(linear, dtype=np.float32)
    if path.suffix.lower() == ".npy":
        def write(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.save(fh, data)
    else:
        def write(tmp: Path) -> None:
            from ..render.exr import write_exr

            write_exr(tmp, data)
    return write


def _animation_writer(path: Path, frames: list[np.ndarray], fps: float):
    def write(tmp: Path) -> None:
        if path.suffix.lower() == ".gif":
            iio = require("imageio.v3", extra="render", feature="GIF output")

            iio.imwrite(tmp, np.stack(frames), extension=".gif", duration=1000.0 / fps, loop=0)
            return
        # H.264 wants even sizes
        stack = np.stack(frames)
        h, w = stack.shape[1:3]
        stack = np.pad(stack, ((0, 0), (0, h % 2), (0, w % 2), (0, 0)), mode="edge")
        if _mp4_backend() == "ffmpeg":
            iio2 = require("imageio.v2", extra="render", feature="MP4 output")

            iio2.mimwrite(tmp, list(stack), format="FFMPEG", fps=fps, codec="libx264", macro_block_size=1,
                          ffmpeg_log_level="error")
        else:
            iio = require("imageio.v3", extra="render", feature="MP4 output")

            iio.imwrite(tmp, stack, plugin="pyav", codec="libx264", fps=fps)

    return write


def _json_writer(doc: dict):
    return lambda tmp: Path(tmp).write_text(json.dumps(doc, indent=1) + "\n")


def _load_scene_with_progress(spec: str):
    """Load a scene; on a terminal, large meshes show their loading stages (rich, on stderr, then erased)."""
    from ..render.scene import load_scene

    if not sys.stderr.isatty():
        return load_scene(spec)
    Console = require("rich.console", extra="render", feature="progress bars").Console
    Progress = require("rich.progress", extra="render", feature="progress bars").Progress

    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("loading scene", total=None)
        return load_scene(spec, progress=lambda what, done, total: bar.update(task, description=what,
                                                                               completed=done, total=total))


# -- rendering --------------------------------------------------------------------------------------------


def _open_backend(requested: str | None, scene, samples: int, **mitsuba: Any):
    from ..render.model_comparison import open_backend
    from ..render.context import GLUnavailableError

    try:
        backend = open_backend(requested or "auto", scene, samples, **(mitsuba if requested == "mitsuba" else {}))
    except ValueError as exc:  # cpu for a scene it cannot draw, or more samples than the context offers
        option = "--samples" if "samples" in str(exc) else "--backend"
        value = samples if option == "--samples" else requested
        raise UsageError(f"cubicbrdf render: {option} {value}: {exc}") from None
    except GLUnavailableError as exc:
        raise _NoGL(f"no OpenGL: {exc}; install OpenGL as above (or try --scene spheres)") from None
    if backend.fallback:
        _err(f"no OpenGL: {backend.fallback}")
        _err("falling back to the CPU ray-caster (--backend cpu): same camera, lights, shading and tone map")
    return backend


class _NoGL(Exception):
    """No GL and no CPU fallback for this scene (exit code 1)."""


def _format_metric(value: float | None, fmt: str) -> str:
    return "inf" if value is None else format(value, fmt)


def _metrics_table(metrics: dict[str, dict[str, Any]]) -> str:
    lines = [f"{'model':<20} {'max|d| linear':>13} {'mean|d| linear':>14} {'PSNR dB':>8} {'FLIP':>8}"]
    for label, m in metrics.items():
        lines.append(f"{label:<20} {m['max_abs_linear']:>13.3e} {m['mean_abs_linear']:>14.3e} "
                     f"{_format_metric(m['psnr_db'], '.2f'):>8} {m['flip']:>8.5f}")
    return "\n".join(lines)


def _cmd_render(args: argparse.Namespace) -> int:
    from ..render.tonemap import check_exposure

    require_extra("render")  # before any check that imports it: one line naming the extra

    main_job = args.scene is None and args.models is None
    models = _parse_models(",".join(DEFAULT_MODELS) if main_job else args.models)
    width, height = _parse_size(args.size)
    frames = args.frames
    if frames is not None and not (1 <= frames <= MAX_FRAMES):
        raise UsageError(f"cubicbrdf render: --frames must be within 1..{MAX_FRAMES}, got {frames}")
    if args.samples is not None and args.backend in ("cpu", "mitsuba"):  # it would be ignored
        raise UsageError(f"cubicbrdf render: --samples {args.samples} is the gl backend's MSAA; --backend "
                         f"{args.backend} takes no --samples" + (" (its samples a pixel are --spp)"
                                                                 if args.backend == "mitsuba" else " (1 ray a pixel)"))
    args.samples = 4 if args.samples is None else args.samples
    if not (1 <= args.samples <= MAX_SAMPLES) or args.samples & (args.samples - 1):
        raise UsageError(f"cubicbrdf render: --samples must be a power of two within 1..{MAX_SAMPLES} "
                         f"(1, 2, 4, ...), got {args.samples}")
    if not (FPS_RANGE[0] <= args.fps <= FPS_RANGE[1]):  # NaN fails too
        raise UsageError(f"cubicbrdf render: --fps must be within {FPS_RANGE[0]:g}..{FPS_RANGE[1]:g}, got {args.fps:g}")
    if args.fps != 25.0 and frames is None:
        raise UsageError("cubicbrdf render: --fps is the frame rate of a turntable; it needs --frames")
    if args.benchmark is not None:
        if not (2 <= args.benchmark <= MAX_BENCHMARK_FRAMES):
            raise UsageError(f"cubicbrdf render: --benchmark must be within 2..{MAX_BENCHMARK_FRAMES} frames, "
                             f"got {args.benchmark}")
        if frames is not None:
            raise UsageError("cubicbrdf render: --benchmark times still frames; it does not go with --frames")
    if args.n is not None and not (np.isfinite(args.n) and 1 <= args.n <= MAX_RENDER_N):
        raise UsageError(f"cubicbrdf render: --n must be a finite number within 1..{MAX_RENDER_N:g} (beyond it "
                         f"the lobe is a mirror at float32), got {args.n:g}")
    if args.exposure is not None:
        try:
            check_exposure(args.exposure)
        except ValueError as exc:
            raise UsageError(f"cubicbrdf render: --exposure: {exc}") from None

    _check_physical_options(args)

    for option, text in (("-o", args.output), ("--float-out", args.float_out), ("--metrics", args.metrics)):
        if text and text.endswith(("/", os.sep)):  # Path() would drop the slash and write a file of that name
            raise UsageError(f"cubicbrdf render: {option} {text!r}: not a file name")
    output = Path(args.output if args.output is not None else
                  (DEFAULT_OUTPUT if frames is None else Path(DEFAULT_OUTPUT).with_suffix(".gif")))
    suffix = output.suffix.lower()
    if frames is None and suffix not in IMAGE_SUFFIXES:
        raise UsageError(f"cubicbrdf render: -o {str(output)!r} must end in .png (or .gif/.mp4 with --frames)")
    if frames is not None:
        if suffix not in ANIMATION_SUFFIXES:
            raise UsageError(f"cubicbrdf render: with --frames, -o {str(output)!r} must end in .gif or .mp4")
        if suffix == ".mp4" and _mp4_backend() is None:
            raise UsageError("cubicbrdf render: MP4 needs imageio's ffmpeg plugin (pip install imageio-ffmpeg) or "
                             "PyAV (pip install av), and neither is installed; write a .gif instead")
        if args.float_out or args.metrics:
            raise UsageError("cubicbrdf render: --float-out and --metrics describe one image; they do not go with --frames")
    float_out = Path(args.float_out) if args.float_out else None
    if float_out is not None:
        if float_out.suffix.lower() not in FLOAT_SUFFIXES:
            raise UsageError(f"cubicbrdf render: --float-out {str(float_out)!r} must end in .npy or .exr")
        if float_out.suffix.lower() == ".exr" and not _exr_writable():
            raise UsageError("cubicbrdf render: --float-out .exr: no OpenEXR writer here: it needs the openexr package "
                             "(pip install openexr); write FILE.npy instead (float32, H x W x 3, linear RGB)")
    metrics_path = Path(args.metrics) if args.metrics else None
    if metrics_path is not None and metrics_path.suffix.lower() != ".json":
        raise UsageError(f"cubicbrdf render: --metrics {str(metrics_path)!r} must end in .json")
    inputs = Inputs("cubicbrdf render")  # no output may replace the scene, its meshes or its exponent maps
    for path, what in scene_inputs(args.scene) if args.scene is not None else ():
        inputs.add(path, what)
    with GuardedOutputs("cubicbrdf render", inputs) as out:
        return _render_into(out, args, main_job, models, width, height, frames, output, float_out, metrics_path)


def _check_physical_options(args: argparse.Namespace) -> None:
    """--shading, --spp, --integrator, --mitsuba-variant: their combinations, before anything is rendered."""
    from ..render.mitsuba_backend import MAX_SPP

    mitsuba = args.backend == "mitsuba"
    if not mitsuba:
        for option, value in (("--spp", args.spp), ("--integrator", args.integrator),
                              ("--mitsuba-variant", args.mitsuba_variant)):
            if value is not None:
                raise UsageError(f"cubicbrdf render: {option} sets up Mitsuba; it needs --backend mitsuba")
        return
    if args.shading == "paper":
        raise UsageError("cubicbrdf render: --backend mitsuba renders --shading physical only (the paper's "
                         "illumination model is no BRDF a path tracer can sample)")
    if args.spp is not None and not (1 <= args.spp <= MAX_SPP):
        raise UsageError(f"cubicbrdf render: --spp must be within 1..{MAX_SPP}, got {args.spp}")
    if args.frames is not None:
        raise UsageError("cubicbrdf render: --backend mitsuba renders still frames; it does not go with --frames")
    if args.benchmark is not None:
        raise UsageError("cubicbrdf render: --benchmark times the rasteriser; it does not go with --backend mitsuba")
    mitsuba = require("mitsuba", extra="mitsuba", feature="--backend mitsuba")  # the CLI: exit 2, one line
    # The command's stderr holds its own lines only: errors reach it as exceptions (one line), and Mitsuba's
    # warnings, its coloured Ctrl-C notice among them (logged from its own SIGINT handler), stay out.
    mitsuba.set_log_level(mitsuba.LogLevel.Error)
    # Dr.Jit's LLVM backend (llvm_ad_rgb) needs a libLLVM it can use; Debian 12's libllvm19. The CLI,
    # not the library, points the process at it, unless the user already has.
    from ..integrations.mitsuba import LIBLLVM_HINT

    if os.path.exists(LIBLLVM_HINT):
        os.environ.setdefault("DRJIT_LIBLLVM_PATH", LIBLLVM_HINT)
    named = os.environ.get("DRJIT_LIBLLVM_PATH")
    if (args.mitsuba_variant or "llvm_ad_rgb").startswith("llvm") and named and not os.path.isfile(named):
        # Dr.Jit would print its own lines about it and fail half-way; an LLVM it cannot use aborts the process
        raise UsageError(f"cubicbrdf render: --mitsuba-variant llvm_ad_rgb: DRJIT_LIBLLVM_PATH {named!r} names no "
                         "file (unset it, point it at a libLLVM Dr.Jit can use, or use --mitsuba-variant scalar_rgb)")


def _check_physical_exponents(scene, args: argparse.Namespace) -> None:
    """Physical shading needs each lobe's c_n (Mitsuba also its sampling table): the exponents they take, up front."""
    from ..render.mitsuba_backend import ObjectValueError, check_scene

    try:
        check_scene(scene, sampling=args.backend == "mitsuba")
    except ObjectValueError as exc:
        by_n = args.n is not None and not scene.objects[exc.index].mapped
        where = f"--n {args.n:g}" if by_n else f"--scene {args.scene or 'default'!r}"
        raise UsageError(f"cubicbrdf render: {where}: physical shading: {exc}") from None


def _render_into(out: Outputs, args: argparse.Namespace, main_job: bool, models, width: int, height: int,
                 frames: int | None, output: Path, float_out: Path | None, metrics_path: Path | None) -> int:
    """Check, render, write (all outputs together) and report: the ``render`` command once its arguments are read."""
    # what to render: the listed models (or the scene's own materials), plus exact when compared
    shown: list[tuple[str | None, dict[str, Any]]] = models if models is not None else [(None, {})]
    grid = len(shown) > 1
    want_metrics = grid or metrics_path is not None or main_job
    # exact is the reference: rendered too (first) when there is anything to compare
    rendered = len(shown) + (1 if want_metrics and ("exact", {}) not in shown else 0)
    # every output path is checked (and a temporary file held beside it) before anything is loaded
    targets = _reserve_outputs(out, shown, output, float_out, metrics_path)
    scene, tonemap, exposure = _prepared_scene(args, shown)
    _check_frame_size(args, width, height, rendered, grid, frames)

    backend = _open_backend(args.backend, scene, args.samples, spp=args.spp or 64, integrator=args.integrator or "direct",
                            variant=args.mitsuba_variant or "llvm_ad_rgb")
    options = dict(backend=backend, width=width, height=height, n=args.n, tonemap=tonemap, exposure=exposure)
    try:
        if frames is None:
            result, bench = _write_still(out, args, targets, scene, shown, want_metrics, options)
            times, metrics = result.render_ms, result.metrics
        else:
            result, bench = _write_turntable(out, args, targets[0], output, scene, shown, frames, options), None
            times, metrics = result.render_ms, {}
    finally:
        backend.close()
    written = out.commit()  # all outputs together, or none

    for path in written:
        print(f"wrote {path.resolve()}")
    _report(args, backend, scene, shown, width, height, frames, times, bench)
    if metrics:
        _report_metrics(result, metrics, tonemap, exposure)
    return 0


def _reserve_outputs(out: Outputs, shown: list, output: Path, float_out: Path | None,
                     metrics_path: Path | None) -> tuple[Any, list[tuple[Path, str]], Any]:
    """The image's, the float images' (each with its model's label) and the metrics' reserved targets."""
    from ..render.model_comparison import model_label as _label

    output_target = out.reserve(output, "-o")
    float_targets: list[tuple[Path, str]] = []
    if float_out is not None:
        names = [(float_out, _label(*shown[0]))] if len(shown) == 1 else [
            (float_out.with_name(f"{float_out.stem}-{_label(*s).replace(':', '-')}{float_out.suffix}"), _label(*s))
            for s in shown]
        float_targets = [(out.reserve(path, "--float-out"), label) for path, label in names]
    metrics_target = out.reserve(metrics_path, "--metrics") if metrics_path is not None else None
    return output_target, float_targets, metrics_target


def _prepared_scene(args: argparse.Namespace, shown: list) -> tuple[Any, str, float]:
    """The scene in its shading, its exponents checked for every model shown, and the tone map and exposure."""
    from ..render.limits import check_render_exponents
    from ..render.model_comparison import scene_for_model
    from ..render.tonemap import TONEMAPS

    scene = _load_scene_with_progress(args.scene if args.scene is not None else "default")
    shading = args.shading or ("physical" if args.backend == "mitsuba" else scene.shading)  # Mitsuba: physical
    if shading != scene.shading:
        from dataclasses import replace

        scene = replace(scene, shading=shading)
    check_render_exponents(scene.with_overrides(None, args.n),
                           None if args.scene is None else f"cubicbrdf render: --scene {args.scene!r}")
    if shading == "physical":
        for spec in shown:  # each model the scene is rendered with (exact, the reference, has a closed form)
            _check_physical_exponents(scene_for_model(scene, spec, args.n), args)
    tonemap = args.tonemap if args.tonemap is not None else scene.tonemap
    exposure = args.exposure if args.exposure is not None else scene.exposure
    if tonemap not in TONEMAPS:  # pragma: no cover - argparse choices
        raise UsageError(f"cubicbrdf render: unknown --tonemap {tonemap!r}")
    return scene, tonemap, exposure


def _check_frame_size(args: argparse.Namespace, width: int, height: int, rendered: int, grid: bool,
                      frames: int | None) -> None:
    """Refuse sizes that do not fit before anything is allocated."""
    from ..render.scene import check_size

    cols = rendered if grid else 1
    grid_bytes = (2 * cols * width * (height + 40) * 3) if grid else width * height * 3
    try:
        check_size(width, height, samples=args.samples, backend="cpu" if args.backend == "mitsuba" else (args.backend or "gl"),
                   images=rendered,
                   extra_bytes=grid_bytes * (frames or 1))
    except ValueError as exc:
        raise UsageError(f"cubicbrdf render: --size {args.size}: {exc}") from None


def _write_still(out: Outputs, args: argparse.Namespace, targets: tuple, scene, shown: list, want_metrics: bool,
                 options: dict[str, Any]) -> tuple[Any, dict[str, Any] | None]:
    """Render the still comparison (and time it with ``--benchmark``) and write its outputs: (result, timing)."""
    from ..render.gl import time_frames
    from ..render.model_comparison import compare_models, scene_for_model
    from ..render.model_comparison import model_label as _label

    output_target, float_targets, metrics_target = targets
    result = compare_models(scene, shown, reference=want_metrics, **options)
    bench = None
    if args.benchmark:
        bench = time_frames(options["backend"], scene_for_model(scene, shown[0], args.n), options["width"],
                            options["height"], args.benchmark)
        bench["cold_ms"] = result.render_ms[_label(*shown[0])]  # its first render above: compiles, uploads
    out.write(output_target, _png_writer(result.image))
    for path, label in float_targets:
        out.write(path, _float_writer(path, result.linear[label]))
    if metrics_target is not None:
        doc = result.to_json()
        if bench is not None:
            doc["benchmark"] = bench
        out.write(metrics_target, _json_writer(doc))
    return result, bench


def _write_turntable(out: Outputs, args: argparse.Namespace, output_target: Any, output: Path, scene, shown: list,
                     frames: int, options: dict[str, Any]) -> Any:
    """Render the turntable with a progress bar and write the animation; the last frame's comparison."""
    from ..render.model_comparison import turntable

    Console = require("rich.console", extra="render", feature="progress bars").Console
    Progress = require("rich.progress", extra="render", feature="progress bars").Progress

    with Progress(console=Console(stderr=True), transient=False) as bar:
        task = bar.add_task(f"turntable, {frames} frames", total=frames)
        images, last = turntable(scene, shown, frames, progress=lambda done, total: bar.update(task, completed=done),
                                 **options)
    out.write(output_target, _animation_writer(output, images, args.fps))
    return last


def _report(args: argparse.Namespace, backend, scene, shown: list, width: int, height: int, frames: int | None,
            times: dict[str, float], bench: dict[str, Any] | None) -> None:
    """Print the backend, the render times and the ``--benchmark`` timing."""
    from ..render.model_comparison import model_label as _label

    timing = ", ".join(f"{label} {ms:.0f} ms" for label, ms in times.items())
    sampling = {"gl": f"{backend.samples}x MSAA", "mitsuba": f"{backend.samples} samples a pixel"}.get(backend.kind,
                                                                                                       "1 ray a pixel")
    note = " (last frame)" if frames else (" (the first render compiles shaders)" if backend.kind == "gl" else "")
    print(f"{backend.kind} backend, {backend.device}, {sampling}, {width}x{height}, {scene.shading} shading: "
          f"{timing}{note}")
    if frames is None and args.benchmark:
        print(f"benchmark ({_label(*shown[0])}, {args.benchmark} more frames): cold first frame {bench['cold_ms']:.1f} ms, "
              f"then median {bench['median_ms']:.1f} ms, min {bench['min_ms']:.1f} ms a frame including read-back")


def _report_metrics(result, metrics: dict[str, dict[str, Any]], tonemap: str, exposure: float) -> None:
    """Print the metrics against exact, and those on the pixels of mapped objects."""
    print(f"against exact (tone map {tonemap}, exposure {exposure:g}):")
    print(_metrics_table(metrics))
    mapped = [o for o in result.objects if o["exponent_map"] is not None]
    if mapped:
        for o in mapped:
            m = o["exponent_map"]
            print(f"exponent map on {o['name']!r}: {m['source']}, convention {m['convention']}, "
                  f"n {m['n_range'][0]:.4g} to {m['n_range'][1]:.4g}, {o['pixels']} pixels")
        print(_mapped_table(metrics))


def _mapped_table(metrics: dict[str, dict[str, Any]]) -> str:
    lines = [f"{'on mapped pixels':<20} {'max|d| linear':>13} {'mean|d| linear':>14} {'PSNR dB':>8}"]
    for label, m in metrics.items():
        r = m["mapped_pixels"]
        if r["pixels"] == 0:
            lines.append(f"{label:<20} {'(no mapped object in view)':>37}")
            continue
        lines.append(f"{label:<20} {r['max_abs_linear']:>13.3e} {r['mean_abs_linear']:>14.3e} "
                     f"{_format_metric(r['psnr_db'], '.2f'):>8}")
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    from ..render.context import GLUnavailableError
    from ..render.meshes import MeshFileError

    try:
        return _cmd_render(args)
    except _NoGL as exc:
        print(error_line("render", exc), file=sys.stderr)
        return 1
    except GLUnavailableError as exc:  # pragma: no cover - _open_backend handles it
        print(error_line("render", f"no OpenGL: {exc}"), file=sys.stderr)
        return 1
    except (FileNotFoundError, MeshFileError) as exc:
        print(error_line("render", exc), file=sys.stderr)
        return 2


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``render`` subcommand."""
    from ..lobes import LOBE_METHODS
    from ..render.tonemap import TONEMAPS

    p = sub.add_parser(
        "render",
        help="render a scene with lobe models and compare them against exact (the main job)",
        description="Render a 3-D scene with any lobe model. With no arguments: the default scene with "
                    f"{', '.join(DEFAULT_MODELS)} to ./{DEFAULT_OUTPUT}, and the metrics against exact.",
    )
    p.add_argument("--scene", default=None, metavar="NAME|FILE",
                   help="built-in scene (default, spheres) or a .toml/.json scene file (default: default)")
    p.add_argument("--models", default=None, metavar="M1,M2,...",
                   help=f"lobe models for every object, e.g. exact,combined,combined:monomial ({', '.join(LOBE_METHODS)}); "
                        "several give a grid with difference maps against exact")
    p.add_argument("--n", type=number, default=None,
                   help="specular exponent for every object without an exponent map (default: the scene's); "
                        "mapped objects keep their maps")
    p.add_argument("--size", default=f"{DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}", metavar="WxH",
                   help=f"size of one panel in pixels (default {DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]})")
    p.add_argument("-o", "--output", default=None, metavar="OUT.png",
                   help=f"PNG (8-bit sRGB), or .gif/.mp4 with --frames (default ./{DEFAULT_OUTPUT})")
    p.add_argument("--float-out", default=None, metavar="FILE.npy|FILE.exr",
                   help="linear float32 image (one file per model, FILE-MODEL.npy, when several)")
    p.add_argument("--metrics", default=None, metavar="FILE.json", help="write the metrics against exact as JSON")
    p.add_argument("--backend", choices=("gl", "cpu", "mitsuba"), default=None,
                   help="gl (default; falls back to cpu without OpenGL where it can), cpu (analytic spheres only) or "
                        "mitsuba (Mitsuba 3, physical shading; the extra cubicbrdf[mitsuba])")
    p.add_argument("--shading", choices=("paper", "physical"), default=None,
                   help="paper: the paper's illumination model (default); physical: the microfacet BRDF with the lobe "
                        "as a normalised D, point lights with inverse-square fall-off, no ambient (docs/physically-based.md)")
    p.add_argument("--spp", type=int, default=None, help="--backend mitsuba: samples a pixel (default 64)")
    p.add_argument("--integrator", choices=("direct", "path"), default=None,
                   help="--backend mitsuba: direct illumination (default) or path tracing (adds inter-reflections)")
    p.add_argument("--mitsuba-variant", choices=("llvm_ad_rgb", "scalar_rgb"), default=None,
                   help="--backend mitsuba: llvm_ad_rgb (default, needs libLLVM) or scalar_rgb (slow: Python per sample)")
    p.add_argument("--frames", type=int, default=None, metavar="K", help="turntable animation of K frames (GIF or MP4 by -o)")
    p.add_argument("--fps", type=number, default=25.0, help="frames a second of the animation (default 25)")
    p.add_argument("--samples", type=int, default=None, help="MSAA samples a pixel on the gl backend (default 4)")
    p.add_argument("--tonemap", choices=TONEMAPS, default=None, help="tone curve (default: the scene's, aces)")
    p.add_argument("--exposure", type=number, default=None, help="exposure in stops (default: the scene's, 0)")
    p.add_argument("--benchmark", type=int, default=None, metavar="R",
                   help="also time R frames of the first model (first frame apart) and report ms a frame")
    p.set_defaults(func=_run)
