/* cubicbrdf GPU ISA harness: what clang's CUDA front end needs without the CUDA SDK's headers
 * (-nocudainc), and the device maths functions as the approximate PTX instructions that nvcc's
 * -use_fast_math and a GLSL compiler use: exp2 -> ex2.approx, log2 -> lg2.approx, pow -> ex2(y lg2 x),
 * sqrt/rsqrt/sin/cos -> their .approx forms (one MUFU operation each). Functions with no such form
 * (atan2f, acosf, asinf, atanf) are libdevice's when it is linked (CUBICBRDF_LIBDEVICE), and left as
 * external calls otherwise (counted, never costed). */
#define __CUDACC__ 1
#define __host__ __attribute__((host))
#define __device__ __attribute__((device))
#define __global__ __attribute__((global))
#define __constant__ __attribute__((constant))
#define __forceinline__ __inline__ __attribute__((always_inline))
#include <__clang_cuda_builtin_vars.h>
#if defined(__CUDA_ARCH__)
#define CUBICBRDF_FAST(f) static __device__ __forceinline__ float f
CUBICBRDF_FAST(exp2f)(float x) { return __nvvm_ex2_approx_ftz_f(x); }
CUBICBRDF_FAST(log2f)(float x) { return __nvvm_lg2_approx_ftz_f(x); }
CUBICBRDF_FAST(__powf)(float x, float y) { return exp2f(y * log2f(x)); }
CUBICBRDF_FAST(powf)(float x, float y) { return __powf(x, y); }
CUBICBRDF_FAST(expf)(float x) { return exp2f(x * 1.4426950408889634f); }
CUBICBRDF_FAST(logf)(float x) { return log2f(x) * 0.6931471805599453f; }
CUBICBRDF_FAST(sqrtf)(float x) { return __nvvm_sqrt_approx_ftz_f(x); }
CUBICBRDF_FAST(rsqrtf)(float x) { return __nvvm_rsqrt_approx_ftz_f(x); }
CUBICBRDF_FAST(sinf)(float x) { return __nvvm_sin_approx_ftz_f(x); }
CUBICBRDF_FAST(cosf)(float x) { return __nvvm_cos_approx_ftz_f(x); }
CUBICBRDF_FAST(fmaxf)(float x, float y) { return __builtin_fmaxf(x, y); }
CUBICBRDF_FAST(fminf)(float x, float y) { return __builtin_fminf(x, y); }
CUBICBRDF_FAST(fabsf)(float x) { return __builtin_fabsf(x); }
CUBICBRDF_FAST(floorf)(float x) { return __builtin_floorf(x); }
#if defined(CUBICBRDF_LIBDEVICE)
#include <__clang_cuda_libdevice_declares.h>
CUBICBRDF_FAST(atan2f)(float y, float x) { return __nv_atan2f(y, x); }
CUBICBRDF_FAST(atanf)(float x) { return __nv_atanf(x); }
CUBICBRDF_FAST(acosf)(float x) { return __nv_acosf(x); }
CUBICBRDF_FAST(asinf)(float x) { return __nv_asinf(x); }
#else
extern "C" __device__ float atan2f(float, float);
extern "C" __device__ float atanf(float);
extern "C" __device__ float acosf(float);
extern "C" __device__ float asinf(float);
#endif
#endif
