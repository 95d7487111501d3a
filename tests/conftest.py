"""Shared fixtures for the test suite."""

from __future__ import annotations

import os
import shutil

import numpy as np
import pytest
from hypothesis import settings

from _support import require as _require

# Hypothesis profiles (docs/reliability.md, "Testing"): in CI the examples are derived from each test alone
# (derandomize), so a red run is red again on any machine; "dev" draws fresh random examples each run; "long"
# is for hunting: 50 times the fuzz table's examples (tests/test_fuzz_api.py), fresh random ones everywhere.
settings.register_profile("ci", derandomize=True, database=None, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None, print_blob=True)
settings.register_profile("long", max_examples=5000, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "dev"))

# Mitsuba's llvm variants need Debian's libllvm19 on these CPUs; Dr.Jit reads the variable when its
# LLVM backend starts, so it is set here, for the whole session, before any test touches Mitsuba.
os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")


@pytest.fixture
def rng():
    return np.random.default_rng(20231)


@pytest.fixture(scope="session")
def gl_context():
    """The one GL context of the test session (EGL; llvmpipe without a GPU)."""
    from cubicbrdf.render.context import GLUnavailableError, create_context

    try:
        ctx = create_context()
    except GLUnavailableError as exc:
        _require("an OpenGL 3.3 context", str(exc))
    yield ctx
    ctx.release()


@pytest.fixture
def gl(gl_context):
    """The session context, checked for GL errors before and after the test."""
    assert gl_context.error == "GL_NO_ERROR"
    yield gl_context
    assert gl_context.error == "GL_NO_ERROR"


@pytest.fixture(scope="session")
def tool():
    """Path of a system tool (glslangValidator, spirv-val, cc); skip/fail as for GL."""

    def find(name: str) -> str:
        path = shutil.which(name)
        if path is None:
            _require(name, f"{name} not on PATH (scripts/bootstrap installs it)")
        return path

    return find
