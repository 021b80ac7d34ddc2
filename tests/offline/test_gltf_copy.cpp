// lrc-pose-gltf ASSET --source CHAR.glb -o posed.glb|.gltf (offline/include/lrc/offline/gltf_copy.hpp):
// the posed glTF is a copy of the source, checked on the shared fox (skinned, flat,
// no NORMAL) and CesiumMan (skinned, textured, node tree) with three readers: our
// importer, tinygltf (counts, attribute sets, raw accessors, image bytes) and the
// Khronos glTF validator (tests/tools/gltf_validate.js, through node; skipped with
// a message when node or the validator is absent). --skin rest|pose|none on those
// and a synthetic skinned bar: each copy skinned at its written node pose (or, with
// no skin left, as stored) is lrc-pose's pose.
#include "test_import_helpers.hpp"

#include "support/cli_run.hpp"
#include "support/test_support.hpp"

#include "lrc/offline/animation.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

using lrc::offline::ImportedMesh;
using lrc::test::contains;
using lrc::test::quote;
using lrc::test::TempDir;
using lrc::test::ToolRun;

namespace {

const std::string kBake = LRC_BINARY_DIR "/offline/lrc-bake";
const std::string kPose = LRC_BINARY_DIR "/runtime/lrc-pose";
const std::string kPoseGltf = LRC_BINARY_DIR "/offline/lrc-pose-gltf";

bool no_images(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
               void*) {
  return true;
}

tinygltf::Model load_model(const std::string& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(no_images, nullptr);
  std::string err, warn;
  const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  REQUIRE_MESSAGE(ok, path << ": " << err);
  return m;
}

// Accessor `index` as floats (FLOAT components only).
std::vector<float> floats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(size_t(index));
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const size_t width = size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
  const tinygltf::BufferView& v = m.bufferViews.at(size_t(a.bufferView));
  const size_t stride = v.byteStride ? v.byteStride : 4 * width;
  std::vector<float> out(a.count * width);
  for (size_t e = 0; e < a.count; ++e)
    std::memcpy(&out[e * width],
                m.buffers.at(size_t(v.buffer)).data.data() + v.byteOffset + a.byteOffset + e * stride,
                4 * width);
  return out;
}

std::vector<unsigned char> view_bytes(const tinygltf::Model& m, int view) {
  const tinygltf::BufferView& v = m.bufferViews.at(size_t(view));
  const auto& data = m.buffers.at(size_t(v.buffer)).data;
  return std::vector<unsigned char>(data.begin() + long(v.byteOffset),
                                    data.begin() + long(v.byteOffset + v.byteLength));
}

std::set<std::string> attribute_names(const tinygltf::Primitive& p) {
  std::set<std::string> out;
  for (const auto& [k, v] : p.attributes) out.insert(k);
  return out;
}

// The shared structure survives the copy: every count, every attribute set, the image bytes.
void check_carried_through(const tinygltf::Model& src, const tinygltf::Model& out) {
  CHECK(out.materials.size() == src.materials.size());
  CHECK(out.textures.size() == src.textures.size());
  CHECK(out.images.size() == src.images.size());
  CHECK(out.samplers.size() == src.samplers.size());
  CHECK(out.skins.size() == src.skins.size());
  CHECK(out.animations.size() == src.animations.size());
  CHECK(out.nodes.size() == src.nodes.size());
  CHECK(out.meshes.size() == src.meshes.size());
  CHECK(out.scenes.size() == src.scenes.size());
  CHECK(out.buffers.size() == 1);
  for (size_t i = 0; i < std::min(out.images.size(), src.images.size()); ++i) {
    CHECK(out.images[i].mimeType == src.images[i].mimeType);
    REQUIRE(src.images[i].bufferView >= 0);
    REQUIRE(out.images[i].bufferView >= 0);
    CHECK(view_bytes(out, out.images[i].bufferView) == view_bytes(src, src.images[i].bufferView));
  }
  for (size_t i = 0; i < std::min(out.nodes.size(), src.nodes.size()); ++i) {
    CHECK(out.nodes[i].name == src.nodes[i].name);
    CHECK(out.nodes[i].children == src.nodes[i].children);
    CHECK(out.nodes[i].skin == src.nodes[i].skin);
  }
  for (size_t a = 0; a < std::min(out.animations.size(), src.animations.size()); ++a)
    CHECK(out.animations[a].channels.size() == src.animations[a].channels.size());
  REQUIRE(out.meshes.size() == src.meshes.size());
  for (size_t mesh = 0; mesh < src.meshes.size(); ++mesh) {
    REQUIRE(out.meshes[mesh].primitives.size() == src.meshes[mesh].primitives.size());
    for (size_t p = 0; p < src.meshes[mesh].primitives.size(); ++p) {
      const tinygltf::Primitive &a = src.meshes[mesh].primitives[p], &b = out.meshes[mesh].primitives[p];
      CHECK(attribute_names(b) == attribute_names(a));
      CHECK(b.material == a.material);
      CHECK(b.mode == a.mode);
      // Attributes other than the posed ones are the source's accessors, unchanged.
      for (const auto& [name, index] : a.attributes)
        if (name != "POSITION" && name != "NORMAL" && name != "TANGENT" && b.attributes.count(name))
          CHECK(view_bytes(out, out.accessors[size_t(b.attributes.at(name))].bufferView) ==
                view_bytes(src, src.accessors[size_t(index)].bufferView));
    }
  }
}

// Runs the Khronos validator; the number of errors it reports, or -1 (and a skip) without it.
int validator_errors(const TempDir& dir, const std::string& file) {
  if (std::system("command -v node > /dev/null 2>&1") != 0) {
    lrc::test::skip("node is not installed: the Khronos glTF validator check of " + file + " did not run");
    return -1;
  }
  const std::string js = std::string(LRC_TEST_DATA) + "/../tools/gltf_validate.js";
  const ToolRun run =
      lrc::test::run_tool("env", dir,
                          quote("NODE_PATH=" + std::string(LRC_BINARY_DIR) + "/npm/node_modules") + " node " +
                              quote(js) + " " + quote(file));
  if (run.code == 3) {
    lrc::test::skip(
        "the Khronos glTF validator is not installed (npm install --prefix build/npm gltf-validator): " +
        file + " was not validated");
    return -1;
  }
  REQUIRE_MESSAGE(run.code == 0, run.out << run.err);
  MESSAGE("glTF validator on " << file << ": " << run.out);
  int errors = -1;
  REQUIRE(std::sscanf(run.out.c_str(), "errors %d", &errors) == 1);
  return errors;
}

