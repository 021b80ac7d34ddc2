// A skinned character's rig as the importer reads it from a glTF file: the
// skeleton (joints, hierarchy, rest local transforms, inverse bind matrices), the
// skin weights of every welded vertex, and the animation clips. The baker keeps
// the skeleton in the asset (so an engine maps its own skeleton by joint name) and
// rigs handles from the weights (`lrc-bake --rig skin`).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace lrc::offline {

// A joint's local transform: world = parent_world * T * R * S (glTF node order).
struct JointTransform {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Matrix4d matrix() const;
};

struct Joint {
  std::string name;     // the glTF node's name; "joint<N>" (N: glTF node index) when unnamed
  int32_t parent = -1;  // index into Skeleton::joints (always smaller than this joint's), -1: a root
  JointTransform rest;  // the node's local transform as the file stores it (the rest pose)
  Eigen::Matrix4d inverse_bind = Eigen::Matrix4d::Identity();  // the skin's inverseBindMatrices entry
};

struct Skeleton {
  std::vector<Joint> joints;  // parents before children
  // World transform of the nodes above the skeleton's roots (the product of the
  // non-joint ancestors' transforms), fixed: rest world of a root = above_roots * local.
  Eigen::Matrix4d above_roots = Eigen::Matrix4d::Identity();
  // World matrices of every joint in the rest pose (from above_roots and rest locals).
  std::vector<Eigen::Matrix4d> rest_world() const;
};

// Per welded vertex, its joint influences (sparse, weights summing to 1, sorted by
// joint index, zero weights dropped): influences [begin[v], begin[v + 1]).
struct SkinWeights {
  std::vector<uint32_t> begin;  // vertex_count + 1
  std::vector<uint32_t> joint;  // index into Skeleton::joints
  std::vector<double> weight;
};

enum class ChannelPath : uint32_t { translation, rotation, scale };
enum class Interpolation : uint32_t { linear, step, cubic_spline };

// One sampler + target of a glTF animation, on a joint.
struct AnimationChannel {
  uint32_t joint = 0;
  ChannelPath path = ChannelPath::translation;
  Interpolation interpolation = Interpolation::linear;
  std::vector<double> times;  // seconds, increasing
  // Per key: 3 (translation, scale) or 4 (rotation, xyzw) values; cubic_spline keys
  // hold in-tangent, value, out-tangent (3x as many), as glTF stores them.
  std::vector<double> values;
};

struct Animation {
  std::string name;  // "animation<N>" when unnamed
  std::vector<AnimationChannel> channels;
  double duration = 0;  // the largest key time
};

struct Rig {
  Skeleton skeleton;
  SkinWeights weights;
  std::vector<Animation> animations;
  // Per welded vertex: POSITION as the file stores it (the bind pose the inverse bind
  // matrices refer to), for linear blend skinning (animation.hpp). The mesh's own
  // positions are the rest pose: the skin evaluated at the joints' rest transforms.
  std::vector<Eigen::Vector3d> bind_positions;
  bool empty() const { return skeleton.joints.empty(); }
};

}  // namespace lrc::offline
