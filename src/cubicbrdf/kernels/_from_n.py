r"""Coefficients from n inside the compiled loops, for an exponent per element (``lobe(x, n)`` with array n).

With one n per value, coefficients computed on the host would cost numpy
passes (expm1, divisions, casts, broadcasts: ~50 ms for 2^20 float32 values
of the combined lobe) before the kernel even starts. Here each kernel computes
them per element, in its own loop:

- **float32** (x float32): the in-shader forms of ``glsl/from_n.glsl`` in
  float32, the same operations in the same order: one division u = 1/n and
  polynomials in u (:data:`~cubicbrdf.coefficients.FROM_N_POLYNOMIALS`), no
  transcendental, so the loop vectorises. Their error against the float64
  coefficients is below float32 rounding of the lobe (the lobe stays within
  2e-6 of float64 for every n, tests/test_kernels.py).
- **float64**: the closed forms of :mod:`cubicbrdf.coefficients`, operation
  for operation (``-expm1(-ln 2 / n)`` and all), so results agree with the
  numpy backend to an ulp of libm.

The lobes that only scale n (schlick's n - 1, sg's -n, power-k's
:math:`\sqrt{n/k}`) compute it in float64 and cast, as the host does, in
either dtype. For float32 x, n itself is first rounded to float32 (one
compiled pass, :func:`narrow_kernel`), so every float32 kernel sees the
float32 exponent. Every coefficient saturates at the dtype's largest finite
value, as :func:`~cubicbrdf._checks.to_dtype` does on the host.

Examples
--------
>>> import numpy as np
>>> from numba import njit
>>> from cubicbrdf.kernels._from_n import tail
>>> alpha, beta = njit(lambda n: tail(n))(np.float32(1.0))  # n = 1: exactly the host's (1, 0)
>>> float(alpha), float(beta)
(1.0, 0.0)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.extending import overload

from ..coefficients import (EXP2LIN_POLYNOMIAL, EXP2POLY_POLYNOMIALS, EXP2POLY_SPLIT, FROM_N_POLYNOMIALS,
                            POLY8_POLYNOMIALS, RATIONAL4_POLYNOMIALS)
# declared without numba (the models' pieces call them), compiled here
from ..lobes._pieces import cast, cubic, exp2lin, exp2poly, poly8, rational4, split, tail

__all__ = ["cast", "cubic", "exp2lin", "exp2poly", "narrow", "poly8", "rational4", "split", "tail"]

_LN2 = math.log(2.0)
_INV_LN2 = 1.0 / _LN2
_F32_MAX = float(np.finfo(np.float32).max)
_F64_MAX = float(np.finfo(np.float64).max)

# float32 constants, as a shader holds them (numba folds these tuples into the code)
_K = tuple(np.float32(v) for v in FROM_N_POLYNOMIALS["gap"])
_P = tuple(np.float32(v) for v in FROM_N_POLYNOMIALS["inv_s"])
_G1 = tuple(np.float32(v) for v in FROM_N_POLYNOMIALS["h1"])
_G2 = tuple(np.float32(v) for v in FROM_N_POLYNOMIALS["h2"])
_R4_32 = tuple(tuple(np.float32(v) for v in poly) for poly in RATIONAL4_POLYNOMIALS)
_P8_32 = tuple(tuple(np.float32(v) for v in poly) for poly in POLY8_POLYNOMIALS)
_R4_64 = RATIONAL4_POLYNOMIALS
_P8_64 = POLY8_POLYNOMIALS
_F32 = np.float32
_ONE32, _HALF32, _TWO32 = np.float32(1), np.float32(0.5), np.float32(2)
_INV_LN2_32 = np.float32(_INV_LN2)


@njit(inline="always")
def _sat(v, big):
    """v clipped to [-big, big] (the host's to_dtype); NaN cannot occur (n is validated)."""
    return min(max(v, -big), big)


@overload(cast, inline="always")
def _cast(v, like):
    if like == types.float32:
        return lambda v, like: np.float32(_sat(v, _F32_MAX))
    return lambda v, like: _sat(v, _F64_MAX)


@njit(inline="always")
def narrow(n):
    """float32(n), saturating at float32's largest value (the host's to_dtype)."""
    return np.float32(_sat(n, _F32_MAX))


# ---------------------------------------------------------------- float32: the in-shader forms
def _horner(u, c):
    """c[0] + u (c[1] + u (c[2] + ...)) for the 4 or 6 constants of rational4 and poly8 (unrolled)."""
    raise NotImplementedError("only callable from compiled code")


@overload(_horner, inline="always")
def _horner_impl(u, c):
    # chosen by the tuple's length when typing: straight-line code, which LLVM vectorises
    if c.count == 4:
        return lambda u, c: c[0] + u * (c[1] + u * (c[2] + u * c[3]))
    if c.count == 6:
        return lambda u, c: c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * (c[4] + u * c[5]))))
    return None


