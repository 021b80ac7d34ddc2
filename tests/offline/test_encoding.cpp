// lrc-math.md §6 checks 1 (invariance), 2 (exact reconstruction) and 6 (seam) on
// procedural meshes, through the offline reference solver in double precision.
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/topology.hpp"
#include "support/pose_harness.hpp"

#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace lrc::offline;
using lrc::test::max_distance;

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
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(1.234, Eigen::Vector3d(0.3, -0.7, 0.5).normalized()).toRotationMatrix();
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
      const double err = max_distance(x, mesh.positions) / diag;
      MESSAGE(name << " (" << mesh.positions.size() << " vertices, anchor " << anchor
                   << "): max error / bbox diagonal = " << err);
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
  for (size_t i = 0; i < topo.vertex_count; ++i)
    roi[i] = bar.positions[i].z() > 0.4, handle[i] = bar.positions[i].z() > 0.95;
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

namespace {

// Rotation by a pseudo-random angle up to `max_angle` about a pseudo-random axis.
Eigen::Matrix3d jitter(uint32_t& state, double max_angle) {
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) * (1.0 / 16777216.0);  // [0, 1)
  };
  const Eigen::Vector3d axis(next() - 0.5, next() - 0.5, next() - 0.5);
  return Eigen::AngleAxisd(max_angle * next(), axis.normalized()).toRotationMatrix();
}

}  // namespace