struct Obj {
  std::vector<Eigen::Vector3d> v, vn;
  std::vector<std::array<uint32_t, 3>> face_v, face_vn;  // 0-based
};

// lrc-pose's OBJ: v (welded, asset order), vt, vn (per render vertex), f v/vt/vn or v//vn.
Obj read_obj(const std::string& text) {
  Obj o;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    Eigen::Vector3d x;
    if (tag == "v" || tag == "vn") {
      ls >> x.x() >> x.y() >> x.z();
      (tag == "v" ? o.v : o.vn).push_back(x);
    } else if (tag == "f") {
      std::array<uint32_t, 3> fv{}, fn{};
      for (int c = 0; c < 3; ++c) {
        std::string corner;
        ls >> corner;
        fv[size_t(c)] = uint32_t(std::stoul(corner)) - 1;
        fn[size_t(c)] = uint32_t(std::stoul(corner.substr(corner.rfind('/') + 1))) - 1;
      }
      o.face_v.push_back(fv);
      o.face_vn.push_back(fn);
    }
  }
  return o;
}

double max_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

// Byte offset in `glb` of float component `component` of element `element` of accessor `accessor`.
size_t glb_float_offset(const std::string& glb, const tinygltf::Model& m, int accessor, size_t element,
                        size_t component) {
  uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const tinygltf::Accessor& a = m.accessors.at(size_t(accessor));
  const tinygltf::BufferView& v = m.bufferViews.at(size_t(a.bufferView));
  const size_t stride = v.byteStride ? v.byteStride : 12;
  return 20 + json_length + 8 + v.byteOffset + a.byteOffset + element * stride + 4 * component;
}

struct Character {
  std::string file;
  std::string joint;   // a joint to bend
  std::string rotate;  // --rotate ax,ay,az,deg
};

