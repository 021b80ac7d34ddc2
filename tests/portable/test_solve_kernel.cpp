// The float substitution kernel (runtime/src/cholesky_solve.hpp: SSE2 on x86, NEON
// on AArch64 and NEON-enabled 32-bit ARM, scalar elsewhere) against a double
// precision substitution of the same factor, and the build-time check that each
// target compiles the kernel meant for it. Runtime only: the cross builds run it
// under qemu-user (scripts/cross-arm.sh).
#include "cholesky_solve.hpp"
#include "factor.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace {

using lrc::test::double_substitution;
using lrc::test::Factor;

constexpr bool same(const char* a, const char* b) { return *a == *b && (*a == 0 || same(a + 1, b + 1)); }

// The kernel each target must get; a guard in cholesky_solve.hpp that stops matching
// its target fails the build here rather than silently falling back to scalar.
#if defined(LRC_NO_SIMD)
static_assert(same(lrc::detail::kSolveSimd, "scalar"), "LRC_NO_SIMD builds use the scalar kernel");
#elif defined(__x86_64__) || defined(_M_X64) || defined(__SSE2__)
static_assert(same(lrc::detail::kSolveSimd, "sse2") || same(lrc::detail::kSolveSimd, "avx"),
              "x86 builds must use the SSE2 kernel (VEX-encoded where the build targets AVX)");
#elif defined(__ARM_NEON) || defined(_M_ARM64)
static_assert(same(lrc::detail::kSolveSimd, "neon"), "AArch64 and NEON builds must use the NEON kernel");
#else
static_assert(same(lrc::detail::kSolveSimd, "scalar"), "targets without SSE2 or NEON use the scalar kernel");
#endif

// The Cholesky factor of a 2D grid Laplacian plus a diagonal shift,
// computed densely in double and rounded to float; fill-in makes the columns long
// enough to exercise both accumulators and the odd tail of the back substitution.
Factor grid_factor(int side) {
  const int n = side * side;
  std::vector<double> a(size_t(n) * size_t(n), 0.0);
  auto at = [&](int i, int j) -> double& { return a[size_t(i) * size_t(n) + size_t(j)]; };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int v = y * side + x;
      at(v, v) = 4.5;
      if (x + 1 < side) at(v, v + 1) = at(v + 1, v) = -1.0;
      if (y + 1 < side) at(v, v + side) = at(v + side, v) = -1.0;
    }
  for (int j = 0; j < n; ++j) {  // in place: the lower triangle becomes L
    at(j, j) = std::sqrt(at(j, j));
    for (int i = j + 1; i < n; ++i) at(i, j) /= at(j, j);
    for (int k = j + 1; k < n; ++k)
      for (int i = k; i < n; ++i) at(i, k) -= at(i, j) * at(k, j);
  }
  Factor f;
  f.n = uint32_t(n);
  f.col.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i)
      if (i == j || std::fabs(at(i, j)) > 1e-12)
        f.row.push_back(uint32_t(i)), f.val.push_back(float(at(i, j)));
    f.col.push_back(uint32_t(f.row.size()));
  }
  return f;
}

}  // namespace

TEST_CASE("solve kernel: the float 4-lane substitution matches a double substitution of the same factor") {
  const Factor f = grid_factor(12);
  const size_t n = f.n;
  float* x = static_cast<float*>(std::aligned_alloc(16, 16 * n));
  REQUIRE(x != nullptr);
  std::vector<double> ref(3 * n);
  for (size_t v = 0; v < n; ++v)
    for (size_t i = 0; i < 3; ++i) {
      x[4 * v + i] = float(std::sin(0.37 * double(v) + 1.3 * double(i)));
      ref[3 * v + i] = double(x[4 * v + i]);
    }
  for (size_t v = 0; v < n; ++v) x[4 * v + 3] = 0.0f;

  lrc::detail::cholesky_solve4(f.col.data(), f.row.data(), f.val.data(), f.n, x);
  double_substitution(f, ref);  // the same substitutions in double on the same float factor entries
  double worst = 0, scale = 0, pad = 0;
  for (size_t v = 0; v < n; ++v) {
    for (size_t i = 0; i < 3; ++i) {
      worst = std::max(worst, std::fabs(double(x[4 * v + i]) - ref[3 * v + i]));
      scale = std::max(scale, std::fabs(ref[3 * v + i]));
    }
    pad = std::max(pad, double(std::fabs(x[4 * v + 3])));
  }
  std::free(x);
  MESSAGE("solve kernel: " << lrc::detail::kSolveSimd << ", " << n << " columns, " << f.row.size()
                           << " factor entries, max |float - double| = " << worst << " (solution up to "
                           << scale << ")");
  CHECK(scale > 0.1);
  CHECK(worst <= 1e-5 * scale);
  CHECK(pad == 0.0);  // the padding lane stays zero
}
