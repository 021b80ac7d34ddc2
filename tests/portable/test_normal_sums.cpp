// normalize_sums4() (runtime/src/normal_sums.hpp), the last step of every posed
// frame's welded normals, makes four normal sums unit at a time in SSE2. It must give
// normalize_sum()'s bits, the scalar form every target runs, for every input: sums
// of any scale, degenerate (zero) sums, denormal, huge and non-finite components, the
// lists' tails (not a multiple of four) and scattered indices.
#include "normal_sums.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

using lrc::detail::normalize_sum;
using lrc::detail::normalize_sums4;

namespace {

// Equal bits, or both NaN (a NaN's payload may depend on which operand the compiler
// put first in a commutative scalar operation).
bool same_float(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

TEST_CASE("normal sums: normalize_sums4 gives normalize_sum's bits, four sums at a time and in the tail") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> exponent(-40, 40);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const float special[] = {0.0f, -0.0f, 1e-45f, -1e-39f, 3e38f, -3.4e38f, inf, -inf, nan};
  const uint32_t vertices = 1003;
  std::vector<float> sums(4 * size_t(vertices));
  for (uint32_t v = 0; v < vertices; ++v) {
    const float scale = std::ldexp(1.0f, exponent(rng));  // any mesh scale
    for (int i = 0; i < 3; ++i) sums[4 * size_t(v) + size_t(i)] = unit(rng) * scale;
    sums[4 * size_t(v) + 3] = 0;
    if (v % 7 == 3) sums[4 * size_t(v) + size_t(v % 3)] = special[(v / 7) % 9];  // one special component
    if (v % 53 == 0)
      sums[4 * size_t(v)] = sums[4 * size_t(v) + 1] = sums[4 * size_t(v) + 2] = 0;  // a zero-area fan
  }
  // Every other vertex, then a few more: scattered indices, and a count that is not a multiple of 4.
  std::vector<uint32_t> which;
  for (uint32_t v = 0; v < vertices; v += 2) which.push_back(v);
  for (uint32_t v = 1; v < 10; v += 2) which.push_back(v);
  std::sort(which.begin(), which.end());
  REQUIRE(which.size() % 4 != 0);

  std::vector<float> expected = sums, got = sums;
  for (uint32_t v : which) normalize_sum(&expected[4 * size_t(v)]);
  normalize_sums4(got.data(), which.data(), uint32_t(which.size()));
  size_t differ = 0, unit_length = 0, zeros = 0;
  for (uint32_t v = 0; v < vertices; ++v)
    for (int i = 0; i < 4; ++i)
      differ += !same_float(got[4 * size_t(v) + size_t(i)], expected[4 * size_t(v) + size_t(i)]);
  for (uint32_t v : which) {
    const float* n = &got[4 * size_t(v)];
    const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
    unit_length += std::fabs(len - 1.0) < 1e-6;
    zeros += n[0] == 0 && n[1] == 0 && n[2] == 0;
    CHECK(n[3] == 0.0f);
  }
  CHECK(differ == 0);
  // The inputs reach both outcomes: unit normals, and zero for degenerate or infinite sums.
  CHECK(unit_length > which.size() * 3 / 4);
  CHECK(zeros > 5);
}
