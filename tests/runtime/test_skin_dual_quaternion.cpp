// skin_dual_quaternion (Kavan et al. 2008) against truths it does not share code
// with: the rest pose and one rigid motion of the whole skeleton (where DQS is that
// motion of the rest positions), a double-precision DQS written here with Eigen's
// quaternions from the offline rig (bind positions, weights, inverse binds), and the
// closed form of two rotations about one line blended along the shorter arc (the
// antipodality fix), on the procedural arm and on CesiumMan.
#include "skinned_arm.hpp"

#include "lrc/lrc.h"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/topology.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A skinned asset with the offline rig it was baked from.
struct Skinned {
  offline::Rig rig;
  std::vector<Eigen::Vector3d> rest;  // the mesh's rest positions (welded)
  std::vector<uint8_t> bytes;
  AssetPtr asset;
};

const Skinned* cesium_man() {
  static std::unique_ptr<Skinned> c;
  if (c) return c.get();
  const std::string path = shared_mesh("cesium-man.glb");
  if (path.empty()) return nullptr;  // skipped, with a message
  const offline::ImportedMesh m = offline::import_mesh_file(path);
  c = std::make_unique<Skinned>();
  c->bytes = bake_skin_rig(m);
  c->rig = m.rig;
  c->rest = m.mesh.positions;
  Asset* a = nullptr;
  REQUIRE(load_asset(c->bytes.data(), c->bytes.size(), &a) == Status::ok);
  c->asset.reset(a);
  REQUIRE(asset_has_bind_pose(a));
  return c.get();
}

const Skinned* procedural_arm() {
  static std::unique_ptr<Skinned> c;
  if (c) return c.get();
  c = std::make_unique<Skinned>();
  c->rig = arm().sample.rig;
  c->rest = arm().sample.mesh.positions;
  c->asset.reset(nullptr);
  return c.get();
}

const Asset* asset_of(const Skinned* s) { return s->asset ? s->asset.get() : arm().asset.get(); }

std::vector<Eigen::Vector3d> skin(const Asset* a, SkinMethod method, const std::vector<float>& worlds,
                                  std::vector<float>* normals = nullptr) {
  return skinned_positions(a, method, worlds, normals);
}

Eigen::Matrix4d world_of(const std::vector<float>& worlds, size_t j) {
  Eigen::Matrix4d m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m(r, c) = worlds[16 * j + 4 * size_t(c) + size_t(r)];
  return m;
}

// Dual quaternion skinning in double, from the offline rig: per joint its skinning
// matrix S_j = W_j IB_j split into a uniform scale, a rotation (Eigen's quaternion
// of the matrix) and a translation; per vertex the unit dual quaternions, each on
// the strongest joint's hemisphere, blended, normalized, and applied to the bind
// position scaled by the blended scale.
std::vector<Eigen::Vector3d> reference_dqs(const Skinned& s, const std::vector<float>& worlds) {
  const offline::Skeleton& sk = s.rig.skeleton;
  std::vector<Eigen::Quaterniond> real(sk.joints.size()), dual(sk.joints.size());
  std::vector<double> scale(sk.joints.size());
  for (size_t j = 0; j < sk.joints.size(); ++j) {
    const Eigen::Matrix4d m = world_of(worlds, j) * sk.joints[j].inverse_bind;
    scale[j] = std::cbrt(m.topLeftCorner<3, 3>().determinant());
    real[j] = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>() / scale[j])).normalized();
    const Eigen::Vector3d t = m.block<3, 1>(0, 3);
    const Eigen::Quaterniond tq(0, t.x(), t.y(), t.z());
    dual[j].coeffs() = 0.5 * (tq * real[j]).coeffs();
  }
  const bool bind = !s.rig.bind_positions.empty();
  const offline::SkinWeights& w = s.rig.weights;
  std::vector<Eigen::Vector3d> x(s.rest.size());
  for (size_t v = 0; v < x.size(); ++v) {
    uint32_t strongest = w.begin[v];
    for (uint32_t e = w.begin[v]; e < w.begin[v + 1]; ++e)
      if (w.weight[e] > w.weight[strongest]) strongest = e;
    const Eigen::Quaterniond& pivot = real[w.joint[strongest]];
    Eigen::Vector4d b0 = Eigen::Vector4d::Zero(), be = Eigen::Vector4d::Zero();
    double sc = 0;
    for (uint32_t e = w.begin[v]; e < w.begin[v + 1]; ++e) {
      const double sign = real[w.joint[e]].coeffs().dot(pivot.coeffs()) < 0 ? -1.0 : 1.0;
      b0 += sign * w.weight[e] * real[w.joint[e]].coeffs();
      be += sign * w.weight[e] * dual[w.joint[e]].coeffs();
      sc += w.weight[e] * scale[w.joint[e]];
    }
    const double n = b0.norm();
    Eigen::Quaterniond c0, ce;
    c0.coeffs() = b0 / n;
    ce.coeffs() = be / n;
    const Eigen::Vector3d t = 2.0 * (ce * c0.conjugate()).vec();
    const Eigen::Vector3d p = bind ? s.rig.bind_positions[v] : s.rest[v];
    x[v] = c0 * (sc * p) + t;
  }
  return x;
}

