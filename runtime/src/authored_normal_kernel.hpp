// The posed authored normal of pose_job.cpp's posed_authored(): n = c Q a made unit,
// Q the welded vertex's frame rotation (row-major 3x3), a the authored normal, c the
// smallest rotation taking Q n0 onto n1 (the rest and posed recomputed normal).
// The scalar form (_scalar) is the reference, one render vertex; the SSE2 form
// (_simd) does its operations in the same order for four render vertices, one a lane
// (a lane whose c is the identity keeps Q a, as the scalar form's branch does).
// tests/portable/test_authored_normal_kernel.cpp compares them.
#pragma once

#include <cmath>
#include <cstring>

#include "simd.hpp"

namespace lrc::detail {

// m v, m a row-major 3x3.
inline void turn3(const float* m, const float* v, float out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = m[3 * i] * v[0] + m[3 * i + 1] * v[1] + m[3 * i + 2] * v[2];
}

// The smallest rotation c taking the direction of u onto the direction of w, as
// the quaternion p = (|u||w| + u . w, u x w) left unnormalized (|p|^2 = 2 |u||w| s,
// s its scalar part); false (c = I) when either is zero or they are nearly opposite
// (the axis is then ill-defined).
struct MinArc {
  float v[3] = {0, 0, 0}, s = 1, a = 1;  // a = s^2 - v . v
  bool make(const float* u, const float* w) {
    const float lu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], lw = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    if (!(lu > 0 && lw > 0)) return false;
    const float l = std::sqrt(lu * lw), d = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
    if (!(d > -0.99f * l)) return false;
    v[0] = u[1] * w[2] - u[2] * w[1], v[1] = u[2] * w[0] - u[0] * w[2], v[2] = u[0] * w[1] - u[1] * w[0];
    s = l + d;
    a = s * s - (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return true;
  }
  // |p|^2 c x = x (s^2 - v . v) + 2 s v x x + 2 v (v . x): the direction of c x,
  // without the division by |p|^2 (the normal is made unit after).
  void apply_scaled(float x[3]) const {
    const float vx = 2 * (v[0] * x[0] + v[1] * x[1] + v[2] * x[2]), s2 = 2 * s;
    const float c[3] = {v[1] * x[2] - v[2] * x[1], v[2] * x[0] - v[0] * x[2], v[0] * x[1] - v[1] * x[0]};
    for (int i = 0; i < 3; ++i) x[i] = x[i] * a + c[i] * s2 + v[i] * vx;
  }
  // c x itself (the tangent, whose length write_tangent()'s fallback keeps).
  void apply(float x[3]) const {
    apply_scaled(x);
    const float inv = 1.0f / (s * s + v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; ++i) x[i] *= inv;
  }
};

// One render vertex: y = c Q a made unit (0 where it is zero); c is returned for
// the tangent, with whether it applies.
inline bool authored_normal_scalar(const float* q, const float* n0, const float* n1, const float* an,
                                   float y[3], MinArc& c) {
  float qn0[3];
  turn3(q, n0, qn0);
  const bool correct = c.make(qn0, n1);
  turn3(q, an, y);
  if (correct) c.apply_scaled(y);
  const float len = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  const float inv = len > 0 ? 1.0f / len : 0.0f;
  for (int i = 0; i < 3; ++i) y[i] *= inv;
  return correct;
}

// The four render vertices' inputs, one pointer a lane, and where their normals go
// (3 floats each, any alignment).
struct AuthoredLanes {
  const float *q[4], *n0[4], *n1[4], *an[4];
  void* y[4];
};

// Lane k of `l` by the scalar form.
inline void authored_lane_scalar(const AuthoredLanes& l, int k) {
  MinArc c;
  float y[3];
  authored_normal_scalar(l.q[k], l.n0[k], l.n1[k], l.an[k], y, c);
  std::memcpy(l.y[k], y, sizeof y);
}

inline void authored_normals4_scalar(const AuthoredLanes& l) {
  for (int k = 0; k < 4; ++k) authored_lane_scalar(l, k);
}

#if defined(LRC_SIMD_SSE2)
namespace authored4 {
inline __m128 lanes(const float* const p[4], int i) {
  return _mm_setr_ps(p[0][i], p[1][i], p[2][i], p[3][i]);
}
inline __m128 add3(__m128 a, __m128 b, __m128 c) { return _mm_add_ps(_mm_add_ps(a, b), c); }
inline __m128 dot(const __m128* u, const __m128* w) {
  return add3(_mm_mul_ps(u[0], w[0]), _mm_mul_ps(u[1], w[1]), _mm_mul_ps(u[2], w[2]));
}
inline void cross(const __m128* u, const __m128* w, __m128* out) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    out[i] = _mm_sub_ps(_mm_mul_ps(u[j], w[k]), _mm_mul_ps(u[k], w[j]));
  }
}
// Q x for the lanes' Q (m: 9 lanes vectors) and the lanes' x (3 floats each).
inline void turn(const __m128* m, const float* const x[4], __m128* out) {
  const __m128 v[3] = {lanes(x, 0), lanes(x, 1), lanes(x, 2)};
  for (int i = 0; i < 3; ++i)
    out[i] = add3(_mm_mul_ps(m[3 * i], v[0]), _mm_mul_ps(m[3 * i + 1], v[1]), _mm_mul_ps(m[3 * i + 2], v[2]));
}
inline __m128 select(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}
}  // namespace authored4

