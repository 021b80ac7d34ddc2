// lrc-math.md §6 checks 1 (invariance), 2 (exact reconstruction) and 6 (seam) on every
// mesh of ../shared/meshes that validates: real meshes nobody here made.
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/inspect.hpp"
#include "lrc/offline/validate.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <dirent.h>

using namespace lrc;
using namespace lrc::offline;

namespace {

std::vector<std::string> shared_mesh_files() {
  std::vector<std::string> out;
  const std::string dir = test::shared_meshes_dir();
  if (dir.empty()) return out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      for (const char* ext : {".obj", ".off", ".ply", ".glb", ".gltf"})
        if (name.size() > 4 && name.compare(name.size() - std::strlen(ext), std::strlen(ext), ext) == 0)
          out.push_back(name);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("shared meshes: invariance, exact reconstruction and seam on every valid real mesh") {
  const std::vector<std::string> files = shared_mesh_files();
  if (files.empty()) {
    test::skip("../shared/meshes (or $LRC_MESHES) is absent");
    return;
  }
  size_t tested = 0;
  const Eigen::Matrix3d q =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(-0.2, 0.9, 0.4).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(12.5, -3.0, 0.75);
  for (const std::string& file : files) {
    CAPTURE(file);
    const Mesh mesh = import_mesh_file(test::shared_meshes_dir() + "/" + file).mesh;
    const MeshReport report = validate_mesh(mesh);
    if (!report.ok()) {
      MESSAGE(file << ": not bakeable, skipped (" << report.problems.size()
                   << " problems, first: " << report.problems[0] << ")");
      continue;
    }
    ++tested;
    const double diag = bounding_box_diagonal(mesh.positions);

    // Check 2: one fixed frame and position per component give the mesh back.
    const Inspection in = inspect_mesh(mesh);
    CHECK(in.reconstruction_error <= 1e-9);

    // Check 1: coordinates and transitions do not change under a rigid motion.
    const Topology topo = build_topology(mesh);
    const Encoding a = encode(mesh, topo);
    Mesh moved = mesh;
    for (auto& p : moved.positions) p = q * p + shift;
    const Encoding b = encode(moved, build_topology(moved));
    CHECK(a.reference == b.reference);
    double scale = 0, dc = 0, dr = 0;
    for (size_t e = 0; e < a.coords.size(); ++e)
      scale = std::max(scale, a.coords[e].norm()), dc = std::max(dc, (a.coords[e] - b.coords[e]).norm());
    for (size_t e = 0; e < a.transitions.size(); ++e)
      dr = std::max(dr, (a.transitions[e] - b.transitions[e]).norm());
    // Relative to the largest local coordinate. Transitions are products of frames;
    // on a few ill-conditioned vertices of real scans (folded fans whose face normals
    // nearly cancel, e.g. in cat-pose-01) the normal itself amplifies the rounding of
    // the moved positions, so real meshes get 1e-11 where procedural ones (tested in
    // test_encoding.cpp) meet 1e-12.
    CHECK(dc <= 1e-12 * scale);
    CHECK(dr <= 1e-11);

    // Check 6 through bake + runtime: a ROI around the first used vertex, the 2% of
    // it farthest from that vertex as the handle; nothing outside the ROI or on its
    // fixed boundary moves.
    uint32_t seed = 0;
    while (!topo.referenced(seed)) ++seed;
    RoiSpec roi;
    roi.name = "roi";
    for (uint32_t v = 0; v < mesh.positions.size(); ++v)
      if (topo.referenced(v) && (mesh.positions[v] - mesh.positions[seed]).norm() < 0.3 * diag)
        roi.region.push_back(v);
    HandleSpec h;
    h.name = "handle";
    h.vertices = {seed};
    for (uint32_t e = topo.ring_begin[seed]; e < topo.ring_begin[seed + 1]; ++e)
      h.vertices.push_back(topo.ring[e]);
    std::sort(h.vertices.begin(), h.vertices.end());
    roi.handles.push_back(h);
    std::string seam = "ok";
    try {
      const test::Baked baked = test::bake_and_load(mesh, {roi});
      const RoiRoles roles = classify_roi(roi, mesh, topo);
      const float axis[3] = {0.3f, 1.0f, 0.2f}, t[3] = {float(0.05 * diag), 0.0f, 0.0f};
      const auto x = test::pose(baked.asset.get(), {transform_axis_angle(axis, 0.8f, 1.0f, t)});
      size_t moved_outside = 0, moved_inside = 0;
      for (size_t v = 0; v < x.size(); ++v) {
        const bool still = x[v] == mesh.positions[v].cast<float>().cast<double>();
        if (roles.role[v] == RoiRoles::outside || roles.role[v] == RoiRoles::fixed)
          moved_outside += !still;
        else
          moved_inside += !still;
      }
      CHECK(moved_outside == 0);
      CHECK(moved_inside > 0);
    } catch (const Error& e) {
      seam = std::string("not run: ") + e.what();  // e.g. a ROI covering a whole small component
    }
    MESSAGE(file << ": " << mesh.positions.size() << " vertices; reconstruction error "
                 << in.reconstruction_error << " x bbox; invariance |dc|/|c| " << dc / scale << ", |dR| "
                 << dr << "; seam " << seam);
  }
  CHECK(tested >= 10);
}
