"""Optional dependencies: what each extra of ``pip install 'cubicbrdf[EXTRA]'`` brings, and one way to import them.

A core install (``pip install cubicbrdf``) needs numpy only: the lobes,
coefficients, tables and every export. Each feature beyond that is an
extra, and every module that uses one imports its dependency through
:func:`require`, where the feature is used, so that a missing package is
one clear :class:`MissingExtraError` naming the extra to install instead of
a bare ``ModuleNotFoundError`` deep in a call:

======== ============================================================ ==============================
extra    packages                                                     feature
======== ============================================================ ==============================
numba    numba                                                        compiled CPU kernels (``lobe``'s
                                                                      ``backend="numba"``; ``"auto"``
                                                                      stays on numpy without it)
render   moderngl, Pillow, imageio, imageio-ffmpeg, openexr,          ``cubicbrdf render``, ``demo``,
         flip-evaluator, matplotlib, rich, trimesh                    :mod:`cubicbrdf.render`
meshes   trimesh, charset-normalizer                                  mesh files in scenes
plots    matplotlib                                                   :mod:`cubicbrdf.plotting`,
                                                                      ``analyze --figures``
mitsuba  mitsuba (with drjit)                                         the Mitsuba 3 plugin and
                                                                      ``render --backend mitsuba``
======== ============================================================ ==============================

``all`` is every one of them. The table :data:`EXTRAS` is checked against
``pyproject.toml`` by the tests.

Examples
--------
>>> require("numpy", extra="render").__name__
'numpy'
>>> try:
...     require("cubicbrdf_no_such_module", extra="render", feature="rendering")
... except MissingExtraError as exc:
...     print(exc)
rendering needs cubicbrdf_no_such_module, which is not installed: pip install 'cubicbrdf[render]'
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType

__all__ = ["DISTRIBUTIONS", "EXTRAS", "FEATURES", "MissingExtraError", "missing", "require", "require_extra"]

DISTRIBUTIONS = {
    "numba": "numba", "moderngl": "moderngl", "PIL": "Pillow", "imageio": "imageio",
    "imageio_ffmpeg": "imageio-ffmpeg", "OpenEXR": "openexr", "flip_evaluator": "flip-evaluator",
    "matplotlib": "matplotlib", "rich": "rich", "trimesh": "trimesh", "charset_normalizer": "charset-normalizer",
    "mitsuba": "mitsuba", "drjit": "mitsuba",
}
"""Top-level module -> the distribution (``pip install`` name) that provides it."""

EXTRAS = {
    "numba": ("numba",),
    "render": ("moderngl", "PIL", "imageio", "imageio_ffmpeg", "OpenEXR", "flip_evaluator", "matplotlib", "rich",
               "trimesh"),
    "meshes": ("trimesh", "charset_normalizer"),
    "plots": ("matplotlib",),
    "mitsuba": ("mitsuba", "drjit"),
}
"""Extra -> the top-level modules it provides (``pyproject.toml``'s optional dependencies, by module)."""

FEATURES = {
    "numba": "the numba backend", "render": "rendering", "meshes": "reading mesh files", "plots": "plotting",
    "mitsuba": "Mitsuba 3 rendering",
}
"""Extra -> the feature it enables, as error messages name it."""


class MissingExtraError(ImportError):
    """A feature's optional dependency is missing; the message names the extra that installs it."""


def _check_extra(extra: str) -> None:
    if extra not in EXTRAS:
        raise ValueError(f"extra must be one of {', '.join(EXTRAS)}, got {extra!r}")


def _install(extra: str) -> str:
    return f"pip install 'cubicbrdf[{extra}]'"


def require(module: str, extra: str, feature: str | None = None) -> ModuleType:
    """Import ``module`` (dotted names too), or raise :class:`MissingExtraError` naming ``extra``.

    Parameters
    ----------
    module : str
        What to import, e.g. ``"moderngl"`` or ``"matplotlib.colors"``.
    extra : str
        The extra of :data:`EXTRAS` that installs it.
    feature : str, optional
        What needs it, for the message (default: the extra's :data:`FEATURES` entry).

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingExtraError
        "FEATURE needs PACKAGE, which is not installed: pip install 'cubicbrdf[EXTRA]'", or "... which is
        installed but fails to import (ERROR) ..." when importing it raises ImportError for another reason
        (a missing shared library, a broken install).
    """
    _check_extra(extra)
    top = module.partition(".")[0]
    package = DISTRIBUTIONS.get(top, top)
    what = feature or FEATURES[extra]
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        name = getattr(exc, "name", None) or ""
        if isinstance(exc, ModuleNotFoundError) and (name == top or module.startswith(f"{name}.") or name == module):
            raise MissingExtraError(f"{what} needs {package}, which is not installed: {_install(extra)}",
                                    name=module) from exc
        detail = " ".join(str(exc).split())
        raise MissingExtraError(f"{what} needs {package}, which is installed but fails to import ({detail}); "
                                f"reinstall it: {_install(extra)}", name=module) from exc


def missing(extra: str) -> list[str]:
    """The distributions of ``extra`` whose modules cannot be found here (found without importing them).

    Examples
    --------
    >>> isinstance(missing("plots"), list)
    True
    """
    _check_extra(extra)
    out = []
    for module in EXTRAS[extra]:
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):  # a parent that fails, or sys.modules[module] set to None
            found = False
        if not found and DISTRIBUTIONS[module] not in out:
            out.append(DISTRIBUTIONS[module])
    return out


def require_extra(extra: str, feature: str | None = None) -> None:
    """Raise :class:`MissingExtraError` unless every package of ``extra`` is installed (checked without importing).

    For commands that need a whole extra: one line up front listing what is
    missing, before any work. The modules are still imported where they are
    used, through :func:`require`.

    Examples
    --------
    >>> require_extra("render", "cubicbrdf render") if not missing("render") else None
    """
    absent = missing(extra)
    if absent:
        what = feature or FEATURES[extra]
        names = ", ".join(absent)
        verb = "is" if len(absent) == 1 else "are"
        raise MissingExtraError(f"{what} needs {names}, which {verb} not installed: {_install(extra)}")
