// cubicbrdf: power-k lobe cos^k(sqrt(n/k) * acos(x)), zero once the scaled
// angle reaches pi/2. The angle is atan(sqrt((1 - x)(1 + x)), x): accurate
// near x = 1, and GL implementations' atan is far more accurate than their
// asin / acos (llvmpipe: 3e-6 against 4e-4). cubicbrdf_power_k takes any k (a pow); the presets k = 2, 4, 8
// square instead.
struct CubicbrdfPowerK {
    float scale;    // sqrt(n / k)
    float k;        // power of the cosine, >= 1
};

float cubicbrdf_power_k_angle(float x, float scale) {
    x = clamp(x, 0.0, 1.0);
    return scale * atan(sqrt((1.0 - x) * (1.0 + x)), x);
}

// ops: add=2 mul=3 fma=0 div=0 rcp=0 transcendental=5 compare=2 select=1 (+ clamp)
float cubicbrdf_power_k(float x, CubicbrdfPowerK c) {
    float y = cubicbrdf_power_k_angle(x, c.scale);
    return y >= 1.5707963267948966 ? 0.0 : pow(max(cos(y), 0.0), c.k);
}

// ops: add=2 mul=3 fma=0 div=0 rcp=0 transcendental=3 compare=2 select=1 (+ clamp)
float cubicbrdf_power_k2(float x, CubicbrdfPowerK c) {
    float y = cubicbrdf_power_k_angle(x, c.scale);
    float h = max(cos(y), 0.0);
    return y >= 1.5707963267948966 ? 0.0 : h * h;
}

// ops: add=2 mul=4 fma=0 div=0 rcp=0 transcendental=3 compare=2 select=1 (+ clamp)
float cubicbrdf_power_k4(float x, CubicbrdfPowerK c) {
    float y = cubicbrdf_power_k_angle(x, c.scale);
    float h = max(cos(y), 0.0);
    h = h * h;
    return y >= 1.5707963267948966 ? 0.0 : h * h;
}

// ops: add=2 mul=5 fma=0 div=0 rcp=0 transcendental=3 compare=2 select=1 (+ clamp)
float cubicbrdf_power_k8(float x, CubicbrdfPowerK c) {
    float y = cubicbrdf_power_k_angle(x, c.scale);
    float h = max(cos(y), 0.0);
    h = h * h;
    h = h * h;
    return y >= 1.5707963267948966 ? 0.0 : h * h;
}
