// Anderson acceleration of the refinement (PoseJob::acceleration): 0 keeps the plain
// refinement's bits whatever the workspace held; the accelerated iteration lowers the
// oracle's ARAP energy, stops at a tolerance in fewer iterations than the plain one
// on the armadillo and CesiumMan arms at about its quality; its workspace size and
// argument checks, the C API, and no allocation.
#include "lrc/lrc.h"
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "../../bench/cesium_arm.hpp"
#include "support/counting_allocator.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"
#include "support/pose_refined.hpp"
#include "support/refine_cases.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>

using namespace lrc;
using namespace lrc::test;

namespace {

// PoseBuffers with the workspace of acceleration `depth`.
struct AccelBuffers : PoseBuffers {
  AccelBuffers(const Asset* a, uint32_t depth) : PoseBuffers(a) {
    std::free(workspace);
    workspace_size = pose_workspace_size(a, depth);
    workspace = std::aligned_alloc(kWorkspaceAlignment, workspace_size);
  }
};

struct Run {
  std::vector<float> positions;
  uint32_t used;
};

Run run(const Asset* a, const HandleTransform& h, uint32_t iterations, float tolerance,
        uint32_t acceleration) {
  AccelBuffers b(a, acceleration);
  b.handles = {h};
  PoseJob job = b.job();
  job.iterations = iterations;
  job.tolerance = tolerance;
  job.acceleration = acceleration;
  const Status s = job.run();
  REQUIRE_MESSAGE(s == Status::ok, status_message(s));
  return {b.positions, job.iterations_used(0)};
}

// One case of the convergence comparison: the plain and AA(kRecommendedAcceleration)
// refinements run to lrc-pose --refine's tolerance and cap.
struct Compared {
  offline::EdgeDistortion plain, accel;
  uint32_t plain_used, accel_used;
};
Compared compare(const Baked& b, const offline::RoiSpec& roi, const HandleTransform& h) {
  const offline::RoiRoles roles = offline::classify_roi(roi, b.mesh, b.topology);
  const Run p = run(b.asset.get(), h, kConvergeIterationCap, kRecommendedTolerance, 0);
  const Run a = run(b.asset.get(), h, kConvergeIterationCap, kRecommendedTolerance, kRecommendedAcceleration);
  return {offline::edge_distortion(b.topology, roles, b.mesh.positions, welded(b.asset.get(), p.positions)),
          offline::edge_distortion(b.topology, roles, b.mesh.positions, welded(b.asset.get(), a.positions)),
          p.used, a.used};
}

}  // namespace

TEST_CASE("refine accel: acceleration 0 is the plain refinement bit for bit, after AA ran in the workspace") {
  const offline::Mesh bar = offline::make_bar(10, 40, 0.1, 1.0);
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked b = bake_and_load(bar, {bar_roi(bar, 0.3)}, precision);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int trial = 0; trial < 4; ++trial) {
      const float axis[3] = {u(rng), u(rng), u(rng)};
      const float t[3] = {0.2f * u(rng), 0.2f * u(rng), 0.2f * u(rng)};
      HandleTransform h = transform_axis_angle(axis, 1.5f * u(rng), 1.0f, t);
      h.position_only = trial % 2;
      for (Blend blend : {Blend::linear, Blend::rotation})
        for (float tolerance : {0.0f, kRecommendedTolerance}) {
          PoseBuffers plain(b.asset.get());
          AccelBuffers reused(b.asset.get(), kMaxAcceleration);
          plain.handles = reused.handles = {h};
          PoseJob p = plain.job(blend);
          p.iterations = 6;
          p.tolerance = tolerance;
          REQUIRE(p.run() == Status::ok);
          PoseJob a = reused.job(blend);
          a.iterations = 6;
          a.tolerance = tolerance;
          a.acceleration = kMaxAcceleration;
          REQUIRE(a.run() == Status::ok);
          a.acceleration = 0;
          REQUIRE(a.run() == Status::ok);
          CHECK(a.iterations_used(0) == p.iterations_used(0));
          CHECK(std::memcmp(plain.positions.data(), reused.positions.data(),
                            plain.positions.size() * sizeof(float)) == 0);
          CHECK(std::memcmp(plain.normals.data(), reused.normals.data(),
                            plain.normals.size() * sizeof(float)) == 0);
        }
    }
  }
}

