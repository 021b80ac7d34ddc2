// A lower-triangular factor in the runtime's layout (CSC, diagonal first, rows
// increasing) and the double-precision substitution of it that the float kernels
// are checked against (test_solve_kernel.cpp, test_supernodes.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lrc::test {

struct Factor {
  uint32_t n = 0;
  std::vector<uint32_t> col, row;
  std::vector<float> val;
};

// L L^T z = b in double on the same float entries, in place on `x` (3 per row).
inline void double_substitution(const Factor& f, std::vector<double>& x) {
  const size_t n = f.n;
  for (size_t c = 0; c < n; ++c) {
    for (size_t i = 0; i < 3; ++i) x[3 * c + i] /= double(f.val[f.col[c]]);
    for (uint32_t e = f.col[c] + 1; e < f.col[c + 1]; ++e)
      for (size_t i = 0; i < 3; ++i) x[3 * size_t(f.row[e]) + i] -= double(f.val[e]) * x[3 * c + i];
  }
  for (size_t c = n; c-- > 0;) {
    for (uint32_t e = f.col[c] + 1; e < f.col[c + 1]; ++e)
      for (size_t i = 0; i < 3; ++i) x[3 * c + i] -= double(f.val[e]) * x[3 * size_t(f.row[e]) + i];
    for (size_t i = 0; i < 3; ++i) x[3 * c + i] /= double(f.val[f.col[c]]);
  }
}

}  // namespace lrc::test
