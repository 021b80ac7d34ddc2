#pragma once
// The normals' kernels of a posed frame (pose_job.cpp's finish()): each dirty face's
// product added to its corners' sums, then the sums made unit. A sum is a row of 4
// floats (x, y, z, 0), 16-byte aligned. Each kernel has its scalar form (_scalar: the
// reference, what every target without SIMD runs) and its SSE2 form (_simd) side by
// side, the same operations in the same order lane by lane; the plain name is the
// build's form. tests/portable/test_normal_sums.cpp compares each pair bit for bit.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "simd.hpp"

namespace lrc::detail {

// A normal sum divided by its largest component (so |.|^2 is in [1, 3]), then made
// unit: the same at any mesh scale; zero for a degenerate (zero-area) neighbourhood.
inline void normalize_sum(float* s) {
  const float big = std::max(std::fabs(s[0]), std::max(std::fabs(s[1]), std::fabs(s[2])));
  if (!(big > 0) || !std::isfinite(big)) {
    s[0] = s[1] = s[2] = 0;
    return;
  }
  const float x = s[0] / big, y = s[1] / big, z = s[2] / big;
  const float inv = 1.0f / std::sqrt(x * x + y * y + z * z);
  s[0] = x * inv, s[1] = y * inv, s[2] = z * inv;
}

#if defined(LRC_SIMD_SSE2)
// normalize_sum() on a row (the fourth float 0): the three divisions by `big` as one
// vector division (the same quotients), the fourth lane stays 0.
inline void normalize_sum_simd(float* s) {
  const float big = std::max(std::fabs(s[0]), std::max(std::fabs(s[1]), std::fabs(s[2])));
  if (!(big > 0) || !std::isfinite(big)) {
    s[0] = s[1] = s[2] = 0;
    return;
  }
  const __m128 q = _mm_div_ps(_mm_load_ps(s), _mm_set1_ps(big));
  alignas(16) float t[4];
  _mm_store_ps(t, q);
  const float inv = 1.0f / std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  _mm_store_ps(s, _mm_mul_ps(q, _mm_set1_ps(inv)));
}
#endif

// normalize_sum() on the rows listed in `which` (distinct: DVTX is strictly increasing).
inline void normalize_sums4_scalar(float* normals, const uint32_t* which, uint32_t count) {
  for (uint32_t k = 0; k < count; ++k) normalize_sum(normals + 4 * size_t(which[k]));
}

#if defined(LRC_SIMD_SSE2)
// normalize_sums4_scalar() four rows at a time with one vertex per lane: lane by
// lane the same operations in the same order as normalize_sum(), so the same bits
// (std::max(a, b) is (a < b) ? b : a, which is _mm_max_ps(b, a) even for NaN; the
// sum of squares is (x x + y y) + z z; sqrtps and divps round as sqrtss and divss).
// One vertex per lane takes a quarter of the divisions and square roots, which
// bound the per-vertex loop.
inline void normalize_sums4_simd(float* normals, const uint32_t* which, uint32_t count) {
  uint32_t k = 0;
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 largest = _mm_set1_ps(std::numeric_limits<float>::max());
  const __m128 one = _mm_set1_ps(1.0f);
  for (; k + 4 <= count; k += 4) {
    float* n[4];
    for (int i = 0; i < 4; ++i) n[i] = normals + 4 * size_t(which[k + size_t(i)]);
    __m128 x = _mm_load_ps(n[0]), y = _mm_load_ps(n[1]), z = _mm_load_ps(n[2]), w = _mm_load_ps(n[3]);
    _MM_TRANSPOSE4_PS(x, y, z, w);  // x, y, z: one vertex per lane; w: the fourth components, 0
    const __m128 big =
        _mm_max_ps(_mm_max_ps(_mm_and_ps(z, abs_mask), _mm_and_ps(y, abs_mask)), _mm_and_ps(x, abs_mask));
    // !(big > 0) || !isfinite(big) gives 0 in normalize_sum4 (big is never negative).
    const __m128 ok = _mm_and_ps(_mm_cmpgt_ps(big, _mm_setzero_ps()), _mm_cmple_ps(big, largest));
    const __m128 qx = _mm_div_ps(x, big), qy = _mm_div_ps(y, big), qz = _mm_div_ps(z, big);
    const __m128 inv = _mm_div_ps(
        one, _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(qx, qx), _mm_mul_ps(qy, qy)), _mm_mul_ps(qz, qz))));
    x = _mm_and_ps(ok, _mm_mul_ps(qx, inv)), y = _mm_and_ps(ok, _mm_mul_ps(qy, inv)),
    z = _mm_and_ps(ok, _mm_mul_ps(qz, inv));
    w = _mm_setzero_ps();
    _MM_TRANSPOSE4_PS(x, y, z, w);
    _mm_store_ps(n[0], x), _mm_store_ps(n[1], y), _mm_store_ps(n[2], z), _mm_store_ps(n[3], w);
  }
  for (; k < count; ++k) normalize_sum_simd(normals + 4 * size_t(which[k]));
}
#endif

