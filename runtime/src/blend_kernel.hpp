// The blend of a ROI's free-vertex frame transforms from its handles (pose_job.cpp's
// blend(); lrc-math.md §4), two kernels:
//   frames: the general path (several handles, or rotation mode): per free vertex k
//     with weights w_kj (row k of the free_count x handle_count table),
//     linear:   M_k = I + sum_j w_kj delta_j            (delta_j = A_j - I),
//     rotation: M_k = exp(sum_j w_kj w_j) (I + sum_j w_kj delta_j)  (delta_j = S_j - I),
//     then, with `normalize`, M_k's nearest rotation (polar_rotation);
//   compact coefficients: one rigid handle in linear mode, normalized, where M_k =
//     I + a_k P + b_k D (pose_job.cpp's FrameCoef): rho = |(1 - w) + w e^{i theta}|,
//     (a, b) = (1/rho - 1, w/rho), or (0, w) where rho <= 1e-6; and the guard's
//     deviation |a P + b D|_F^2 = a^2 <P,P> + 2ab <P,D> + b^2 <D,D>.
// `Handle` is pose_job.cpp's HandleFrame (delta, w). Each kernel has its scalar form
// (_scalar: the reference, float and double) and its float SSE2 form (_simd), four
// vertices a step, one per lane, the scalar form's operations in its order lane by lane
// (mat3_lanes.hpp's Lanes4 for the frames) and the scalar form for the last vertices;
// the plain name is the build's form for float. tests/portable/test_blend_kernel.cpp
// compares them bit for bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "mat3.hpp"
#include "mat3_lanes.hpp"
#include "simd.hpp"

