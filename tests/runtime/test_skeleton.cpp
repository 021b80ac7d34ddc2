// The skeleton of a skinned asset (lrc.hpp "Skeleton"): what the bake keeps, forward
// kinematics, handle transforms from joints (twists beyond 180 degrees), and the
// linear-blend-skinning comparison, on the procedural skinned arm.
#include "skinned_arm.hpp"

#include "lrc/format.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

double bbox_diagonal(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const auto& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

// Mean distance to the forearm bone's axis (the line x = 0, y = 1 along z) of the
// wrist's blend zone: the vertices weighted by both elbow and wrist.
double wrist_zone_radius(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& rest) {
  double sum = 0;
  int n = 0;
  for (size_t v = 0; v < x.size(); ++v) {
    const double z = rest[v].z();
    if (z <= offline::kArmWrist - offline::kArmWristZone || z >= offline::kArmWrist + offline::kArmWristZone)
      continue;
    sum += std::hypot(x[v].x(), x[v].y() - 1.0);
    ++n;
  }
  REQUIRE(n > 100);
  return sum / n;
}

Eigen::Matrix4d column_major(const float* m) {
  Eigen::Matrix4d r;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) r(k, c) = m[4 * c + k];
  return r;
}

}  // namespace

TEST_CASE(
    "skeleton: the bake keeps the rig's joints, hierarchy, rest transforms, inverse binds and handle links") {
  const BakedArm& b = arm();
  const Asset* a = b.asset.get();
  const offline::Skeleton& sk = b.sample.rig.skeleton;
  REQUIRE(asset_joint_count(a) == 3);
  const std::vector<Eigen::Matrix4d> rest_world = sk.rest_world();
  for (uint32_t j = 0; j < 3; ++j) {
    JointInfo info;
    REQUIRE(asset_joint_info(a, j, &info) == Status::ok);
    CHECK(std::string(info.name) == sk.joints[j].name);
    CHECK(info.parent == sk.joints[j].parent);
    CHECK(find_joint(a, info.name) == int32_t(j));
    // Each joint drives the handle of its own name.
    REQUIRE(info.handle >= 0);
    HandleInfo h;
    REQUIRE(asset_handle_info(a, uint32_t(info.handle), &h) == Status::ok);
    CHECK(std::string(h.name) == info.name);
    for (int k = 0; k < 3; ++k)
      CHECK(info.rest.translation[k] == doctest::Approx(sk.joints[j].rest.translation[k]));
    const Eigen::Vector4d q = sk.joints[j].rest.rotation.coeffs();
    for (int k = 0; k < 4; ++k) CHECK(info.rest.rotation[k] == doctest::Approx(q[k]));
    CHECK((column_major(info.rest_world) - rest_world[j]).cwiseAbs().maxCoeff() < 1e-6);
    CHECK((column_major(info.inverse_bind) - sk.joints[j].inverse_bind).cwiseAbs().maxCoeff() < 1e-6);
  }
  float above[16];
  REQUIRE(asset_skeleton_above_roots(a, above) == Status::ok);
  CHECK((column_major(above) - sk.above_roots).cwiseAbs().maxCoeff() == 0);
  CHECK(find_joint(a, "knee") == -1);
  CHECK(find_joint(a, nullptr) == -1);
  JointInfo info;
  CHECK(asset_joint_info(a, 3, &info) == Status::invalid_argument);
  CHECK(asset_joint_info(nullptr, 0, &info) == Status::invalid_argument);
}

TEST_CASE("skeleton: an asset baked without a rig has no skeleton sections and no joints") {
  const BakedArm& b = arm();
  offline::BakeOptions options;  // no rig
  const std::vector<uint8_t> bytes =
      offline::bake_asset(b.sample.mesh, {}, offline::build_topology(b.sample.mesh), b.sample.rois, options)
          .bytes;
  const auto* h = reinterpret_cast<const format::Header*>(bytes.data());
  CHECK(h->section_count == format::kRequiredSectionCount);
  const auto* hs = reinterpret_cast<const format::Header*>(b.bytes.data());
  CHECK(hs->section_count == format::kRequiredSectionCount + 3);  // SKEL, SKIN, ANIM
  Asset* a = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &a) == Status::ok);
  AssetPtr keep(a);
  CHECK(asset_joint_count(a) == 0);
  CHECK(find_joint(a, "elbow") == -1);
  CHECK(skin_workspace_size(a) == 0);
  std::vector<JointLocal> locals(3);
  std::vector<float> worlds(48);
  CHECK(joint_world_matrices(a, locals.data(), 3, worlds.data()) == Status::invalid_argument);
  // The rest of the asset is the same bake: the rig only adds its sections.
  CHECK(bytes.size() < b.bytes.size());
}

