// lrc_pose_job_default(): the C job's starting point carries lrc::PoseJob's
// defaults, so a C caller that sets only the asset, handles, workspace and outputs
// poses exactly as the C++ job does, where a zero-filled job is refused.
#include "lrc/lrc.h"
#include "lrc/lrc.hpp"
#include "support/golden_pose.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace golden = lrc::test::golden;

TEST_CASE("C API: lrc_pose_job_default() holds lrc::PoseJob's defaults") {
  const lrc::PoseJob cpp;
  const lrc_pose_job c = lrc_pose_job_default();
  CHECK(c.asset == nullptr);
  CHECK(c.handles == nullptr);
  CHECK(c.handle_count == cpp.handle_count);
  CHECK(int(c.blend) == int(cpp.blend));
  CHECK(int(c.normalize) == int(cpp.normalize));
  CHECK(c.workspace == nullptr);
  CHECK(c.workspace_size == cpp.workspace_size);
  CHECK(c.output.positions == nullptr);
  CHECK(c.output.normals == nullptr);
  CHECK(c.output.tangents == nullptr);
  CHECK(c.output.position_stride == 12);
  CHECK(c.output.normal_stride == 12);
  CHECK(c.output.tangent_stride == 16);
  CHECK(c.output.vertex_count == 0);
  CHECK(c.iterations == 0);
  CHECK(c.tolerance == 0.0f);
  CHECK(c.warm_start == 0);
}

TEST_CASE("C API: a job from lrc_pose_job_default() poses as the C++ job; a zero-filled one is refused") {
  const std::vector<uint8_t> bytes = golden::read_file(golden::asset_path());
  REQUIRE_MESSAGE(!bytes.empty(), golden::asset_path() << " is missing");
  lrc_asset* asset = nullptr;
  REQUIRE(lrc_load_asset(bytes.data(), bytes.size(), &asset, nullptr) == LRC_STATUS_OK);

  const size_t handle_count = lrc_asset_handle_count(asset);
  const size_t vertices = lrc_asset_render_vertex_count(asset);
  const size_t workspace_size = lrc_pose_workspace_size(asset);
  void* workspace = std::aligned_alloc(LRC_WORKSPACE_ALIGNMENT, workspace_size);
  REQUIRE(workspace);
  const float axis[3] = {1, 0, 0};
  std::vector<lrc_handle_transform> handles(handle_count, lrc_transform_identity());
  handles[0] = lrc_transform_axis_angle(axis, 0.5f, 1.0f, nullptr);
  std::vector<float> c_positions(3 * vertices, -1.0f), c_normals(3 * vertices, -1.0f);

  // The same fields for the C and the C++ job (they have the same names).
  const auto fill = [&](auto& job, auto* job_asset, auto* job_handles, float* positions, float* normals) {
    job.asset = job_asset;
    job.handles = job_handles;
    job.handle_count = handle_count;
    job.workspace = workspace;
    job.workspace_size = workspace_size;
    job.output.positions = positions;
    job.output.normals = normals;
    job.output.vertex_count = vertices;
  };
  lrc_pose_job zeroed;
  std::memset(&zeroed, 0, sizeof zeroed);
  fill(zeroed, asset, handles.data(), c_positions.data(), c_normals.data());
  CHECK(lrc_pose(&zeroed) == LRC_STATUS_INVALID_ARGUMENT);  // strides 0
  CHECK(c_positions[0] == -1.0f);                           // outputs untouched

  lrc_pose_job job = lrc_pose_job_default();
  fill(job, asset, handles.data(), c_positions.data(), c_normals.data());
  REQUIRE(lrc_pose(&job) == LRC_STATUS_OK);

  std::vector<float> cpp_positions(3 * vertices), cpp_normals(3 * vertices);
  lrc::PoseJob cpp;
  fill(cpp, reinterpret_cast<const lrc::Asset*>(asset),
       reinterpret_cast<const lrc::HandleTransform*>(handles.data()), cpp_positions.data(),
       cpp_normals.data());
  REQUIRE(cpp.run() == lrc::Status::ok);
  CHECK(std::memcmp(c_positions.data(), cpp_positions.data(), 4 * cpp_positions.size()) == 0);
  CHECK(std::memcmp(c_normals.data(), cpp_normals.data(), 4 * cpp_normals.size()) == 0);

  std::free(workspace);
  lrc_destroy_asset(asset);
}
