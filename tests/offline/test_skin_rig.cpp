// Skinned characters end to end: CesiumMan's and the fox's imported rest pose against
// an independent skinning (tinygltf + Eigen here), `lrc-bake --rig skin`, and joint
// selections in a spec (docs/skins.md, docs/roi-spec.md).
#include "lrc/lrc.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"
#include "support/cli_run.hpp"
#include "support/test_support.hpp"
#include "test_import_helpers.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <functional>

using lrc::offline::ImportedMesh;
using lrc::test::contains;

namespace {

bool no_images(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
               void*) {
  return true;
}

Eigen::Matrix4d local_matrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = n.matrix[size_t(i)];
    return m;
  }
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3)
    a.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    a.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized());
  if (n.scale.size() == 3) a.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return a.matrix();
}

template <class T>
T element(const tinygltf::Model& m, int accessor, size_t index, size_t component) {
  const tinygltf::Accessor& a = m.accessors[size_t(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[size_t(a.bufferView)];
  const size_t stride = a.ByteStride(v);
  T out;
  std::memcpy(&out,
              m.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset + index * stride +
                  component * sizeof(T),
              sizeof(T));
  return out;
}

// Every render vertex of mesh 0's first skinned node, skinned at the nodes' rest
// transforms: sum_j w_j * world_j * inverseBind_j * POSITION (JOINTS_0/WEIGHTS_0,
// float or normalized unsigned byte/short weights, as these files store them).
std::vector<Eigen::Vector3d> independent_skinned_rest(const std::string& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(no_images, nullptr);
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&m, &err, &warn, path));
  std::vector<Eigen::Matrix4d> world(m.nodes.size(), Eigen::Matrix4d::Identity());
  std::function<void(int, const Eigen::Matrix4d&)> walk = [&](int n, const Eigen::Matrix4d& parent) {
    world[size_t(n)] = parent * local_matrix(m.nodes[size_t(n)]);
    for (int c : m.nodes[size_t(n)].children) walk(c, world[size_t(n)]);
  };
  for (int r : m.scenes[0].nodes) walk(r, Eigen::Matrix4d::Identity());
  const tinygltf::Node* skinned = nullptr;
  for (const tinygltf::Node& n : m.nodes)
    if (n.mesh == 0 && n.skin >= 0 && !skinned) skinned = &n;
  REQUIRE(skinned);
  const tinygltf::Skin& skin = m.skins[size_t(skinned->skin)];
  std::vector<Eigen::Matrix4d> joint_matrix(skin.joints.size());
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    Eigen::Matrix4d ibm;
    for (int i = 0; i < 16; ++i)
      ibm(i % 4, i / 4) = element<float>(m, skin.inverseBindMatrices, j, size_t(i));
    joint_matrix[j] = world[size_t(skin.joints[j])] * ibm;
  }
  std::vector<Eigen::Vector3d> out;
  for (const tinygltf::Primitive& p : m.meshes[0].primitives) {
    const int pos = p.attributes.at("POSITION"), joints = p.attributes.at("JOINTS_0"),
              weights = p.attributes.at("WEIGHTS_0");
    const tinygltf::Accessor& ja = m.accessors[size_t(joints)];
    const tinygltf::Accessor& wa = m.accessors[size_t(weights)];
    for (size_t v = 0; v < m.accessors[size_t(pos)].count; ++v) {
      const Eigen::Vector4d x(element<float>(m, pos, v, 0), element<float>(m, pos, v, 1),
                              element<float>(m, pos, v, 2), 1);
      Eigen::Vector4d y = Eigen::Vector4d::Zero();
      double sum = 0;
      for (size_t c = 0; c < 4; ++c) {
        const size_t j = ja.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE
                             ? element<uint8_t>(m, joints, v, c)
                             : element<uint16_t>(m, joints, v, c);
        const double w = wa.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT
                             ? double(element<float>(m, weights, v, c))
                         : wa.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE
                             ? element<uint8_t>(m, weights, v, c) / 255.0
                             : element<uint16_t>(m, weights, v, c) / 65535.0;
        if (w == 0) continue;
        y += w * (joint_matrix[j] * x);
        sum += w;
      }
      out.push_back(y.head<3>() / sum);
    }
  }
  return out;
}

