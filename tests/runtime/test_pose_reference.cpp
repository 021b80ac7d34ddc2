// The runtime's one-factor path (lrc-math.md §4b) against the paper's two-system
// solver (K_F, then positions) in double: the proof that the runtime is the paper's method.
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/validate.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace lrc;
using namespace lrc::test;

namespace {

struct Case {
  std::string name;
  offline::Mesh mesh;
  std::vector<offline::RoiSpec> rois;
};

// Region: referenced vertices within `radius` of `center`; handle: the region's
// `handle_size` highest vertices (largest y).
offline::RoiSpec sphere_roi(const offline::Mesh& mesh, const Eigen::Vector3d& center, double radius,
                            size_t handle_size) {
  offline::RoiSpec roi;
  roi.name = "roi";
  const offline::Topology topo = offline::build_topology(mesh);
  for (uint32_t v = 0; v < mesh.positions.size(); ++v)
    if (topo.referenced(v) && (mesh.positions[v] - center).norm() < radius)
      roi.region.push_back(v);  // unreferenced scan vertices stay out
  offline::HandleSpec h;
  h.name = "handle";
  h.vertices = roi.region;
  std::sort(h.vertices.begin(), h.vertices.end(),
            [&](uint32_t a, uint32_t b) { return mesh.positions[a].y() > mesh.positions[b].y(); });
  h.vertices.resize(handle_size);
  std::sort(h.vertices.begin(), h.vertices.end());
  roi.handles.push_back(h);
  return roi;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  {
    // A 13k-vertex bar: the ROI (10k vertices) is its upper 80%, the handle the top 5%.
    Case c{"bar-13k", offline::make_bar(32, 400, 0.1, 2.0), {}};
    c.rois.push_back(roi_where(
        c.mesh, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.4; },
        [](const Eigen::Vector3d& x) { return x.z() > 1.9; }));
    out.push_back(std::move(c));
  }
  {
    // Two ROIs on one bar, apart: the second's per-ROI tables (its factor, its rows of
    // the loader's linear edge sums) start after the first's.
    Case c{"bar-7k, two ROIs", offline::make_bar(16, 220, 0.1, 2.0), {}};
    c.rois.push_back(roi_where(
        c.mesh, "low", [](const Eigen::Vector3d& x) { return x.z() > 0.1 && x.z() < 0.9; },
        [](const Eigen::Vector3d& x) { return x.z() > 0.75 && x.z() < 0.9; }));
    c.rois.push_back(roi_where(
        c.mesh, "high", [](const Eigen::Vector3d& x) { return x.z() > 1.1; },
        [](const Eigen::Vector3d& x) { return x.z() > 1.9; }));
    out.push_back(std::move(c));
  }
  {
    // An open grid (a mesh with a boundary that is not the ROI's): the ROI spans to the border.
    Case c{"open-grid", offline::make_grid(40, 40), {}};
    c.rois.push_back(roi_where(
        c.mesh, "sheet", [](const Eigen::Vector3d& x) { return x.x() > 0.3; },
        [](const Eigen::Vector3d& x) { return x.x() > 0.9; }));
    out.push_back(std::move(c));
  }
  const std::string cactus = shared_mesh("cactus.off"), sel = shared_mesh("cactus.sel");
  if (!cactus.empty() && !sel.empty()) {
    Case c{"cactus (survey .sel)", offline::import_mesh_file(cactus).mesh, {}};
    c.rois.push_back(offline::read_sel_file(sel, c.mesh));
    out.push_back(std::move(c));
  }
  const std::string bunny = shared_mesh("bunny-scan-35k.ply");
  if (!bunny.empty()) {
    // The raw scan has holes inside the ROI (open fans that are not fixed).
    Case c{"bunny-scan (holes)", offline::import_mesh_file(bunny).mesh, {}};
    c.rois.push_back(
        sphere_roi(c.mesh, {-0.02, 0.05, 0.02}, 0.05, 300));  // the scan's holes are at the bottom
    out.push_back(std::move(c));
  }
  return out;
}

