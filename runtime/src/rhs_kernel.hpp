// The right-hand side of a ROI's displacement system L_ff x_f = b / 2 (pose_job.cpp;
// the factor is of L, the matrix of Eq. 5 is 2L), two of its forms (the one-handle
// compact form is rhs_compact_kernel.hpp):
//   frames: per free vertex k, from every vertex's frame transform M,
//     x_k = 1/2 (-(M_k - I) sum_j w_kj e_kj - sum_j w_kj (M_j - I) e_kj + sum_c 2 w_kc x_c),
//     (-(M_k + M_j - 2I) e_kj split so that M_k's product is taken once per vertex);
//   linear: one handle, linear blend, not normalized: M_i = I + b_i D, and the
//     neighbour sums v_k = sum_j (b_k + b_j) w_kj e_kj are rest-only (the loader's
//     Asset::linear_edge_sums, 4 floats a free vertex, the fourth nonzero where the
//     vertex has a constrained neighbour): x_k = 1/2 (c_k - D v_k) with c_k the
//     constrained sum as above.
// e_kj is the rest edge x_j_rest - x_k_rest (the loader's table, padded by one scalar),
// w_kj 1 where the bake is uniform (edge_w null). x: L lanes per ROI vertex, the
// constrained rows in and the free rows out (the fourth lane of a 4-lane row 0).
// Each has its scalar form (_scalar<T, L>: the reference, float and double rows) and
// its SSE2 form on 4-lane float rows (4_simd), the same operations in the same order
// lane by lane; X4 is the build's form on float rows.
// tests/portable/test_rhs_kernel.cpp compares each pair bit for bit.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "mat3.hpp"
#include "simd.hpp"

