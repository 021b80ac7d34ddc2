// The right-hand side of a ROI on the compact path (one handle, linear blend:
// pose_job.cpp's FrameCoef): per free vertex k
//   x_k = 1/2 (sum_{j fixed or handle} 2 w_kj x_j - P u_k - D v_k),
//   u_k = sum_j (a_k + a_j) w_kj e_kj,  v_k = sum_j (b_k + b_j) w_kj e_kj,
// with e_kj the rest edge and w_kj 1 where the bake is uniform.
// rhs_compact_scalar is the reference (float and double rows); rhs_compact4_simd the
// form on 4-lane float rows on x86, compiled twice like the substitution (cholesky_solve.hpp): for
// the build's baseline, SSE2, with u, v and the edge in three registers; and by
// solve_avx.cpp with -mavx, with u and v in the halves of one 8-lane register, so
// that a neighbour costs one broadcast load of its coefficients, one add, one
// permute, one multiply and one add for both sums, where SSE2 spends two shuffles,
// two multiplies and two adds. Every form runs the same multiplies and adds in the
// same order per lane: the same bits (tests/portable/test_rhs_kernel.cpp checks it).
// rhs_compact4() is the build's form; solve_dispatch.hpp picks the ISA build at load.
#pragma once

#include <cstddef>
#include <cstdint>

#include "simd.hpp"

namespace lrc::detail {

// One ROI's inputs, as pose_job.cpp's RoiSolve holds them.
template <class T>
struct CompactRhs {
  uint32_t free_count;
  const uint32_t* adj_begin;  // per free vertex, into adj: its neighbours (ROI-local)
  const uint32_t* adj;
  const T* edge_w;      // parallel to adj; null: uniform weights
  const T* rest_edges;  // parallel to adj: 3 each, padded by one scalar (the loader's)
  const T* coef;        // (a, b) per ROI-local vertex, 8-byte aligned for float
  T p[9], d[9];         // P and D, row-major
  T* x;  // kLanes per ROI-local vertex (float: 4, 16-byte aligned): the constrained rows in, the free rows
         // out
};
using CompactRhsRows = CompactRhs<float>;

using RhsCompact4 = void (*)(const CompactRhsRows& rows);

inline namespace LRC_SOLVE_ISA_NAMESPACE {

// The reference form, L lanes per row of x (4 for float rows, 3 for double).
template <class T, int L, bool Weighted>
void rhs_compact_scalar_impl(const CompactRhs<T>& r) {
  const uint32_t nf = r.free_count;
  for (uint32_t k = 0; k < nf; ++k) {
    const T ak = r.coef[2 * size_t(k)], bk = r.coef[2 * size_t(k) + 1];
    T u[3] = {0, 0, 0}, v[3] = {0, 0, 0}, b[3] = {0, 0, 0};
    const uint32_t end = r.adj_begin[k + 1];
    for (uint32_t e = r.adj_begin[k]; e < end; ++e) {
      const uint32_t j = r.adj[e];
      const T* re = r.rest_edges + 3 * size_t(e);
      T d[3] = {re[0], re[1], re[2]};
      if constexpr (Weighted)
        for (T& di : d) di *= r.edge_w[e];
      const T a = ak + r.coef[2 * size_t(j)], bb = bk + r.coef[2 * size_t(j) + 1];
      for (int i = 0; i < 3; ++i) u[i] += a * d[i], v[i] += bb * d[i];
      if (j >= nf) {
        const T w2 = Weighted ? 2 * r.edge_w[e] : T(2);
        for (int i = 0; i < 3; ++i) b[i] += w2 * r.x[L * size_t(j) + size_t(i)];
      }
    }
    for (int i = 0; i < 3; ++i)
      b[i] -= r.p[3 * i] * u[0] + r.p[3 * i + 1] * u[1] + r.p[3 * i + 2] * u[2] + r.d[3 * i] * v[0] +
              r.d[3 * i + 1] * v[1] + r.d[3 * i + 2] * v[2];
    for (int i = 0; i < 3; ++i) r.x[L * size_t(k) + size_t(i)] = T(0.5) * b[i];
    if (L == 4) r.x[L * size_t(k) + 3] = 0;
  }
}

template <class T, int L>
void rhs_compact_scalar(const CompactRhs<T>& rows) {
  if (rows.edge_w)
    rhs_compact_scalar_impl<T, L, true>(rows);
  else
    rhs_compact_scalar_impl<T, L, false>(rows);
}

#if defined(LRC_SIMD_SSE2)
namespace rhs {

// Two floats into the low lanes (the high ones 0), at any alignment (the rest-edge
// rows are 12 bytes: no 8-byte load through a double pointer).
inline __m128 load_low2(const float* p) {
  return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}

// x_k from the sums: t = P u + D v, the columns of P and D times u's and v's lanes in
// this order, then half of b - t, the dead fourth lane stored as 0.
struct Finish {
  __m128 pc[3], dc[3];  // columns of P and D
  Finish(const CompactRhsRows& r) {
    for (int j = 0; j < 3; ++j)
      pc[j] = _mm_setr_ps(r.p[j], r.p[3 + j], r.p[6 + j], 0.0f),
      dc[j] = _mm_setr_ps(r.d[j], r.d[3 + j], r.d[6 + j], 0.0f);
  }
  void store(__m128 u, __m128 v, __m128 b, float* xk) const {
    __m128 t = _mm_mul_ps(pc[0], _mm_shuffle_ps(u, u, _MM_SHUFFLE(0, 0, 0, 0)));
    t = _mm_add_ps(t, _mm_mul_ps(pc[1], _mm_shuffle_ps(u, u, _MM_SHUFFLE(1, 1, 1, 1))));
    t = _mm_add_ps(t, _mm_mul_ps(pc[2], _mm_shuffle_ps(u, u, _MM_SHUFFLE(2, 2, 2, 2))));
    t = _mm_add_ps(t, _mm_mul_ps(dc[0], _mm_shuffle_ps(v, v, _MM_SHUFFLE(0, 0, 0, 0))));
    t = _mm_add_ps(t, _mm_mul_ps(dc[1], _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 1, 1, 1))));
    t = _mm_add_ps(t, _mm_mul_ps(dc[2], _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 2, 2, 2))));
    const __m128 lanes3 = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
    _mm_store_ps(xk, _mm_and_ps(_mm_mul_ps(_mm_set1_ps(0.5f), _mm_sub_ps(b, t)), lanes3));
  }
};

