"""Independent references for the tests: the paper's formulas at 50 digits (mpmath)."""

from __future__ import annotations

import math

import mpmath
import numpy as np

mpmath.mp.dps = 50

MP_FORMULAS: dict = {}
"""A model's formula at 50 digits, by name: ``f(x, n, k)`` on mpmath numbers (a new model adds its entry here,
docs/adding-a-model.md); the models below it are written out in :func:`mp_reference`."""

NP_FORMULAS: dict = {}
"""A model's formula in float64, by name: ``f(x, n)`` on arrays (vectorised), for :func:`np_reference`."""


def mp_split(n):
    """q and s = 1 - q at 50 digits, independently of the code under test."""
    n = mpmath.mpf(n)
    q = mpmath.power(mpmath.mpf("0.5"), 1 / n)
    return q, 1 - q


def mp_paper_cubic(n):
    """The paper's a, b, c, d (Romanyuk et al. 2023), evaluated at 50 digits."""
    n = mpmath.mpf(n)
    q, _ = mp_split(n)
    den = 2 * q**2 * (q - 1) ** 2
    a = (n * q - n + 2 * q**2 - 2 * q + 1) / den
    b = -(n * q**2 - n + 4 * q**3 - 3 * q**2 + 1) / den
    return a, b, 1 - a - b, mpmath.mpf(0)


def mp_paper_tail(n):
    n = mpmath.mpf(n)
    q, _ = mp_split(n)
    return 2 * n * q, 2 * n - 2


def mp_reference(method, x, n, k=4):
    """Each lobe model at 50 digits, written from its published formula."""
    x, n = mpmath.mpf(x), mpmath.mpf(n)
    if method in MP_FORMULAS:
        return MP_FORMULAS[method](x, n, mpmath.mpf(k))
    if method == "exact":
        return x**n
    if method == "schlick":
        return x / (n - n * x + x)
    if method == "sg":
        return mpmath.exp(-n * (1 - x))
    if method.startswith("power_k"):
        k = mpmath.mpf(method[7:] or k)
        y = mpmath.sqrt(n / k) * mpmath.acos(x)
        return mpmath.cos(y) ** k if y < mpmath.pi / 2 else mpmath.mpf(0)
    if method == "rational4":
        # x / (1 + a t + b t^2 + c t^3)^4, t = (1 - x)/s, coefficients from the
        # fitted constants (their definition), evaluated here at 50 digits
        from cubicbrdf.coefficients import RATIONAL4_POLYNOMIALS

        _, s = mp_split(n)
        a, b, c = ((mpmath.mpf("0.5") - s) * sum(mpmath.mpf(p) * s**j for j, p in enumerate(poly))
                   for poly in RATIONAL4_POLYNOMIALS)
        t = (1 - x) / s
        return x / (1 + a * t + b * t**2 + c * t**3) ** 4
    if method == "poly8":
        # x max(0, 1 + a t + b t^2 + c t^3)^8, t = (1 - x)/s, coefficients
        # from the fitted constants (their definition), evaluated here at 50 digits
        from cubicbrdf.coefficients import POLY8_POLYNOMIALS

        _, s = mp_split(n)
        a, b, c = ((mpmath.mpf("0.5") - s) * sum(mpmath.mpf(p) * s**j for j, p in enumerate(poly))
                   for poly in POLY8_POLYNOMIALS)
        t = (1 - x) / s
        return x * max(mpmath.mpf(0), 1 + a * t + b * t**2 + c * t**3) ** 8
    if method == "exp2poly":
        # x exp2(-(n - 1)/ln 2 * sum_j k_j u^j), u = 1 - x, k_j cubics in s from the fitted constants
        # (their definition), the side chosen by n, evaluated here at 50 digits
        from cubicbrdf.coefficients import EXP2POLY_POLYNOMIALS, EXP2POLY_SPLIT

        _, s = mp_split(n)
        polys = EXP2POLY_POLYNOMIALS[0 if n >= EXP2POLY_SPLIT else 1]
        k = [sum(mpmath.mpf(p) * s**j for j, p in enumerate(poly)) for poly in polys]
        u = 1 - x
        return x * mpmath.power(2, -(n - 1) / mpmath.log(2) * sum(kj * u ** (j + 1) for j, kj in enumerate(k)))
    if method == "exp2lin":
        # x exp2(c (x - 1)), c = (n - 1) k1(s) / ln 2, k1 from the fitted constants (their definition),
        # evaluated here at 50 digits
        from cubicbrdf.coefficients import EXP2LIN_POLYNOMIAL

        _, s = mp_split(n)
        k1 = 1 + s * sum(mpmath.mpf(p) * s**j for j, p in enumerate(EXP2LIN_POLYNOMIAL))
        return x * mpmath.power(2, (n - 1) / mpmath.log(2) * k1 * (x - 1))
    if method == "phong_approx":
        return mpmath.exp((n + mpmath.mpf("0.775")) * (x - 1))  # Karis 2014, Unreal's PhongApprox
    q, _ = mp_split(n)
    a, b, c, d = mp_paper_cubic(n)
    A, B = mp_paper_tail(n)
    cubic = ((a * x + b) * x + c) * x + d
    tail = x / (A - B * x)
    if method == "cubic":
        return cubic
    if method == "tail":
        return tail
    if method == "combined":
        return cubic if x >= q else tail
    raise KeyError(method)


