// Authored normals (ANRM) through bake, load and pose: at rest the runtime writes
// them back (CesiumMan against its glTF NORMAL skinned to the rest pose, through
// PoseJob, LBS and DQS); posed, rigidly moving parts keep them turned by their
// rotation; tangents turn with them, orthogonal, handedness kept; hard edges stay
// hard and corners without an authored normal keep the recomputed one; the loader
// refuses a non-unit entry, a tangent off its normal and a group of two normals.
#include "skinned_arm.hpp"

#include "asset_impl.hpp"
#include "support/asset_edit.hpp"
#include "support/counting_allocator.hpp"
#include "support/pose_buffers.hpp"
#include "support/test_support.hpp"

#include "lrc/offline/animation.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <set>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi;
}

Eigen::Vector3d at3(const std::vector<float>& v, size_t i) {
  return Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
}

AssetPtr load(const std::vector<uint8_t>& bytes) {
  Asset* a = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &a) == Status::ok);
  return AssetPtr(a);
}

// The rotation of handle h's transform (the polar factor of A, row-major).
Eigen::Matrix3d handle_rotation(const HandleTransform& h) {
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = h.linear[i];
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// Per welded vertex the handle it is a constrained vertex of (kNoHandle: none).
std::vector<uint32_t> handle_of_vertex(const Asset* a) {
  std::vector<uint32_t> out(a->counts->vertex_count, format::kNoHandle);
  for (uint32_t r = 0; r < a->counts->roi_count; ++r) {
    const format::RoiRecord& roi = a->rois[r];
    for (uint32_t k = roi.free_count; k < roi.vertex_count; ++k) {
      const uint32_t h = a->constraint_source[roi.constraint_begin + k - roi.free_count];
      if (h != format::kNoHandle) out[a->region_map[roi.region_begin + k]] = h;
    }
  }
  return out;
}

// Per welded vertex: the handle all the corners of all its faces belong to (it and
// its one-ring move rigidly with that handle), else kNoHandle.
std::vector<uint32_t> rigid_handle(const Asset* a, const std::vector<offline::Face>& faces) {
  const std::vector<uint32_t> of = handle_of_vertex(a);
  std::vector<uint32_t> out = of;
  for (const offline::Face& f : faces)
    for (uint32_t c : f)
      for (uint32_t d : f)
        if (of[d] != of[c]) out[c] = format::kNoHandle;
  return out;
}

// ---- CesiumMan: the glTF NORMAL skinned to the rest pose, read independently ----

struct CesiumNormals {
  offline::ImportedMesh m;
  std::vector<uint8_t> authored, recomputed;  // baked with and without the authored normals
  std::vector<Eigen::Vector3d> reference;     // per render vertex (NaN x: none authored)
};

std::vector<float> accessor_floats(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& acc = model.accessors[size_t(index)];
  const tinygltf::BufferView& view = model.bufferViews[size_t(acc.bufferView)];
  const int width = tinygltf::GetNumComponentsInType(uint32_t(acc.type));
  REQUIRE(acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const size_t stride = view.byteStride ? view.byteStride : 4 * size_t(width);
  const uint8_t* base = model.buffers[size_t(view.buffer)].data.data() + view.byteOffset + acc.byteOffset;
  std::vector<float> out(acc.count * size_t(width));
  for (size_t v = 0; v < acc.count; ++v)
    std::memcpy(&out[v * size_t(width)], base + v * stride, 4 * size_t(width));
  return out;
}

const CesiumNormals* cesium_normals() {
  static std::unique_ptr<CesiumNormals> cache;
  static bool tried = false;
  if (tried) return cache.get();
  tried = true;
  const std::string path = shared_mesh("cesium-man.glb");
  if (path.empty()) return nullptr;  // skipped, with a message
  auto c = std::make_unique<CesiumNormals>();
  c->m = offline::import_mesh_file(path);
  c->authored = bake_skin_rig(c->m);
  offline::ImportedMesh plain = c->m;
  plain.attributes.normals.clear();
  c->recomputed = bake_skin_rig(plain);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, path));
  const offline::Rig& rig = c->m.rig;
  const std::vector<Eigen::Matrix4d> skinning =
      offline::skinning_matrices(rig.skeleton, rig.skeleton.rest_world());
  std::map<std::pair<int, uint32_t>, std::vector<float>> normal_of;  // (mesh, primitive) -> NORMAL
  for (size_t r = 0; r < c->m.gltf_source.vertices.size(); ++r) {
    const offline::GltfRenderSource::Vertex& src = c->m.gltf_source.vertices[r];
    const offline::GltfRenderSource::Instance& inst = c->m.gltf_source.instances[src.instance];
    const tinygltf::Primitive& p = model.meshes[size_t(inst.mesh)].primitives[src.primitive];
    Eigen::Vector3d n = Eigen::Vector3d::Constant(std::nan(""));
    if (p.attributes.count("NORMAL")) {
      std::vector<float>& f = normal_of[{inst.mesh, src.primitive}];
      if (f.empty()) f = accessor_floats(model, p.attributes.at("NORMAL"));
      Eigen::Matrix3d lin = inst.world.topLeftCorner<3, 3>();
      if (inst.skin >= 0) {
        const uint32_t v = c->m.render.render_to_vertex[r];
        lin.setZero();
        for (uint32_t e = rig.weights.begin[v]; e < rig.weights.begin[v + 1]; ++e)
          lin += rig.weights.weight[e] * skinning[rig.weights.joint[e]].topLeftCorner<3, 3>();
      }
      n = (lin.inverse().transpose() * at3(f, src.vertex)).normalized();
    }
    c->reference.push_back(n);
  }
  cache = std::move(c);
  return cache.get();
}