void check_character(const Character& c) {
  const std::string path = lrc::test::shared_mesh(c.file);
  if (path.empty()) return;
  TempDir dir;
  const std::string asset = dir / "char.lrc";
  const ToolRun bake = lrc::test::run_tool(kBake, dir, quote(path) + " --rig skin -o " + quote(asset));
  REQUIRE_MESSAGE(bake.code == 0, bake.err);

  const ImportedMesh source = lrc::offline::import_mesh_file(path);
  const double diagonal = lrc::offline::bounding_box_diagonal(source.mesh.positions);
  const tinygltf::Model src = load_model(path);

  // Identity: the source's own geometry back, in the file's (bind) frame.
  for (const std::string out_name : {"id.glb", "id.gltf"}) {
    CAPTURE(out_name);
    const std::string out = dir / out_name;
    const ToolRun pose =
        lrc::test::run_tool(kPoseGltf, dir, quote(asset) + " --source " + quote(path) + " -o " + quote(out));
    REQUIRE_MESSAGE(pose.code == 0, pose.err);
    const tinygltf::Model copy = load_model(out);
    check_carried_through(src, copy);
    double position_error = 0, normal_error = 0;
    for (size_t p = 0; p < src.meshes[0].primitives.size(); ++p) {
      const tinygltf::Primitive &a = src.meshes[0].primitives[p], &b = copy.meshes[0].primitives[p];
      const std::vector<float> pa = floats(src, a.attributes.at("POSITION")),
                               pb = floats(copy, b.attributes.at("POSITION"));
      REQUIRE(pa.size() == pb.size());
      for (size_t i = 0; i < pa.size(); ++i)
        position_error = std::max(position_error, double(std::fabs(pa[i] - pb[i])));
      if (!a.attributes.count("NORMAL")) continue;
      const std::vector<float> na = floats(src, a.attributes.at("NORMAL")),
                               nb = floats(copy, b.attributes.at("NORMAL"));
      REQUIRE(na.size() == nb.size());
      for (size_t i = 0; i < na.size(); i += 3)
        normal_error = std::max(normal_error, (Eigen::Vector3d(na[i], na[i + 1], na[i + 2]) -
                                               Eigen::Vector3d(nb[i], nb[i + 1], nb[i + 2]))
                                                  .norm());
    }
    MESSAGE(c.file << " at identity -> " << out_name << ": POSITION within " << position_error / diagonal
                   << " of the bbox diagonal, NORMAL within " << normal_error);
    CHECK(position_error <= 1e-5 * diagonal);
    CHECK(normal_error <= 1e-3);
    // Our importer: the same render structure, rest positions and UVs.
    const ImportedMesh back = lrc::offline::import_mesh_file(out);
    CHECK(back.render.render_to_vertex == source.render.render_to_vertex);
    CHECK(back.render.faces == source.render.faces);
    CHECK(back.attributes.normal_groups == source.attributes.normal_groups);
    CHECK(back.attributes.uv_sets == source.attributes.uv_sets);
    CHECK(max_distance(back.mesh.positions, source.mesh.positions) <= 1e-5 * diagonal);
    const int errors = validator_errors(dir, out);
    if (errors >= 0) CHECK(errors == 0);
  }

  // A bent joint: the copy changes, stays finite, and re-imports as the runtime's pose.
  const std::string bend = quote(asset) + " --joint " + c.joint + " --rotate " + c.rotate;
  const ToolRun posed_run = lrc::test::run_tool(
      kPoseGltf, dir, bend + " --source " + quote(path) + " -o " + quote(dir / "posed.glb"));
  REQUIRE_MESSAGE(posed_run.code == 0, posed_run.err);
  REQUIRE(lrc::test::run_tool(kPose, dir, bend + " -o " + quote(dir / "posed.obj")).code == 0);
  const Obj obj = read_obj(lrc::test::read_file(dir / "posed.obj"));
  const ImportedMesh posed = lrc::offline::import_mesh_file(dir / "posed.glb");
  REQUIRE(posed.render.render_to_vertex == source.render.render_to_vertex);
  CHECK(posed.attributes.normal_groups ==
        source.attributes.normal_groups);  // hard edges stay hard, seams smooth
  for (const Eigen::Vector3d& x : posed.mesh.positions) REQUIRE(x.allFinite());
  const double moved = max_distance(posed.mesh.positions, source.mesh.positions);
  const double error = max_distance(posed.mesh.positions, obj.v);
  MESSAGE(c.file << " --joint " << c.joint << " --rotate " << c.rotate << ": moved up to " << moved / diagonal
                 << " of the bbox; re-imported within " << error / diagonal << " of the runtime's pose");
  CHECK(moved > 1e-2 * diagonal);
  CHECK(error <= 1e-5 * diagonal);
  const int errors = validator_errors(dir, dir / "posed.glb");
  if (errors >= 0) CHECK(errors == 0);

  // Flat-shaded primitives (no NORMAL) stay without NORMAL, so glTF shades each face
  // with its face normal: the runtime's normals there are one per face, that normal.
  const tinygltf::Model posed_model = load_model(dir / "posed.glb");
  bool any_flat = false;
  for (const tinygltf::Primitive& p : src.meshes[0].primitives)
    any_flat = any_flat || !p.attributes.count("NORMAL");
  if (any_flat) {
    for (const tinygltf::Primitive& p : posed_model.meshes[0].primitives)
      CHECK(p.attributes.count("NORMAL") == 0);
    double worst = 0;
    for (size_t f = 0; f < obj.face_v.size(); ++f) {
      const auto& fv = obj.face_v[f];
      const Eigen::Vector3d face = (posed.mesh.positions[fv[1]] - posed.mesh.positions[fv[0]])
                                       .cross(posed.mesh.positions[fv[2]] - posed.mesh.positions[fv[0]]);
      if (!(face.norm() > 0)) continue;
      for (uint32_t corner : obj.face_vn[f])
        worst = std::max(worst, (obj.vn[corner] - face.normalized()).norm());
    }
    MESSAGE(c.file << ": flat corners' posed normals within " << worst << " of their face's normal");
    CHECK(worst <= 1e-3);
  }

  // Refusals: a copy to anything but .glb/.gltf (exit 2), lrc-pose given --source (exit 2, naming
  // lrc-pose-gltf), a source that does not match (exit 1); no file either way.
  const std::vector<std::string> before = dir.files();
  const ToolRun obj_source = lrc::test::run_tool(
      kPoseGltf, dir, quote(asset) + " --source " + quote(path) + " -o " + quote(dir / "x.obj"));
  CHECK(obj_source.code == 2);
  CHECK(contains(obj_source.err, "lrc-pose-gltf writes .glb or .gltf, not .obj"));
  const ToolRun pose_source = lrc::test::run_tool(
      kPose, dir, quote(asset) + " --source " + quote(path) + " -o " + quote(dir / "x.glb"));
  CHECK(pose_source.code == 2);
  CHECK(contains(pose_source.err, "lrc-pose-gltf"));
  const ToolRun no_source = lrc::test::run_tool(kPoseGltf, dir, quote(asset) + " -o " + quote(dir / "x.glb"));
  CHECK(no_source.code == 2);
  CHECK(contains(no_source.err, "--source SOURCE.glb|SOURCE.gltf is required"));
  // The same file with one POSITION moved by a tenth of the bbox diagonal.
  std::string moved_glb = lrc::test::read_file(path);
  const size_t at =
      glb_float_offset(moved_glb, src, src.meshes[0].primitives[0].attributes.at("POSITION"), 0, 0);
  float x = 0;
  std::memcpy(&x, moved_glb.data() + at, 4);
  x += float(0.1 *
             diagonal);  // (bind space is not rest space, but the offset shows in both for these characters)
  std::memcpy(&moved_glb[at], &x, 4);
  lrc::test::write_file(dir / "moved.glb", moved_glb);
  const ToolRun moved_run = lrc::test::run_tool(
      kPoseGltf, dir, quote(asset) + " --source " + quote(dir / "moved.glb") + " -o " + quote(dir / "x.glb"));
  CHECK(moved_run.code == 1);
  CHECK(contains(moved_run.err, "does not match the asset: render vertex "));
  CHECK(contains(moved_run.err, "rest position"));
  std::vector<std::string> expected = before;
  expected.push_back("moved.glb");
  std::sort(expected.begin(), expected.end());
  CHECK(dir.files() == expected);
}

}  // namespace

TEST_CASE(
    "lrc-pose-gltf --source fox.glb -o X.glb|.gltf: a copy of the fox (skinned, flat), posed, valid, "
    "re-importing "
    "as posed") {
  check_character({"fox.glb", "b_Neck_04", "1,0,0,35"});
}

TEST_CASE(
    "lrc-pose-gltf --source cesium-man.glb -o X.glb|.gltf: a copy of CesiumMan (skinned, textured, normals), "
    "posed, valid") {
  check_character({"cesium-man.glb", "Skeleton_arm_joint_L__3_", "0,0,1,40"});
}

TEST_CASE(
    "lrc-pose-gltf: a source with another render vertex count is refused with exit 1, naming the "
    "counts") {
  const std::string fox = lrc::test::shared_mesh("fox.glb"), man = lrc::test::shared_mesh("cesium-man.glb");
  if (fox.empty() || man.empty()) return;
  TempDir dir;
  REQUIRE(lrc::test::run_tool(kBake, dir, quote(fox) + " --rig skin -o " + quote(dir / "fox.lrc")).code == 0);
  const ToolRun run = lrc::test::run_tool(
      kPoseGltf, dir, quote(dir / "fox.lrc") + " --source " + quote(man) + " -o " + quote(dir / "x.glb"));
  CHECK(run.code == 1);
  CHECK(contains(run.err, "does not match the asset: the source has "));
  CHECK(contains(run.err, "render vertices, the asset "));
  CHECK(dir.files() == std::vector<std::string>{"fox.lrc"});
}

