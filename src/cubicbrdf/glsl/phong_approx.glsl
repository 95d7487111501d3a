// cubicbrdf: Unreal Engine's mobile lobe exp((n + 0.775)(x - 1)) (Karis 2014,
// PhongApprox), as exp2(k (x - 1)) with k = (n + 0.775) / ln 2 from the host.
// Unreal writes exp2(k x - k), one MAD; x - 1 is exact in float32 near x = 1,
// whereas k x - k without an FMA loses log10(k) digits.
struct CubicbrdfPhongApprox {
    float k;        // (n + 0.775) / ln(2)
};

// ops: add=1 mul=1 fma=0 div=0 rcp=0 transcendental=1 compare=0 select=0 (+ clamp)
float cubicbrdf_phong_approx(float x, CubicbrdfPhongApprox c) {
    x = clamp(x, 0.0, 1.0);
    return exp2(c.k * (x - 1.0));
}
