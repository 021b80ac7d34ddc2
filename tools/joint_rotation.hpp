// A joint edit as lrc-pose's --joint NAME --rotate ax,ay,az,deg means it (issue 14):
// the local rotation becomes q * R(axis, degrees), the axis in the joint's own frame,
// applied after the rotation it has (its rest rotation, or earlier edits). Shared by
// lrc-pose, lrc-bench-skin and the tests, so all three pose the same way.
#pragma once

#include "lrc/lrc.hpp"

#include <cmath>

namespace lrc::tools {

// `local`'s rotation (xyzw) right-multiplied by R(axis, degrees); the axis need not be unit.
inline void rotate_joint_local(JointLocal& local, double ax, double ay, double az, double degrees) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az), h = degrees * 3.14159265358979323846 / 360.0;
  const double r[4] = {ax / n * std::sin(h), ay / n * std::sin(h), az / n * std::sin(h), std::cos(h)};
  const double a[4] = {local.rotation[0], local.rotation[1], local.rotation[2], local.rotation[3]};
  local.rotation[0] = float(a[3] * r[0] + a[0] * r[3] + a[1] * r[2] - a[2] * r[1]);
  local.rotation[1] = float(a[3] * r[1] - a[0] * r[2] + a[1] * r[3] + a[2] * r[0]);
  local.rotation[2] = float(a[3] * r[2] + a[0] * r[1] - a[1] * r[0] + a[2] * r[3]);
  local.rotation[3] = float(a[3] * r[3] - a[0] * r[0] - a[1] * r[1] - a[2] * r[2]);
}

// The turn such an edit means, added to the joint's unwrap state (3 floats, the local
// rotation vector handle_transforms_from_joints reads the joint nearest to): exact for
// edits about one axis, and what lets one edit say 270 degrees rather than -90.
inline void add_joint_turn(float unwrap[3], double ax, double ay, double az, double degrees) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az), angle = degrees * 3.14159265358979323846 / 180.0;
  unwrap[0] = float(unwrap[0] + ax / n * angle);
  unwrap[1] = float(unwrap[1] + ay / n * angle);
  unwrap[2] = float(unwrap[2] + az / n * angle);
}

}  // namespace lrc::tools
