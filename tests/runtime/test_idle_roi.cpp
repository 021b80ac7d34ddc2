// An idle ROI (all its handles exactly at rest) is skipped by the pose job: its
// vertices keep their rest positions bit for bit, in every mode, and skipping it
// leaves the other ROIs' results unchanged bit for bit.
#include <doctest/doctest.h>

#include "lrc/offline/procedural.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"

#include <cstring>

using namespace lrc;
using namespace lrc::test;

namespace {

Baked two_roi_bar() {
  const offline::Mesh bar = offline::make_bar(16, 120, 0.1, 2.0);
  offline::RoiSpec top = roi_where(
      bar, "top", [](const Eigen::Vector3d& x) { return x.z() > 1.2; },
      [](const Eigen::Vector3d& x) { return x.z() > 1.9; });
  offline::RoiSpec bottom = roi_where(
      bar, "bottom", [](const Eigen::Vector3d& x) { return x.z() < 0.8; },
      [](const Eigen::Vector3d& x) { return x.z() < 0.1; });
  return bake_and_load(bar, {top, bottom});
}

HandleTransform bent() {
  const float axis[3] = {1, 0, 0}, t[3] = {0, -0.2f, 0.05f};
  return transform_axis_angle(axis, 0.8f, 1.0f, t);
}

bool is_rest(const Asset* a, const std::vector<float>& positions, const std::vector<uint32_t>& vertices) {
  const float* rest = asset_rest_positions(a);
  for (uint32_t v : vertices)
    if (std::memcmp(&positions[3 * size_t(v)], &rest[3 * size_t(v)], 3 * sizeof(float)) != 0) return false;
  return true;
}

}  // namespace

TEST_CASE("pose: an idle ROI keeps its rest positions bit for bit in every mode") {
  const Baked b = two_roi_bar();
  const Asset* a = b.asset.get();
  REQUIRE(asset_render_vertex_count(a) == asset_vertex_count(a));  // render order = welded order
  const std::vector<uint32_t>& bottom = b.rois[1].region;
  struct Mode {
    Blend blend;
    uint32_t iterations;
    bool position_only;
  };
  for (const Mode m :
       {Mode{Blend::linear, 0, false}, Mode{Blend::rotation, 0, false}, Mode{Blend::linear, 5, false},
        Mode{Blend::linear, 5, true}, Mode{Blend::rotation, 3, true}}) {
    CAPTURE(int(m.blend));
    CAPTURE(m.iterations);
    CAPTURE(m.position_only);
    PoseBuffers p(a, -1.0f);
    p.handles[0] = bent();
    p.handles[1] = transform_identity();
    p.handles[1].position_only = m.position_only;
    PoseJob job = p.job(m.blend);
    job.iterations = m.iterations;
    REQUIRE(job.run() == Status::ok);
    CHECK(is_rest(a, p.positions, bottom));
    CHECK_FALSE(is_rest(a, p.positions, b.rois[0].region));  // the other ROI did move
  }
}

TEST_CASE("pose: skipping an idle ROI leaves the moving ROI's result unchanged") {
  const Baked b = two_roi_bar();
  const Asset* a = b.asset.get();
  // The bottom ROI idle (skipped) vs nearly idle (solved): ROIs are independent, so the
  // top ROI's vertices must come out bit-identical.
  PoseBuffers idle(a), solved(a);
  idle.handles[0] = solved.handles[0] = bent();
  idle.handles[1] = transform_identity();
  solved.handles[1] = transform_identity();
  solved.handles[1].translation[2] = 1e-6f;
  for (uint32_t iterations : {0u, 5u}) {
    PoseJob j1 = idle.job(), j2 = solved.job();
    j1.iterations = j2.iterations = iterations;
    REQUIRE(j1.run() == Status::ok);
    REQUIRE(j2.run() == Status::ok);
    for (uint32_t v : b.rois[0].region)
      CHECK(std::memcmp(&idle.positions[3 * size_t(v)], &solved.positions[3 * size_t(v)],
                        3 * sizeof(float)) == 0);
    CHECK_FALSE(is_rest(a, solved.positions, b.rois[1].region));  // the nearly idle ROI was solved
  }
}