TEST_CASE(
    "refine accel: the oracle's ARAP energy falls below the first iteration's and reaches the plain one's") {
  const offline::Mesh bar = offline::make_bar(12, 60, 0.1, 1.0);
  const offline::RoiSpec roi = bar_roi(bar, 0.3);
  HandleTransform h;  // a position-only pull of the tip, about a 60-degree swing
  h.translation[1] = 0.5f;
  h.translation[2] = -0.2f;
  h.position_only = true;
  offline::ArapHandleInput in;
  in.translation = Eigen::Vector3d(0, 0.5, -0.2);
  in.position_only = true;
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked b = bake_and_load(bar, {roi}, precision);
    const offline::ArapReference oracle(bar, b.topology, roi);
    const auto energy = [&](const Run& r) { return oracle.energy(welded(b.asset.get(), r.positions), {in}); };
    const double first = energy(run(b.asset.get(), h, 1, 0, kRecommendedAcceleration));
    double last = first;
    for (uint32_t k = 2; k <= 40; ++k) {
      last = energy(run(b.asset.get(), h, k, 0, kRecommendedAcceleration));
      // Each output is the plain step from an accepted iterate, whose energies do
      // not rise from the first (the safeguard): never above the first iteration's.
      CHECK(last <= first * (1 + 1e-5));
    }
    const double plain = energy(run(b.asset.get(), h, 40, 0, 0));
    MESSAGE("k = 1: " << first << ", AA k = 40: " << last << ", plain k = 40: " << plain);
    CHECK(last <= 0.8 * first);
    CHECK(last <= plain * 1.01);
  }
}

TEST_CASE(
    "refine accel: the armadillo pulls converge in at most 0.75x the plain iterations, at CGAL ARAP x10's "
    "mean, within 2.5% of the plain edges") {
  const std::string path = shared_mesh("armadillo-14k.obj");
  if (path.empty()) {
    MESSAGE("skipped: armadillo-14k.obj is absent from the shared meshes");
    return;
  }
  const offline::Mesh m = offline::import_mesh_file(path).mesh;
  const offline::RoiSpec roi = armadillo_arm(m);
  const Baked b = bake_and_load(m, {roi});
  const offline::RoiRoles roles = offline::classify_roi(roi, m, b.topology);
  for (const ArmadilloPull& t : armadillo_pulls()) {
    const HandleTransform h = armadillo_pull(t, roles, m);
    const Compared r = compare(b, roi, h);
    MESSAGE(std::string(t.name) << ": plain " << r.plain_used << " it " << r.plain.mean << " / "
                                << r.plain.max << ", AA " << r.accel_used << " it " << r.accel.mean << " / "
                                << r.accel.max);
    CHECK(r.accel_used <= 0.75 * r.plain_used);
    CHECK(r.accel.mean <= t.cgal_mean);
    CHECK(r.accel.max <= 1.25 * t.cgal_max);
    CHECK(r.accel.mean <= 1.025 * r.plain.mean);
    CHECK(r.accel.max <= 1.05 * r.plain.max);
  }
}

