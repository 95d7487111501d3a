r"""Closed-form coefficients of the paper's cubic and rational tail, in float64.

Romanyuk, Snihur, Romanyuk, Koval and Zavalniuk (2023) approximate the
Blinn-Phong lobe :math:`x^n` by a cubic :math:`f` where :math:`x^n \ge 1/2`
and by a rational tail :math:`g` below, both matched in value (1/2) and slope
(:math:`n q^{n-1}`) at the split point

.. math:: q = 0.5^{1/n} = e^{-\ln 2 / n}.

Every coefficient here is written in terms of the gap :math:`s = 1 - q`,
computed as ``-expm1(-ln 2 / n)``, never as ``1 - 0.5**(1/n)``: for large n
the latter loses most of its digits, and so does everything built from it.

The paper's monomial coefficients and our stable-form coefficients describe
the same functions:

======================  ===============================================  ==========================================
piece                   paper's (monomial) form                          stable form (this package evaluates)
======================  ===============================================  ==========================================
cubic, x >= q           :math:`a x^3 + b x^2 + c x + d`                  :math:`x\,(1 + t (H_1 + t H_2))`, :math:`t = (1-x)/s`
tail, x < q             :math:`x / (A - B x)`                             :math:`x / (\alpha + \beta (1 - x))`
======================  ===============================================  ==========================================

with :math:`H_1 = -(2 - ns - 5s + 4s^2) / (2q^2)`,
:math:`H_2 = (1 - ns - 2s + 2s^2) / (2q^2)`, :math:`\alpha = A - B = 2 - 2ns`,
:math:`\beta = B = 2n - 2`. In the stable forms every term is O(1) over the
piece's own zone and no two large numbers are subtracted, which is what keeps
float32 evaluation within about 1e-7 of float64 (see ``docs/accuracy.md``).

References
----------
O. N. Romanyuk, A. V. Snihur, O. V. Romanyuk, L. G. Koval, Ye. K. Zavalniuk,
"Approximation of the distribution function of the reflectiveness of the
surface by the third-degree polynom", Optoelectronic Information-Power
Technologies 46(2):37-43, 2023, doi:10.31649/1681-7893-2023-46-2-37-43.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ._checks import as_exponent

__all__ = [
    "EXP2LIN_ACCURATE_FROM",
    "EXP2LIN_POLYNOMIAL",
    "EXP2POLY_POLYNOMIALS",
    "EXP2POLY_SPLIT",
    "FROM_N_POLYNOMIALS",
    "POLY8_POLYNOMIALS",
    "RATIONAL4_POLYNOMIALS",
    "CubicMonomial",
    "Exp2lin",
    "Exp2poly",
    "Poly8",
    "Rational4",
    "CubicStable",
    "TailMonomial",
    "TailStable",
    "cubic_coefficients",
    "cubic_stable_coefficients",
    "exp2lin_coefficients",
    "exp2poly_coefficients",
    "exp2poly_k",
    "poly8_coefficients",
    "rational4_coefficients",
    "split_gap",
    "split_point",
    "tail_coefficients",
    "tail_stable_coefficients",
]

_LN2 = float(np.log(2.0))


class CubicMonomial(NamedTuple):
    """The paper's cubic :math:`a x^3 + b x^2 + c x + d` (d is always 0)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray


class CubicStable(NamedTuple):
    """The cubic as :math:`x (1 + t (H_1 + t H_2))` with :math:`t = (1 - x) s^{-1}`."""

    inv_s: np.ndarray
    h1: np.ndarray
    h2: np.ndarray


class TailMonomial(NamedTuple):
    """The paper's tail :math:`x / (A - B x)`."""

    A: np.ndarray
    B: np.ndarray


class TailStable(NamedTuple):
    r"""The tail as :math:`x / (\alpha + \beta (1 - x))`."""

    alpha: np.ndarray
    beta: np.ndarray


def _quiet() -> np.errstate:
    """Overflow, underflow and division by an underflowed s*s stay silent (see each function)."""
    return np.errstate(over="ignore", divide="ignore", under="ignore")


