// Hostile glTF inputs: JSON nested deeper than
// tinygltf's recursive conversion survives, skeletons and instance counts whose
// import or inspection was quadratic, and joints the asset would refuse, named at
// import. Files are written with an external buffer into a scratch folder.
#include "test_import_helpers.hpp"

#include "lrc/offline/inspect.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/topology.hpp"
#include "support/cli_run.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

using lrc::test::contains;
using lrc::test::TempDir;
using nlohmann::json;

namespace {

// A tetrahedron: positions (48 bytes), uint16 indices (24), JOINTS_0 as 4 x u8
// (16, all joint 0) and WEIGHTS_0 as 4 x float (64, all 1 on the first).
std::string tetra_bin() {
  const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint16_t i[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
  std::string bin(reinterpret_cast<const char*>(p), sizeof p);
  bin.append(reinterpret_cast<const char*>(i), sizeof i);
  bin.append(16, '\0');
  for (int v = 0; v < 4; ++v) {
    const float w[4] = {1, 0, 0, 0};
    bin.append(reinterpret_cast<const char*>(w), sizeof w);
  }
  return bin;
}

// The tetrahedron's document: buffer "t.bin", mesh 0 (skinned: with JOINTS_0 and
// WEIGHTS_0), no nodes.
json tetra_doc(bool skinned) {
  json doc = {{"asset", {{"version", "2.0"}}},
              {"buffers", {{{"byteLength", 152}, {"uri", "t.bin"}}}},
              {"bufferViews",
               {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 24}},
                {{"buffer", 0}, {"byteOffset", 72}, {"byteLength", 16}},
                {{"buffer", 0}, {"byteOffset", 88}, {"byteLength", 64}}}},
              {"accessors",
               {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                {{"bufferView", 1}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}},
                {{"bufferView", 2}, {"componentType", 5121}, {"count", 4}, {"type", "VEC4"}},
                {{"bufferView", 3}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}}}},
              {"nodes", json::array()}};
  json attributes = {{"POSITION", 0}};
  if (skinned) attributes["JOINTS_0"] = 2, attributes["WEIGHTS_0"] = 3;
  doc["meshes"] = {{{"primitives", {{{"attributes", attributes}, {"indices", 1}}}}}};
  return doc;
}

// Writes `text` as NAME.gltf beside t.bin in `dir`; returns its path.
std::string write_gltf(const TempDir& dir, const std::string& name, const std::string& text) {
  lrc::test::write_file(dir / "t.bin", tetra_bin());
  lrc::test::write_file(dir / name, text);
  return dir / name;
}

std::string import_error_of(const std::string& path) {
  try {
    lrc::offline::import_mesh_file(path);
  } catch (const lrc::offline::Error& e) {
    return e.what();
  }
  return "<no error>";
}

// `extras` nested `depth` deep: [[[...]]] (arrays) or {"a":{"a":...}} (objects).
std::string nested(size_t depth, bool objects) {
  std::string s;
  for (size_t k = 0; k < depth; ++k) s += objects ? "{\"a\":" : "[";
  s += "1";
  for (size_t k = 0; k < depth; ++k) s += objects ? "}" : "]";
  return s;
}

// A .gltf whose mesh carries `extras` nested `depth` deep (the attack: 40 KB, 20,000 deep).
std::string deep_extras(size_t depth, bool objects) {
  std::string text = tetra_doc(false).dump();
  text.insert(text.size() - 1, ",\"extras\":" + nested(depth, objects));
  return text;
}

// The same document as a .glb (the buffer as the BIN chunk).
std::string glb_of(json doc) {
  doc["buffers"] = {{{"byteLength", 152}}};
  std::string text = doc.dump();
  text.insert(text.size() - 1, ",\"extras\":" + nested(20000, false));
  while (text.size() % 4) text.push_back(' ');
  const std::string bin = tetra_bin();
  std::string out = "glTF";
  const auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  u32(uint32_t(text.size()));
  u32(0x4E4F534A);
  out += text;
  u32(uint32_t(bin.size()));
  u32(0x004E4942);
  return out + bin;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// `joints` skin joints, siblings under a chain of `chain` plain nodes; node `chain
// + joints` instances the skinned tetrahedron. Every joint walked the whole chain.
std::string joints_under_chain(size_t chain, size_t joints) {
  json doc = tetra_doc(true);
  json& nodes = doc["nodes"];
  for (size_t k = 0; k < chain; ++k)
    nodes.push_back(k + 1 < chain ? json{{"children", {k + 1}}} : json::object());
  json skin_joints = json::array();
  for (size_t k = 0; k < joints; ++k) {
    nodes[chain - 1]["children"].push_back(chain + k);
    nodes.push_back({{"name", "j" + std::to_string(k)}});
    skin_joints.push_back(chain + k);
  }
  nodes.push_back({{"mesh", 0}, {"skin", 0}});
  doc["skins"] = {{{"joints", skin_joints}}};
  doc["scenes"] = {{{"nodes", {0, chain + joints}}}};
  return doc.dump();
}

// `count` scene nodes instancing the one tetrahedron, each moved 2 apart along x.
std::string instanced_tetra(size_t count) {
  json doc = tetra_doc(false);
  json roots = json::array();
  for (size_t k = 0; k < count; ++k) {
    doc["nodes"].push_back({{"mesh", 0}, {"translation", {2.0 * double(k), 0, 0}}});
    roots.push_back(k);
  }
  doc["scenes"] = {{{"nodes", roots}}};
  return doc.dump();
}

}  // namespace

