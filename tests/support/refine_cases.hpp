// The refinement tests' cases (test_refine*.cpp): a bar's bend ROI, the armadillo's
// arm, the fixed boundary's centroid, and a job's output as welded positions.
#pragma once

#include "support/pose_harness.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include <string>
#include <vector>

namespace lrc::test {

// A bar whose ROI is its upper 70% with the top as handle, pivot at `pivot_z` on the axis.
inline offline::RoiSpec bar_roi(const offline::Mesh& bar, double pivot_z) {
  offline::RoiSpec roi = roi_where(
      bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.3; },
      [](const Eigen::Vector3d& x) { return x.z() > 0.95; });
  roi.handles[0].pivot = Eigen::Vector3d(0, 0, pivot_z);
  return roi;
}

inline Eigen::Vector3d fixed_centroid(const offline::RoiRoles& roles, const offline::Mesh& mesh) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  size_t n = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (roles.role[v] == offline::RoiRoles::fixed) c += mesh.positions[v], ++n;
  return c / double(n);
}

// The armadillo-14k's left arm (x < -0.17 above the legs), the hand as handle.
inline offline::RoiSpec armadillo_arm(const offline::Mesh& m) {
  offline::RoiSpec roi;
  roi.name = "arm";
  offline::HandleSpec h;
  h.name = "hand";
  for (uint32_t v = 0; v < m.positions.size(); ++v) {
    const Eigen::Vector3d& p = m.positions[v];
    if (p.x() < -0.17 && p.y() > -0.1) roi.region.push_back(v);
    if (p.x() < -0.37 && p.y() > -0.1) h.vertices.push_back(v);
  }
  roi.handles.push_back(h);
  return roi;
}

// The armadillo arm's position-only pulls: the hand's pivot swung about the fixed
// boundary's centroid, with CGAL 5.5 Surface_mesh_deformation's figures (ORIGINAL_ARAP,
// cotangent, 10 iterations, the hand translated) on the same ROI and constraints,
// measured by lrc-bench-arap (docs/benchmarks.md): mean / max relative edge-length change.
struct ArmadilloPull {
  const char* name;
  Eigen::Vector3d axis;
  double degrees, cgal_mean, cgal_max;
};
inline std::vector<ArmadilloPull> armadillo_pulls() {
  return {{"45 deg up", Eigen::Vector3d::UnitZ(), -45, 0.077, 0.43},
          {"60 deg forward", Eigen::Vector3d::UnitY(), 60, 0.075, 0.85},
          {"90 deg up", Eigen::Vector3d::UnitZ(), -90, 0.096, 0.65}};
}
// The position-only handle of `pull` (roles: the arm's, from classify_roi).
inline HandleTransform armadillo_pull(const ArmadilloPull& pull, const offline::RoiRoles& roles,
                                      const offline::Mesh& m) {
  const Eigen::Vector3d c = fixed_centroid(roles, m), p = roles.pivots[0];
  const Eigen::Vector3d target = Eigen::AngleAxisd(pull.degrees * M_PI / 180, pull.axis) * (p - c) + c;
  HandleTransform h;
  for (int i = 0; i < 3; ++i) h.translation[i] = float(target[i] - p[i]);
  h.position_only = true;
  return h;
}

// Render-vertex positions (3 floats each) as welded positions in vertex order.
inline std::vector<Eigen::Vector3d> welded(const Asset* a, const std::vector<float>& render) {
  std::vector<Eigen::Vector3d> out(asset_vertex_count(a));
  const uint32_t* map = asset_render_to_vertex(a);
  for (uint32_t r = 0; r < asset_render_vertex_count(a); ++r)
    out[map[r]] = Eigen::Vector3d(render[3 * r], render[3 * r + 1], render[3 * r + 2]);
  return out;
}

}  // namespace lrc::test
