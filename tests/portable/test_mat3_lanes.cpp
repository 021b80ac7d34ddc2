// The four-lane 3x3 float matrices (mat3_lanes.hpp) against the scalar forms they
// stand for (mat3.hpp), bit for bit, lane by lane: polar_rotation_lanes on matrices that
// converge in few or many steps, fail (zero, singular, non-finite) or run all 16
// steps, mixed in one call so that a lane that stops early sits beside lanes that go
// on; mul() and cofactor() through the Lanes4 scalar. pose_job.cpp's blend() and
// arap_refine.hpp's start_rotations() run these on x86 and the scalar forms
// elsewhere: this is what keeps x86's bits the scalar code's.
#include "mat3_lanes.hpp"

#include <doctest/doctest.h>

#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#if defined(LRC_SIMD_SSE2)
namespace {

using lrc::detail::Mat3;

bool same_bits(const Mat3<float>& a, const Mat3<float>& b) { return std::memcmp(a.m, b.m, sizeof a.m) == 0; }

// Matrices of every kind the blend makes and a few it must survive.
std::vector<Mat3<float>> sample_matrices(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<Mat3<float>> out;
  const auto random = [&](float spread) {
    Mat3<float> m = Mat3<float>::identity();
    for (float& v : m.m) v += spread * unit(rng);
    return m;
  };
  for (int i = 0; i < 200; ++i) out.push_back(random(0.01f));  // near rotations: one or two steps
  for (int i = 0; i < 200; ++i) out.push_back(random(0.6f));   // blended frames far from a rotation
  for (int i = 0; i < 100; ++i) {                              // any matrix, any scale
    Mat3<float> m;
    const float scale = std::pow(10.0f, 6.0f * unit(rng));
    for (float& v : m.m) v = scale * unit(rng);
    out.push_back(m);
  }
  Mat3<float> zero{};
  out.push_back(zero);
  Mat3<float> singular = random(0.3f);
  for (int c = 0; c < 3; ++c) singular(2, c) = 0;  // rank 2, det exactly 0
  out.push_back(singular);
  Mat3<float> rank2 = random(0.3f);
  for (int c = 0; c < 3; ++c)
    rank2(2, c) = rank2(0, c) + rank2(1, c);  // rank 2 up to rounding: may or may not fail
  out.push_back(rank2);
  Mat3<float> flat{};
  flat(0, 0) = 1, flat(1, 1) = 1, flat(2, 2) = 1e-20f;  // det below the float floor
  out.push_back(flat);
  Mat3<float> nan = random(0.1f);
  nan(1, 2) = std::numeric_limits<float>::quiet_NaN();
  out.push_back(nan);
  Mat3<float> inf = random(0.1f);
  inf(0, 1) = std::numeric_limits<float>::infinity();
  out.push_back(inf);
  Mat3<float> huge = random(0.1f);
  for (float& v : huge.m) v *= 3e38f;  // |X|^2 overflows
  out.push_back(huge);
  Mat3<float> mirror = random(0.05f);
  for (int c = 0; c < 3; ++c) mirror(0, c) = -mirror(0, c);  // det < 0: converges to a reflection
  out.push_back(mirror);
  Mat3<float> slow{};
  slow(0, 0) = 1e4f, slow(1, 1) = 1, slow(2, 2) = 1e-4f;  // ill-conditioned: many steps
  out.push_back(slow);
  std::shuffle(out.begin(), out.end(), rng);  // every kind beside every other in some group of four
  return out;
}

}  // namespace

TEST_CASE(
    "mat3 lanes: polar_rotation_lanes gives each lane polar_rotation<float>'s bits, including its failures") {
  for (uint32_t seed : {1u, 2u, 3u}) {
    std::vector<Mat3<float>> in = sample_matrices(seed);
    while (in.size() % 4) in.push_back(Mat3<float>::identity());
    int failed = 0, checked = 0;
    for (size_t g = 0; g < in.size(); g += 4) {
      Mat3<lrc::detail::Lanes4> lanes = lrc::detail::gather_lanes(&in[g]);
      const int converged = lrc::detail::polar_rotation_lanes(lanes);
      Mat3<float> got[4];
      lrc::detail::scatter_lanes(lanes, got);
      for (size_t l = 0; l < 4; ++l) {
        Mat3<float> want = in[g + l];
        const bool ok = lrc::detail::polar_rotation(want);
        CHECK_MESSAGE(bool(converged >> l & 1) == ok, "matrix " << g + l << ": the lane's result flag");
        if (!ok) {
          ++failed;
          CHECK_MESSAGE(same_bits(got[l], in[g + l]),
                        "a failed lane must keep its input (matrix " << g + l << ")");
        }
        CHECK_MESSAGE(same_bits(got[l], want), "matrix " << g + l << ", lane " << l);
        ++checked;
      }
    }
    CHECK(failed >= 6);  // zero, singular, flat, NaN, infinity, overflow: the failure lanes were exercised
    CHECK(checked == int(in.size()));
  }
}

TEST_CASE("mat3 lanes: mul and cofactor through Lanes4 give the scalar forms' bits") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-2.0f, 2.0f);
  Mat3<float> a[4], b[4];
  for (int l = 0; l < 4; ++l)
    for (int i = 0; i < 9; ++i) a[l].m[i] = unit(rng), b[l].m[i] = unit(rng);
  Mat3<float> product[4], cof[4];
  lrc::detail::scatter_lanes(lrc::detail::mul(lrc::detail::gather_lanes(a), lrc::detail::gather_lanes(b)),
                             product);
  lrc::detail::scatter_lanes(lrc::detail::cofactor(lrc::detail::gather_lanes(a)), cof);
  for (int l = 0; l < 4; ++l) {
    CHECK(same_bits(product[l], lrc::detail::mul(a[l], b[l])));
    CHECK(same_bits(cof[l], lrc::detail::cofactor(a[l])));
  }
}

TEST_CASE("mat3 lanes: polar_rotations_simd gives the scalar form's bits") {
  std::vector<Mat3<float>> in = sample_matrices(23);
  in.resize(in.size() - in.size() % 4 + 3);  // a tail for the scalar form
  std::vector<Mat3<float>> scalar = in, simd = in;
  lrc::detail::polar_rotations_scalar(scalar.data(), 0, uint32_t(scalar.size()));
  lrc::detail::polar_rotations_simd(simd.data(), uint32_t(simd.size()));
  CHECK(std::memcmp(scalar.data(), simd.data(), scalar.size() * sizeof(Mat3<float>)) == 0);
  int identities = 0;
  for (const Mat3<float>& m : scalar) identities += same_bits(m, Mat3<float>::identity());
  CHECK(identities >= 6);  // the failing matrices fell back to I
}
#else
TEST_CASE("mat3 lanes: no SIMD form in this build") {
  lrc::test::skip("no Lanes4 (LRC_NO_SIMD, or no SSE2): the blend and polar_rotations run the scalar forms");
}
#endif
