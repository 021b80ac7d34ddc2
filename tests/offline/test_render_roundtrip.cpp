// Render attributes from the files: OBJ vt/vn, glTF
// NORMAL (a primitive without it is flat-shaded), PLY u/v; and spot.obj through
// lrc-bake and lrc-pose at identity gives back its positions, UVs and seams.
#include "lrc/offline/import.hpp"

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
