// The real meshes of ../shared/meshes: each imports and validates with the counts
// of its README (V, F, boundary loops, components; glTF welded counts).
#include "lrc/offline/import.hpp"
#include "lrc/offline/validate.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>

namespace {

struct Expected {
  const char* file;
  size_t vertices;  // Mesh vertices (welded, for glTF)
  size_t faces;
  size_t boundary_loops;
  size_t components;
  bool manifold;
};

// From /work/shared/meshes/README.md.
const Expected shared_meshes[] = {
    {"bunny.off", 3485, 6966, 0, 1, true},
    {"bunny-scan-35k.ply", 35947, 69451, 5, 1, true},
    {"armadillo-43k.obj", 43243, 86482, 0, 1, true},
    {"armadillo-14k.obj", 14587, 29170, 0, 1, true},
    {"cactus.off", 5261, 10518, 0, 1, true},
    {"cactus-bent.off", 5261, 10518, 0, 1, true},
    {"cactus-pose-02.ply", 5261, 10518, 0, 1, true},
    {"cactus-pose-16.ply", 5261, 10518, 0, 1, true},
    {"octopus-low.off", 451, 898, 0, 1, true},
    {"camel-reference.obj", 21887, 43814, 2, 1, false},
    {"camel-pose-01.obj", 21887, 43814, 2, 1, false},
    {"cat-reference.obj", 7207, 14410, 0, 1, true},
    {"cat-pose-01.obj", 7207, 14410, 0, 1, true},
    {"finger-0.ply", 2046, 4088, 0, 1, true},
    {"finger-1.ply", 2046, 4088, 0, 1, true},
    {"spot.obj", 2930, 5856, 0, 1, true},
    {"fox.glb", 290, 576, 0, 1, true},
    {"cesium-man.glb", 2338, 4672, 0, 1, true},
};

size_t count_starting(const std::vector<std::string>& messages, const std::string& prefix) {
  return static_cast<size_t>(std::count_if(messages.begin(), messages.end(),
                                           [&](const std::string& m) { return m.rfind(prefix, 0) == 0; }));
}

}  // namespace

TEST_CASE("shared meshes import and validate with the README's counts") {
  for (const Expected& expected : shared_meshes) {
    const std::string path = lrc::test::shared_mesh(expected.file);
    if (path.empty()) continue;
    const std::string name = expected.file;
    CAPTURE(name);
    const lrc::offline::ImportedMesh imported = lrc::offline::import_mesh_file(path);
    const lrc::offline::MeshReport report = lrc::offline::validate_mesh(imported.mesh);
    MESSAGE(name << ": V " << report.vertices << " (" << report.referenced_vertices << " used), render V "
                 << imported.render.render_to_vertex.size() << ", F " << report.faces << ", E "
                 << report.edges << ", boundary " << report.boundary_edges << " edges / "
                 << report.boundary_loops << " loops, components " << report.components << ", manifold "
                 << report.manifold << ", " << report.problems.size() << " problem lines, "
                 << report.warnings.size() << " warnings");
    CHECK(report.vertices == expected.vertices);
    CHECK(report.faces == expected.faces);
    CHECK(report.boundary_loops == expected.boundary_loops);
    CHECK(report.components == expected.components);
    CHECK(report.manifold == expected.manifold);
    CHECK(imported.render.faces.size() == imported.mesh.faces.size());
    if (expected.manifold) CHECK(report.ok());
  }
}

TEST_CASE("shared meshes import: glTF raw render vertices and welding") {
  const std::string fox = lrc::test::shared_mesh("fox.glb");
  if (!fox.empty()) {
    const auto imported = lrc::offline::import_mesh_file(fox);
    CHECK(imported.render.render_to_vertex.size() == 1728);
    CHECK(imported.mesh.positions.size() == 290);
    CHECK(imported.mesh.faces.size() == 576);
  }
  const std::string cesium = lrc::test::shared_mesh("cesium-man.glb");
  if (!cesium.empty()) {
    const auto imported = lrc::offline::import_mesh_file(cesium);
    CHECK(imported.render.render_to_vertex.size() == 3273);
    CHECK(imported.mesh.positions.size() == 2338);
    CHECK(imported.mesh.faces.size() == 4672);
  }
}

TEST_CASE("shared meshes import: spot.obj (f v/vt) has seams, so render vertices outnumber vertices") {
  const std::string path = lrc::test::shared_mesh("spot.obj");
  if (path.empty()) return;
  const auto imported = lrc::offline::import_mesh_file(path);
  MESSAGE("spot.obj: " << imported.mesh.positions.size() << " vertices, "
                       << imported.render.render_to_vertex.size() << " render vertices");
  CHECK(imported.render.render_to_vertex.size() > imported.mesh.positions.size());
  for (size_t f = 0; f < imported.mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      REQUIRE(imported.render.render_to_vertex[imported.render.faces[f][k]] == imported.mesh.faces[f][k]);
}

TEST_CASE("shared meshes import: camel-reference.obj is reported non-manifold, edge by vertex pair") {
  const std::string path = lrc::test::shared_mesh("camel-reference.obj");
  if (path.empty()) return;
  const auto report = lrc::offline::validate_mesh(lrc::offline::import_mesh_file(path).mesh);
  for (const std::string& problem : report.problems) MESSAGE(problem);
  CHECK(!report.ok());
  CHECK(!report.manifold);
  CHECK(report.boundary_edges == 5);
  CHECK(report.boundary_loops == 2);
  CHECK(count_starting(report.problems, "edge ") == 20);  // 26 listed as 20 + "... and 6 more"
  CHECK(std::find(report.problems.begin(), report.problems.end(), "... and 6 more non-manifold edges") !=
        report.problems.end());
  CHECK(count_starting(report.problems, "vertex ") == 3);
  // README: 51 edges with inconsistent orientation, counted per direction (25 of
  // the 4-face edges are used twice in each direction, one edge twice in one).
  CHECK(count_starting(report.problems, "faces ") == 20);
  CHECK(std::find(report.problems.begin(), report.problems.end(),
                  "... and 31 more inconsistently oriented edges") != report.problems.end());
  CHECK(std::find(report.problems.begin(), report.problems.end(),
                  "edge 6393-6416 is shared by 4 faces: 12579, 12580, 12584, 12585") !=
        report.problems.end());
}

TEST_CASE("shared meshes import: bunny-scan-35k.ply warns about its 1,113 unreferenced vertices") {
  const std::string path = lrc::test::shared_mesh("bunny-scan-35k.ply");
  if (path.empty()) return;
  const auto report = lrc::offline::validate_mesh(lrc::offline::import_mesh_file(path).mesh);
  CHECK(report.referenced_vertices == 34834);
  CHECK(report.boundary_edges == 223);
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0].rfind("1113 vertices are not used by any face", 0) == 0);
}
