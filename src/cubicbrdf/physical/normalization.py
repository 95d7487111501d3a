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

How :math:`I(n) = \int_0^1 \max(f(x),0)\,x\,dx` is found, from what the
model declares (:class:`~cubicbrdf.lobes.LobeModel`):

- a model with ``closed_form_moment`` (``exact``: :math:`1/(n+2)`; ``sg``,
  :math:`e^{-n(1-x)}`: see :mod:`cubicbrdf.lobes.lagarde2012`) uses it, and
  one with ``closed_form_normalization`` (``exact``: :math:`(n + 2)/(2\pi)`)
  gives :math:`c_n` from it directly;
- every other model, including one registered from outside: composite
  Gauss-Legendre quadrature of the model's own float64 ``value`` in
  :math:`u = 1 - x`, on panels that follow the lobe's scale
  :math:`s = 1 - 0.5^{1/n}` (breaks at :math:`u = s\,2^{j/2}`, so also at
  the paper's split point u = s; graded towards x = 0, where x^n is not
  smooth for fractional n), with the model's declared ``kinks`` as extra
  breaks, graded geometrically towards them (power-k's cut-off; poly8's
  support; the cubic's zeros). Checked against
  independent 50-digit mpmath integrals to 1e-9 relative
  (tests/test_physical_normalization.py).

Quadrature needs the lobe's width, ln 2 / n, to span many float64 cosines
near 1, so quadrature models accept n up to :data:`MAX_QUADRATURE_N` (1e8;
above it the rounding of x = 1 - u alone moves the integral by ~n 1e-16):
ValueError naming n beyond it. The closed forms take every valid n.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from .._checks import as_exponent
from ..coefficients import split_gap
from ..lobes import ResolvedModel, resolved_model
from ..lobes.model import LobeModel

__all__ = ["MAX_QUADRATURE_N", "hemisphere_moment", "normalization"]

MAX_QUADRATURE_N = 1e8
"""Largest n for which a lobe without a closed-form integral is normalised (see the module docstring)."""

_GL_ORDER = 16
_GRADING = 40  # geometric steps towards a kink: down to 2^-40 of its distance from 0


@cache
def _gauss_legendre(order: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(order)


def has_closed_form(model: LobeModel) -> bool:
    """Whether ``model`` declares its normalisation in closed form (every n, no quadrature, no table)."""
    return model.closed_form_moment is not None or model.closed_form_normalization is not None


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
    kinks_of = model.kinks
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


def hemisphere_moment(n: Any, method: str | ResolvedModel = "exact", **options: Any) -> Any:
    r"""The lobe's first moment :math:`I(n) = \int_0^1 \max(f(x), 0)\,x\,dx`.

    :math:`\int_{\Omega^+} f(N\cdot H)(N\cdot H)\,d\omega = 2\pi I(n)`; the
    normalisation is :math:`c_n = 1 / (2\pi I(n))` (:func:`normalization`).

    Parameters
    ----------
    n : float or array_like
        Specular exponent(s), finite and >= 1 (<= :data:`MAX_QUADRATURE_N`
        for models without a closed form).
    method : str or ResolvedModel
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
    return moment_of(n, resolved_model(method, options))


def moment_of(n: Any, choice: ResolvedModel) -> Any:
    """:func:`hemisphere_moment` of a resolved model."""
    model, resolved = choice.model, choice.options
    na = as_exponent(n)
    if model.closed_form_moment is not None:
        out = model.closed_form_moment(na, **resolved)
    elif model.closed_form_normalization is not None:
        out = 1.0 / (2.0 * np.pi * np.asarray(model.closed_form_normalization(na, **resolved), dtype=np.float64))
    else:
        if np.any(na > MAX_QUADRATURE_N):
            bad = float(np.max(na))
            raise ValueError(f"n must be <= {MAX_QUADRATURE_N:g} for method {model.name!r} (its integral is taken "
                             f"by quadrature in float64), got {bad!r}")
        out = _quadrature_moment(model, np.atleast_1d(na), resolved).reshape(na.shape)
    out = np.asarray(out, dtype=np.float64)
    return out[()] if out.ndim == 0 else out


def normalization(n: Any, method: str | ResolvedModel = "exact", **options: Any) -> Any:
    r"""The factor :math:`c_n` that makes :math:`D(h) = c_n f(N \cdot H)` a normalised microfacet distribution.

    .. math:: c_n = \Big(2\pi \int_0^1 \max(f(x), 0)\,x\,dx\Big)^{-1},
              \qquad \int_{\Omega^+} D(h)\,(N\cdot H)\,d\omega_h = 1 ,

    :math:`(n + 2)/(2\pi)` for the exact Blinn-Phong lobe. Closed forms where
    the model declares one (``exact``, ``sg``), otherwise Gauss-Legendre quadrature of the model's
    own float64 lobe to better than 1e-9 relative (module docstring).
    Vectorised over n: about 1 ms per 256 exponents.

    Parameters
    ----------
    n : float or array_like
        Specular exponent(s), finite and >= 1 (<= :data:`MAX_QUADRATURE_N`,
        1e8, for models without a closed form; ValueError naming n beyond).
    method : str or ResolvedModel, default "exact"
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
    return normalization_of(n, resolved_model(method, options))


def normalization_of(n: Any, choice: ResolvedModel) -> Any:
    """:func:`normalization` of a resolved model."""
    model = choice.model
    if model.closed_form_normalization is not None:  # the closed form itself, not 1 / (2 pi I(n)) rounded twice
        out = np.asarray(model.closed_form_normalization(as_exponent(n), **choice.options), dtype=np.float64)
        return out[()] if out.ndim == 0 else out
    return 1.0 / (2.0 * np.pi * moment_of(n, choice))