double diagonal(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const Eigen::Vector3d& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

}  // namespace

TEST_CASE(
    "DQS: at rest and under one rigid motion of the whole skeleton it is that motion of the rest pose, as "
    "LBS is") {
  for (const Skinned* s : {procedural_arm(), cesium_man()}) {
    if (!s) continue;  // CesiumMan absent: skipped, with a message
    const Asset* a = asset_of(s);
    SkeletonPose p(a);
    REQUIRE(p.solve() == Status::ok);
    const double diag = diagonal(s->rest);
    std::vector<float> lbs_normals, dqs_normals;
    const std::vector<Eigen::Vector3d> lbs = skin(a, skin_linear_blend, p.worlds, &lbs_normals);
    const std::vector<Eigen::Vector3d> dqs = skin(a, skin_dual_quaternion, p.worlds, &dqs_normals);
    CHECK(max_distance(dqs, s->rest) / diag < 1e-6);
    CHECK(max_distance(dqs, lbs) / diag < 1e-6);
    double normal_gap = 0;
    for (size_t k = 0; k < lbs_normals.size(); ++k)
      normal_gap = std::max(normal_gap, double(std::fabs(lbs_normals[k] - dqs_normals[k])));
    CHECK(normal_gap < 1e-5);
    // G W_j for every joint: a rigid motion of the whole character.
    const Eigen::Affine3d g = Eigen::Translation3d(0.3 * diag, -0.1 * diag, 0.2 * diag) *
                              Eigen::AngleAxisd(70 * kPi / 180, Eigen::Vector3d(1, 2, 3).normalized());
    std::vector<float> moved(p.worlds.size());
    for (size_t j = 0; j < asset_joint_count(a); ++j) {
      const Eigen::Matrix4d m = g.matrix() * world_of(p.worlds, j);
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) moved[16 * j + 4 * size_t(c) + size_t(r)] = float(m(r, c));
    }
    std::vector<Eigen::Vector3d> truth(s->rest.size());
    for (size_t v = 0; v < truth.size(); ++v) truth[v] = g * s->rest[v];
    const double err = max_distance(skin(a, skin_dual_quaternion, moved), truth) / diag;
    MESSAGE(std::string(s->asset ? "CesiumMan" : "procedural arm")
            << ": DQS under a rigid motion of the skeleton, " << err << " of the diagonal off it");
    CHECK(err < 1e-5);
  }
}

TEST_CASE("DQS: posed arm and CesiumMan equal a double-precision DQS written from the offline rig") {
  struct Case {
    const Skinned* s;
    const char* name;
    std::vector<std::pair<std::string, Eigen::Vector4d>> edits;  // joint, axis xyz and degrees
  };
  std::vector<Case> cases = {{procedural_arm(), "arm", {{"wrist", {0, 0, 1, 150}}, {"elbow", {1, 0, 0, 60}}}},
                             {procedural_arm(), "arm 200 twist", {{"wrist", {0, 0, 1, 200}}}}};
  if (cesium_man())
    cases.push_back({cesium_man(),
                     "CesiumMan",
                     {{"Skeleton_arm_joint_L__3_", {0.3, 1, 0.2, 150}},
                      {"Skeleton_arm_joint_L__4_", {0, 0, 1, 70}},
                      {"Skeleton_neck_joint_1", {0, 1, 0, 80}}}});
  for (const Case& c : cases) {
    CAPTURE(std::string(c.name));
    const Asset* a = asset_of(c.s);
    SkeletonPose p(a);
    for (const auto& [joint, e] : c.edits) {
      if (find_joint(a, joint.c_str()) < 0)
        continue;  // a joint name this file lacks: the others still pose it
      p.rotate(joint.c_str(), e.x(), e.y(), e.z(), e.w());
    }
    REQUIRE(p.solve() == Status::ok);
    const double diag = diagonal(c.s->rest);
    const std::vector<Eigen::Vector3d> dqs = skin(a, skin_dual_quaternion, p.worlds),
                                       ref = reference_dqs(*c.s, p.worlds);
    const std::vector<Eigen::Vector3d> lbs = skin(a, skin_linear_blend, p.worlds);
    const double err = max_distance(dqs, ref) / diag, apart = max_distance(lbs, ref) / diag;
    MESSAGE(std::string(c.name) << ": runtime DQS " << err
                                << " of the diagonal from the double reference (LBS " << apart
                                << " from it)");
    CHECK(err < 1e-5);
    CHECK(apart > 100 * err);  // the pose is one where DQS and LBS differ
  }
}