// The largest angle between `normals` (3 per render vertex) and the reference, over
// the render vertices with an authored normal.
double max_angle_to_reference(const CesiumNormals& c, const std::vector<float>& normals) {
  double worst = 0;
  for (size_t r = 0; r < c.reference.size(); ++r)
    if (!std::isnan(c.reference[r].x()))
      worst = std::max(worst, degrees_between(at3(normals, r), c.reference[r]));
  return worst;
}

std::vector<float> pose_normals(const Asset* a, const std::vector<HandleTransform>& handles) {
  PoseBuffers b(a);
  b.handles = handles;
  PoseJob job = b.job(Blend::rotation);
  REQUIRE(job.run() == Status::ok);
  return b.normals;
}

// Every posed authored normal makes with the posed recomputed normal (`plain`, the
// same bake without ANRM) the angle the authored normal makes with the rest one: the
// turn c Q takes the rest recomputed normal onto the posed one. The largest
// difference of the two angles, in degrees.
double angle_change(const Asset* a, const Asset* plain, const std::vector<HandleTransform>& handles) {
  const std::vector<float> n = pose_normals(a, handles), n1 = pose_normals(plain, handles);
  const std::vector<float> n0 = pose_normals(plain, std::vector<HandleTransform>(handles.size()));
  const float* an = a->authored_normals;
  double worst = 0;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const Eigen::Vector3d ar(an[3 * r], an[3 * r + 1], an[3 * r + 2]);
    if (ar == Eigen::Vector3d::Zero()) continue;
    worst =
        std::max(worst, std::fabs(degrees_between(at3(n, r), at3(n1, r)) - degrees_between(ar, at3(n0, r))));
  }
  return worst;
}

}  // namespace

