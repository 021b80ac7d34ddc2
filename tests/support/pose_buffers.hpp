// What every test needs to run a PoseJob the way an engine does: an aligned
// workspace of pose_workspace_size() bytes, one transform per handle, and
// position/normal buffers for every render vertex (filled with `fill`).
#pragma once

#include "lrc/lrc.hpp"

#include <cstdlib>
#include <vector>

namespace lrc::test {

struct PoseBuffers {
  const Asset* asset;
  size_t workspace_size;
  void* workspace;
  std::vector<HandleTransform> handles;
  std::vector<float> positions, normals;  // 3 floats per render vertex

  explicit PoseBuffers(const Asset* a, float fill = 0.0f)
      : asset(a),
        workspace_size(pose_workspace_size(a)),
        workspace(std::aligned_alloc(kWorkspaceAlignment, workspace_size + 64)),
        handles(asset_handle_count(a)),
        positions(3 * size_t(asset_render_vertex_count(a)), fill),
        normals(positions.size(), fill) {}
  ~PoseBuffers() { std::free(workspace); }
  PoseBuffers(const PoseBuffers&) = delete;
  PoseBuffers& operator=(const PoseBuffers&) = delete;

  PoseJob job(Blend blend = Blend::linear, Normalize normalize = Normalize::automatic) {
    PoseJob j;
    j.asset = asset;
    j.handles = handles.data();
    j.handle_count = handles.size();
    j.blend = blend;
    j.normalize = normalize;
    j.workspace = workspace;
    j.workspace_size = workspace_size;
    j.output.positions = positions.data();
    j.output.normals = normals.data();
    j.output.vertex_count = asset_render_vertex_count(asset);
    return j;
  }
};

}  // namespace lrc::test