def _scalar_or_array(value: np.ndarray) -> Any:
    return value[()] if value.ndim == 0 else value


def split_gap(n: Any) -> np.ndarray:
    r"""Gap :math:`s = 1 - q = -\operatorname{expm1}(-\ln 2 / n)` between the split point and 1.

    Parameters
    ----------
    n : float or array_like
        Specular exponent(s), finite and >= 1.

    Returns
    -------
    numpy.float64 or numpy.ndarray
        :math:`s`, accurate to full float64 precision for every n.

    Examples
    --------
    >>> float(split_gap(1.0))
    0.5
    >>> round(float(split_gap(1e6)) * 1e6, 6)  # ~ ln 2 / n for large n
    0.693147
    """
    n = as_exponent(n)
    return _scalar_or_array(-np.expm1(-_LN2 / n))


def split_point(n: Any) -> np.ndarray:
    r"""Split point :math:`q = 0.5^{1/n}`, where :math:`q^n = 1/2`.

    The cubic is used for :math:`x \ge q` (the glare's epicentre), the tail below.

    Examples
    --------
    >>> float(split_point(1))
    0.5
    >>> round(float(split_point(25)), 12)
    0.972654947412
    """
    n = as_exponent(n)
    return _scalar_or_array(np.exp(-_LN2 / n))


