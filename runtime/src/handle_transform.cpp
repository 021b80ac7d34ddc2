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

HandleTransform transform_axis_angle(const float axis[3], float angle_radians, float scale,
                                     const float translation[3]) {
  HandleTransform h;
  // Length in double: a tiny (1e-20) or huge (1e30) axis still has a direction.
  const double len =
      axis ? std::sqrt(double(axis[0]) * axis[0] + double(axis[1]) * axis[1] + double(axis[2]) * axis[2])
           : 0.0;
  // A zero, null or non-finite axis leaves the rotation undefined: propagate NaN so
  // PoseJob reports bad_transform (Status has no finer value for it).
  const float inv = len > 0 && std::isfinite(len) ? float(angle_radians / len) : std::nanf("");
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
  // A null, zero, NaN or Inf quaternion has no rotation: NaN fields, so PoseJob
  // reports bad_transform (never a silent identity). Normalized in double, so
  // tiny and huge (finite) quaternions work.
  const double n2 =
      q ? double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3] : 0.0;
  if (!(n2 > 0) || !std::isfinite(n2)) {
    HandleTransform bad;
    for (float& v : bad.linear) v = std::nanf("");
    for (float& v : bad.rotation_vector) v = std::nanf("");
    bad.scale = scale;
    bad.has_rotation_vector = true;
    set_translation(bad, translation);
    return bad;
  }
  const float n = float(std::sqrt(n2));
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
