"""The only place in cubicbrdf where an OpenGL context is created.

Headless, through EGL: Mesa's llvmpipe on machines without a GPU, the GPU's
driver where there is one. ``moderngl.create_context(standalone=True,
backend="egl")`` is used because without ``backend="egl"`` and without a
``DISPLAY`` context creation fails with "XOpenDisplay: cannot open display".
"""

from __future__ import annotations

from typing import Any

from .. import _optional

__all__ = ["GL_INSTALL_HINT", "GLUnavailableError", "create_context", "describe_context", "supported_samples"]

GL_INSTALL_HINT = (
    "cubicbrdf renders headless through EGL; on Debian/Ubuntu install Mesa's software "
    "rasteriser with: apt-get install -y libgl1 libegl1 libegl-mesa0 libgl1-mesa-dri "
    "(scripts/bootstrap does this)"
)


class GLUnavailableError(RuntimeError):
    """No OpenGL 3.3 context could be created; the message says what is missing."""


def create_context(require: int = 330) -> Any:
    """Create a standalone, headless OpenGL context through EGL.

    Parameters
    ----------
    require : int, default 330
        Minimum OpenGL version (330 = 3.3 core).

    Returns
    -------
    moderngl.Context
        The caller owns it and must ``release()`` it.

    Raises
    ------
    GLUnavailableError
        With the underlying error ("libEGL.so.1 not loaded", "found 0
        devices", "eglInitialize failed", ...) and how to install what is
        missing.
    """
    try:
        moderngl = _optional.require("moderngl", extra="render", feature="OpenGL rendering")
    except _optional.MissingExtraError as exc:  # a GLUnavailableError still: open_backend("auto") falls back to the CPU
        raise GLUnavailableError(str(exc)) from exc
    try:
        return moderngl.create_context(standalone=True, backend="egl", require=require)
    except Exception as exc:  # moderngl raises plain Exception subclasses from its C core
        raise GLUnavailableError(f"no OpenGL {require // 100}.{require % 100 // 10} context through EGL: {exc}. {GL_INSTALL_HINT}") from exc


def describe_context(ctx: Any) -> dict[str, str]:
    """Renderer, vendor and version strings of a context, for reports."""
    info = ctx.info
    return {
        "renderer": str(info.get("GL_RENDERER", "")),
        "vendor": str(info.get("GL_VENDOR", "")),
        "version": str(info.get("GL_VERSION", "")),
    }


def supported_samples(ctx: Any) -> int:
    """The most MSAA samples a pixel ``ctx`` can render float colour and depth with (1 = none).

    The smaller of ``GL_MAX_SAMPLES``, ``GL_MAX_COLOR_TEXTURE_SAMPLES`` and
    ``GL_MAX_DEPTH_TEXTURE_SAMPLES`` where the context reports them; moderngl
    accepts only powers of two up to it.
    """
    limits = [int(getattr(ctx, "max_samples", 1) or 1)]
    info = getattr(ctx, "info", {}) or {}
    for key in ("GL_MAX_COLOR_TEXTURE_SAMPLES", "GL_MAX_DEPTH_TEXTURE_SAMPLES"):
        if info.get(key):
            limits.append(int(info[key]))
    return max(1, min(limits))
