// HandleTransform helpers: keep A, the rotation vector and the scale consistent.
#include "lrc/lrc.hpp"
#include "mat3.hpp"

#include <cmath>

namespace lrc {

namespace {
void set_translation(HandleTransform& h, const float t[3]) {
  if (!t) return;
  for (int k = 0; k < 3; ++k) h.translation[k] = t[k];
}
}  // namespace

HandleTransform transform_identity() { return HandleTransform(); }

HandleTransform transform_axis_angle(const float axis[3], float angle_radians, float scale, const float translation[3]) {
  HandleTransform h;
  const float len = axis ? std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]) : 0.0f;
  // A zero axis leaves the rotation undefined: propagate NaN so PoseJob reports bad_transform.
  const float inv = len > 0 ? angle_radians / len : std::nanf("");
  float w[3] = {0, 0, 0};
  if (axis)
    for (int k = 0; k < 3; ++k) w[k] = axis[k] * inv;
  else
    w[0] = std::nanf("");
  const detail::Mat3<float> r = detail::rotation_from_vector(w);
  for (int k = 0; k < 9; ++k) h.linear[k] = scale * r.m[k];
  for (int k = 0; k < 3; ++k) h.rotation_vector[k] = w[k];
  h.scale = scale;
  h.has_rotation_vector = true;
  set_translation(h, translation);
  return h;
}

HandleTransform transform_quaternion(const float q[4], float scale, const float translation[3]) {
  const float n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  float x = q[0] / n, y = q[1] / n, z = q[2] / n, w = q[3] / n;
  if (w < 0) x = -x, y = -y, z = -z, w = -w;  // the shorter way round
  const float v = std::sqrt(x * x + y * y + z * z);
  const float angle = 2.0f * std::atan2(v, w);
  const float axis[3] = {v > 0 ? x : 1.0f, v > 0 ? y : 0.0f, v > 0 ? z : 0.0f};
  return transform_axis_angle(axis, v > 0 ? angle : 0.0f, scale, translation);
}

HandleTransform transform_matrix(const float linear[9], const float translation[3]) {
  HandleTransform h;
  for (int k = 0; k < 9; ++k) h.linear[k] = linear[k];
  set_translation(h, translation);
  return h;
}

}  // namespace lrc