TEST_CASE("authored normals: CesiumMan at rest writes its glTF NORMAL (PoseJob, LBS, DQS)") {
  const CesiumNormals* c = cesium_normals();
  if (!c) return;
  const AssetPtr a = load(c->authored), plain = load(c->recomputed);
  REQUIRE(a->authored_normals);
  CHECK(!plain->authored_normals);
  SkeletonPose pose(a.get());  // the rest locals: every joint at rest
  REQUIRE(pose.solve() == Status::ok);
  const double lrc = max_angle_to_reference(*c, pose_normals(a.get(), pose.handles));
  MESSAGE("CesiumMan at rest, max angle to the authored normal: " << lrc << " deg");
  CHECK(lrc <= 0.5);
  // The same reference tells the recomputed normals apart (up to 20 degrees off).
  SkeletonPose plain_pose(plain.get());
  REQUIRE(plain_pose.solve() == Status::ok);
  CHECK(max_angle_to_reference(*c, pose_normals(plain.get(), plain_pose.handles)) > 5);
  for (SkinMethod method : {SkinMethod(skin_linear_blend), SkinMethod(skin_dual_quaternion)}) {
    std::vector<float> normals;
    skinned_positions(a.get(), method, pose.worlds, &normals);
    CHECK(max_angle_to_reference(*c, normals) <= 0.5);
  }
}

TEST_CASE("authored normals: CesiumMan posed, rigid parts keep them turned by their handle") {
  const CesiumNormals* c = cesium_normals();
  if (!c) return;
  const AssetPtr a = load(c->authored);
  SkeletonPose pose(a.get());
  pose.rotate("Skeleton_arm_joint_L__4_", 0, 0, 1, 40);
  pose.rotate("Skeleton_neck_joint_2", 1, 0, 0, 35);
  REQUIRE(pose.solve() == Status::ok);
  const std::vector<float> n = pose_normals(a.get(), pose.handles);
  const std::vector<uint32_t> rigid = rigid_handle(a.get(), c->m.mesh.faces);
  const float* an = a->authored_normals;
  double worst = 0;
  size_t checked = 0, turned = 0;
  for (uint32_t r = 0; r < a->counts->render_vertex_count; ++r) {
    const uint32_t h = rigid[a->render_map[r]];
    if (h == format::kNoHandle || (an[3 * r] == 0.0f && an[3 * r + 1] == 0.0f && an[3 * r + 2] == 0.0f))
      continue;
    const Eigen::Matrix3d q = handle_rotation(pose.handles[h]);
    const Eigen::Vector3d expected = q * Eigen::Vector3d(an[3 * r], an[3 * r + 1], an[3 * r + 2]);
    worst = std::max(worst, degrees_between(at3(n, r), expected));
    ++checked;
    turned += Eigen::AngleAxisd(q).angle() > 0.3;  // a handle the pose turned by > 17 degrees
  }
  MESSAGE("CesiumMan posed: " << checked << " rigid render vertices (" << turned
                              << " on turned handles), max angle " << worst << " deg");
  CHECK(turned > 50);
  CHECK(worst <= 0.5);
  const AssetPtr plain = load(c->recomputed);
  const double change = angle_change(a.get(), plain.get(), pose.handles);
  MESSAGE("CesiumMan posed: the angle to the recomputed normal kept within " << change << " deg");
  CHECK(change <= 0.05);
}

