// cubicbrdf: spherical-Gaussian lobe exp(-n (1 - x)) (Lagarde 2012),
// as exp2(k (x - 1)) with k = n / ln 2 precomputed on the host; x - 1 is exact
// in float32 near x = 1, whereas k x - k without an FMA loses log10(k) digits.
struct CubicbrdfSg {
    float k;        // n / ln(2)
};

// ops: add=1 mul=1 fma=0 div=0 rcp=0 transcendental=1 compare=0 select=0 (+ clamp)
float cubicbrdf_sg(float x, CubicbrdfSg c) {
    x = clamp(x, 0.0, 1.0);
    return exp2(c.k * (x - 1.0));
}
