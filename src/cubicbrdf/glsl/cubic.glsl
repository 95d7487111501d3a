// cubicbrdf: the cubic of Romanyuk et al. (2023) for the glare's epicentre
// x >= q (x^n >= 1/2), doi:10.31649/1681-7893-2023-46-2-37-43.
// Stable form x (1 + t (h1 + t h2)) with t = (1 - x) / s, s = 1 - q:
// every term is O(1) on [q, 1], so float32 keeps ~1e-7 absolute accuracy.
struct CubicbrdfCubic {
    float inv_s;    // 1 / (1 - q)
    float h1;       // -(2a + b) s
    float h2;       // a s^2
};

// The bracket h(t) = 1 + t (h1 + t h2) of f = x h(t); combined.glsl uses it too.
float cubicbrdf_cubic_bracket(float t, float h1, float h2) {
    return 1.0 + t * (h1 + t * h2);
}

// ops: add=1 mul=2 fma=2 div=0 rcp=0 transcendental=0 compare=0 select=0 (+ clamp)
float cubicbrdf_cubic(float x, CubicbrdfCubic c) {
    x = clamp(x, 0.0, 1.0);
    float t = (1.0 - x) * c.inv_s;
    return x * cubicbrdf_cubic_bracket(t, c.h1, c.h2);
}

// The paper's monomial form a x^3 + b x^2 + c x (d = 0), kept to show its
// float32 cancellation: a, b, c grow like n^2 with alternating signs.
struct CubicbrdfCubicMonomial {
    float a;
    float b;
    float c;
};

// x (c + x (b + a x)) at a clamped x; combined.glsl uses it too.
float cubicbrdf_cubic_monomial_poly(float x, float a, float b, float c) {
    return x * (c + x * (b + x * a));
}

// ops: add=0 mul=1 fma=2 div=0 rcp=0 transcendental=0 compare=0 select=0 (+ clamp)
float cubicbrdf_cubic_monomial(float x, CubicbrdfCubicMonomial m) {
    x = clamp(x, 0.0, 1.0);
    return cubicbrdf_cubic_monomial_poly(x, m.a, m.b, m.c);
}