namespace {

// A bar (make_bar) as a glTF mesh with NORMAL (area-weighted), TANGENT (handedness
// alternating) and TEXCOORD_0, instanced by two nodes: node 0 scaled by 2 and turned
// 30 degrees about z, node 1 moved by (3, 0, 0). Written by tinygltf.
std::string instanced_bar_glb(const lrc::offline::Mesh& bar) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.emplace_back();
  const auto add = [&](const std::vector<float>& values, int type, size_t width,
                       int component = TINYGLTF_COMPONENT_TYPE_FLOAT, const void* raw = nullptr,
                       size_t raw_size = 0) {
    std::vector<unsigned char>& data = m.buffers[0].data;
    while (data.size() % 4) data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    const auto* bytes =
        raw ? static_cast<const unsigned char*>(raw) : reinterpret_cast<const unsigned char*>(values.data());
    view.byteLength = raw ? raw_size : values.size() * 4;
    data.insert(data.end(), bytes, bytes + view.byteLength);
    m.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = int(m.bufferViews.size()) - 1;
    a.componentType = component;
    a.type = type;
    a.count = raw ? raw_size / 4 : values.size() / width;
    if (type == TINYGLTF_TYPE_VEC3 && values.size() && !raw) {  // POSITION needs bounds
      a.minValues = {1e30, 1e30, 1e30};
      a.maxValues = {-1e30, -1e30, -1e30};
      for (size_t i = 0; i < values.size(); ++i) {
        a.minValues[i % 3] = std::min(a.minValues[i % 3], double(values[i]));
        a.maxValues[i % 3] = std::max(a.maxValues[i % 3], double(values[i]));
      }
    }
    m.accessors.push_back(a);
    return int(m.accessors.size()) - 1;
  };
  const size_t n = bar.positions.size();
  std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
  for (const auto& f : bar.faces) {
    const Eigen::Vector3d c =
        (bar.positions[f[1]] - bar.positions[f[0]]).cross(bar.positions[f[2]] - bar.positions[f[0]]);
    for (uint32_t v : f) normal[v] += c;
  }
  std::vector<float> positions, normals, tangents, uvs;
  for (size_t v = 0; v < n; ++v) {
    const Eigen::Vector3d x = bar.positions[v], nv = normal[v].normalized();
    Eigen::Vector3d t = nv.cross(Eigen::Vector3d(0.3, 1, 0.2)).normalized();
    for (int c = 0; c < 3; ++c)
      positions.push_back(float(x[c])), normals.push_back(float(nv[c])), tangents.push_back(float(t[c]));
    tangents.push_back(v % 2 ? -1.0f : 1.0f);
    uvs.push_back(float(x.z())), uvs.push_back(float(std::atan2(x.y(), x.x())));
  }
  std::vector<uint32_t> indices;
  for (const auto& f : bar.faces) indices.insert(indices.end(), f.begin(), f.end());
  tinygltf::Primitive p;
  p.attributes["POSITION"] = add(positions, TINYGLTF_TYPE_VEC3, 3);
  p.attributes["NORMAL"] = add(normals, TINYGLTF_TYPE_VEC3, 3);
  m.accessors.back().minValues.clear(), m.accessors.back().maxValues.clear();
  p.attributes["TANGENT"] = add(tangents, TINYGLTF_TYPE_VEC4, 4);
  p.attributes["TEXCOORD_0"] = add(uvs, TINYGLTF_TYPE_VEC2, 2);
  p.indices = add({}, TINYGLTF_TYPE_SCALAR, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, indices.data(),
                  indices.size() * 4);
  p.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = "bar";
  mesh.primitives.push_back(p);
  m.meshes.push_back(mesh);
  tinygltf::Node a, b;
  a.name = "big";
  a.mesh = 0;
  a.scale = {2, 2, 2};
  a.rotation = {0, 0, std::sin(M_PI / 12), std::cos(M_PI / 12)};
  b.name = "moved";
  b.mesh = 0;
  b.translation = {3, 0, 0};
  m.nodes = {a, b};
  tinygltf::Scene scene;
  scene.nodes = {0, 1};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  REQUIRE(writer.WriteGltfSceneToStream(&m, out, false, true));
  return out.str();
}

// instanced_bar_glb() of an 8 x 12 bar as DIR/bar.glb, baked to DIR/bar.lrc with one ROI
// "bend" and its handle "tip" around node 0's tip at (0, 0, 2) (node 1, at x = 3, is
// outside the ROI). Returns the bar.
lrc::offline::Mesh bake_instanced_bar(const TempDir& dir) {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(8, 12, 0.1, 1.0);
  lrc::test::write_file(dir / "bar.glb", instanced_bar_glb(bar));
  lrc::test::write_file(
      dir / "spec.json",
      R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 2], "radius": 1.2}},
      "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 2], "radius": 0.3}}}]}]})");
  const ToolRun bake = lrc::test::run_tool(
      kBake, dir,
      quote(dir / "bar.glb") + " --spec " + quote(dir / "spec.json") + " -o " + quote(dir / "bar.lrc"));
  REQUIRE_MESSAGE(bake.code == 0, bake.err);
  return bar;
}

}  // namespace

