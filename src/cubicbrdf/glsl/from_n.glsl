// cubicbrdf: coefficients computed in the shader from the exponent n, for
// exponents that vary per pixel (gloss maps) and hosts that cannot
// precompute them (Disney's BRDF Explorer). Uniform exponents get float64
// coefficients from the host instead (cubicbrdf.glsl.shader_uniforms).
//
// No transcendental function: with u = 1/n in [0, 1] (n >= 1) every stable
// coefficient is an entire function of u, so short polynomials in u replace
// s = 1 - 0.5^(1/n) = -expm1(-ln2 / n) (which GLSL could only get from exp,
// losing log10(n) digits to 1 - exp(-z)) and the divisions by s and 2 q^2:
//     n s = 1/2 + (1 - u) K(u),   1/s = n / ln2 + P(u),
//     H1 = (1 - u) G1(u),          H2 = (1 - u) G2(u).
// Each fit's error is below 1.2e-7 absolute (P; 1/s >= 2) and 1.8e-8 for the
// others (cubicbrdf.coefficients.FROM_N_POLYNOMIALS, scripts/fit_from_n.py).
// The factor (1 - u) makes n = 1 give s = 1/2, H1 = H2 = 0 and alpha = 1
// exactly, so each lobe is exactly x there.
// "ops" lines count one call, callees included (common subexpressions once).

// K(u), with n s = 1/2 + (1 - u) K(u)
float cubicbrdf_from_n_gap(float u) {
    return ${k0} + u * (${k1} + u * (${k2} + u * (${k3} + u * ${k4})));
}

// 1/s = n / ln2 + P(u)
float cubicbrdf_from_n_inv_s(float n, float u) {
    return n * 1.4426950408889634 + (${i0} + u * (${i1} + u * (${i2} + u * ${i3})));
}

// ops: add=0 mul=0 fma=0 div=0 rcp=0 transcendental=0 compare=0 select=0
CubicbrdfExact cubicbrdf_exact_from_n(float n) {
    CubicbrdfExact c;
    c.n = n;
    return c;
}

// ops: add=1 mul=0 fma=0 div=0 rcp=0 transcendental=0 compare=0 select=0
CubicbrdfSchlick cubicbrdf_schlick_from_n(float n) {
    CubicbrdfSchlick c;
    c.nm1 = n - 1.0;
    return c;
}

// ops: add=0 mul=1 fma=0 div=0 rcp=0 transcendental=0 compare=0 select=0
CubicbrdfSg cubicbrdf_sg_from_n(float n) {
    CubicbrdfSg c;
    c.k = n * 1.4426950408889634;
    return c;
}

// ops: add=0 mul=0 fma=0 div=1 rcp=0 transcendental=1 compare=0 select=0
CubicbrdfPowerK cubicbrdf_power_k_from_n(float n, float k) {
    CubicbrdfPowerK c;
    c.scale = sqrt(n / k);
    c.k = k;
    return c;
}

// ops: add=1 mul=2 fma=16 div=0 rcp=1 transcendental=0 compare=0 select=0
CubicbrdfCubic cubicbrdf_cubic_from_n(float n) {
    float u = 1.0 / n;
    float w = 1.0 - u;
    CubicbrdfCubic c;
    c.inv_s = cubicbrdf_from_n_inv_s(n, u);
    c.h1 = w * (${g10} + u * (${g11} + u * (${g12} + u * (${g13} + u * (${g14} + u * (${g15} + u * ${g16}))))));
    c.h2 = w * (${g20} + u * (${g21} + u * (${g22} + u * (${g23} + u * (${g24} + u * (${g25} + u * ${g26}))))));
    return c;
}

// ops: add=1 mul=1 fma=6 div=0 rcp=1 transcendental=0 compare=0 select=0
CubicbrdfTail cubicbrdf_tail_from_n(float n) {
    float u = 1.0 / n;
    float w = 1.0 - u;
    CubicbrdfTail c;
    c.alpha = 1.0 - 2.0 * w * cubicbrdf_from_n_gap(u);  // 2 - 2 n s
    c.beta = 2.0 * n - 2.0;
    return c;
}

// ops: add=1 mul=3 fma=22 div=0 rcp=1 transcendental=0 compare=0 select=0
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

// ops: add=2 mul=4 fma=18 div=0 rcp=1 transcendental=0 compare=0 select=0
CubicbrdfRational4 cubicbrdf_rational4_from_n(float n) {
    // a, b, c = (1/2 - s) (p0 + p1 s + p2 s^2 + p3 s^3): RATIONAL4_POLYNOMIALS
    float u = 1.0 / n;
    float s = u * (0.5 + (1.0 - u) * cubicbrdf_from_n_gap(u));
    float lead = 0.5 - s;
    CubicbrdfRational4 c;
    c.inv_s = cubicbrdf_from_n_inv_s(n, u);
    c.a = lead * (${a0} + s * (${a1} + s * (${a2} + s * ${a3})));
    c.b = lead * (${b0} + s * (${b1} + s * (${b2} + s * ${b3})));
    c.c = lead * (${c0} + s * (${c1} + s * (${c2} + s * ${c3})));
    return c;
}

