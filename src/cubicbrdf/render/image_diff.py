r"""How two images differ: metrics against ``exact``, difference heat maps, labelled grids, highlight peaks.

The image side of a comparison; the workflow that renders the models is
:mod:`cubicbrdf.render.model_comparison`.

Metrics of a test image against the reference (:func:`image_metrics`):

- ``max_abs_linear``, ``mean_abs_linear``: :math:`\max |T - R|` and the mean
  of :math:`|T - R|` over every pixel and channel of the *linear* images;
- ``psnr_db``: :math:`10 \log_{10}(255^2 / \mathrm{MSE})` of the displayed
  8-bit sRGB images (None when they are identical: infinite PSNR);
- ``flip``: mean FLIP error of the 8-bit sRGB images (LDR-FLIP, Andersson
  et al. 2020, through the ``flip-evaluator`` package; 0 = identical).

A difference map is :math:`\max_{RGB} |T - R|` per pixel of the linear
images, drawn with matplotlib's ``magma`` colour map from 0 to a shared
``vmax`` (one scale for all panels, so that they can be compared).

References
----------
P. Andersson, J. Nilsson, T. Akenine-Moeller, M. Oskarsson, K. Astroem,
M. D. Fairchild, "FLIP: A Difference Evaluator for Alternating Images",
Proc. ACM Comput. Graph. Interact. Tech. 3(2), 2020.

Public objects: :func:`difference_map`, :func:`psnr`, :func:`flip_error`,
:func:`image_metrics`, :func:`region_metrics`, :func:`nice_ceiling`, :func:`heat_map`,
:func:`compose_grid`, :func:`label_components`, :func:`highlight_peaks`,
:func:`agreement`.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from functools import cache
from typing import Any

import numpy as np

from .._optional import require

from .tonemap import DEFAULT_TONEMAP, to_srgb8

__all__ = [
    "agreement",
    "compose_grid",
    "difference_map",
    "flip_error",
    "heat_map",
    "highlight_peaks",
    "image_metrics",
    "label_components",
    "nice_ceiling",
    "psnr",
    "region_metrics",
]


def _rgb(image: Any, name: str) -> np.ndarray:
    arr = np.asarray(image)
    if arr.ndim != 3 or arr.shape[2] != 3:
        raise ValueError(f"{name} must be an (H, W, 3) image, got shape {arr.shape}")
    return arr


def _same_shape(a: np.ndarray, b: np.ndarray) -> None:
    if a.shape != b.shape:
        raise ValueError(f"images must have the same shape, got {a.shape} and {b.shape}")


def difference_map(reference: Any, test: Any) -> np.ndarray:
    """Per-pixel :math:`\\max_{RGB} |T - R|` of two linear images, (H, W) float32.

    Examples
    --------
    >>> difference_map(np.zeros((1, 2, 3)), [[[0, 0.5, 0.1], [0, 0, 0]]]).tolist()
    [[0.5, 0.0]]
    """
    r, t = _rgb(reference, "reference"), _rgb(test, "test")
    _same_shape(r, t)
    return np.abs(t.astype(np.float32) - r.astype(np.float32)).max(axis=2)


def psnr(reference8: Any, test8: Any) -> float | None:
    """PSNR in dB of two 8-bit images, :math:`10\\log_{10}(255^2/\\mathrm{MSE})`; None when identical.

    Examples
    --------
    >>> round(psnr(np.zeros((2, 2, 3), np.uint8), np.full((2, 2, 3), 1, np.uint8)), 2)
    48.13
    """
    a, b = np.asarray(reference8, dtype=np.float64), np.asarray(test8, dtype=np.float64)
    _same_shape(a, b)
    mse = float(np.mean((a - b) ** 2))
    return None if mse == 0 else 10.0 * math.log10(255.0**2 / mse)


def flip_error(reference8: Any, test8: Any) -> float:
    """Mean LDR-FLIP error of two 8-bit sRGB images (``flip-evaluator``), 0 for identical images.

    Examples
    --------
    >>> flip_error(np.zeros((8, 8, 3), np.uint8), np.zeros((8, 8, 3), np.uint8))
    0.0
    """
    flip_evaluator = require("flip_evaluator", extra="render", feature="the FLIP metric")

    a, b = _rgb(reference8, "reference8"), _rgb(test8, "test8")
    _same_shape(a, b)
    if np.array_equal(a, b):
        return 0.0
    ref = np.ascontiguousarray(a, dtype=np.float32) / np.float32(255)
    tst = np.ascontiguousarray(b, dtype=np.float32) / np.float32(255)
    _, mean, _ = flip_evaluator.evaluate(ref, tst, "LDR", inputsRGB=True, applyMagma=False, computeMeanError=True)
    return float(mean)


def image_metrics(reference: Any, test: Any, tonemap: str = DEFAULT_TONEMAP, exposure: float = 0.0,
                  reference8: Any = None, test8: Any = None) -> dict[str, float | None]:
    """All metrics of a linear test image against a linear reference (see the module docstring).

    The 8-bit images are made with :func:`~cubicbrdf.render.tonemap.to_srgb8`
    unless given.

    Examples
    --------
    >>> ref = np.full((4, 4, 3), 0.5, np.float32)
    >>> m = image_metrics(ref, ref + 0.01, "clamp")
    >>> round(m["max_abs_linear"], 6), m["psnr_db"] is not None
    (0.01, True)
    """
    r, t = _rgb(reference, "reference"), _rgb(test, "test")
    _same_shape(r, t)
    r8 = to_srgb8(r, tonemap, exposure) if reference8 is None else np.asarray(reference8)
    t8 = to_srgb8(t, tonemap, exposure) if test8 is None else np.asarray(test8)
    diff = np.abs(t.astype(np.float64) - r.astype(np.float64))
    return {
        "max_abs_linear": float(diff.max()),
        "mean_abs_linear": float(diff.mean()),
        "psnr_db": psnr(r8, t8),
        "flip": flip_error(r8, t8),
    }


def region_metrics(reference: Any, test: Any, mask: Any, reference8: Any = None, test8: Any = None,
                   tonemap: str = DEFAULT_TONEMAP, exposure: float = 0.0) -> dict[str, Any]:
    """:func:`image_metrics` over the pixels where ``mask`` is true (FLIP, an image metric, left out).

    Returns ``pixels`` (how many), ``max_abs_linear``, ``mean_abs_linear``
    and ``psnr_db`` (None when identical there, or when no pixel is in the
    mask: then the differences are None too).

    Examples
    --------
    >>> ref = np.zeros((2, 2, 3), np.float32)
    >>> test = ref.copy(); test[0, 0] = 0.5
    >>> m = region_metrics(ref, test, [[True, False], [False, False]], tonemap="clamp")
    >>> m["pixels"], m["max_abs_linear"], m["mean_abs_linear"]
    (1, 0.5, 0.5)
    """
    r, t = _rgb(reference, "reference"), _rgb(test, "test")
    _same_shape(r, t)
    m = np.asarray(mask, dtype=bool)
    if m.shape != r.shape[:2]:
        raise ValueError(f"mask must have the images' shape {r.shape[:2]}, got {m.shape}")
    count = int(m.sum())
    if count == 0:
        return {"pixels": 0, "max_abs_linear": None, "mean_abs_linear": None, "psnr_db": None}
    r8 = to_srgb8(r, tonemap, exposure) if reference8 is None else np.asarray(reference8)
    t8 = to_srgb8(t, tonemap, exposure) if test8 is None else np.asarray(test8)
    diff = np.abs(t[m].astype(np.float64) - r[m].astype(np.float64))
    return {"pixels": count, "max_abs_linear": float(diff.max()), "mean_abs_linear": float(diff.mean()),
            "psnr_db": psnr(r8[m], t8[m])}


def nice_ceiling(value: float) -> float:
    """The smallest 1, 2 or 5 times a power of ten that is >= ``value`` (a colour bar's end).

    Examples
    --------
    >>> nice_ceiling(0.0123), nice_ceiling(3.0), nice_ceiling(0)
    (0.02, 5.0, 1e-06)
    """
    if not value > 1e-6:
        return 1e-6
    power = 10.0 ** math.floor(math.log10(value))
    for step in (1, 2, 5, 10):
        if value <= step * power * (1 + 1e-9):
            return float(f"{step * power:.6g}")
    return 10 * power  # pragma: no cover - the loop always returns


@cache
def _magma() -> np.ndarray:
    matplotlib = require("matplotlib", extra="render", feature="the heat maps (matplotlib's magma)")

    return (matplotlib.colormaps["magma"](np.linspace(0, 1, 256))[:, :3] * 255).round().astype(np.uint8)


def heat_map(diff: Any, vmax: float) -> np.ndarray:
    """Colour a difference map from 0 (black) to ``vmax`` (pale yellow) with ``magma``: (H, W, 3) uint8.

    Examples
    --------
    >>> heat_map([[0.0, 1.0, 5.0]], 1.0)[0].tolist()
    [[0, 0, 4], [252, 253, 191], [252, 253, 191]]
    """
    if not (np.isfinite(vmax) and vmax > 0):
        raise ValueError(f"vmax must be finite and > 0, got {vmax!r}")
    d = np.asarray(diff, dtype=np.float32)
    index = np.clip(np.rint(d / vmax * 255), 0, 255).astype(np.uint8)
    return _magma()[index]


@cache
def _font(size: int) -> Any:
    font_manager = require("matplotlib.font_manager", extra="render", feature="the labels (matplotlib's font)")
    ImageFont = require("PIL.ImageFont", extra="render")

    try:
        return ImageFont.truetype(font_manager.findfont("DejaVu Sans"), size)
    except OSError:  # pragma: no cover - matplotlib ships DejaVu Sans
        return ImageFont.load_default()


def _colour_bar(width: int, height: int, vmax: float, caption: str, font: Any) -> np.ndarray:
    """A horizontal colour bar with ticks at 0, vmax/2 and vmax, on a panel-sized tile."""
    Image, ImageDraw = require("PIL.Image", extra="render"), require("PIL.ImageDraw", extra="render")

    tile = Image.new("RGB", (width, height), (32, 32, 32))
    draw = ImageDraw.Draw(tile)
    margin = max(8, width // 12)
    bar_w = max(2, width - 2 * margin)
    bar_h = max(6, height // 8)
    top = max(2, height // 2 - bar_h)
    ramp = _magma()[np.linspace(0, 255, bar_w).round().astype(int)]
    tile.paste(Image.fromarray(np.repeat(ramp[None], bar_h, axis=0)), (margin, top))
    for frac in (0.0, 0.5, 1.0):
        x = margin + round(frac * (bar_w - 1))
        draw.line([(x, top + bar_h), (x, top + bar_h + 4)], fill=(220, 220, 220))
        text = f"{frac * vmax:.3g}"
        w = draw.textlength(text, font=font)
        draw.text((min(max(0, x - w / 2), width - w), top + bar_h + 6), text, fill=(220, 220, 220), font=font)
    w = draw.textlength(caption, font=font)
    draw.text((max(2, (width - w) / 2), max(0, top - font.size - 6)), caption, fill=(220, 220, 220), font=font)
    return np.asarray(tile)


def compose_grid(panels: Sequence[tuple[str, np.ndarray]], differences: Sequence[tuple[str, np.ndarray] | None],
                 vmax: float, title: str | None = None,
                 bar_caption: str = "max over RGB of |model - exact|, linear") -> np.ndarray:
    """Lay out labelled panels with their difference heat maps underneath: (H, W, 3) uint8.

    Parameters
    ----------
    panels : sequence of (label, image)
        8-bit (H, W, 3) images of one size, the reference first.
    differences : sequence of (label, diff) or None
        One per panel: a difference map (H, W) shown as a heat map under
        its panel, or None (the reference) -- that slot shows the colour bar.
    vmax : float
        Upper end of the shared heat-map scale.
    title : str, optional
        A line above everything.

    Examples
    --------
    >>> img = np.zeros((30, 40, 3), np.uint8)
    >>> grid = compose_grid([("exact", img), ("combined", img)], [None, ("diff", np.zeros((30, 40)))], 0.1)
    >>> grid.dtype, grid.shape[1] >= 80
    (dtype('uint8'), True)
    """
    Image, ImageDraw = require("PIL.Image", extra="render"), require("PIL.ImageDraw", extra="render")

    if not panels or len(panels) != len(differences):
        raise ValueError(f"need one difference entry (or None) per panel, got {len(panels)} panels and {len(differences)}")
    h, w = panels[0][1].shape[:2]
    for label, image in panels:
        if image.shape != (h, w, 3) or image.dtype != np.uint8:
            raise ValueError(f"panel {label!r} must be a ({h}, {w}, 3) uint8 image, got {image.shape} {image.dtype}")
    font = _font(int(min(28, max(11, h // 18))))
    gap = 4
    label_h = font.size + 8
    title_h = label_h if title else 0
    cols = len(panels)
    has_diff = any(d is not None for d in differences)
    rows = 2 if has_diff else 1
    out_w = cols * w + (cols + 1) * gap
    out_h = title_h + rows * (label_h + h) + (rows + 1) * gap
    canvas = Image.new("RGB", (out_w, out_h), (18, 18, 18))
    draw = ImageDraw.Draw(canvas)
    if title:
        draw.text((gap + 2, gap // 2 + 3), title, fill=(235, 235, 235), font=font)
    for c, ((label, image), diff) in enumerate(zip(panels, differences)):
        x = gap + c * (w + gap)
        y = title_h + gap
        draw.text((x + 2, y + 3), label, fill=(235, 235, 235), font=font)
        canvas.paste(Image.fromarray(image), (x, y + label_h))
        if not has_diff:
            continue
        y2 = y + label_h + h + gap
        if diff is None:
            draw.text((x + 2, y2 + 3), "difference scale", fill=(235, 235, 235), font=font)
            canvas.paste(Image.fromarray(_colour_bar(w, h, vmax, bar_caption, font)), (x, y2 + label_h))
        else:
            dlabel, dmap = diff
            draw.text((x + 2, y2 + 3), dlabel, fill=(235, 235, 235), font=font)
            canvas.paste(Image.fromarray(heat_map(dmap, vmax)), (x, y2 + label_h))
    return np.asarray(canvas)


def label_components(mask: Any) -> tuple[np.ndarray, int]:
    """8-connected components of a boolean image: labels (0 = outside, 1..k) and k.

    Examples
    --------
    >>> labels, k = label_components([[1, 0, 0], [0, 1, 0], [0, 0, 0], [1, 1, 0]])
    >>> k, labels.tolist()
    (2, [[1, 0, 0], [0, 1, 0], [0, 0, 0], [2, 2, 0]])
    """
    m = np.asarray(mask, dtype=bool)
    if m.ndim != 2:
        raise ValueError(f"mask must be 2-D, got shape {m.shape}")
    h, w = m.shape
    labels = np.zeros((h, w), np.int32)
    count = 0
    for start in zip(*np.nonzero(m)):
        if labels[start]:
            continue
        count += 1
        labels[start] = count
        queue = deque([start])
        while queue:
            r, c = queue.popleft()
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    rr, cc = r + dr, c + dc
                    if 0 <= rr < h and 0 <= cc < w and m[rr, cc] and not labels[rr, cc]:
                        labels[rr, cc] = count
                        queue.append((rr, cc))
    return labels, count


def highlight_peaks(linear: Any, labels: np.ndarray, count: int) -> list[tuple[int, int]]:
    """(row, col) of the brightest pixel (sum over RGB) of ``linear`` inside each labelled component.

    Examples
    --------
    >>> img = np.zeros((3, 3, 3)); img[2, 1] = 1.0
    >>> highlight_peaks(img, np.ones((3, 3), int), 1)
    [(2, 1)]
    """
    value = np.asarray(linear, dtype=np.float64).sum(axis=2)
    peaks = []
    for k in range(1, count + 1):
        inside = np.where(labels == k, value, -np.inf)
        r, c = np.unravel_index(int(np.argmax(inside)), inside.shape)
        peaks.append((int(r), int(c)))
    return peaks


def agreement(reference: Any, test: Any, covered: Any, highlight: Any, tonemap: str = DEFAULT_TONEMAP,
              exposure: float = 0.0) -> dict[str, Any]:
    """How well two renders of one scene agree (the CPU-vs-GL test): 8-bit differences and highlight peaks.

    Parameters
    ----------
    reference, test : (H, W, 3) linear images
    covered : (H, W) bool
        Pixels both images cover.
    highlight : (H, W) bool
        Highlight pixels (e.g. where the exact specular term is >= 0.1).

    Returns
    -------
    dict
        ``mean_abs_8bit`` and ``mean_abs_8bit_highlights`` (fractions of
        full scale, over ``covered`` and ``covered & highlight``),
        ``highlights`` (number of connected highlight regions),
        ``peak_offsets`` (Chebyshev distance in pixels between the two
        images' peaks, per region) and ``max_peak_offset``.

    Examples
    --------
    >>> img = np.zeros((4, 4, 3), np.float32); img[1, 1] = 1
    >>> a = agreement(img, img, np.ones((4, 4), bool), img[..., 0] > 0.5)
    >>> a["mean_abs_8bit"], a["max_peak_offset"]
    (0.0, 0)
    """
    r, t = _rgb(reference, "reference"), _rgb(test, "test")
    _same_shape(r, t)
    cov = np.asarray(covered, dtype=bool)
    hl = cov & np.asarray(highlight, dtype=bool)
    d8 = np.abs(to_srgb8(r, tonemap, exposure).astype(np.float64) - to_srgb8(t, tonemap, exposure).astype(np.float64)) / 255.0
    per_pixel = d8.mean(axis=2)
    labels, count = label_components(hl)
    offsets = [max(abs(a[0] - b[0]), abs(a[1] - b[1]))
               for a, b in zip(highlight_peaks(r, labels, count), highlight_peaks(t, labels, count))]
    return {
        "mean_abs_8bit": float(per_pixel[cov].mean()) if cov.any() else 0.0,
        "mean_abs_8bit_highlights": float(per_pixel[hl].mean()) if hl.any() else 0.0,
        "covered_pixels": int(cov.sum()),
        "highlight_pixels": int(hl.sum()),
        "highlights": count,
        "peak_offsets": offsets,
        "max_peak_offset": max(offsets, default=0),
    }
