// Topology repair (repair.hpp): one plan from a reference's connectivity, applied
// identically to every pose. Each procedural defect is rejected by validate_mesh()
// before and accepted after, with the expected counts; the real camel pair morphs.
#include "lrc/offline/import.hpp"
#include "lrc/offline/morph.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/repair.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace lrc::offline;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Outward-wound unit tetrahedron with vertex 0 at the origin.
Mesh tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

// `b`'s vertices appended to `a`, except that b's vertex k is a's vertex shared[k]
// where shared[k] is given (>= 0).
Mesh join(const Mesh& a, const Mesh& b, const std::vector<int>& shared) {
  Mesh out = a;
  std::vector<uint32_t> id(b.positions.size());
  for (size_t k = 0; k < b.positions.size(); ++k) {
    if (k < shared.size() && shared[k] >= 0) {
      id[k] = static_cast<uint32_t>(shared[k]);
    } else {
      id[k] = static_cast<uint32_t>(out.positions.size());
      out.positions.push_back(b.positions[k]);
    }
  }
  for (const Face& f : b.faces) out.faces.push_back({id[f[0]], id[f[1]], id[f[2]]});
  return out;
}

Mesh transformed(const Mesh& m, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Mesh out = m;
  for (auto& p : out.positions) p = r * p + t;
  return out;
}

double volume(const Mesh& m) {
  double v = 0;
  for (const Face& f : m.faces) v += m.positions[f[0]].dot(m.positions[f[1]].cross(m.positions[f[2]])) / 6;
  return v;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Plans, applies to the reference, and requires that validate_mesh() accepts it.
Mesh repaired(const Mesh& m, const MeshRepair& plan) {
  const Mesh out = apply_repair(plan, m);
  const MeshReport report = validate_mesh(out);
  INFO("actions:\n" << joined(plan.actions) << "problems:\n" << joined(report.problems));
  CHECK(report.ok());
  CHECK(plan.remaining.empty());
  CHECK(out.positions.size() == plan.source_vertex.size());
  for (size_t v = 0; v < plan.original_vertex_count; ++v) CHECK(plan.source_vertex[v] == v);
  return out;
}

std::string error_of(const MeshRepair& plan, const Mesh& pose) {
  try {
    apply_repair(plan, pose);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

// Moebius strip one quad wide: every vertex is on the boundary.
Mesh moebius(int segments) {
  Mesh m;
  for (int k = 0; k < segments; ++k) {
    const double theta = 2 * kPi * k / segments;
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0);
    const Eigen::Vector3d across =
        std::cos(theta / 2) * radial + std::sin(theta / 2) * Eigen::Vector3d::UnitZ();
    m.positions.push_back(2 * radial + 0.3 * across);  // top k: 2k
    m.positions.push_back(2 * radial - 0.3 * across);  // bottom k: 2k + 1
  }
  for (int k = 0; k < segments; ++k) {
    const uint32_t top = 2 * k, bottom = 2 * k + 1;
    // The last quad closes the strip with top and bottom swapped (the half twist).
    const uint32_t next_top = k + 1 < segments ? 2 * (k + 1) : 1,
                   next_bottom = k + 1 < segments ? 2 * (k + 1) + 1 : 0;
    m.faces.push_back({bottom, next_bottom, next_top});
    m.faces.push_back({bottom, next_top, top});
  }
  return m;
}

}  // namespace

TEST_CASE("repair: a clean mesh is left as it is") {
  const Mesh sphere = make_uv_sphere(8, 12);
  const MeshRepair plan = plan_repair(sphere);
  CHECK_FALSE(plan.changed());
  CHECK(plan.notes.empty());
  const Mesh out = repaired(sphere, plan);
  CHECK(out.faces == sphere.faces);
  CHECK(out.positions == sphere.positions);
  const Mesh grid = make_grid(6, 5);
  const MeshRepair open = plan_repair(grid);
  CHECK_FALSE(open.changed());
  CHECK(open.boundary_loops == 1);
  CHECK(open.boundary_edges == 22);
  CHECK(repaired(grid, open).faces == grid.faces);
}

TEST_CASE("repair: duplicated faces keep one copy on the surface and drop a fin entirely") {
  const Mesh sphere = make_uv_sphere(8, 12);
  SUBCASE("a surface triangle written twice, either way round, keeps the first copy") {
    for (bool reversed : {false, true}) {
      Mesh m = sphere;
      Face copy = m.faces[30];
      if (reversed) std::swap(copy[1], copy[2]);
      m.faces.push_back(copy);
      REQUIRE_FALSE(validate_mesh(m).ok());
      const MeshRepair plan = plan_repair(m);
      CHECK(plan.duplicate_groups == 1);
      CHECK(plan.duplicate_faces_dropped == 1);
      CHECK(plan.flipped_faces == 0);
      CHECK(plan.new_vertices == 0);
      REQUIRE(plan.actions.size() == 1);
      CHECK(plan.actions[0].find("faces 30+" + std::to_string(sphere.faces.size())) != std::string::npos);
      CHECK(repaired(m, plan).faces == sphere.faces);
    }
  }
  SUBCASE("an oppositely oriented pair hinged on a surface edge (a zero-volume fin) goes") {
    Mesh m = sphere;
    const Face& f = sphere.faces[30];
    const uint32_t tip = static_cast<uint32_t>(m.positions.size());
    m.positions.push_back(1.5 * (m.positions[f[0]] + m.positions[f[1]]));
    m.faces.push_back({f[0], f[1], tip});
    m.faces.push_back({f[1], f[0], tip});
    REQUIRE_FALSE(validate_mesh(m).ok());
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.duplicate_groups == 1);
    CHECK(plan.duplicate_faces_dropped == 2);
    CHECK(plan.unreferenced_vertices == 1);
    CHECK(plan.new_vertices == 0);
    const Mesh out = repaired(m, plan);
    CHECK(out.faces == sphere.faces);
    CHECK(validate_mesh(out).warnings.size() == 1);  // the fin's tip is kept, unreferenced
  }
  SUBCASE("a face naming a vertex twice is dropped") {
    Mesh m = sphere;
    m.faces.insert(m.faces.begin() + 4, Face{3, 7, 3});
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.repeated_vertex_faces == 1);
    REQUIRE(plan.actions.size() == 1);
    CHECK(plan.actions[0].find("face 4") != std::string::npos);
    CHECK(repaired(m, plan).faces == sphere.faces);
    CHECK(plan.source_face.at(4) == 5);
  }
}

