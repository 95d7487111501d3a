r"""Importance sampling of a lobe's half vectors: :func:`sample_half_vector`, :func:`half_vector_pdf`.

The target density of a half vector h (per solid angle, z the normal) is
:math:`D(h)(N\cdot H)`, D the lobe normalised as a microfacet distribution
(:mod:`cubicbrdf.physical.normalization`); in :math:`u = 1 - N\cdot H` it is
:math:`2\pi c_n \max(f(1 - u), 0)(1 - u)`, and the azimuth is uniform.

- A model that declares a ``closed_form_sampler``
  (:class:`~cubicbrdf.lobes.model.ClosedFormSampler`) is sampled by it:
  ``exact`` (:math:`x^n`) inverts its CDF as
  :math:`N\cdot H = (1 - \xi_1)^{1/(n+2)}` (computed as
  :math:`u = -\mathrm{expm1}(\mathrm{log1p}(-\xi_1) / (n + 2))`), with the pdf
  :math:`(n+2)/(2\pi)\,(N\cdot H)^{n+1}`, exactly D(h)(N.H).
- Every other model has no closed-form inverse: its CDF mixes a polynomial
  with logarithms (schlick, the paper's tail and combined lobe, sg's
  :math:`x e^{nx}` needs Lambert's W even without the cosine) or is a
  rational function of degree 12 with log/arctan parts (rational4), or a
  degree-25 polynomial (poly8), or has no elementary form (power-k). They
  sample a **tabulated inverse CDF**: for exponents on a grid
  :math:`n_j = 2^{j/32}`, :data:`TABLE_CELLS` cells in u,
  geometric about :math:`-u_0 = -s/8` (s = 1 - 0.5^{1/n}, the lobe's
  width), each holding the lobe's own mass :math:`\int D(h)(N\cdot H)` over
  the cell (8-point Gauss-Legendre per cell); a cell is chosen by its
  cumulative mass and u is uniform within it. The density sampled is the
  derivative of that piecewise-linear CDF -- piecewise constant in u, equal
  to the cell's mass over its width -- and that is the pdf returned, so
  sampling and pdf agree exactly. An exponent between two grid points
  samples the mixture :math:`(1 - w) T_j + w T_{j+1}`,
  :math:`w = 32 \log_2 n - j` (the first random number picks the table and
  is rescaled), whose pdf is the same mixture: the distribution is a pure
  function of (n, N.H), whatever else is in the array. It follows
  D(h)(N.H) to within the cells' resolution (measured in
  tests/test_physical_sampling.py: the ratio of the two stays within a few
  per cent where the lobe holds its mass).

Tables are built on first use of each grid exponent (256 cells x 8 lobe
evaluations each) and kept for the process. Tabulated models accept n up to
:data:`~cubicbrdf.physical.normalization.MAX_QUADRATURE_N`.

References
----------
B. Walter et al., "Microfacet models for refraction through rough
surfaces", EGSR 2007 (sampling D(h) cos and the 1/(4 V.H) Jacobian).
M. Pharr, W. Jakob, G. Humphreys, "Physically Based Rendering", 4th ed.,
section A.5 (sampling piecewise-constant 1D functions).
"""

from __future__ import annotations

import threading
from functools import cache
from typing import Any

import numpy as np

from .._checks import _real_array, as_exponent, check_shapes
from ..coefficients import split_gap
from ..lobes import ResolvedModel, resolved_model
from ..lobes.model import version
from .normalization import MAX_QUADRATURE_N

__all__ = ["STEPS_PER_OCTAVE", "TABLE_CELLS", "half_vector_pdf", "sample_half_vector", "sampling_kind"]

TABLE_CELLS = 256
"""Cells of a tabulated inverse CDF."""

STEPS_PER_OCTAVE = 32
"""Grid exponents n_j = 2^(j / STEPS_PER_OCTAVE) of the tables."""

_CELL_NODES = 8


def sampling_kind(method: str | ResolvedModel = "exact", **options: Any) -> str:
    """``"closed form"`` for a model that declares a ``closed_form_sampler``, ``"table"`` for the tabulated inverse CDF.

    Examples
    --------
    >>> sampling_kind("exact"), sampling_kind("combined")
    ('closed form', 'table')
    """
    return "table" if resolved_model(method, options).model.closed_form_sampler is None else "closed form"


