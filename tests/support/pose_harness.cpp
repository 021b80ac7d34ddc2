#include "support/pose_harness.hpp"
#include "support/pose_refined.hpp"

#include "lrc/offline/reference_solver.hpp"
#include "support/pose_buffers.hpp"

#include <doctest/doctest.h>

namespace lrc::test {

Baked bake_and_load(const offline::Mesh& mesh, std::vector<offline::RoiSpec> rois,
                    offline::Precision precision) {
  offline::BakeOptions options;
  options.precision = precision;
  return bake_and_load(mesh, std::move(rois), options);
}

Baked bake_and_load(const offline::Mesh& mesh, std::vector<offline::RoiSpec> rois,
                    const offline::BakeOptions& options) {
  Baked b;
  b.mesh = mesh;
  b.topology = offline::build_topology(mesh);
  b.rois = std::move(rois);
  b.bytes = offline::bake_asset(mesh, {}, b.topology, b.rois, options).bytes;
  Asset* a = nullptr;
  const Status s = load_asset(b.bytes.data(), b.bytes.size(), &a);
  REQUIRE_MESSAGE(s == Status::ok, status_message(s));
  b.asset.reset(a);
  return b;
}

std::vector<Eigen::Vector3d> pose(const Asset* asset, const std::vector<HandleTransform>& transforms,
                                  Blend blend, Normalize normalize,
                                  std::vector<Eigen::Vector3d>* normals_out) {
  PoseBuffers buffers(asset);
  buffers.handles = transforms;
  const Status s = buffers.job(blend, normalize).run();
  REQUIRE_MESSAGE(s == Status::ok, status_message(s));
  std::vector<Eigen::Vector3d> out(asset_vertex_count(asset));
  const uint32_t* map = asset_render_to_vertex(asset);
  if (normals_out) normals_out->resize(out.size());
  const std::vector<float>& p = buffers.positions;
  const std::vector<float>& nrm = buffers.normals;
  for (uint32_t r = 0; r < asset_render_vertex_count(asset); ++r) {
    out[map[r]] = Eigen::Vector3d(p[3 * r], p[3 * r + 1], p[3 * r + 2]);
    if (normals_out) (*normals_out)[map[r]] = Eigen::Vector3d(nrm[3 * r], nrm[3 * r + 1], nrm[3 * r + 2]);
  }
  return out;
}

std::vector<Eigen::Vector3d> pose_refined(const Asset* a, const std::vector<HandleTransform>& handles,
                                          uint32_t iterations, Blend blend) {
  PoseBuffers b(a);
  b.handles = handles;
  PoseJob job = b.job(blend);
  job.iterations = iterations;
  const Status s = job.run();
  REQUIRE_MESSAGE(s == Status::ok, status_message(s));
  std::vector<Eigen::Vector3d> out(asset_vertex_count(a));
  const uint32_t* map = asset_render_to_vertex(a);
  for (uint32_t r = 0; r < asset_render_vertex_count(a); ++r)
    out[map[r]] = Eigen::Vector3d(b.positions[3 * r], b.positions[3 * r + 1], b.positions[3 * r + 2]);
  return out;
}

std::vector<Eigen::Vector3d> reference_pose(const Baked& baked, const offline::Encoding& enc,
                                            const std::vector<HandleTransform>& transforms, bool normalize) {
  offline::ReferenceProblem p;
  const size_t n = baked.mesh.positions.size();
  p.is_free.assign(n, 0);
  p.frames = enc.frames;
  p.positions = baked.mesh.positions;
  p.normalize_frames = normalize;
  size_t first_handle = 0;
  for (const auto& roi : baked.rois) {
    const offline::RoiRoles roles = offline::classify_roi(roi, baked.mesh, baked.topology);
    for (size_t v = 0; v < n; ++v) {
      if (roles.role[v] == offline::RoiRoles::free) p.is_free[v] = 1, p.positions[v].setZero();
      if (roles.role[v] != offline::RoiRoles::handle) continue;
      const HandleTransform& t = transforms[first_handle + size_t(roles.handle_of[v])];
      Eigen::Matrix3d a;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a(r, c) = t.linear[3 * r + c];
      const Eigen::Vector3d pivot = roles.pivots[size_t(roles.handle_of[v])];
      p.frames[v] = a * enc.frames[v];
      p.positions[v] = a * (baked.mesh.positions[v] - pivot) + pivot +
                       Eigen::Vector3d(t.translation[0], t.translation[1], t.translation[2]);
    }
    first_handle += roi.handles.size();
  }
  offline::solve_reference(enc.topology, enc.coords, enc.transitions, p);
  return p.positions;
}

double max_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

offline::RoiSpec roi_where(const offline::Mesh& mesh, const char* name,
                           bool (*in_region)(const Eigen::Vector3d&),
                           bool (*in_handle)(const Eigen::Vector3d&)) {
  offline::RoiSpec roi;
  roi.name = name;
  offline::HandleSpec h;
  h.name = "tip";
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    if (in_region(mesh.positions[v])) roi.region.push_back(v);
    if (in_region(mesh.positions[v]) && in_handle(mesh.positions[v])) h.vertices.push_back(v);
  }
  roi.handles.push_back(h);
  return roi;
}

offline::RoiSpec roi_above(const offline::Mesh& mesh, double region_from, double handle_from) {
  Eigen::Vector3d lo = mesh.positions[0], hi = lo;
  for (const Eigen::Vector3d& x : mesh.positions) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  offline::RoiSpec roi;
  roi.name = "upper";
  offline::HandleSpec h;
  h.name = "top";
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    const double f = (mesh.positions[v].y() - lo.y()) / (hi.y() - lo.y());
    if (f > region_from) roi.region.push_back(v);
    if (f > handle_from) h.vertices.push_back(v);
  }
  roi.handles.push_back(h);
  return roi;
}

}  // namespace lrc::test
