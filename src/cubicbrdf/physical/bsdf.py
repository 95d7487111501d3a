r"""The BRDF as a renderer calls it: evaluate, pdf and sample in the local frame (:class:`LocalBSDF`).

Directions are in the shading frame (z the normal) and point away from the
surface: ``wi`` towards the viewer (or the previous path vertex), ``wo``
the other one. Following Mitsuba's convention, :meth:`LocalBSDF.eval`
**includes** the cosine :math:`N\cdot\omega_o`:

.. math:: \mathrm{eval}(\omega_i, \omega_o) = f_r(\omega_i, \omega_o)\,\cos\theta_o

with :math:`f_r` the BRDF of :mod:`cubicbrdf.physical.microfacet`. The
surface is one-sided: 0 where either direction is below it.

Sampling picks the specular lobe with probability
:math:`P_s = \bar F / (\bar F + \bar\rho_d)` (:math:`\bar F` the mean over
RGB of Schlick's F at :math:`\cos\theta_i`, :math:`\bar\rho_d` of the
diffuse albedo; 1 where both are 0), draws a half vector from
:func:`~cubicbrdf.physical.sample_half_vector` and reflects
:math:`\omega_i` about it (density :math:`p_h / (4\,\omega_i\cdot h)`), or a
cosine-weighted direction (density :math:`\cos\theta_o / \pi`). The pdf is
the mixture of both densities, whichever was drawn.

With ``cosine="phong"`` the specular part is instead the lobe of R.V of
:func:`~cubicbrdf.physical.phong_brdf`, :math:`\rho_s c_n \max(f(R\cdot\omega_o), 0)`
(R the mirror direction of :math:`\omega_i`; no Fresnel, no shadowing),
picked with probability :math:`\bar\rho_s / (\bar\rho_s + \bar\rho_d)`
and sampled by drawing the same :func:`~cubicbrdf.physical.sample_half_vector`
direction about R instead of N (Lafortune and Willems 1994): density
:math:`p_h(R\cdot\omega_o)`, no Jacobian. Inputs broadcast
together; n may be one number (its :math:`c_n` computed once) or an array
per point (:math:`c_n` interpolated in log-log on the sampling grid,
within 3e-8 of :func:`~cubicbrdf.physical.normalization`; see
:func:`scale_interpolated`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from typing import Any

import numpy as np

from .._checks import as_exponent, check_choice
from ..lobes import ResolvedModel, lobe, resolved_model
from .microfacet import _check_drop_in, fresnel_schlick, reflectance, scale_of, vcavity_term
from .normalization import MAX_QUADRATURE_N, has_closed_form
from .sampling import STEPS_PER_OCTAVE, half_vector_pdf, sample_half_vector

__all__ = ["LocalBSDF", "scale_interpolated"]


@cache
def _scale_grid(choice: ResolvedModel, drop_in: bool, top: int) -> np.ndarray:
    j = np.arange(top + 4)
    return np.log(scale_of(2.0 ** (j / STEPS_PER_OCTAVE), choice, drop_in))


def scale_interpolated(n: Any, method: str | ResolvedModel = "exact", *, drop_in: bool = False,
                       **options: Any) -> np.ndarray:
    r""":math:`c_n` for many exponents at once: 4-point Lagrange interpolation of :math:`\ln c` in :math:`\log_2 n`.

    Closed forms (a model that declares one, as ``exact`` and ``sg``;
    ``drop_in=True``) are evaluated as such.
    Otherwise the nodes are the sampling grid :math:`n_j = 2^{j/32}` (computed once
    per model); measured on n in [1, 1e4]: within 3e-8 relative of
    :func:`~cubicbrdf.physical.normalization` for every registered model but
    the cubic piece alone (1.5e-6 near n = 3, where its dip below zero
    begins) (tests/test_physical_bsdf.py). For a
    texture of exponents, where computing each c_n by quadrature would cost
    ~1000 lobe evaluations per point.

    Examples
    --------
    >>> import numpy as np
    >>> from cubicbrdf.physical import normalization
    >>> bool(np.isclose(scale_interpolated(37.0, "combined"), normalization(37.0, "combined"), rtol=1e-9))
    True
    """
    return _interpolated(n, resolved_model(method, options), drop_in)


def _interpolated(n: Any, choice: ResolvedModel, drop_in: Any) -> np.ndarray:
    """:func:`scale_interpolated` of a resolved model."""
    na = as_exponent(n)
    if drop_in or has_closed_form(choice.model):  # closed forms: exact, cheap
        _check_drop_in(drop_in)
        return scale_of(na, choice, drop_in)
    if np.any(na > MAX_QUADRATURE_N):
        raise ValueError(f"n must be <= {MAX_QUADRATURE_N:g} here, got {float(np.max(na))!r}")
    position = STEPS_PER_OCTAVE * np.log2(na)
    top = int(np.ceil((np.max(position, initial=0.0) + 1) / 256.0)) * 256  # the grid grows in blocks: few rebuilds
    grid = _scale_grid(choice, bool(drop_in), top)
    start = np.clip(np.floor(position).astype(np.int64) - 1, 0, top)  # nodes start .. start + 3 around n
    t = position - start
    y = [grid[start + k] for k in range(4)]
    w = [-(t - 1) * (t - 2) * (t - 3) / 6, t * (t - 2) * (t - 3) / 2, -t * (t - 1) * (t - 3) / 2, t * (t - 1) * (t - 2) / 6]
    out = np.exp(sum(wk * yk for wk, yk in zip(w, y)))
    return out[()] if out.ndim == 0 else out


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def _normalise(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(length > 0, v / length, 0.0)


def _mirror(w: np.ndarray) -> np.ndarray:
    """The mirror direction of ``w`` about the normal z."""
    return w * np.array([-1.0, -1.0, 1.0])


def _frame(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An orthonormal frame (t, b, axis) about unit ``axis`` (Duff et al. 2017, "Building an orthonormal basis,
    revisited")."""
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    sign = np.where(z >= 0, 1.0, -1.0)
    a = -1.0 / (sign + z)
    b = x * y * a
    t = np.stack([1 + sign * x * x * a, sign * b, -sign * x], axis=-1)
    bt = np.stack([b, sign + y * y * a, -y], axis=-1)
    return t, bt, axis