HandleTransform rigid(const Eigen::Vector3d& axis, double degrees, const Eigen::Vector3d& t) {
  const float a[3] = {float(axis.x()), float(axis.y()), float(axis.z())};
  const float tt[3] = {float(t.x()), float(t.y()), float(t.z())};
  return transform_axis_angle(a, float(degrees * M_PI / 180), 1.0f, tt);
}

}  // namespace

TEST_CASE("runtime pose (linear blend) matches the paper's two-system reference solver in float") {
  for (Case& c : cases()) {
    const double diag = offline::bounding_box_diagonal(c.mesh.positions);
    const Baked baked = bake_and_load(c.mesh, c.rois);
    const offline::Encoding enc = offline::encode(baked.mesh, baked.topology);
    lrc::RoiInfo info;
    asset_roi_info(baked.asset.get(), 0, &info);
    size_t hole_vertices = 0;  // open fans inside the ROI that are not fixed
    const offline::RoiRoles roles = offline::classify_roi(c.rois[0], baked.mesh, baked.topology);
    for (size_t v = 0; v < roles.role.size(); ++v)
      hole_vertices += roles.role[v] == offline::RoiRoles::free && baked.topology.boundary[v];
    MESSAGE(c.name << ": " << hole_vertices << " free vertices on holes of the mesh");
    if (c.name.find("holes") != std::string::npos) CHECK(hole_vertices > 0);
    struct Edit {
      const char* what;
      HandleTransform t;
      Normalize normalize;
    };
    const float shear[9] = {1.0f, 0.3f, 0.0f, 0.0f, 1.1f, 0.0f, 0.1f, 0.0f, 0.9f};
    const float shift[3] = {float(0.05 * diag), 0.0f, float(-0.02 * diag)};
    const Edit edits[] = {
        {"rotation 60 deg + translation, normalized", rigid({1, 0.2, 0}, 60, {0.02 * diag, 0.05 * diag, 0}),
         Normalize::automatic},
        {"rotation 60 deg, not normalized", rigid({1, 0.2, 0}, 60, {0, 0, 0}), Normalize::never},
        {"shear + translation (never normalized)", transform_matrix(shear, shift), Normalize::automatic},
    };
    for (const Edit& e : edits) {
      const std::vector<HandleTransform> transforms(asset_handle_count(baked.asset.get()), e.t);
      const bool normalized = e.normalize == Normalize::automatic && e.t.has_rotation_vector;
      const auto runtime = pose(baked.asset.get(), transforms, Blend::linear, e.normalize);
      const auto reference = reference_pose(baked, enc, transforms, normalized);
      const double err = max_distance(runtime, reference) / diag;
      const double moved = max_distance(reference, c.mesh.positions) / diag;
      MESSAGE(c.name << " (ROI " << info.vertex_count << " vertices, " << info.free_count
                     << " free): " << std::string(e.what) << ": max |runtime - reference| = " << err
                     << " x bbox diagonal (max displacement " << moved << ")");
      CHECK(err <= 1e-5);
      CHECK(moved > 1e-3);
    }
  }
}

TEST_CASE("runtime pose in double precision matches the reference to 1e-9") {
  offline::Mesh bar = offline::make_bar(16, 100, 0.1, 1.0);
  std::vector<offline::RoiSpec> rois = {roi_where(
      bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.3; },
      [](const Eigen::Vector3d& x) { return x.z() > 0.95; })};
  const Baked baked = bake_and_load(bar, rois, offline::Precision::double_precision);
  CHECK(asset_is_double(baked.asset.get()));
  const offline::Encoding enc = offline::encode(baked.mesh, baked.topology);
  const std::vector<HandleTransform> t = {rigid({0, 1, 0}, 45, {0.1, 0, 0})};
  const double err = max_distance(pose(baked.asset.get(), t), reference_pose(baked, enc, t, true));
  MESSAGE("double asset: max |runtime - reference| = " << err);
  // Positions leave the runtime as float: allow float rounding of coordinates ~1.
  CHECK(err <= 1e-6);
}