namespace lrc::detail {

// Vertices first .. nf - 1.
template <class T, class Handle>
void blend_frames_scalar(const T* weights, uint32_t first, uint32_t nf, uint32_t nh, const Handle* hf,
                         bool rotation, bool normalize, Mat3<T>* m) {
  for (uint32_t k = first; k < nf; ++k) {
    const T* w = weights + size_t(k) * nh;
    Mat3<T> mk;
    if (!rotation) {
      mk = Mat3<T>::identity();
      for (uint32_t j = 0; j < nh; ++j)
        for (int i = 0; i < 9; ++i) mk.m[i] += w[j] * hf[j].delta.m[i];
    } else {
      T rv[3] = {0, 0, 0};
      Mat3<T> stretch = Mat3<T>::identity();
      for (uint32_t j = 0; j < nh; ++j) {
        for (int i = 0; i < 3; ++i) rv[i] += w[j] * hf[j].w[i];
        for (int i = 0; i < 9; ++i) stretch.m[i] += w[j] * hf[j].delta.m[i];
      }
      mk = mul(rotation_from_vector(rv), stretch);
    }
    if (normalize) polar_rotation(mk);  // commutes with F_rest
    m[k] = mk;
  }
}

// Writes coef[2k], coef[2k + 1] = (a_k, b_k) for k = first .. nf - 1; returns
// max(deviation2, their deviations).
template <class T>
T compact_coefs_scalar(const T* weights, uint32_t first, uint32_t nf, T cos_angle, T sin_angle, T pp, T pd,
                       T dd, T* coef, T deviation2) {
  for (uint32_t k = first; k < nf; ++k) {
    const T w = weights[k];
    const T re = 1 - w + w * cos_angle, im = w * sin_angle;
    const T rho = std::sqrt(re * re + im * im);
    T a = 0, b = w;
    if (rho > T(1e-6)) {
      const T inv = T(1) / rho;
      a = inv - T(1), b = w * inv;
    }
    coef[2 * size_t(k)] = a, coef[2 * size_t(k) + 1] = b;
    deviation2 = std::max(deviation2, std::max(T(0), a * a * pp + T(2) * a * b * pd + b * b * dd));
  }
  return deviation2;
}

#if defined(LRC_SIMD_SSE2)
// The rotation vector's exp stays lane by lane with the scalar rotation_from_vector.
template <class Handle>
void blend_frames_simd(const float* weights, uint32_t nf, uint32_t nh, const Handle* hf, bool rotation,
                       bool normalize, Mat3<float>* m) {
  uint32_t k = 0;
  for (; k + 4 <= nf; k += 4) {
    const float* w = weights + size_t(k) * nh;
    Mat3<Lanes4> mk = Mat3<Lanes4>::identity();  // linear: M itself; rotation: the stretch
    Lanes4 rv[3] = {0.0f, 0.0f, 0.0f};
    for (uint32_t j = 0; j < nh; ++j) {
      const Lanes4 wj(_mm_setr_ps(w[j], w[nh + j], w[2 * nh + j], w[3 * nh + j]));
      if (rotation)
        for (int i = 0; i < 3; ++i) rv[i] = rv[i] + wj * Lanes4(hf[j].w[i]);
      for (int i = 0; i < 9; ++i) mk.m[i] = mk.m[i] + wj * Lanes4(hf[j].delta.m[i]);
    }
    if (rotation) {
      alignas(16) float r[3][4];
      for (int i = 0; i < 3; ++i) _mm_store_ps(r[i], rv[i].v);
      Mat3<float> exp_rv[4];
      for (int l = 0; l < 4; ++l) {
        const float rl[3] = {r[0][l], r[1][l], r[2][l]};
        exp_rv[l] = rotation_from_vector(rl);
      }
      mk = mul(gather_lanes(exp_rv), mk);
    }
    if (normalize) polar_rotation_lanes(mk);
    scatter_lanes(mk, m + k);
  }
  blend_frames_scalar(weights, k, nf, nh, hf, rotation, normalize, m);
}

inline float compact_coefs_simd(const float* weights, uint32_t nf, float cos_angle, float sin_angle, float pp,
                                float pd, float dd, float* coef, float deviation2) {
  const __m128 vc = _mm_set1_ps(cos_angle), vsn = _mm_set1_ps(sin_angle), one = _mm_set1_ps(1.0f),
               tiny = _mm_set1_ps(1e-6f), two = _mm_set1_ps(2.0f);
  const __m128 vpp = _mm_set1_ps(pp), vpd = _mm_set1_ps(pd), vdd = _mm_set1_ps(dd);
  __m128 vdev = _mm_set1_ps(deviation2);
  uint32_t k = 0;
  for (; k + 4 <= nf; k += 4) {
    const __m128 w = _mm_loadu_ps(weights + k);
    const __m128 re = _mm_add_ps(_mm_sub_ps(one, w), _mm_mul_ps(w, vc)), im = _mm_mul_ps(w, vsn);
    const __m128 rho = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(re, re), _mm_mul_ps(im, im)));
    const __m128 inv = _mm_div_ps(one, rho);  // masked below where rho <= 1e-6
    const __m128 big = _mm_cmpgt_ps(rho, tiny);
    const __m128 a = _mm_and_ps(big, _mm_sub_ps(inv, one));
    const __m128 b = _mm_or_ps(_mm_and_ps(big, _mm_mul_ps(w, inv)), _mm_andnot_ps(big, w));
    _mm_storeu_ps(coef + 2 * size_t(k), _mm_unpacklo_ps(a, b));
    _mm_storeu_ps(coef + 2 * size_t(k) + 4, _mm_unpackhi_ps(a, b));
    const __m128 d2 = _mm_add_ps(
        _mm_add_ps(_mm_mul_ps(_mm_mul_ps(a, a), vpp), _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(two, a), b), vpd)),
        _mm_mul_ps(_mm_mul_ps(b, b), vdd));
    vdev = _mm_max_ps(vdev, _mm_max_ps(d2, _mm_setzero_ps()));
  }
  vdev = _mm_max_ps(vdev, _mm_shuffle_ps(vdev, vdev, _MM_SHUFFLE(1, 0, 3, 2)));
  vdev = _mm_max_ps(vdev, _mm_shuffle_ps(vdev, vdev, _MM_SHUFFLE(2, 3, 0, 1)));
  // max is exact: the same value in any order (no NaN: weights are checked finite)
  return compact_coefs_scalar(weights, k, nf, cos_angle, sin_angle, pp, pd, dd, coef, _mm_cvtss_f32(vdev));
}
#endif

// The build's forms for float.
template <class Handle>
void blend_frames(const float* weights, uint32_t nf, uint32_t nh, const Handle* hf, bool rotation,
                  bool normalize, Mat3<float>* m) {
#if defined(LRC_SIMD_SSE2)
  blend_frames_simd(weights, nf, nh, hf, rotation, normalize, m);
#else
  blend_frames_scalar(weights, 0, nf, nh, hf, rotation, normalize, m);
#endif
}

inline float compact_coefs(const float* weights, uint32_t nf, float cos_angle, float sin_angle, float pp,
                           float pd, float dd, float* coef, float deviation2) {
#if defined(LRC_SIMD_SSE2)
  return compact_coefs_simd(weights, nf, cos_angle, sin_angle, pp, pd, dd, coef, deviation2);
#else
  return compact_coefs_scalar(weights, 0, nf, cos_angle, sin_angle, pp, pd, dd, coef, deviation2);
#endif
}

}  // namespace lrc::detail
