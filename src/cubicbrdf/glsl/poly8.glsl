// cubicbrdf: poly8, the whole lobe with no division and no transcendental
// function (project issue 16): f = x max(0, P(t))^8, P = 1 + t (a + t (b + t c)),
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

// a, b, c = (1/2 - s) (p0 + p1 s + ... + p5 s^5): cubicbrdf.coefficients.POLY8_POLYNOMIALS;
// s from cubicbrdf_gap (from_n.glsl), the series where 1 - exp(-z) would cancel.
CubicbrdfPoly8 cubicbrdf_poly8_from_n(float n) {
    float z = 0.6931471805599453 / n;
    float series = z * (1.0 - z * (0.5 - z * (0.16666666666666666 - z * (0.041666666666666664
                 - z * (0.008333333333333333 - z * 0.001388888888888889)))));
    float s = z > 0.25 ? 1.0 - exp(-z) : series;
    float lead = 0.5 - s;
    CubicbrdfPoly8 c;
    c.inv_s = 1.0 / s;
    c.a = lead * (-0.17329299106966317 + s * (-0.018209384966023687 + s * (0.17505085694206862
        + s * (-1.2444930412392667 + s * (1.7308589362645659 + s * -1.3589732066256093)))));
    c.b = lead * (0.0075207532464161425 + s * (-0.08968738660649495 + s * (-0.2518252153765781
        + s * (1.552002815724966 + s * (-0.3676359598536096 + s * 1.1632734299682117)))));
    c.c = lead * (-0.00019613766396134967 + s * (0.004316484474140706 + s * (0.010873530126939446
        + s * (-0.4527641006808364 + s * (-0.8327779531473888 + s * -0.7733284248822068)))));
    return c;
}
