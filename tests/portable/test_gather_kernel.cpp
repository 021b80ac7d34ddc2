// The gather of finish() (runtime/src/gather_kernel.hpp): add_displacements4_simd
// against add_displacements4_scalar, bit for bit over every position and the padding
// float: scattered slots (the 16-byte SIMD store covers the next slot's x), signed
// zeros, denormal and large values, and NaN in the rows' unused fourth lanes, which
// must not reach any position.
#include "gather_kernel.hpp"

#include <doctest/doctest.h>

#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

TEST_CASE("gather: add_displacements4_simd gives the scalar form's bits") {
#if defined(LRC_SIMD_SSE2)
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const uint32_t slots = 1001, count = 700;
  const float special[] = {0.0f, -0.0f, 1e-42f, -1e-40f, 3e30f, -2e-20f};
  std::vector<float> positions(3 * size_t(slots) + 1);
  for (size_t i = 0; i < positions.size(); ++i)
    positions[i] = i % 11 == 4 ? special[(i / 11) % 6] : unit(rng) * 4.0f;
  positions.back() = 0.0f;  // the padding float finish() keeps after the last slot
  std::vector<uint32_t> slot(slots);
  std::iota(slot.begin(), slot.end(), 0u);
  std::shuffle(slot.begin(), slot.end(), rng);
  slot.resize(count);   // distinct, as a ROI's slots are
  slot[0] = slots - 1;  // the last slot: the SIMD store reaches the padding float
  alignas(16) static float x[4 * 700];
  for (uint32_t k = 0; k < count; ++k) {
    for (int i = 0; i < 3; ++i)
      x[4 * k + uint32_t(i)] = k % 9 == 2 ? special[(k + uint32_t(i)) % 6] : unit(rng);
    x[4 * k + 3] = std::numeric_limits<float>::quiet_NaN();
  }
  std::vector<float> scalar = positions, simd = positions;
  lrc::detail::add_displacements4_scalar(scalar.data(), slot.data(), x, count);
  lrc::detail::add_displacements4_simd(simd.data(), slot.data(), x, count);
  CHECK(std::memcmp(scalar.data(), simd.data(), scalar.size() * sizeof(float)) == 0);
  CHECK(scalar != positions);  // something moved
  CHECK(std::none_of(simd.begin(), simd.end(), [](float v) { return std::isnan(v); }));
#else
  lrc::test::skip("no SIMD form in this build");
#endif
}