void check_skinned_rest(const std::string& file, int up_axis) {
  const std::string path = lrc::test::shared_mesh(file);
  if (path.empty()) return;  // skipped, with a message
  const ImportedMesh imported = lrc::offline::import_mesh_file(path);
  REQUIRE(!imported.rig.empty());
  for (const std::string& w : imported.warnings) {
    MESSAGE(file << ": " << w);
    CHECK(!contains(w, "skin ignored"));
  }
  const std::vector<Eigen::Vector3d> expected = independent_skinned_rest(path);
  REQUIRE(expected.size() == imported.render.render_to_vertex.size());
  const double diag = lrc::offline::bounding_box_diagonal(expected);
  double worst = 0;
  for (size_t r = 0; r < expected.size(); ++r)
    worst =
        std::max(worst, (imported.mesh.positions[imported.render.render_to_vertex[r]] - expected[r]).norm());
  MESSAGE(file << ": " << imported.rig.skeleton.joints.size() << " joints, " << imported.mesh.positions.size()
               << " welded vertices, rest error " << worst / diag << " of the bbox diagonal");
  CHECK(worst <= 1e-5 * diag);
  // Stands up: the bounding box is tallest along `up_axis` (+Y: glTF's up).
  Eigen::Vector3d lo = expected[0], hi = expected[0];
  for (const Eigen::Vector3d& p : imported.mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d extent = hi - lo;
  if (up_axis >= 0) {
    Eigen::Index largest = 0;
    extent.maxCoeff(&largest);
    CHECK(largest == up_axis);
  }
}

std::string require_mesh(const std::string& file) { return lrc::test::shared_mesh(file); }

}  // namespace

TEST_CASE(
    "glTF skin: CesiumMan's imported rest is its skinned rest (within 1e-5 of the bbox) and stands up along "
    "+Y") {
  check_skinned_rest("cesium-man.glb", 1);
}

TEST_CASE("glTF skin: the fox's imported rest is its skinned rest (within 1e-5 of the bbox)") {
  check_skinned_rest("fox.glb", -1);
}

TEST_CASE("lrc-bake --rig skin on CesiumMan: handles named by joints; the asset loads") {
  const std::string path = require_mesh("cesium-man.glb");
  if (path.empty()) return;
  const ImportedMesh imported = lrc::offline::import_mesh_file(path);
  const lrc::offline::Topology topo = lrc::offline::build_topology(imported.mesh);
  lrc::offline::SkinRigReport report;
  const lrc::offline::RoiSpec roi =
      lrc::offline::rig_from_skin(imported.mesh, topo, imported.rig, {}, &report);
  MESSAGE("CesiumMan at core weight 0.9: " << report.joints << " joints, " << report.handles << " handles, "
                                           << report.handle_vertices << " handle vertices, "
                                           << report.free_vertices << " free");
  CHECK(report.handles >= 10);
  CHECK(report.free_vertices > 0);
  for (const auto& h : roi.handles) {
    const auto& joints = imported.rig.skeleton.joints;
    const auto joint =
        std::find_if(joints.begin(), joints.end(), [&](const auto& j) { return j.name == h.name; });
    REQUIRE(joint != joints.end());
    // Core: every handle vertex is weighted >= 0.9 on its joint (no component needed an anchor here).
    const uint32_t index = uint32_t(joint - joints.begin());
    for (uint32_t v : h.vertices) {
      double w = 0;
      for (uint32_t i = imported.rig.weights.begin[v]; i < imported.rig.weights.begin[v + 1]; ++i)
        if (imported.rig.weights.joint[i] == index) w = imported.rig.weights.weight[i];
      CHECK(w >= 0.9);
    }
  }
  // Lower threshold: more vertices are cores.
  lrc::offline::SkinRigOptions half;
  half.core_weight = 0.5;
  lrc::offline::SkinRigReport wide;
  lrc::offline::rig_from_skin(imported.mesh, topo, imported.rig, half, &wide);
  CHECK(wide.handle_vertices > report.handle_vertices);

  lrc::test::TempDir dir;
  const std::string asset = dir / "man.lrc";
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  const auto run =
      lrc::test::run_tool(bake, dir, lrc::test::quote(path) + " --rig skin -o " + lrc::test::quote(asset));
  MESSAGE(run.out << run.err);
  REQUIRE(run.code == 0);
  CHECK(contains(run.out, "rig from skin: " + std::to_string(report.joints) + " joints, " +
                              std::to_string(report.handles) + " handles"));
  lrc::Asset* loaded = nullptr;
  REQUIRE(lrc::load_asset_file(asset.c_str(), &loaded) == lrc::Status::ok);
  CHECK(lrc::asset_handle_count(loaded) == report.handles);
  for (const auto& h : roi.handles) CHECK(lrc::find_handle(loaded, ("skin/" + h.name).c_str()) >= 0);
  lrc::destroy_asset(loaded);

  const auto bad = lrc::test::run_tool(
      bake, dir, lrc::test::quote(path) + " --rig skin --core-weight 1.5 -o " + lrc::test::quote(asset));
  CHECK(bad.code == 2);
  CHECK(contains(bad.err, "--core-weight must be a number in (0, 1]"));
}

