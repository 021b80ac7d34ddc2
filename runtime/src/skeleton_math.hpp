// Double-precision affine transforms and quaternions for the skeleton helpers
// (skeleton.cpp) and the skeleton section checks (skeleton_check.cpp). No
// allocation, no dependency.
#pragma once

#include "rotation.hpp"

#include <cmath>

namespace lrc::detail {

// A joint's scale, rest or keyed, lies in (kMinJointScale, kMaxJointScale]: the
// loader refuses rest scales and scale keys outside it (skeleton_check.cpp,
// animation.cpp).
constexpr double kMinJointScale = 1e-6;
constexpr double kMaxJointScale = 1e4;

// An affine map x -> L x + t as a 3x4 row-major matrix: m[4 * r + c], column 3 is t.
struct Affine {
  double m[12];
  static Affine identity() { return {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}}; }
};

inline Affine mul(const Affine& a, const Affine& b) {
  Affine r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j)
      r.m[4 * i + j] = a.m[4 * i] * b.m[j] + a.m[4 * i + 1] * b.m[4 + j] + a.m[4 * i + 2] * b.m[8 + j];
    r.m[4 * i + 3] += a.m[4 * i + 3];
  }
  return r;
}

inline double linear_det(const Affine& a) {
  const double* m = a.m;
  return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
         m[2] * (m[4] * m[9] - m[5] * m[8]);
}

inline double linear_norm(const Affine& a) {
  double s = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s += a.m[4 * r + c] * a.m[4 * r + c];
  return std::sqrt(s);
}

// Inverse of an invertible affine map (the caller checks the determinant).
inline Affine inverse(const Affine& a) {
  const double* m = a.m;
  const double inv_det = 1.0 / linear_det(a);
  Affine r;
  r.m[0] = (m[5] * m[10] - m[6] * m[9]) * inv_det;
  r.m[1] = (m[2] * m[9] - m[1] * m[10]) * inv_det;
  r.m[2] = (m[1] * m[6] - m[2] * m[5]) * inv_det;
  r.m[4] = (m[6] * m[8] - m[4] * m[10]) * inv_det;
  r.m[5] = (m[0] * m[10] - m[2] * m[8]) * inv_det;
  r.m[6] = (m[2] * m[4] - m[0] * m[6]) * inv_det;
  r.m[8] = (m[4] * m[9] - m[5] * m[8]) * inv_det;
  r.m[9] = (m[1] * m[8] - m[0] * m[9]) * inv_det;
  r.m[10] = (m[0] * m[5] - m[1] * m[4]) * inv_det;
  for (int i = 0; i < 3; ++i)
    r.m[4 * i + 3] = -(r.m[4 * i] * m[3] + r.m[4 * i + 1] * m[7] + r.m[4 * i + 2] * m[11]);
  return r;
}

// T * R(q) * S with q = (x, y, z, w) of unit length.
inline Affine from_trs(const double t[3], const double q[4], const double s[3]) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                       2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                       2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  Affine a;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a.m[4 * i + j] = r[3 * i + j] * s[j];
    a.m[4 * i + 3] = t[i];
  }
  return a;
}

// Row-major 4x4 (the file's matrices) <-> Affine; column-major 4x4 float (the API's).
inline Affine from_row_major4(const double m[16]) {
  Affine a;
  for (int k = 0; k < 12; ++k) a.m[k] = m[k];
  return a;
}
inline void to_column_major4(const Affine& a, float out[16]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out[4 * c + r] = float(a.m[4 * r + c]);
  out[3] = out[7] = out[11] = 0;
  out[15] = 1;
}
inline Affine from_column_major4(const float m[16]) {
  Affine a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a.m[4 * r + c] = double(m[4 * c + r]);
  return a;
}

// Rotation vector of a unit quaternion with the sign kept: angle 2 atan2(|v|, w)
// in [0, 2 pi), so q and -q give angles theta and 2 pi - theta about opposite axes.
inline void quat_to_rotation_vector_unwrapped(const double q[4], double out[3]) {
  const double v = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  if (!(v > 1e-300)) {
    out[0] = out[1] = out[2] = 0;  // w = +1: no rotation; w = -1 (a full turn) is also the identity delta
    return;
  }
  const double angle = 2.0 * std::atan2(v, q[3]);
  for (int k = 0; k < 3; ++k) out[k] = q[k] / v * angle;
}

// Among the rotation vectors of one rotation, (theta + 2 pi k) n for the principal
// vector v = theta n (theta in [0, pi]) and every integer k, the one nearest
// `estimate`. For the identity (theta ~ 0) the axis is free: the estimate's.
inline void nearest_turn(const double v[3], const double estimate[3], double out[3]) {
  constexpr double kTwoPi = 6.283185307179586476925;
  const double theta = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  double n[3];
  if (theta > 1e-9) {
    for (int i = 0; i < 3; ++i) n[i] = v[i] / theta;
  } else {
    const double e =
        std::sqrt(estimate[0] * estimate[0] + estimate[1] * estimate[1] + estimate[2] * estimate[2]);
    for (int i = 0; i < 3; ++i) n[i] = e > 1e-9 ? estimate[i] / e : (i == 0 ? 1.0 : 0.0);
  }
  const double along = estimate[0] * n[0] + estimate[1] * n[1] + estimate[2] * n[2];
  const double angle = theta + kTwoPi * std::round((along - theta) / kTwoPi);
  for (int i = 0; i < 3; ++i) out[i] = angle * n[i];
}

// Unit quaternion (x, y, z, w), w >= 0, of a 3x3 rotation given row-major as
// r[3 * i + j]; tolerant of slight non-orthogonality (Shepperd's method, rotation.hpp,
// then normalized).
inline void rotation_matrix_to_quat(const double r[9], double q[4]) {
  shepperd_quaternion([r](int i, int j) { return r[3 * i + j]; }, q);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int k = 0; k < 4; ++k) q[k] /= n;
  if (q[3] < 0)
    for (int k = 0; k < 4; ++k) q[k] = -q[k];
}

// Principal rotation vector (angle in [0, pi]) of a 3x3 rotation (as above).
inline void rotation_matrix_to_vector(const double r[9], double out[3]) {
  double q[4];
  rotation_matrix_to_quat(r, q);
  quat_to_rotation_vector_unwrapped(q, out);
}

// The rotation part of an affine map's linear part: divided by the cube root of
// its determinant (exact for a rotation times a uniform scale), row-major 3x3.
inline void rotation_part(const Affine& a, double r[9]) {
  const double det = linear_det(a);
  const double inv = det > 0 ? 1.0 / std::cbrt(det) : 1.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = a.m[4 * i + j] * inv;
}

}  // namespace lrc::detail
