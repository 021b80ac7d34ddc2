// The procedural skinned arm (offline/procedural.hpp), baked with its rig and
// loaded, shared by the skeleton tests; plus the geometric measures they use.
#pragma once

#include "joint_rotation.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace lrc::test {

struct BakedArm {
  offline::SkinnedSample sample;
  std::vector<uint8_t> bytes;
  AssetPtr asset;
};

inline BakedArm bake_arm(offline::Precision precision = offline::Precision::single,
                         bool twist_fields = false) {
  BakedArm b;
  b.sample = offline::make_skinned_arm();
  offline::BakeOptions options;
  options.precision = precision;
  options.twist_fields = twist_fields;
  options.rig = &b.sample.rig;
  b.bytes =
      offline::bake_asset(b.sample.mesh, {}, offline::build_topology(b.sample.mesh), b.sample.rois, options)
          .bytes;
  Asset* a = nullptr;
  REQUIRE(load_asset(b.bytes.data(), b.bytes.size(), &a) == Status::ok);
  b.asset.reset(a);
  return b;
}

// A two-joint bar's ROI "bar" over every vertex: handle "a" where z < 0.1, "b"
// where z > 1.9 (z of `at`, the bar's straight positions).
inline offline::RoiSpec bar_roi(const std::vector<Eigen::Vector3d>& at) {
  offline::RoiSpec roi;
  roi.name = "bar";
  offline::HandleSpec h0, h1;
  h0.name = "a", h1.name = "b";
  for (uint32_t v = 0; v < at.size(); ++v) {
    roi.region.push_back(v);
    if (at[v].z() < 0.1) h0.vertices.push_back(v);
    if (at[v].z() > 1.9) h1.vertices.push_back(v);
  }
  roi.handles = {h0, h1};
  return roi;
}

// The two-joint bar's skeleton: joint "a" at the origin, joint "b" (child of "a")
// at z = 1 with the rest rotation `b_rest`, both with identity inverse binds.
inline offline::Skeleton two_joint_skeleton(const Eigen::Quaterniond& b_rest) {
  offline::Joint j0, j1;
  j0.name = "a";
  j1.name = "b";
  j1.parent = 0;
  j1.rest.translation = Eigen::Vector3d(0, 0, 1);
  j1.rest.rotation = b_rest;
  offline::Skeleton sk;
  sk.joints = {j0, j1};
  return sk;
}

// load_asset's Status for `bytes` (the asset, if any, destroyed again).
inline Status load_status(const std::vector<uint8_t>& bytes) {
  Asset* a = nullptr;
  const Status s = load_asset(bytes.data(), bytes.size(), &a);
  destroy_asset(a);
  return s;
}

inline const BakedArm& arm() {
  static const BakedArm b = bake_arm();
  return b;
}

// skin_linear_blend or skin_dual_quaternion of `worlds` (16 floats per joint), per
// welded vertex (render vertices mapped back); `normals`, when given, gets the
// render vertices' normals.
using SkinMethod = Status (*)(const Asset*, const float*, size_t, void*, size_t, const VertexOutput&);
inline std::vector<Eigen::Vector3d> skinned_positions(const Asset* asset, SkinMethod method,
                                                      const std::vector<float>& worlds,
                                                      std::vector<float>* normals = nullptr) {
  const uint32_t n = asset_render_vertex_count(asset);
  std::vector<float> p(3 * size_t(n)), nr(3 * size_t(n));
  const size_t ws = skin_workspace_size(asset);
  void* w = std::aligned_alloc(kWorkspaceAlignment, ws);
  VertexOutput out;
  out.positions = p.data();
  out.normals = nr.data();
  out.vertex_count = n;
  const Status s = method(asset, worlds.data(), asset_joint_count(asset), w, ws, out);
  std::free(w);
  REQUIRE(s == Status::ok);
  if (normals) *normals = nr;
  std::vector<Eigen::Vector3d> x(asset_vertex_count(asset));
  const uint32_t* map = asset_render_to_vertex(asset);
  for (uint32_t r = 0; r < n; ++r) x[map[r]] = Eigen::Vector3d(p[3 * r], p[3 * r + 1], p[3 * r + 2]);
  return x;
}

