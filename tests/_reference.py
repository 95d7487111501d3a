"""Independent references for the tests: the paper's formulas at 50 digits (mpmath)."""

from __future__ import annotations

import mpmath

mpmath.mp.dps = 50


def mp_split(n):
    """q and s = 1 - q at 50 digits, independently of the code under test."""
    n = mpmath.mpf(n)
    q = mpmath.power(mpmath.mpf("0.5"), 1 / n)
    return q, 1 - q


def mp_paper_cubic(n):
    """The paper's a, b, c, d (PAPER.md), evaluated at 50 digits."""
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
