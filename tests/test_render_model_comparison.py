"""The comparison workflow as a library call (what ``cubicbrdf render`` does)."""

from __future__ import annotations

import numpy as np
import pytest

from cubicbrdf.render.image_diff import difference_map, image_metrics
from cubicbrdf.render.model_comparison import compare_models, model_label, open_backend, turntable
from cubicbrdf.render.scene import builtin_scene

SPHERES = builtin_scene("spheres")


@pytest.fixture(scope="module")
def cpu():
    with open_backend("cpu", SPHERES) as backend:
        yield backend


def test_several_models_give_a_grid_with_exact_first(cpu):
    result = compare_models(SPHERES, ["combined", "schlick", "combined"], backend=cpu, width=24, height=16, n=30)
    assert result.shown == ["combined", "schlick"] and result.panels == ["exact", "combined", "schlick"]
    assert set(result.metrics) == set(result.differences) == {"combined", "schlick"}
    assert result.image.shape[1] == 3 * 24 + 4 * 4 and result.image.dtype == np.uint8
    assert result.backend == "cpu" and result.samples == 1 and result.n == 30
    exact, combined = result.linear["exact"], result.linear["combined"]
    np.testing.assert_array_equal(result.differences["combined"], difference_map(exact, combined))
    assert result.metrics["combined"] == image_metrics(exact, combined, result.tonemap, result.exposure,
                                                       result.images8["exact"], result.images8["combined"])
    assert result.metrics["combined"]["max_abs_linear"] > 0


def test_one_model_is_its_own_image_and_exact_only_on_request(cpu):
    alone = compare_models(SPHERES, ["combined:monomial"], backend=cpu, width=20, height=12, n=30)
    assert alone.shown == ["combined:monomial"] and set(alone.linear) == {"combined:monomial"} and alone.metrics == {}
    assert alone.image.shape == (12, 20, 3)
    measured = compare_models(SPHERES, [("combined", {"form": "monomial"})], backend=cpu, width=20, height=12, n=30,
                              reference=True)
    assert set(measured.linear) == {"exact", "combined:monomial"} and set(measured.metrics) == {"combined:monomial"}
    np.testing.assert_array_equal(measured.image, alone.image)


def test_scene_materials_and_the_json_document(cpu):
    result = compare_models(SPHERES, [None], backend=cpu, width=16, height=16, reference=True)
    doc = result.to_json()
    assert doc["models"] == result.metrics and set(doc["models"]) == {"scene materials"}
    assert doc["reference"] == "exact" and doc["size"] == [16, 16] and doc["n"] is None


def test_huge_n_and_empty_lists_are_refused(cpu):
    with pytest.raises(ValueError, match="above the renderers' limit"):
        compare_models(SPHERES, ["exact"], backend=cpu, width=8, height=8, n=1e20)
    with pytest.raises(ValueError, match="at least one model"):
        compare_models(SPHERES, [], backend=cpu, width=8, height=8)


def test_turntable_frames_share_one_scale_and_report_progress(cpu):
    calls = []
    images, last = turntable(SPHERES, ["exact", "combined"], 3, backend=cpu, width=16, height=12, n=20,
                             progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 3), (2, 3), (3, 3)] and len(images) == 3
    assert all(img.shape == images[0].shape for img in images) and last.shown == ["exact", "combined"]


def test_cpu_refuses_meshes_and_auto_falls_back(monkeypatch):
    with pytest.raises(ValueError, match="analytic spheres only"):
        open_backend("cpu", builtin_scene("default"))
    with pytest.raises(ValueError, match="backend must be one of"):
        open_backend("vulkan", SPHERES)
    from cubicbrdf.render.context import GLUnavailableError

    def no_gl(*args, **kwargs):
        raise GLUnavailableError("found 0 devices (simulated)")

    monkeypatch.setattr("cubicbrdf.render.resources.create_context", no_gl)
    with open_backend("auto", SPHERES) as backend:
        assert backend.kind == "cpu" and "found 0 devices" in backend.fallback
    with pytest.raises(GLUnavailableError, match="cannot stand in"):
        open_backend("auto", builtin_scene("default"))


def test_labels():
    assert model_label("combined", {"form": "stable"}) == "combined"
    assert model_label("cubic", {"form": "monomial"}) == "cubic:monomial"


def test_both_renderers_refuse_exponents_beyond_the_limit(gl_context):
    from cubicbrdf.render.cpu import render_cpu
    from cubicbrdf.render.gl import Renderer

    mirror = SPHERES.with_overrides(None, 1e11)
    with pytest.raises(ValueError, match="above the renderers' limit of 1e\\+10"):
        render_cpu(mirror, 8, 8)
    with Renderer(gl_context) as r, pytest.raises(ValueError, match="above the renderers' limit"):
        r.render(mirror, 8, 8)