namespace {

// ---- A bar with authored normals, tangents and hard cap edges ----

// make_bar along z with render vertices split at the cap rims (a cap face's corners
// are render vertices of their own): the sides' authored normals lean 12 degrees
// towards +z off the radial direction (so they differ from the recomputed ones),
// tangents around the bar (w +1), a quarter of the side split off along a seam
// (its border vertices' two render vertices share a group); the top cap's are +z with tangent x (w -1), a
// hard edge; the bottom cap's corners have no authored normal and a group each
// (flat, as a glTF primitive without NORMAL).
struct AuthoredBar {
  offline::Mesh mesh;
  offline::RenderTopology render;
  offline::RenderAttributes attributes;
  std::vector<uint8_t> bytes, recomputed;  // with and without the authored normals
};

AuthoredBar authored_bar() {
  AuthoredBar b;
  const double length = 2.0;
  b.mesh = offline::make_bar(16, 21, 0.2, length);
  const auto& x = b.mesh.positions;
  std::map<std::pair<uint32_t, int>, uint32_t> index;  // (welded vertex, 0 side / 1 top / 2 bottom)
  std::vector<uint8_t> own;
  const double lean = 12 * kPi / 180;
  for (const offline::Face& f : b.mesh.faces) {
    int part = 0;
    if (x[f[0]].z() == length && x[f[1]].z() == length && x[f[2]].z() == length) part = 1;
    if (x[f[0]].z() == 0 && x[f[1]].z() == 0 && x[f[2]].z() == 0) part = 2;
    const Eigen::Vector3d centroid = (x[f[0]] + x[f[1]] + x[f[2]]) / 3;
    if (part == 0 && centroid.x() > 0 && centroid.y() < 0) part = 3;  // a UV seam: same normals
    offline::Face rf;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = f[k];
      auto [it, added] =
          index.emplace(std::make_pair(v, part == 2 ? -int(b.render.render_to_vertex.size()) - 1 : part),
                        uint32_t(b.render.render_to_vertex.size()));
      rf[k] = it->second;
      if (!added) continue;
      b.render.render_to_vertex.push_back(v);
      const Eigen::Vector3d radial = Eigen::Vector3d(x[v].x(), x[v].y(), 0).normalized();
      const Eigen::Vector3d around = Eigen::Vector3d::UnitZ().cross(radial);
      Eigen::Vector3f n = Eigen::Vector3f::Constant(std::nanf(""));
      Eigen::Vector4f t(1, 0, 0, 1);
      if (part == 0 || part == 3) {
        // Not unit, as a file may store them: the bake normalizes.
        n = (2.5 * (std::cos(lean) * radial + std::sin(lean) * Eigen::Vector3d::UnitZ())).cast<float>();
        t = Eigen::Vector4f(float(around.x()), float(around.y()), float(around.z()), 1);
      } else if (part == 1) {
        n = Eigen::Vector3f::UnitZ();
        t = Eigen::Vector4f(1, 0, 0, -1);
      }
      b.attributes.normals.push_back(n);
      b.attributes.tangents.push_back(t);
      own.push_back(part == 2);
    }
    b.render.faces.push_back(rf);
  }
  b.attributes.normal_groups =
      offline::normal_groups_from(b.render.render_to_vertex, b.attributes.normals, own);
  offline::RoiSpec roi;
  roi.name = "bar";
  for (uint32_t v = 0; v < x.size(); ++v) roi.region.push_back(v);
  offline::HandleSpec base, tip;
  base.name = "base", tip.name = "tip";
  for (uint32_t v = 0; v < x.size(); ++v) {
    if (x[v].z() <= 0.3) base.vertices.push_back(v);
    if (x[v].z() >= length - 0.5) tip.vertices.push_back(v);
  }
  tip.pivot = Eigen::Vector3d(0, 0, length - 0.5);
  roi.handles = {base, tip};
  const offline::Topology topo = offline::build_topology(b.mesh);
  b.bytes = offline::bake_asset(b.mesh, b.render, b.attributes, topo, {roi}).bytes;
  offline::RenderAttributes plain = b.attributes;
  plain.normals.clear();
  b.recomputed = offline::bake_asset(b.mesh, b.render, plain, topo, {roi}).bytes;
  return b;
}

// The bar posed: the tip turned 90 degrees about an axis near its cap's normal and
// moved; the base at rest. Returns normals and tangents per render vertex.
struct BarPose {
  std::vector<HandleTransform> handles;
  std::vector<float> normals, tangents;
};

BarPose pose_bar(const Asset* a, double degrees) {
  BarPose p;
  p.handles.resize(2);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(degrees * kPi / 180, Eigen::Vector3d(0.3, 0.2, 1).normalized()).toRotationMatrix();
  for (int i = 0; i < 9; ++i) p.handles[1].linear[i] = float(r(i / 3, i % 3));
  p.handles[1].translation[0] = degrees ? 0.4f : 0.0f;
  PoseBuffers b(a);
  b.handles = p.handles;
  p.tangents.assign(4 * size_t(asset_render_vertex_count(a)), 0.0f);
  PoseJob job = b.job(Blend::rotation);
  job.output.tangents = p.tangents.data();
  REQUIRE(job.run() == Status::ok);
  p.normals = b.normals;
  return p;
}

}  // namespace

