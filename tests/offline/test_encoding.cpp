// lrc-math.md §6 checks 1 (invariance), 2 (exact reconstruction) and 6 (seam) on
// procedural meshes, through the offline reference solver in double precision.
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/topology.hpp"

#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include <string>
#include <vector>

using namespace lrc::offline;

namespace {

struct Named {
  std::string name;
  Mesh mesh;
};

std::vector<Named> procedural_meshes() {
  return {{"uv-sphere", make_uv_sphere(24, 32)},
          {"open-grid", make_grid(30, 20)},
          {"fan-valence-40", make_fan(40)},
          {"thin-bar", make_bar(8, 120, 0.02, 1.0)}};
}

Mesh moved(const Mesh& m, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Mesh out = m;
  for (auto& p : out.positions) p = r * p + t;
  return out;
}

double max_error(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double e = 0;
  for (size_t i = 0; i < a.size(); ++i) e = std::max(e, (a[i] - b[i]).norm());
  return e;
}

}  // namespace

TEST_CASE("topology: rings are closed fans inside and open fans on the boundary") {
  const Mesh grid = make_grid(4, 3);
  const Topology t = build_topology(grid);
  size_t boundary = 0;
  for (size_t i = 0; i < t.vertex_count; ++i) boundary += t.boundary[i];
  CHECK(boundary == 2 * (4 + 3));
  CHECK(t.edges.size() == grid.positions.size() + grid.faces.size() - 1);  // Euler: V - E + F = 1 for a disk
  const Topology s = build_topology(make_uv_sphere(6, 8));
  for (size_t i = 0; i < s.vertex_count; ++i) CHECK_FALSE(s.boundary[i]);
  CHECK(s.degree(0) == 8);  // pole
}

TEST_CASE("encoding: coordinates and transitions are invariant under rigid motions (§6 check 1)") {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(1.234, Eigen::Vector3d(0.3, -0.7, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(3.5, -2.0, 10.25);
  for (const auto& [name, mesh] : procedural_meshes()) {
    const Encoding a = encode(mesh, build_topology(mesh));
    const Mesh other = moved(mesh, r, t);
    const Encoding b = encode(other, build_topology(other));
    REQUIRE(a.reference == b.reference);  // the tie rule chooses by connectivity, not rounding
    REQUIRE(a.topology.ring == b.topology.ring);
    double scale = 0, coord_diff = 0, transition_diff = 0;
    for (size_t e = 0; e < a.coords.size(); ++e) {
      scale = std::max(scale, a.coords[e].norm());
      coord_diff = std::max(coord_diff, (a.coords[e] - b.coords[e]).norm());
    }
    for (size_t e = 0; e < a.transitions.size(); ++e)
      transition_diff = std::max(transition_diff, (a.transitions[e] - b.transitions[e]).norm());
    MESSAGE(name << ": max |dc|/|c| = " << coord_diff / scale << ", max |dR| = " << transition_diff);
    CHECK(coord_diff <= 1e-12 * scale);
    CHECK(transition_diff <= 1e-12);
    // The frames themselves rotate with the mesh.
    for (size_t i = 0; i < a.frames.size(); ++i) CHECK((r * a.frames[i] - b.frames[i]).norm() <= 1e-12);
  }
}

TEST_CASE("encoding: frames are orthonormal, right-handed, with the normal as third column") {
  for (const auto& [name, mesh] : procedural_meshes()) {
    const Encoding e = encode(mesh, build_topology(mesh));
    for (size_t i = 0; i < e.frames.size(); ++i) {
      CHECK((e.frames[i].transpose() * e.frames[i] - Eigen::Matrix3d::Identity()).norm() <= 1e-12);
      CHECK(e.frames[i].determinant() == doctest::Approx(1.0));
      CHECK((e.frames[i].col(2) - e.normals[i]).norm() <= 1e-15);
    }
  }
}

TEST_CASE("reference solver: exact reconstruction from one frame and position (§6 check 2)") {
  for (const auto& [name, mesh] : procedural_meshes()) {
    const Encoding enc = encode(mesh, build_topology(mesh));
    const double diag = bounding_box_diagonal(mesh.positions);
    for (uint32_t anchor : {0u, static_cast<uint32_t>(mesh.positions.size() / 2)}) {
      const auto x = reconstruct_from_anchor(mesh, enc, anchor);
      const double err = max_error(x, mesh.positions) / diag;
      MESSAGE(name << " (" << mesh.positions.size() << " vertices, anchor " << anchor << "): max error / bbox diagonal = " << err);
      CHECK(err <= 1e-9);
    }
  }
}

TEST_CASE("reference solver: a ROI edit never moves vertices outside the ROI or its fixed set (§6 check 6)") {
  const Mesh bar = make_bar(8, 60, 0.05, 1.0);
  const Encoding enc = encode(bar, build_topology(bar));
  const Topology& topo = enc.topology;
  // ROI: z > 0.4; handle: z > 0.95; fixed: ROI vertices with a neighbour outside.
  std::vector<uint8_t> roi(topo.vertex_count), handle(topo.vertex_count);
  for (size_t i = 0; i < topo.vertex_count; ++i) roi[i] = bar.positions[i].z() > 0.4, handle[i] = bar.positions[i].z() > 0.95;
  ReferenceProblem p;
  p.is_free.assign(topo.vertex_count, 0);
  p.frames = enc.frames;
  p.positions = bar.positions;
  const Eigen::Matrix3d a = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d pivot(0, 0, 1);
  for (size_t i = 0; i < topo.vertex_count; ++i) {
    if (!roi[i]) continue;
    bool fixed = false;
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) fixed |= !roi[topo.ring[e]];
    if (handle[i]) {
      p.frames[i] = a * enc.frames[i];
      p.positions[i] = a * (bar.positions[i] - pivot) + pivot + Eigen::Vector3d(0, -0.2, 0);
    } else if (!fixed) {
      p.is_free[i] = 1;
    }
  }
  p.normalize_frames = true;
  solve_reference(topo, enc.coords, enc.transitions, p);
  double moved_outside = 0, moved_inside = 0;
  for (size_t i = 0; i < topo.vertex_count; ++i) {
    const double d = (p.positions[i] - bar.positions[i]).norm();
    if (!p.is_free[i] && !handle[i]) moved_outside = std::max(moved_outside, d);
    if (p.is_free[i]) moved_inside = std::max(moved_inside, d);
  }
  CHECK(moved_outside == 0.0);
  CHECK(moved_inside > 0.05);  // the edit did something
}