TEST_CASE(
    "skeleton: forward kinematics of the rest locals gives the rest world matrices; a hand-computed bend") {
  const Asset* a = arm().asset.get();
  SkeletonPose p(a);
  REQUIRE(joint_world_matrices(a, p.locals.data(), 3, p.worlds.data()) == Status::ok);
  for (uint32_t j = 0; j < 3; ++j) {
    JointInfo info;
    REQUIRE(asset_joint_info(a, j, &info) == Status::ok);
    for (int k = 0; k < 16; ++k)
      CHECK(p.worlds[16 * j + k] == doctest::Approx(info.rest_world[k]).epsilon(1e-6));
  }
  // Shoulder bent 90 degrees about x: the elbow goes from (0, 1, 1.6) to (0, 1 - 1.6, 0).
  p.rotate("shoulder", 1, 0, 0, 90);
  REQUIRE(joint_world_matrices(a, p.locals.data(), 3, p.worlds.data()) == Status::ok);
  CHECK(p.worlds[16 + 12] == doctest::Approx(0).epsilon(1e-6));
  CHECK(p.worlds[16 + 13] == doctest::Approx(1 - offline::kArmElbow).epsilon(1e-6));
  CHECK(std::fabs(p.worlds[16 + 14]) < 1e-6);
  // The elbow's local x (its rest rotation turns it 90 degrees about the bone) is the world y:
  // rotating the elbow about its local x bends the forearm in the yz plane.
  SkeletonPose e(a);
  e.rotate("elbow", 1, 0, 0, 90);
  REQUIRE(joint_world_matrices(a, e.locals.data(), 3, e.worlds.data()) == Status::ok);
  const Eigen::Matrix4d w = column_major(&e.worlds[32]);  // the wrist follows
  CHECK(w(0, 3) == doctest::Approx(offline::kArmWrist - offline::kArmElbow).epsilon(1e-5));
  CHECK(w(1, 3) == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(w(2, 3) == doctest::Approx(offline::kArmElbow).epsilon(1e-5));
}

TEST_CASE("skeleton: every joint at rest gives the rest pose, in lrc and in linear blend skinning") {
  const BakedArm& b = arm();
  SkeletonPose p(b.asset.get());
  const std::vector<Eigen::Vector3d>& rest = b.sample.mesh.positions;
  const double diag = bbox_diagonal(rest);
  const std::vector<Eigen::Vector3d> x = p.lrc();
  CHECK(max_distance(x, rest) < 1e-5 * diag);
  CHECK(max_distance(p.lbs(), rest) < 1e-5 * diag);
  for (const HandleTransform& h : p.handles) {
    for (int k = 0; k < 3; ++k) CHECK(std::fabs(h.rotation_vector[k]) < 1e-6);
    CHECK(h.has_rotation_vector == 1);
  }
}

TEST_CASE("skeleton: a rigid motion of the root moves the whole mesh rigidly") {
  const BakedArm& b = arm();
  SkeletonPose p(b.asset.get());
  p.rotate("shoulder", 0.3, -1, 0.5, 70);
  p.locals[0].translation[0] = 0.4f, p.locals[0].translation[1] = -0.2f, p.locals[0].translation[2] = 0.7f;
  const std::vector<Eigen::Vector3d> x = p.lrc();
  // The expected rigid map: D_shoulder = W W_rest^-1.
  JointInfo info;
  REQUIRE(asset_joint_info(b.asset.get(), 0, &info) == Status::ok);
  const Eigen::Matrix4d d = column_major(&p.worlds[0]) * column_major(info.rest_world).inverse();
  std::vector<Eigen::Vector3d> expect;
  for (const auto& r : b.sample.mesh.positions) expect.push_back((d * r.homogeneous()).head<3>());
  const double diag = bbox_diagonal(b.sample.mesh.positions);
  CHECK(max_distance(x, expect) < 1e-5 * diag);
  CHECK(max_distance(p.lbs(), expect) < 1e-5 * diag);
  CHECK(max_distance(p.lrc(Blend::linear), expect) < 1e-5 * diag);
}

TEST_CASE("skeleton: a forearm twisted 150 degrees keeps its blend zone's radius; LBS candy-wraps") {
  // The wrist turned about the forearm's bone (its local z); the twist spreads over
  // the wrist's wide blend zone.
  const BakedArm& b = arm();
  SkeletonPose p(b.asset.get());
  p.rotate("wrist", 0, 0, 1, 150);
  const std::vector<Eigen::Vector3d>& rest = b.sample.mesh.positions;
  const std::vector<Eigen::Vector3d> x = p.lrc();
  const std::vector<Eigen::Vector3d> l = p.lbs();
  const double r0 = wrist_zone_radius(rest, rest);
  const double r_lrc = wrist_zone_radius(x, rest) / r0, r_lbs = wrist_zone_radius(l, rest) / r0;
  const double v0 = volume(rest, b.sample.mesh.faces);
  const double v_lrc = volume(x, b.sample.mesh.faces) / v0, v_lbs = volume(l, b.sample.mesh.faces) / v0;
  MESSAGE("150-degree twist: blend-zone radius lrc " << r_lrc << " LBS " << r_lbs << "; volume lrc " << v_lrc
                                                     << " LBS " << v_lbs);
  CHECK(r_lrc >= 0.95);
  CHECK(r_lbs < 0.75);
  // Measured 0.976 (LBS 0.863): a 1 % target is not reached on this sample,
  // whose twist zone is a large part of the mesh; lrc loses less than a fifth of LBS's volume.
  CHECK(v_lrc >= 0.97);
  CHECK(1 - v_lrc < 0.2 * (1 - v_lbs));
}

TEST_CASE("skeleton: a 120-degree elbow bend loses at most 2.5 % of the volume (with refinement)") {
  const BakedArm& b = arm();
  SkeletonPose p(b.asset.get());
  p.rotate("elbow", 1, 0, 0, 120);
  const std::vector<Eigen::Vector3d> x = p.lrc(Blend::rotation, kRecommendedIterations);
  const double v0 = volume(b.sample.mesh.positions, b.sample.mesh.faces);
  const double v_lrc = volume(x, b.sample.mesh.faces) / v0, v_lbs = volume(p.lbs(), b.sample.mesh.faces) / v0;
  const double v_one_shot = volume(p.lrc(), b.sample.mesh.faces) / v0;
  MESSAGE("120-degree bend: volume lrc refined " << v_lrc << ", one-shot " << v_one_shot << ", LBS "
                                                 << v_lbs);
  // Measured 0.980 refined (LBS 0.982): on a bend lrc does not beat LBS's volume here.
  CHECK(v_lrc >= 0.975);
  CHECK(v_lrc <= 1.02);
  // The wrist handle follows its joint exactly.
  JointInfo wrist;
  REQUIRE(asset_joint_info(b.asset.get(), 2, &wrist) == Status::ok);
  const Eigen::Matrix4d d = column_major(&p.worlds[32]) * column_major(wrist.rest_world).inverse();
  HandleInfo h;
  REQUIRE(asset_handle_info(b.asset.get(), uint32_t(wrist.handle), &h) == Status::ok);
  for (uint32_t k = 0; k < h.vertex_count; ++k) {
    const Eigen::Vector3d& r = b.sample.mesh.positions[h.vertices[k]];
    CHECK((x[h.vertices[k]] - (d * r.homogeneous()).head<3>()).norm() < 1e-5);
  }
}

TEST_CASE(
    "skeleton: a 270-degree twist spreads monotonically along the forearm (rotation vectors beyond 180)") {
  const BakedArm& b = arm();
  SkeletonPose p(b.asset.get());
  p.rotate("wrist", 0, 0, 1, 270);
  const std::vector<Eigen::Vector3d> x = p.lrc();
  // The wrist's delta as a rotation vector: 270 degrees about +z (a matrix says -90).
  CHECK(p.rotation_vectors[6 + 2] == doctest::Approx(1.5 * kPi).epsilon(1e-5));
  CHECK(std::fabs(p.rotation_vectors[3 + 2]) < 1e-6);  // the elbow stays
  const int32_t wrist_handle = find_handle(b.asset.get(), "arm/wrist");
  REQUIRE(wrist_handle >= 0);
  CHECK(p.handles[size_t(wrist_handle)].rotation_vector[2] == doctest::Approx(1.5 * kPi).epsilon(1e-5));
  // Per ring (the vertex at angle 0 of each cross-section, vertex ring * 24), the
  // twist angle about the bone, unwrapped ring by ring from the shoulder side.
  const std::vector<Eigen::Vector3d>& rest = b.sample.mesh.positions;
  const size_t rings = (rest.size() - 2) / 24;
  double angle = 0, previous = 0;
  bool monotonic = true;
  for (size_t r = 0; r < rings; ++r) {
    const Eigen::Vector3d& q = x[r * 24];
    const double raw = std::atan2(q.y() - 1.0, q.x());
    double step = raw - previous;
    while (step > kPi) step -= 2 * kPi;
    while (step <= -kPi) step += 2 * kPi;
    if (r) angle += step;
    previous = raw;
    if (step < -1e-3) monotonic = false;
    if (rest[r * 24].z() > offline::kArmWrist + offline::kArmWristZone) break;
  }
  CHECK(monotonic);
  CHECK(angle == doctest::Approx(1.5 * kPi).epsilon(1e-3));
}

TEST_CASE("skeleton: linear blend skinning checked by hand on a two-joint bar") {
  // A bar along z; joint 0 at the origin, joint 1 at z = 1 with rest rotation 90
  // degrees about z. Vertex weights: 0.5 / 0.5 everywhere. Joint 1 turned a further
  // 90 degrees about its local x (= world y after the rest roll):
  offline::SkinnedSample s;
  s.mesh = offline::make_bar(4, 3, 0.5, 2.0);
  s.rig.skeleton =
      two_joint_skeleton(Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ())));
  for (uint32_t v = 0; v < s.mesh.positions.size(); ++v) {
    s.rig.weights.begin.push_back(uint32_t(s.rig.weights.joint.size()));
    s.rig.weights.joint.insert(s.rig.weights.joint.end(), {0, 1});
    s.rig.weights.weight.insert(s.rig.weights.weight.end(), {0.5, 0.5});
  }
  s.rig.weights.begin.push_back(uint32_t(s.rig.weights.joint.size()));
  const offline::RoiSpec roi = bar_roi(s.mesh.positions);
  offline::BakeOptions options;
  options.rig = &s.rig;
  const std::vector<uint8_t> bytes =
      offline::bake_asset(s.mesh, {}, offline::build_topology(s.mesh), {roi}, options).bytes;
  Asset* a = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &a) == Status::ok);
  AssetPtr keep(a);
  SkeletonPose p(a);
  p.rotate("b", 1, 0, 0, 90);
  const std::vector<Eigen::Vector3d> x = p.lbs();
  // By hand: joint b's local x is world y (the rest roll), so D_1 rotates 90 degrees
  // about the world y axis through (0, 0, 1): (x, y, z) -> (z - 1, y, 1 - x).
  // LBS: 0.5 * identity + 0.5 * D_1.
  for (size_t v = 0; v < x.size(); ++v) {
    const Eigen::Vector3d& r = s.mesh.positions[v];
    const Eigen::Vector3d d1(r.z() - 1, r.y(), 1 - r.x());
    const Eigen::Vector3d expect = 0.5 * r + 0.5 * d1;
    CHECK((x[v] - expect).norm() < 1e-6);
  }
  // The vertex (0.5, 0, 2): 0.5 (0.5, 0, 2) + 0.5 (1, 0, 0.5) = (0.75, 0, 1.25).
  for (size_t v = 0; v < x.size(); ++v)
    if ((s.mesh.positions[v] - Eigen::Vector3d(0.5, 0, 2)).norm() < 1e-12)
      CHECK((x[v] - Eigen::Vector3d(0.75, 0, 1.25)).norm() < 1e-6);
}

