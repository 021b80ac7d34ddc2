// The runtime's one SIMD configuration: which vector unit the kernels compile for,
// and the 4-lane float type that the substitution (cholesky_solve.hpp) is written
// against. Every kernel header includes this file and tests LRC_SIMD_SSE2 or
// LRC_SIMD_NEON, never the compiler's own macros.
//   LRC_SIMD_SSE2  x86-64, and 32-bit x86 built with SSE2 (the frame kernels' SIMD
//                  forms and the substitution's SSE2 build; solve_avx.cpp compiles
//                  both again with -mavx, where __AVX__ is also defined);
//   LRC_SIMD_NEON  AArch64 (compilers define __ARM_NEON there unless built +nosimd)
//                  and 32-bit ARM built with -mfpu=neon: the substitution only;
//   neither        LRC_NO_SIMD (the CMake option of that name), or any other target
//                  (armhf's default -mfpu=vfpv3-d16, RISC-V, ...): the scalar forms.
// Each kernel's SIMD form does its scalar form's operations in the same order lane by
// lane (no FMA, nothing reassociated), so LRC_NO_SIMD changes no output bit on x86:
// tests/portable compares each pair, scripts/no-simd.sh compares whole poses.
#pragma once

#if !defined(LRC_NO_SIMD) && \
    (defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2))
#define LRC_SIMD_SSE2 1
#include <emmintrin.h>
#include <xmmintrin.h>
#if defined(__AVX__)
#include <immintrin.h>
#endif
#elif !defined(LRC_NO_SIMD) && (defined(__ARM_NEON) || defined(__ARM_NEON__) || defined(_M_ARM64))
#define LRC_SIMD_NEON 1
#include <arm_neon.h>
#endif
#if defined(LRC_NO_SIMD)
#undef LRC_SOLVE_AVX  // no AVX build either (solve_dispatch.hpp, solve_avx.cpp)
#endif

// The substitution's inline functions are compiled twice on x86-64: for the build's
// baseline (SSE2) and by solve_avx.cpp with -mavx, which names this namespace `avx`
// first. The inline namespace keeps the two copies apart (the linker never mixes an
// AVX body into the baseline path) while callers spell them lrc::detail::...
#ifndef LRC_SOLVE_ISA_NAMESPACE
#define LRC_SOLVE_ISA_NAMESPACE base
#endif

namespace lrc::detail {
inline namespace LRC_SOLVE_ISA_NAMESPACE {

// F4: four floats, and the operations the substitution needs (one broadcast multiply
// and one subtract per factor entry). The plain struct is the reference form every
// target without a vector unit runs; all three round alike.
#if defined(LRC_SIMD_SSE2)
using F4 = __m128;
inline F4 f4_load(const float* p) { return _mm_load_ps(p); }
inline void f4_store(float* p, F4 v) { _mm_store_ps(p, v); }
inline F4 f4_set1(float s) { return _mm_set1_ps(s); }
inline F4 f4_zero() { return _mm_setzero_ps(); }
inline F4 f4_add(F4 a, F4 b) { return _mm_add_ps(a, b); }
inline F4 f4_sub(F4 a, F4 b) { return _mm_sub_ps(a, b); }
inline F4 f4_mul(F4 a, F4 b) { return _mm_mul_ps(a, b); }
#elif defined(LRC_SIMD_NEON)
using F4 = float32x4_t;
inline F4 f4_load(const float* p) { return vld1q_f32(p); }
inline void f4_store(float* p, F4 v) { vst1q_f32(p, v); }
inline F4 f4_set1(float s) { return vdupq_n_f32(s); }
inline F4 f4_zero() { return vdupq_n_f32(0.0f); }
inline F4 f4_add(F4 a, F4 b) { return vaddq_f32(a, b); }
inline F4 f4_sub(F4 a, F4 b) { return vsubq_f32(a, b); }
inline F4 f4_mul(F4 a, F4 b) { return vmulq_f32(a, b); }
#else
struct F4 {
  float v[4];
};
inline F4 f4_load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
inline void f4_store(float* p, F4 a) { p[0] = a.v[0], p[1] = a.v[1], p[2] = a.v[2], p[3] = a.v[3]; }
inline F4 f4_set1(float s) { return {{s, s, s, s}}; }
inline F4 f4_zero() { return f4_set1(0.0f); }
inline F4 f4_add(F4 a, F4 b) {
  return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]}};
}
inline F4 f4_sub(F4 a, F4 b) {
  return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2], a.v[3] - b.v[3]}};
}
inline F4 f4_mul(F4 a, F4 b) {
  return {{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}};
}
#endif

}  // namespace LRC_SOLVE_ISA_NAMESPACE
}  // namespace lrc::detail
