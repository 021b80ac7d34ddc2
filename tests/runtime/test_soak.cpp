// Soak: many frames of random handle edits on a ~10k-vertex ROI. No NaN, accuracy
// against the paper's double reference solver every 5,000th frame, no allocation
// on the per-frame path, and flat memory. Frame count: $LRC_SOAK_FRAMES (default 100000).
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/counting_allocator.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <random>

using namespace lrc;
using namespace lrc::test;

namespace {

size_t soak_frames() {
  const char* env = std::getenv("LRC_SOAK_FRAMES");
  if (env && *env) {
    const long long n = std::atoll(env);
    if (n > 0) return size_t(n);
  }
  return 100000;
}

// Uniform random unit axis, angle in [0, 120] degrees, translation up to 20% of the diagonal.
HandleTransform random_rigid(std::mt19937_64& rng, double diag) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::Vector3d axis(g(rng), g(rng), g(rng));
  while (axis.norm() < 1e-3) axis = Eigen::Vector3d(g(rng), g(rng), g(rng));
  axis.normalize();
  Eigen::Vector3d dir(g(rng), g(rng), g(rng));
  if (dir.norm() < 1e-6) dir = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d t = dir.normalized() * (0.2 * diag * u(rng));
  const float a[3] = {float(axis.x()), float(axis.y()), float(axis.z())};
  const float tt[3] = {float(t.x()), float(t.y()), float(t.z())};
  return transform_axis_angle(a, float(u(rng) * 120.0 * M_PI / 180.0), 1.0f, tt);
}

}  // namespace

TEST_CASE("soak: random edits on a 10k-vertex ROI stay finite, accurate, allocation-free and memory-flat") {
  const size_t frames = soak_frames();
  const offline::Mesh bar = offline::make_bar(32, 400, 0.1, 2.0);
  const double diag = offline::bounding_box_diagonal(bar.positions);
  std::vector<offline::RoiSpec> rois = {roi_where(
      bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.4; },
      [](const Eigen::Vector3d& x) { return x.z() > 1.9; })};
  const Baked baked = bake_and_load(bar, rois);
  const Asset* a = baked.asset.get();
  RoiInfo info;
  REQUIRE(asset_roi_info(a, 0, &info) == Status::ok);
  const offline::Encoding enc = offline::encode(baked.mesh, baked.topology);

  PoseBuffers buffers(a);
  std::vector<HandleTransform>& handles = buffers.handles;
  const std::vector<float>& positions = buffers.positions;
  const std::vector<float>& normals = buffers.normals;
  const uint32_t render_count = asset_render_vertex_count(a);
  const PoseJob job = buffers.job();

  std::mt19937_64 rng(20050801);
  uint64_t allocations = 0, failures = 0, non_finite_frames = 0, compared = 0;
  double worst = 0;
  size_t rss_at_1000 = 0, rss_end = 0;
  double pose_seconds = 0;
  for (size_t f = 0; f < frames; ++f) {
    for (HandleTransform& h : handles) h = random_rigid(rng, diag);
    const auto t0 = std::chrono::steady_clock::now();
    {
      CountingScope scope;
      failures += job.run() != Status::ok;
      allocations += scope.counts().allocations;
    }
    pose_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bool finite = true;
    for (size_t k = 0; k < positions.size(); ++k)
      finite = finite && std::isfinite(positions[k]) && std::isfinite(normals[k]);
    non_finite_frames += !finite;
    // Memory is sampled after the frame's run() and before the (allocating) reference check.
    if (f + 1 == frames) rss_end = resident_kib();
    if (f % 5000 == 0 || f + 1 == frames) {
      std::vector<Eigen::Vector3d> runtime(asset_vertex_count(a));
      const uint32_t* map = asset_render_to_vertex(a);
      for (uint32_t r = 0; r < render_count; ++r)
        runtime[map[r]] = Eigen::Vector3d(positions[3 * r], positions[3 * r + 1], positions[3 * r + 2]);
      const double err = max_distance(runtime, reference_pose(baked, enc, handles, true)) / diag;
      worst = std::max(worst, err);
      ++compared;
      CHECK_MESSAGE(err <= 1e-4,
                    "frame " << f << ": max |runtime - reference| = " << err << " x bbox diagonal");
    }
    if (f + 1 == 1000) rss_at_1000 = resident_kib();
  }
  MESSAGE("soak: " << frames << " frames on a ROI of " << info.vertex_count << " vertices ("
                   << info.free_count << " free, " << info.factor_nonzeros << " factor nonzeros): "
                   << 1e3 * pose_seconds / double(frames) << " ms/frame, worst error " << worst
                   << " x diagonal over " << compared << " comparisons, RSS " << rss_at_1000
                   << " KiB at frame 1000, " << rss_end << " KiB at the end");
  CHECK(info.vertex_count > 10000);
  CHECK(failures == 0);
  CHECK(non_finite_frames == 0);
  CHECK(allocations == 0);
  if (test::kAddressSanitizer)
    test::skip("AddressSanitizer build: the flat-memory check");
  else if (frames > 1000 && rss_at_1000 > 0)
    CHECK(rss_end < rss_at_1000 + 1024);
}