TEST_CASE(
    "lrc-pose-gltf: an instanced, node-transformed glTF with TANGENT: per-instance meshes, local frames, "
    "tangents kept") {
  TempDir dir;
  const lrc::offline::Mesh bar = bake_instanced_bar(dir);
  const tinygltf::Model src = load_model(dir / "bar.glb");
  const ImportedMesh source = lrc::offline::import_mesh_file(dir / "bar.glb");
  const double diagonal = lrc::offline::bounding_box_diagonal(source.mesh.positions);

  // Identity: both nodes' meshes give back the stored positions, normals and tangents.
  REQUIRE(lrc::test::run_tool(
              kPoseGltf, dir,
              quote(dir / "bar.lrc") + " --source " + quote(dir / "bar.glb") + " -o " + quote(dir / "id.glb"))
              .code == 0);
  const tinygltf::Model id = load_model(dir / "id.glb");
  REQUIRE(id.meshes.size() == 2);  // node 1 got its own copy
  CHECK(id.nodes[0].mesh == 0);
  CHECK(id.nodes[1].mesh == 1);
  const tinygltf::Primitive& stored = src.meshes[0].primitives[0];
  double position_error = 0, normal_error = 0, tangent_error = 0;
  bool handedness_kept = true;
  for (int mesh = 0; mesh < 2; ++mesh) {
    const tinygltf::Primitive& copy = id.meshes[size_t(mesh)].primitives[0];
    CHECK(attribute_names(copy) == attribute_names(stored));
    const auto compare = [&](const char* name, size_t width, double& worst) {
      const std::vector<float> a = floats(src, stored.attributes.at(name)),
                               b = floats(id, copy.attributes.at(name));
      REQUIRE(a.size() == b.size());
      for (size_t i = 0; i < a.size(); i += width) {
        for (size_t c = 0; c < 3; ++c) worst = std::max(worst, double(std::fabs(a[i + c] - b[i + c])));
        if (width == 4) handedness_kept = handedness_kept && a[i + 3] == b[i + 3];
      }
    };
    compare("POSITION", 3, position_error);
    compare("NORMAL", 3, normal_error);
    compare("TANGENT", 4, tangent_error);
  }
  MESSAGE("instanced bar at identity: POSITION within " << position_error / diagonal
                                                        << " of the bbox, NORMAL within " << normal_error
                                                        << ", TANGENT within " << tangent_error);
  CHECK(position_error <= 1e-5 * diagonal);
  CHECK(normal_error <= 1e-3);
  CHECK(tangent_error <= 1e-3);
  CHECK(handedness_kept);
  const int id_errors = validator_errors(dir, dir / "id.glb");
  if (id_errors >= 0) CHECK(id_errors == 0);

  // A bent tip: node 0's mesh follows the runtime's pose (through its node transform),
  // node 1's copy stays at rest; tangents stay unit with their handedness.
  const std::string bend = quote(dir / "bar.lrc") + " --handle bend/tip --rotate 1,0,0,40";
  REQUIRE(
      lrc::test::run_tool(kPoseGltf, dir,
                          bend + " --source " + quote(dir / "bar.glb") + " -o " + quote(dir / "posed.gltf"))
          .code == 0);
  REQUIRE(lrc::test::run_tool(kPose, dir, bend + " -o " + quote(dir / "posed.obj")).code == 0);
  const Obj obj = read_obj(lrc::test::read_file(dir / "posed.obj"));
  const ImportedMesh back = lrc::offline::import_mesh_file(dir / "posed.gltf");  // mesh 0: node 0 only now
  REQUIRE(back.mesh.positions.size() * 2 == obj.v.size());
  double error = 0, moved = 0;
  for (size_t v = 0; v < back.mesh.positions.size(); ++v) {
    error = std::max(error, (back.mesh.positions[v] - obj.v[v]).norm());
    moved = std::max(moved, (back.mesh.positions[v] - source.mesh.positions[v]).norm());
  }
  MESSAGE("instanced bar, tip bent 40 degrees: node 0 moved up to "
          << moved / diagonal << " of the bbox, re-imported within " << error / diagonal
          << " of the runtime's pose");
  CHECK(moved > 1e-2 * diagonal);
  CHECK(error <= 1e-5 * diagonal);
  const tinygltf::Model posed = load_model(dir / "posed.gltf");
  const std::vector<float> rest_b = floats(src, stored.attributes.at("POSITION"));
  const std::vector<float> posed_b = floats(posed, posed.meshes[1].primitives[0].attributes.at("POSITION"));
  REQUIRE(rest_b.size() == posed_b.size());
  double b_moved = 0;
  for (size_t i = 0; i < rest_b.size(); ++i)
    b_moved = std::max(b_moved, double(std::fabs(rest_b[i] - posed_b[i])));
  CHECK(b_moved <= 1e-6 * diagonal);
  const std::vector<float> t = floats(posed, posed.meshes[0].primitives[0].attributes.at("TANGENT"));
  const std::vector<float> t_rest = floats(src, stored.attributes.at("TANGENT"));
  double worst_unit = 0;
  for (size_t i = 0; i < t.size(); i += 4) {
    worst_unit = std::max(worst_unit, std::fabs(Eigen::Vector3d(t[i], t[i + 1], t[i + 2]).norm() - 1));
    CHECK(t[i + 3] == t_rest[i + 3]);
  }
  CHECK(worst_unit <= 1e-5);
  const int errors = validator_errors(dir, dir / "posed.gltf");
  if (errors >= 0) CHECK(errors == 0);
}

TEST_CASE(
    "lrc-morph A.glb B.glb --t T -o X.glb: a copy of A with the in-between (CesiumMan and its posed copy)") {
  const std::string path = lrc::test::shared_mesh("cesium-man.glb");
  if (path.empty()) return;
  TempDir dir;
  const std::string asset = dir / "man.lrc", posed = dir / "twist.glb";
  REQUIRE(lrc::test::run_tool(kBake, dir, quote(path) + " --rig skin -o " + quote(asset)).code == 0);
  // B: the same man with the left forearm twisted (a posed copy, same structure).
  REQUIRE(lrc::test::run_tool(kPoseGltf, dir,
                              quote(asset) +
                                  " --joint Skeleton_arm_joint_L__3_ --rotate 1,0,0,120 --source " +
                                  quote(path) + " -o " + quote(posed))
              .code == 0);
  const ImportedMesh a = lrc::offline::import_mesh_file(path), b = lrc::offline::import_mesh_file(posed);
  const double diagonal = lrc::offline::bounding_box_diagonal(a.mesh.positions);
  const tinygltf::Model src = load_model(path);
  const std::string morph = LRC_BINARY_DIR "/offline/lrc-morph";
  for (const char* t : {"0", "0.5"}) {
    CAPTURE(t);
    const std::string out = dir / (std::string("mid-") + t + ".glb");
    const ToolRun run =
        lrc::test::run_tool(morph, dir, quote(path) + " " + quote(posed) + " --t " + t + " -o " + quote(out));
    REQUIRE_MESSAGE(run.code == 0, run.err);
    CHECK(contains(run.out, "a copy of"));
    check_carried_through(src, load_model(out));  // materials, textures, skin, animations, nodes
    const ImportedMesh mid = lrc::offline::import_mesh_file(out);
    CHECK(mid.render.render_to_vertex == a.render.render_to_vertex);
    CHECK(mid.attributes.uv_sets == a.attributes.uv_sets);
    const double from_a = max_distance(mid.mesh.positions, a.mesh.positions),
                 from_b = max_distance(mid.mesh.positions, b.mesh.positions);
    MESSAGE("lrc-morph --t " << std::string(t) << ": re-imported copy " << from_a / diagonal << " from A, "
                             << from_b / diagonal << " from B (of the bbox)");
    if (std::string(t) == "0") {
      CHECK(from_a <= 1e-5 * diagonal);
    } else {
      CHECK(from_a > 1e-3 * diagonal);
      CHECK(from_b > 1e-3 * diagonal);
    }
    const int errors = validator_errors(dir, out);
    if (errors >= 0) CHECK(errors == 0);
  }
  // --steps: still one new glTF with morph targets (not a copy).
  const ToolRun steps = lrc::test::run_tool(
      morph, dir, quote(path) + " " + quote(posed) + " --steps 3 -o " + quote(dir / "walk.glb"));
  REQUIRE_MESSAGE(steps.code == 0, steps.err);
  CHECK(contains(steps.out, "3 in-betweens (2 morph targets"));
}

