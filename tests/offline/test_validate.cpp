// validate_mesh on tiny procedural meshes: closed solids, an open grid, and one
// mesh per problem kind, checking that the message names the element.
#include "lrc/offline/validate.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using lrc::offline::Face;
using lrc::offline::Mesh;
using lrc::offline::MeshReport;
using lrc::offline::validate_mesh;

namespace {

bool has(const std::vector<std::string>& messages, const std::string& message) {
  return std::find(messages.begin(), messages.end(), message) != messages.end();
}

Mesh tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

// Vertex x + 2y + 4z of the unit cube; quads CCW from outside, fan-split.
Mesh cube() {
  Mesh mesh;
  for (int i = 0; i < 8; ++i) mesh.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.push_back({q[0], q[1], q[2]});
    mesh.faces.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

// Vertices +x -x +y -y +z -z; one face per octant, wound outward.
Mesh octahedron() {
  Mesh mesh{{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, {}};
  for (uint32_t sx = 0; sx < 2; ++sx)
    for (uint32_t sy = 0; sy < 2; ++sy)
      for (uint32_t sz = 0; sz < 2; ++sz) {
        const uint32_t x = sx, y = 2 + sy, z = 4 + sz;
        if ((sx + sy + sz) % 2 == 0)
          mesh.faces.push_back({x, y, z});
        else
          mesh.faces.push_back({x, z, y});
      }
  return mesh;
}

// n x n quads in the z = 0 plane, two triangles each.
Mesh grid(uint32_t n) {
  Mesh mesh;
  for (uint32_t j = 0; j <= n; ++j)
    for (uint32_t i = 0; i <= n; ++i) mesh.positions.emplace_back(i, j, 0);
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      mesh.faces.push_back({a, b, c});
      mesh.faces.push_back({a, c, d});
    }
  return mesh;
}

double signed_volume(const Mesh& mesh) {
  double volume = 0;
  for (const Face& f : mesh.faces)
    volume += mesh.positions[f[0]].dot(mesh.positions[f[1]].cross(mesh.positions[f[2]])) / 6;
  return volume;
}

}  // namespace

TEST_CASE("validate: closed tetrahedron, cube and octahedron are manifold, 1 component, no boundary") {
  for (const Mesh& mesh : {tetrahedron(), cube(), octahedron()}) {
    CAPTURE(mesh.positions.size());
    REQUIRE(signed_volume(mesh) > 0);  // the fixtures themselves are CCW from outside
    const MeshReport report = validate_mesh(mesh);
    CHECK(report.ok());
    CHECK(report.problems.empty());
    CHECK(report.warnings.empty());
    CHECK(report.manifold);
    CHECK(report.boundary_edges == 0);
    CHECK(report.boundary_loops == 0);
    CHECK(report.components == 1);
    CHECK(report.vertices == mesh.positions.size());
    CHECK(report.referenced_vertices == mesh.positions.size());
    CHECK(report.faces == mesh.faces.size());
    CHECK(report.edges == 3 * mesh.faces.size() / 2);
    CHECK(report.vertices + report.faces - report.edges == 2);  // genus 0
  }
}

TEST_CASE("validate: an open grid has one boundary loop of 4n edges") {
  const MeshReport report = validate_mesh(grid(5));
  CHECK(report.ok());
  CHECK(report.manifold);
  CHECK(report.boundary_edges == 20);
  CHECK(report.boundary_loops == 1);
  CHECK(report.components == 1);
}

TEST_CASE("validate: components and boundary loops are counted separately per piece") {
  Mesh mesh = grid(2);
  const Mesh second = grid(3);
  const uint32_t offset = static_cast<uint32_t>(mesh.positions.size());
  for (const auto& p : second.positions) mesh.positions.push_back(p + Eigen::Vector3d(0, 0, 5));
  for (const Face& f : second.faces) mesh.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const Mesh tet = tetrahedron();
  const uint32_t tet_offset = static_cast<uint32_t>(mesh.positions.size());
  for (const auto& p : tet.positions) mesh.positions.push_back(p + Eigen::Vector3d(9, 0, 0));
  for (const Face& f : tet.faces)
    mesh.faces.push_back({f[0] + tet_offset, f[1] + tet_offset, f[2] + tet_offset});
  const MeshReport report = validate_mesh(mesh);
  CHECK(report.components == 3);
  CHECK(report.boundary_loops == 2);
  CHECK(report.boundary_edges == 8 + 12);
  CHECK(report.manifold);
}

TEST_CASE("validate: inconsistent orientation names both faces and the edge") {
  Mesh mesh = tetrahedron();
  mesh.faces[3] = {1, 3, 2};  // flipped
  const MeshReport report = validate_mesh(mesh);
  CHECK(!report.ok());
  CHECK(!report.manifold);
  CHECK(report.problems.size() == 3);  // one per edge of the flipped face
  CHECK(has(report.problems, "faces 0 and 3 have inconsistent orientation across edge 2-1"));
  CHECK(has(report.problems, "faces 1 and 3 have inconsistent orientation across edge 1-3"));
  CHECK(has(report.problems, "faces 2 and 3 have inconsistent orientation across edge 3-2"));
}

TEST_CASE("validate: an edge shared by 3 faces is non-manifold, named by vertex pair and faces") {
  const Mesh mesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                  {{0, 1, 2}, {1, 0, 3}, {1, 0, 4}}};
  const MeshReport report = validate_mesh(mesh);
  CHECK(!report.manifold);
  CHECK(has(report.problems, "edge 0-1 is shared by 3 faces: 0, 1, 2"));
  CHECK(has(report.problems, "faces 1 and 2 have inconsistent orientation across edge 1-0"));
  CHECK(report.edges == 7);
  CHECK(report.boundary_edges == 6);
}

