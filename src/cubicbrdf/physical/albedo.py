r"""Directional albedo of the specular part (the white furnace): :func:`directional_albedo`, :func:`furnace`.

With white Fresnel (F = 1) the specular part of :func:`~cubicbrdf.brdf`
reflects the fraction

.. math::

    A(\theta_v) = \int_{\Omega^+} f_s(L, V)\,(N\cdot L)\,d\omega_L
                = \int_{\Omega^+} D(H)\,G(L, V)\,\frac{V\cdot H}{N\cdot V}
                  \,[N\cdot L > 0]\,d\omega_H

of light arriving from V (:math:`d\omega_L = 4 (V\cdot H)\,d\omega_H`). A
normalised D with the V-cavity G keeps :math:`A \le 1`; a lobe used as a
drop-in for ``pow`` inside normalised Blinn-Phong (``drop_in=True``,
:math:`c_n = (n+2)/(2\pi)`) gets :math:`A_\text{drop-in} = A \cdot
\frac{(n+2)/(2\pi)}{c_n}`: more than the exact lobe's wherever the lobe holds
more mass than :math:`x^n` (the paper's fat tail).

Computed by quadrature in the half vector: in :math:`u = 1 - N\cdot H` on
the panels :func:`~cubicbrdf.physical.normalization` uses (16-point
Gauss-Legendre each, kinks of the lobe as breaks), and in the azimuth on
[0, pi] (the integrand is even) split where :math:`N\cdot L = 0`,
:math:`V\cdot H = 0` and where the min in G changes branch, 16 points per
piece: every piece is smooth, so the result converges quickly (checked
against an independent brute-force integral over L, and against Mitsuba's
Monte Carlo, in the tests).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._checks import _real_array, as_exponent
from ..coefficients import split_gap
from ..lobes import ResolvedModel, resolved_model, variants
from .normalization import _gauss_legendre, _panels, normalization_of

__all__ = ["FurnaceResult", "directional_albedo", "furnace"]

_PHI_NODES = 16


def _u_nodes(model, n: float, options: dict) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature nodes and weights in u = 1 - N.H for one exponent."""
    kinks_of = model.kinks
    na = np.array([n])
    breaks = _panels(split_gap(na), None if kinks_of is None else kinks_of(na, **options))[0]
    nodes, weights = _gauss_legendre(16)
    a, b = breaks[:-1, None], breaks[1:, None]
    half = (b - a) / 2
    return (a + half * (1 + nodes)).ravel(), (half * weights).ravel()