namespace {

// lrc-pose's binary PLY (ply_write.hpp): per render vertex x y z nx ny nz [u v], then the faces.
struct Ply {
  std::vector<float> positions, normals, uvs;
  std::vector<uint32_t> indices;
};

Ply read_pose_ply(const std::string& bytes) {
  Ply p;
  const size_t end = bytes.find("end_header\n");
  REQUIRE(end != std::string::npos);
  const std::string header = bytes.substr(0, end);
  size_t vertices = 0, faces = 0;
  REQUIRE(std::sscanf(header.c_str() + header.find("element vertex"), "element vertex %zu", &vertices) == 1);
  REQUIRE(std::sscanf(header.c_str() + header.find("element face"), "element face %zu", &faces) == 1);
  const bool uv = header.find("property float u") != std::string::npos;
  const char* at = bytes.data() + end + 11;
  for (size_t v = 0; v < vertices; ++v) {
    float f[8];
    std::memcpy(f, at, uv ? 32 : 24);
    at += uv ? 32 : 24;
    p.positions.insert(p.positions.end(), f, f + 3);
    p.normals.insert(p.normals.end(), f + 3, f + 6);
    if (uv) p.uvs.insert(p.uvs.end(), f + 6, f + 8);
  }
  for (size_t k = 0; k < faces; ++k) {
    REQUIRE(*at == 3);
    uint32_t i[3];
    std::memcpy(i, at + 1, 12);
    at += 13;
    p.indices.insert(p.indices.end(), i, i + 3);
  }
  return p;
}

std::vector<uint32_t> indices_u32(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(size_t(index));
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  const tinygltf::BufferView& v = m.bufferViews.at(size_t(a.bufferView));
  std::vector<uint32_t> out(a.count);
  std::memcpy(out.data(), m.buffers.at(size_t(v.buffer)).data.data() + v.byteOffset + a.byteOffset,
              4 * a.count);
  return out;
}

// `pose` written as NAME.ply and as lrc-pose's own NAME.glb and NAME.gltf (no --source):
// both glTFs hold the PLY's positions, normals, UV set 0 and faces bit for bit, TANGENT
// exactly when `tangents`, pass the Khronos validator, and carry the same buffer.
void check_own_gltf(const TempDir& dir, const std::string& pose, const std::string& name, bool tangents,
                    size_t uv_sets) {
  const ToolRun ply = lrc::test::run_tool(kPose, dir, pose + " -o " + quote(dir / (name + ".ply")));
  REQUIRE_MESSAGE(ply.code == 0, ply.err);
  const Ply truth = read_pose_ply(lrc::test::read_file(dir / (name + ".ply")));
  std::vector<unsigned char> buffers[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = dir / (name + (k ? ".gltf" : ".glb"));
    CAPTURE(out);
    const ToolRun run = lrc::test::run_tool(kPose, dir, pose + " -o " + quote(out));
    REQUIRE_MESSAGE(run.code == 0, run.err);
    const tinygltf::Model m = load_model(out);
    REQUIRE(m.meshes.size() == 1);
    REQUIRE(m.meshes[0].primitives.size() == 1);
    const tinygltf::Primitive& p = m.meshes[0].primitives[0];
    CHECK(floats(m, p.attributes.at("POSITION")) == truth.positions);
    CHECK(floats(m, p.attributes.at("NORMAL")) == truth.normals);
    CHECK(indices_u32(m, p.indices) == truth.indices);
    size_t sets = 0;
    while (p.attributes.count("TEXCOORD_" + std::to_string(sets))) ++sets;
    CHECK(sets == uv_sets);
    if (uv_sets) CHECK(floats(m, p.attributes.at("TEXCOORD_0")) == truth.uvs);
    CHECK(p.attributes.count("TANGENT") == size_t(tangents));
    if (tangents) {
      const std::vector<float> t = floats(m, p.attributes.at("TANGENT"));
      REQUIRE(t.size() == truth.normals.size() / 3 * 4);
      double worst = 0;  // unit, orthogonal to the posed normal, w = +-1
      for (size_t v = 0; v < t.size() / 4; ++v) {
        const Eigen::Vector3d tv(t[4 * v], t[4 * v + 1], t[4 * v + 2]);
        const Eigen::Vector3d nv(truth.normals[3 * v], truth.normals[3 * v + 1], truth.normals[3 * v + 2]);
        worst = std::max({worst, std::abs(tv.norm() - 1), std::abs(tv.dot(nv))});
        CHECK(std::abs(t[4 * v + 3]) == 1.0f);
      }
      CHECK(worst <= 1e-3);
    }
    buffers[k] = m.buffers.at(0).data;
    const int errors = validator_errors(dir, out);
    if (errors >= 0) CHECK(errors == 0);
  }
  CHECK(buffers[0] == buffers[1]);
}

}  // namespace

