r"""Normalisation of a lobe as a microfacet distribution: :func:`normalization`.

Convention (stated once for :mod:`cubicbrdf.physical`): a lobe :math:`f`
becomes the distribution of microfacet normals

.. math:: D(h) = c_n \max(f(N \cdot H), 0),

normalised by its projected area,

.. math:: \int_{\Omega^+} D(h)\,(N \cdot H)\,d\omega_h
          = 2\pi c_n \int_0^1 \max(f(x), 0)\,x\,dx = 1 .

For Blinn-Phong, :math:`f = x^n`, this is the classic
:math:`c_n = (n + 2) / (2\pi)`. Every registered lobe is non-negative except
the paper's cubic piece used on its own, which dips to -0.0033 for n near
2.6 below its zone; the ``max(., 0)`` is only ever active there.

How :math:`I(n) = \int_0^1 \max(f(x),0)\,x\,dx` is found:

- ``exact``: :math:`1/(n+2)`; ``sg`` (:math:`e^{-n(1-x)}`): its closed form
  :math:`\big(1 - e^{-n}\big)/n - \big(1 - (1 + n) e^{-n}\big)/n^2`,
  computed as :math:`\frac{1 - e^{-n}}{n}\big(1 - \frac1n\big) + \frac{e^{-n}}{n}` with ``expm1``
  (two non-negative terms: no cancellation, and no :math:`n^2` to overflow up to float64's largest n);
- every other model, including one registered from outside: composite
  Gauss-Legendre quadrature of the model's own float64 ``value`` in
  :math:`u = 1 - x`, on panels that follow the lobe's scale
  :math:`s = 1 - 0.5^{1/n}` (breaks at :math:`u = s\,2^{j/2}`), with the
  points where a package lobe is not smooth as extra breaks, graded
  geometrically towards them (the paper's split point u = s; power-k's
  cut-off; poly8's support; the cubic's zeros; x = 0, where x^n is not
  smooth for fractional n). Checked against
  independent 50-digit mpmath integrals to 1e-9 relative
  (tests/test_physical_normalization.py).

Quadrature needs the lobe's width, ln 2 / n, to span many float64 cosines
near 1, so quadrature models accept n up to :data:`MAX_QUADRATURE_N` (1e8;
above it the rounding of x = 1 - u alone moves the integral by ~n 1e-16):
ValueError naming n beyond it. The closed forms take every valid n.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np

from .._checks import as_exponent
from ..coefficients import cubic_stable_coefficients, split_gap
from ..lobes import exact as _exact
from ..lobes import karis2014 as _phong_approx
from ..lobes import lagarde2012 as _sg
from ..lobes import resolve_model
from ..lobes import cubic as _cubic
from ..lobes import poly8 as _poly8
from ..lobes import power_k as _power_k
from ..lobes.model import LobeModel

__all__ = ["MAX_QUADRATURE_N", "hemisphere_moment", "normalization"]

MAX_QUADRATURE_N = 1e8
"""Largest n for which a lobe without a closed-form integral is normalised (see the module docstring)."""

_GL_ORDER = 16
_GRADING = 40  # geometric steps towards a kink: down to 2^-40 of its distance from 0


@cache
def _gauss_legendre(order: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(order)


# -- closed forms of I(n) = int_0^1 f(x) x dx, keyed by the lobe's value function ------------------

def _exact_moment(n: np.ndarray, **_: Any) -> np.ndarray:
    return 1.0 / (n + 2.0)


def _sg_moment(n: np.ndarray, **_: Any) -> np.ndarray:
    a = -np.expm1(-n)  # 1 - e^-n
    # (a/n)(1 - 1/n) + e^-n/n: both terms >= 0 (no cancellation) and no n^2, which overflows from n = 1.3e154
    return a / n * (1 - 1 / n) + np.exp(-n) / n


def _phong_approx_moment(n: np.ndarray, **_: Any) -> np.ndarray:
    return _sg_moment(n + _phong_approx.PHONG_APPROX_OFFSET)  # the spherical Gaussian's, at n + 0.775


_CLOSED_FORMS: dict[Callable[..., Any], Callable[..., np.ndarray]] = {
    _exact._value: _exact_moment,
    _sg._value: _sg_moment,
    _phong_approx._value: _phong_approx_moment,
}


# -- points u = 1 - x where a lobe is not smooth (NaN: none), keyed by its value function ------------

def _power_k_kinks(n: np.ndarray, k: float = _power_k.DEFAULT_K, **_: Any) -> np.ndarray:
    # cos^k(c theta) ends at c theta = pi/2: u = 1 - cos(pi / 2c) = 2 sin^2(pi / 4c), inside (0, 1) for c > 1
    c = np.sqrt(n / k)
    with np.errstate(divide="ignore"):
        u = 2 * np.sin(np.pi / (4 * c)) ** 2
    return np.where(c > 1, u, np.nan)[..., None]


def _poly8_kinks(n: np.ndarray, **_: Any) -> np.ndarray:
    x0 = np.asarray(_poly8.poly8_support(n), dtype=np.float64)
    return np.where(x0 > 0, 1 - x0, np.nan)[..., None]


def _cubic_kinks(n: np.ndarray, **_: Any) -> np.ndarray:
    # max(f, 0): the cubic x (1 + t (H1 + t H2)), t = u/s, is 0 where H2 t^2 + H1 t + 1 = 0
    inv_s, h1, h2 = cubic_stable_coefficients(n)
    with np.errstate(invalid="ignore", divide="ignore"):
        disc = np.sqrt(h1 * h1 - 4 * h2)
        roots = np.stack([(-h1 - disc) / (2 * h2), (-h1 + disc) / (2 * h2)], axis=-1) / inv_s[..., None]
    return np.where((roots > 0) & (roots < 1), roots, np.nan)


_KINKS: dict[Callable[..., Any], Callable[..., np.ndarray]] = {
    _power_k._value: _power_k_kinks,
    _poly8._value: _poly8_kinks,
    _cubic._value: _cubic_kinks,
}


def _panels(s: np.ndarray, kinks: np.ndarray | None) -> np.ndarray:
    """Break points in u, shape (K, P + 1), sorted, from 0 to 1 (zero-width panels where they pile up)."""
    top = int(math.ceil(2 * math.log2(float(np.max(1 / s))))) + 2
    tau = 2.0 ** (np.arange(-16, top + 1) / 2.0)
    # graded towards x = 0 too: x^n for fractional n is not smooth there
    to_zero = np.broadcast_to(1 - 2.0 ** -np.arange(1, 31), (s.size, 30))
    breaks = [np.zeros((s.size, 1)), np.clip(s[:, None] * tau, 0, 1), to_zero, np.ones((s.size, 1))]
    if kinks is not None:
        k = kinks.reshape(s.size, -1)
        steps = 2.0 ** -np.arange(1, _GRADING + 1)
        for j in range(k.shape[1]):
            kj = k[:, j:j + 1]
            graded = np.concatenate([kj, kj * (1 - steps), kj + (1 - kj) * steps], axis=1)
            breaks.append(np.where(np.isnan(graded), 1.0, graded))
    return np.sort(np.concatenate(breaks, axis=1), axis=1)


def _quadrature_moment(model: LobeModel, n: np.ndarray, options: dict[str, Any]) -> np.ndarray:
    kinks_of = _KINKS.get(model.value)
    nodes, weights = _gauss_legendre(_GL_ORDER)
    out = np.empty(n.size)
    flat = n.reshape(-1)
    for start in range(0, flat.size, 256):  # blocks keep the (K, panels * nodes) work arrays small
        nb = flat[start:start + 256]
        breaks = _panels(split_gap(nb).reshape(-1), None if kinks_of is None else kinks_of(nb, **options))
        a, b = breaks[:, :-1, None], breaks[:, 1:, None]
        half = (b - a) / 2
        u = (a + half * (1 + nodes)).reshape(nb.size, -1)
        x = 1 - u
        f = model.value(x, nb[:, None], **options)
        integrand = np.maximum(f, 0) * x
        out[start:start + nb.size] = np.sum(integrand.reshape(half.shape[:2] + (-1,)) * half * weights, axis=(1, 2))
    return out.reshape(n.shape)


def hemisphere_moment(n: Any, method: str = "exact", **options: Any) -> Any:
    r"""The lobe's first moment :math:`I(n) = \int_0^1 \max(f(x), 0)\,x\,dx`.

    :math:`\int_{\Omega^+} f(N\cdot H)(N\cdot H)\,d\omega = 2\pi I(n)`; the
    normalisation is :math:`c_n = 1 / (2\pi I(n))` (:func:`normalization`).

    Parameters
    ----------
    n : float or array_like
        Specular exponent(s), finite and >= 1 (<= :data:`MAX_QUADRATURE_N`
        for models without a closed form).
    method : str
        A registered lobe model (``MODEL`` or ``MODEL:FORM``).
    **options
        The model's options (``k`` for ``power_k``, ``form``).

    Returns
    -------
    numpy.float64 or numpy.ndarray
        Shape of ``n``.

    Examples
    --------
    >>> float(hemisphere_moment(25.0, "exact")) == 1 / 27
    True
    >>> round(float(hemisphere_moment(25.0, "combined")), 6)
    0.058037
    """
    model, resolved = resolve_model(method, options)
    na = as_exponent(n)
    closed = _CLOSED_FORMS.get(model.value)
    if closed is not None:
        out = closed(na, **resolved)
    else:
        if np.any(na > MAX_QUADRATURE_N):
            bad = float(np.max(na))
            raise ValueError(f"n must be <= {MAX_QUADRATURE_N:g} for method {model.name!r} (its integral is taken "
                             f"by quadrature in float64), got {bad!r}")
        out = _quadrature_moment(model, np.atleast_1d(na), resolved).reshape(na.shape)
    out = np.asarray(out, dtype=np.float64)
    return out[()] if out.ndim == 0 else out


def normalization(n: Any, method: str = "exact", **options: Any) -> Any:
    r"""The factor :math:`c_n` that makes :math:`D(h) = c_n f(N \cdot H)` a normalised microfacet distribution.

    .. math:: c_n = \Big(2\pi \int_0^1 \max(f(x), 0)\,x\,dx\Big)^{-1},
              \qquad \int_{\Omega^+} D(h)\,(N\cdot H)\,d\omega_h = 1 ,

    :math:`(n + 2)/(2\pi)` for the exact Blinn-Phong lobe. Closed forms for
    ``exact`` and ``sg``, otherwise Gauss-Legendre quadrature of the model's
    own float64 lobe to better than 1e-9 relative (module docstring).
    Vectorised over n: about 1 ms per 256 exponents.

    Parameters
    ----------
    n : float or array_like
        Specular exponent(s), finite and >= 1 (<= :data:`MAX_QUADRATURE_N`,
        1e8, for models without a closed form; ValueError naming n beyond).
    method : str, default "exact"
        A registered lobe model (``MODEL`` or ``MODEL:FORM``); unknown names:
        ValueError.
    **options
        The model's options (``k`` for ``power_k``, ``form``); unknown ones:
        TypeError.

    Returns
    -------
    numpy.float64 or numpy.ndarray
        :math:`c_n` in float64, the shape of ``n``.

    References
    ----------
    J. F. Blinn, "Models of light reflection for computer synthesized
    pictures", SIGGRAPH 1977; B. Walter et al., "Microfacet models for
    refraction through rough surfaces", EGSR 2007 (the projected-area
    normalisation of D).

    Examples
    --------
    >>> import numpy as np
    >>> bool(np.isclose(normalization(25.0), 27 / (2 * np.pi), rtol=1e-15))
    True
    >>> np.round(normalization([5.0, 100.0], "combined") / normalization([5.0, 100.0]), 4)
    array([0.8859, 0.4697])
    """
    model, _ = resolve_model(method, options)
    if model.value is _exact._value:  # the closed form itself, not 1 / (2 pi / (n + 2)) rounded twice
        out = (as_exponent(n) + 2.0) / (2.0 * np.pi)
        return out[()] if out.ndim == 0 else out
    return 1.0 / (2.0 * np.pi * hemisphere_moment(n, method, **options))
