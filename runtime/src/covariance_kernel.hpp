// The refinement's covariances (arap_refine.hpp's local step), per free vertex k of a
// ROI: its edge-fan covariance and, with Energy, its ARAP energy at the current
// displacements d (L lanes per ROI vertex) and the rotation R_k = m[k] it was solved
// with:
//   c_kj = e_kj + d_j - d_k  (x_j - x_k, e_kj the rest edge),
//   S_k = sum_j w_kj c_kj e_kj^T,   E_k = sum_i sum_j w_kj (c_kj - R_k e_kj)_i^2,
// each coordinate i of E_k summed over the edges first, then (E_0 + E_1) + E_2. For each
// constrained neighbour j, on_constrained(e, j, w_kj c_kj) gets the edge's weighted c
// (the constrained fans' and the position-only handles' sums). `View` is
// arap_refine.hpp's RoiView. The scalar form (_scalar<T, L>) is the reference (float and
// double rows); the SSE2 form (4_simd: 4-lane float rows) keeps one row of S per
// register and does the same operations in the same order lane by lane (the 16-byte
// loads' fourth lanes, the next edge's x and d's pad, reach only the rows' dead fourth
// lanes); fan_covariance4 is the build's form on float rows.
// tests/portable/test_covariance_kernel.cpp compares them bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mat3.hpp"
#include "simd.hpp"

namespace lrc::detail {

template <class T, int L, bool Weighted, bool Energy, class View, class OnConstrained>
void fan_covariance_scalar(const View& roi, const Mat3<T>* m, const T* d, uint32_t k, Mat3<T>& s, T& energy,
                           OnConstrained&& on_constrained) {
  const T* di = d + L * size_t(k);
  s = Mat3<T>{{0, 0, 0, 0, 0, 0, 0, 0, 0}};
  T e[3] = {0, 0, 0};
  for (uint32_t edge = roi.adjacency_begin[k]; edge < roi.adjacency_begin[k + 1]; ++edge) {
    const uint32_t j = roi.adjacency[edge];
    const T* dj = d + L * size_t(j);
    const T* r = roi.rest_edges + 3 * size_t(edge);
    T c[3];
    for (int i = 0; i < 3; ++i) c[i] = r[i] + dj[i] - di[i];
    if constexpr (Energy) {
      const Mat3<T>& rk = m[k];
      for (int i = 0; i < 3; ++i) {
        T u = c[i] - (rk(i, 0) * r[0] + rk(i, 1) * r[1] + rk(i, 2) * r[2]);
        u = u * u;
        if constexpr (Weighted) u *= roi.edge_weights[edge];
        e[i] += u;
      }
    }
    if constexpr (Weighted)
      for (T& ci : c) ci *= roi.edge_weights[edge];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s.m[3 * a + b] += c[a] * r[b];
    if (j >= roi.free_count) on_constrained(edge, j, static_cast<const T*>(c));
  }
  if constexpr (Energy) energy = e[0] + e[1] + e[2];
}

#if defined(LRC_SIMD_SSE2)
template <bool Weighted, bool Energy, class View, class OnConstrained>
void fan_covariance4_simd(const View& roi, const Mat3<float>* m, const float* d, uint32_t k, Mat3<float>& s,
                          float& energy, OnConstrained&& on_constrained) {
  __m128 s4[3] = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()};
  const __m128 di4 = _mm_load_ps(d + 4 * size_t(k));
  // Energy: R_k's columns (fourth lane 0) and the per-lane sum of w (c - R_k e)^2.
  __m128 rc4[3] = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()}, e4 = _mm_setzero_ps();
  if constexpr (Energy)
    for (int col = 0; col < 3; ++col) rc4[col] = _mm_setr_ps(m[k](0, col), m[k](1, col), m[k](2, col), 0.0f);
  for (uint32_t edge = roi.adjacency_begin[k]; edge < roi.adjacency_begin[k + 1]; ++edge) {
    const uint32_t j = roi.adjacency[edge];
    const __m128 r4 = _mm_loadu_ps(roi.rest_edges + 3 * size_t(edge));
    __m128 c4 = _mm_sub_ps(_mm_add_ps(r4, _mm_load_ps(d + 4 * size_t(j))), di4);
    if constexpr (Energy) {  // lanes 0-2: c - R_k e (lane 3: the unused load lane, never summed)
      const __m128 re4 =
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(rc4[0], _mm_shuffle_ps(r4, r4, _MM_SHUFFLE(0, 0, 0, 0))),
                                _mm_mul_ps(rc4[1], _mm_shuffle_ps(r4, r4, _MM_SHUFFLE(1, 1, 1, 1)))),
                     _mm_mul_ps(rc4[2], _mm_shuffle_ps(r4, r4, _MM_SHUFFLE(2, 2, 2, 2))));
      __m128 u4 = _mm_sub_ps(c4, re4);
      u4 = _mm_mul_ps(u4, u4);
      if constexpr (Weighted) u4 = _mm_mul_ps(u4, _mm_set1_ps(roi.edge_weights[edge]));
      e4 = _mm_add_ps(e4, u4);
    }
    if constexpr (Weighted) c4 = _mm_mul_ps(c4, _mm_set1_ps(roi.edge_weights[edge]));
    s4[0] = _mm_add_ps(s4[0], _mm_mul_ps(_mm_shuffle_ps(c4, c4, _MM_SHUFFLE(0, 0, 0, 0)), r4));
    s4[1] = _mm_add_ps(s4[1], _mm_mul_ps(_mm_shuffle_ps(c4, c4, _MM_SHUFFLE(1, 1, 1, 1)), r4));
    s4[2] = _mm_add_ps(s4[2], _mm_mul_ps(_mm_shuffle_ps(c4, c4, _MM_SHUFFLE(2, 2, 2, 2)), r4));
    if (j < roi.free_count) continue;
    alignas(16) float cv[4];
    _mm_store_ps(cv, c4);
    on_constrained(edge, j, static_cast<const float*>(cv));
  }
  alignas(16) float rows[3][4];
  for (int a = 0; a < 3; ++a) _mm_store_ps(rows[a], s4[a]);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) s.m[3 * a + b] = rows[a][b];
  if constexpr (Energy) {
    alignas(16) float ev[4];
    _mm_store_ps(ev, e4);
    energy = ev[0] + ev[1] + ev[2];
  }
}
#endif

// The build's form on 4-lane float rows.
template <bool Weighted, bool Energy, class View, class OnConstrained>
void fan_covariance4(const View& roi, const Mat3<float>* m, const float* d, uint32_t k, Mat3<float>& s,
                     float& energy, OnConstrained&& on_constrained) {
#if defined(LRC_SIMD_SSE2)
  fan_covariance4_simd<Weighted, Energy>(roi, m, d, k, s, energy, on_constrained);
#else
  fan_covariance_scalar<float, 4, Weighted, Energy>(roi, m, d, k, s, energy, on_constrained);
#endif
}

}  // namespace lrc::detail