TEST_CASE("reference solver: weighted systems are the weighted least-squares solutions (dense check)") {
  // Independent truth: both energies written out row by row as dense least-squares
  // problems, sqrt(w) times each residual, solved by Householder QR.
  const Mesh mesh = make_uv_sphere(5, 7);
  const Encoding enc = encode(mesh, build_topology(mesh));
  const Topology& topo = enc.topology;
  const size_t n = topo.vertex_count;
  uint32_t state = 12345;
  // Forms that belong to no mesh (as in shape interpolation): both systems inconsistent.
  std::vector<Eigen::Matrix3d> transitions = enc.transitions;
  for (auto& r : transitions) r = r * jitter(state, 0.3);
  std::vector<Eigen::Vector3d> coords = enc.coords;
  for (auto& c : coords) c = 1.1 * (jitter(state, 0.3) * c);
  ReferenceWeights weights;
  for (size_t e = 0; e < topo.edges.size(); ++e) weights.edge.push_back(0.05 + (e * 37 % 11) / 5.0);
  for (size_t e = 0; e < topo.ring.size(); ++e) weights.entry.push_back(0.05 + (e * 53 % 13) / 4.0);

  std::vector<uint8_t> is_free(n, 1);
  is_free[0] = is_free[n / 2] = 0;  // two constrained vertices, with their own frames
  std::vector<int> unknown(n, -1);
  int count = 0;
  for (size_t i = 0; i < n; ++i)
    if (is_free[i]) unknown[i] = count++;
  std::vector<Eigen::Matrix3d> frames(n, Eigen::Matrix3d::Identity());
  frames[0] = enc.frames[0];
  frames[n / 2] = jitter(state, 1.0) * enc.frames[n / 2];
  std::vector<Eigen::Vector3d> positions(n, Eigen::Vector3d::Zero());
  positions[0] = mesh.positions[0];
  positions[n / 2] = mesh.positions[n / 2] + Eigen::Vector3d(0.1, 0, 0);

  ReferenceSolver solver(topo, is_free, weights);
  solver.set_transitions(transitions);
  std::vector<Eigen::Matrix3d> solved_frames = frames;
  std::vector<Eigen::Vector3d> solved_positions = positions;
  solver.solve(coords, solved_frames, solved_positions, false);

  // Frames: each spatial row u of F separates; residual sqrt(w) (u_j - R_ij^T u_i).
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * topo.edges.size(), 3 * count);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(3 * topo.edges.size(), 3);
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const uint32_t i = topo.edges[e][0], j = topo.edges[e][1];
    const double s = std::sqrt(weights.edge[e]);
    const Eigen::Matrix3d rt = transitions[e].transpose();
    if (unknown[j] >= 0)
      a.block<3, 3>(3 * e, 3 * unknown[j]) += s * Eigen::Matrix3d::Identity();
    else
      b.block<3, 3>(3 * e, 0) -= s * frames[j].transpose();
    if (unknown[i] >= 0)
      a.block<3, 3>(3 * e, 3 * unknown[i]) -= s * rt;
    else
      b.block<3, 3>(3 * e, 0) += s * rt * frames[i].transpose();
  }
  const Eigen::MatrixXd u = a.householderQr().solve(b);
  double frame_error = 0;
  for (size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0)
      frame_error =
          std::max(frame_error, (u.block<3, 3>(3 * unknown[i], 0).transpose() - solved_frames[i]).norm());

  // Positions, with the solver's frames: residual sqrt(w_ij) (x_j - x_i - F_i c_ij).
  Eigen::MatrixXd ax = Eigen::MatrixXd::Zero(topo.ring.size(), count);
  Eigen::MatrixXd bx = Eigen::MatrixXd::Zero(topo.ring.size(), 3);
  for (size_t i = 0; i < n; ++i)
    for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
      const uint32_t j = topo.ring[e];
      const double s = std::sqrt(weights.entry[e]);
      bx.row(e) = s * (solved_frames[i] * coords[e]).transpose();
      if (unknown[j] >= 0)
        ax(e, unknown[j]) += s;
      else
        bx.row(e) -= s * positions[j].transpose();
      if (unknown[i] >= 0)
        ax(e, unknown[i]) -= s;
      else
        bx.row(e) += s * positions[i].transpose();
    }
  const Eigen::MatrixXd xs = ax.householderQr().solve(bx);
  double position_error = 0;
  for (size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0)
      position_error =
          std::max(position_error, (xs.row(unknown[i]).transpose() - solved_positions[i]).norm());
  MESSAGE("weighted solve vs dense least squares: frames " << frame_error << ", positions "
                                                           << position_error);
  CHECK(frame_error <= 1e-10);
  CHECK(position_error <= 1e-10);

  // The same problem unweighted differs (the weights do something), and the exact
  // encoding is reproduced whatever the weights (both systems consistent).
  ReferenceSolver uniform(topo, is_free);
  uniform.set_transitions(transitions);
  std::vector<Eigen::Matrix3d> uf = frames;
  std::vector<Eigen::Vector3d> ux = positions;
  uniform.solve(coords, uf, ux, false);
  double differs = 0;
  for (size_t i = 0; i < n; ++i) differs = std::max(differs, (ux[i] - solved_positions[i]).norm());
  CHECK(differs > 1e-3);

  std::vector<uint8_t> one_anchor(n, 1);
  one_anchor[3] = 0;
  ReferenceSolver exact(topo, one_anchor, weights);
  exact.set_transitions(enc.transitions);
  std::vector<Eigen::Matrix3d> ef(n, Eigen::Matrix3d::Identity());
  ef[3] = enc.frames[3];
  std::vector<Eigen::Vector3d> ex(n, Eigen::Vector3d::Zero());
  ex[3] = mesh.positions[3];
  exact.solve(enc.coords, ef, ex, false);
  CHECK(max_distance(ex, mesh.positions) / bounding_box_diagonal(mesh.positions) <= 1e-10);
}

TEST_CASE("reference solver: weights of the wrong count or not positive are an Error") {
  const Mesh mesh = make_uv_sphere(5, 7);
  const Topology topo = build_topology(mesh);
  std::vector<uint8_t> is_free(topo.vertex_count, 1);
  is_free[0] = 0;
  auto message_of = [&](const ReferenceWeights& w) -> std::string {
    try {
      ReferenceSolver s(topo, is_free, w);
    } catch (const Error& e) {
      return e.what();
    }
    return {};
  };
  ReferenceWeights short_edges;
  short_edges.edge.assign(topo.edges.size() - 1, 1.0);
  ReferenceWeights zero_entry;
  zero_entry.entry.assign(topo.ring.size(), 1.0);
  zero_entry.entry[4] = 0;
  ReferenceWeights nan_edge;
  nan_edge.edge.assign(topo.edges.size(), 1.0);
  nan_edge.edge[2] = std::nan("");
  CHECK(message_of(short_edges).find("edge weights for") != std::string::npos);
  CHECK(message_of(zero_entry).find("positive") != std::string::npos);
  CHECK(message_of(nan_edge).find("positive") != std::string::npos);
  CHECK(message_of(ReferenceWeights{}).empty());
}
