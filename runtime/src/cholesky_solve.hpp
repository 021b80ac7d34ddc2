// Forward and back substitution with a baked Cholesky factor (L L^T = A), three
// right-hand sides interleaved (x, y, z of each vertex), in place. The factor is
// CSC with the diagonal first in each column and strictly increasing rows below
// it (checked by the loader). Both passes stream the factor once, column by
// column: the solve's cost is the bytes of the factor read twice.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lrc::detail {

template <class T>
void cholesky_solve3(const uint32_t* col, const uint32_t* row, const T* val, uint32_t n, T* x) {
  // L y = b: column-oriented, each solved entry is scattered into the rows below.
  for (uint32_t c = 0; c < n; ++c) {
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
  // L^T z = y: column c of L is row c of L^T, a gather of the entries already solved.
  // Two accumulator sets halve the multiply-add latency chain.
  for (uint32_t c = n; c-- > 0;) {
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
    x[3 * size_t(c)] = (a0 + b0) * inv, x[3 * size_t(c) + 1] = (a1 + b1) * inv, x[3 * size_t(c) + 2] = (a2 + b2) * inv;
  }
}

}  // namespace lrc::detail
