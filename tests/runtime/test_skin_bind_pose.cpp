// The bind pose of a skinned asset (BIND, docs/format.md "Skeleton"): the runtime's
// linear blend skinning is exact glTF skinning sum_j w_j W_j IB_j x_bind, also when
// the rest pose is not the bind pose; the loader checks the section.
#include "skinned_arm.hpp"

#include "support/asset_edit.hpp"
#include "support/test_support.hpp"

#include "lrc/format.hpp"
#include "lrc/lrc.h"
#include "lrc/offline/animation.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/rig.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The runtime's joint locals as the offline reference's.
std::vector<offline::JointTransform> offline_locals(const std::vector<JointLocal>& locals) {
  std::vector<offline::JointTransform> t(locals.size());
  for (size_t j = 0; j < locals.size(); ++j) {
    t[j].translation =
        Eigen::Vector3d(locals[j].translation[0], locals[j].translation[1], locals[j].translation[2]);
    t[j].rotation = Eigen::Quaterniond(locals[j].rotation[3], locals[j].rotation[0], locals[j].rotation[1],
                                       locals[j].rotation[2])
                        .normalized();
    t[j].scale = Eigen::Vector3d(locals[j].scale[0], locals[j].scale[1], locals[j].scale[2]);
  }
  return t;
}

// The offline linear-blend-skinning reference of the pose's locals.
std::vector<Eigen::Vector3d> reference_lbs(const offline::Rig& rig, const std::vector<JointLocal>& locals) {
  const std::vector<Eigen::Matrix4d> world =
      offline::joint_world_matrices(rig.skeleton, offline_locals(locals));
  return offline::linear_blend_skinning(rig.bind_positions, rig.weights,
                                        offline::skinning_matrices(rig.skeleton, world));
}

// A skinned mesh baked as `lrc-bake --rig skin` does, loaded; it has its bind pose.
AssetPtr bake_rig(const offline::ImportedMesh& m) {
  const offline::Topology topo = offline::build_topology(m.mesh);
  offline::BakeOptions options;
  options.rig = &m.rig;
  const std::vector<uint8_t> bytes =
      offline::bake_asset(m.mesh, m.render, m.attributes, topo, {offline::rig_from_skin(m.mesh, topo, m.rig)},
                          options)
          .bytes;
  Asset* a = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &a) == Status::ok);
  AssetPtr keep(a);
  REQUIRE(asset_has_bind_pose(a));
  return keep;
}

// A bar along z (bind pose, straight) with two joints; the rest pose bends joint
// "b" 50 degrees about x, so rest != bind and W_j W_j_rest^-1 on the rest positions
// is not LBS in the blend zone.
struct BentBar {
  offline::SkinnedSample s;
  std::vector<uint8_t> bytes;
  AssetPtr asset;
};

BentBar bent_bar() {
  BentBar b;
  offline::SkinnedSample& s = b.s;
  s.mesh = offline::make_bar(4, 8, 0.5, 2.0);
  s.rig.skeleton =
      two_joint_skeleton(Eigen::Quaterniond(Eigen::AngleAxisd(50 * kPi / 180, Eigen::Vector3d::UnitX())));
  s.rig.skeleton.joints[1].inverse_bind =
      Eigen::Affine3d(Eigen::Translation3d(0, 0, -1)).matrix();  // bound straight, at z = 1
  s.rig.bind_positions = s.mesh.positions;
  for (const Eigen::Vector3d& p : s.mesh.positions) {
    const double w1 = std::clamp(p.z() - 0.5, 0.0, 1.0);
    s.rig.weights.begin.push_back(uint32_t(s.rig.weights.joint.size()));
    if (w1 < 1) s.rig.weights.joint.push_back(0), s.rig.weights.weight.push_back(1 - w1);
    if (w1 > 0) s.rig.weights.joint.push_back(1), s.rig.weights.weight.push_back(w1);
  }
  s.rig.weights.begin.push_back(uint32_t(s.rig.weights.joint.size()));
  // The rest pose: the skin at the rest transforms (what the importer does).
  s.mesh.positions =
      offline::linear_blend_skinning(s.rig.bind_positions, s.rig.weights,
                                     offline::skinning_matrices(s.rig.skeleton, s.rig.skeleton.rest_world()));
  s.rois = {bar_roi(s.rig.bind_positions)};
  s.rois[0].handles[1].pivot = Eigen::Vector3d(0, 0, 1);
  offline::BakeOptions options;
  options.rig = &s.rig;
  b.bytes = offline::bake_asset(s.mesh, {}, offline::build_topology(s.mesh), s.rois, options).bytes;
  Asset* a = nullptr;
  REQUIRE(load_asset(b.bytes.data(), b.bytes.size(), &a) == Status::ok);
  b.asset.reset(a);
  return b;
}

}  // namespace

