// The gather of finish() (pose_job.cpp's gather_positions): a float ROI's solved
// displacements added in place to the welded positions of its slots. x holds 4 floats
// per ROI vertex (x, y, z, pad; 16-byte aligned), positions 3 per slot. The scalar form
// (_scalar) is the reference; the SSE2 form (_simd) does the same three adds per vertex;
// the plain name is the build's form. tests/portable/test_gather_kernel.cpp compares them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "simd.hpp"

namespace lrc::detail {

inline void add_displacements4_scalar(float* positions, const uint32_t* slot, const float* x,
                                      uint32_t count) {
  for (uint32_t k = 0; k < count; ++k)
    for (int i = 0; i < 3; ++i) positions[3 * size_t(slot[k]) + size_t(i)] += x[4 * size_t(k) + size_t(i)];
}

#if defined(LRC_SIMD_SSE2)
// 16 bytes a slot: the fourth lane (the next slot's x, or the padding float that the
// caller keeps after the last slot) gets -0.0 added, which leaves every float's bits
// as they were (+0 too).
inline void add_displacements4_simd(float* positions, const uint32_t* slot, const float* x, uint32_t count) {
  const __m128 lanes3 = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0)),
               minus_zero3 = _mm_setr_ps(0, 0, 0, -0.0f);
  for (uint32_t k = 0; k < count; ++k) {
    float* p = positions + 3 * size_t(slot[k]);
    const __m128 d = _mm_or_ps(_mm_and_ps(_mm_load_ps(x + 4 * size_t(k)), lanes3), minus_zero3);
    _mm_storeu_ps(p, _mm_add_ps(_mm_loadu_ps(p), d));
  }
}
#endif

// The build's form.
inline void add_displacements4(float* positions, const uint32_t* slot, const float* x, uint32_t count) {
#if defined(LRC_SIMD_SSE2)
  add_displacements4_simd(positions, slot, x, count);
#else
  add_displacements4_scalar(positions, slot, x, count);
#endif
}

}  // namespace lrc::detail
