// A joint edit as lrc-pose's --joint NAME --rotate ax,ay,az,deg means it: the local
// rotation becomes q * R(axis, degrees), the axis in the joint's own frame, applied
// after the rotation it has (its rest rotation, or earlier edits). Shared by
// lrc-pose, lrc-pose-gltf, lrc-bench-skin and the tests, so all pose the same way.
#pragma once

#include "lrc/lrc.hpp"

namespace lrc::tools {

// `local`'s rotation (xyzw) right-multiplied by R(axis, degrees), in double (the
// runtime's quaternion product, runtime/src/rotation.hpp); the axis need not be unit.
void rotate_joint_local(JointLocal& local, double ax, double ay, double az, double degrees);

// The turn such an edit means, added to the joint's unwrap state (3 floats, the local
// rotation vector handle_transforms_from_joints reads the joint nearest to): exact for
// edits about one axis, and what lets one edit say 270 degrees rather than -90.
void add_joint_turn(float unwrap[3], double ax, double ay, double az, double degrees);

}  // namespace lrc::tools
