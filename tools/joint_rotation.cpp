#include "joint_rotation.hpp"

#include "rotation.hpp"  // runtime/src: the runtime's quaternion product

#include <cmath>

namespace lrc::tools {

void rotate_joint_local(JointLocal& local, double ax, double ay, double az, double degrees) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az), h = degrees * 3.14159265358979323846 / 360.0;
  const double r[4] = {ax / n * std::sin(h), ay / n * std::sin(h), az / n * std::sin(h), std::cos(h)};
  const double a[4] = {local.rotation[0], local.rotation[1], local.rotation[2], local.rotation[3]};
  double out[4];
  detail::quat_mul(a, r, out);
  for (int k = 0; k < 4; ++k) local.rotation[k] = float(out[k]);
}

void add_joint_turn(float unwrap[3], double ax, double ay, double az, double degrees) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az), angle = degrees * 3.14159265358979323846 / 180.0;
  unwrap[0] = float(unwrap[0] + ax / n * angle);
  unwrap[1] = float(unwrap[1] + ay / n * angle);
  unwrap[2] = float(unwrap[2] + az / n * angle);
}

}  // namespace lrc::tools