TEST_CASE("spec joint selections: {\"joint\": NAME, \"min_weight\": w}; errors name the joint") {
  const std::string path = require_mesh("cesium-man.glb");
  if (path.empty()) return;
  const ImportedMesh imported = lrc::offline::import_mesh_file(path);
  const lrc::offline::Topology topo = lrc::offline::build_topology(imported.mesh);
  const std::string arm = "Skeleton_arm_joint_L__2_";
  const std::string spec =
      R"({"rois": [{"name": "arm", "region": {"joint": "Skeleton_arm_joint_L__3_", "min_weight": 0.01},
      "handles": [{"name": "hand", "select": {"joint": ")" +
      arm + R"(", "min_weight": 0.9}}]}]})";
  const auto rois = lrc::offline::parse_roi_spec(spec, imported.mesh, topo, "s.json", &imported.rig);
  REQUIRE(rois.size() == 1);
  const std::vector<uint32_t> expected = lrc::offline::select_by_joint(imported.rig, topo, arm, 0.9, "x");
  CHECK(!expected.empty());
  CHECK(rois[0].handles[0].vertices == expected);
  const std::string missing =
      R"({"rois": [{"name": "a", "region": {"all": true}, "handles": [{"name": "h", "select": {"joint": "nobody"}}]}]})";
  try {
    lrc::offline::parse_roi_spec(missing, imported.mesh, topo, "s.json", &imported.rig);
    FAIL("no error");
  } catch (const lrc::offline::Error& e) {
    CHECK(contains(e.what(), "s.json: rois[0].handles[0].select: no joint named \"nobody\" in the skin"));
  }
  try {  // no skin: the joint is named
    lrc::offline::parse_roi_spec(missing, imported.mesh, topo, "s.json", nullptr);
    FAIL("no error");
  } catch (const lrc::offline::Error& e) {
    CHECK(contains(e.what(), "s.json: rois[0].handles[0].select: joint \"nobody\": the mesh has no skin"));
  }
  const std::string bad_weight =
      R"({"rois": [{"name": "a", "region": {"all": true}, "handles": [{"name": "h", "select": {"joint": "x", "min_weight": 2}}]}]})";
  try {
    lrc::offline::parse_roi_spec(bad_weight, imported.mesh, topo, "s.json", &imported.rig);
    FAIL("no error");
  } catch (const lrc::offline::Error& e) {
    CHECK(contains(e.what(), "s.json: rois[0].handles[0].select.min_weight: must be in (0, 1]"));
  }
}

