// The procedural many-limbed creature (offline/procedural.hpp, make_skinned_creature;
// lrc-bench-skin --creature): a game character's density (16k vertices, 64+ joints)
// with smooth weights over 2-4 joints, baked with its rig: at rest lrc and LBS give
// the rest mesh back, and a leg bent at its knee moves with lrc as with LBS at the
// foot, the other legs staying where they are.
#include "skinned_arm.hpp"

#include <doctest/doctest.h>

#include <algorithm>

using namespace lrc;
using namespace lrc::test;

TEST_CASE("skinned creature: 16k vertices, 64+ joints, smooth weights over 2-4 joints, rest = bind") {
  const offline::SkinnedSample c = offline::make_skinned_creature();
  const offline::SkinWeights& w = c.rig.weights;
  CHECK(c.mesh.positions.size() >= 16000);
  CHECK(c.rig.skeleton.joints.size() >= 64);
  REQUIRE(w.begin.size() == c.mesh.positions.size() + 1);
  size_t blended = 0;
  for (size_t v = 0; v + 1 < w.begin.size(); ++v) {
    const uint32_t count = w.begin[v + 1] - w.begin[v];
    REQUIRE(count >= 1);
    REQUIRE(count <= 4);
    blended += count >= 2;
    double sum = 0;
    for (uint32_t i = w.begin[v]; i < w.begin[v + 1]; ++i) {
      sum += w.weight[i];
      REQUIRE(w.weight[i] > 0);
      if (i > w.begin[v]) REQUIRE(w.joint[i] > w.joint[i - 1]);
    }
    REQUIRE(sum == doctest::Approx(1.0).epsilon(1e-12));
  }
  CHECK(double(blended) > 0.9 * double(c.mesh.positions.size()));
  const std::vector<Eigen::Matrix4d> world = c.rig.skeleton.rest_world();
  for (size_t j = 0; j < world.size(); ++j)
    CHECK((world[j] * c.rig.skeleton.joints[j].inverse_bind - Eigen::Matrix4d::Identity()).norm() < 1e-12);
  REQUIRE(c.rois.size() == 1);
  CHECK(c.rois[0].handles.size() >= 56);  // every leg joint has a handle (its core)
}

TEST_CASE("skinned creature: baked, lrc and LBS give the rest mesh back; a bent knee moves its foot alone") {
  const offline::SkinnedSample c = offline::make_skinned_creature();
  offline::BakeOptions options;
  options.rig = &c.rig;
  const std::vector<uint8_t> bytes =
      offline::bake_asset(c.mesh, {}, offline::build_topology(c.mesh), c.rois, options).bytes;
  Asset* a = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &a) == Status::ok);
  const AssetPtr asset(a);
  CHECK(asset_joint_count(a) == c.rig.skeleton.joints.size());
  const double diagonal = offline::bounding_box_diagonal(c.mesh.positions);
  SkeletonPose rest(a);
  CHECK(max_distance(rest.lrc(), c.mesh.positions) <= 1e-5 * diagonal);
  CHECK(max_distance(rest.lbs(), c.mesh.positions) <= 1e-5 * diagonal);
  SkeletonPose bent(a);
  bent.rotate("leg2L_3", 1, 0, 0, 60);
  const std::vector<Eigen::Vector3d> x = bent.lrc(), lbs = bent.lbs();
  // The foot (leg2L's last joint's core) follows the knee as LBS moves it; the body and
  // the other legs (their own components, far from the knee) stay at rest.
  double foot_moved = 0, foot_off = 0, others = 0;
  const int32_t foot = find_joint(a, "leg2L_6");
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v) {
    const uint32_t first = c.rig.weights.begin[v], last = c.rig.weights.begin[v + 1];
    const bool on_foot = last - first == 1 && int32_t(c.rig.weights.joint[first]) == foot;
    const std::string name = c.rig.skeleton.joints[c.rig.weights.joint[first]].name;
    const double moved = (x[v] - c.mesh.positions[v]).norm();
    if (on_foot)
      foot_moved = std::max(foot_moved, moved), foot_off = std::max(foot_off, (x[v] - lbs[v]).norm());
    if (name.rfind("leg2L", 0) != 0 && name.rfind("spine", 0) != 0) others = std::max(others, moved);
  }
  MESSAGE("knee 60 degrees: foot moved " << foot_moved / diagonal << " of the bbox, " << foot_off / diagonal
                                         << " from LBS; other legs " << others / diagonal);
  CHECK(foot_moved > 0.05 * diagonal);
  CHECK(foot_off <= 1e-4 * diagonal);
  CHECK(others <= 1e-5 * diagonal);
}