// MinArc::make, apply_scaled and the unit length of authored_normal_scalar, lane by
// lane; where make() is false the lane keeps Q a.
inline void authored_normals4_simd(const AuthoredLanes& l) {
  using namespace authored4;
  __m128 m[9];
  for (int i = 0; i < 9; ++i) m[i] = lanes(l.q, i);
  __m128 u[3], y[3], v[3], c[3];
  turn(m, l.n0, u);
  const __m128 w[3] = {lanes(l.n1, 0), lanes(l.n1, 1), lanes(l.n1, 2)}, zero = _mm_setzero_ps();
  const __m128 lu = dot(u, u), lw = dot(w, w);
  const __m128 len_uw = _mm_sqrt_ps(_mm_mul_ps(lu, lw)), d = dot(u, w);
  const __m128 correct = _mm_and_ps(_mm_and_ps(_mm_cmpgt_ps(lu, zero), _mm_cmpgt_ps(lw, zero)),
                                    _mm_cmpgt_ps(d, _mm_mul_ps(_mm_set1_ps(-0.99f), len_uw)));
  cross(u, w, v);
  const __m128 s = _mm_add_ps(len_uw, d), two = _mm_set1_ps(2.0f);
  const __m128 a = _mm_sub_ps(_mm_mul_ps(s, s), dot(v, v));
  turn(m, l.an, y);
  const __m128 vx = _mm_mul_ps(two, dot(v, y)), s2 = _mm_mul_ps(two, s);
  cross(v, y, c);
  for (int i = 0; i < 3; ++i)
    y[i] = select(correct, add3(_mm_mul_ps(y[i], a), _mm_mul_ps(c[i], s2), _mm_mul_ps(v[i], vx)), y[i]);
  const __m128 len = _mm_sqrt_ps(dot(y, y));
  const __m128 inv = _mm_and_ps(_mm_cmpgt_ps(len, zero), _mm_div_ps(_mm_set1_ps(1.0f), len));
  alignas(16) float out[3][4];
  for (int i = 0; i < 3; ++i) _mm_store_ps(out[i], _mm_mul_ps(y[i], inv));
  for (int k = 0; k < 4; ++k) {
    const float yk[3] = {out[0][k], out[1][k], out[2][k]};
    std::memcpy(l.y[k], yk, sizeof yk);
  }
}
#endif

// The build's form.
inline void authored_normals4(const AuthoredLanes& l) {
#if defined(LRC_SIMD_SSE2)
  authored_normals4_simd(l);
#else
  authored_normals4_scalar(l);
#endif
}

}  // namespace lrc::detail