TEST_CASE(
    "skeleton: handle transforms from joint world matrices agree with those from locals within 180 degrees") {
  const BakedArm& b = arm();
  SkeletonPose p(b.asset.get());
  p.rotate("shoulder", 0, 1, 0, 40);
  p.rotate("elbow", 1, 0.2, 0, 100);
  p.rotate("wrist", 0, 0, 1, 20);  // every composed rotation stays below 180 degrees
  REQUIRE(p.solve() == Status::ok);
  std::vector<HandleTransform> from_worlds(p.handles.size());
  REQUIRE(handle_transforms_from_joint_worlds(b.asset.get(), p.worlds.data(), 3, from_worlds.data(),
                                              from_worlds.size()) == Status::ok);
  for (size_t h = 0; h < p.handles.size(); ++h) {
    for (int k = 0; k < 9; ++k)
      CHECK(from_worlds[h].linear[k] == doctest::Approx(p.handles[h].linear[k]).epsilon(1e-6));
    for (int k = 0; k < 3; ++k) {
      CHECK(from_worlds[h].translation[k] == doctest::Approx(p.handles[h].translation[k]).epsilon(1e-5));
      CHECK(from_worlds[h].rotation_vector[k] ==
            doctest::Approx(p.handles[h].rotation_vector[k]).epsilon(1e-5));
    }
  }
}

