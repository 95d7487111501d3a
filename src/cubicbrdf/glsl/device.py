"""The fragment shader that evaluates one lobe function per texel, for a GL device to run.

The device side (the context, its objects, reading the values back) is
:class:`cubicbrdf.render.evaluator.GLLobeEvaluator`; this module only writes
the shader, from the package's GLSL (``templates/evaluate.frag.tmpl``).
"""

from __future__ import annotations

from importlib import resources
from string import Template

from . import SHADER_LOBES, library_source

__all__ = ["evaluator_source"]


def evaluator_source(key: str) -> str:
    """The fragment shader that evaluates shader lobe ``key`` once per texel (templates/evaluate.frag.tmpl).

    Examples
    --------
    >>> "uniform CubicbrdfCombined u_lobe;" in evaluator_source("combined")
    True
    """
    lobe = SHADER_LOBES[key]
    template = resources.files(__package__).joinpath("templates", "evaluate.frag.tmpl").read_text()
    return Template(template).substitute(library=library_source([key]), struct=lobe.struct, function=lobe.function)