TEST_CASE("authored normals: a bar at rest and posed; tangents orthogonal, handedness kept") {
  const AuthoredBar bar = authored_bar();
  const AssetPtr a = load(bar.bytes);
  REQUIRE(a->authored_normals);
  REQUIRE(a->group_count > 0);
  const float* an = a->authored_normals;
  const float* rt = a->rest_tangents;
  const uint32_t nr = a->counts->render_vertex_count;
  const auto authored = [&](uint32_t r) { return Eigen::Vector3d(an[3 * r], an[3 * r + 1], an[3 * r + 2]); };
  const auto rest_tangent = [&](uint32_t r) {
    return Eigen::Vector3d(rt[4 * r], rt[4 * r + 1], rt[4 * r + 2]);
  };
  const BarPose rest = pose_bar(a.get(), 0);
  for (uint32_t r = 0; r < nr; ++r)
    if (authored(r) != Eigen::Vector3d::Zero())
      CHECK(degrees_between(at3(rest.normals, r), authored(r)) <= 1e-3);
  const BarPose posed = pose_bar(a.get(), 90);
  const std::vector<uint32_t> rigid = rigid_handle(a.get(), bar.mesh.faces);
  const Eigen::Matrix3d q = handle_rotation(posed.handles[1]);
  double worst = 0, worst_t = 0, cap_side = 180;
  size_t tip = 0, flat = 0;
  for (uint32_t r = 0; r < nr; ++r) {
    const Eigen::Vector3d n = at3(posed.normals, r);
    const Eigen::Vector3d t(posed.tangents[4 * r], posed.tangents[4 * r + 1], posed.tangents[4 * r + 2]);
    CHECK(std::fabs(t.norm() - 1) <= 1e-5);
    CHECK(std::fabs(t.dot(n)) <= 1e-5);
    CHECK(posed.tangents[4 * r + 3] == rt[4 * r + 3]);
    if (authored(r) == Eigen::Vector3d::Zero()) {  // a flat bottom corner: its face's normal, downwards
      CHECK(n.z() < -0.999);
      ++flat;
      continue;
    }
    if (rigid[a->render_map[r]] != 1) continue;
    ++tip;
    worst = std::max(worst, degrees_between(n, q * authored(r)));
    worst_t = std::max(worst_t, degrees_between(t, q * rest_tangent(r)));
    // Bitangent sign kept: cross(n, t) on the side of the rest bitangent turned.
    CHECK(n.cross(t).dot(q * authored(r).cross(rest_tangent(r))) > 0);
    if (authored(r).z() > 0.5)  // a top cap corner against the side copies of its vertex
      for (uint32_t s = 0; s < nr; ++s)
        if (s != r && a->render_map[s] == a->render_map[r] && authored(s).z() < 0.5)
          cap_side = std::min(cap_side, degrees_between(n, at3(posed.normals, s)));
  }
  MESSAGE("bar tip turned 90 deg: " << tip << " rigid render vertices, normal within " << worst
                                    << " deg, tangent within " << worst_t << " deg; hard edge " << cap_side
                                    << " deg");
  CHECK(tip > 50);
  CHECK(flat > 0);
  CHECK(worst <= 0.5);
  CHECK(worst_t <= 0.5);
  CHECK(cap_side > 70);  // the top rim stays a hard edge (78 degrees at rest)
  const AssetPtr plain = load(bar.recomputed);
  const double change = angle_change(a.get(), plain.get(), posed.handles);
  MESSAGE("bar: the angle to the recomputed normal kept within " << change << " deg");
  CHECK(change <= 0.05);
}

