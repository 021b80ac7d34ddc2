// Render attributes from the files: OBJ vt/vn, glTF
// NORMAL (a primitive without it is flat-shaded), PLY u/v and nx/ny/nz; spot.obj
// through lrc-bake and lrc-pose at identity gives back its positions, UVs and
// seams; lrc-bake --normals keeps or drops the authored normals.
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"

#include "asset_impl.hpp"

#include "support/cli_run.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <set>
#include <string>

using lrc::test::quote;
using lrc::test::TempDir;

namespace {

lrc::offline::ImportedMesh import_text(const std::string& text, lrc::offline::MeshFormat format) {
  return lrc::offline::import_mesh_memory(text.data(), text.size(), format, "test");
}

}  // namespace

TEST_CASE(
    "render attributes: OBJ vt and vn: UVs per render vertex, a different vn is a hard edge, a UV seam stays "
    "smooth") {
  // Two triangles sharing the edge 1-2: vertex 1 has two UVs (a seam) with one
  // normal, vertex 2 has one UV with two normals (a hard edge).
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0.5\n"
      "vn 0 0 1\nvn 0 1 0\n"
      "f 1/1/1 2/2/1 3/3/1\nf 2/5/1 4/4/1 3/3/2\n";
  const lrc::offline::ImportedMesh m = import_text(obj, lrc::offline::MeshFormat::obj);
  REQUIRE(m.render.render_to_vertex.size() == 6);
  REQUIRE(m.attributes.uv_sets.size() == 1);
  const auto& uv = m.attributes.uv_sets[0];
  CHECK(uv[0] == Eigen::Vector2f(0, 0));
  CHECK(uv[1] == Eigen::Vector2f(1, 0));
  CHECK(uv[3] == Eigen::Vector2f(0.5f, 0.5f));  // render vertex 3: vertex 2 (index 1) on the second face
  const auto& g = m.attributes.normal_groups;
  REQUIRE(g.size() == 6);
  CHECK(g[1] == g[3]);  // vertex 2: a UV seam, the same normal: one group
  CHECK(g[2] != g[5]);  // vertex 3: two normals: a hard edge
  CHECK(m.attributes.tangents.empty());
}

TEST_CASE("render attributes: PLY u, v") {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\nproperty float s\nproperty float t\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0.25 0.5\n1 0 0 1 0\n0 1 0 "
      "0 1\n3 0 1 2\n";
  const lrc::offline::ImportedMesh m = import_text(ply, lrc::offline::MeshFormat::ply);
  REQUIRE(m.attributes.uv_sets.size() == 1);
  CHECK(m.attributes.uv_sets[0][0] == Eigen::Vector2f(0.25f, 0.5f));
  CHECK(m.attributes.uv_sets[0][2] == Eigen::Vector2f(0, 1));
}

TEST_CASE("render attributes: fox.glb has no NORMAL: every face corner is a normal group of its own") {
  const std::string fox = lrc::test::shared_mesh("fox.glb");
  if (fox.empty()) return;
  const lrc::offline::ImportedMesh m = lrc::offline::import_mesh_file(fox);
  REQUIRE(m.render.render_to_vertex.size() == 3 * m.render.faces.size());
  const std::set<uint32_t> groups(m.attributes.normal_groups.begin(), m.attributes.normal_groups.end());
  CHECK(groups.size() == m.render.render_to_vertex.size());
  CHECK(m.attributes.uv_sets.size() >= 1);
  for (size_t f = 0; f < m.render.faces.size(); ++f)
    for (int c = 0; c < 3; ++c) CHECK(m.render.render_to_vertex[m.render.faces[f][c]] == m.mesh.faces[f][c]);
}

TEST_CASE(
    "render attributes: spot.obj through lrc-bake and lrc-pose at identity gives back positions, UVs and "
    "seams") {
  const std::string spot = lrc::test::shared_mesh("spot.obj");
  if (spot.empty()) return;
  TempDir dir;
  lrc::test::write_file(
      dir / "spec.json",
      R"({"rois": [{"name": "head", "region": {"sphere": {"center": [0.313132, -0.399051, 0.881192], "radius": 0.3}},
      "handles": [{"name": "top", "select": {"sphere": {"center": [0.313132, -0.399051, 0.881192], "radius": 0.08}}}]}]})");
  const lrc::test::ToolRun bake = lrc::test::run_tool(
      LRC_BINARY_DIR "/offline/lrc-bake", dir,
      quote(spot) + " --spec " + quote(dir / "spec.json") + " -o " + quote(dir / "spot.lrc"));
  REQUIRE_MESSAGE(bake.code == 0, bake.err);
  const lrc::test::ToolRun pose = lrc::test::run_tool(
      LRC_BINARY_DIR "/runtime/lrc-pose", dir, quote(dir / "spot.lrc") + " -o " + quote(dir / "posed.obj"));
  REQUIRE_MESSAGE(pose.code == 0, pose.err);
  const lrc::offline::ImportedMesh a = lrc::offline::import_mesh_file(spot);
  const lrc::offline::ImportedMesh b = lrc::offline::import_mesh_file(dir / "posed.obj");
  REQUIRE(a.mesh.positions.size() == b.mesh.positions.size());
  double worst = 0;
  for (size_t v = 0; v < a.mesh.positions.size(); ++v)
    worst = std::max(worst, (a.mesh.positions[v] - b.mesh.positions[v]).norm());
  CHECK(worst < 1e-6);
  CHECK(a.mesh.faces == b.mesh.faces);
  CHECK(a.render.render_to_vertex == b.render.render_to_vertex);  // the seam structure
  CHECK(a.render.faces == b.render.faces);
  REQUIRE(b.attributes.uv_sets.size() == 1);
  CHECK(a.attributes.uv_sets[0] == b.attributes.uv_sets[0]);
  // .ply: one vertex per render vertex with normal and u, v.
  const lrc::test::ToolRun ply = lrc::test::run_tool(
      LRC_BINARY_DIR "/runtime/lrc-pose", dir, quote(dir / "spot.lrc") + " -o " + quote(dir / "posed.ply"));
  REQUIRE_MESSAGE(ply.code == 0, ply.err);
  const lrc::offline::ImportedMesh c = lrc::offline::import_mesh_file(dir / "posed.ply");
  REQUIRE(c.attributes.uv_sets.size() == 1);
  REQUIRE(c.mesh.positions.size() == a.render.render_to_vertex.size());
  CHECK(c.attributes.uv_sets[0] == a.attributes.uv_sets[0]);
}