// ops: add=2 mul=4 fma=24 div=0 rcp=1 transcendental=0 compare=0 select=0
CubicbrdfPoly8 cubicbrdf_poly8_from_n(float n) {
    // a, b, c = (1/2 - s) (p0 + p1 s + ... + p5 s^5): POLY8_POLYNOMIALS
    float u = 1.0 / n;
    float s = u * (0.5 + (1.0 - u) * cubicbrdf_from_n_gap(u));
    float lead = 0.5 - s;
    CubicbrdfPoly8 c;
    c.inv_s = cubicbrdf_from_n_inv_s(n, u);
    c.a = lead * (${pa0} + s * (${pa1} + s * (${pa2} + s * (${pa3} + s * (${pa4} + s * ${pa5})))));
    c.b = lead * (${pb0} + s * (${pb1} + s * (${pb2} + s * (${pb3} + s * (${pb4} + s * ${pb5})))));
    c.c = lead * (${pc0} + s * (${pc1} + s * (${pc2} + s * (${pc3} + s * (${pc4} + s * ${pc5})))));
    return c;
}

// The paper's monomial forms: its formulas as written, in float32, with
// q = 0.5^(1/n) from exp2. They have no accuracy bound (a, b, c ~ n^2 with
// alternating signs, and 1 - a - b cancels): they show what a shader that
// computes the paper's coefficients per fragment gets, beside the stable forms.
// ops: add=6 mul=5 fma=5 div=2 rcp=1 transcendental=1 compare=0 select=0
CubicbrdfCubicMonomial cubicbrdf_cubic_monomial_from_n(float n) {
    float q = exp2(-1.0 / n);
    float q2 = q * q;
    float d = 2.0 * q2 * (q - 1.0) * (q - 1.0);
    CubicbrdfCubicMonomial m;
    m.a = (n * q - n + 2.0 * q2 - 2.0 * q + 1.0) / d;
    m.b = -(n * q2 - n + 4.0 * q2 * q - 3.0 * q2 + 1.0) / d;
    m.c = 1.0 - m.a - m.b;
    return m;
}

// ops: add=1 mul=2 fma=0 div=0 rcp=1 transcendental=1 compare=0 select=0
CubicbrdfTailMonomial cubicbrdf_tail_monomial_from_n(float n) {
    CubicbrdfTailMonomial m;
    m.A = 2.0 * n * exp2(-1.0 / n);
    m.B = 2.0 * n - 2.0;
    return m;
}

// ops: add=7 mul=7 fma=5 div=2 rcp=1 transcendental=1 compare=0 select=0
CubicbrdfCombinedMonomial cubicbrdf_combined_monomial_from_n(float n) {
    CubicbrdfCubicMonomial p = cubicbrdf_cubic_monomial_from_n(n);
    CubicbrdfTailMonomial g = cubicbrdf_tail_monomial_from_n(n);
    CubicbrdfCombinedMonomial m;
    m.q = exp2(-1.0 / n);
    m.a = p.a;
    m.b = p.b;
    m.c = p.c;
    m.A = g.A;
    m.B = g.B;
    return m;
}

// ops: add=7 mul=7 fma=27 div=0 rcp=1 transcendental=0 compare=1 select=0 (both sides of the branch)
CubicbrdfExp2poly cubicbrdf_exp2poly_from_n(float n) {
    // k_j = p0 + s (p1 + s (p2 + s p3)): EXP2POLY_POLYNOMIALS, the set chosen by n (EXP2POLY_SPLIT);
    // R(x) = m (k1 + k2 u + k3 u^2 + k4 u^3) in monomials of x, m = (n - 1) / ln 2 (n = 1: R = 0)
    float u = 1.0 / n;
    float s = u * (0.5 + (1.0 - u) * cubicbrdf_from_n_gap(u));
    float m = (n - 1.0) * 1.4426950408889634;
    float k1;
    float k2;
    float k3;
    float k4 = 0.0;
    if (n < ${esplit}) {
        k1 = ${es10} + s * (${es11} + s * (${es12} + s * ${es13}));
        k2 = ${es20} + s * (${es21} + s * (${es22} + s * ${es23}));
        k3 = ${es30} + s * (${es31} + s * (${es32} + s * ${es33}));
        k4 = ${es40} + s * (${es41} + s * (${es42} + s * ${es43}));
    } else {
        k1 = ${el10} + s * (${el11} + s * (${el12} + s * ${el13}));
        k2 = ${el20} + s * (${el21} + s * (${el22} + s * ${el23}));
        k3 = ${el30} + s * (${el31} + s * (${el32} + s * ${el33}));
    }
    CubicbrdfExp2poly c;
    c.c0 = m * (k1 + k2 + k3 + k4);
    c.c1 = -m * (k2 + 2.0 * k3 + 3.0 * k4);
    c.c2 = m * (k3 + 3.0 * k4);
    c.c3 = -m * k4;
    return c;
}

// ops: add=2 mul=3 fma=8 div=0 rcp=1 transcendental=0 compare=0 select=0
CubicbrdfExp2lin cubicbrdf_exp2lin_from_n(float n) {
    // c = (n - 1) k1 / ln 2, k1 = 1 + s (a0 + s (a1 + s a2)): EXP2LIN_POLYNOMIAL
    float u = 1.0 / n;
    float s = u * (0.5 + (1.0 - u) * cubicbrdf_from_n_gap(u));
    CubicbrdfExp2lin c;
    c.c = (n - 1.0) * 1.4426950408889634 * (1.0 + s * (${lin0} + s * (${lin1} + s * ${lin2})));
    return c;
}

// ops: add=1 mul=1 fma=0 div=0 rcp=0 transcendental=0 compare=0 select=0
CubicbrdfPhongApprox cubicbrdf_phong_approx_from_n(float n) {
    CubicbrdfPhongApprox c;
    c.k = (n + 0.775) * 1.4426950408889634;
    return c;
}
