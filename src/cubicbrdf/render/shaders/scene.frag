#version 330 core
// cubicbrdf scene renderer: the paper's illumination model, per pixel,
//   I = I_a k_a C_d + sum_l I_l (k_d C_d max(N.L, 0) + k_s C_s f(x)),
// x = N.H (Blinn) or R.V (Phong), f the lobe from cubicbrdf's GLSL library
// (pasted below: one source of truth); f = 0 where N.L <= 0 or N.V <= 0.
// Output: linear RGB, alpha = 1 (coverage after the MSAA resolve).
// The template fields (defines, lobe library, struct, function) are filled in
// by render/gl.py with string.Template.
$defines
$library

#define MAX_LIGHTS $max_lights

uniform $struct u_lobe;
uniform vec3 u_eye;
uniform vec3 u_ambient;                 // I_a
uniform int u_light_count;
uniform vec4 u_light_vec[MAX_LIGHTS];   // w = 1: position of a point light; w = 0: direction to the light
uniform vec4 u_light_rgb[MAX_LIGHTS];   // I_l per channel (w unused)
uniform float u_k_a;
uniform float u_k_d;
uniform float u_k_s;
uniform vec3 u_diffuse;                 // C_d
uniform vec3 u_specular;                // C_s
uniform float u_phong;                  // 0: Blinn N.H, 1: Phong R.V
#ifdef CUBICBRDF_SPHERE
uniform vec4 u_sphere;                  // centre, radius of the analytic sphere this proxy mesh encloses
uniform mat4 u_view_proj;
#endif

in vec3 v_world;
in vec3 v_normal;
out vec4 frag_colour;

void main() {
    vec3 P = v_world;
    vec3 N;
#ifdef CUBICBRDF_SPHERE
    // ray-cast the true sphere along the view ray through this pixel's centre
    // (the interpolated proxy position lies on it); the proxy sticks out a
    // little, so a ray that just misses takes the silhouette point
    vec3 d = normalize(v_world - u_eye);
    vec3 oc = u_eye - u_sphere.xyz;
    float b = dot(oc, d);
    float c = dot(oc, oc) - u_sphere.w * u_sphere.w;
    float t = -b - sqrt(max(b * b - c, 0.0));
    P = u_eye + t * d;
    N = normalize(P - u_sphere.xyz);
    vec4 clip = u_view_proj * vec4(P, 1.0);
    gl_FragDepth = clamp(0.5 * clip.z / clip.w + 0.5, 0.0, 1.0);
#else
    N = normalize(v_normal);
    N = gl_FrontFacing ? N : -N;   // seen from inside: shade the inner side
#endif
    vec3 V = normalize(u_eye - P);
    float NV = dot(N, V);
    // per-fragment copies: llvmpipe re-fetches uniforms inside the light loop otherwise
    $struct lobe = $load(u_lobe);
    vec3 kd_cd = u_k_d * u_diffuse;
    vec3 ks_cs = u_k_s * u_specular;
    float phong = u_phong;
    vec3 colour = u_ambient * u_k_a * u_diffuse;
    for (int i = 0; i < u_light_count; ++i) {
        vec4 lv = u_light_vec[i];
        vec3 L = normalize(lv.w > 0.5 ? lv.xyz - P : lv.xyz);
        float NL = dot(N, L);
        vec3 s = L + V;
        float len = length(s);
        vec3 H = len > 0.0 ? s / len : vec3(0.0);   // L = -V: no half vector, no highlight
        vec3 R = 2.0 * NL * N - L;
        float x = mix(dot(N, H), dot(R, V), phong);
        float f = (NL > 0.0 && NV > 0.0) ? $function(x, lobe) : 0.0;
        colour += u_light_rgb[i].rgb * (kd_cd * max(NL, 0.0) + ks_cs * f);
    }
    frag_colour = vec4(colour, 1.0);
}
