// The smallest engine: load an asset, pose it once with its first handle rotated,
// print one line. Built by tests/consumer/{find_package,add_subdirectory}.
#include <lrc/lrc.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s ASSET.lrc\n", argv[0]);
    return 2;
  }
  lrc::Asset* asset = nullptr;
  lrc::Status s = lrc::load_asset_file(argv[1], &asset);
  if (s != lrc::Status::ok) {
    std::fprintf(stderr, "%s: %s\n", argv[1], lrc::status_message(s));
    return 1;
  }

  // Spawn time: one workspace and one handle array per instance.
  const size_t workspace_size = lrc::pose_workspace_size(asset);
  void* workspace = ::operator new(workspace_size, std::align_val_t(lrc::kWorkspaceAlignment));
  std::vector<lrc::HandleTransform> handles(lrc::asset_handle_count(asset), lrc::transform_identity());
  std::vector<float> positions(3 * size_t(lrc::asset_render_vertex_count(asset)));
  std::vector<float> normals(positions.size());

  // Per frame: set the handle transforms, run the job.
  const float axis[3] = {0, 0, 1};
  if (!handles.empty()) handles[0] = lrc::transform_axis_angle(axis, 0.5f);
  lrc::PoseJob job;
  job.asset = asset;
  job.handles = handles.data();
  job.handle_count = handles.size();
  job.workspace = workspace;
  job.workspace_size = workspace_size;
  job.output.positions = positions.data();
  job.output.normals = normals.data();
  job.output.vertex_count = lrc::asset_render_vertex_count(asset);
  s = job.run();

  bool finite = true;
  for (float v : positions) finite = finite && std::isfinite(v);
  std::printf("consumer: %s: %u render vertices, %u handles, pose %s, output %s\n", argv[1],
              lrc::asset_render_vertex_count(asset), lrc::asset_handle_count(asset), lrc::status_message(s),
              finite ? "finite" : "NOT finite");
  ::operator delete(workspace, std::align_val_t(lrc::kWorkspaceAlignment));
  lrc::destroy_asset(asset);
  return s == lrc::Status::ok && finite ? 0 : 1;
}
