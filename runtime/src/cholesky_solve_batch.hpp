// The float substitution of cholesky_solve4 for B instances of one ROI at once:
// one read of each factor entry (row index and value) serves the 3 B right-hand
// sides of B displacement vectors, each in its own workspace (x[b], 4-lane rows,
// 16-byte aligned). Per lane it runs cholesky_solve4's operations in the same
// order, so every instance gets exactly the bits of its own cholesky_solve4 call.
// The factor is streamed twice per batch instead of twice per instance.
#pragma once

#include "cholesky_solve.hpp"

namespace lrc::detail {

template <int B>
void cholesky_solve4_batch(const uint32_t* col, const uint32_t* row, const float* val, uint32_t n, float* const* x) {
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t begin = col[c], end = col[c + 1];
    const F4 inv = f4_set1(1.0f / val[begin]);
    F4 y[B];
    for (int b = 0; b < B; ++b) f4_store(x[b] + 4 * size_t(c), y[b] = f4_mul(f4_load(x[b] + 4 * size_t(c)), inv));
    for (uint32_t e = begin + 1; e < end; ++e) {
      const size_t r = 4 * size_t(row[e]);
      const F4 l = f4_set1(val[e]);
      for (int b = 0; b < B; ++b) f4_store(x[b] + r, f4_sub(f4_load(x[b] + r), f4_mul(l, y[b])));
    }
  }
  for (uint32_t c = n; c-- > 0;) {
    const uint32_t begin = col[c], end = col[c + 1];
    F4 a[B], s[B];
    for (int b = 0; b < B; ++b) a[b] = f4_load(x[b] + 4 * size_t(c)), s[b] = f4_zero();
    uint32_t e = begin + 1;
    for (; e + 1 < end; e += 2) {  // two accumulators, as cholesky_solve4
      const size_t r0 = 4 * size_t(row[e]), r1 = 4 * size_t(row[e + 1]);
      const F4 l0 = f4_set1(val[e]), l1 = f4_set1(val[e + 1]);
      for (int b = 0; b < B; ++b) {
        a[b] = f4_sub(a[b], f4_mul(l0, f4_load(x[b] + r0)));
        s[b] = f4_sub(s[b], f4_mul(l1, f4_load(x[b] + r1)));
      }
    }
    if (e < end) {
      const size_t r0 = 4 * size_t(row[e]);
      const F4 l0 = f4_set1(val[e]);
      for (int b = 0; b < B; ++b) a[b] = f4_sub(a[b], f4_mul(l0, f4_load(x[b] + r0)));
    }
    const F4 inv = f4_set1(1.0f / val[begin]);
    for (int b = 0; b < B; ++b) f4_store(x[b] + 4 * size_t(c), f4_mul(f4_add(a[b], s[b]), inv));
  }
}

// Any count: batches of 8, 4, 2 and 1.
inline void cholesky_solve4_many(const uint32_t* col, const uint32_t* row, const float* val, uint32_t n, float* const* x,
                                 uint32_t count) {
  uint32_t k = 0;
  for (; k + 8 <= count; k += 8) cholesky_solve4_batch<8>(col, row, val, n, x + k);
  if (k + 4 <= count) cholesky_solve4_batch<4>(col, row, val, n, x + k), k += 4;
  if (k + 2 <= count) cholesky_solve4_batch<2>(col, row, val, n, x + k), k += 2;
  if (k < count) cholesky_solve4(col, row, val, n, x[k]);
}

}  // namespace lrc::detail