TEST_CASE("glTF hardening: JSON nested 20,000 deep is refused before tinygltf parses it (.gltf and .glb)") {
  TempDir dir;
  for (const bool objects : {false, true}) {
    const std::string path = write_gltf(dir, "deep.gltf", deep_extras(20000, objects));
    const std::string error = import_error_of(path);
    CHECK_MESSAGE(
        contains(error, "deep.gltf: cannot read glTF: JSON nested deeper than 256 levels (at byte "), error);
    // 256 levels is a valid document, and its extras do not change the mesh.
    const lrc::offline::ImportedMesh ok =
        lrc::offline::import_mesh_file(write_gltf(dir, "ok.gltf", deep_extras(255, objects)));
    CHECK(ok.mesh.faces.size() == 4);
  }
  // Brackets inside strings do not count.
  std::string text = tetra_doc(false).dump();
  text.insert(text.size() - 1, ",\"extras\":\"" + std::string(20000, '[') + "\"");
  CHECK(lrc::offline::import_mesh_file(write_gltf(dir, "strings.gltf", text)).mesh.faces.size() == 4);
  // The GLB's JSON chunk, from memory: the offset names the byte in the file.
  const std::string glb = glb_of(tetra_doc(false));
  const std::string error = lrc::test::import_error(glb, lrc::offline::MeshFormat::glb, "deep.glb");
  CHECK_MESSAGE(contains(error, "deep.glb: cannot read glTF: JSON nested deeper than 256 levels (at byte "),
                error);
  const size_t at = std::stoul(error.substr(error.find("(at byte ") + 9));
  CHECK(glb[at] == '[');
  // lrc-bake --inspect exits 1 with the message (it died with SIGSEGV).
  write_gltf(dir, "deep.gltf", deep_extras(20000, false));
  const lrc::test::ToolRun run = lrc::test::run_tool(std::string(LRC_BINARY_DIR) + "/offline/lrc-bake", dir,
                                                     "--inspect " + lrc::test::quote(dir / "deep.gltf"));
  CHECK(run.code == 1);
  CHECK_MESSAGE(contains(run.err, "JSON nested deeper than 256 levels"), run.err);
}

TEST_CASE("glTF hardening: a skin of many joints under a long node chain imports in linear time") {
  TempDir dir;
  // The attack's size: an ancestor walk per joint (n^2) takes 17.5 s here, the
  // import about 0.4 s in a release build; the bound leaves room for sanitizers
  // and a loaded machine.
  const size_t n = 60000;
  const std::string path = write_gltf(dir, "chain.gltf", joints_under_chain(n, n));
  const auto start = std::chrono::steady_clock::now();
  const lrc::offline::ImportedMesh m = lrc::offline::import_mesh_file(path);
  const double t = seconds_since(start);
  MESSAGE("60,000 joints under a 60,000-node chain: imported in " << t << " s");
  CHECK(m.rig.skeleton.joints.size() == n);  // the chain sits above the roots, not in the skeleton
  CHECK(m.rig.skeleton.joints[n - 1].name == "j" + std::to_string(n - 1));
  CHECK(t < 8.0);
}

