// Small fixed-size 3x3 math for the per-frame path: row-major arrays, no
// allocation, no dependency. Templated on the asset's scalar type.
#pragma once

#include "rotation.hpp"

#include <cmath>

namespace lrc::detail {

template <class T>
struct Mat3 {
  T m[9];
  T& operator()(int r, int c) { return m[3 * r + c]; }
  T operator()(int r, int c) const { return m[3 * r + c]; }
  static Mat3 identity() { return {{1, 0, 0, 0, 1, 0, 0, 0, 1}}; }
};

template <class T>
Mat3<T> mul(const Mat3<T>& a, const Mat3<T>& b) {
  Mat3<T> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return r;
}

template <class T>
Mat3<T> transpose(const Mat3<T>& a) {
  return {{a.m[0], a.m[3], a.m[6], a.m[1], a.m[4], a.m[7], a.m[2], a.m[5], a.m[8]}};
}

// Cofactor matrix: cof(A) = det(A) A^{-T}.
template <class T>
Mat3<T> cofactor(const Mat3<T>& a) {
  return {{a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1), a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2),
           a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0), a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2),
           a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0), a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1),
           a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1), a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2),
           a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)}};
}

template <class T>
T determinant(const Mat3<T>& a) {
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

// Nearest orthogonal matrix (polar factor) by Newton's iteration X <- (g X + (g X)^{-T}) / 2
// with Higham's Frobenius-norm scaling g = (|X^{-1}|_F / |X|_F)^{1/2} while far from
// convergence (two square roots; no cube root). Converges quadratically; blended frame
// transforms are close to rotations, so it takes 3-6 steps where a general SVD costs
// an order of magnitude more. Once a step changes X by less than sqrt(tolerance),
// one more step reaches the tolerance (quadratic convergence).
// Scale-robust: the polar factor of c X (c > 0) is that of X, so X is first divided
// by |X|_F, and g is formed as sqrt(sqrt(|cof X|^2 / |X|^2) / |det X|) without det^2
// (which underflows in float for a 1e-6 scale: det 1e-18, det^2 1e-36). After the
// first scaled step every singular value is >= 1, so nothing later under- or
// overflows while |det X| of the normalized X is above kMinDet.
// Returns false, leaving `x` unchanged, when X is zero, non-finite or numerically
// singular (|det| of the normalized X below 1e-15 in float, 1e-30 in double).
template <class T>
bool polar_rotation(Mat3<T>& x) {
  const T near = sizeof(T) == 4 ? T(3e-3) : T(1e-7);
  const T kMinDet = sizeof(T) == 4 ? T(1e-15) : T(1e-30);
  T xx = 0;
  for (int k = 0; k < 9; ++k) xx += x.m[k] * x.m[k];
  if (!(xx > 0) || !std::isfinite(xx)) return false;
  Mat3<T> y = x;
  const T inv_norm = T(1) / std::sqrt(xx);
  for (int k = 0; k < 9; ++k) y.m[k] *= inv_norm;
  xx = 1;
  bool last = false;
  for (int iteration = 0; iteration < 16; ++iteration) {
    const Mat3<T> c = cofactor(y);
    const T det = y(0, 0) * c(0, 0) + y(0, 1) * c(0, 1) + y(0, 2) * c(0, 2);
    if (!(std::fabs(det) > kMinDet)) return false;
    T g = 1;
    if (!last) {
      T cc = 0;
      if (iteration > 0) {
        xx = 0;
        for (int k = 0; k < 9; ++k) xx += y.m[k] * y.m[k];
      }
      for (int k = 0; k < 9; ++k) cc += c.m[k] * c.m[k];
      g = std::sqrt(std::sqrt(cc / xx) / std::fabs(det));  // |X^-1|_F / |X|_F = |cof X|_F / (|det X| |X|_F)
    }
    const T a = T(0.5) * g, b = T(0.5) / (g * det);
    T change = 0;
    for (int k = 0; k < 9; ++k) {
      const T next = a * y.m[k] + b * c.m[k];
      change += std::fabs(next - y.m[k]);
      y.m[k] = next;
    }
    if (last) break;
    last = change < near;
  }
  x = y;
  return true;
}

// exp of the skew matrix of w (Rodrigues): rotation by |w| about w.
template <class T>
Mat3<T> rotation_from_vector(const T w[3]) {
  const T t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  T s, c;  // sin(t)/t and (1 - cos t)/t^2, with their series near 0
  if (t2 < T(1e-10)) {
    s = T(1) - t2 / T(6);
    c = T(0.5) - t2 / T(24);
  } else {
    const T t = std::sqrt(t2);
    s = std::sin(t) / t;
    c = (T(1) - std::cos(t)) / t2;
  }
  const T x = w[0], y = w[1], z = w[2];
  return {{T(1) - c * (y * y + z * z), c * x * y - s * z, c * x * z + s * y, c * x * y + s * z,
           T(1) - c * (x * x + z * z), c * y * z - s * x, c * x * z - s * y, c * y * z + s * x,
           T(1) - c * (x * x + y * y)}};
}

// log of a rotation matrix as a rotation vector (angle in [0, pi]), via its
// quaternion (rotation.hpp, Shepperd's method) with w >= 0.
template <class T>
void rotation_to_vector(const Mat3<T>& r, T w_out[3]) {
  T q[4];  // x, y, z, w
  shepperd_quaternion(r, q);
  if (q[3] < 0)
    for (T& v : q) v = -v;
  const T vn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  const T scale = vn < T(1e-12) ? T(2) : T(2) * std::atan2(vn, q[3]) / vn;
  for (int k = 0; k < 3; ++k) w_out[k] = q[k] * scale;
}

}  // namespace lrc::detail
