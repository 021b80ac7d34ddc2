// The double-precision ARAP oracle (offline/arap_reference.hpp): monotone energy,
// rest is a fixed point, cotangent weights clamped positive, the swing rotation.
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>

using namespace lrc::offline;

namespace {

struct Bar {
  Mesh mesh = make_bar(8, 40, 0.1, 1.0);
  Topology topo = build_topology(mesh);
  RoiSpec roi;
  Bar() {
    roi.name = "bend";
    HandleSpec h;
    h.name = "top";
    for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
      if (mesh.positions[v].z() > 0.3) roi.region.push_back(v);
      if (mesh.positions[v].z() > 0.95) h.vertices.push_back(v);
    }
    h.pivot = Eigen::Vector3d(0, 0, 0.3);
    roi.handles.push_back(h);
  }
};

ArapHandleInput rotation(double degrees) {
  ArapHandleInput in;
  in.linear = Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return in;
}

}  // namespace

TEST_CASE("ARAP oracle: the energy never increases and converges for a rigid handle") {
  const Bar bar;
  const ArapReference oracle(bar.mesh, bar.topo, bar.roi);
  for (ArapWeights w : {ArapWeights::uniform, ArapWeights::cotangent}) {
    const ArapReference o(bar.mesh, bar.topo, bar.roi, w);
    ArapOptions options;
    options.max_iterations = 400;
    options.tolerance = 1e-9;
    const ArapSolution s = o.solve({rotation(70)}, options);
    REQUIRE(s.energy.size() == size_t(s.iterations) + 1);
    for (size_t k = 1; k < s.energy.size(); ++k) CHECK(s.energy[k] <= s.energy[k - 1] * (1 + 1e-12));
    CHECK(s.converged);
    CHECK(s.energy.back() < 0.5 * s.energy.front());
  }
  // The energy of the solution as energy() evaluates it is the last reported one.
  const ArapSolution s = oracle.solve({rotation(40)});
  CHECK(oracle.energy(s.positions, {rotation(40)}) == doctest::Approx(s.energy.back()).epsilon(1e-9));
}

TEST_CASE("ARAP oracle: rest is a fixed point with zero energy; the fixed set and outside never move") {
  const Bar bar;
  const ArapReference oracle(bar.mesh, bar.topo, bar.roi);
  ArapHandleInput still;
  ArapHandleInput pinned;
  pinned.position_only = true;
  for (const ArapHandleInput& in : {still, pinned}) {
    const ArapSolution s = oracle.solve({in});
    CHECK(s.energy.front() < 1e-20);
    double moved = 0;
    for (size_t v = 0; v < s.positions.size(); ++v)
      moved = std::max(moved, (s.positions[v] - bar.mesh.positions[v]).norm());
    CHECK(moved < 1e-12);
  }
  const ArapSolution bent = oracle.solve({rotation(60)});
  const RoiRoles& roles = oracle.roles();
  for (size_t v = 0; v < bent.positions.size(); ++v)
    if (roles.role[v] == RoiRoles::outside || roles.role[v] == RoiRoles::fixed)
      REQUIRE(bent.positions[v] == bar.mesh.positions[v]);
}

TEST_CASE(
    "ARAP oracle: a position-only handle swings to a reachable target and fits its rotation to its "
    "one-ring") {
  Bar bar;
  bar.roi.handles[0].pivot = Eigen::Vector3d(0, 0, 1.0);  // on the bar's axis, at its top
  const ArapReference oracle(bar.mesh, bar.topo, bar.roi);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  // the fixed ring's centroid
  size_t count = 0;
  for (size_t v = 0; v < bar.mesh.positions.size(); ++v)
    if (oracle.roles().role[v] == RoiRoles::fixed) c += bar.mesh.positions[v], ++count;
  c /= double(count);
  // A target on the rigid swing of the pivot about the fixed ring by 50 degrees:
  // the initial swing is exactly that rotation.
  const Eigen::Matrix3d r = rotation(50).linear;
  const Eigen::Vector3d p = oracle.roles().pivots[0];
  ArapHandleInput in;
  in.position_only = true;
  in.translation = r * (p - c) + c - p;
  CHECK((oracle.swing_rotation(0, in.translation) - r).norm() < 1e-9);
  ArapOptions options;
  options.max_iterations = 300;
  const ArapSolution s = oracle.solve({in}, options);
  // The fitted rotation turns the top about the same axis, by more than the chord's
  // 50 degrees and less than a circular arc's tangent (twice the chord's angle); the
  // handle sits at its target.
  const Eigen::AngleAxisd fitted(s.handle_rotations[0]);
  MESSAGE("fitted handle rotation: " << fitted.angle() * 180 / M_PI << " deg");
  CHECK(std::fabs(fitted.axis().x()) > 0.99);
  CHECK(fitted.angle() * 180 / M_PI > 50);
  CHECK(fitted.angle() * 180 / M_PI < 100);
  for (size_t v = 0; v < s.positions.size(); ++v)
    if (oracle.roles().role[v] == RoiRoles::handle)
      CHECK((s.positions[v] - (s.handle_rotations[0] * (bar.mesh.positions[v] - p) + p + in.translation))
                .norm() < 1e-12);
  // Without the initial swing it starts unrotated and still gets there.
  options.initial_swing = false;
  const ArapSolution t = oracle.solve({in}, options);
  CHECK((t.handle_rotations[0] - s.handle_rotations[0]).norm() < 0.05);
  CHECK(t.energy.back() == doctest::Approx(s.energy.back()).epsilon(0.02));
}

TEST_CASE("ARAP oracle: cotangent weights are (cot a + cot b) / 2, clamped positive") {
  // Two right isosceles triangles: the diagonal's opposite angles are 90 degrees (weight 0 -> clamped),
  // the sides' single opposite angle is 45 degrees (cot = 1, weight 1/2).
  Mesh square;
  square.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.faces = {{0, 1, 2}, {0, 2, 3}};
  const Topology topo = build_topology(square);
  const std::vector<double> w = arap_edge_weights(square, topo, ArapWeights::cotangent);
  REQUIRE(w.size() == 5);
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const bool diagonal = topo.edges[e] == std::array<uint32_t, 2>{0, 2};
    if (diagonal)
      CHECK(w[e] == doctest::Approx(kMinCotangentWeight * 0.5));
    else
      CHECK(w[e] == doctest::Approx(0.5));
  }
  for (double v : arap_edge_weights(square, topo, ArapWeights::uniform)) CHECK(v == 1.0);
}

TEST_CASE("edge distortion: a rigid motion of the ROI has none, a stretch is measured") {
  const Bar bar;
  const ArapReference oracle(bar.mesh, bar.topo, bar.roi);
  std::vector<Eigen::Vector3d> moved = bar.mesh.positions;
  const Eigen::Matrix3d r = rotation(30).linear;
  for (auto& p : moved) p = r * p + Eigen::Vector3d(1, 2, 3);
  EdgeDistortion d = edge_distortion(bar.topo, oracle.roles(), bar.mesh.positions, moved);
  CHECK(d.edges > 0);
  CHECK(d.max < 1e-12);
  for (auto& p : moved) p *= 1.1;
  d = edge_distortion(bar.topo, oracle.roles(), bar.mesh.positions, moved);
  CHECK(d.mean == doctest::Approx(0.1));
  CHECK(d.max == doctest::Approx(0.1));
}
