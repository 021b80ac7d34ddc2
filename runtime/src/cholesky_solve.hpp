// Forward and back substitution with a baked Cholesky factor (L L^T = A), three
// right-hand sides interleaved (x, y, z of each vertex), in place. The factor is
// CSC with the diagonal first in each column and strictly increasing rows below
// it (checked by the loader). Both passes stream the factor once, column by
// column: the solve's cost is the bytes of the factor read twice.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define LRC_SOLVE_SSE 1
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

// Float variant on 4-lane rows (x, y, z, 0), 16-byte aligned: each factor entry is
// one broadcast multiply and one vector subtract, which halves the instruction count
// of the 3-lane scalar form and brings the solve to the factor's bytes-read bound
// (docs/benchmarks.md). Plain C++ where SSE2 is absent.
inline void cholesky_solve4(const uint32_t* col, const uint32_t* row, const float* val, uint32_t n, float* x) {
#if LRC_SOLVE_SSE
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t begin = col[c], end = col[c + 1];
    const __m128 y = _mm_mul_ps(_mm_load_ps(x + 4 * size_t(c)), _mm_set1_ps(1.0f / val[begin]));
    _mm_store_ps(x + 4 * size_t(c), y);
    for (uint32_t e = begin + 1; e < end; ++e) {
      float* xr = x + 4 * size_t(row[e]);
      _mm_store_ps(xr, _mm_sub_ps(_mm_load_ps(xr), _mm_mul_ps(_mm_set1_ps(val[e]), y)));
    }
  }
  for (uint32_t c = n; c-- > 0;) {
    const uint32_t begin = col[c], end = col[c + 1];
    __m128 a = _mm_load_ps(x + 4 * size_t(c)), b = _mm_setzero_ps();
    uint32_t e = begin + 1;
    for (; e + 1 < end; e += 2) {
      a = _mm_sub_ps(a, _mm_mul_ps(_mm_set1_ps(val[e]), _mm_load_ps(x + 4 * size_t(row[e]))));
      b = _mm_sub_ps(b, _mm_mul_ps(_mm_set1_ps(val[e + 1]), _mm_load_ps(x + 4 * size_t(row[e + 1]))));
    }
    if (e < end) a = _mm_sub_ps(a, _mm_mul_ps(_mm_set1_ps(val[e]), _mm_load_ps(x + 4 * size_t(row[e]))));
    _mm_store_ps(x + 4 * size_t(c), _mm_mul_ps(_mm_add_ps(a, b), _mm_set1_ps(1.0f / val[begin])));
  }
#else
  for (uint32_t c = 0; c < n; ++c) {
    const float inv = 1.0f / val[col[c]];
    for (int i = 0; i < 4; ++i) x[4 * size_t(c) + i] *= inv;
    for (uint32_t e = col[c] + 1; e < col[c + 1]; ++e)
      for (int i = 0; i < 4; ++i) x[4 * size_t(row[e]) + i] -= val[e] * x[4 * size_t(c) + i];
  }
  for (uint32_t c = n; c-- > 0;) {
    float s[4] = {x[4 * size_t(c)], x[4 * size_t(c) + 1], x[4 * size_t(c) + 2], x[4 * size_t(c) + 3]};
    for (uint32_t e = col[c] + 1; e < col[c + 1]; ++e)
      for (int i = 0; i < 4; ++i) s[i] -= val[e] * x[4 * size_t(row[e]) + i];
    const float inv = 1.0f / val[col[c]];
    for (int i = 0; i < 4; ++i) x[4 * size_t(c) + i] = s[i] * inv;
  }
#endif
}

}  // namespace lrc::detail
