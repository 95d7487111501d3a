// cubicbrdf: exp2poly, the whole lobe with one exp2 a light:
// f = x exp2(-t P(t)), t = (1 - x) / s, s = 1 - 0.5^(1/n), written as
// f = x exp2((x - 1) R(x)), R = c0 + x (c1 + x (c2 + x c3)), a cubic in x
// (P has three coefficients for n >= 2.5, four below: the host picks, c3 = 0 above).
// (x - 1) R is written as such: x - 1 is exact for x >= 1/2 (Sterbenz), so the
// exponent rounds once. mix(-R, 0, x) would be one FMA where the compiler fuses
// it (ACO does), but neither GLSL nor WGSL promises the fusion: SwiftShader
// computes x R - R unfused and loses ~6e-8 n near x = 1 (0.5 % at n = 1e5,
// measured in Chromium's WebGPU), where R ~ n / ln 2. R itself is well
// conditioned (its monomials sum to < 4 |R(1)|).
// Coefficients: cubicbrdf.coefficients.exp2poly_coefficients (scripts/fit_exp2poly.py).
struct CubicbrdfExp2poly {
    float c0;
    float c1;
    float c2;
    float c3;       // 0 where n >= 2.5
};

// ops: add=1 mul=2 fma=3 div=0 rcp=0 transcendental=1 compare=0 select=0 (+ clamp)
float cubicbrdf_exp2poly(float x, CubicbrdfExp2poly c) {
    x = clamp(x, 0.0, 1.0);
    float r = c.c0 + x * (c.c1 + x * (c.c2 + x * c.c3));
    return x * exp2((x - 1.0) * r);
}