TEST_CASE(
    "lrc-pose -o X.glb|.gltf without --source: a glTF of its own, as the PLY holds it, valid (bar with "
    "TANGENT and UVs, plain bar)") {
  TempDir dir;
  const lrc::offline::Mesh bar = bake_instanced_bar(dir);
  check_own_gltf(dir, quote(dir / "bar.lrc") + " --handle bend/tip --rotate 1,0,0,50", "textured", true, 1);
  // An OBJ bar (its tip at z = 1, no node transform): no UVs, no tangents.
  lrc::tools::write_obj_file(dir / "plain.obj", bar.positions, bar.faces);
  lrc::test::write_file(
      dir / "plain.json",
      R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
      "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}]}]})");
  const ToolRun plain = lrc::test::run_tool(
      kBake, dir,
      quote(dir / "plain.obj") + " --spec " + quote(dir / "plain.json") + " -o " + quote(dir / "plain.lrc"));
  REQUIRE_MESSAGE(plain.code == 0, plain.err);
  check_own_gltf(dir, quote(dir / "plain.lrc") + " --handle bend/tip --rotate 1,0,0,50", "plain", false, 0);
}

TEST_CASE("lrc-pose -o X.glb without --source: CesiumMan posed by a joint, a glTF of its own, valid") {
  const std::string path = lrc::test::shared_mesh("cesium-man.glb");
  if (path.empty()) return;
  TempDir dir;
  const ToolRun bake =
      lrc::test::run_tool(kBake, dir, quote(path) + " --rig skin --quiet -o " + quote(dir / "man.lrc"));
  REQUIRE_MESSAGE(bake.code == 0, bake.err);
  const ImportedMesh source = lrc::offline::import_mesh_file(path);
  check_own_gltf(dir, quote(dir / "man.lrc") + " --joint Skeleton_arm_joint_L__3_ --rotate 0,0,1,40", "man",
                 !source.attributes.tangents.empty(), source.attributes.uv_sets.size());
}

namespace {

// A skinned bar (make_bar, 2 long on +z) as a glTF: joints "root" (at the bar's
// base) and its child "knee" (translation (0, 0, 1)), under a non-joint node
// "armature" (translation (0, 0.5, 0), 30 degrees about x). Bind pose = the bar as
// stored; smooth weights (the knee's a smoothstep over z in [0.7, 1.3]). Written by tinygltf.
std::string skinned_bar_glb() {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(8, 25, 0.1, 2.0);
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.emplace_back();
  const auto add = [&](const void* data, size_t bytes, int component, int type, size_t count) {
    std::vector<unsigned char>& buffer = m.buffers[0].data;
    while (buffer.size() % 4) buffer.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    buffer.insert(buffer.end(), static_cast<const unsigned char*>(data),
                  static_cast<const unsigned char*>(data) + bytes);
    m.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = int(m.bufferViews.size()) - 1;
    a.componentType = component;
    a.type = type;
    a.count = count;
    m.accessors.push_back(a);
    return int(m.accessors.size()) - 1;
  };
  const size_t n = bar.positions.size();
  std::vector<float> positions, weights;
  std::vector<uint8_t> joints;
  for (const Eigen::Vector3d& x : bar.positions) {
    for (int c = 0; c < 3; ++c) positions.push_back(float(x[c]));
    const double u = std::clamp((x.z() - 0.7) / 0.6, 0.0, 1.0), knee = u * u * (3 - 2 * u);
    if (knee == 1) {  // the knee alone (a zero weight on a used joint is a validator warning)
      weights.insert(weights.end(), {1, 0, 0, 0});
      joints.insert(joints.end(), {1, 0, 0, 0});
    } else {
      weights.insert(weights.end(), {float(1 - knee), float(knee), 0, 0});
      joints.insert(joints.end(), {0, uint8_t(knee > 0), 0, 0});
    }
  }
  std::vector<uint32_t> indices;
  for (const auto& f : bar.faces) indices.insert(indices.end(), f.begin(), f.end());
  tinygltf::Primitive p;
  p.attributes["POSITION"] =
      add(positions.data(), 4 * positions.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  m.accessors.back().minValues = {-0.1, -0.1, 0}, m.accessors.back().maxValues = {0.1, 0.1, 2};
  p.attributes["JOINTS_0"] =
      add(joints.data(), joints.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, n);
  p.attributes["WEIGHTS_0"] =
      add(weights.data(), 4 * weights.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);
  p.indices = add(indices.data(), 4 * indices.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                  TINYGLTF_TYPE_SCALAR, indices.size());
  p.mode = TINYGLTF_MODE_TRIANGLES;
  m.meshes.emplace_back();
  m.meshes[0].name = "bar";
  m.meshes[0].primitives.push_back(p);
  // Inverse binds: the inverse of each joint's bind world (armature * root [* knee]).
  const Eigen::Affine3d armature =
      Eigen::Translation3d(0, 0.5, 0) * Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX());
  const Eigen::Matrix4d binds[2] = {armature.matrix().inverse(),
                                    (armature * Eigen::Translation3d(0, 0, 1)).matrix().inverse()};
  std::vector<float> ibm;
  for (const Eigen::Matrix4d& b : binds)
    for (int i = 0; i < 16; ++i) ibm.push_back(float(b(i % 4, i / 4)));
  m.nodes.resize(4);
  m.nodes[0].name = "armature";
  m.nodes[0].translation = {0, 0.5, 0};
  m.nodes[0].rotation = {std::sin(M_PI / 12), 0, 0, std::cos(M_PI / 12)};
  m.nodes[0].children = {1};
  m.nodes[1].name = "root";
  m.nodes[1].children = {2};
  m.nodes[2].name = "knee";
  m.nodes[2].translation = {0, 0, 1};
  m.nodes[3].name = "bar";
  m.nodes[3].mesh = 0;
  m.nodes[3].skin = 0;
  tinygltf::Skin skin;
  skin.joints = {1, 2};
  skin.inverseBindMatrices =
      add(ibm.data(), 4 * ibm.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 2);
  m.skins.push_back(skin);
  m.scenes.emplace_back();
  m.scenes[0].nodes = {0, 3};
  m.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  REQUIRE(writer.WriteGltfSceneToStream(&m, out, false, true));
  return out.str();
}

// The copy's skinned positions: its bind positions skinned with the project's LBS
// reference at the joints' transforms as written (the file's node pose).
std::vector<Eigen::Vector3d> skinned_at_written_pose(const ImportedMesh& copy) {
  const lrc::offline::Skeleton& skeleton = copy.rig.skeleton;
  return lrc::offline::linear_blend_skinning(
      copy.rig.bind_positions, copy.rig.weights,
      lrc::offline::skinning_matrices(skeleton, skeleton.rest_world()));
}

// `flags` pose ASSET; SOURCE copied with --skin rest, pose and none, each read back
// against lrc-pose's own output of the same pose (within 1e-5 of the bbox): rest and
// pose skinned at their written node pose, none (no skin left) as stored. The rest
// copy skinned at the pose copy's joint transforms is the pose applied twice.
void check_skin_copies(const TempDir& dir, const std::string& asset, const std::string& source_path,
                       const std::string& flags) {
  const std::string pose = quote(asset) + " " + flags;
  REQUIRE(lrc::test::run_tool(kPose, dir, pose + " -o " + quote(dir / "truth.obj")).code == 0);
  const Obj truth = read_obj(lrc::test::read_file(dir / "truth.obj"));
  const ImportedMesh source = lrc::offline::import_mesh_file(source_path);
  const double diagonal = lrc::offline::bounding_box_diagonal(source.mesh.positions);
  const tinygltf::Model src = load_model(source_path);
  std::map<std::string, ImportedMesh> back;
  for (const std::string mode : {"default", "rest", "pose", "none"}) {
    CAPTURE(mode);
    const std::string out = dir / ("copy-" + mode + ".glb");
    const ToolRun run =
        lrc::test::run_tool(kPoseGltf, dir,
                            pose + " --source " + quote(source_path) +
                                (mode == "default" ? "" : " --skin " + mode) + " -o " + quote(out));
    REQUIRE_MESSAGE(run.code == 0, run.err);
    back[mode] = lrc::offline::import_mesh_file(out);
    const ImportedMesh& copy = back[mode];
    REQUIRE(copy.render.render_to_vertex == source.render.render_to_vertex);
    CHECK(copy.render.faces == source.render.faces);
    const tinygltf::Model model = load_model(out);
    int mesh_node = -1;  // the source's first skinned node
    for (size_t k = src.nodes.size(); k-- > 0;)
      if (src.nodes[k].skin >= 0) mesh_node = int(k);
    REQUIRE(mesh_node >= 0);
    double error = 0;
    if (mode == "none") {
      CHECK(copy.rig.empty());
      CHECK(model.nodes[size_t(mesh_node)].skin == -1);
      for (const tinygltf::Primitive& p :
           model.meshes[size_t(model.nodes[size_t(mesh_node)].mesh)].primitives) {
        CHECK(p.attributes.count("JOINTS_0") == 0);
        CHECK(p.attributes.count("WEIGHTS_0") == 0);
      }
      CHECK(model.skins.size() == src.skins.size());  // kept, unused
      CHECK(model.animations.size() == src.animations.size());
      error = max_distance(copy.mesh.positions, truth.v);
    } else {
      REQUIRE_FALSE(copy.rig.empty());
      CHECK(model.nodes[size_t(mesh_node)].skin == src.nodes[size_t(mesh_node)].skin);
      error = std::max(max_distance(skinned_at_written_pose(copy), truth.v),
                       max_distance(copy.mesh.positions, truth.v));
    }
    MESSAGE(source_path << " " << flags << " --skin " << mode << ": read back within " << error / diagonal
                        << " of lrc-pose's pose (of the bbox)");
    CHECK(error <= 1e-5 * diagonal);
    const int errors = validator_errors(dir, out);
    if (errors >= 0) CHECK(errors == 0);
  }
  CHECK(lrc::test::read_file(dir / "copy-default.glb") == lrc::test::read_file(dir / "copy-rest.glb"));
  // Rest keeps the file's joint transforms; pose writes the posed ones, which skin the
  // rest copy's bind positions a second time (what a viewer playing the clip shows).
  const ImportedMesh &rest = back["rest"], &posed = back["pose"];
  CHECK(max_distance(rest.rig.bind_positions, posed.rig.bind_positions) > 1e-3 * diagonal);
  const std::vector<Eigen::Vector3d> twice = lrc::offline::linear_blend_skinning(
      rest.rig.bind_positions, rest.rig.weights,
      lrc::offline::skinning_matrices(rest.rig.skeleton, posed.rig.skeleton.rest_world()));
  const double double_skinned = max_distance(twice, truth.v);
  MESSAGE(source_path << " " << flags << ": the rest copy skinned at the pose is "
                      << double_skinned / diagonal << " of the bbox off");
  CHECK(double_skinned > 1e-3 * diagonal);
}

}  // namespace

