// cubicbrdf: the rational tail of Romanyuk et al. (2023) for x < q,
// g(x) = x / (A - B x), doi:10.31649/1681-7893-2023-46-2-37-43.
// Stable form x / (alpha + beta (1 - x)), alpha = A - B > 0, beta = B >= 0.
struct CubicbrdfTail {
    float alpha;    // 2 - 2 n s
    float beta;     // 2 n - 2
};

// The stable denominator alpha + beta u, u = 1 - x; combined.glsl uses it too.
float cubicbrdf_tail_denominator(float u, float alpha, float beta) {
    return alpha + beta * u;
}

// ops: add=1 mul=0 fma=1 div=1 rcp=0 transcendental=0 compare=0 select=0 (+ clamp)
float cubicbrdf_tail(float x, CubicbrdfTail c) {
    x = clamp(x, 0.0, 1.0);
    return x / cubicbrdf_tail_denominator(1.0 - x, c.alpha, c.beta);
}

// The paper's form x / (A - B x): A, B ~ 2n, so A - B x cancels near x = 1.
struct CubicbrdfTailMonomial {
    float A;
    float B;
};

// The paper's denominator A - B x; combined.glsl uses it too.
float cubicbrdf_tail_monomial_denominator(float x, float A, float B) {
    return A - B * x;
}

// ops: add=0 mul=0 fma=1 div=1 rcp=0 transcendental=0 compare=0 select=0 (+ clamp)
float cubicbrdf_tail_monomial(float x, CubicbrdfTailMonomial m) {
    x = clamp(x, 0.0, 1.0);
    return x / cubicbrdf_tail_monomial_denominator(x, m.A, m.B);
}
