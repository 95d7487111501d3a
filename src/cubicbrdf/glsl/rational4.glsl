// cubicbrdf: rational4, one rational function for the whole lobe (beyond
// Romanyuk et al. 2023): f = x / P(t)^4, P = 1 + t (a + t (b + t c)),
// t = (1 - x) / s. No pieces, no select; every term positive (float32-safe).
// Coefficients: cubicbrdf.coefficients.rational4_coefficients (docs/beyond.md).
struct CubicbrdfRational4 {
    float inv_s;    // 1 / (1 - 0.5^(1/n))
    float a;
    float b;
    float c;
};

// ops: add=1 mul=3 fma=3 div=1 rcp=0 transcendental=0 compare=0 select=0 (+ clamp)
float cubicbrdf_rational4(float x, CubicbrdfRational4 c) {
    x = clamp(x, 0.0, 1.0);
    float t = (1.0 - x) * c.inv_s;
    float p = 1.0 + t * (c.a + t * (c.b + t * c.c));
    p = p * p;
    return x / (p * p);
}