TEST_CASE(
    "rig from skin: joint names too long for the asset, or shared by two joints, are errors naming them") {
  // A tetrahedron, every vertex on joint 0.
  lrc::offline::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const lrc::offline::Topology topo = lrc::offline::build_topology(mesh);
  lrc::offline::Rig rig;
  rig.skeleton.joints.resize(2);
  rig.skeleton.joints[0].name = "body";
  rig.skeleton.joints[1].name = std::string(48, 'j');
  rig.skeleton.joints[1].parent = 0;
  rig.weights.begin = {0, 1, 2, 3, 4};
  rig.weights.joint = {0, 0, 0, 0};
  rig.weights.weight = {1, 1, 1, 1};
  const auto error = [&] {
    try {
      lrc::offline::rig_from_skin(mesh, topo, rig);
    } catch (const lrc::offline::Error& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  CHECK(contains(error(), "joint 1 \"" + std::string(48, 'j') + "\": a handle name must be 1 to 47 bytes"));
  rig.skeleton.joints[1].name = "body";
  CHECK(contains(error(), "joints 0 and 1 share the name \"body\""));
  rig.skeleton.joints[1].name = "tail";
  // Every vertex on "body": one handle; a tetrahedron all handle has no free vertex,
  // which the ROI check (classify_roi) reports, not the rig.
  const lrc::offline::RoiSpec roi = lrc::offline::rig_from_skin(mesh, topo, rig);
  REQUIRE(roi.handles.size() == 1);
  CHECK(roi.handles[0].name == "body");
  CHECK(roi.handles[0].vertices.size() == 4);
  CHECK(contains(error(), "<no error>"));
  lrc::offline::Rig none;
  try {
    lrc::offline::rig_from_skin(mesh, topo, none);
    FAIL("no error");
  } catch (const lrc::offline::Error& e) {
    CHECK(contains(e.what(), "the mesh has no skin"));
  }
}

TEST_CASE(
    "lrc-bake --rig: a mesh without a skin is an error; --rig takes only skin; --rig and --sel exclude each "
    "other") {
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  lrc::test::TempDir dir;
  lrc::test::write_file(dir / "t.obj",
                        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string obj = lrc::test::quote(dir / "t.obj"), out = " -o " + lrc::test::quote(dir / "t.lrc");
  auto run = lrc::test::run_tool(bake, dir, obj + " --rig skin" + out);
  CHECK(run.code == 1);
  CHECK(contains(run.err, "t.obj: --rig skin: the mesh has no skin"));
  run = lrc::test::run_tool(bake, dir, obj + " --rig bones" + out);
  CHECK(run.code == 2);
  CHECK(contains(run.err, "--rig must be skin, not \"bones\""));
  run = lrc::test::run_tool(bake, dir, obj + " --rig skin --sel s.sel" + out);
  CHECK(run.code == 2);
  CHECK(contains(run.err, "give exactly one of --spec, --sel or --rig skin"));
  CHECK(!lrc::test::file_exists(dir / "t.lrc"));
}

TEST_CASE(
    "lrc-bake --rig skin --spec on CesiumMan: the spec lays out the ROIs, the joints' cores give their "
    "handles") {
  const std::string path = require_mesh("cesium-man.glb");
  if (path.empty()) return;
  const ImportedMesh imported = lrc::offline::import_mesh_file(path);
  const lrc::offline::Topology topo = lrc::offline::build_topology(imported.mesh);
  using lrc::offline::SpecHandles;
  // One ROI over everything and no handle listed: the same handles as --rig skin alone.
  const auto all =
      lrc::offline::parse_roi_spec(R"({"rois": [{"name": "body", "region": {"all": true}}]})", imported.mesh,
                                   topo, "s.json", &imported.rig, SpecHandles::optional);
  const lrc::offline::RoiSpec whole = lrc::offline::rig_from_skin(imported.mesh, topo, imported.rig);
  const auto body = lrc::offline::rig_rois_from_skin(imported.mesh, topo, imported.rig, all);
  REQUIRE(body.size() == 1);
  REQUIRE(body[0].handles.size() == whole.handles.size());
  for (size_t h = 0; h < whole.handles.size(); ++h) {
    CHECK(body[0].handles[h].name == whole.handles[h].name);
    CHECK(body[0].handles[h].vertices == whole.handles[h].vertices);
  }
  // Without SpecHandles::optional, a ROI without handles stays an error.
  CHECK_THROWS_WITH_AS(
      lrc::offline::parse_roi_spec(R"({"rois": [{"name": "body", "region": {"all": true}}]})", imported.mesh,
                                   topo, "s.json", &imported.rig),
      doctest::Contains("needs a non-empty \"handles\" array"), lrc::offline::Error);

  // A handle of the spec's own ("grip": the left hand's core, and more): grip first,
  // then the joints' cores inside the region, none overlapping grip (the hand joint's
  // core is all grip, so it makes no handle of its own).
  const std::string arm_spec = R"({"rois": [{"name": "arm", "region": {"all": true},
      "handles": [{"name": "grip", "select": {"joint": "Skeleton_arm_joint_L__2_", "min_weight": 0.9}}]}]})";
  const auto layout = lrc::offline::parse_roi_spec(arm_spec, imported.mesh, topo, "s.json", &imported.rig,
                                                   SpecHandles::optional);
  lrc::offline::SkinRigReport report;
  const auto arm = lrc::offline::rig_rois_from_skin(imported.mesh, topo, imported.rig, layout, {}, &report);
  REQUIRE(arm.size() == 1);
  REQUIRE(arm[0].handles.size() == whole.handles.size());  // grip + the 9 other joints' cores
  CHECK(arm[0].handles[0].name == "grip");
  for (const auto& h : arm[0].handles) CHECK(h.name != "Skeleton_arm_joint_L__2_");
  CHECK(report.handles == arm[0].handles.size() - 1);
  std::vector<uint8_t> in_region(imported.mesh.positions.size(), 0),
      in_grip(imported.mesh.positions.size(), 0);
  for (uint32_t v : arm[0].region) in_region[v] = 1;
  for (uint32_t v : arm[0].handles[0].vertices) in_grip[v] = 1;
  for (size_t h = 1; h < arm[0].handles.size(); ++h)
    for (uint32_t v : arm[0].handles[h].vertices) {
      CHECK(in_region[v]);
      CHECK(!in_grip[v]);
    }
  MESSAGE("CesiumMan arm ROI: " << arm[0].region.size() << " vertices, grip + " << report.handles
                                << " joint handles");

  // Through lrc-bake: the asset has both kinds of handle, and its skeleton.
  lrc::test::TempDir dir;
  lrc::test::write_file(dir / "arm.json", arm_spec);
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake", asset = dir / "arm.lrc";
  auto run = lrc::test::run_tool(bake, dir,
                                 lrc::test::quote(path) + " --rig skin --spec " +
                                     lrc::test::quote(dir / "arm.json") + " -o " + lrc::test::quote(asset));
  MESSAGE(run.out << run.err);
  REQUIRE(run.code == 0);
  lrc::Asset* loaded = nullptr;
  REQUIRE(lrc::load_asset_file(asset.c_str(), &loaded) == lrc::Status::ok);
  CHECK(lrc::asset_handle_count(loaded) == arm[0].handles.size());
  for (const auto& h : arm[0].handles) CHECK(lrc::find_handle(loaded, ("arm/" + h.name).c_str()) >= 0);
  CHECK(lrc::asset_joint_count(loaded) == imported.rig.skeleton.joints.size());
  lrc::destroy_asset(loaded);

  // A listed handle named like a joint, and a ROI left with no handle, are errors naming them.
  lrc::test::write_file(dir / "clash.json", R"({"rois": [{"name": "arm", "region": {"all": true},
      "handles": [{"name": "Skeleton_arm_joint_L__2_", "select": {"indices": [0]}}]}]})");
  run = lrc::test::run_tool(bake, dir,
                            lrc::test::quote(path) + " --rig skin --spec " +
                                lrc::test::quote(dir / "clash.json") + " -o " +
                                lrc::test::quote(dir / "clash.lrc"));
  CHECK(run.code == 1);
  CHECK(contains(run.err, "ROI \"arm\": handle \"Skeleton_arm_joint_L__2_\" has the name of a joint"));
  lrc::offline::SkinRigOptions strict;
  strict.min_core_vertices = 1000000;
  strict.peak_margin = -1;  // no peaks either
  CHECK_THROWS_WITH_AS(lrc::offline::rig_rois_from_skin(imported.mesh, topo, imported.rig, all, strict),
                       doctest::Contains("ROI \"body\": no handle"), lrc::offline::Error);
  CHECK(!lrc::test::file_exists(dir / "clash.lrc"));
}
