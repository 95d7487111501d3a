// cubicbrdf: exact Blinn-Phong / Phong lobe x^n (Phong 1975, Blinn 1977).
// x is N.H (Blinn) or R.V (Phong); clamped to [0, 1] here.
struct CubicbrdfExact {
    float n;        // specular exponent, >= 1
};

// ops: add=0 mul=1 fma=0 div=0 rcp=0 transcendental=2 compare=0 select=0 (+ clamp)
float cubicbrdf_exact(float x, CubicbrdfExact c) {
    x = clamp(x, 0.0, 1.0);
    return pow(x, c.n);   // = exp2(n * log2(x)): two transcendental calls
}
