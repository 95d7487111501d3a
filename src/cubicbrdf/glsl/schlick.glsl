// cubicbrdf: Schlick's (1994) rational lobe x / (n - n x + x), written as
// x / (1 + (n - 1)(1 - x)): a sum of non-negative terms, no cancellation.
struct CubicbrdfSchlick {
    float nm1;      // n - 1
};

// ops: add=1 mul=0 fma=1 div=1 rcp=0 transcendental=0 compare=0 select=0 (+ clamp)
float cubicbrdf_schlick(float x, CubicbrdfSchlick c) {
    x = clamp(x, 0.0, 1.0);
    return x / (1.0 + c.nm1 * (1.0 - x));
}