TEST_CASE("repair: faces are oriented consistently per component") {
  SUBCASE("one flipped face of a closed sphere") {
    const Mesh sphere = make_uv_sphere(8, 12);
    Mesh m = sphere;
    std::swap(m.faces[17][1], m.faces[17][2]);
    REQUIRE_FALSE(validate_mesh(m).ok());
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.flipped_faces == 1);
    CHECK(plan.flipped.at(17) == 1);
    REQUIRE(plan.actions.size() == 1);
    CHECK(plan.actions[0].find("face 17") != std::string::npos);
    CHECK(repaired(m, plan).faces == sphere.faces);
  }
  SUBCASE("an inside-out closed sphere is turned to positive volume") {
    const Mesh sphere = make_uv_sphere(8, 12);
    Mesh m = sphere;
    for (Face& f : m.faces) std::swap(f[1], f[2]);
    REQUIRE(validate_mesh(m).ok());  // consistent, only inward
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.flipped_faces == m.faces.size());
    REQUIRE(plan.actions.size() == 1);
    CHECK(plan.actions[0].find("1 closed component turned inside out") != std::string::npos);
    const Mesh out = repaired(m, plan);
    CHECK(out.faces == sphere.faces);
    CHECK(volume(out) > 0);
  }
  SUBCASE("an open grid keeps the orientation of most of its faces") {
    const Mesh grid = make_grid(6, 5);
    Mesh m = grid;
    std::swap(m.faces[20][0], m.faces[20][1]);
    std::swap(m.faces[21][0], m.faces[21][2]);
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.flipped_faces == 2);
    const Mesh out = repaired(m, plan);
    for (size_t f = 0; f < grid.faces.size(); ++f) {
      // Same vertices in the same cyclic order.
      const Face& g = grid.faces[f];
      const Face& o = out.faces[f];
      CHECK((o == g || o == Face{g[1], g[2], g[0]} || o == Face{g[2], g[0], g[1]}));
    }
  }
  SUBCASE("a Moebius strip is cut open where its orientation conflicts") {
    const Mesh m = moebius(12);
    REQUIRE_FALSE(validate_mesh(m).ok());
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.cut_edges == 1);
    CHECK(plan.split_vertices == 2);
    CHECK(plan.new_vertices == 2);
    const Mesh out = repaired(m, plan);
    const MeshReport report = validate_mesh(out);
    CHECK(report.components == 1);
    CHECK(report.boundary_loops == 1);
    CHECK(plan.boundary_loops == 1);
  }
}