template <bool Weighted>
inline void compact_simd(const CompactRhsRows& r) {
  const Finish finish(r);
  const uint32_t nf = r.free_count;
  const float* coef = r.coef;
  const float* x = r.x;
  for (uint32_t k = 0; k < nf; ++k) {
    __m128 b = _mm_setzero_ps();
    // A fixed or handle neighbour's displacement, weighted twice.
    const auto constrained = [&](uint32_t e, uint32_t j) {
      const float w2 = Weighted ? 2 * r.edge_w[e] : 2.0f;
      b = _mm_add_ps(b, _mm_mul_ps(_mm_set1_ps(w2), _mm_load_ps(x + 4 * size_t(j))));
    };
    const uint32_t end = r.adj_begin[k + 1];
    uint32_t e = r.adj_begin[k];
#if defined(__AVX__)
    // Low half u, high half v. The rest edge is one 16-byte broadcast: its x, y, z
    // and, in the dead fourth lane, the next edge's x (the loader pads the table by
    // one scalar); u's and v's fourth lanes never reach t.
    const __m256i halves = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);  // a, then b, in each half
    const __m256 fk =
        _mm256_castpd_ps(_mm256_broadcast_sd(reinterpret_cast<const double*>(coef + 2 * size_t(k))));
    __m256 uv = _mm256_setzero_ps();
    const auto edge = [&](uint32_t i) {
      const uint32_t j = r.adj[i];
      __m256 dd = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(r.rest_edges + 3 * size_t(i)));
      if constexpr (Weighted) dd = _mm256_mul_ps(dd, _mm256_set1_ps(r.edge_w[i]));
      const __m256 f = _mm256_add_ps(
          fk, _mm256_castpd_ps(_mm256_broadcast_sd(reinterpret_cast<const double*>(coef + 2 * size_t(j)))));
      uv = _mm256_add_ps(uv, _mm256_mul_ps(_mm256_permutevar_ps(f, halves), dd));
      if (j >= nf) constrained(i, j);
    };
    for (; e + 2 <= end; e += 2) edge(e), edge(e + 1);  // two neighbours a step, in order: the same sums
    if (e < end) edge(e);
    finish.store(_mm256_castps256_ps128(uv), _mm256_extractf128_ps(uv, 1), b, r.x + 4 * size_t(k));
#else
    // The rest edge is one 16-byte load: its x, y, z and, in the dead fourth lane,
    // the next edge's x (the loader pads the table by one scalar); u's and v's
    // fourth lanes never reach t.
    const __m128 fk = load_low2(coef + 2 * size_t(k));  // (a_k, b_k, 0, 0)
    __m128 u = _mm_setzero_ps(), v = _mm_setzero_ps();
    const auto edge = [&](uint32_t i) {
      const uint32_t j = r.adj[i];
      __m128 d = _mm_loadu_ps(r.rest_edges + 3 * size_t(i));
      if constexpr (Weighted) d = _mm_mul_ps(d, _mm_set1_ps(r.edge_w[i]));
      const __m128 f = _mm_add_ps(fk, load_low2(coef + 2 * size_t(j)));
      u = _mm_add_ps(u, _mm_mul_ps(_mm_shuffle_ps(f, f, _MM_SHUFFLE(0, 0, 0, 0)), d));
      v = _mm_add_ps(v, _mm_mul_ps(_mm_shuffle_ps(f, f, _MM_SHUFFLE(1, 1, 1, 1)), d));
      if (j >= nf) constrained(i, j);
    };
    for (; e + 2 <= end; e += 2)
      edge(e), edge(e + 1);  // two neighbours a step (half the loop's own instructions), in order
    if (e < end) edge(e);
    finish.store(u, v, b, r.x + 4 * size_t(k));
#endif
  }
}

}  // namespace rhs

inline void rhs_compact4_simd(const CompactRhsRows& rows) {
  if (rows.edge_w)
    rhs::compact_simd<true>(rows);
  else
    rhs::compact_simd<false>(rows);
}
#endif

// The build's form on 4-lane float rows.
inline void rhs_compact4(const CompactRhsRows& rows) {
#if defined(LRC_SIMD_SSE2)
  rhs_compact4_simd(rows);
#else
  rhs_compact_scalar<float, 4>(rows);
#endif
}

}  // namespace LRC_SOLVE_ISA_NAMESPACE
}  // namespace lrc::detail
