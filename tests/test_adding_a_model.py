"""docs/adding-a-model.md is code: its worked example, built as the guide says, passes the registry-walking tests.

The guide's code blocks that go into a file are marked by it (``<!-- adding-a-model: PATH -->`` on the line
above the block). Inside the package: a copy of ``src`` and ``tests`` gets exactly those blocks (new files, and
the oracle's lines appended to ``tests/_reference.py``), and the registry-walking tests run on ``pow2`` there, in
a child process. Outside it: the same module, with ``glsl`` the path of its file, goes through
:func:`cubicbrdf.register_model`, as the guide's last section says.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import cubicbrdf
from cubicbrdf.lobes.model import unregister

REPO = Path(__file__).resolve().parents[1]
GUIDE = REPO / "docs" / "adding-a-model.md"
BLOCK = re.compile(r"^<!-- adding-a-model: (\S+) -->\n```\w+\n(.*?)^```$", re.M | re.S)
MODULE, GLSL, ORACLE = "src/cubicbrdf/lobes/pow2.py", "src/cubicbrdf/glsl/pow2.glsl", "tests/_reference.py"

# The registry-walking tests, each on pow2 (its parametrised cases), and the walks over every model at once.
WALKS = ["tests/test_registry.py", "tests/test_kernels.py", "tests/test_lobes.py", "tests/test_op_count.py",
         "tests/test_export.py::test_gl_matches_numpy"]
SELECT = "pow2 or distinct_colours or derived_tables or every_function_of_every_model"


def guide_files() -> dict[str, str]:
    """Path -> the code the guide puts there, in the guide's order."""
    found = BLOCK.findall(GUIDE.read_text())
    files = dict(found)
    assert len(files) == len(found), "a file is named by two blocks"
    return files


def test_the_guide_adds_a_model_in_three_files():
    files = guide_files()
    assert list(files) == [MODULE, GLSL, ORACLE]
    # the guide's table lists the same three files (the model's name written <model>), and nothing else
    table = re.findall(r"^\| `([^`]+)` \|", GUIDE.read_text(), re.M)
    assert [row.replace("<model>", "pow2") for row in table[:3]] == list(files)
    assert "three files and\nnothing else" in GUIDE.read_text()
    # two of them are new files; the oracle is an entry in an existing one
    assert not (REPO / MODULE).exists() and not (REPO / GLSL).exists() and (REPO / ORACLE).is_file()


@pytest.fixture(scope="module")
def package_with_pow2(tmp_path_factory) -> Path:
    """A copy of the package and its tests with the guide's three files added, and nothing else changed."""
    root = tmp_path_factory.mktemp("with_pow2")
    skip = shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc", "*.pyc")
    for part in ("src", "tests"):
        shutil.copytree(REPO / part, root / part, ignore=skip)
    shutil.copy(REPO / "pyproject.toml", root / "pyproject.toml")
    for path, code in guide_files().items():
        target = root / path
        if target.exists():
            target.write_text(target.read_text() + "\n\n" + code)
        else:
            target.write_text(code)
    return root


@pytest.mark.slow
def test_the_worked_example_passes_the_registry_walking_tests(package_with_pow2):
    env = {**os.environ, "PYTHONPATH": str(package_with_pow2 / "src"), "NUMBA_CACHE_DIR": str(package_with_pow2)}
    run = subprocess.run([sys.executable, "-m", "pytest", "-v", "-p", "no:cacheprovider", "-k", SELECT, *WALKS],
                         cwd=package_with_pow2, env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-6000:] + run.stderr[-2000:]
    # every walk ran on pow2, and passed
    passed = re.findall(r"^(tests/\S+?)::(\S*pow2\S*) PASSED", run.stdout, re.M)
    assert {path for path, _ in passed} == {walk.partition("::")[0] for walk in WALKS}, run.stdout[-6000:]


def test_the_worked_example_registers_from_outside(tmp_path):
    files = guide_files()
    glsl = tmp_path / "pow2.glsl"
    glsl.write_text(files[GLSL])
    module = files[MODULE]
    assert module.count('glsl="pow2"') == 1
    py = tmp_path / "pow2.py"
    py.write_text(module.replace('glsl="pow2"', f"glsl={str(glsl)!r}"))
    (model,) = cubicbrdf.register_model(py)
    try:
        from cubicbrdf.glsl.export import export_source

        assert model.name == "pow2" and "pow2" in cubicbrdf.LOBE_METHODS
        x = np.linspace(-0.25, 1.25, 4097, dtype=np.float32)
        n = np.geomspace(1, 1e4, x.size)
        for nn in (25.0, n):  # x^n, on both backends (one n: host coefficients; an n per value: from_n)
            for backend in ("numpy", "numba"):
                assert np.array_equal(cubicbrdf.lobe(x, nn, "pow2", backend=backend),
                                      cubicbrdf.lobe(x, nn, "exact", backend=backend)), (backend, np.ndim(nn))
        assert "float cubicbrdf_pow2(float x, CubicbrdfPow2 c)" in export_source("pow2", "glsl")
    finally:
        unregister("pow2")
        for name in [m for m in sys.modules if m.startswith("cubicbrdf.lobes._outside_pow2_")]:
            sys.modules.pop(name)