TEST_CASE("skeleton: bad inputs are refused with nothing written") {
  const BakedArm& b = arm();
  const Asset* a = b.asset.get();
  SkeletonPose p(a);
  const std::vector<HandleTransform> before = p.handles;
  CHECK(handle_transforms_from_joints(a, p.locals.data(), 2, p.worlds.data(), p.rotation_vectors.data(),
                                      p.handles.data(), p.handles.size()) == Status::invalid_argument);
  CHECK(handle_transforms_from_joints(a, p.locals.data(), 3, p.worlds.data(), p.rotation_vectors.data(),
                                      p.handles.data(), 1) == Status::invalid_argument);
  std::vector<float> worlds_before = p.worlds;
  p.locals[1].rotation[0] = std::nanf("");
  CHECK(p.solve() == Status::bad_transform);
  p.locals[1].rotation[0] = 0, p.locals[1].rotation[3] = 0, p.locals[1].rotation[2] = 0;
  CHECK(p.solve() == Status::bad_transform);  // a zero quaternion
  REQUIRE(joint_rest_locals(a, p.locals.data(), 3) == Status::ok);
  p.locals[2].scale[1] = 0;
  CHECK(p.solve() == Status::bad_transform);
  CHECK(p.worlds == worlds_before);
  CHECK(std::memcmp(p.handles.data(), before.data(), before.size() * sizeof(HandleTransform)) == 0);
  // A singular world matrix for the LBS helper.
  std::vector<float> worlds(48, 0.0f);
  const size_t ws = skin_workspace_size(a);
  void* w = std::aligned_alloc(kWorkspaceAlignment, ws);
  std::vector<float> out(3 * asset_render_vertex_count(a), 7.0f);
  VertexOutput o;
  o.positions = out.data();
  o.vertex_count = asset_render_vertex_count(a);
  CHECK(skin_linear_blend(a, worlds.data(), 3, w, ws, o) == Status::bad_transform);
  CHECK(skin_linear_blend(a, worlds.data(), 3, w, ws - 64, o) == Status::workspace_too_small);
  REQUIRE(joint_rest_locals(a, p.locals.data(), 3) == Status::ok);
  REQUIRE(joint_world_matrices(a, p.locals.data(), 3, worlds.data()) == Status::ok);
  o.vertex_count -= 1;
  CHECK(skin_linear_blend(a, worlds.data(), 3, w, ws, o) == Status::output_too_small);
  o.vertex_count += 1;
  CHECK(skin_linear_blend(a, worlds.data(), 2, w, ws, o) == Status::invalid_argument);
  std::free(w);
  CHECK(std::all_of(out.begin(), out.end(), [](float v) { return v == 7.0f; }));
}
