// cubicbrdf: poly8, the whole lobe with no division and no transcendental
// function: f = x max(0, P(t))^8, P = 1 + t (a + t (b + t c)),
// t = (1 - x) / s. P is strictly decreasing in t (a < 0, c < 0, b^2 < 3ac), so
// the lobe is exactly 0 past P's one root and never rises again.
// Coefficients: cubicbrdf.coefficients.poly8_coefficients (scripts/fit_poly8.py).
struct CubicbrdfPoly8 {
    float inv_s;    // 1 / (1 - 0.5^(1/n))
    float a;
    float b;
    float c;
};

// ops: add=1 mul=5 fma=3 div=0 rcp=0 transcendental=0 compare=1 select=0 (+ clamp)
float cubicbrdf_poly8(float x, CubicbrdfPoly8 c) {
    x = clamp(x, 0.0, 1.0);
    float t = (1.0 - x) * c.inv_s;
    float p = max(1.0 + t * (c.a + t * (c.b + t * c.c)), 0.0);
    p = p * p;
    p = p * p;
    p = p * p;
    return x * p;
}

// The cosine below which cubicbrdf_poly8 is exactly 0, for a light loop's
// early-out (once per fragment; not part of the lobe's cost). Bisection on P
// over t in [0, min(64, 1/s)] keeps P(hi) <= 0, so the cut never hides a
// non-zero value; 16 steps put it within 64 / 2^16 of P's root in t. Where P
// has no root below t = 64 (n < 8.6 reaches x = 0 first) it returns 0: no skip.
float cubicbrdf_poly8_support(CubicbrdfPoly8 c) {
    float lo = 0.0;
    float hi = min(64.0, c.inv_s);
    if (1.0 + hi * (c.a + hi * (c.b + hi * c.c)) > 0.0)
        return 0.0;
    for (int i = 0; i < 16; ++i) {
        float mid = 0.5 * (lo + hi);
        float p = 1.0 + mid * (c.a + mid * (c.b + mid * c.c));
        hi = p <= 0.0 ? mid : hi;
        lo = p <= 0.0 ? lo : mid;
    }
    return max(1.0 - hi / c.inv_s, 0.0);
}