// The build's form.
inline void normalize_sums4(float* normals, const uint32_t* which, uint32_t count) {
#if defined(LRC_SIMD_SSE2)
  normalize_sums4_simd(normals, which, count);
#else
  normalize_sums4_scalar(normals, which, count);
#endif
}

// A face's normal product (twice its area times its normal), c = e1 x e2 with e1 =
// p1 - p0 and e2 = p2 - p0, added to the sums of its three corners (s0, s1, s2: rows;
// two may be the same row). Positions are 3 floats each; the SIMD form loads 4 from
// each corner (its fourth lane the next slot's x, or the caller's padding float): with
// finite positions that lane's product is exactly 0 (a b - a b), so the rows' fourth
// floats stay 0 as in the scalar form.
inline void add_face_product4_scalar(const float* p0, const float* p1, const float* p2, float* s0, float* s1,
                                     float* s2) {
  const float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  const float c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]};
  for (float* sum : {s0, s1, s2})
    for (int i = 0; i < 3; ++i) sum[i] += c[i];
}

#if defined(LRC_SIMD_SSE2)
// c = e1.yzx * e2.zxy - e1.zxy * e2.yzx, lane by lane the scalar form's operations.
inline void add_face_product4_simd(const float* p0, const float* p1, const float* p2, float* s0, float* s1,
                                   float* s2) {
  const __m128 q0 = _mm_loadu_ps(p0);
  const __m128 e1 = _mm_sub_ps(_mm_loadu_ps(p1), q0);
  const __m128 e2 = _mm_sub_ps(_mm_loadu_ps(p2), q0);
  const __m128 e1_yzx = _mm_shuffle_ps(e1, e1, _MM_SHUFFLE(3, 0, 2, 1)),
               e1_zxy = _mm_shuffle_ps(e1, e1, _MM_SHUFFLE(3, 1, 0, 2));
  const __m128 e2_yzx = _mm_shuffle_ps(e2, e2, _MM_SHUFFLE(3, 0, 2, 1)),
               e2_zxy = _mm_shuffle_ps(e2, e2, _MM_SHUFFLE(3, 1, 0, 2));
  const __m128 c = _mm_sub_ps(_mm_mul_ps(e1_yzx, e2_zxy), _mm_mul_ps(e1_zxy, e2_yzx));
  for (float* sum : {s0, s1, s2}) _mm_store_ps(sum, _mm_add_ps(_mm_load_ps(sum), c));
}
#endif

// The build's form.
inline void add_face_product4(const float* p0, const float* p1, const float* p2, float* s0, float* s1,
                              float* s2) {
#if defined(LRC_SIMD_SSE2)
  add_face_product4_simd(p0, p1, p2, s0, s1, s2);
#else
  add_face_product4_scalar(p0, p1, p2, s0, s1, s2);
#endif
}

}  // namespace lrc::detail