TEST_CASE("validate: a bowtie vertex is non-manifold (2 separate fans)") {
  const Mesh mesh{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}};
  const MeshReport report = validate_mesh(mesh);
  CHECK(!report.manifold);
  CHECK(report.problems ==
        std::vector<std::string>{"vertex 0 is non-manifold: its faces form 2 separate fans"});
  CHECK(report.components == 1);  // connected through the shared vertex
}

TEST_CASE("validate: out-of-range and repeated indices, non-finite coordinates, zero-area faces") {
  Mesh mesh = tetrahedron();
  mesh.faces.push_back({0, 1, 9});
  mesh.faces.push_back({2, 5, 2});  // out of range wins: the face is skipped after that
  mesh.faces.push_back({0, 3, 3});
  MeshReport report = validate_mesh(mesh);
  CHECK(!report.manifold);
  CHECK(has(report.problems, "face 4 index 9 out of range (mesh has 4 vertices)"));
  CHECK(has(report.problems, "face 5 index 5 out of range (mesh has 4 vertices)"));
  CHECK(has(report.problems, "face 6 repeats vertex 3"));
  CHECK(report.problems.size() == 3);  // the bad faces take no part in the edge checks

  mesh = tetrahedron();
  mesh.positions[1].y() = std::nan("");
  mesh.positions[2].z() = INFINITY;
  report = validate_mesh(mesh);
  CHECK(has(report.problems, "vertex 1 has a non-finite coordinate"));
  CHECK(has(report.problems, "vertex 2 has a non-finite coordinate"));

  // Collinear and coincident corners have zero area; a small but real face does not.
  mesh = Mesh{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1e-6, 0}, {3, 3, 3}, {3, 3, 3}, {1, 1, 1}},
              {{0, 1, 2}, {1, 0, 3}, {4, 5, 6}}};
  report = validate_mesh(mesh);
  CHECK(has(report.problems, "face 0 (vertices 0 1 2) has zero area"));
  CHECK(has(report.problems, "face 2 (vertices 4 5 6) has zero area"));
  CHECK(report.problems.size() == 2);
}

TEST_CASE("validate: empty meshes and unreferenced vertices") {
  MeshReport report = validate_mesh(Mesh{});
  CHECK(!report.ok());
  CHECK(!report.manifold);
  CHECK(report.problems == std::vector<std::string>{"mesh is empty: it has no faces"});

  report = validate_mesh(Mesh{{{0, 0, 0}, {1, 0, 0}}, {}});
  CHECK(has(report.problems, "mesh is empty: it has no faces"));
  CHECK(report.referenced_vertices == 0);

  Mesh mesh = tetrahedron();
  for (int i = 0; i < 14; ++i) mesh.positions.emplace_back(5, 5, i);
  report = validate_mesh(mesh);
  CHECK(report.ok());
  CHECK(report.manifold);
  CHECK(report.vertices == 18);
  CHECK(report.referenced_vertices == 4);
  CHECK(report.components == 1);
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0] ==
        "14 vertices are not used by any face (4, 5, 6, 7, 8, 9, 10, 11, 12, 13, ...); they are kept out of "
        "the deformation");
}

TEST_CASE("validate: each problem list is capped at 20 entries plus a count of the rest") {
  Mesh mesh = tetrahedron();
  for (uint32_t i = 0; i < 25; ++i) mesh.faces.push_back({0, 1, 100 + i});
  const MeshReport report = validate_mesh(mesh);
  CHECK(report.problems.size() == 21);
  CHECK(report.problems.front() == "face 4 index 100 out of range (mesh has 4 vertices)");
  CHECK(report.problems.back() == "... and 5 more faces with out-of-range indices");
}