@njit(inline="always")
def _gap32(u):
    """K(u) in float32, with n s = 1/2 + (1 - u) K(u)."""
    return _K[0] + u * (_K[1] + u * (_K[2] + u * (_K[3] + u * _K[4])))


@njit(inline="always")
def _inv_s32(n, u):
    return _sat(n * _INV_LN2_32 + (_P[0] + u * (_P[1] + u * (_P[2] + u * _P[3]))), _F32(_F32_MAX))


@njit(inline="always")
def _cubic32(n):
    u = _ONE32 / n
    w = _ONE32 - u
    h1 = w * (_G1[0] + u * (_G1[1] + u * (_G1[2] + u * (_G1[3] + u * (_G1[4] + u * (_G1[5] + u * _G1[6]))))))
    h2 = w * (_G2[0] + u * (_G2[1] + u * (_G2[2] + u * (_G2[3] + u * (_G2[4] + u * (_G2[5] + u * _G2[6]))))))
    return _inv_s32(n, u), h1, h2


@njit(inline="always")
def _tail32(n):
    u = _ONE32 / n
    w = _ONE32 - u
    alpha = _ONE32 - _TWO32 * w * _gap32(u)
    beta = _sat(_TWO32 * n - _TWO32, _F32(_F32_MAX))
    return alpha, beta


@njit(inline="always")
def _split32(n):
    """q = 1 - s in float32."""
    u = _ONE32 / n
    return _ONE32 - u * (_HALF32 + (_ONE32 - u) * _gap32(u))


@njit(inline="always")
def _fitted32(n, polys):
    u = _ONE32 / n
    s = u * (_HALF32 + (_ONE32 - u) * _gap32(u))
    lead = _HALF32 - s
    return (_inv_s32(n, u), lead * _horner(s, polys[0]), lead * _horner(s, polys[1]),
            lead * _horner(s, polys[2]))


# ---------------------------------------------------------------- float64: the host's closed forms
@njit(inline="always")
def _gap64(n):
    s = -math.expm1(-_LN2 / n)
    return s, 1.0 - s, n * s


@njit(inline="always")
def _cubic64(n):
    s, q, ns = _gap64(n)
    den = 2.0 * q * q
    h1 = (-2.0 + ns + 5.0 * s - 4.0 * s * s) / den
    h2 = (1.0 - ns - 2.0 * s + 2.0 * s * s) / den
    return _sat(1.0 / s, _F64_MAX), h1, h2


@njit(inline="always")
def _tail64(n):
    s, q, ns = _gap64(n)
    return 2.0 - 2.0 * ns, _sat(2.0 * n - 2.0, _F64_MAX)


@njit(inline="always")
def _fitted64(n, polys):
    s, q, ns = _gap64(n)
    lead = 0.5 - s
    return (_sat(1.0 / s, _F64_MAX), lead * _horner(s, polys[0]) + 0.0, lead * _horner(s, polys[1]) + 0.0,
            lead * _horner(s, polys[2]) + 0.0)


# ---------------------------------------------------------------- per model, dispatched on the dtype of n
def _by_dtype(func, f32, f64):
    @overload(func, inline="always")
    def _impl(n):
        return (lambda n: f32(n)) if n == types.float32 else (lambda n: f64(n))

    return _impl