def _gap_terms(n: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    n = as_exponent(n)
    s = -np.expm1(-_LN2 / n)
    q = 1.0 - s
    return n, s, q, n * s


def cubic_coefficients(n: Any) -> CubicMonomial:
    r"""The paper's cubic coefficients ``(a, b, c, d)``, float64, vectorised over n.

    .. math::

        a &= \frac{n q - n + 2 q^2 - 2 q + 1}{2 q^2 (q - 1)^2}
           = \frac{1 - ns - 2s + 2s^2}{2 q^2 s^2} \\
        b &= -\frac{n q^2 - n + 4 q^3 - 3 q^2 + 1}{2 q^2 (q - 1)^2}
           = \frac{-2 + 2ns + 6s - ns^2 - 9s^2 + 4s^3}{2 q^2 s^2} \\
        c &= 1 - a - b = \frac{1 - ns - 3s + 6s^2 - 2s^3}{2 q s^2}, \qquad d = 0

    The right-hand forms (in :math:`s = 1 - q`) are algebraically identical to
    the paper's and are what is computed: they have no cancellation, whereas
    ``1 - a - b`` loses about :math:`2 \log_{10} n` digits.

    Parameters
    ----------
    n : float or array_like
        Specular exponent(s), finite and >= 1 (up to float64's largest value).
        NaN, inf, n < 1: ValueError naming ``n``; non-real input: TypeError.

    Returns
    -------
    CubicMonomial
        Named tuple of float64 values or arrays shaped like ``n``. Never NaN;
        a, b, c grow like :math:`n^2` and, where their true value exceeds
        float64's range (n above ~1e154), are +inf, -inf, +inf, silently.

    Examples
    --------
    >>> a, b, c, d = cubic_coefficients(1)
    >>> float(a), float(b), float(c), float(d)
    (0.0, 0.0, 1.0, 0.0)
    >>> a, b, c, d = cubic_coefficients(25)
    >>> round(float(a + b + c + d), 12)
    1.0
    """
    n, s, q, ns = _gap_terms(n)
    with _quiet():  # a, b, c ~ n^2: beyond float64's range from n ~ 1e154, they overflow to +-inf
        den = 2.0 * q * q * s * s
        a = (1.0 - ns - 2.0 * s + 2.0 * s * s) / den
        b = (-2.0 + 2.0 * ns + 6.0 * s - ns * s - 9.0 * s * s + 4.0 * s**3) / den
        c = (1.0 - ns - 3.0 * s + 6.0 * s * s - 2.0 * s**3) / (2.0 * q * s * s)
    d = np.zeros_like(a)
    return CubicMonomial(*(_scalar_or_array(v) for v in (a, b, c, d)))


def cubic_stable_coefficients(n: Any) -> CubicStable:
    r"""Coefficients of the stable cubic :math:`x (1 + t (H_1 + t H_2))`, :math:`t = (1-x)/s`.

    .. math::

        H_1 = -\frac{2 - ns - 5s + 4s^2}{2 q^2}, \qquad
        H_2 = \frac{1 - ns - 2s + 2s^2}{2 q^2}

    Derived from the monomial form by writing :math:`f(x) = x\,h(x)` (the
    paper's :math:`d = 0`) and expanding :math:`h` about :math:`x = 1`:
    :math:`H_1 = -(2a + b)\,s`, :math:`H_2 = a s^2`. Both stay O(1) for every n
    (they tend to -(2 - ln 2)/2 and (1 - ln 2)/2), and so does t on the
    cubic's zone [q, 1], where it runs from 1 to 0.

    Returns
    -------
    CubicStable
        ``(inv_s, h1, h2)``, float64; h1 and h2 are always finite, inv_s
        is +inf (silently) only for n above ~1.2e308.

    Examples
    --------
    >>> inv_s, h1, h2 = cubic_stable_coefficients(1)
    >>> float(inv_s), float(h1), float(h2)
    (2.0, 0.0, 0.0)
    """
    n, s, q, ns = _gap_terms(n)
    den = 2.0 * q * q
    h1 = (-2.0 + ns + 5.0 * s - 4.0 * s * s) / den  # (written so n = 1 gives +0.0)
    h2 = (1.0 - ns - 2.0 * s + 2.0 * s * s) / den
    with _quiet():  # 1/s ~ n / ln 2 overflows to inf only for n > ~1.2e308
        inv_s = 1.0 / s
    return CubicStable(*(_scalar_or_array(v) for v in (inv_s, h1, h2)))


def tail_coefficients(n: Any) -> TailMonomial:
    r"""The paper's tail coefficients: :math:`A = 2 n q`, :math:`B = 2n - 2`.

    From :math:`g(q) = 1/2` and :math:`g'(q) = n q^{n-1}` for
    :math:`g(x) = x / (A - B x)`.

    Examples
    --------
    >>> A, B = tail_coefficients(1)
    >>> float(A), float(B)
    (1.0, 0.0)
    """
    n, s, q, ns = _gap_terms(n)
    with _quiet():  # 2n overflows to inf (silently) for n > ~9e307
        return TailMonomial(_scalar_or_array(2.0 * n * q), _scalar_or_array(2.0 * n - 2.0))


def tail_stable_coefficients(n: Any) -> TailStable:
    r"""Coefficients of the stable tail :math:`x / (\alpha + \beta (1 - x))`.

    .. math:: \alpha = A - B = 2 - 2 n s, \qquad \beta = B = 2n - 2

    Both are positive (:math:`\alpha` falls from 1 at n = 1 to
    :math:`2 - 2 \ln 2 \approx 0.614`), so the denominator is a sum of two
    positive terms: no cancellation, unlike :math:`A - Bx` with A and B near 2n.

    Examples
    --------
    >>> alpha, beta = tail_stable_coefficients(25)
    >>> round(float(alpha), 6), float(beta)
    (0.632747, 48.0)
    """
    n, s, q, ns = _gap_terms(n)
    with _quiet():  # beta = 2n - 2 overflows to inf (silently) for n > ~9e307
        return TailStable(_scalar_or_array(2.0 - 2.0 * ns), _scalar_or_array(2.0 * n - 2.0))


# ---------------------------------------------------------------- beyond the paper: rational4
RATIONAL4_POLYNOMIALS = (
    (0.347199475171521, 0.03633972902911632, 0.20397200896223844, 0.33153532535687075),  # a
    (0.028710013256240834, 0.07326422732157885, -0.31025978790201175, -1.561841404903854),  # b
    (0.0023835134472509267, 0.05265826944343786, 0.13508488212702832, 1.4526726637695082),  # c
)
"""Constants p_0..p_3 of each rational4 coefficient, ``(1/2 - s) * (p_0 + p_1 s + p_2 s^2 + p_3 s^3)``.

Fitted by ``scripts/fit_rational4.py`` (docs/beyond.md); the error figures
of the method are measured with these constants, so the fit's own error is
included in them."""


class Rational4(NamedTuple):
    r"""Coefficients of :math:`x / (1 + a t + b t^2 + c t^3)^4` with :math:`t = (1 - x) s^{-1}`."""

    inv_s: np.ndarray
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray


def rational4_coefficients(n: Any) -> Rational4:
    r"""Coefficients of the ``rational4`` lobe, closed form in the gap :math:`s = 1 - 0.5^{1/n}`.

    .. math::

        f(x) = \frac{x}{P(t)^4}, \quad P(t) = 1 + a t + b t^2 + c t^3, \quad t = \frac{1 - x}{s},

        a, b, c = \left(\tfrac12 - s\right) \sum_{j=0}^{3} p_j s^j

    with the constants :data:`RATIONAL4_POLYNOMIALS`. In the variable t the
    lobe :math:`x^n = (1 - s t)^n` tends to :math:`2^{-t}` as n grows, so
    smooth functions of s cover every real n >= 1; all three vanish at
    n = 1 (s = 1/2), where f = x exactly.

    Examples
    --------
    >>> r = rational4_coefficients(1)
    >>> float(r.inv_s), float(r.a), float(r.b), float(r.c)
    (2.0, 0.0, 0.0, 0.0)
    >>> [round(float(v), 4) for v in rational4_coefficients(1e9)[1:]]
    [0.1736, 0.0144, 0.0012]
    """
    return Rational4(*_fitted_in_gap(n, RATIONAL4_POLYNOMIALS))


def _fitted_in_gap(n: Any, polynomials: tuple[tuple[float, ...], ...]) -> tuple[Any, ...]:
    """``(1/s, *((1/2 - s) p(s) for p in polynomials))``, each p by Horner's rule (p_0 + s (p_1 + ...))."""
    n, s, q, ns = _gap_terms(n)
    lead = 0.5 - s
    values = []
    for poly in polynomials:
        acc = poly[-1]
        for p in reversed(poly[:-1]):
            acc = p + s * acc
        values.append(lead * acc + 0.0)  # "+ 0.0": the -0.0 of a negative p times lead = 0 (n = 1) becomes 0.0
    with _quiet():  # 1/s overflows to inf (silently) only for n > ~1.2e308
        inv_s = 1.0 / s
    return tuple(_scalar_or_array(v) for v in (inv_s, *values))


# ---------------------------------------------------------------- beyond the paper: poly8
POLY8_POLYNOMIALS = (
    (-0.17329299106966317, -0.018209384966023687, 0.17505085694206862, -1.2444930412392667, 1.7308589362645659, -1.3589732066256093),  # a
    (0.0075207532464161425, -0.08968738660649495, -0.2518252153765781, 1.552002815724966, -0.3676359598536096, 1.1632734299682117),  # b
    (-0.00019613766396134967, 0.004316484474140706, 0.010873530126939446, -0.4527641006808364, -0.8327779531473888, -0.7733284248822068),  # c
)
"""Constants p_0..p_5 of each poly8 coefficient, ``(1/2 - s) * (p_0 + p_1 s + ... + p_5 s^5)``.

Fitted by ``scripts/fit_poly8.py``: minimax of the two goals
(whole lobe 1/255, epicentre relative 0.2 %) held to each exponent's own
per-n optimum, with b^2 <= 0.9 * 3ac imposed (so P' < 0 for every t). The
error figures of the method are measured with these constants."""


class Poly8(NamedTuple):
    r"""Coefficients of :math:`x \max(0, 1 + a t + b t^2 + c t^3)^8` with :math:`t = (1 - x) s^{-1}`."""

    inv_s: np.ndarray
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray


def poly8_coefficients(n: Any) -> Poly8:
    r"""Coefficients of the ``poly8`` lobe, closed form in the gap :math:`s = 1 - 0.5^{1/n}`.

    .. math::

        f(x) = x \max(0, P(t))^8, \quad P(t) = 1 + a t + b t^2 + c t^3, \quad t = \frac{1 - x}{s},

        a, b, c = \left(\tfrac12 - s\right) \sum_{j=0}^{5} p_j s^j

    with the constants :data:`POLY8_POLYNOMIALS`. All three vanish at n = 1
    (s = 1/2), where f = x exactly; a < 0, c < 0 and b^2 < 3ac for every
    n > 1, so P is strictly decreasing in t and has one real root.

    Examples
    --------
    >>> r = poly8_coefficients(1)
    >>> float(r.inv_s), float(r.a), float(r.b), float(r.c)
    (2.0, 0.0, 0.0, 0.0)
    >>> [round(float(v), 5) for v in poly8_coefficients(1e9)[1:]]
    [-0.08665, 0.00376, -0.0001]
    """
    return Poly8(*_fitted_in_gap(n, POLY8_POLYNOMIALS))


# ---------------------------------------------------------------- in-shader coefficients (from_n)
FROM_N_POLYNOMIALS = {
    "gap": (0.19314717445822288, -0.04707889432538322, 0.008420109057439515, -0.0011761686874647852,
            0.00011446338360651623),
    "inv_s": (0.4999998985166068, 0.05776517409967671, -1.26221495535011e-05, -0.0004475928390866109),
    "h1": (-0.6534264000635356, 0.053485749657013595, 0.12766136100645137, 0.060847444635245794,
           0.0197135764194007, 0.0037760824422891663, 0.0016470244845065221),
    "h2": (0.1534264000325445, -0.20691215551580333, -0.16097459354469768, -0.06640799488411733,
           -0.020467470756506796, -0.003858310088934423, -0.001657891841395081),
}
r"""Constants of the transcendental-free coefficients in :math:`u = 1/n`, for shaders and per-element kernels.

Each is :math:`\sum_j c_j u^j` (Horner's rule), minimax on [0, 1] (``scripts/fit_from_n.py``):

- ``"gap"``: :math:`K`, with :math:`n s = 1/2 + (1 - u) K(u)` (max error 1.3e-8);
- ``"inv_s"``: :math:`P`, with :math:`1/s = n / \ln 2 + P(u)` (1.2e-7 absolute, 1/s >= 2);
- ``"h1"``, ``"h2"``: :math:`G_{1,2}`, with :math:`H_{1,2} = (1 - u) G_{1,2}(u)` (1.8e-8, 1.6e-8),

errors with the constants rounded to float32. Every one of these functions is
entire in u (s = -expm1(-u ln 2)), so a low degree reaches float32 accuracy
for every n >= 1; the factor (1 - u) makes n = 1 exact (s = 1/2, H = 0)."""


# ---------------------------------------------------------------- beyond the paper: exp2poly
EXP2POLY_SPLIT = 2.5
"""The exponent at which ``exp2poly`` changes sides: three coefficients from here up, four below."""

EXP2POLY_POLYNOMIALS = (
    (  # n >= 2.5: k1, k2, k3
        (1.00014429994812, -0.0033680156726117625, 0.033367468224097946, 2.2260292259852092),  # k1
        (0.5016069285495443, -0.06025185369677418, -4.051578338347905, -5.987843936837456),  # k2
        (0.33791514701123676, 2.152858555772768, 4.314766053899091, 3.8536156237041967),  # k3
    ),
    (  # n < 2.5: k1, k2, k3, k4 (equal to the n >= 2.5 set at n = 2.5, k4 = 0 there)
        (2.456221517854031, -11.65524447991113, 30.83987506264148, -28.831614401849357),  # k1
        (-17.159215483808683, 139.85667052136262, -360.33566257495585, 323.01354949937564),  # k2
        (61.03088823989712, -481.28410762983634, 1225.204229622519, -1067.937837751765),  # k3
        (-56.50267467178497, 454.39825062506, -1153.186707382793, 992.3118822227045),  # k4
    ),
)
"""Constants of ``exp2poly``'s k_j, ``p_0 + p_1 s + p_2 s^2 + p_3 s^3`` (Horner's rule in s):
``EXP2POLY_POLYNOMIALS[0]`` for n >= :data:`EXP2POLY_SPLIT` (k1, k2, k3),
``EXP2POLY_POLYNOMIALS[1]`` below it (k1 .. k4).

Fitted by ``scripts/fit_exp2poly.py`` (the n < 2.5 set with ``--keep-large --continuous``: it meets
the other set at n = 2.5, so the lobe is continuous in n): minimax of the two goals (whole lobe
1/255, epicentre relative 0.2 %) held to each exponent's own per-n optimum,
with k1 + 2 k2 u + 3 k3 u^2 (+ 4 k4 u^3) > 0 on [0, 1] imposed (so the lobe
rises with x). The Taylor series of x^(n-1) has k_j = 1/j. The error figures
of the method are measured with these constants."""


class Exp2poly(NamedTuple):
    r"""Coefficients of :math:`x\,2^{(x - 1) R(x)}`, :math:`R(x) = c_0 + x (c_1 + x (c_2 + x c_3))`."""

    c0: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    c3: np.ndarray


def _horner(poly: tuple[float, ...], s: np.ndarray) -> np.ndarray:
    acc = poly[-1]
    for p in reversed(poly[:-1]):
        acc = p + s * acc
    return acc


def exp2poly_k(n: Any) -> tuple[np.ndarray, ...]:
    r"""The four :math:`k_j` of ``exp2poly`` at n, float64 (k4 = 0 where n >= :data:`EXP2POLY_SPLIT`).

    .. math:: f(x) = x \exp_2\!\Big(-\frac{n - 1}{\ln 2} \sum_j k_j u^j\Big), \qquad u = 1 - x

    Each :math:`k_j` is a cubic in the gap :math:`s = 1 - 0.5^{1/n}`
    (:data:`EXP2POLY_POLYNOMIALS`), one set of constants on each side of the
    split. In the variable :math:`t = u/s` this is
    :math:`x \exp_2(-t P(t))` with
    :math:`P(t) = \frac{(n - 1) s}{\ln 2}(k_1 + k_2 s t + k_3 s^2 t^2 + k_4 s^3 t^3)`.

    Examples
    --------
    >>> [round(float(k), 4) for k in exp2poly_k(1e6)]  # near the Taylor series' 1, 1/2, 1/3 as s -> 0
    [1.0001, 0.5016, 0.3379, 0.0]
    """
    n = as_exponent(n)
    s = -np.expm1(-_LN2 / n)
    small = n < EXP2POLY_SPLIT
    large_k = [_horner(p, s) for p in EXP2POLY_POLYNOMIALS[0]] + [np.zeros_like(s)]
    small_k = [_horner(p, s) for p in EXP2POLY_POLYNOMIALS[1]]
    return tuple(_scalar_or_array(np.where(small, b, a)) for a, b in zip(large_k, small_k))


def exp2poly_coefficients(n: Any) -> Exp2poly:
    r"""Coefficients of the ``exp2poly`` lobe :math:`x\,2^{(x - 1) R(x)}` (the shader struct), float64.

    With :math:`m = (n - 1)/\ln 2` and :math:`k_j` from :func:`exp2poly_k`,
    :math:`R(x) = m (k_1 + k_2 u + k_3 u^2 + k_4 u^3)`, :math:`u = 1 - x`, in
    monomials of x:

    .. math::

        c_0 = m (k_1 + k_2 + k_3 + k_4), \quad c_1 = -m (k_2 + 2k_3 + 3k_4), \quad
        c_2 = m (k_3 + 3k_4), \quad c_3 = -m k_4

    so that :math:`(x - 1) R(x) = -m \sum_j k_j u^j`. n = 1 gives m = 0, R = 0
    and f = x exactly; :math:`c_3 = 0` for n >= :data:`EXP2POLY_SPLIT`.

    Examples
    --------
    >>> [float(v) for v in exp2poly_coefficients(1)]
    [0.0, 0.0, 0.0, 0.0]
    >>> float(exp2poly_coefficients(25).c3)
    0.0
    """
    n = as_exponent(n)
    k1, k2, k3, k4 = (np.asarray(k) for k in exp2poly_k(n))
    with _quiet():  # m ~ n / ln 2 overflows only for n > ~1e308
        m = (n - 1.0) / _LN2
        c0 = m * (k1 + k2 + k3 + k4)
        c1 = -m * (k2 + 2.0 * k3 + 3.0 * k4)
        c2 = m * (k3 + 3.0 * k4)
        c3 = np.where(k4 == 0.0, 0.0, -m * np.where(k4 == 0.0, 1.0, k4))  # 0 above the split, also for m = inf
    # "+ 0.0": the -0.0 of -m k at n = 1 (and of c3 above the split) becomes 0.0
    return Exp2poly(*(_scalar_or_array(v + 0.0) for v in (c0, c1, c2, c3)))


# ---------------------------------------------------------------- beyond the paper: exp2lin
EXP2LIN_POLYNOMIAL = (0.6022550163848014, 0.5584709019008811, -0.009710833249218804)
"""Constants of ``exp2lin``'s :math:`k_1 = 1 + s (a_0 + s (a_1 + s a_2))` (Horner's rule in s).

Fitted by ``scripts/fit_exp2lin.py``: the per-n minimax k1 (the larger of
whole-lobe absolute error / (1/255) and epicentre relative error / 0.2 %) on
48 log-spaced n in [30, 1e5], (k1 - 1)/s fitted by a quadratic in s and
refined so that the closed form matches the per-n optimum for every n >= 40.
As s -> 0 (n -> infinity), k1 -> 1 + 0.6023 s.
"""

EXP2LIN_ACCURATE_FROM = 42.8
"""The exponent from which ``exp2lin`` meets both accuracy goals at every n.

Below it one coefficient cannot follow x^n: at n = 42.798 the fit reaches
1/255 of whole-lobe absolute error and 0.2 % of epicentre relative error at
once (``scripts/fit_exp2lin.py``); at n = 20 the errors are 0.82 % and
0.42 %, at n = 2 3.8 % and 2.2 %.
"""


class Exp2lin(NamedTuple):
    r"""Coefficient of :math:`x\,2^{c (x - 1)}`: :math:`c = (n - 1) k_1 / \ln 2`."""

    c: np.ndarray


def exp2lin_coefficients(n: Any) -> Exp2lin:
    r"""Coefficient of the ``exp2lin`` lobe :math:`x\,2^{c (x - 1)}` (the shader struct), float64.

    .. math::

        c = \frac{n - 1}{\ln 2}\, k_1(s), \qquad k_1 = 1 + s (a_0 + s (a_1 + s a_2)), \qquad
        s = 1 - 0.5^{1/n}

    with the :math:`a_j` of :data:`EXP2LIN_POLYNOMIAL`. n = 1 gives c = 0 and
    f = x exactly.

    Examples
    --------
    >>> float(exp2lin_coefficients(1).c)
    0.0
    >>> round(float(exp2lin_coefficients(100).c / (99 / np.log(2))), 6)  # k1 = 1 + 0.6023 s + ...
    1.004187
    """
    n = as_exponent(n)
    s = -np.expm1(-_LN2 / n)
    with _quiet():  # (n - 1) / ln 2 overflows only for n > ~1e308
        c = (n - 1.0) / _LN2 * (1.0 + s * _horner(EXP2LIN_POLYNOMIAL, s))
    return Exp2lin(_scalar_or_array(c + 0.0))
