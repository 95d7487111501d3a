// cubicbrdf: the combined lobe gg of Romanyuk et al. (2023): the cubic where
// x >= q (t <= 1), the rational tail below; C1 at q.
// doi:10.31649/1681-7893-2023-46-2-37-43. Both pieces share u = 1 - x and
// the factor x; branch-free: one select between the cubic's bracket and the
// tail's reciprocal. The pieces' formulas are cubic.glsl's and tail.glsl's
// (the library includes both files with this one).
struct CubicbrdfCombined {
    float inv_s;    // 1 / (1 - q)
    float h1;       // stable cubic, coefficient of t
    float h2;       // stable cubic, coefficient of t^2
    float alpha;    // stable tail, 2 - 2 n s
    float beta;     // stable tail, 2 n - 2
};

// ops: add=1 mul=2 fma=3 div=0 rcp=1 transcendental=0 compare=1 select=1 (+ clamp)
float cubicbrdf_combined(float x, CubicbrdfCombined c) {
    x = clamp(x, 0.0, 1.0);
    float u = 1.0 - x;
    float t = u * c.inv_s;
    float epicentre = cubicbrdf_cubic_bracket(t, c.h1, c.h2);
    float attenuation = 1.0 / cubicbrdf_tail_denominator(u, c.alpha, c.beta);
    return x * (t <= 1.0 ? epicentre : attenuation);
}

// The paper's formulas as written (monomial cubic, x / (A - B x) tail).
struct CubicbrdfCombinedMonomial {
    float q;
    float a;
    float b;
    float c;
    float A;
    float B;
};

// ops: add=0 mul=1 fma=3 div=1 rcp=0 transcendental=0 compare=1 select=1 (+ clamp)
float cubicbrdf_combined_monomial(float x, CubicbrdfCombinedMonomial m) {
    x = clamp(x, 0.0, 1.0);
    return x >= m.q ? cubicbrdf_cubic_monomial_poly(x, m.a, m.b, m.c)
                    : x / cubicbrdf_tail_monomial_denominator(x, m.A, m.B);
}
