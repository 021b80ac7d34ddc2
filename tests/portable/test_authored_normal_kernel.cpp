// The posed authored normal (runtime/src/authored_normal_kernel.hpp):
// authored_normals4_simd against authored_normals4_scalar, bit for bit, over
// rotations, scaled and sheared frames, and the lanes whose smallest rotation is
// the identity (a zero vector, nearly opposite normals) or whose normal is zero.
#include "authored_normal_kernel.hpp"

#include <doctest/doctest.h>

#include "support/test_support.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#if defined(LRC_SIMD_SSE2)
namespace {

// A random unit vector.
void unit_vector(std::mt19937& rng, float* v) {
  std::normal_distribution<float> g;
  float l2 = 0;
  while (!(l2 > 1e-6f)) {
    for (int i = 0; i < 3; ++i) v[i] = g(rng);
    l2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  }
  const float inv = 1.0f / std::sqrt(l2);
  for (int i = 0; i < 3; ++i) v[i] *= inv;
}

// Case k's frame: a rotation about a random axis, some scaled or sheared.
void frame(std::mt19937& rng, uint32_t k, float* q) {
  float axis[3];
  unit_vector(rng, axis);
  const float angle = std::uniform_real_distribution<float>(-3.1f, 3.1f)(rng);
  const float c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const float x = axis[0], y = axis[1], z = axis[2];
  const float r[9] = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
                      t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
                      t * x * z - s * y, t * y * z + s * x, t * z * z + c};
  std::memcpy(q, r, sizeof r);
  if (k % 5 == 1)
    for (int i = 0; i < 9; ++i) q[i] *= 1.3f;  // scaled
  if (k % 7 == 2) q[1] += 0.4f;                // sheared
}

}  // namespace
#endif

TEST_CASE("authored normals: authored_normals4_simd gives the scalar form's bits") {
#if defined(LRC_SIMD_SSE2)
  std::mt19937 rng(11);
  const uint32_t count = 4000;
  std::vector<float> q(9 * size_t(count)), n0(3 * size_t(count)), n1(3 * size_t(count)),
      an(3 * size_t(count));
  uint32_t identity = 0, turned = 0;
  for (uint32_t k = 0; k < count; ++k) {
    float* qk = &q[9 * k];
    float *a = &n0[3 * k], *b = &n1[3 * k], *c = &an[3 * k];
    frame(rng, k, qk);
    unit_vector(rng, a), unit_vector(rng, b), unit_vector(rng, c);
    if (k % 3 == 0)  // n1 near Q n0, as on a rigid part
      for (int i = 0; i < 3; ++i)
        b[i] = qk[3 * i] * a[0] + qk[3 * i + 1] * a[1] + qk[3 * i + 2] * a[2] + 1e-3f * b[i];
    if (k % 11 == 3)  // nearly opposite: c = I
      for (int i = 0; i < 3; ++i) b[i] = -(qk[3 * i] * a[0] + qk[3 * i + 1] * a[1] + qk[3 * i + 2] * a[2]);
    if (k % 13 == 4) b[0] = b[1] = b[2] = 0;  // a degenerate posed normal: c = I
    if (k % 17 == 5) c[0] = c[1] = c[2] = 0;  // Q a zero: the normal written zero
    float qn0[3];
    lrc::detail::turn3(qk, a, qn0);
    lrc::detail::MinArc arc;
    (arc.make(qn0, b) ? turned : identity) += 1;
  }
  std::vector<float> scalar(3 * size_t(count) + 1, 7.0f), simd = scalar;
  for (uint32_t k = 0; k < count; k += 4) {
    lrc::detail::AuthoredLanes l{};
    for (uint32_t j = 0; j < 4; ++j) {
      const uint32_t i = (k + j * 997) % count;  // lanes from scattered vertices
      l.q[j] = &q[9 * i], l.n0[j] = &n0[3 * i], l.n1[j] = &n1[3 * i], l.an[j] = &an[3 * i];
      l.y[j] = &scalar[3 * size_t(k + j)];
    }
    lrc::detail::authored_normals4_scalar(l);
    for (uint32_t j = 0; j < 4; ++j) l.y[j] = &simd[3 * size_t(k + j)];
    lrc::detail::authored_normals4_simd(l);
  }
  CHECK(std::memcmp(scalar.data(), simd.data(), scalar.size() * sizeof(float)) == 0);
  CHECK(identity > count / 20);  // both branches of make() reached
  CHECK(turned > count / 2);
  CHECK(simd.back() == 7.0f);     // nothing written past the last normal
  uint32_t zeros = 0, units = 0;  // every normal unit, or zero where Q a is
  for (uint32_t k = 0; k < count; ++k) {
    const float* y = &simd[3 * size_t(k)];
    const float l2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
    zeros += l2 == 0.0f, units += std::fabs(l2 - 1.0f) < 1e-5f;
  }
  CHECK(zeros > 0);
  CHECK(zeros + units == count);
#else
  lrc::test::skip("no SIMD form in this build");
#endif
}
