// cubicbrdf: coefficients computed in the shader from the exponent n, for
// hosts that cannot precompute them (Disney's BRDF Explorer). Everywhere
// else coefficients come from cubicbrdf.glsl.shader_uniforms (float64).
// Same closed forms as cubicbrdf.coefficients, in float32.

// s = 1 - 0.5^(1/n) = -expm1(-ln2 / n). GLSL has no expm1: 1 - exp(-z)
// would lose log10(n) digits for large n, so small z uses the series.
float cubicbrdf_gap(float n) {
    float z = 0.6931471805599453 / n;
    float series = z * (1.0 - z * (0.5 - z * (0.16666666666666666 - z * (0.041666666666666664
                 - z * (0.008333333333333333 - z * 0.001388888888888889)))));
    return z > 0.25 ? 1.0 - exp(-z) : series;
}

CubicbrdfExact cubicbrdf_exact_from_n(float n) {
    CubicbrdfExact c;
    c.n = n;
    return c;
}

CubicbrdfSchlick cubicbrdf_schlick_from_n(float n) {
    CubicbrdfSchlick c;
    c.nm1 = n - 1.0;
    return c;
}

CubicbrdfSg cubicbrdf_sg_from_n(float n) {
    CubicbrdfSg c;
    c.k = n * 1.4426950408889634;
    return c;
}

CubicbrdfPowerK cubicbrdf_power_k_from_n(float n, float k) {
    CubicbrdfPowerK c;
    c.scale = sqrt(n / k);
    c.k = k;
    return c;
}

CubicbrdfCubic cubicbrdf_cubic_from_n(float n) {
    float s = cubicbrdf_gap(n);
    float q = 1.0 - s;
    float ns = n * s;
    float den = 2.0 * q * q;
    CubicbrdfCubic c;
    c.inv_s = 1.0 / s;
    c.h1 = (-2.0 + ns + 5.0 * s - 4.0 * s * s) / den;
    c.h2 = (1.0 - ns - 2.0 * s + 2.0 * s * s) / den;
    return c;
}

CubicbrdfTail cubicbrdf_tail_from_n(float n) {
    CubicbrdfTail c;
    c.alpha = 2.0 - 2.0 * n * cubicbrdf_gap(n);
    c.beta = 2.0 * n - 2.0;
    return c;
}

CubicbrdfCombined cubicbrdf_combined_from_n(float n) {
    CubicbrdfCubic p = cubicbrdf_cubic_from_n(n);
    CubicbrdfTail g = cubicbrdf_tail_from_n(n);
    CubicbrdfCombined c;
    c.inv_s = p.inv_s;
    c.h1 = p.h1;
    c.h2 = p.h2;
    c.alpha = g.alpha;
    c.beta = g.beta;
    return c;
}

CubicbrdfRational4 cubicbrdf_rational4_from_n(float n) {
    // a, b, c = (1/2 - s) (p0 + p1 s + p2 s^2 + p3 s^3): RATIONAL4_POLYNOMIALS
    float s = cubicbrdf_gap(n);
    float lead = 0.5 - s;
    CubicbrdfRational4 c;
    c.inv_s = 1.0 / s;
    c.a = lead * (${a0} + s * (${a1} + s * (${a2} + s * ${a3})));
    c.b = lead * (${b0} + s * (${b1} + s * (${b2} + s * ${b3})));
    c.c = lead * (${c0} + s * (${c1} + s * (${c2} + s * ${c3})));
    return c;
}

CubicbrdfPoly8 cubicbrdf_poly8_from_n(float n) {
    // a, b, c = (1/2 - s) (p0 + p1 s + ... + p5 s^5): POLY8_POLYNOMIALS
    float s = cubicbrdf_gap(n);
    float lead = 0.5 - s;
    CubicbrdfPoly8 c;
    c.inv_s = 1.0 / s;
    c.a = lead * (${pa0} + s * (${pa1} + s * (${pa2} + s * (${pa3} + s * (${pa4} + s * ${pa5})))));
    c.b = lead * (${pb0} + s * (${pb1} + s * (${pb2} + s * (${pb3} + s * (${pb4} + s * ${pb5})))));
    c.c = lead * (${pc0} + s * (${pc1} + s * (${pc2} + s * (${pc3} + s * (${pc4} + s * ${pc5})))));
    return c;
}
