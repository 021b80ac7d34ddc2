// Offline evaluation of a glTF rig (skin.hpp): animation sampling, forward
// kinematics and the linear-blend-skinning reference. Double precision throughout;
// every function here is a plain reference (it allocates), not the runtime's path.
#pragma once

#include "lrc/offline/skin.hpp"

#include <vector>

namespace lrc::offline {

// The channel's value at time t (glTF 2.0 "Animations", Appendix C): 3 values for
// translation and scale, 4 (x, y, z, w) for rotation. Clamped outside the key range
// (the first/last key's value). LINEAR: lerp, rotations slerp along the shortest
// path; STEP: the key at or before t; CUBICSPLINE: the Hermite spline with tangents
// scaled by the keys' time delta. Rotations come back normalized.
std::vector<double> sample_channel(const AnimationChannel& channel, double t);

// Every joint's local transform at time t: the rest transform, with each of the
// clip's channels overriding its path. Channels naming a joint outside the skeleton
// throw Error.
std::vector<JointTransform> sample_animation(const Skeleton& skeleton, const Animation& animation, double t);

// Forward kinematics: joint world matrices (above_roots * ... * local) from local transforms.
std::vector<Eigen::Matrix4d> joint_world_matrices(const Skeleton& skeleton,
                                                  const std::vector<JointTransform>& locals);

// world[j] * inverse_bind[j]: what linear blend skinning applies to bind positions.
std::vector<Eigen::Matrix4d> skinning_matrices(const Skeleton& skeleton,
                                               const std::vector<Eigen::Matrix4d>& world);

// Linear blend skinning: x_v = sum_j w_vj * skinning[j] * bind_v, per vertex of `weights`.
// `bind` are the positions the inverse bind matrices refer to (Rig::bind_positions).
std::vector<Eigen::Vector3d> linear_blend_skinning(const std::vector<Eigen::Vector3d>& bind,
                                                   const SkinWeights& weights,
                                                   const std::vector<Eigen::Matrix4d>& skinning);

}  // namespace lrc::offline
