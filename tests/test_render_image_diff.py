"""Tone mapping, metrics, heat maps, grids and highlight peaks (no GL)."""

from __future__ import annotations

import numpy as np
import pytest

from cubicbrdf.render.image_diff import (
    agreement,
    compose_grid,
    difference_map,
    flip_error,
    heat_map,
    highlight_peaks,
    image_metrics,
    label_components,
    nice_ceiling,
    psnr,
)
from cubicbrdf.render.tonemap import TONEMAPS, srgb_encode, to_display, to_srgb8, tone_curve

# -- tone mapping -------------------------------------------------------------------------------------


@pytest.mark.parametrize("operator", TONEMAPS)
def test_tone_curves_are_monotone_from_0_into_1(operator):
    x = np.linspace(0, 50, 5001, dtype=np.float32)
    y = tone_curve(x, operator)
    assert y.dtype == np.float32 and y[0] == 0.0
    assert np.all(np.diff(y) >= 0) and np.all((y >= 0) & (y <= 1))
    assert tone_curve(-1.0, operator) == 0.0


def test_tone_curve_formulas():
    x = np.array([0.25, 1.0, 3.0])
    np.testing.assert_allclose(tone_curve(x, "aces"), x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), rtol=1e-6)
    np.testing.assert_allclose(tone_curve(x, "reinhard"), x * (1 + x / 16) / (1 + x), rtol=1e-6)
    np.testing.assert_allclose(tone_curve(x, "clamp"), [0.25, 1.0, 1.0])
    with pytest.raises(ValueError, match="unknown tonemap 'filmic'"):
        tone_curve(x, "filmic")


def test_srgb_encoding_and_8_bit():
    v = np.linspace(0, 1, 1001)
    ref = np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)
    np.testing.assert_allclose(srgb_encode(v), ref, atol=2e-7)
    assert to_srgb8([[[0.0, 0.5, 1.0]]], "clamp").tolist() == [[[0, 188, 255]]]
    # exposure: +1 stop doubles the linear value before the curve
    np.testing.assert_allclose(to_display([0.1], "clamp", exposure=1.0), srgb_encode([0.2]))
    with pytest.raises(ValueError, match="exposure must be finite"):
        to_display([0.1], exposure=float("inf"))


# -- metrics ------------------------------------------------------------------------------------------


def test_psnr_and_flip():
    a = np.zeros((16, 16, 3), np.uint8)
    assert psnr(a, a) is None and flip_error(a, a) == 0.0
    b = a.copy()
    b[4:8, 4:8] = 255
    assert psnr(a, b) == pytest.approx(10 * np.log10(255**2 / (16 * 255**2 / 256)))
    assert 0 < flip_error(a, b) <= 1
    with pytest.raises(ValueError, match="same shape"):
        psnr(a, a[:8])


def test_image_metrics_against_a_reference(rng):
    ref = rng.uniform(0, 1, (24, 32, 3)).astype(np.float32)
    test = ref.copy()
    test[3, 4, 1] += 0.25
    m = image_metrics(ref, test, "clamp")
    assert m["max_abs_linear"] == pytest.approx(0.25, abs=1e-6)
    assert m["mean_abs_linear"] == pytest.approx(0.25 / ref.size, rel=1e-5)
    assert m["psnr_db"] > 40 and m["flip"] > 0
    same = image_metrics(ref, ref)
    assert same == {"max_abs_linear": 0.0, "mean_abs_linear": 0.0, "psnr_db": None, "flip": 0.0}
    np.testing.assert_allclose(difference_map(ref, test)[3, 4], 0.25, atol=1e-6)


def test_nice_ceiling_and_heat_map():
    assert [nice_ceiling(v) for v in (0.07, 0.1, 0.11, 0.3, 7)] == [0.1, 0.1, 0.2, 0.5, 10.0]
    hm = heat_map(np.linspace(0, 2, 9).reshape(3, 3), 1.0)
    assert hm.shape == (3, 3, 3) and hm.dtype == np.uint8
    assert hm[0, 0].tolist() == [0, 0, 4] and hm[2, 2].tolist() == hm[1, 1].tolist()  # clipped at vmax
    with pytest.raises(ValueError, match="vmax must be finite and > 0"):
        heat_map(np.zeros((2, 2)), 0.0)


def test_compose_grid_layout():
    w, h = 60, 40
    panels = [(name, np.full((h, w, 3), i * 60, np.uint8)) for i, name in enumerate(["exact", "combined", "schlick"])]
    diffs = [None, ("|combined - exact|", np.zeros((h, w))), ("|schlick - exact|", np.full((h, w), 0.1))]
    grid = compose_grid(panels, diffs, 0.1, title="title")
    assert grid.dtype == np.uint8 and grid.shape[1] == 3 * w + 4 * 4
    assert grid.shape[0] > 2 * h
    # the panels are pasted unscaled: find the second one's flat colour somewhere
    assert np.any(np.all(grid.reshape(-1, 3) == 60, axis=1).reshape(grid.shape[:2]).sum(axis=1) >= w)
    single = compose_grid(panels[:1], [None], 0.1)
    assert single.shape[0] < grid.shape[0]
    with pytest.raises(ValueError, match="one difference entry"):
        compose_grid(panels, diffs[:2], 0.1)
    with pytest.raises(ValueError, match="uint8 image"):
        compose_grid([("a", np.zeros((h, w, 3)))], [None], 0.1)


# -- highlights -------------------------------------------------------------------------------------------


def test_components_and_peaks():
    mask = np.zeros((8, 8), bool)
    mask[1:3, 1:3] = True
    mask[5:7, 4:8] = True
    labels, count = label_components(mask)
    assert count == 2 and set(np.unique(labels)) == {0, 1, 2}
    img = np.zeros((8, 8, 3))
    img[2, 1] = 3.0
    img[6, 7] = 2.0
    assert highlight_peaks(img, labels, count) == [(2, 1), (6, 7)]


def test_agreement_counts_peak_offsets():
    ref = np.zeros((10, 10, 3), np.float32)
    ref[4, 4] = 1.0
    test = np.zeros_like(ref)
    test[4, 6] = 1.0
    hl = np.zeros((10, 10), bool)
    hl[2:8, 2:8] = True
    a = agreement(ref, test, np.ones((10, 10), bool), hl, "clamp")
    assert a["highlights"] == 1 and a["peak_offsets"] == [2] and a["max_peak_offset"] == 2
    assert a["mean_abs_8bit"] == pytest.approx(2 / 100)
    assert a["mean_abs_8bit_highlights"] == pytest.approx(2 / 36)