def _on_the_cosine_grid(u: np.ndarray) -> np.ndarray:
    """u rounded so that 1 - (1 - u) == u: the u a caller gets back from N.H = 1 - u (idempotent, monotone)."""
    return 1 - (1 - u)


# The largest u on the cosine grid below an edge e on it (0 < e <= 1) is e - 2^-53: above 0.5 the float64
# spacing is 2^-53, below it the grid values are the multiples of 2^-53.
_GRID_STEP = 2.0 ** -53


def _edges(n: np.ndarray) -> np.ndarray:
    """Cell edges in u for exponents n, shape (K, TABLE_CELLS + 1): geometric in u + u0, u0 = s/8."""
    return _edge(np.arange(TABLE_CELLS + 1)[None, :], np.asarray(n, dtype=np.float64).reshape(-1, 1))


def _cell_of(u: np.ndarray, n: np.ndarray) -> np.ndarray:
    """The cell i with edge i <= u < edge i + 1 (:func:`_edge`, exactly; u = 1 is in the last cell)."""
    u0 = split_gap(n) / 8
    with np.errstate(invalid="ignore"):
        guess = np.floor(TABLE_CELLS * np.log1p(u / u0) / np.log1p(1 / u0))
    i = np.clip(np.nan_to_num(guess), 0, TABLE_CELLS - 1).astype(np.intp)
    # the logarithms may put u one cell off near an edge: settle it with the edges themselves
    i = np.where((i > 0) & (u < _edge(i, n)), i - 1, i)
    return np.where((i < TABLE_CELLS - 1) & (u >= _edge(i + 1, n)), i + 1, i)


class _Tables:
    """The tables of one model and options, built on demand per grid index j and kept."""

    def __init__(self, model, options):
        self.model, self.options = model, options
        self.rows: dict[int, int] = {}
        self.cdf = np.zeros((0, TABLE_CELLS + 1))
        self.lock = threading.Lock()

    def _build(self, js: np.ndarray) -> np.ndarray:
        n = 2.0 ** (js / STEPS_PER_OCTAVE)
        edges = _edges(n)
        nodes, weights = np.polynomial.legendre.leggauss(_CELL_NODES)
        a, b = edges[:, :-1, None], edges[:, 1:, None]
        half = (b - a) / 2
        u = a + half * (1 + nodes)
        x = 1 - u
        f = self.model.value(x.reshape(n.size, -1), n[:, None], **self.options).reshape(u.shape)
        mass = np.sum(np.maximum(f, 0) * x * weights * half, axis=2)
        cdf = np.concatenate([np.zeros((n.size, 1)), np.cumsum(mass, axis=1)], axis=1)
        cdf /= cdf[:, -1:]
        cdf[:, -1] = 1.0
        return cdf

    def lookup(self, j: np.ndarray) -> np.ndarray:
        """Row indices into :attr:`cdf` of the grid indices j (building the missing tables)."""
        with self.lock:
            wanted = np.unique(j)
            missing = np.array([v for v in wanted.tolist() if v not in self.rows], dtype=np.int64)
            if missing.size:
                self.cdf = np.concatenate([self.cdf, self._build(missing.astype(np.float64))])
                for v in missing.tolist():
                    self.rows[v] = len(self.rows)
            index = np.array([self.rows[v] for v in wanted.tolist()], dtype=np.intp)
            return index[np.searchsorted(wanted, j)], self.cdf


@cache
def _tables(choice: ResolvedModel, registry_version: int) -> _Tables:
    return _Tables(choice.model, choice.kwargs)


def _tables_for(choice: ResolvedModel) -> _Tables:
    """The tables of a model and its options (one set for each, kept until the registry changes)."""
    return _tables(choice, version())