TEST_CASE("authored normals: the loader refuses a non-unit entry, a tangent off it, a split group") {
  const AuthoredBar bar = authored_bar();
  const AssetPtr a = load(bar.bytes);
  const format::SectionEntry e = AssetEdit(bar.bytes).entry(format::kAuthoredNormals);
  const size_t at = size_t(e.offset);
  uint32_t side = 0, other = 0;  // a side render vertex, and another of its group
  for (uint32_t r = 0; r < a->counts->render_vertex_count && !other; ++r)
    for (uint32_t s = r + 1; s < a->counts->render_vertex_count && !other; ++s)
      if (a->normal_group[s] == a->normal_group[r] && a->authored_normals[3 * r] != 0.0f) side = r, other = s;
  REQUIRE(other > 0);
  // Every render vertex of `side`'s group given n (only `r` when r is not kNoHandle).
  const auto edited = [&](const float n[3], uint32_t r = format::kNoHandle) {
    AssetEdit ed(bar.bytes);
    for (uint32_t k = 0; k < a->counts->render_vertex_count; ++k)
      if (r == format::kNoHandle ? a->normal_group[k] == a->normal_group[side] : k == r)
        std::memcpy(ed.b.data() + at + 12 * size_t(k), n, 12);
    return ed.seal();
  };
  const float* n0 = a->authored_normals + 3 * size_t(side);
  const float same[3] = {n0[0], n0[1], n0[2]};
  CHECK(load_status(edited(same)) == Status::ok);
  const float longer[3] = {n0[0] * 1.01f, n0[1] * 1.01f, n0[2] * 1.01f};
  CHECK(load_status(edited(longer)) == Status::bad_mesh);
  const float nan3[3] = {std::nanf(""), n0[1], n0[2]};
  CHECK(load_status(edited(nan3)) == Status::bad_mesh);
  // Unit, but turned about z by 0.17 rad towards the tangent: |t . n| ~ 0.16.
  const float c = std::cos(0.17f), s = std::sin(0.17f);
  const float turned[3] = {c * n0[0] - s * n0[1], s * n0[0] + c * n0[1], n0[2]};
  CHECK(load_status(edited(turned)) == Status::bad_mesh);
  // One render vertex of the group without its normal: the group holds two.
  const float none[3] = {0, 0, 0};
  CHECK(load_status(edited(none, other)) == Status::bad_mesh);
  CHECK(load_status(AssetEdit(bar.bytes).seal()) == Status::ok);
}

TEST_CASE("authored normals: a batched solve and a counting allocator give run()'s bits, no allocation") {
  const AuthoredBar bar = authored_bar();
  const AssetPtr a = load(bar.bytes);
  const BarPose single = pose_bar(a.get(), 60);
  for (bool tangents : {true, false}) {
    CAPTURE(tangents);
    std::vector<std::unique_ptr<PoseBuffers>> buffers;
    std::vector<std::vector<float>> out_tangents(3, std::vector<float>(single.tangents.size()));
    std::vector<PoseJob> jobs;
    for (int i = 0; i < 3; ++i) {
      buffers.push_back(std::make_unique<PoseBuffers>(a.get()));
      buffers.back()->handles = single.handles;
      jobs.push_back(buffers.back()->job(Blend::rotation));
      if (tangents) jobs.back().output.tangents = out_tangents[size_t(i)].data();
      REQUIRE(jobs.back().begin() == Status::ok);
    }
    {
      CountingScope scope;
      Status st = Status::ok;
      for (uint32_t r = 0; r < asset_roi_count(a.get()); ++r)
        if (st == Status::ok) st = PoseJob::solve_roi_batch(jobs.data(), uint32_t(jobs.size()), r);
      for (const PoseJob& j : jobs)
        if (st == Status::ok) st = j.finish();
      const AllocationCounts c = scope.counts();
      REQUIRE(st == Status::ok);
      CHECK(c.allocations == 0);
    }
    for (int i = 0; i < 3; ++i) {
      if (tangents) {
        CHECK(buffers[size_t(i)]->normals == single.normals);
        CHECK(out_tangents[size_t(i)] == single.tangents);
      } else {  // without tangents the free frames may skip the polar: within 1e-5 of it
        double worst = 0;
        for (size_t r = 0; r < single.normals.size() / 3; ++r)
          worst =
              std::max(worst, degrees_between(at3(buffers[size_t(i)]->normals, r), at3(single.normals, r)));
        CHECK(worst <= 0.01);
      }
    }
  }
}
