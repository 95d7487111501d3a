"""In-shader coefficients (``from_n``), for exponents that vary per pixel: every export carries them, and on the
GL device each lobe with them stays within 2e-6 of the float64 lobe for every n in [1, 1e5] (issue 11, first part).

exact and power-k are held to the precision of GLSL's transcendental functions instead (as their
shader functions are in tests/test_export.py); the monomial forms have no from_n.
"""

from __future__ import annotations

import numpy as np
import pytest

from cubicbrdf import LOBE_METHODS, lobe
from cubicbrdf.glsl import library_source, shader_lobe
from cubicbrdf.glsl.in_shader import from_n_call, from_n_library
from cubicbrdf.glsl.device import GLLobeEvaluator
from cubicbrdf.glsl.export import EXPORT_FORMATS, export_source

WITH_FROM_N = [name for name, model in LOBE_METHODS.items() if model.shader().from_n]
# n in [1, 1e5]: 1, the small-n zone where the gap series switches (z = ln2 / n = 0.25 at n = 2.77), and beyond
N_GRID = np.unique(np.concatenate([[1.0, 1.0001, 1.5, 2.0, 2.7725887, 2.7725888, 3.0], np.geomspace(1, 1e5, 120)]))


def _tolerance(name: str, n: float, x: np.ndarray, ref: np.ndarray):
    """2e-6 (the issue's bound); for exact and power-k the GLSL bound of their transcendental functions,
    as for their shader functions with host coefficients (tests/test_export.py)."""
    from test_export import _tolerance as gl_tolerance

    kernel = LOBE_METHODS[name].kernel
    return gl_tolerance(kernel, None, n, x, ref) if kernel in ("exact", "power_k") else 2e-6


@pytest.mark.parametrize("fmt", [f for f in EXPORT_FORMATS if f in ("glsl", "glsl-es", "hlsl", "c")])
@pytest.mark.parametrize("name", WITH_FROM_N)
def test_every_export_carries_the_from_n_of_its_model(name, fmt):
    spec = LOBE_METHODS[name].shader()
    assert f"{spec.from_n}(" in export_source(name, fmt)


@pytest.fixture(scope="module")
def evaluator(gl_context):
    with GLLobeEvaluator(gl_context) as ev:
        yield ev


@pytest.mark.parametrize("name", WITH_FROM_N)
def test_lobe_with_in_shader_coefficients_matches_float64(evaluator, gl, name):
    lobe_spec = shader_lobe(name)
    call = from_n_call(name).replace("(n", "(p.y", 1).replace(", k)", ", 4.0)")
    fragment = (
        "#version 330 core\n" + library_source([lobe_spec.key]) + "\n" + from_n_library([from_n_call(name)])
        + "\nuniform sampler2D u_x;\nout float result;\nvoid main() {\n"
        "    vec2 p = texelFetch(u_x, ivec2(gl_FragCoord.xy), 0).rg;\n"
        f"    result = {lobe_spec.function}(p.x, {call});\n}}\n"
    )
    prog = evaluator.program(fragment)
    x = np.unique(np.concatenate([np.linspace(0, 1, 2001), 1 - np.geomspace(1e-7, 1e-2, 60)])).astype(np.float32)
    worst = 0.0
    for n in N_GRID.astype(np.float32):
        inputs = np.stack([x, np.full_like(x, n)], axis=-1)
        got = evaluator.run(prog, inputs, 1, {})[..., 0].astype(np.float64)
        # the float64 lobe at the same (float32) inputs
        ref = lobe(x.astype(np.float64), float(n), name, **({"k": 4.0} if "k" in LOBE_METHODS[name].options else {}))
        keep = x.astype(np.float64) ** float(n) >= 0.5 if name == "cubic" else np.ones(x.shape, bool)
        tol = np.broadcast_to(_tolerance(name, float(n), x, ref), x.shape)
        excess = (np.abs(got - ref) - tol)[keep]
        assert np.all(excess <= 0), (name, float(n), float(np.abs(got - ref)[keep].max()))
        worst = max(worst, float(np.abs(got - ref)[keep].max()))
    if LOBE_METHODS[name].kernel not in ("exact", "power_k"):
        assert worst <= 2e-6, (name, worst)
