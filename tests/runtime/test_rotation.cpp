// runtime/src/rotation.hpp: the one Shepperd conversion behind mat3.hpp's
// rotation_to_vector (the per-frame rotation blend, float and double) and
// skeleton_math.hpp's rotation_matrix_to_vector (joints), and the quaternion product
// the tools' joint edits use.
#include "joint_rotation.hpp"
#include "mat3.hpp"
#include "rotation.hpp"
#include "skeleton_math.hpp"

#include <doctest/doctest.h>

#include <cmath>

namespace {

constexpr double kPi = 3.14159265358979323846;

// R(axis, angle) row-major (Rodrigues), the axis unit.
void axis_angle_matrix(const double n[3], double angle, double r[9]) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const double m[9] = {t * n[0] * n[0] + c,        t * n[0] * n[1] - s * n[2], t * n[0] * n[2] + s * n[1],
                       t * n[0] * n[1] + s * n[2], t * n[1] * n[1] + c,        t * n[1] * n[2] - s * n[0],
                       t * n[0] * n[2] - s * n[1], t * n[1] * n[2] + s * n[0], t * n[2] * n[2] + c};
  for (int k = 0; k < 9; ++k) r[k] = m[k];
}

}  // namespace

TEST_CASE(
    "rotation: a half turn on a diagonal tie gives one rotation vector in float, double and the joints") {
  // About (1, -1, 0) / sqrt 2 the diagonal is (0, 0, -1): the x and y candidates tie,
  // and their quaternions have w = 0 and opposite signs, so the tie rule decides the
  // sign of the rotation vector. The earlier candidate (x) wins everywhere.
  const double r[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};
  lrc::detail::Mat3<double> md;
  lrc::detail::Mat3<float> mf;
  for (int k = 0; k < 9; ++k) md.m[k] = r[k], mf.m[k] = float(r[k]);
  double wd[3], wj[3];
  float wf[3];
  lrc::detail::rotation_to_vector(md, wd);
  lrc::detail::rotation_to_vector(mf, wf);
  lrc::detail::rotation_matrix_to_vector(r, wj);
  const double expected = kPi / std::sqrt(2.0);
  CHECK(wd[0] == doctest::Approx(expected));
  CHECK(wd[1] == doctest::Approx(-expected));
  CHECK(wd[2] == 0);
  CHECK(double(wf[0]) == doctest::Approx(expected).epsilon(1e-6));
  CHECK(double(wf[1]) == doctest::Approx(-expected).epsilon(1e-6));
  for (int k = 0; k < 3; ++k) CHECK(wj[k] == doctest::Approx(wd[k]));
}

TEST_CASE("rotation: the two conversions agree off the ties, about every axis and angle") {
  for (int a = 0; a < 12; ++a)
    for (int t = 1; t < 12; ++t) {
      const double theta = kPi * t / 12.0;
      double n[3] = {std::cos(0.7 * a), std::sin(0.7 * a), 0.3 * a - 1.5};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& c : n) c /= len;
      double r[9];
      axis_angle_matrix(n, theta, r);
      lrc::detail::Mat3<double> m;
      for (int k = 0; k < 9; ++k) m.m[k] = r[k];
      double w[3], wj[3];
      lrc::detail::rotation_to_vector(m, w);
      lrc::detail::rotation_matrix_to_vector(r, wj);
      for (int k = 0; k < 3; ++k) {
        CHECK(w[k] == doctest::Approx(theta * n[k]).epsilon(1e-12).scale(1));
        CHECK(wj[k] == doctest::Approx(w[k]).epsilon(1e-12).scale(1));
      }
    }
}

TEST_CASE("rotation: a joint edit is the local rotation times R(axis, degrees)") {
  lrc::JointLocal local;
  const double q[4] = {0.1, 0.2, 0.3, std::sqrt(1 - 0.14)};
  for (int k = 0; k < 4; ++k) local.rotation[k] = float(q[k]);
  lrc::tools::rotate_joint_local(local, 0, 0, 2, 90);  // the axis need not be unit
  const double a[4] = {local.rotation[0], local.rotation[1], local.rotation[2], local.rotation[3]};
  const double half = std::sqrt(0.5), r[4] = {0, 0, half, half};
  const double before[4] = {float(q[0]), float(q[1]), float(q[2]), float(q[3])};
  double expected[4];
  lrc::detail::quat_mul(before, r, expected);
  for (int k = 0; k < 4; ++k) CHECK(a[k] == doctest::Approx(expected[k]).epsilon(1e-7));
  // x' = w_a r_x + x_a r_w + y_a r_z - z_a r_y: the product's order, checked by hand.
  CHECK(a[0] ==
        doctest::Approx(before[3] * 0 + before[0] * half + before[1] * half - before[2] * 0).epsilon(1e-7));
}