def _grid(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Grid index j and mixture weight w of exponents n: n sits between n_j and n_{j+1}."""
    position = STEPS_PER_OCTAVE * np.log2(n)
    j = np.floor(position)
    return j.astype(np.int64), position - j


def _check_n(n: Any, method: str, tabulated: bool) -> np.ndarray:
    na = as_exponent(n)
    if tabulated and np.any(na > MAX_QUADRATURE_N):
        raise ValueError(f"n must be <= {MAX_QUADRATURE_N:g} for method {method!r} (its sampling table is built "
                         f"by quadrature in float64), got {float(np.max(na))!r}")
    return na


def _table_pdf_u(u: np.ndarray, n: np.ndarray, tables: _Tables) -> np.ndarray:
    """Density in u of the tabulated (mixture) distribution."""
    j, w = _grid(n)
    out = np.zeros(np.broadcast_shapes(u.shape, n.shape))
    for step, weight in ((0, 1 - w), (1, w)):
        jj = np.broadcast_to(j + step, out.shape)
        nj = 2.0 ** (jj / STEPS_PER_OCTAVE)
        rows, cdf = tables.lookup(jj.reshape(-1))
        ub = np.broadcast_to(u, out.shape).reshape(-1)
        cell = _cell_of(ub, nj.reshape(-1))
        edges_lo = _edge(cell, nj.reshape(-1))
        edges_hi = _edge(cell + 1, nj.reshape(-1))
        mass = cdf[rows, cell + 1] - cdf[rows, cell]
        density = mass / (edges_hi - edges_lo)
        out += np.broadcast_to(weight, out.shape) * density.reshape(out.shape)
    return out


def _edge(i: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Edge i (0 .. TABLE_CELLS) of the cells of exponent n, on the cosine grid (:func:`_on_the_cosine_grid`)."""
    u0 = split_gap(n) / 8
    e = _on_the_cosine_grid(u0 * np.expm1(i / TABLE_CELLS * np.log1p(1 / u0)))
    return np.where(i >= TABLE_CELLS, 1.0, e)


def half_vector_pdf(n_dot_h: Any, n: Any, method: str | ResolvedModel = "exact", **options: Any) -> Any:
    r"""The density (per solid angle) with which :func:`sample_half_vector` draws a half vector.

    The declared closed-form sampler's pdf (``exact``:
    :math:`(n + 2)/(2\pi)(N\cdot H)^{n+1}`); for the other models the
    tabulated density (module docstring), which follows
    :math:`D(h)(N\cdot H)`. 0 for :math:`N\cdot H \le 0` and for a NaN
    :math:`N\cdot H` (for every model alike: no half vector is drawn there).

    Parameters
    ----------
    n_dot_h : array_like
        Cosine of the half vector with the normal (values above 1 count as
        1). Computed in float64; returned in its dtype, but at least float32
        (float32 stays float32; float16 cannot hold the peak density,
        (n + 2)/(2 pi) > 65504 from n = 4.1e5).
    n : float or array_like
        Exponent(s), finite and >= 1; broadcasts with ``n_dot_h``.
    method : str
        A registered lobe model; ``**options`` its options.

    Returns
    -------
    numpy.ndarray or numpy scalar

    Examples
    --------
    >>> import numpy as np
    >>> bool(np.isclose(half_vector_pdf(1.0, 25.0), 27 / (2 * np.pi)))
    True
    """
    choice = resolved_model(method, options)
    model, resolved = choice.model, choice.options
    x = _real_array(n_dot_h, "n_dot_h")
    dtype = np.result_type(x, np.float32)
    sampler = model.closed_form_sampler
    na = _check_n(n, model.name, sampler is None)
    check_shapes(("n_dot_h", x), ("n", na))
    above = x > 0  # False for NaN too
    mu = np.where(above, np.clip(x.astype(np.float64), 0, 1), 1.0)
    if sampler is not None:
        out = sampler.pdf(mu, na, **resolved)
    else:
        out = _table_pdf_u(1 - mu, na, _tables_for(choice)) / (2 * np.pi)
    out = np.where(above, out, 0).astype(dtype)
    return out[()] if out.ndim == 0 else out


def sample_half_vector(u1: Any, u2: Any, n: Any, method: str | ResolvedModel = "exact", **options: Any) -> tuple[Any, Any]:
    r"""Draw half vectors with density :math:`\propto D(h)(N\cdot H)` of the lobe ``method``: (h, pdf).

    Parameters
    ----------
    u1, u2 : array_like
        Uniform random numbers in [0, 1) (values outside: ValueError naming
        them); broadcast with n. u1 picks the polar angle (and, between grid
        exponents, the table), u2 the azimuth :math:`2\pi u_2`.
    n : float or array_like
        Exponent(s), finite and >= 1 (<= 1e8 for tabulated models).
    method : str, default "exact"
        A registered lobe model; ``**options`` its options.

    Returns
    -------
    h : numpy.ndarray, shape (..., 3)
        Unit half vectors in the local frame, z along the normal (z > 0),
        in the dtype ``result_type(u1, u2, 1.0)``.
    pdf : numpy.ndarray
        Their density per solid angle, equal to :func:`half_vector_pdf` at
        ``h[..., 2]`` (computed from the float64 cosine) and > 0 for every
        u1 in [0, 1), however close to 1; in that dtype but at least float32
        (float16 cannot hold the peak density of n above 4.1e5).

    Examples
    --------
    >>> import numpy as np
    >>> h, pdf = sample_half_vector(np.array([0.5, 0.9]), np.array([0.0, 0.25]), 25.0)
    >>> np.round(h, 4)
    array([[0.2237, 0.    , 0.9747],
           [0.    , 0.396 , 0.9183]])
    >>> bool(np.allclose(pdf, half_vector_pdf(h[:, 2], 25.0)))
    True
    """
    choice = resolved_model(method, options)
    model, resolved = choice.model, choice.options
    a, b = _real_array(u1, "u1"), _real_array(u2, "u2")
    for arr, name in ((a, "u1"), (b, "u2")):
        bad = ~((arr >= 0) & (arr < 1))
        if np.any(bad):
            raise ValueError(f"{name} must lie in [0, 1), got {float(arr[bad].flat[0] if arr.ndim else arr)!r}")
    dtype = np.result_type(a, b, 1.0)
    sampler = model.closed_form_sampler
    na = _check_n(n, model.name, sampler is None)
    check_shapes(("u1", a), ("u2", b), ("n", na))
    a64, b64, n64 = np.broadcast_arrays(a.astype(np.float64), b.astype(np.float64), na)
    if sampler is not None:
        u = sampler.inverse_cdf(a64, n64, **resolved)
    else:
        u = _sample_table(a64, n64, _tables_for(choice))
    mu = 1 - u
    sin_theta = np.sqrt(np.maximum(u * (2 - u), 0))
    phi = 2 * np.pi * b64
    h = np.stack([sin_theta * np.cos(phi), sin_theta * np.sin(phi), mu], axis=-1)
    pdf = np.asarray(half_vector_pdf(mu, na, method, **options)).astype(np.result_type(dtype, np.float32))
    return h.astype(dtype), pdf[()] if pdf.ndim == 0 else pdf


def _sample_table(u1: np.ndarray, n: np.ndarray, tables: _Tables) -> np.ndarray:
    shape = u1.shape
    u1, n = u1.reshape(-1), n.reshape(-1)
    j, w = _grid(n)
    upper = u1 >= 1 - w  # the first random number picks the table ...
    xi = np.where(upper, (u1 - (1 - w)) / np.where(w > 0, w, 1), u1 / np.where(w < 1, 1 - w, 1))  # ... and is reused
    xi = np.clip(xi, 0, np.nextafter(1.0, 0))
    jj = j + upper
    nj = 2.0 ** (jj / STEPS_PER_OCTAVE)
    rows, cdf = tables.lookup(jj)
    # One sorted array of all rows and one search for every sample: (row, cdf) pairs as complex numbers,
    # which numpy orders by real part, then imaginary part. Exact, unlike an offset row + cdf, whose
    # rounding put xi close to 1 into the empty cells after the lobe's support.
    flat = (np.arange(cdf.shape[0])[:, None] + 1j * cdf).reshape(-1)
    cell = np.searchsorted(flat, rows + 1j * xi, side="right") - 1 - rows * (TABLE_CELLS + 1)
    cell = np.clip(cell, 0, TABLE_CELLS - 1)  # cdf[cell] <= xi < cdf[cell + 1]: a cell with mass
    lo, hi = cdf[rows, cell], cdf[rows, cell + 1]
    frac = np.clip((xi - lo) / (hi - lo), 0, 1)
    e0, e1 = _edge(cell, nj), _edge(cell + 1, nj)
    # inside the cell even after N.H = 1 - u rounds (edges are on that grid): its pdf is the cell's, never 0
    u = np.clip(_on_the_cosine_grid(e0 + frac * (e1 - e0)), e0, e1 - _GRID_STEP)
    return u.reshape(shape)