@dataclass(frozen=True)
class LocalBSDF:
    """A material of :func:`cubicbrdf.brdf`: lobe ``method`` (+ ``options``), as a renderer's BSDF.

    Parameters
    ----------
    method : str
        A registered lobe model (``MODEL`` or ``MODEL:FORM``).
    options : dict
        The lobe's options (``k``).
    drop_in : bool
        Blinn-Phong's :math:`c_n` instead of the lobe's own.
    cosine : {"blinn", "phong"}
        The microfacet BRDF (N.H) or the lobe of R.V (module docstring).

    Attributes
    ----------
    resolved : ResolvedModel
        ``method`` and ``options`` resolved once, when the BSDF is made: what its methods evaluate.

    Examples
    --------
    >>> import numpy as np
    >>> bsdf = LocalBSDF("combined")
    >>> wi = np.array([0.0, 0.6, 0.8])
    >>> wo, pdf, weight, _ = bsdf.sample(wi, 0.1, 0.3, 0.7, 25.0, specular=0.5, diffuse=0.2)
    >>> bool(np.isclose(pdf, bsdf.pdf(wi, wo, 25.0, specular=0.5, diffuse=0.2)))
    True
    >>> bool(np.allclose(weight * pdf, bsdf.eval(wi, wo, 25.0, specular=0.5, diffuse=0.2)))
    True
    """

    method: str = "exact"
    options: dict = field(default_factory=dict)
    drop_in: bool = False
    cosine: str = "blinn"
    resolved: ResolvedModel | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # unknown models and options fail here, once
        object.__setattr__(self, "resolved", resolved_model(self.method, self.options))
        check_choice(self.cosine, ("blinn", "phong"), what="cosine")

    # -- pieces ------------------------------------------------------------------------------------
    def scale(self, n: Any) -> Any:
        """:math:`c_n`: computed for one exponent, interpolated for an array of them."""
        na = np.asarray(n, dtype=np.float64)
        if na.ndim == 0 or na.size == 1:
            _check_drop_in(self.drop_in)
            return scale_of(float(na.reshape(-1)[0]) if na.size else 1.0, self.resolved, self.drop_in) * np.ones(na.shape)
        return _interpolated(na, self.resolved, self.drop_in)

    @staticmethod
    def _reflectances(specular: Any, diffuse: Any) -> tuple[np.ndarray, np.ndarray]:
        f0, rho = np.asarray(specular, dtype=np.float64), np.asarray(diffuse, dtype=np.float64)
        if f0.ndim == 0 or f0.shape == (3,):
            f0 = reflectance(f0, "specular")
        if rho.ndim == 0 or rho.shape == (3,):
            rho = reflectance(rho, "diffuse")
        return f0, rho

    def _specular_probability(self, cos_i: np.ndarray, f0: np.ndarray, rho: np.ndarray,
                              parts: tuple[bool, bool]) -> np.ndarray:
        if self.cosine == "phong":  # no Fresnel: the specular reflectance itself
            ws = np.mean(f0, axis=-1) * np.ones_like(cos_i) * parts[0]
        else:
            ws = np.mean(fresnel_schlick(cos_i[..., None], f0), axis=-1) * parts[0]
        wd = np.mean(rho, axis=-1) * parts[1] * np.ones_like(ws)
        if not parts[0]:
            return np.zeros_like(ws)
        total = ws + wd
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(total > 0, ws / total, 1.0)

    # -- the interface -----------------------------------------------------------------------------
    def eval(self, wi: Any, wo: Any, n: Any, specular: Any = 0.04, diffuse: Any = 0.0,
             parts: tuple[bool, bool] = (True, True)) -> np.ndarray:
        r""":math:`f_r(\omega_i, \omega_o)\cos\theta_o`, shape (..., 3), float64.

        ``parts`` switches the (specular, diffuse) components on or off (a
        renderer's component selection).
        """
        wi, wo = np.asarray(wi, dtype=np.float64), np.asarray(wo, dtype=np.float64)
        f0, rho = self._reflectances(specular, diffuse)
        h = _normalise(wi + wo)
        nl, nv, nh, vh = wo[..., 2], wi[..., 2], h[..., 2], _dot(wi, h)
        na = np.asarray(n, dtype=np.float64)
        c = self.scale(na)
        if self.cosine == "phong":  # rho_s c_n max(f(R.wo), 0)
            f = lobe(np.clip(_dot(_mirror(wi), wo), 0, 1), na, self.resolved, backend="numpy")
            spec = (c * np.maximum(f, 0))[..., None] * f0
        else:
            f = lobe(np.clip(nh, 0, 1), na, self.resolved, backend="numpy")
            d = c * np.maximum(f, 0)
            spec = (d * vcavity_term(nl, nv, nh, vh))[..., None] * fresnel_schlick(vh[..., None], f0)
        above = ((nl > 0) & (nv > 0))[..., None]
        total = spec * parts[0] + (rho / np.pi) * parts[1]
        return np.where(above, total * nl[..., None], 0.0)

    def pdf(self, wi: Any, wo: Any, n: Any, specular: Any = 0.04, diffuse: Any = 0.0,
            parts: tuple[bool, bool] = (True, True)) -> np.ndarray:
        r"""Density per solid angle of :meth:`sample` drawing ``wo`` given ``wi``."""
        wi, wo = np.asarray(wi, dtype=np.float64), np.asarray(wo, dtype=np.float64)
        f0, rho = self._reflectances(specular, diffuse)
        ps = self._specular_probability(wi[..., 2], f0, rho, parts)
        if self.cosine == "phong":  # wo itself drawn about R: no Jacobian
            p_spec = half_vector_pdf(np.clip(_dot(_mirror(wi), wo), -1, 1), n, self.resolved)
        else:
            h = _normalise(wi + wo)
            vh = _dot(wi, h)
            p_h = half_vector_pdf(h[..., 2], n, self.resolved)
            with np.errstate(invalid="ignore", divide="ignore"):
                p_spec = np.where(vh > 0, p_h / (4 * vh), 0.0)
        p_diff = np.maximum(wo[..., 2], 0) / np.pi
        ok = (wi[..., 2] > 0) & (wo[..., 2] > 0)
        return np.where(ok, ps * p_spec + (1 - ps) * p_diff, 0.0)

    def sample(self, wi: Any, u0: Any, u1: Any, u2: Any, n: Any, specular: Any = 0.04,
               diffuse: Any = 0.0, parts: tuple[bool, bool] = (True, True)) -> tuple[np.ndarray, ...]:
        r"""Draw ``wo`` given ``wi``: (wo, pdf, weight = eval / pdf, specular?), weight 0 where it fails.

        ``u0`` picks the lobe (specular or diffuse), ``u1``, ``u2`` the
        direction; all in [0, 1). The last item says which lobe was drawn.
        """
        wi = np.asarray(wi, dtype=np.float64)
        f0, rho = self._reflectances(specular, diffuse)
        u0, u1, u2 = (np.asarray(u, dtype=np.float64) for u in (u0, u1, u2))
        shape = np.broadcast_shapes(wi.shape[:-1], u0.shape, u1.shape, u2.shape, np.shape(n))
        wi = np.broadcast_to(wi, shape + (3,))
        ps = np.broadcast_to(self._specular_probability(wi[..., 2], f0, rho, parts), shape)
        h, _ = sample_half_vector(np.broadcast_to(u1, shape), np.broadcast_to(u2, shape), n, self.resolved)
        if self.cosine == "phong":  # h's direction about R (in R's frame) instead of about N
            tangent, bitangent, axis = _frame(_mirror(wi))
            reflected = h[..., :1] * tangent + h[..., 1:2] * bitangent + h[..., 2:] * axis
        else:
            reflected = 2 * _dot(wi, h)[..., None] * h - wi
        # cosine-weighted hemisphere (Malley's method) from the same two numbers
        r, phi = np.sqrt(np.broadcast_to(u1, shape)), 2 * np.pi * np.broadcast_to(u2, shape)
        diffuse_dir = np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(np.maximum(1 - r * r, 0))], axis=-1)
        chose_specular = np.broadcast_to(u0, shape) < ps
        wo = np.where(chose_specular[..., None], reflected, diffuse_dir)
        pdf = self.pdf(wi, wo, n, f0, rho, parts)
        value = self.eval(wi, wo, n, f0, rho, parts)
        with np.errstate(invalid="ignore", divide="ignore"):
            weight = np.where((pdf > 0)[..., None], value / pdf[..., None], 0.0)
        return wo, pdf, weight, chose_specular
