// The rig types' two computations: a joint's local matrix (T * R * S, glTF order)
// and the rest world matrices down a chain, checked against hand-made matrices.
#include "lrc/offline/skin.hpp"

#include <doctest/doctest.h>

using namespace lrc::offline;

TEST_CASE("skin types: local matrix is T*R*S and rest world composes parents first") {
  Skeleton s;
  s.above_roots = Eigen::Matrix4d::Identity();
  s.above_roots(0, 3) = 10;  // a non-joint ancestor moves everything by +10 x
  Joint root;
  root.name = "root";
  root.rest.translation = {0, 1, 0};
  root.rest.scale = {2, 2, 2};
  Joint child;
  child.name = "child";
  child.parent = 0;
  child.rest.translation = {1, 0, 0};
  child.rest.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  s.joints = {root, child};

  const Eigen::Matrix4d m = child.rest.matrix();
  CHECK((m * Eigen::Vector4d(1, 0, 0, 1) - Eigen::Vector4d(1, 1, 0, 1)).norm() <
        1e-12);  // R z90: x -> y, then +1 x

  const std::vector<Eigen::Matrix4d> w = s.rest_world();
  REQUIRE(w.size() == 2);
  // The child's origin: root scales its +1 x offset by 2, from root origin (10, 1, 0).
  CHECK((w[1].col(3) - Eigen::Vector4d(12, 1, 0, 1)).norm() < 1e-12);
  // A point at the child's local +1 x: rotated onto y, scaled by the root's 2.
  CHECK((w[1] * Eigen::Vector4d(1, 0, 0, 1) - Eigen::Vector4d(12, 3, 0, 1)).norm() < 1e-12);
}