def _phi_breaks(sv: np.ndarray, cv: np.ndarray, sh: np.ndarray, ch: np.ndarray) -> np.ndarray:
    """Azimuths in [0, pi] where the integrand has a kink, shape (..., 6), sorted (0 and pi included)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        den = sv * sh
        vh_targets = [
            cv * (1 / (2 * ch) - ch),  # N.L = 0:  2 (V.H) (N.H) = N.V
            -cv * ch,  # V.H = 0
            cv * ch,  # 2 (N.H)(N.V) / (V.H) = 1
            cv / (2 * ch - 1 / (2 * ch)),  # 2 (N.H)(N.L) / (V.H) = 1
        ]
        cos_phi = [(t - cv * ch) / den for t in vh_targets]
        phis = [np.where(np.abs(c) <= 1, np.arccos(np.clip(c, -1, 1)), np.pi) for c in cos_phi]
    zero = np.zeros(np.broadcast_shapes(sv.shape, sh.shape))
    stack = np.stack([zero, *(np.broadcast_to(p, zero.shape) for p in phis), zero + np.pi], axis=-1)
    return np.sort(stack, axis=-1)


def _albedo_one_n(choice: ResolvedModel, n: float, cos_v: np.ndarray) -> np.ndarray:
    """A(theta_v) with the lobe's own c_n, for one n and an array of cos(theta_v) in (0, 1]."""
    model, options = choice.model, choice.options
    u, wu = _u_nodes(model, n, options)
    ch = 1 - u
    sh = np.sqrt(np.maximum(u * (2 - u), 0))
    d = float(normalization_of(n, choice)) * np.maximum(model.value(ch, np.asarray(n), **options), 0)
    cv = cos_v[:, None, None]  # (A, U, Phi)
    sv = np.sqrt(np.maximum(1 - cos_v * cos_v, 0))[:, None, None]
    breaks = _phi_breaks(sv, cv, sh[None, :, None], ch[None, :, None])  # (A, U, 1, 6)
    nodes, weights = _gauss_legendre(_PHI_NODES)
    a, b = breaks[..., :-1], breaks[..., 1:]  # (A, U, 1, 5)
    half = (b - a) / 2
    phi = (a[..., None] + half[..., None] * (1 + nodes)).reshape(cos_v.size, u.size, -1)
    wphi = (half[..., None] * weights).reshape(phi.shape)
    vh = sv * sh[None, :, None] * np.cos(phi) + cv * ch[None, :, None]
    nl = 2 * vh * ch[None, :, None] - cv
    ok = (vh > 0) & (nl > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.minimum(1, np.minimum(2 * ch[None, :, None] * cv / vh, 2 * ch[None, :, None] * nl / vh))
        integrand = np.where(ok, g * vh / cv, 0)
    inner = 2 * np.sum(integrand * wphi, axis=2)  # phi over [0, 2 pi): twice [0, pi]
    return inner @ (d * wu)


def directional_albedo(n: Any, method: str | ResolvedModel = "exact", cos_theta: Any = 1.0, *, drop_in: bool = False,
                       **options: Any) -> Any:
    r"""Specular directional albedo :math:`A(\theta_v)` of :func:`~cubicbrdf.brdf` with white Fresnel.

    Parameters
    ----------
    n : float or array_like
        Exponent(s), finite and >= 1; broadcasts with ``cos_theta``.
    method : str or ResolvedModel
        A registered lobe model; ``**options`` its options.
    cos_theta : float or array_like
        :math:`N\cdot V` of the incident (viewing) direction, in (0, 1]
        (ValueError naming it otherwise).
    drop_in : bool
        With Blinn-Phong's :math:`(n+2)/(2\pi)` instead of the lobe's own :math:`c_n`.

    Returns
    -------
    numpy.float64 or numpy.ndarray
        The fraction of energy reflected, shape broadcast(n, cos_theta).

    Examples
    --------
    >>> round(float(directional_albedo(25.0, "exact", 1.0)), 4)
    0.9958
    >>> round(float(directional_albedo(100.0, "combined", 1.0, drop_in=True)), 4)
    1.8843
    """
    choice = resolved_model(method, options)
    na = as_exponent(n)
    cv = _real_array(cos_theta, "cos_theta").astype(np.float64)
    bad = ~((cv > 0) & (cv <= 1))
    if np.any(bad):
        raise ValueError(f"cos_theta must lie in (0, 1], got {float(cv[bad].flat[0] if cv.ndim else cv)!r}")
    nb, cb = np.broadcast_arrays(na, cv)
    out = np.empty(nb.shape)
    for value in np.unique(nb):
        where = nb == value
        albedo = _albedo_one_n(choice, float(value), cb[where].reshape(-1))
        if drop_in:
            albedo = albedo * ((value + 2) / (2 * np.pi)) / float(normalization_of(value, choice))
        out[where] = albedo
    return out[()] if out.ndim == 0 else out


@dataclass(frozen=True)
class FurnaceResult:
    """Directional albedo of every model variant, own c_n and as a drop-in.

    Attributes
    ----------
    n, cos_theta : numpy.ndarray
        The exponents and incident cosines (the grid's axes).
    own, drop_in : dict of str to numpy.ndarray
        Per model variant (``model_key`` spelling), albedo of shape
        ``(len(n), len(cos_theta))``.
    """

    n: np.ndarray
    cos_theta: np.ndarray
    own: dict[str, np.ndarray] = field(default_factory=dict)
    drop_in: dict[str, np.ndarray] = field(default_factory=dict)

    def gain(self, key: str) -> np.ndarray:
        """Energy of the drop-in relative to exact Blinn-Phong's at the same n and angle, minus 1."""
        return self.drop_in[key] / self.own["exact"] - 1


def furnace(n: Any, cos_theta: Any, methods: Any = None) -> FurnaceResult:
    r"""White-furnace albedo of every registered model variant (or ``methods``) on a grid of n and angles.

    Parameters
    ----------
    n, cos_theta : array_like, 1-D
        Exponents (>= 1) and incident cosines (in (0, 1]).
    methods : sequence of str, optional
        Model variants (``"combined:monomial"``); default every registered
        one (:func:`cubicbrdf.lobes.variants`).

    Returns
    -------
    FurnaceResult

    Examples
    --------
    >>> r = furnace([5.0, 100.0], [1.0], ["exact", "combined"])
    >>> np.round(r.gain("combined")[:, 0], 3)
    array([0.009, 0.884])
    """
    na = np.atleast_1d(as_exponent(n)).astype(np.float64)
    cv = np.atleast_1d(_real_array(cos_theta, "cos_theta")).astype(np.float64)
    keys = list(variants() if methods is None else methods)
    if "exact" not in keys:
        keys.insert(0, "exact")
    result = FurnaceResult(na, cv)
    for key in keys:
        choice = resolved_model(key)
        own = directional_albedo(na[:, None], choice, cv[None, :])
        scale = ((na + 2) / (2 * np.pi)) / normalization_of(na, choice)
        result.own[choice.key] = own
        result.drop_in[choice.key] = own * scale[:, None]
    return result