// A skinned glTF's import baked as `lrc-bake --rig skin` bakes it (the default rig;
// its twist fields only with `twist_fields`).
inline std::vector<uint8_t> bake_skin_rig(const offline::ImportedMesh& m, bool twist_fields = false) {
  const offline::Topology topo = offline::build_topology(m.mesh);
  offline::BakeOptions options;
  options.rig = &m.rig;
  options.twist_fields = twist_fields;
  return offline::bake_asset(m.mesh, m.render, m.attributes, topo,
                             {offline::rig_from_skin(m.mesh, topo, m.rig)}, options)
      .bytes;
}

// Caller-side buffers for one skeleton pose: locals, worlds, rotation vectors, handles,
// and the unwrap state (handle_transforms_from_joints), which rotate() seeds with the
// turn it means, as lrc-pose's --joint does, so 270 degrees is read as 270.
struct SkeletonPose {
  const Asset* asset;
  std::vector<JointLocal> locals;
  std::vector<float> worlds, rotation_vectors, unwrap;
  std::vector<HandleTransform> handles;
  explicit SkeletonPose(const Asset* a)
      : asset(a),
        locals(asset_joint_count(a)),
        worlds(16 * locals.size()),
        rotation_vectors(3 * locals.size()),
        unwrap(3 * locals.size()),
        handles(asset_handle_count(a)) {
    REQUIRE(joint_rest_locals(a, locals.data(), locals.size()) == Status::ok);
  }
  // local rotation = rest rotation * R(axis, degrees), the axis in the joint's frame.
  void rotate(const char* joint, double ax, double ay, double az, double degrees) {
    const int32_t j = find_joint(asset, joint);
    REQUIRE(j >= 0);
    tools::rotate_joint_local(locals[size_t(j)], ax, ay, az, degrees);
    tools::add_joint_turn(unwrap.data() + 3 * size_t(j), ax, ay, az, degrees);
  }
  Status solve() {
    return handle_transforms_from_joints(asset, locals.data(), locals.size(), worlds.data(),
                                         rotation_vectors.data(), handles.data(), handles.size(),
                                         unwrap.data());
  }
  std::vector<Eigen::Vector3d> lrc(Blend blend = Blend::rotation, uint32_t iterations = 0) {
    REQUIRE(solve() == Status::ok);
    if (iterations == 0) return pose(asset, handles, blend);
    return job_positions(blend, iterations);
  }
  // A PoseJob of this pose's handles (and `twists`, when given): its welded positions.
  std::vector<Eigen::Vector3d> job_positions(Blend blend, uint32_t iterations,
                                             const std::vector<JointTwist>* twists = nullptr) {
    PoseBuffers b(asset);
    b.handles = handles;
    PoseJob job = b.job(blend);
    job.iterations = iterations;
    if (twists) job.twists = twists->data(), job.twist_count = twists->size();
    REQUIRE(job.run() == Status::ok);
    std::vector<Eigen::Vector3d> x(asset_vertex_count(asset));
    const uint32_t* map = asset_render_to_vertex(asset);
    for (uint32_t r = 0; r < asset_render_vertex_count(asset); ++r)
      x[map[r]] = Eigen::Vector3d(b.positions[3 * r], b.positions[3 * r + 1], b.positions[3 * r + 2]);
    return x;
  }
  std::vector<Eigen::Vector3d> lbs() { return skinned(skin_linear_blend); }
  std::vector<Eigen::Vector3d> dqs() { return skinned(skin_dual_quaternion); }
  std::vector<Eigen::Vector3d> skinned(SkinMethod method) {
    REQUIRE(solve() == Status::ok);
    return skinned_positions(asset, method, worlds);
  }
};

// The "v x y z" lines of an OBJ text (lrc-pose's output), in order.
inline std::vector<Eigen::Vector3d> obj_positions(const std::string& text) {
  std::vector<Eigen::Vector3d> x;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream l(line.substr(2));
    Eigen::Vector3d p;
    l >> p.x() >> p.y() >> p.z();
    x.push_back(p);
  }
  return x;
}

// Signed volume of a closed mesh.
inline double volume(const std::vector<Eigen::Vector3d>& x, const std::vector<offline::Face>& faces) {
  double v = 0;
  for (const offline::Face& f : faces) v += x[f[0]].dot(x[f[1]].cross(x[f[2]])) / 6.0;
  return v;
}

}  // namespace lrc::test