TEST_CASE("glTF hardening: inspecting many components solves once, not once per component") {
  const auto disjoint = [](size_t count) {
    lrc::offline::Mesh m;
    for (size_t k = 0; k < count; ++k) {
      const uint32_t b = uint32_t(4 * k);
      const double x = 2.0 * double(k);
      m.positions.insert(m.positions.end(), {{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}, {x, 0, 1}});
      m.faces.insert(m.faces.end(),
                     {{b, b + 2, b + 1}, {b, b + 1, b + 3}, {b + 1, b + 2, b + 3}, {b + 2, b, b + 3}});
    }
    return m;
  };
  // The attack's sizes: 20,000 disjoint tetrahedra run past 60 s with a whole-mesh
  // solve per component, one tetrahedron instanced by 20,000 nodes past 100 s; with
  // one solve for all components about 0.5 s and 2 s in a release build.
  {
    const lrc::offline::Mesh m = disjoint(20000);
    const auto start = std::chrono::steady_clock::now();
    const lrc::offline::Inspection in = lrc::offline::inspect_mesh(m);
    const double t = seconds_since(start);
    MESSAGE("inspect 20,000 disjoint tetrahedra: " << t << " s");
    CHECK(in.report.components == 20000);
    CHECK(in.bakeable());
    CHECK(in.reconstruction_error >= 0);
    CHECK(in.reconstruction_error < 1e-12);  // exact reconstruction, every component
    CHECK(t < 20.0);
  }
  // A reconstruction that moves one component is seen: the anchors' components are
  // solved, not copied (a wrong anchor set would leave the error at 0 or throw).
  const lrc::offline::Mesh m = disjoint(3);
  const lrc::offline::Encoding enc = lrc::offline::encode(m, lrc::offline::build_topology(m));
  const std::vector<Eigen::Vector3d> x = lrc::offline::reconstruct_from_anchors(m, enc, {0, 4, 8});
  for (size_t v = 0; v < x.size(); ++v) CHECK((x[v] - m.positions[v]).norm() < 1e-12);
  CHECK_THROWS_AS(lrc::offline::reconstruct_from_anchors(m, enc, {0, 1}), lrc::offline::Error);

  // One tetrahedron instanced by many glTF nodes: as many components, same bound.
  TempDir dir;
  const std::string path = write_gltf(dir, "many.gltf", instanced_tetra(20000));
  const auto start = std::chrono::steady_clock::now();
  const lrc::offline::Inspection in = lrc::offline::inspect_mesh(lrc::offline::import_mesh_file(path));
  const double t = seconds_since(start);
  MESSAGE("import and inspect a tetrahedron instanced by 20,000 nodes: " << t << " s");
  CHECK(in.report.components == 20000);
  CHECK(in.reconstruction_error < 1e-12);
  CHECK(t < 30.0);
}

TEST_CASE("glTF hardening: a joint scale of 0 and a singular inverse bind are named at import") {
  TempDir dir;
  json doc = tetra_doc(true);
  doc["nodes"] = {{{"name", "hip"}, {"children", {1}}},
                  {{"name", "knee"}, {"translation", {0, 1, 0}}},
                  {{"mesh", 0}, {"skin", 0}}};
  doc["skins"] = {{{"joints", {0, 1}}}};
  doc["scenes"] = {{{"nodes", {0, 2}}}};
  REQUIRE(lrc::offline::import_mesh_file(write_gltf(dir, "ok.gltf", doc.dump())).rig.skeleton.joints.size() ==
          2);
  for (const json& scale : {json{1, 0, 1}, json{1, 1, -2}, json{2e4, 1, 1}}) {
    doc["nodes"][1]["scale"] = scale;
    const std::string error = import_error_of(write_gltf(dir, "scale.gltf", doc.dump()));
    CHECK_MESSAGE(contains(error, "skin 0: joint 'knee' (node 1) has scale "), error);
    CHECK_MESSAGE(contains(error, "(a joint's scale must lie in (1e-6, 1e4])"), error);
  }
  doc["nodes"][1].erase("scale");
  // Inverse bind matrices in a second buffer file: identity, then a singular one.
  float ibm[32] = {};
  for (int k = 0; k < 4; ++k) ibm[5 * k] = 1, ibm[16 + 5 * k] = 1;
  ibm[16 + 10] = 0;  // joint 1's z column vanishes
  lrc::test::write_file(dir / "ibm.bin", std::string(reinterpret_cast<const char*>(ibm), sizeof ibm));
  doc["buffers"].push_back({{"byteLength", 128}, {"uri", "ibm.bin"}});
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 128}});
  doc["accessors"].push_back({{"bufferView", 4}, {"componentType", 5126}, {"count", 2}, {"type", "MAT4"}});
  doc["skins"][0]["inverseBindMatrices"] = 4;
  const std::string error = import_error_of(write_gltf(dir, "ibm.gltf", doc.dump()));
  CHECK_MESSAGE(
      contains(
          error,
          "skin 0 inverseBindMatrices: matrix 1 (joint 'knee', node 1) is singular, mirrored or beyond 1e7"),
      error);
  ibm[16 + 10] = -1;  // mirrored
  lrc::test::write_file(dir / "ibm.bin", std::string(reinterpret_cast<const char*>(ibm), sizeof ibm));
  CHECK(contains(import_error_of(dir / "ibm.gltf"), "matrix 1 (joint 'knee', node 1) is singular, mirrored"));
  ibm[16 + 10] = 1;
  lrc::test::write_file(dir / "ibm.bin", std::string(reinterpret_cast<const char*>(ibm), sizeof ibm));
  CHECK(import_error_of(dir / "ibm.gltf") == "<no error>");
}