_by_dtype(cubic, _cubic32, _cubic64)
_by_dtype(tail, _tail32, _tail64)
_by_dtype(split, _split32, njit(inline="always")(lambda n: math.exp(-_LN2 / n)))
_by_dtype(rational4, njit(inline="always")(lambda n: _fitted32(n, _R4_32)),
          njit(inline="always")(lambda n: _fitted64(n, _R4_64)))
_by_dtype(poly8, njit(inline="always")(lambda n: _fitted32(n, _P8_32)),
          njit(inline="always")(lambda n: _fitted64(n, _P8_64)))


# ---------------------------------------------------------------- exp2poly (both dtypes: the in-shader form's steps)
_E2_LARGE_32 = tuple(tuple(np.float32(v) for v in poly) for poly in EXP2POLY_POLYNOMIALS[0])
_E2_SMALL_32 = tuple(tuple(np.float32(v) for v in poly) for poly in EXP2POLY_POLYNOMIALS[1])
_E2_LARGE_64 = EXP2POLY_POLYNOMIALS[0]
_E2_SMALL_64 = EXP2POLY_POLYNOMIALS[1]
_SPLIT32 = np.float32(EXP2POLY_SPLIT)


@njit(inline="always")
def _exp2poly_r(n, s, m, large, small_k, split, zero, one, two, three, big):
    """``(c0, c1, c2, c3)`` from the k_j polynomials in s (glsl/from_n.glsl's steps). Both sets are
    computed and blended by w in {0, 1} (exact): numba mis-scopes the phi of an inlined conditional."""
    w = one * (n < split)
    v = one - w
    m = _sat(m, big)  # finite, so that -m k4 = 0 above the split even where (n - 1) / ln 2 overflows
    k1 = w * _horner(s, small_k[0]) + v * _horner(s, large[0])
    k2 = w * _horner(s, small_k[1]) + v * _horner(s, large[1])
    k3 = w * _horner(s, small_k[2]) + v * _horner(s, large[2])
    k4 = w * _horner(s, small_k[3])
    return (_sat(m * (k1 + k2 + k3 + k4), big) + zero, _sat(-m * (k2 + two * k3 + three * k4), big) + zero,
            _sat(m * (k3 + three * k4), big) + zero, _sat(-m * k4, big) + zero)


@njit(inline="always")
def _exp2poly32(n):
    u = _ONE32 / n
    s = u * (_HALF32 + (_ONE32 - u) * _gap32(u))
    m = (n - _ONE32) * _INV_LN2_32
    return _exp2poly_r(n, s, m, _E2_LARGE_32, _E2_SMALL_32, _SPLIT32, _F32(0), _ONE32, _TWO32, _F32(3),
                           _F32(_F32_MAX))


@njit(inline="always")
def _exp2poly64(n):
    s, q, ns = _gap64(n)
    m = (n - 1.0) / _LN2
    return _exp2poly_r(n, s, m, _E2_LARGE_64, _E2_SMALL_64, EXP2POLY_SPLIT, 0.0, 1.0, 2.0, 3.0, _F64_MAX)


_by_dtype(exp2poly, _exp2poly32, _exp2poly64)


# ---------------------------------------------------------------- exp2lin
_LIN32 = tuple(np.float32(v) for v in EXP2LIN_POLYNOMIAL)


@njit(inline="always")
def _exp2lin32(n):
    """glsl/from_n.glsl's steps in float32: c = (n - 1) / ln 2 * (1 + s (a0 + s (a1 + s a2)))."""
    u = _ONE32 / n
    s = u * (_HALF32 + (_ONE32 - u) * _gap32(u))
    return _sat((n - _ONE32) * _INV_LN2_32 * (_ONE32 + s * (_LIN32[0] + s * (_LIN32[1] + s * _LIN32[2]))),
                _F32(_F32_MAX))


@njit(inline="always")
def _exp2lin64(n):
    """The host's closed form, operation for operation."""
    s = -math.expm1(-_LN2 / n)
    a0, a1, a2 = EXP2LIN_POLYNOMIAL
    return _sat((n - 1.0) / _LN2 * (1.0 + s * (a0 + s * (a1 + s * a2))), _F64_MAX)


_by_dtype(exp2lin, _exp2lin32, _exp2lin64)