TEST_CASE(
    "bind pose: with rest != bind, the runtime's LBS is exact LBS of the bind positions (a bent two-joint "
    "bar)") {
  const BentBar b = bent_bar();
  const Asset* a = b.asset.get();
  CHECK(asset_has_bind_pose(a));
  CHECK(lrc_asset_has_bind_pose(reinterpret_cast<const lrc_asset*>(a)) == 1);
  CHECK(!asset_has_bind_pose(arm().asset.get()));  // the procedural arm's rig has no bind positions
  CHECK(!asset_has_bind_pose(nullptr));
  const double diag = offline::bounding_box_diagonal(b.s.mesh.positions);
  SkeletonPose rest(a);
  CHECK(max_distance(rest.lbs(), b.s.mesh.positions) < 1e-5 * diag);  // at rest: the rest pose
  SkeletonPose p(a);
  p.rotate("b", 0, 1, 0, 40);
  p.rotate("a", 1, 0.5, 0, 25);
  const std::vector<Eigen::Vector3d> expect = reference_lbs(b.s.rig, p.locals);
  const std::vector<Eigen::Vector3d> x = p.lbs();
  MESSAGE("bent bar: runtime LBS vs the reference " << max_distance(x, expect) / diag
                                                    << " of the bbox diagonal");
  CHECK(max_distance(x, expect) < 1e-5 * diag);
  // What the rest-pose formula (sum_j w_j W_j W_j_rest^-1 x_rest, assets without
  // BIND) gives here is far from LBS: the test can tell the two apart.
  const std::vector<Eigen::Matrix4d> world =
      offline::joint_world_matrices(b.s.rig.skeleton, offline_locals(p.locals));
  const std::vector<Eigen::Matrix4d> rest_world = b.s.rig.skeleton.rest_world();
  std::vector<Eigen::Matrix4d> deltas = {world[0] * rest_world[0].inverse(),
                                         world[1] * rest_world[1].inverse()};
  const std::vector<Eigen::Vector3d> rest_formula =
      offline::linear_blend_skinning(b.s.mesh.positions, b.s.rig.weights, deltas);
  MESSAGE("bent bar: the rest-pose formula is " << max_distance(rest_formula, expect) / diag
                                                << " of the bbox diagonal off");
  CHECK(max_distance(rest_formula, expect) > 1e-2 * diag);
  // Normals: unit, and those of a vertex weighted on one joint only are its bind normal rotated.
  const uint32_t n = asset_render_vertex_count(a);
  std::vector<float> pos(3 * size_t(n)), nrm(3 * size_t(n));
  std::vector<uint8_t> ws(skin_workspace_size(a) + kWorkspaceAlignment);
  void* w = ws.data() + (kWorkspaceAlignment - reinterpret_cast<uintptr_t>(ws.data()) % kWorkspaceAlignment);
  VertexOutput out;
  out.positions = pos.data();
  out.normals = nrm.data();
  out.vertex_count = n;
  REQUIRE(skin_linear_blend(a, p.worlds.data(), 2, w, skin_workspace_size(a), out) == Status::ok);
  const std::vector<Eigen::Vector3d> bind_normals =
      offline::area_weighted_normals(b.s.rig.bind_positions, b.s.mesh.faces);
  const std::vector<Eigen::Matrix4d> skinning = offline::skinning_matrices(b.s.rig.skeleton, world);
  int checked = 0;
  for (uint32_t v = 0; v < n; ++v) {
    const Eigen::Vector3d got(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]);
    CHECK(std::fabs(got.norm() - 1) < 1e-5);
    const uint32_t e = b.s.rig.weights.begin[v];
    if (b.s.rig.weights.begin[v + 1] != e + 1) continue;
    const Eigen::Vector3d want =
        (skinning[b.s.rig.weights.joint[e]].block<3, 3>(0, 0) * bind_normals[v]).normalized();
    CHECK((got - want).norm() < 1e-5);
    ++checked;
  }
  CHECK(checked > 10);
}

