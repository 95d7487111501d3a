// cubicbrdf: exp2lin, x times a spherical Gaussian: f = x exp2(c (x - 1)),
// c = (n - 1) k1(s) / ln 2 (cubicbrdf.coefficients.exp2lin_coefficients,
// scripts/fit_exp2lin.py). Accurate to 1/255 (whole lobe) and 0.2 %
// (epicentre) for n >= 42.8 only.
// The exponent is written x c - c: one MAD, so that with exp2 the lobe takes
// two issue slots a light (pow takes three: log2, a multiply, exp2), and the
// multiply by x joins the caller's accumulation. Fused (ACO, NVIDIA), it rounds
// once, as c (x - 1) does with x - 1 exact; neither GLSL nor WGSL promises the
// fusion, and unfused (SwiftShader) x c rounds first: relative error about
// n * 6e-8 near x = 1 (0.06 % at n = 1e4).
struct CubicbrdfExp2lin {
    float c;        // (n - 1) k1(s) / ln 2
};

// ops: add=0 mul=1 fma=1 div=0 rcp=0 transcendental=1 compare=0 select=0 (+ clamp)
float cubicbrdf_exp2lin(float x, CubicbrdfExp2lin c) {
    x = clamp(x, 0.0, 1.0);
    return x * exp2(x * c.c - c.c);
}