TEST_CASE("render attributes: OBJ vn and PLY nx, ny, nz are the authored normals, as stored") {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vn 0 0 2\nvn 0 1 0\n"
      "f 1//1 2//1 3//1\nf 2//1 4//2 3//2\n";
  const lrc::offline::ImportedMesh m = import_text(obj, lrc::offline::MeshFormat::obj);
  const auto& n = m.attributes.normals;
  REQUIRE(n.size() == m.render.render_to_vertex.size());
  CHECK(n[0] == Eigen::Vector3f(0, 0, 2));  // the bake makes them unit
  CHECK(n.back() == Eigen::Vector3f(0, 1, 0));
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0 1\n1 0 0 0 0.6 0.8\n0 1 "
      "0 "
      "0 0 0\n3 0 1 2\n";
  const lrc::offline::ImportedMesh p = import_text(ply, lrc::offline::MeshFormat::ply);
  REQUIRE(p.attributes.normals.size() == 3);
  CHECK(p.attributes.normals[1] == Eigen::Vector3f(0, 0.6f, 0.8f));
  CHECK(p.attributes.normals[2] == Eigen::Vector3f(0, 0, 0));  // the bake keeps none for it
  // Two of the three normal properties: no normals.
  std::string half = ply;
  half.replace(half.find("property float nz\n"), 18, "");
  half.replace(half.find("0 0 0 0 0 1\n"), 12, "0 0 0 0 0\n");
  half.replace(half.find("1 0 0 0 0.6 0.8\n"), 16, "1 0 0 0 0.6\n");
  half.replace(half.find("0 1 0 0 0 0\n"), 12, "0 1 0 0 0\n");
  CHECK(import_text(half, lrc::offline::MeshFormat::ply).attributes.normals.empty());
}

TEST_CASE("render attributes: lrc-bake --normals authored keeps ANRM, recomputed drops it") {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(12, 12, 0.2, 2.0);
  std::string obj;
  for (const Eigen::Vector3d& x : bar.positions)
    obj += "v " + std::to_string(x.x()) + " " + std::to_string(x.y()) + " " + std::to_string(x.z()) +
           "\nvn 0 0 1\n";
  for (const lrc::offline::Face& f : bar.faces) {
    obj += "f";
    for (uint32_t v : f) obj += " " + std::to_string(v + 1) + "//" + std::to_string(v + 1);
    obj += "\n";
  }
  TempDir dir;
  lrc::test::write_file(dir / "bar.obj", obj);
  lrc::test::write_file(dir / "spec.json", R"({"rois": [{"name": "bar", "region": {"all": true},
      "handles": [{"name": "base", "select": {"sphere": {"center": [0, 0, 0], "radius": 0.3}}},
                  {"name": "tip", "select": {"sphere": {"center": [0, 0, 2], "radius": 0.3}}}]}]})");
  const auto bake = [&](const std::string& flags, const std::string& out) {
    return lrc::test::run_tool(
        LRC_BINARY_DIR "/offline/lrc-bake", dir,
        quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") + flags + " -o " + quote(dir / out));
  };
  const auto has_anrm = [&](const std::string& file) {
    lrc::Asset* a = nullptr;
    REQUIRE(lrc::load_asset_file((dir / file).c_str(), &a) == lrc::Status::ok);
    const bool has = a->authored_normals != nullptr;
    lrc::destroy_asset(a);
    return has;
  };
  const lrc::test::ToolRun authored = bake("", "a.lrc"), recomputed = bake(" --normals recomputed", "r.lrc");
  REQUIRE_MESSAGE(authored.code == 0, authored.err);
  REQUIRE_MESSAGE(recomputed.code == 0, recomputed.err);
  CHECK(has_anrm("a.lrc"));
  CHECK(!has_anrm("r.lrc"));
  const lrc::test::ToolRun bad = bake(" --normals some", "x.lrc");
  CHECK(bad.code == 2);
  CHECK(bad.err.find("--normals must be authored or recomputed") != std::string::npos);
}
