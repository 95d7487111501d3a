r"""From linear radiance to displayed pixels: exposure, a tone curve, the sRGB encoding.

Every renderer (GL and CPU) hands back *linear* RGB; this module is the one
place that turns it into what a PNG shows, so both backends are displayed by
the same numbers:

.. math::

    v = T(2^{E} \, L), \qquad p = \mathrm{round}(255 \, \mathrm{sRGB}(\mathrm{clip}(v, 0, 1)))

with exposure :math:`E` in stops (EV, default 0) and tone curve :math:`T`
applied to each channel:

- ``"aces"`` (default): Narkowicz's fit of the ACES filmic curve,
  :math:`T(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)` -- keeps a
  highlight's peak and falloff visible where several lights add up above 1.
- ``"reinhard"``: Reinhard et al.'s extended operator with white point
  :math:`w = 4`, :math:`T(x) = x (1 + x / w^2) / (1 + x)`.
- ``"clamp"``: :math:`T(x) = x` (values above 1 clip).

and the sRGB transfer function (IEC 61966-2-1)
:math:`\mathrm{sRGB}(v) = 12.92 v` for :math:`v \le 0.0031308`, else
:math:`1.055 v^{1/2.4} - 0.055`.

References
----------
K. Narkowicz, "ACES Filmic Tone Mapping Curve", 2016.
E. Reinhard, M. Stark, P. Shirley, J. Ferwerda, "Photographic Tone
Reproduction for Digital Images", SIGGRAPH 2002, eq. 4.
IEC 61966-2-1:1999 (sRGB).

Each curve is increasing and reaches 1 by x = 7.3 (``aces``) and x = 4
(``reinhard``), so inputs are clamped to [0, :data:`TONE_CURVE_TOP`] before
the curve: the same pixels, and no float32 overflow of its :math:`x^2` for
any input, inf included (an intensity of 1e18 once gave black highlights).

Public objects: :data:`TONEMAPS`, :data:`DEFAULT_TONEMAP`, :func:`tone_curve`,
:func:`srgb_encode`, :func:`to_display`, :func:`to_srgb8`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import check_choice

__all__ = ["DEFAULT_TONEMAP", "REINHARD_WHITE", "TONEMAPS", "TONE_CURVE_TOP", "check_exposure", "srgb_encode", "to_display", "to_srgb8", "tone_curve"]

TONEMAPS = ("aces", "reinhard", "clamp")
DEFAULT_TONEMAP = "aces"
REINHARD_WHITE = 4.0
TONE_CURVE_TOP = np.float32(1e4)
"""Inputs above this give 1 on every curve; they are clamped to it, so x^2 cannot overflow float32."""


def check_exposure(exposure: Any) -> float:
    """Exposure in stops as a float; finite and within [-20, 20].

    Examples
    --------
    >>> check_exposure(1)
    1.0
    """
    try:
        value = float(exposure)
    except (TypeError, ValueError):
        raise TypeError(f"exposure must be a number (stops), got {exposure!r}") from None
    if not np.isfinite(value) or abs(value) > 20:
        raise ValueError(f"exposure must be finite and within [-20, 20] stops, got {exposure!r}")
    return value


def tone_curve(x: Any, operator: str = DEFAULT_TONEMAP) -> np.ndarray:
    """Apply a tone curve to linear values (any shape); the result is clipped to [0, 1].

    Parameters
    ----------
    x : array_like
        Linear values (after exposure); negative values are treated as 0,
        values above :data:`TONE_CURVE_TOP` (inf included) as it: every
        curve gives 1 there. NaN stays NaN.
    operator : {"aces", "reinhard", "clamp"}
        See the module docstring for the formulas.

    Returns
    -------
    numpy.ndarray
        float32 display-linear values in [0, 1].

    Examples
    --------
    >>> tone_curve([0.0, 1.0, 100.0], "clamp").tolist()
    [0.0, 1.0, 1.0]
    >>> round(float(tone_curve(1.0, "aces")), 4)
    0.8038
    >>> float(tone_curve(4.0, "reinhard"))
    1.0
    """
    op = check_choice(operator, TONEMAPS, what="tonemap")
    with np.errstate(over="ignore"):  # float64 beyond float32 is inf, which the clamp takes
        v = np.clip(np.asarray(x, dtype=np.float32), np.float32(0), TONE_CURVE_TOP)
    if op == "aces":
        v = v * (2.51 * v + 0.03) / (v * (2.43 * v + 0.59) + 0.14)
    elif op == "reinhard":
        v = v * (1.0 + v / np.float32(REINHARD_WHITE**2)) / (1.0 + v)
    return np.clip(v, 0.0, 1.0).astype(np.float32, copy=False)


def srgb_encode(v: Any) -> np.ndarray:
    """The sRGB transfer function (display-linear [0, 1] -> encoded [0, 1]).

    Examples
    --------
    >>> [round(float(v), 4) for v in srgb_encode([0.0, 0.0031308, 0.18, 1.0])]
    [0.0, 0.0404, 0.4614, 1.0]
    """
    v = np.clip(np.asarray(v, dtype=np.float32), 0.0, 1.0)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1.0 / 2.4) - 0.055).astype(np.float32)


def to_display(linear: Any, operator: str = DEFAULT_TONEMAP, exposure: float = 0.0) -> np.ndarray:
    r"""Linear RGB -> sRGB-encoded floats in [0, 1]: :math:`\mathrm{sRGB}(T(2^E L))`.

    Examples
    --------
    >>> [round(float(v), 4) for v in to_display([0.0, 1.0, 2.0], "clamp", exposure=-1.0)]
    [0.0, 0.7354, 1.0]
    """
    scale = np.float32(2.0 ** check_exposure(exposure))
    with np.errstate(over="ignore"):  # inf (radiance beyond float32 after exposure) tone-maps to 1
        exposed = np.asarray(linear, dtype=np.float32) * scale
    return srgb_encode(tone_curve(exposed, operator))


def to_srgb8(linear: Any, operator: str = DEFAULT_TONEMAP, exposure: float = 0.0) -> np.ndarray:
    """Linear RGB -> 8-bit sRGB pixels (rounded to nearest), what a PNG stores.

    Examples
    --------
    >>> to_srgb8([[0.0, 0.18, 1.0]], "clamp").tolist()
    [[0, 118, 255]]
    """
    return np.rint(to_display(linear, operator, exposure) * 255.0).astype(np.uint8)