TEST_CASE("repair: a bowtie vertex and an edge of four faces are split into separate fans") {
  SUBCASE("two tetrahedra sharing one vertex") {
    // The second is the first reflected through the shared vertex (faces reversed
    // to stay outward).
    Mesh second = tetrahedron();
    for (auto& p : second.positions) p = -p;
    for (Face& f : second.faces) std::swap(f[1], f[2]);
    const Mesh m = join(tetrahedron(), second, {0});
    const MeshReport before = validate_mesh(m);
    REQUIRE_FALSE(before.ok());
    CHECK(joined(before.problems).find("vertex 0 is non-manifold") != std::string::npos);
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.split_vertices == 1);
    CHECK(plan.new_vertices == 1);
    CHECK(plan.duplicate_faces_dropped == 0);
    CHECK(plan.flipped_faces == 0);
    REQUIRE(plan.source_vertex.size() == 8);
    CHECK(plan.source_vertex[7] == 0);
    REQUIRE(plan.actions.size() == 1);
    CHECK(plan.actions[0].find("0 -> 7") != std::string::npos);
    const Mesh out = repaired(m, plan);
    CHECK(validate_mesh(out).components == 2);
    CHECK(out.positions[7] == m.positions[0]);
    // The first fan (face 0's) keeps vertex 0; the second tetrahedron uses vertex 7.
    for (size_t f = 0; f < 4; ++f) CHECK(out.faces[f] == m.faces[f]);
    for (size_t f = 4; f < 8; ++f)
      for (uint32_t v : out.faces[f]) CHECK(v != 0);
  }
  SUBCASE("two tetrahedra sharing one edge") {
    Mesh second = tetrahedron();  // turned 180 degrees about the shared edge (x axis)
    for (auto& p : second.positions) p = Eigen::Vector3d(p.x(), -p.y(), -p.z());
    const Mesh m = join(tetrahedron(), second, {0, 1});
    const MeshReport before = validate_mesh(m);
    REQUIRE_FALSE(before.ok());
    CHECK(joined(before.problems).find("edge 0-1 is shared by 4 faces") != std::string::npos);
    const MeshRepair plan = plan_repair(m);
    CHECK(plan.detached_edges == 1);
    CHECK(plan.split_vertices == 2);
    CHECK(plan.new_vertices == 2);
    CHECK(plan.source_vertex == std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 0, 1});
    const Mesh out = repaired(m, plan);
    CHECK(validate_mesh(out).components == 2);
    CHECK(volume(out) > 0);
  }
}