def np_paper_cubic(x, n):
    """The paper's a x^3 + b x^2 + c x with a, b as printed (Romanyuk et al. 2023), float64 (fine for small n)."""
    q = 0.5 ** (1.0 / n)
    den = 2 * q**2 * (q - 1) ** 2
    a = (n * q - n + 2 * q**2 - 2 * q + 1) / den
    b = -(n * q**2 - n + 4 * q**3 - 3 * q**2 + 1) / den
    c = 1 - a - b
    return ((a * x + b) * x + c) * x, (a, b, c)


def np_reference(model, x, n):
    """Each model's published formula, vectorised in float64 (for brute-force checks over many points);
    by name on purpose: a registered model without a formula here fails loudly, below."""
    x = np.asarray(x, dtype=np.float64)
    if model in NP_FORMULAS:
        return NP_FORMULAS[model](x, n)
    q = 0.5 ** (1.0 / n)
    if model == "exact":
        return x**n
    if model == "schlick":
        return x / (n - n * x + x)
    if model == "sg":
        return np.exp(-n * (1 - x))
    if model == "rational4":
        from cubicbrdf.coefficients import RATIONAL4_POLYNOMIALS

        s = 1 - q
        a, b, c = ((0.5 - s) * sum(p * s**j for j, p in enumerate(poly)) for poly in RATIONAL4_POLYNOMIALS)
        t = (1 - x) / s
        return x / (1 + a * t + b * t**2 + c * t**3) ** 4
    if model == "poly8":
        from cubicbrdf.coefficients import POLY8_POLYNOMIALS

        s = -np.expm1(-np.log(2) / n)
        a, b, c = ((0.5 - s) * sum(p * s**j for j, p in enumerate(poly)) for poly in POLY8_POLYNOMIALS)
        t = (1 - x) / s
        return x * np.maximum(0.0, 1 + a * t + b * t**2 + c * t**3) ** 8
    if model == "exp2poly":
        from cubicbrdf.coefficients import EXP2POLY_POLYNOMIALS, EXP2POLY_SPLIT

        s = -np.expm1(-np.log(2) / n)
        polys = EXP2POLY_POLYNOMIALS[0 if n >= EXP2POLY_SPLIT else 1]
        k = [sum(p * s**j for j, p in enumerate(poly)) for poly in polys]
        u = 1 - x
        return x * np.exp2(-(n - 1) / np.log(2) * sum(kj * u ** (j + 1) for j, kj in enumerate(k)))
    if model == "exp2lin":
        from cubicbrdf.coefficients import EXP2LIN_POLYNOMIAL

        s = -np.expm1(-np.log(2) / n)
        k1 = 1 + s * sum(p * s**j for j, p in enumerate(EXP2LIN_POLYNOMIAL))
        return x * np.exp2((n - 1) / np.log(2) * k1 * (x - 1))
    if model == "phong_approx":
        return np.exp((n + 0.775) * (x - 1))
    if model.startswith("power_k"):
        k = float(model[7:])
        y = math.sqrt(n / k) * np.arccos(x)
        return np.where(y < np.pi / 2, np.cos(np.minimum(y, np.pi / 2)) ** k, 0.0)
    tail = x / (2 * n * q - (2 * n - 2) * x)
    if model == "tail":
        return tail
    cubic = np_paper_cubic(x, n)[0]
    if model == "cubic":
        return cubic
    if model == "combined":
        return np.where(x >= q, cubic, tail)
    raise KeyError(f"no independent reference for model {model!r}: add its formula to NP_FORMULAS in tests/_reference.py")
