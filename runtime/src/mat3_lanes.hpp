// Four float 3x3 matrices at once, one per SSE2 lane, for the general blend
// (blend_kernel.hpp: several handles, or rotation mode: every skinned character's
// frame) and the refinement's start (polar_rotations below). Lanes4 is four
// floats that the Mat3 templates (mat3.hpp) take as their scalar, so mul() and
// cofactor() run their scalar form's operations lane by lane in the same order.
// polar_rotation_lanes() is polar_rotation<float> with a lane mask wherever the scalar
// form branches: a lane that has failed, or has taken its last step, is frozen while
// the others go on. Each lane therefore gets the bits the scalar code gives its
// vertex (IEEE adds, multiplies, divides and square roots are correctly rounded in
// both forms, and nothing here may be fused or reassociated):
// tests/portable/test_mat3_lanes.cpp checks it.
#pragma once

#include <cstdint>

#include "mat3.hpp"
#include "simd.hpp"

#if defined(LRC_SIMD_SSE2)

namespace lrc::detail {

struct Lanes4 {
  __m128 v;
  Lanes4() = default;
  Lanes4(float s) : v(_mm_set1_ps(s)) {}  // implicit, for Mat3's literals (identity())
  explicit Lanes4(__m128 x) : v(x) {}
};
inline Lanes4 operator+(Lanes4 a, Lanes4 b) { return Lanes4(_mm_add_ps(a.v, b.v)); }
inline Lanes4 operator-(Lanes4 a, Lanes4 b) { return Lanes4(_mm_sub_ps(a.v, b.v)); }
inline Lanes4 operator*(Lanes4 a, Lanes4 b) { return Lanes4(_mm_mul_ps(a.v, b.v)); }
inline Lanes4 operator/(Lanes4 a, Lanes4 b) { return Lanes4(_mm_div_ps(a.v, b.v)); }
inline Lanes4 sqrt4(Lanes4 a) { return Lanes4(_mm_sqrt_ps(a.v)); }
inline Lanes4 abs4(Lanes4 a) { return Lanes4(_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)); }
// Per lane: mask ? a : b (mask lanes all ones or all zeros).
inline Lanes4 select(__m128 mask, Lanes4 a, Lanes4 b) {
  return Lanes4(_mm_or_ps(_mm_and_ps(mask, a.v), _mm_andnot_ps(mask, b.v)));
}

// Lane l of `out[i]` from matrix `in[l]`, and back.
inline Mat3<Lanes4> gather_lanes(const Mat3<float>* in) {
  Mat3<Lanes4> r;
  for (int i = 0; i < 9; ++i) r.m[i] = Lanes4(_mm_setr_ps(in[0].m[i], in[1].m[i], in[2].m[i], in[3].m[i]));
  return r;
}
inline void scatter_lanes(const Mat3<Lanes4>& in, Mat3<float>* out) {
  alignas(16) float t[9][4];
  for (int i = 0; i < 9; ++i) _mm_store_ps(t[i], in.m[i].v);
  for (int l = 0; l < 4; ++l)
    for (int i = 0; i < 9; ++i) out[l].m[i] = t[i][l];
}

// polar_rotation<float>(x) for each lane; a lane where it would return false keeps
// its input. Returns what it would return, bit l for lane l. The loop runs until
// every lane has stopped (at most the scalar's 16 steps).
inline int polar_rotation_lanes(Mat3<Lanes4>& x) {
  const __m128 near = _mm_set1_ps(3e-3f), min_det = _mm_set1_ps(1e-15f);
  Lanes4 xx = 0.0f;
  for (int k = 0; k < 9; ++k) xx = xx + x.m[k] * x.m[k];
  // !(xx > 0) || !isfinite(xx): false for NaN and infinity alike
  __m128 active = _mm_and_ps(_mm_cmpgt_ps(xx.v, _mm_setzero_ps()), _mm_cmplt_ps(xx.v, _mm_set1_ps(INFINITY)));
  __m128 last = _mm_setzero_ps(), done = _mm_setzero_ps();  // done: the lanes whose result is y
  Mat3<Lanes4> y = x;
  const Lanes4 inv_norm = Lanes4(1.0f) / sqrt4(xx);
  for (int k = 0; k < 9; ++k) y.m[k] = y.m[k] * inv_norm;
  xx = 1.0f;
  for (int iteration = 0; iteration < 16 && _mm_movemask_ps(active); ++iteration) {
    const Mat3<Lanes4> c = cofactor(y);
    const Lanes4 det = y(0, 0) * c(0, 0) + y(0, 1) * c(0, 1) + y(0, 2) * c(0, 2);
    active = _mm_and_ps(active, _mm_cmpgt_ps(abs4(det).v, min_det));  // a failed lane keeps x
    if (iteration > 0) {
      xx = 0.0f;
      for (int k = 0; k < 9; ++k) xx = xx + y.m[k] * y.m[k];
    }
    Lanes4 cc = 0.0f;
    for (int k = 0; k < 9; ++k) cc = cc + c.m[k] * c.m[k];
    const Lanes4 g =
        select(last, Lanes4(1.0f), sqrt4(sqrt4(cc / xx) / abs4(det)));  // the scalar's g = 1 on its last step
    const Lanes4 a = Lanes4(0.5f) * g, b = Lanes4(0.5f) / (g * det);
    Lanes4 change = 0.0f;
    for (int k = 0; k < 9; ++k) {
      const Lanes4 next = a * y.m[k] + b * c.m[k];
      change = change + abs4(next - y.m[k]);
      y.m[k] = select(active, next, y.m[k]);
    }
    done = _mm_or_ps(done, _mm_and_ps(active, last));  // the scalar breaks after its last step
    active = _mm_andnot_ps(last, active);
    last = _mm_cmplt_ps(change.v, near);
  }
  done = _mm_or_ps(done, active);  // the lanes that ran all 16 steps end with y too
  for (int k = 0; k < 9; ++k) x.m[k] = select(done, y.m[k], x.m[k]);
  return _mm_movemask_ps(done);
}

}  // namespace lrc::detail
#endif

namespace lrc::detail {

// m[k] <- its nearest rotation for k = first .. n - 1, the identity where the polar
// iteration fails or the result is not a rotation (det <= 0): the refinement's warm
// start (arap_refine.hpp). The SIMD form takes four matrices a step with
// polar_rotation_lanes (the same bits per lane), the scalar form the rest; the plain
// name is the build's form for float.
template <class T>
void polar_rotations_scalar(Mat3<T>* m, uint32_t first, uint32_t n) {
  for (uint32_t k = first; k < n; ++k)
    if (!polar_rotation(m[k]) || !(determinant(m[k]) > 0)) m[k] = Mat3<T>::identity();
}

#if defined(LRC_SIMD_SSE2)
inline void polar_rotations_simd(Mat3<float>* m, uint32_t n) {
  uint32_t k = 0;
  for (; k + 4 <= n; k += 4) {
    Mat3<Lanes4> lanes = gather_lanes(m + k);
    const int converged = polar_rotation_lanes(lanes);
    scatter_lanes(lanes, m + k);
    for (uint32_t l = 0; l < 4; ++l)
      if (!(converged >> l & 1) || !(determinant(m[k + l]) > 0)) m[k + l] = Mat3<float>::identity();
  }
  polar_rotations_scalar(m, k, n);
}
#endif

inline void polar_rotations(Mat3<float>* m, uint32_t n) {
#if defined(LRC_SIMD_SSE2)
  polar_rotations_simd(m, n);
#else
  polar_rotations_scalar(m, 0, n);
#endif
}

}  // namespace lrc::detail
