// Forward and back substitution with a baked Cholesky factor (L L^T = A), three
// right-hand sides interleaved (x, y, z of each vertex), in place. The factor is
// CSC with the diagonal first in each column and strictly increasing rows below
// it (checked by the loader). Both passes stream the factor once, column by
// column: the solve's cost is the bytes of the factor read twice.
#pragma once

#include <cstddef>
#include <cstdint>

// The float kernel's vector unit: SSE2 on x86-64 (and x86 built with SSE2); NEON on
// AArch64 (compilers define __ARM_NEON there unless built +nosimd) and on 32-bit ARM
// built with -mfpu=neon; plain C++ elsewhere (armhf's default -mfpu=vfpv3-d16,
// RISC-V, ...). All three run the same operations in the same order through the
// f4_* helpers below (one broadcast multiply, then one subtract, per factor entry;
// two accumulators in the back substitution), so they round alike: the scalar and
// the 32-bit NEON kernels reproduce x86's bits. AArch64 compilers contract the
// multiply and subtract into one fused fmls under their default -ffp-contract (and
// the rest of the job's arithmetic likewise), which moves the last bit of some
// results (docs/runtime.md, "Targets").
#if defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2)
#include <emmintrin.h>
#define LRC_SOLVE_SSE 1
#elif defined(__ARM_NEON) || defined(__ARM_NEON__) || defined(_M_ARM64)
#include <arm_neon.h>
#define LRC_SOLVE_NEON 1
#endif

namespace lrc::detail {

template <class T>
void cholesky_solve3(const uint32_t* col, const uint32_t* row, const T* val, uint32_t n, T* x) {
  // L y = b: column-oriented, each solved entry is scattered into the rows below.
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t begin = col[c], end = col[c + 1];
    const T inv = T(1) / val[begin];
    const T y0 = x[3 * size_t(c)] * inv, y1 = x[3 * size_t(c) + 1] * inv, y2 = x[3 * size_t(c) + 2] * inv;
    x[3 * size_t(c)] = y0, x[3 * size_t(c) + 1] = y1, x[3 * size_t(c) + 2] = y2;
    for (uint32_t e = begin + 1; e < end; ++e) {
      T* xr = x + 3 * size_t(row[e]);
      const T l = val[e];
      xr[0] -= l * y0, xr[1] -= l * y1, xr[2] -= l * y2;
    }
  }
  // L^T z = y: column c of L is row c of L^T, a gather of the entries already solved.
  // Two accumulator sets halve the multiply-add latency chain.
  for (uint32_t c = n; c-- > 0;) {
    const uint32_t begin = col[c], end = col[c + 1];
    T a0 = x[3 * size_t(c)], a1 = x[3 * size_t(c) + 1], a2 = x[3 * size_t(c) + 2], b0 = 0, b1 = 0, b2 = 0;
    uint32_t e = begin + 1;
    for (; e + 1 < end; e += 2) {
      const T* xr = x + 3 * size_t(row[e]);
      const T* xs = x + 3 * size_t(row[e + 1]);
      const T l = val[e], m = val[e + 1];
      a0 -= l * xr[0], a1 -= l * xr[1], a2 -= l * xr[2];
      b0 -= m * xs[0], b1 -= m * xs[1], b2 -= m * xs[2];
    }
    if (e < end) {
      const T* xr = x + 3 * size_t(row[e]);
      const T l = val[e];
      a0 -= l * xr[0], a1 -= l * xr[1], a2 -= l * xr[2];
    }
    const T inv = T(1) / val[begin];
    x[3 * size_t(c)] = (a0 + b0) * inv, x[3 * size_t(c) + 1] = (a1 + b1) * inv, x[3 * size_t(c) + 2] = (a2 + b2) * inv;
  }
}

