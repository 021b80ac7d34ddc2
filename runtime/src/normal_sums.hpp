#pragma once
// Making the normal sums unit: the last step of the welded (and grouped) normals of
// a posed frame (pose_job.cpp). The SSE2 forms do the scalar form's operations in
// the same order lane by lane, so every target gets the same bits as normalize_sum();
// tests/portable/test_normal_sums.cpp checks that.
#include <algorithm>
#include <cmath>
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

// normalize_sum() on a welded normal (4 floats, 16-byte aligned, the fourth 0):
// the three divisions by `big` as one vector division (the same quotients), the
// fourth lane stays 0.
inline void normalize_sum4(float* s) {
#if defined(LRC_SIMD_SSE2)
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
#else
  normalize_sum(s);
#endif
}

// normalize_sum4() on the welded normals listed in `which` (distinct: DVTX is
// strictly increasing), four at a time in SSE2 with one vertex per lane: lane by
// lane the same operations in the same order as normalize_sum4(), so the same bits
// (std::max(a, b) is (a < b) ? b : a, which is _mm_max_ps(b, a) even for NaN; the
// sum of squares is (x x + y y) + z z; sqrtps and divps round as sqrtss and divss).
// One vertex per lane takes a quarter of the divisions and square roots, which
// bound the per-vertex loop (0.13 ms of a 43k-vertex frame before).
inline void normalize_sums4(float* normals, const uint32_t* which, uint32_t count) {
  uint32_t k = 0;
#if defined(LRC_SIMD_SSE2)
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
#endif
  for (; k < count; ++k) normalize_sum4(normals + 4 * size_t(which[k]));
}

}  // namespace lrc::detail
