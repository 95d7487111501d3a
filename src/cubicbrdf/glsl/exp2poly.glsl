// cubicbrdf: exp2poly, the whole lobe with one exp2 a light:
// f = x exp2(-t P(t)), t = (1 - x) / s, s = 1 - 0.5^(1/n), written in u = 1 - x as
// f = x exp2(y), y = -(n - 1) / ln 2 (k1 u + k2 u^2 + k3 u^3 [+ k4 u^4]).
// The side is chosen by n on the host (a uniform branch: a whole wave takes it):
// - n >= 2.5 (small = 0): y = u (c0 + u (c1 + u c2)), one subtraction, two FMAs
//   and one multiply; u = 1 - x is exact and every term has one sign (float32-safe);
// - n < 2.5 (small = 1): y = (x - 1) R(x), R = c0 + x (c1 + x (c2 + x c3)), written
//   x R - R so that a GPU compiler makes it one FMA (four FMAs in all); |R| < 10
//   there, so without contraction it is still within 6e-7.
// Coefficients: cubicbrdf.coefficients.exp2poly_coefficients (scripts/fit_exp2poly.py).
struct CubicbrdfExp2poly {
    float c0;
    float c1;
    float c2;
    float c3;       // 0 where n >= 2.5
    float small;    // 1 where n < 2.5, else 0
};

// The side n >= 2.5 is counted (with the branch's compare); n < 2.5 takes
// add=0 mul=1 fma=4 (x R - R contracted; add=1 mul=2 fma=3 without).
// ops: add=1 mul=2 fma=2 div=0 rcp=0 transcendental=1 compare=1 select=0 (+ clamp)
float cubicbrdf_exp2poly(float x, CubicbrdfExp2poly c) {
    x = clamp(x, 0.0, 1.0);
    float y;
    if (c.small > 0.5) {
        float r = c.c0 + x * (c.c1 + x * (c.c2 + x * c.c3));
        y = x * r - r;
    } else {
        float u = 1.0 - x;
        y = u * (c.c0 + u * (c.c1 + u * c.c2));
    }
    return x * exp2(y);
}
