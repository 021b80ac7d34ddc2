// The blend kernels (runtime/src/blend_kernel.hpp), each float SIMD form against its
// scalar form, bit for bit: the general frames (linear and rotation mode, raw and
// normalized; several handles with weights of any sign, a vertex count that is not a
// multiple of four), and the compact coefficients with the guard's deviation (angles
// up to pi, including the w = 1/2, theta = pi vertex where rho = 0).
#include "blend_kernel.hpp"

#include <doctest/doctest.h>

#include "support/test_support.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace {

using lrc::detail::Mat3;

struct Handle {  // what the kernels read of pose_job.cpp's HandleFrame
  Mat3<float> delta;
  float w[3];
};

}  // namespace

TEST_CASE("blend: blend_frames_simd gives the scalar form's bits") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const uint32_t nf = 403, nh = 3;
  std::vector<float> weights(size_t(nf) * nh);
  for (float& w : weights) w = 0.5f + 0.7f * unit(rng);
  Handle hf[nh];
  for (Handle& h : hf) {
    for (float& d : h.delta.m) d = 0.4f * unit(rng);
    for (float& w : h.w) w = 2.0f * unit(rng);
  }
  for (bool rotation : {false, true})
    for (bool normalize : {false, true}) {
      CAPTURE(rotation);
      CAPTURE(normalize);
      std::vector<Mat3<float>> scalar(nf), simd(nf);
      lrc::detail::blend_frames_scalar(weights.data(), 0, nf, nh, hf, rotation, normalize, scalar.data());
#if defined(LRC_SIMD_SSE2)
      lrc::detail::blend_frames_simd(weights.data(), nf, nh, hf, rotation, normalize, simd.data());
      CHECK(std::memcmp(scalar.data(), simd.data(), nf * sizeof(Mat3<float>)) == 0);
#else
      lrc::test::skip("no SIMD form in this build");
#endif
      if (normalize)  // the outcomes are rotations
        CHECK(std::fabs(lrc::detail::determinant(scalar[nf - 1]) - 1.0f) < 1e-4f);
    }
}

TEST_CASE("blend: compact_coefs_simd gives the scalar form's bits and deviation") {
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const uint32_t nf = 1001;
  std::vector<float> weights(nf);
  for (float& w : weights) w = unit(rng);
  for (uint32_t k = 0; k < nf; k += 37) weights[k] = 0.5f;  // rho = 0 at theta = pi
  for (float angle : {0.3f, 2.0f, 3.14159274f}) {
    CAPTURE(angle);
    const float c = std::cos(angle), sn = std::sin(angle);
    std::vector<float> scalar(2 * size_t(nf)), simd(2 * size_t(nf));
    const float dev_scalar = lrc::detail::compact_coefs_scalar(weights.data(), 0, nf, c, sn, 0.7f, -0.2f,
                                                               1.3f, scalar.data(), 0.01f);
    CHECK(dev_scalar > 0.01f);
#if defined(LRC_SIMD_SSE2)
    const float dev_simd =
        lrc::detail::compact_coefs_simd(weights.data(), nf, c, sn, 0.7f, -0.2f, 1.3f, simd.data(), 0.01f);
    CHECK(std::memcmp(scalar.data(), simd.data(), scalar.size() * sizeof(float)) == 0);
    CHECK(std::memcmp(&dev_scalar, &dev_simd, sizeof dev_simd) == 0);
#else
    lrc::test::skip("no SIMD form in this build");
#endif
  }
}
