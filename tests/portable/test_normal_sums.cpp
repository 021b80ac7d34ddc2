// The normals' kernels (runtime/src/normal_sums.hpp), each SIMD form against its
// scalar form, bit for bit. normalize_sums4_simd makes four normal sums unit at a time:
// for every input (sums of any scale, degenerate (zero) sums, denormal, huge and
// non-finite components, the lists' tails (not a multiple of four) and scattered
// indices). add_face_product4_simd adds a face's product to its corners' sums: random
// and degenerate faces, corners that share a sum, positions of any scale.
#include "normal_sums.hpp"

#include <doctest/doctest.h>

#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

// Equal bits, or both NaN (a NaN's payload may depend on which operand the compiler
// put first in a commutative scalar operation).
bool same_float(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

TEST_CASE(
    "normal sums: normalize_sums4_simd gives the scalar form's bits, four sums at a time and in the tail") {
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
  lrc::detail::normalize_sums4_scalar(expected.data(), which.data(), uint32_t(which.size()));
#if defined(LRC_SIMD_SSE2)
  lrc::detail::normalize_sums4_simd(got.data(), which.data(), uint32_t(which.size()));
#else
  lrc::test::skip("no SIMD form in this build; the scalar form's outcomes alone");
  got = expected;
#endif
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

TEST_CASE("normal sums: add_face_product4_simd gives the scalar form's bits") {
#if defined(LRC_SIMD_SSE2)
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> exponent(-30, 30);
  const uint32_t slots = 257, sums = 61, faces = 2000;
  std::uniform_int_distribution<uint32_t> slot(0, slots - 1), sum(0, sums - 1);
  std::vector<float> positions(3 * size_t(slots) + 1);  // + the padding float the SIMD form reads
  for (uint32_t v = 0; v < slots; ++v) {
    const float scale = std::ldexp(1.0f, exponent(rng));
    for (int i = 0; i < 3; ++i) positions[3 * size_t(v) + size_t(i)] = unit(rng) * scale;
  }
  positions[3 * size_t(slots)] = 0.0f;
  positions[3] = positions[0], positions[4] = positions[1], positions[5] = positions[2];  // slots 0, 1 equal
  alignas(16) static float scalar[4 * 61], simd[4 * 61];
  for (uint32_t k = 0; k < sums; ++k)
    for (int i = 0; i < 4; ++i) scalar[4 * k + uint32_t(i)] = i < 3 ? unit(rng) : 0.0f;
  std::memcpy(simd, scalar, sizeof scalar);
  for (uint32_t f = 0; f < faces; ++f) {
    uint32_t c[3] = {slot(rng), slot(rng), slot(rng)};
    if (f % 17 == 0) c[0] = 0, c[1] = 1;  // a degenerate face (two equal corners)
    uint32_t t[3] = {sum(rng), sum(rng), sum(rng)};
    if (f % 5 == 0) t[1] = t[0];  // two corners in one normal group
    const float* p[3] = {&positions[3 * size_t(c[0])], &positions[3 * size_t(c[1])],
                         &positions[3 * size_t(c[2])]};
    lrc::detail::add_face_product4_scalar(p[0], p[1], p[2], scalar + 4 * t[0], scalar + 4 * t[1],
                                          scalar + 4 * t[2]);
    lrc::detail::add_face_product4_simd(p[0], p[1], p[2], simd + 4 * t[0], simd + 4 * t[1], simd + 4 * t[2]);
  }
  CHECK(std::memcmp(scalar, simd, sizeof scalar) == 0);
  size_t nonzero = 0;
  for (uint32_t k = 0; k < sums; ++k) {
    nonzero += scalar[4 * k] != 0.0f;
    CHECK(scalar[4 * k + 3] == 0.0f);
  }
  CHECK(nonzero == sums);
#else
  lrc::test::skip("no SIMD form in this build");
#endif
}