TEST_CASE(
    "refine accel: the CesiumMan arm converges in at most 0.5x the plain iterations, within 3% of the plain "
    "edges and of CGAL ARAP x10's mean") {
  const std::string path = shared_mesh("cesium-man.glb");
  if (path.empty()) {
    MESSAGE("skipped: cesium-man.glb is absent from the shared meshes");
    return;
  }
  bench::CesiumArm arm;
  REQUIRE(bench::cesium_arm(path, arm));
  offline::BakeOptions options;
  options.weights = offline::LaplacianWeights::cotangent;
  const Baked b = bake_and_load(arm.mesh, {arm.roi}, options);
  // CGAL's figures (test_cotangent_weights.cpp). The fitted oracle's fixed point is
  // 0.0498 / 0.279 and 0.0973 / 0.517: CGAL's 10 iterations and the over-relaxed
  // plain stop are below it at 30 degrees, AA's stop about 2% above: its stop reads
  // the energy at fitted rotations, which flattens sooner (docs/benchmarks.md).
  const struct {
    double degrees, cgal_mean, cgal_max;
  } targets[] = {{30, 0.0496, 0.279}, {60, 0.0974, 0.516}};
  for (const auto& t : targets) {
    const float axis[3] = {float(arm.axis.x()), float(arm.axis.y()), float(arm.axis.z())};
    const HandleTransform h = transform_axis_angle(axis, float(t.degrees * M_PI / 180));
    const Compared c = compare(b, arm.roi, h);
    MESSAGE(t.degrees << " deg: plain " << c.plain_used << " it " << c.plain.mean << " / " << c.plain.max
                      << ", AA " << c.accel_used << " it " << c.accel.mean << " / " << c.accel.max);
    CHECK(c.accel_used <= 0.5 * c.plain_used);
    CHECK(c.accel.mean <= 1.03 * t.cgal_mean);
    CHECK(c.accel.max <= 1.25 * t.cgal_max);
    CHECK(c.accel.mean <= 1.03 * c.plain.mean);
    CHECK(c.accel.max <= 1.05 * c.plain.max);
  }
}

TEST_CASE("refine accel: workspace sizes, bad depths and small workspaces are refused; the C API passes it") {
  const offline::Mesh bar = offline::make_bar(8, 30, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {bar_roi(bar, 1.0)});
  const Asset* a = b.asset.get();
  CHECK(pose_workspace_size(a, 0) == pose_workspace_size(a));
  CHECK(pose_workspace_size(nullptr, 5) == 0);
  CHECK(pose_workspace_size(a, kMaxAcceleration + 1) == 0);
  for (uint32_t m = 1; m <= kMaxAcceleration; ++m) {
    CHECK(pose_workspace_size(a, m) > pose_workspace_size(a, m - 1));
    CHECK(pose_workspace_size(a, m) % kWorkspaceAlignment == 0);
  }
  // The documented bytes: 16 (2 m + 3) per free vertex and 36 per ROI vertex (float), a
  // rotation per handle and (m + 1) m doubles, each rounded up to 64.
  const offline::RoiRoles roles = offline::classify_roi(b.rois[0], bar, b.topology);
  size_t free = 0, vertices = 0;
  for (auto role : roles.role) {
    free += role == offline::RoiRoles::free;
    vertices += role != offline::RoiRoles::outside;
  }
  const auto up = [](size_t bytes) { return (bytes + 63) / 64 * 64; };
  CHECK(pose_workspace_size(a, 5) - pose_workspace_size(a) ==
        up(16 * 13 * free) + up(36 * vertices) + up(36) + up(30 * 8));

  AccelBuffers buffers(a, 5);
  HandleTransform target;
  target.translation[1] = 0.25f;
  target.position_only = true;
  buffers.handles = {target};
  PoseJob job = buffers.job();
  job.iterations = 8;
  job.acceleration = 5;
  const std::vector<float> before = buffers.positions;
  job.workspace_size = pose_workspace_size(a, 5) - 1;
  CHECK(job.run() == Status::workspace_too_small);
  job.workspace_size = pose_workspace_size(a);
  CHECK(job.run() == Status::workspace_too_small);
  job.workspace_size = pose_workspace_size(a, 5);
  job.acceleration = kMaxAcceleration + 1;
  CHECK(job.run() == Status::invalid_argument);
  CHECK(buffers.positions == before);
  job.acceleration = 5;
  REQUIRE(job.run() == Status::ok);

  const lrc_asset* ca = reinterpret_cast<const lrc_asset*>(a);
  CHECK(lrc_pose_workspace_size_accelerated(ca, 5) == pose_workspace_size(a, 5));
  CHECK(lrc_pose_workspace_size_accelerated(ca, 0) == lrc_pose_workspace_size(ca));
  lrc_pose_job c = lrc_pose_job_default();
  CHECK(c.acceleration == 0);
  AccelBuffers cb(a, 5);
  lrc_handle_transform h = lrc_transform_identity();
  h.translation[1] = 0.25f;
  h.position_only = 1;
  c.asset = ca;
  c.handles = &h;
  c.handle_count = 1;
  c.workspace = cb.workspace;
  c.workspace_size = cb.workspace_size;
  c.output.positions = cb.positions.data();
  c.output.vertex_count = asset_render_vertex_count(a);
  c.iterations = 8;
  c.acceleration = 5;
  CHECK(lrc_pose(&c) == LRC_STATUS_OK);
  CHECK(cb.positions == buffers.positions);
  c.acceleration = LRC_MAX_ACCELERATION + 1;
  CHECK(lrc_pose(&c) == LRC_STATUS_INVALID_ARGUMENT);
}