TEST_CASE(
    "bind pose: CesiumMan's runtime LBS equals the offline LBS reference at a non-rest pose (1e-5 of the "
    "bbox)") {
  const std::string path = shared_mesh("cesium-man.glb");
  if (path.empty()) return;  // skipped, with a message
  const offline::ImportedMesh m = offline::import_mesh_file(path);
  const AssetPtr keep = bake_rig(m);
  const Asset* a = keep.get();
  SkeletonPose p(a);
  p.rotate("Skeleton_arm_joint_L__3_", 0.3, 1, 0.2, 150);
  p.rotate("Skeleton_arm_joint_L__4_", 1, 0, 0.4, 60);
  p.rotate("Skeleton_arm_joint_R__3_", 0, 0, 1, 90);
  p.rotate("Skeleton_neck_joint_1", 1, 0, 0, 30);
  p.rotate("leg_joint_L_2", 1, 0, 0, -70);
  const std::vector<Eigen::Vector3d> expect = reference_lbs(m.rig, p.locals);
  const std::vector<Eigen::Vector3d> x = p.lbs();
  const double diag = offline::bounding_box_diagonal(m.mesh.positions), err = max_distance(x, expect) / diag;
  MESSAGE("CesiumMan posed: runtime LBS vs the offline reference " << err << " of the bbox diagonal");
  CHECK(err < 1e-5);
  CHECK(max_distance(x, m.mesh.positions) > 0.05 * diag);  // the pose is far from rest
  // For the record: the rest-pose formula of assets without BIND, on this pose.
  const std::vector<Eigen::Matrix4d> world =
      offline::joint_world_matrices(m.rig.skeleton, offline_locals(p.locals));
  const std::vector<Eigen::Matrix4d> rest_world = m.rig.skeleton.rest_world();
  std::vector<Eigen::Matrix4d> deltas(world.size());
  for (size_t j = 0; j < world.size(); ++j) deltas[j] = world[j] * rest_world[j].inverse();
  MESSAGE("CesiumMan posed: the rest-pose formula differs from LBS by "
          << max_distance(offline::linear_blend_skinning(m.mesh.positions, m.rig.weights, deltas), expect) /
                 diag
          << " of the bbox diagonal");
}

