// Forward and back substitution with a baked Cholesky factor (L L^T = A), three
// right-hand sides interleaved (x, y, z of each vertex), in place. The factor is
// CSC with the diagonal first in each column and strictly increasing rows below
// it (checked by the loader). Both passes stream the factor once, column by
// column: the solve's cost is the bytes of the factor read twice.
#pragma once

#include <cstddef>
#include <cstdint>

// The float kernel is written against simd.hpp's F4: SSE2 on x86, NEON on ARM with a
// vector unit, the plain struct elsewhere and under LRC_NO_SIMD. All three run the
// same operations in the same order (one broadcast multiply, then one subtract, per
// factor entry; two accumulators in the back substitution), so they round alike: the
// scalar and the 32-bit NEON kernels reproduce x86's bits. AArch64 compilers contract
// the multiply and subtract into one fused fmls under their default -ffp-contract
// (and the rest of the job's arithmetic likewise), which moves the last bit of some
// results (docs/runtime.md, "Targets").
#include "simd.hpp"

namespace lrc::detail {
inline namespace LRC_SOLVE_ISA_NAMESPACE {

namespace sn {

// One column of cholesky_solve3 (below): L y = b column-oriented, each solved entry
// scattered into the rows below; L^T z = y as a gather of the entries already
// solved, with two accumulator sets (half the multiply-add latency chain). Also the
// double supernodal kernel's width-1 runs.
template <class T>
inline void forward3_1(const uint32_t* col, const uint32_t* row, const T* val, uint32_t c, T* x) {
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

template <class T>
inline void backward3_1(const uint32_t* col, const uint32_t* row, const T* val, uint32_t c, T* x) {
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
  x[3 * size_t(c)] = (a0 + b0) * inv, x[3 * size_t(c) + 1] = (a1 + b1) * inv,
        x[3 * size_t(c) + 2] = (a2 + b2) * inv;
}

}  // namespace sn

template <class T>
void cholesky_solve3(const uint32_t* col, const uint32_t* row, const T* val, uint32_t n, T* x) {
  for (uint32_t c = 0; c < n; ++c) sn::forward3_1(col, row, val, c, x);
  for (uint32_t c = n; c-- > 0;) sn::backward3_1(col, row, val, c, x);
}

// The kernel's name ("sse2", "avx", "neon" or "scalar"), for tests and build checks that
// the intended path was compiled.
#if defined(LRC_SIMD_SSE2) && defined(__AVX__)
inline constexpr const char kSolveSimd[] = "avx";  // the same intrinsics, VEX-encoded: one-load broadcasts
#elif defined(LRC_SIMD_SSE2)
inline constexpr const char kSolveSimd[] = "sse2";
#elif defined(LRC_SIMD_NEON)
inline constexpr const char kSolveSimd[] = "neon";
#else
inline constexpr const char kSolveSimd[] = "scalar";
#endif

namespace sn {

// One column of cholesky_solve4 (below), forward and back: also the supernodal
// kernel's width-1 runs.
inline void forward4_1(const uint32_t* col, const uint32_t* row, const float* val, uint32_t c, float* x) {
  const uint32_t begin = col[c], end = col[c + 1];
  const F4 y = f4_mul(f4_load(x + 4 * size_t(c)), f4_set1(1.0f / val[begin]));
  f4_store(x + 4 * size_t(c), y);
  for (uint32_t e = begin + 1; e < end; ++e) {
    float* xr = x + 4 * size_t(row[e]);
    f4_store(xr, f4_sub(f4_load(xr), f4_mul(f4_set1(val[e]), y)));
  }
}

inline void backward4_1(const uint32_t* col, const uint32_t* row, const float* val, uint32_t c, float* x) {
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

}  // namespace sn

// Float variant on 4-lane rows (x, y, z, 0), 16-byte aligned: each factor entry is
// one broadcast multiply and one vector subtract, which halves the instruction count
// of the 3-lane scalar form and brings the solve to the factor's bytes-read bound
// (docs/benchmarks.md). One body for the SSE2, NEON and scalar helpers above.
inline void cholesky_solve4(const uint32_t* col, const uint32_t* row, const float* val, uint32_t n,
                            float* x) {
  for (uint32_t c = 0; c < n; ++c) sn::forward4_1(col, row, val, c, x);
  for (uint32_t c = n; c-- > 0;) sn::backward4_1(col, row, val, c, x);
}

// ---------------------------------------------------------------------------------
// Supernodal form of the same substitution. A supernode is a run of consecutive
// columns c0 .. c0+w-1 whose structures nest: column c's rows below its diagonal are
// exactly column c+1's rows (its diagonal included). The CSC values of such a run
// are then a dense trapezoid in column-major order: column c0+j holds its diagonal,
// the w-1-j rows c0+j+1 .. c0+w-1 of the block, then the rows R below the block,
// which every column of the run shares and which are the tail of the last column's
// row list. So a supernode's substitution reads each row index of R once (not w
// times) and loads and stores each x row of R once (not w times). The loader
// derives the partition from the checked CSC arrays (find_supernodes below); no
// file-format change.
//
// Operation order. The forward pass is cholesky_solve4's exactly: every x row gets
// its updates in column order, one broadcast multiply and one subtract each, so it
// gives the same bits. The back pass of a run of width w >= 2 keeps one accumulator
// per column (w independent chains instead of cholesky_solve4's two): first the
// rows R in increasing order, then the block's rows c0+w-1 down to c0+j+1, then the
// multiply by the reciprocal diagonal; a width-1 run is cholesky_solve4's column
// body (two accumulators). So the back pass rounds differently from
// cholesky_solve4's (the last bits of a solution), alike on every target: SSE2,
// NEON and scalar share this order through the f4_* helpers.

// Widest run the kernels take (forward_run4 / backward_run4), and the width at which
// the loader cuts wider nested runs (a cut run still nests). Measured
// (docs/benchmarks.md, lrc-bench-pose --widths): cuts at 2 to 4 are slower, 6 is
// a few % faster than 8 in every case, 12 and 16 no faster (register pressure).
inline constexpr uint32_t kMaxRunWidth = 8;
inline constexpr uint32_t kMaxSupernodeWidth = 6;

// The supernode partition of an n-column factor in the layout above (col[0..n],
// row[0..col[n]) already checked: col increasing, the diagonal first in each
// column, rows increasing and < n). Writes count + 1 entries: first[s] the first
// column of entry s (first[0] = 0, increasing, first[count] = n; room for n + 1)
// and returns count. An entry is a run of at most `max_width` (1 ..
// kMaxRunWidth) nested columns, or, with the flag kColumnGroup, up to
// `max_group` consecutive columns that are each a run of their own (solved by the
// column kernel's loop, one branch per group instead of one per column; 0: no
// groups; n >= 2^31: no groups either, the flag being the top bit).
inline constexpr uint32_t kColumnGroup = 0x80000000u;
inline constexpr uint32_t kMaxGroupColumns = 32;
inline uint32_t entry_begin(uint32_t first) { return first & ~kColumnGroup; }

inline uint32_t find_supernodes(const uint32_t* col, const uint32_t* row, uint32_t n, uint32_t max_width,
                                uint32_t* first, uint32_t max_group = 0) {
  uint32_t count = 0;
  first[0] = 0;
  for (uint32_t c = 1; c < n; ++c) {
    const uint32_t len = col[c + 1] - col[c];
    bool nested = c - first[count] < max_width && col[c] - col[c - 1] == len + 1;
    for (uint32_t k = 0; nested && k < len; ++k) nested = row[col[c - 1] + 1 + k] == row[col[c] + k];
    if (!nested) first[++count] = c;
  }
  first[++count] = n;
  if (max_group == 0 || n >= kColumnGroup) return count;
  uint32_t out = 0;  // in place: entry s is read (first[s], first[s + 1]) before index s + 1 is written
  for (uint32_t s = 0; s < count; ++s) {
    const uint32_t b = first[s];
    if (first[s + 1] - b == 1) {
      if (out > 0 && (first[out - 1] & kColumnGroup) && b - entry_begin(first[out - 1]) < max_group)
        continue;  // joins the group
      first[out++] = b | kColumnGroup;
    } else {
      first[out++] = b;
    }
  }
  first[out] = n;
  return out;
}

namespace sn {

// A run c0 .. c0+W-1: its columns' values v[j] = val + col[c0 + j] (v[j][0] the
// diagonal, v[j][i - j] the block row c0+i, v[j][W - j + t] the shared row r[t]).
// tail[j] = v[j] + W - j: column j's value on shared row r[t] is tail[j][t], so the
// row loops index every column with one 64-bit counter (no per-column 32-bit index
// arithmetic, which the compiler must keep because unsigned sums may wrap).
template <int W>
struct Run {
  const float* v[W];
  const float* tail[W];
  const uint32_t* r;  // the m shared rows below the block
  uint32_t c0;
  size_t m;
  Run(const uint32_t* col, const uint32_t* row, const float* val, uint32_t first) : c0(first) {
    for (int j = 0; j < W; ++j) v[j] = val + col[c0 + uint32_t(j)], tail[j] = v[j] + (W - j);
    const uint32_t t0 = col[c0 + W - 1] + 1;
    r = row + t0, m = col[c0 + W] - t0;
  }
};

// The dense triangle of the forward pass, column by column, y in place.
template <int W>
inline void forward_triangle(const Run<W>& run, F4* y) {
  for (int j = 0; j < W; ++j) {
    y[j] = f4_mul(y[j], f4_set1(1.0f / run.v[j][0]));
    for (int i = j + 1; i < W; ++i) y[i] = f4_sub(y[i], f4_mul(f4_set1(run.v[j][i - j]), y[j]));
  }
}

// The dense triangle of the back pass: a[j] holds x[c0+j] minus the shared rows'
// terms; each a[i], once solved (i from the last down), is subtracted from every
// a[j], j < i (so a[j] takes the block's rows in decreasing order).
template <int W>
inline void backward_triangle(const Run<W>& run, F4* a) {
  for (int i = W; i-- > 0;) {
    a[i] = f4_mul(a[i], f4_set1(1.0f / run.v[i][0]));
    for (int j = 0; j < i; ++j) a[j] = f4_sub(a[j], f4_mul(f4_set1(run.v[j][i - j]), a[i]));
  }
}

#if defined(LRC_SIMD_SSE2) && defined(__AVX__)
// The AVX build's shared-row loops on 8-lane registers, each lane doing exactly the
// 4-lane loop's multiply and subtract in the same order (so the same bits). A pair
// (l, l') of broadcasts is two one-load broadcasts and a blend: three vector
// operations for two entries, not four.
inline __m256 pair_broadcast(const float* lo, const float* hi) {
  return _mm256_blend_ps(_mm256_broadcast_ss(lo), _mm256_broadcast_ss(hi), 0xF0);
}

// Forward, eight shared rows at a time with the lanes as rows (structure of arrays):
// column j's entries of the eight rows are 8 adjacent floats, one plain load and no
// broadcast, and each coordinate of the eight rows takes y[j]'s coordinate (held
// broadcast): per entry a third of a load, multiply and subtract, where the row
// loop spends a broadcast, a multiply and a subtract. The rows' x, y, z lanes get
// the row loop's operations in its order (same bits). The pad lane is carried, not
// updated: the row loop leaves it +0 too (the rows' pads are +0, so is every y[j]'s,
// and +0 - l * (+-0) is +0 for the loader's finite entries). Returns the rows done
// (m rounded down to a multiple of 8).
template <int W>
inline size_t forward_shared_blocks(const Run<W>& run, const F4* y, float* x) {
  alignas(16) float yj[W][4];
  for (int j = 0; j < W; ++j) f4_store(yj[j], y[j]);
  __m256 yb[W][3];
  for (int j = 0; j < W; ++j)
    for (int c = 0; c < 3; ++c) yb[j][c] = _mm256_set1_ps(yj[j][c]);
  size_t t = 0;
  for (; t + 8 <= run.m; t += 8) {
    float* p[8];
    for (int k = 0; k < 8; ++k) p[k] = x + 4 * size_t(run.r[t + size_t(k)]);
    // Register k holds rows k and k + 4 ([x y z pad | x y z pad]); a 4 x 4 transpose
    // in each half gives lanes = rows t .. t+3 | t+4 .. t+7.
    __m256 r[4];
    for (int k = 0; k < 4; ++k)
      r[k] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(p[k])), _mm_load_ps(p[k + 4]), 1);
    const __m256 lo01 = _mm256_unpacklo_ps(r[0], r[1]), hi01 = _mm256_unpackhi_ps(r[0], r[1]);
    const __m256 lo23 = _mm256_unpacklo_ps(r[2], r[3]), hi23 = _mm256_unpackhi_ps(r[2], r[3]);
    __m256 cx = _mm256_shuffle_ps(lo01, lo23, 0x44), cy = _mm256_shuffle_ps(lo01, lo23, 0xEE);
    __m256 cz = _mm256_shuffle_ps(hi01, hi23, 0x44);
    const __m256 pad = _mm256_shuffle_ps(hi01, hi23, 0xEE);
    for (int j = 0; j < W; ++j) {
      const __m256 l = _mm256_loadu_ps(run.tail[j] + t);
      cx = _mm256_sub_ps(cx, _mm256_mul_ps(l, yb[j][0]));
      cy = _mm256_sub_ps(cy, _mm256_mul_ps(l, yb[j][1]));
      cz = _mm256_sub_ps(cz, _mm256_mul_ps(l, yb[j][2]));
    }
    const __m256 xy_lo = _mm256_unpacklo_ps(cx, cy), xy_hi = _mm256_unpackhi_ps(cx, cy);
    const __m256 zp_lo = _mm256_unpacklo_ps(cz, pad), zp_hi = _mm256_unpackhi_ps(cz, pad);
    r[0] = _mm256_shuffle_ps(xy_lo, zp_lo, 0x44), r[1] = _mm256_shuffle_ps(xy_lo, zp_lo, 0xEE);
    r[2] = _mm256_shuffle_ps(xy_hi, zp_hi, 0x44), r[3] = _mm256_shuffle_ps(xy_hi, zp_hi, 0xEE);
    for (int k = 0; k < 4; ++k)
      _mm_store_ps(p[k], _mm256_castps256_ps128(r[k])),
          _mm_store_ps(p[k + 4], _mm256_extractf128_ps(r[k], 1));
  }
  return t;
}

// Back: the accumulators two columns to a register, [a[j] | a[j+1]], against the row
// broadcast to both halves; an odd W's last column keeps its 4-lane accumulator.
template <int W>
inline void backward_shared_pairs(const Run<W>& run, const float* x, F4* a) {
  constexpr int P = W / 2;
  __m256 acc[P];
  for (int p = 0; p < P; ++p)
    acc[p] = _mm256_insertf128_ps(_mm256_castps128_ps256(a[2 * p]), a[2 * p + 1], 1);
  F4 last = a[W - 1];
  for (size_t t = 0; t < run.m; ++t) {
    const float* xr = x + 4 * size_t(run.r[t]);
    const __m256 x2 = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(xr));
    for (int p = 0; p < P; ++p)
      acc[p] = _mm256_sub_ps(acc[p],
                             _mm256_mul_ps(pair_broadcast(run.tail[2 * p] + t, run.tail[2 * p + 1] + t), x2));
    if constexpr (W % 2 == 1)
      last = f4_sub(last, f4_mul(f4_set1(run.tail[W - 1][t]), _mm256_castps256_ps128(x2)));
  }
  for (int p = 0; p < P; ++p)
    a[2 * p] = _mm256_castps256_ps128(acc[p]), a[2 * p + 1] = _mm256_extractf128_ps(acc[p], 1);
  if constexpr (W % 2 == 1) a[W - 1] = last;
}
#endif

// Runs of width W >= 2 on 4-lane rows: per shared row one load, W broadcast
// updates, one store (forward); W accumulators, one load per shared row (back).
template <int W>
inline void forward4(const Run<W>& run, float* x) {
  F4 y[W];
  for (int j = 0; j < W; ++j) y[j] = f4_load(x + 4 * size_t(run.c0 + uint32_t(j)));
  forward_triangle(run, y);
  for (int j = 0; j < W; ++j) f4_store(x + 4 * size_t(run.c0 + uint32_t(j)), y[j]);
  size_t t0 = 0;
#if defined(LRC_SIMD_SSE2) && defined(__AVX__)
  t0 = forward_shared_blocks(run, y, x);  // the last m mod 8 rows below (a pair loop there timed no faster)
#endif
  for (size_t t = t0; t < run.m; ++t) {
    float* xr = x + 4 * size_t(run.r[t]);
    F4 a = f4_load(xr);
    for (int j = 0; j < W; ++j) a = f4_sub(a, f4_mul(f4_set1(run.tail[j][t]), y[j]));
    f4_store(xr, a);
  }
}

template <int W>
inline void backward4(const Run<W>& run, float* x) {
  F4 a[W];
  for (int j = 0; j < W; ++j) a[j] = f4_load(x + 4 * size_t(run.c0 + uint32_t(j)));
#if defined(LRC_SIMD_SSE2) && defined(__AVX__)
  backward_shared_pairs(run, x, a);
#else
  for (size_t t = 0; t < run.m; ++t) {
    const F4 xr = f4_load(x + 4 * size_t(run.r[t]));
    for (int j = 0; j < W; ++j) a[j] = f4_sub(a[j], f4_mul(f4_set1(run.tail[j][t]), xr));
  }
#endif
  backward_triangle(run, a);
  for (int j = 0; j < W; ++j) f4_store(x + 4 * size_t(run.c0 + uint32_t(j)), a[j]);
}

template <int W>
inline void forward_w(const uint32_t* col, const uint32_t* row, const float* val, uint32_t c0, float* x) {
  forward4(Run<W>(col, row, val, c0), x);
}

template <int W>
inline void backward_w(const uint32_t* col, const uint32_t* row, const float* val, uint32_t c0, float* x) {
  backward4(Run<W>(col, row, val, c0), x);
}

}  // namespace sn

// One run's forward / back substitution, by its width (1 .. kMaxRunWidth).
inline void forward_run4(const uint32_t* col, const uint32_t* row, const float* val, uint32_t c0,
                         uint32_t width, float* x) {
  static_assert(kMaxRunWidth == 8 && kMaxSupernodeWidth <= kMaxRunWidth,
                "the switches below cover widths 1 .. 8");
  switch (width) {
    case 1:
      sn::forward4_1(col, row, val, c0, x);
      break;
    case 2:
      sn::forward_w<2>(col, row, val, c0, x);
      break;
    case 3:
      sn::forward_w<3>(col, row, val, c0, x);
      break;
    case 4:
      sn::forward_w<4>(col, row, val, c0, x);
      break;
    case 5:
      sn::forward_w<5>(col, row, val, c0, x);
      break;
    case 6:
      sn::forward_w<6>(col, row, val, c0, x);
      break;
    case 7:
      sn::forward_w<7>(col, row, val, c0, x);
      break;
    default:
      sn::forward_w<8>(col, row, val, c0, x);
      break;  // find_supernodes() makes no wider run
  }
}

inline void backward_run4(const uint32_t* col, const uint32_t* row, const float* val, uint32_t c0,
                          uint32_t width, float* x) {
  switch (width) {
    case 1:
      sn::backward4_1(col, row, val, c0, x);
      break;
    case 2:
      sn::backward_w<2>(col, row, val, c0, x);
      break;
    case 3:
      sn::backward_w<3>(col, row, val, c0, x);
      break;
    case 4:
      sn::backward_w<4>(col, row, val, c0, x);
      break;
    case 5:
      sn::backward_w<5>(col, row, val, c0, x);
      break;
    case 6:
      sn::backward_w<6>(col, row, val, c0, x);
      break;
    case 7:
      sn::backward_w<7>(col, row, val, c0, x);
      break;
    default:
      sn::backward_w<8>(col, row, val, c0, x);
      break;
  }
}

// Entry s of a partition (a run, or a group of width-1 runs), forward / back.
inline void forward_entry4(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                           uint32_t s, float* x) {
  const uint32_t c0 = entry_begin(first[s]), c1 = entry_begin(first[s + 1]);
  if (first[s] & kColumnGroup)
    for (uint32_t c = c0; c < c1; ++c) sn::forward4_1(col, row, val, c, x);
  else
    forward_run4(col, row, val, c0, c1 - c0, x);
}

inline void backward_entry4(const uint32_t* col, const uint32_t* row, const float* val, const uint32_t* first,
                            uint32_t s, float* x) {
  const uint32_t c0 = entry_begin(first[s]), c1 = entry_begin(first[s + 1]);
  if (first[s] & kColumnGroup)
    for (uint32_t c = c1; c-- > c0;) sn::backward4_1(col, row, val, c, x);
  else
    backward_run4(col, row, val, c0, c1 - c0, x);
}

// The double (3-lane scalar) substitution by the same partition: cholesky_solve3's
// operations run by run, in the float kernel's order (forward: cholesky_solve3's
// bits; back: shared rows, then the block's rows from the last, then the diagonal).
namespace sn {

template <class T, int W>
inline void forward3(const uint32_t* col, const uint32_t* row, const T* val, uint32_t c0, T* x) {
  const T* v[W];
  T y[W][3];
  for (int j = 0; j < W; ++j) {
    v[j] = val + col[c0 + uint32_t(j)];
    for (int i = 0; i < 3; ++i) y[j][i] = x[3 * size_t(c0 + uint32_t(j)) + size_t(i)];
  }
  for (int j = 0; j < W; ++j) {
    const T inv = T(1) / v[j][0];
    for (int i = 0; i < 3; ++i) y[j][i] = y[j][i] * inv;
    for (int k = j + 1; k < W; ++k) {
      const T l = v[j][k - j];
      for (int i = 0; i < 3; ++i) y[k][i] -= l * y[j][i];
    }
  }
  for (int j = 0; j < W; ++j)
    for (int i = 0; i < 3; ++i) x[3 * size_t(c0 + uint32_t(j)) + size_t(i)] = y[j][i];
  const uint32_t t0 = col[c0 + W - 1] + 1, m = col[c0 + W] - t0;
  const uint32_t* r = row + t0;
  for (uint32_t t = 0; t < m; ++t) {
    T* xr = x + 3 * size_t(r[t]);
    T a0 = xr[0], a1 = xr[1], a2 = xr[2];
    for (int j = 0; j < W; ++j) {
      const T l = v[j][uint32_t(W - j) + t];
      a0 -= l * y[j][0], a1 -= l * y[j][1], a2 -= l * y[j][2];
    }
    xr[0] = a0, xr[1] = a1, xr[2] = a2;
  }
}

template <class T, int W>
inline void backward3(const uint32_t* col, const uint32_t* row, const T* val, uint32_t c0, T* x) {
  const T* v[W];
  T a[W][3];
  for (int j = 0; j < W; ++j) {
    v[j] = val + col[c0 + uint32_t(j)];
    for (int i = 0; i < 3; ++i) a[j][i] = x[3 * size_t(c0 + uint32_t(j)) + size_t(i)];
  }
  const uint32_t t0 = col[c0 + W - 1] + 1, m = col[c0 + W] - t0;
  const uint32_t* r = row + t0;
  for (uint32_t t = 0; t < m; ++t) {
    const T* xr = x + 3 * size_t(r[t]);
    const T x0 = xr[0], x1 = xr[1], x2 = xr[2];
    for (int j = 0; j < W; ++j) {
      const T l = v[j][uint32_t(W - j) + t];
      a[j][0] -= l * x0, a[j][1] -= l * x1, a[j][2] -= l * x2;
    }
  }
  for (int k = W; k-- > 0;) {
    const T inv = T(1) / v[k][0];
    for (int i = 0; i < 3; ++i) a[k][i] = a[k][i] * inv;
    for (int j = 0; j < k; ++j) {
      const T l = v[j][k - j];
      for (int i = 0; i < 3; ++i) a[j][i] -= l * a[k][i];
    }
  }
  for (int j = 0; j < W; ++j)
    for (int i = 0; i < 3; ++i) x[3 * size_t(c0 + uint32_t(j)) + size_t(i)] = a[j][i];
}

template <class T>
inline void forward_entry3(const uint32_t* col, const uint32_t* row, const T* val, const uint32_t* first,
                           uint32_t s, T* x) {
  const uint32_t c0 = entry_begin(first[s]), c1 = entry_begin(first[s + 1]);
  if (first[s] & kColumnGroup) {
    for (uint32_t c = c0; c < c1; ++c) forward3_1(col, row, val, c, x);
    return;
  }
  switch (c1 - c0) {
    case 1:
      forward3_1(col, row, val, c0, x);
      break;
    case 2:
      forward3<T, 2>(col, row, val, c0, x);
      break;
    case 3:
      forward3<T, 3>(col, row, val, c0, x);
      break;
    case 4:
      forward3<T, 4>(col, row, val, c0, x);
      break;
    case 5:
      forward3<T, 5>(col, row, val, c0, x);
      break;
    case 6:
      forward3<T, 6>(col, row, val, c0, x);
      break;
    case 7:
      forward3<T, 7>(col, row, val, c0, x);
      break;
    default:
      forward3<T, 8>(col, row, val, c0, x);
      break;  // find_supernodes() makes no wider run
  }
}

template <class T>
inline void backward_entry3(const uint32_t* col, const uint32_t* row, const T* val, const uint32_t* first,
                            uint32_t s, T* x) {
  const uint32_t c0 = entry_begin(first[s]), c1 = entry_begin(first[s + 1]);
  if (first[s] & kColumnGroup) {
    for (uint32_t c = c1; c-- > c0;) backward3_1(col, row, val, c, x);
    return;
  }
  switch (c1 - c0) {
    case 1:
      backward3_1(col, row, val, c0, x);
      break;
    case 2:
      backward3<T, 2>(col, row, val, c0, x);
      break;
    case 3:
      backward3<T, 3>(col, row, val, c0, x);
      break;
    case 4:
      backward3<T, 4>(col, row, val, c0, x);
      break;
    case 5:
      backward3<T, 5>(col, row, val, c0, x);
      break;
    case 6:
      backward3<T, 6>(col, row, val, c0, x);
      break;
    case 7:
      backward3<T, 7>(col, row, val, c0, x);
      break;
    default:
      backward3<T, 8>(col, row, val, c0, x);
      break;
  }
}

}  // namespace sn

template <class T>
void cholesky_solve3_supernodal(const uint32_t* col, const uint32_t* row, const T* val, const uint32_t* first,
                                uint32_t count, T* x) {
  for (uint32_t s = 0; s < count; ++s) sn::forward_entry3(col, row, val, first, s, x);
  for (uint32_t s = count; s-- > 0;) sn::backward_entry3(col, row, val, first, s, x);
}

// The substitution by supernodes: `first[0..count]` from find_supernodes() on the
// same col / row arrays (n = entry_begin(first[count])). With every column its own
// run it runs cholesky_solve4's operations exactly.
inline void cholesky_solve4_supernodal(const uint32_t* col, const uint32_t* row, const float* val,
                                       const uint32_t* first, uint32_t count, float* x) {
  for (uint32_t s = 0; s < count; ++s) forward_entry4(col, row, val, first, s, x);
  for (uint32_t s = count; s-- > 0;) backward_entry4(col, row, val, first, s, x);
}

}  // namespace LRC_SOLVE_ISA_NAMESPACE
}  // namespace lrc::detail
