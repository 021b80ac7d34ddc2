// Rotations as unit quaternions (x, y, z, w), once for the runtime and the tools:
// the quaternion product and Shepperd's rotation matrix -> quaternion conversion.
// skeleton_math.hpp (joints, double) and mat3.hpp (the per-frame rotation blend,
// float or double) build on them; tools/joint_rotation.cpp composes joint edits with
// quat_mul. Header-only, no allocation, no dependency.
#pragma once

#include <cmath>

namespace lrc::detail {

// out = a * b (b applied first, then a).
inline void quat_mul(const double a[4], const double b[4], double out[4]) {
  const double x = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
  const double y = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
  const double z = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
  const double w = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
  out[0] = x, out[1] = y, out[2] = z, out[3] = w;
}

// The quaternion of a 3x3 rotation `r` (r(i, j): row i, column j) by Shepperd's
// method: computed from the largest of the trace and the three diagonal entries, so
// it stays accurate near 180 degrees (unlike acos of the trace). Ties go to the
// earlier candidate: the trace only when it is strictly the largest, then x over y
// over z (a half turn about (1, 1, 0) / sqrt 2, diagonal (0, 0, -1), takes the x
// branch). The square root's argument is floored at 1e-300 (0 in float), so a matrix
// that is not a rotation gives a finite quaternion rather than a NaN. Neither
// normalized nor sign-fixed: the callers normalize (skeleton_math.hpp) and take w >= 0.
template <class T, class Entry>
void shepperd_quaternion(const Entry& r, T q[4]) {
  const T tr = r(0, 0) + r(1, 1) + r(2, 2);
  const T floor = T(1e-300);
  if (tr > r(0, 0) && tr > r(1, 1) && tr > r(2, 2)) {
    const T s = std::sqrt(T(1) + tr) * 2;
    q[3] = s / 4, q[0] = (r(2, 1) - r(1, 2)) / s, q[1] = (r(0, 2) - r(2, 0)) / s,
    q[2] = (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const T s = std::sqrt(std::fmax(T(1) + r(0, 0) - r(1, 1) - r(2, 2), floor)) * 2;
    q[3] = (r(2, 1) - r(1, 2)) / s, q[0] = s / 4, q[1] = (r(0, 1) + r(1, 0)) / s,
    q[2] = (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) >= r(2, 2)) {
    const T s = std::sqrt(std::fmax(T(1) + r(1, 1) - r(0, 0) - r(2, 2), floor)) * 2;
    q[3] = (r(0, 2) - r(2, 0)) / s, q[0] = (r(0, 1) + r(1, 0)) / s, q[1] = s / 4,
    q[2] = (r(1, 2) + r(2, 1)) / s;
  } else {
    const T s = std::sqrt(std::fmax(T(1) + r(2, 2) - r(0, 0) - r(1, 1), floor)) * 2;
    q[3] = (r(1, 0) - r(0, 1)) / s, q[0] = (r(0, 2) + r(2, 0)) / s, q[1] = (r(1, 2) + r(2, 1)) / s,
    q[2] = s / 4;
  }
}

}  // namespace lrc::detail