// The fox has no NORMAL attribute (glTF: flat shading), so every render vertex has
// its face's normal group. LBS turns that group's normal: the three corners of a face
// keep one normal (at rest exactly the face's), where the welded vertices' normals
// (the smooth bind normals) would give three.
TEST_CASE("bind pose: the runtime's LBS keeps a flat-shaded character flat (fox.glb, normal groups)") {
  const std::string path = shared_mesh("fox.glb");
  if (path.empty()) return;  // skipped, with a message
  const offline::ImportedMesh m = offline::import_mesh_file(path);
  const AssetPtr keep = bake_rig(m);
  const Asset* a = keep.get();
  REQUIRE(asset_normal_groups(a) != nullptr);
  const uint32_t n = asset_render_vertex_count(a), faces = asset_face_count(a);
  const uint32_t* corners = asset_render_indices(a);
  const size_t ws = skin_workspace_size(a);
  void* w = std::aligned_alloc(kWorkspaceAlignment, ws);
  REQUIRE(w != nullptr);
  // After one LBS frame: the worst disagreement between a face's corner normals
  // (1 - cosine), and the share of faces whose corners agree within 1e-3 (corners
  // that blend different joints turn their normals a little apart, as in any LBS).
  auto spread = [&](SkeletonPose& p, double& agreeing) {
    REQUIRE(p.solve() == Status::ok);
    std::vector<float> pos(3 * size_t(n)), nor(3 * size_t(n));
    VertexOutput out;
    out.positions = pos.data();
    out.normals = nor.data();
    out.vertex_count = n;
    REQUIRE(skin_linear_blend(a, p.worlds.data(), p.locals.size(), w, ws, out) == Status::ok);
    double worst = 0;
    size_t agree = 0;
    for (uint32_t f = 0; f < faces; ++f) {
      double face_worst = 0;
      for (int k = 0; k < 3; ++k) {
        const float* u = nor.data() + 3 * size_t(corners[3 * f + k]);
        const float* v = nor.data() + 3 * size_t(corners[3 * f + (k + 1) % 3]);
        face_worst =
            std::max(face_worst, 1 - (double(u[0]) * v[0] + double(u[1]) * v[1] + double(u[2]) * v[2]));
      }
      worst = std::max(worst, face_worst);
      agree += face_worst < 1e-3;
    }
    agreeing = double(agree) / faces;
    return worst;
  };
  SkeletonPose rest(a);
  double rest_agreeing = 0;
  const double at_rest = spread(rest, rest_agreeing);
  SkeletonPose posed(a);
  posed.rotate("b_Neck_04", 1, 0, 0, 35);
  posed.rotate("b_Tail01_012", 0, 1, 0, 40);
  double posed_agreeing = 0;
  const double at_pose = spread(posed, posed_agreeing);
  std::free(w);
  MESSAGE("fox LBS: corner normals of a face differ by 1-cos at most "
          << at_rest << " at rest, " << at_pose << " posed; faces whose corners agree within 1e-3: "
          << rest_agreeing << " at rest, " << posed_agreeing << " posed");
  CHECK(at_rest < 1e-5);  // the welded (smooth) bind normals give 3 normals per face
  CHECK(rest_agreeing == 1.0);
  CHECK(posed_agreeing > 0.85);  // 0.89 measured (neck 35, tail 40 degrees)
}

TEST_CASE("bind pose load: checksum-valid bad BIND sections are refused (corrupt: bind pose)") {
  const BentBar b = bent_bar();
  REQUIRE(load_status(b.bytes) == Status::ok);
  const auto bind = [](AssetEdit& e) {
    return reinterpret_cast<float*>(e.b.data() + e.entry(format::kBindPose).offset);
  };
  const uint32_t n = asset_vertex_count(b.asset.get());
  {
    AssetEdit e(b.bytes);
    bind(e)[7] = std::nanf("");
    CHECK(load_status(e.seal()) == Status::bad_skeleton);
  }
  {
    AssetEdit e(b.bytes);
    bind(e)[4] = 1e30f;
    CHECK(load_status(e.seal()) == Status::bad_skeleton);
  }
  {
    AssetEdit e(b.bytes);
    bind(e)[3 * n + 3] *= 1.1f;  // a bind normal not of unit length
    CHECK(load_status(e.seal()) == Status::bad_skeleton);
  }
  {
    AssetEdit e(b.bytes);
    e.entry(format::kBindPose).size -= 24;  // not 6 floats per vertex
    CHECK(load_status(e.seal()) == Status::bad_section_table);
  }
  {
    AssetEdit e(b.bytes);
    e.entry(format::kBindPose).tag = format::fourcc('B', 'I', 'N', 'X');  // a runtime older than BIND
    CHECK(load_status(e.seal()) == Status::bad_section_table);
  }
}