TEST_CASE("repair: the plan applies identically to another pose and rejects a different one") {
  Mesh second = tetrahedron();
  for (auto& p : second.positions) p = -p;
  for (Face& f : second.faces) std::swap(f[1], f[2]);
  Mesh a = join(tetrahedron(), second, {0});
  a.faces.push_back(a.faces[2]);            // a duplicate
  std::swap(a.faces[5][0], a.faces[5][1]);  // a flipped face
  const MeshRepair plan = plan_repair(a);
  CHECK(plan.duplicate_faces_dropped == 1);
  CHECK(plan.flipped_faces == 1);
  CHECK(plan.split_vertices == 1);
  CHECK(plan.actions.size() == 3);

  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Mesh b = transformed(a, r, Eigen::Vector3d(0.5, -1, 2));
  b.positions[5] += Eigen::Vector3d(0.1, 0.2, 0.3);  // not rigid
  const Mesh a2 = repaired(a, plan);
  const Mesh b2 = apply_repair(plan, b);
  CHECK(validate_mesh(b2).ok());
  CHECK(same_connectivity(a2, b2));
  REQUIRE(b2.positions.size() == plan.source_vertex.size());
  for (size_t v = 0; v < b2.positions.size(); ++v)
    CHECK(b2.positions[v] == b.positions[plan.source_vertex[v]]);
  CHECK(b2.positions.back() == b.positions[0]);

  const MeshRepair again = plan_repair(a);  // deterministic
  CHECK(again.faces == plan.faces);
  CHECK(again.source_vertex == plan.source_vertex);
  CHECK(again.actions == plan.actions);

  Mesh fewer = b;
  fewer.positions.pop_back();
  const std::string count_error = error_of(plan, fewer);
  MESSAGE(count_error);
  CHECK(count_error.find("7 vertices, the pose has 6") != std::string::npos);
  Mesh other = b;
  std::swap(other.faces[6][1], other.faces[6][2]);
  const std::string face_error = error_of(plan, other);
  MESSAGE(face_error);
  CHECK(face_error.find("face 6") != std::string::npos);
  Mesh shorter = b;
  shorter.faces.pop_back();
  CHECK(error_of(plan, shorter).find("faces") != std::string::npos);

  Mesh bad = a;
  bad.faces[3][2] = 99;
  try {
    plan_repair(bad);
    FAIL("plan_repair accepted an out-of-range index");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("face 3 index 99") != std::string::npos);
  }
}

TEST_CASE("repair: what the plan cannot fix is listed in remaining") {
  // Face 2's vertices are collinear: a topologically clean strip with a zero-area face.
  const Mesh m{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}, {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}}};
  const MeshRepair plan = plan_repair(m);
  CHECK_FALSE(plan.changed());
  REQUIRE(plan.remaining.size() == 1);
  CHECK(plan.remaining[0].find("face 2") != std::string::npos);
  CHECK(plan.remaining[0].find("zero area") != std::string::npos);
}

TEST_CASE("repair: the camel pair validates after one plan and morphs") {
  const std::string path_a = lrc::test::shared_mesh("camel-reference.obj");
  const std::string path_b = lrc::test::shared_mesh("camel-pose-01.obj");
  if (path_a.empty() || path_b.empty()) return;
  const Mesh a = import_mesh_file(path_a).mesh, b = import_mesh_file(path_b).mesh;
  REQUIRE(same_connectivity(a, b));
  REQUIRE_FALSE(validate_mesh(a).ok());
  const MeshRepair plan = plan_repair(a);
  MESSAGE("camel repair:\n" << joined(plan.actions) << joined(plan.notes));
  // 14 oppositely oriented duplicate pairs (fins) go entirely; no face needs
  // flipping once they are gone; two edges where two valence-3 cones touch are
  // detached (17444, 19454 split), and 19619, 19856 and 19870 are bowties.
  CHECK(plan.duplicate_groups == 14);
  CHECK(plan.duplicate_faces_dropped == 28);
  CHECK(plan.flipped_faces == 0);
  CHECK(plan.detached_edges == 2);
  CHECK(plan.split_vertices == 5);
  CHECK(plan.new_vertices == 5);
  CHECK(plan.unreferenced_vertices == 2);
  CHECK(plan.boundary_edges == 6);
  CHECK(plan.boundary_loops == 2);
  const Mesh a2 = repaired(a, plan);
  const Mesh b2 = apply_repair(plan, b);
  const MeshReport report_b = validate_mesh(b2);
  INFO(joined(report_b.problems));
  CHECK(report_b.ok());
  CHECK(report_b.manifold);
  CHECK(same_connectivity(a2, b2));
  CHECK(a2.positions.size() == 21892);
  CHECK(a2.faces.size() == 43786);

  Morph morph(a2, b2);
  const auto x = morph.at(0);
  double e = 0;
  for (size_t i = 0; i < x.size(); ++i) e = std::max(e, (x[i] - a2.positions[i]).norm());
  e /= bounding_box_diagonal(a2.positions);
  MESSAGE("camel: t = 0 reproduces repaired A to " << e << " x bbox diagonal");
  CHECK(e <= 1e-8);
}