TEST_CASE(
    "DQS: a 200-degree twist blends along the shorter arc (antipodality): the closed form about the bone") {
  const Asset* a = arm().asset.get();
  const offline::SkinWeights& w = arm().sample.rig.weights;
  const int32_t elbow = find_joint(a, "elbow"), wrist = find_joint(a, "wrist");
  REQUIRE(elbow >= 0);
  REQUIRE(wrist >= 0);
  JointInfo info;
  REQUIRE(asset_joint_info(a, uint32_t(wrist), &info) == Status::ok);
  const Eigen::Matrix4d rest_world = Eigen::Map<const Eigen::Matrix4f>(info.rest_world).cast<double>();
  const Eigen::Vector3d centre = rest_world.block<3, 1>(0, 3),
                        axis = rest_world.block<3, 1>(0, 2).normalized();
  const std::vector<Eigen::Vector3d>& rest = arm().sample.mesh.positions;
  const double diag = diagonal(rest);
  for (const double degrees : {160.0, 200.0, 300.0}) {
    CAPTURE(degrees);
    SkeletonPose p(a);
    p.rotate("wrist", 0, 0, 1, degrees);
    REQUIRE(p.solve() == Status::ok);
    const std::vector<Eigen::Vector3d> x = skin(a, skin_dual_quaternion, p.worlds);
    // On the shorter arc the wrist's turn is theta - 360 beyond 180 degrees.
    const double theta = (degrees > 180 ? degrees - 360 : degrees) * kPi / 180,
                 long_theta = degrees * kPi / 180;
    double worst = 0, unfixed = 0;
    size_t checked = 0;
    for (size_t v = 0; v < rest.size(); ++v) {
      if (w.begin[v + 1] - w.begin[v] != 2) continue;
      double we = 0, ww = 0;
      for (uint32_t e = w.begin[v]; e < w.begin[v + 1]; ++e) {
        if (int32_t(w.joint[e]) == elbow) we = w.weight[e];
        if (int32_t(w.joint[e]) == wrist) ww = w.weight[e];
      }
      if (we <= 0 || ww <= 0 || we + ww < 1 - 1e-9) continue;
      // normalize(we + ww q(theta)) turns by phi about the same line.
      const double phi = 2 * std::atan2(ww * std::sin(theta / 2), we + ww * std::cos(theta / 2));
      const double phi_long =
          2 * std::atan2(ww * std::sin(long_theta / 2), we + ww * std::cos(long_theta / 2));
      const Eigen::Vector3d expected = centre + Eigen::AngleAxisd(phi, axis) * (rest[v] - centre);
      const Eigen::Vector3d long_way = centre + Eigen::AngleAxisd(phi_long, axis) * (rest[v] - centre);
      worst = std::max(worst, (x[v] - expected).norm() / diag);
      unfixed = std::max(unfixed, (x[v] - long_way).norm() / diag);
      ++checked;
    }
    MESSAGE(degrees << " degrees: " << checked << " vertices on the elbow and wrist only, worst " << worst
                    << " of the diagonal from the closed form (blending the long way round: " << unfixed
                    << ")");
    CHECK(checked >= 20);
    CHECK(worst < 1e-5);
    if (degrees > 180) CHECK(unfixed > 0.01);  // the long way round is visibly elsewhere
  }
}

TEST_CASE(
    "DQS: the contract of skin_linear_blend (errors leave the output untouched) and the C API's same bits") {
  const Asset* a = arm().asset.get();
  SkeletonPose p(a);
  p.rotate("wrist", 0, 0, 1, 120);
  REQUIRE(p.solve() == Status::ok);
  const uint32_t n = asset_render_vertex_count(a);
  const size_t ws = skin_workspace_size(a);
  void* w = std::aligned_alloc(kWorkspaceAlignment, ws);
  std::vector<float> pos(3 * size_t(n), 7.0f), c_pos(3 * size_t(n), 7.0f);
  VertexOutput o;
  o.positions = pos.data();
  o.vertex_count = n;
  std::vector<float> bad = p.worlds;
  bad[5] = std::nanf("");
  CHECK(skin_dual_quaternion(a, bad.data(), p.locals.size(), w, ws, o) == Status::bad_transform);
  CHECK(skin_dual_quaternion(a, p.worlds.data(), p.locals.size(), w, ws - 64, o) ==
        Status::workspace_too_small);
  CHECK(skin_dual_quaternion(a, p.worlds.data(), p.locals.size() - 1, w, ws, o) == Status::invalid_argument);
  CHECK(skin_dual_quaternion(a, p.worlds.data(), p.locals.size(), static_cast<char*>(w) + 4, ws, o) ==
        Status::invalid_argument);
  o.vertex_count = n - 1;
  CHECK(skin_dual_quaternion(a, p.worlds.data(), p.locals.size(), w, ws, o) == Status::output_too_small);
  CHECK(std::all_of(pos.begin(), pos.end(), [](float v) { return v == 7.0f; }));
  o.vertex_count = n;
  REQUIRE(skin_dual_quaternion(a, p.worlds.data(), p.locals.size(), w, ws, o) == Status::ok);
  lrc_vertex_output co;
  std::memset(&co, 0, sizeof co);
  co.positions = c_pos.data();
  co.position_stride = 12;
  co.vertex_count = n;
  REQUIRE(lrc_skin_dual_quaternion(reinterpret_cast<const lrc_asset*>(a), p.worlds.data(), p.locals.size(), w,
                                   ws, &co) == LRC_STATUS_OK);
  CHECK(std::memcmp(pos.data(), c_pos.data(), pos.size() * sizeof(float)) == 0);
  std::free(w);
}