TEST_CASE(
    "lrc-pose-gltf --skin rest|pose|none: a procedural skinned bar, read back and skinned as lrc posed it") {
  TempDir dir;
  lrc::test::write_file(dir / "bar.glb", skinned_bar_glb());
  const ToolRun bake =
      lrc::test::run_tool(kBake, dir, quote(dir / "bar.glb") + " --rig skin -o " + quote(dir / "bar.lrc"));
  REQUIRE_MESSAGE(bake.code == 0, bake.err);
  check_skin_copies(dir, dir / "bar.lrc", dir / "bar.glb", "--joint knee --rotate 1,0,0,60");
  const ToolRun bad = lrc::test::run_tool(kPoseGltf, dir,
                                          quote(dir / "bar.lrc") + " --source " + quote(dir / "bar.glb") +
                                              " --skin bent -o " + quote(dir / "x.glb"));
  CHECK(bad.code == 2);
  CHECK(contains(bad.err, "--skin takes rest, pose or none, not 'bent'"));
}

TEST_CASE(
    "lrc-pose-gltf --skin rest|pose|none: CesiumMan and the fox, read back and skinned as lrc posed them") {
  for (const auto& [file, flags] :
       {std::pair<std::string, std::string>{"cesium-man.glb",
                                            "--joint Skeleton_arm_joint_L__3_ --rotate 0,0,1,40"},
        {"fox.glb", "--animation Walk --time 0.3"}}) {
    CAPTURE(file);
    const std::string path = lrc::test::shared_mesh(file);
    if (path.empty()) continue;
    TempDir dir;
    const ToolRun bake =
        lrc::test::run_tool(kBake, dir, quote(path) + " --rig skin --quiet -o " + quote(dir / "c.lrc"));
    REQUIRE_MESSAGE(bake.code == 0, bake.err);
    check_skin_copies(dir, dir / "c.lrc", path, flags);
  }
}
