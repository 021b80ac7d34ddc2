#include "lrc/offline/skin.hpp"

namespace lrc::offline {

Eigen::Matrix4d JointTransform::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation.normalized().toRotationMatrix() * scale.asDiagonal();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

std::vector<Eigen::Matrix4d> Skeleton::rest_world() const {
  std::vector<Eigen::Matrix4d> world(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    const Eigen::Matrix4d parent = joints[j].parent < 0 ? above_roots : world[size_t(joints[j].parent)];
    world[j] = parent * joints[j].rest.matrix();
  }
  return world;
}

}  // namespace lrc::offline