TEST_CASE("refine accel: an accelerated, converged, warm-started drag allocates nothing") {
  const offline::Mesh bar = offline::make_bar(10, 40, 0.1, 1.0);
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked b = bake_and_load(bar, {bar_roi(bar, 1.0)}, precision);
    AccelBuffers buffers(b.asset.get(), kRecommendedAcceleration);
    HandleTransform target;
    target.position_only = true;
    buffers.handles = {target};
    PoseJob job = buffers.job();
    job.iterations = kConvergeIterationCap;
    job.tolerance = kRecommendedTolerance;
    job.acceleration = kRecommendedAcceleration;
    job.warm_start = 1;
    AllocationCounts counts;
    Status s = Status::ok;
    uint32_t used = 0;
    {
      CountingScope scope;
      for (int f = 1; f <= 10; ++f) {
        buffers.handles[0].translation[1] = 0.04f * float(f);
        s = job.run();
        used += job.iterations_used(0);
      }
      counts = scope.counts();
    }
    CHECK(s == Status::ok);
    CHECK(used > 10);
    CHECK(counts.allocations == 0);
  }
}

TEST_CASE("refine accel: the split job and the batch give run()'s bits on an accelerated warm drag") {
  const offline::Mesh bar = offline::make_bar(10, 40, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {bar_roi(bar, 1.0)});
  AccelBuffers ran(b.asset.get(), kRecommendedAcceleration), split(b.asset.get(), kRecommendedAcceleration),
      batch0(b.asset.get(), kRecommendedAcceleration), batch1(b.asset.get(), kRecommendedAcceleration);
  PoseJob jobs[4] = {ran.job(), split.job(), batch0.job(), batch1.job()};
  for (PoseJob& j : jobs) {
    j.iterations = kConvergeIterationCap;
    j.tolerance = kRecommendedTolerance;
    j.acceleration = kRecommendedAcceleration;
    j.warm_start = 1;
  }
  for (int f = 1; f <= 8; ++f) {
    HandleTransform h;
    h.translation[1] = 0.05f * float(f);
    h.position_only = true;
    ran.handles = split.handles = batch0.handles = batch1.handles = {h};
    REQUIRE(jobs[0].run() == Status::ok);
    REQUIRE(jobs[1].begin() == Status::ok);
    REQUIRE(jobs[1].solve_roi(0) == Status::ok);
    REQUIRE(jobs[1].finish() == Status::ok);
    REQUIRE(jobs[2].begin() == Status::ok);
    REQUIRE(jobs[3].begin() == Status::ok);
    REQUIRE(PoseJob::solve_roi_batch(jobs + 2, 2, 0) == Status::ok);
    REQUIRE(jobs[2].finish() == Status::ok);
    REQUIRE(jobs[3].finish() == Status::ok);
    CHECK(jobs[0].iterations_used(0) > 0);
    for (const AccelBuffers* other : {&split, &batch0, &batch1})
      CHECK(std::memcmp(ran.positions.data(), other->positions.data(),
                        ran.positions.size() * sizeof(float)) == 0);
  }
}