namespace lrc::detail {

// |M - I|_F^2: a frame's deviation, for the solve's guard (solve_guard.hpp).
template <class T>
T frame_deviation2(const Mat3<T>& mk) {
  T s = 0;
  for (int i = 0; i < 9; ++i) {
    const T d = mk.m[i] - (i % 4 == 0 ? T(1) : T(0));
    s += d * d;
  }
  return s;
}

template <class T>
struct FrameRhs {
  uint32_t free_count;
  const uint32_t* adj_begin;  // per free vertex, into adj: its neighbours (ROI-local)
  const uint32_t* adj;
  const T* edge_w;      // parallel to adj; null: uniform weights
  const T* rest_edges;  // parallel to adj: 3 each
  const Mat3<T>* m;     // per ROI vertex: its frame transform
  T* x;
};

template <class T>
struct LinearRhs {
  uint32_t free_count;
  const uint32_t* adj_begin;
  const uint32_t* adj;
  const T* edge_w;
  const T* sums;  // per free vertex: v_k, and a fourth scalar nonzero where it has a constrained neighbour
  T d[9];         // D = A - I, row-major
  T* x;
};

// The frames form; returns max(deviation2, the free vertices' frame deviations).
template <class T, int L, bool Weighted>
T rhs_frames_scalar_impl(const FrameRhs<T>& r, T deviation2) {
  for (uint32_t k = 0; k < r.free_count; ++k) {
    T b[3] = {0, 0, 0}, sum[3] = {0, 0, 0};
    for (uint32_t e = r.adj_begin[k]; e < r.adj_begin[k + 1]; ++e) {
      const uint32_t j = r.adj[e];
      const T* re = r.rest_edges + 3 * size_t(e);
      T d[3] = {re[0], re[1], re[2]};
      if constexpr (Weighted)
        for (T& di : d) di *= r.edge_w[e];
      const Mat3<T>& mj = r.m[j];
      b[0] -= (mj.m[0] - 1) * d[0] + mj.m[1] * d[1] + mj.m[2] * d[2];
      b[1] -= mj.m[3] * d[0] + (mj.m[4] - 1) * d[1] + mj.m[5] * d[2];
      b[2] -= mj.m[6] * d[0] + mj.m[7] * d[1] + (mj.m[8] - 1) * d[2];
      for (int i = 0; i < 3; ++i) sum[i] += d[i];
      if (j >= r.free_count) {
        const T w2 = Weighted ? 2 * r.edge_w[e] : T(2);
        for (int i = 0; i < 3; ++i) b[i] += w2 * r.x[L * size_t(j) + size_t(i)];
      }
    }
    const Mat3<T>& mk = r.m[k];
    deviation2 = std::max(deviation2, frame_deviation2(mk));
    b[0] -= (mk.m[0] - 1) * sum[0] + mk.m[1] * sum[1] + mk.m[2] * sum[2];
    b[1] -= mk.m[3] * sum[0] + (mk.m[4] - 1) * sum[1] + mk.m[5] * sum[2];
    b[2] -= mk.m[6] * sum[0] + mk.m[7] * sum[1] + (mk.m[8] - 1) * sum[2];
    for (int i = 0; i < 3; ++i) r.x[L * size_t(k) + size_t(i)] = T(0.5) * b[i];
    if (L == 4) r.x[L * size_t(k) + 3] = 0;
  }
  return deviation2;
}

template <class T, int L>
T rhs_frames_scalar(const FrameRhs<T>& r, T deviation2) {
  return r.edge_w ? rhs_frames_scalar_impl<T, L, true>(r, deviation2)
                  : rhs_frames_scalar_impl<T, L, false>(r, deviation2);
}

template <class T, int L>
void rhs_linear_scalar(const LinearRhs<T>& r) {
  for (uint32_t k = 0; k < r.free_count; ++k) {
    const T* vk = r.sums + 4 * size_t(k);
    T b[3] = {0, 0, 0};
    if (vk[3] != T(0)) {
      for (uint32_t e = r.adj_begin[k]; e < r.adj_begin[k + 1]; ++e) {
        const uint32_t j = r.adj[e];
        if (j < r.free_count) continue;
        const T w2 = r.edge_w ? 2 * r.edge_w[e] : T(2);
        for (int i = 0; i < 3; ++i) b[i] += w2 * r.x[L * size_t(j) + size_t(i)];
      }
    }
    for (int i = 0; i < 3; ++i) b[i] -= r.d[3 * i] * vk[0] + r.d[3 * i + 1] * vk[1] + r.d[3 * i + 2] * vk[2];
    for (int i = 0; i < 3; ++i) r.x[L * size_t(k) + size_t(i)] = T(0.5) * b[i];
    if (L == 4) r.x[L * size_t(k) + 3] = 0;
  }
}

#if defined(LRC_SIMD_SSE2)
namespace rhs {

// The row x_k = b / 2 in x, y and z, and 0 in the dead fourth lane (the substitution
// reads all four).
inline void store_half3(float* xk, __m128 b) {
  const __m128 lanes3 = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
  _mm_store_ps(xk, _mm_and_ps(_mm_mul_ps(_mm_set1_ps(0.5f), b), lanes3));
}

// One lane per coordinate. The columns of M - I come from three unaligned row loads
// and six shuffles, so (M - I) d is c0 d0 + c1 d1 + c2 d2, lane i exactly the scalar's
// ((m_i0 - [i = 0]) d0 + m_i1 d1) + m_i2 d2 (subtracting 0 off the diagonal changes no
// bit). The rest edge is one 16-byte load whose fourth lane (the next edge's x; the
// loader pads the table by one scalar) only reaches the dead fourth lanes.
struct FrameColumns {
  __m128 c0, c1, c2;  // columns of M - I, lane 3 unused
  FrameColumns() = default;
  explicit FrameColumns(const Mat3<float>& mk) {
    const float* m = mk.m;
    const __m128 r0 = _mm_loadu_ps(m), r1 = _mm_loadu_ps(m + 3),
                 r2 = _mm_loadu_ps(m + 5);                              // m0-3, m3-6, m5-8
    const __m128 t0 = _mm_shuffle_ps(r0, r1, _MM_SHUFFLE(3, 0, 3, 0));  // m0 m3 m3 m6
    const __m128 t1 = _mm_shuffle_ps(r0, r1, _MM_SHUFFLE(1, 1, 1, 1));  // m1 m1 m4 m4
    const __m128 t2 = _mm_shuffle_ps(r0, r2, _MM_SHUFFLE(3, 0, 2, 2));  // m2 m2 m5 m8
    c0 = _mm_sub_ps(_mm_shuffle_ps(t0, t0, _MM_SHUFFLE(3, 3, 1, 0)), _mm_setr_ps(1, 0, 0, 0));  // m0 m3 m6
    c1 = _mm_sub_ps(_mm_shuffle_ps(t1, r2, _MM_SHUFFLE(2, 2, 2, 0)), _mm_setr_ps(0, 1, 0, 0));  // m1 m4 m7
    c2 = _mm_sub_ps(_mm_shuffle_ps(t2, t2, _MM_SHUFFLE(3, 3, 2, 0)), _mm_setr_ps(0, 0, 1, 0));  // m2 m5 m8
  }
  // The columns of a row-major m itself (no I taken off): the linear form's D.
  static FrameColumns of(const float m[9]) {
    FrameColumns f;
    f.c0 = _mm_setr_ps(m[0], m[3], m[6], 0.0f), f.c1 = _mm_setr_ps(m[1], m[4], m[7], 0.0f),
    f.c2 = _mm_setr_ps(m[2], m[5], m[8], 0.0f);
    return f;
  }
  __m128 times(__m128 d) const {  // (M - I) d, or m d
    const __m128 p0 = _mm_mul_ps(c0, _mm_shuffle_ps(d, d, _MM_SHUFFLE(0, 0, 0, 0)));
    const __m128 p1 = _mm_mul_ps(c1, _mm_shuffle_ps(d, d, _MM_SHUFFLE(1, 1, 1, 1)));
    const __m128 p2 = _mm_mul_ps(c2, _mm_shuffle_ps(d, d, _MM_SHUFFLE(2, 2, 2, 2)));
    return _mm_add_ps(_mm_add_ps(p0, p1), p2);
  }
};

template <bool Weighted>
float frames_simd(const FrameRhs<float>& r, float deviation2) {
  for (uint32_t k = 0; k < r.free_count; ++k) {
    __m128 b = _mm_setzero_ps(), sum = _mm_setzero_ps();
    for (uint32_t e = r.adj_begin[k]; e < r.adj_begin[k + 1]; ++e) {
      const uint32_t j = r.adj[e];
      __m128 d = _mm_loadu_ps(r.rest_edges + 3 * size_t(e));
      if constexpr (Weighted) d = _mm_mul_ps(d, _mm_set1_ps(r.edge_w[e]));
      b = _mm_sub_ps(b, FrameColumns(r.m[j]).times(d));
      sum = _mm_add_ps(sum, d);
      if (j >= r.free_count) {
        const float w2 = Weighted ? 2 * r.edge_w[e] : 2.0f;
        b = _mm_add_ps(b, _mm_mul_ps(_mm_set1_ps(w2), _mm_load_ps(r.x + 4 * size_t(j))));
      }
    }
    const Mat3<float>& mk = r.m[k];
    deviation2 = std::max(deviation2, frame_deviation2(mk));
    store_half3(r.x + 4 * size_t(k), _mm_sub_ps(b, FrameColumns(mk).times(sum)));
  }
  return deviation2;
}

}  // namespace rhs

inline float rhs_frames4_simd(const FrameRhs<float>& r, float deviation2) {
  return r.edge_w ? rhs::frames_simd<true>(r, deviation2) : rhs::frames_simd<false>(r, deviation2);
}

inline void rhs_linear4_simd(const LinearRhs<float>& r) {
  const rhs::FrameColumns d = rhs::FrameColumns::of(r.d);
  for (uint32_t k = 0; k < r.free_count; ++k) {
    const float* vk = r.sums + 4 * size_t(k);
    __m128 b = _mm_setzero_ps();
    if (vk[3] != 0.0f) {
      for (uint32_t e = r.adj_begin[k]; e < r.adj_begin[k + 1]; ++e) {
        const uint32_t j = r.adj[e];
        if (j < r.free_count) continue;
        const float w2 = r.edge_w ? 2 * r.edge_w[e] : 2.0f;
        b = _mm_add_ps(b, _mm_mul_ps(_mm_set1_ps(w2), _mm_load_ps(r.x + 4 * size_t(j))));
      }
    }
    rhs::store_half3(r.x + 4 * size_t(k),
                     _mm_sub_ps(b, d.times(_mm_load_ps(vk))));  // D v: (d0 v0 + d1 v1) + d2 v2
  }
}
#endif

// The build's forms on 4-lane float rows.
inline float rhs_frames4(const FrameRhs<float>& r, float deviation2) {
#if defined(LRC_SIMD_SSE2)
  return rhs_frames4_simd(r, deviation2);
#else
  return rhs_frames_scalar<float, 4>(r, deviation2);
#endif
}

inline void rhs_linear4(const LinearRhs<float>& r) {
#if defined(LRC_SIMD_SSE2)
  rhs_linear4_simd(r);
#else
  rhs_linear_scalar<float, 4>(r);
#endif
}

}  // namespace lrc::detail