// The kernel's name ("sse2", "neon" or "scalar"), for tests and build checks that
// the intended path was compiled.
#if defined(LRC_SOLVE_SSE)
inline constexpr const char kSolveSimd[] = "sse2";
using F4 = __m128;
inline F4 f4_load(const float* p) { return _mm_load_ps(p); }
inline void f4_store(float* p, F4 v) { _mm_store_ps(p, v); }
inline F4 f4_set1(float s) { return _mm_set1_ps(s); }
inline F4 f4_zero() { return _mm_setzero_ps(); }
inline F4 f4_add(F4 a, F4 b) { return _mm_add_ps(a, b); }
inline F4 f4_sub(F4 a, F4 b) { return _mm_sub_ps(a, b); }
inline F4 f4_mul(F4 a, F4 b) { return _mm_mul_ps(a, b); }
#elif defined(LRC_SOLVE_NEON)
inline constexpr const char kSolveSimd[] = "neon";
using F4 = float32x4_t;
inline F4 f4_load(const float* p) { return vld1q_f32(p); }
inline void f4_store(float* p, F4 v) { vst1q_f32(p, v); }
inline F4 f4_set1(float s) { return vdupq_n_f32(s); }
inline F4 f4_zero() { return vdupq_n_f32(0.0f); }
inline F4 f4_add(F4 a, F4 b) { return vaddq_f32(a, b); }
inline F4 f4_sub(F4 a, F4 b) { return vsubq_f32(a, b); }
inline F4 f4_mul(F4 a, F4 b) { return vmulq_f32(a, b); }
#else
inline constexpr const char kSolveSimd[] = "scalar";
struct F4 {
  float v[4];
};
inline F4 f4_load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
inline void f4_store(float* p, F4 a) { p[0] = a.v[0], p[1] = a.v[1], p[2] = a.v[2], p[3] = a.v[3]; }
inline F4 f4_set1(float s) { return {{s, s, s, s}}; }
inline F4 f4_zero() { return f4_set1(0.0f); }
inline F4 f4_add(F4 a, F4 b) { return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]}}; }
inline F4 f4_sub(F4 a, F4 b) { return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2], a.v[3] - b.v[3]}}; }
inline F4 f4_mul(F4 a, F4 b) { return {{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}}; }
#endif

// Float variant on 4-lane rows (x, y, z, 0), 16-byte aligned: each factor entry is
// one broadcast multiply and one vector subtract, which halves the instruction count
// of the 3-lane scalar form and brings the solve to the factor's bytes-read bound
// (docs/benchmarks.md). One body for the SSE2, NEON and scalar helpers above.
inline void cholesky_solve4(const uint32_t* col, const uint32_t* row, const float* val, uint32_t n, float* x) {
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t begin = col[c], end = col[c + 1];
    const F4 y = f4_mul(f4_load(x + 4 * size_t(c)), f4_set1(1.0f / val[begin]));
    f4_store(x + 4 * size_t(c), y);
    for (uint32_t e = begin + 1; e < end; ++e) {
      float* xr = x + 4 * size_t(row[e]);
      f4_store(xr, f4_sub(f4_load(xr), f4_mul(f4_set1(val[e]), y)));
    }
  }
  for (uint32_t c = n; c-- > 0;) {
    const uint32_t begin = col[c], end = col[c + 1];
    F4 a = f4_load(x + 4 * size_t(c)), b = f4_zero();
    uint32_t e = begin + 1;
    for (; e + 1 < end; e += 2) {
      a = f4_sub(a, f4_mul(f4_set1(val[e]), f4_load(x + 4 * size_t(row[e]))));
      b = f4_sub(b, f4_mul(f4_set1(val[e + 1]), f4_load(x + 4 * size_t(row[e + 1]))));
    }
    if (e < end) a = f4_sub(a, f4_mul(f4_set1(val[e]), f4_load(x + 4 * size_t(row[e]))));
    f4_store(x + 4 * size_t(c), f4_mul(f4_add(a, b), f4_set1(1.0f / val[begin])));
  }
}

}  // namespace lrc::detail
