// Refinement until converged (PoseJob::tolerance, PoseJob::iterations_used): the
// stop is a prefix of the fixed-count iteration, bit for bit; a smaller tolerance
// runs longer and lands closer to the double-precision oracle's fixed point; bad
// tolerances are refused; the C API reports the same counts.
#include "lrc/lrc.h"
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"
#include "support/pose_refined.hpp"
#include "support/refine_cases.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace lrc;
using namespace lrc::test;

namespace {

Baked bake(const offline::Mesh& mesh, const offline::RoiSpec& roi, offline::Precision precision,
           offline::LaplacianWeights weights) {
  offline::BakeOptions options;
  options.precision = precision;
  options.weights = weights;
  return bake_and_load(mesh, {roi}, options);
}

struct Run {
  std::vector<float> positions;
  uint32_t used;
};

Run run(const Asset* a, const HandleTransform& h, uint32_t iterations, float tolerance) {
  PoseBuffers b(a);
  b.handles = {h};
  PoseJob job = b.job();
  job.iterations = iterations;
  job.tolerance = tolerance;
  const Status s = job.run();
  REQUIRE_MESSAGE(s == Status::ok, status_message(s));
  return {b.positions, job.iterations_used(0)};
}

// A position-only pull of the bar's tip sideways by 0.5 (about a 60-degree swing
// about the ROI's root): the one-shot start is far from the ARAP fixed point.
HandleTransform pull() {
  HandleTransform h;
  h.translation[1] = 0.5f;
  h.translation[2] = -0.2f;
  h.position_only = true;
  return h;
}

}  // namespace

TEST_CASE(
    "refine converge: the stop is a prefix of the fixed-count run, bit for bit, and the count is reported") {
  const offline::Mesh bar = offline::make_bar(10, 50, 0.1, 1.0);
  int stopped_early = 0;
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    for (offline::LaplacianWeights weights :
         {offline::LaplacianWeights::uniform, offline::LaplacianWeights::cotangent}) {
      const Baked b = bake(bar, bar_roi(bar, 0.3), precision, weights);
      const float axis[3] = {1, 0, 0};
      const float t[3] = {0, 0.1f, 0};
      for (const HandleTransform& h : {transform_axis_angle(axis, float(M_PI / 2), 1.0f, t), pull()}) {
        const Run converged = run(b.asset.get(), h, 200, kRecommendedTolerance);
        MESSAGE(std::string(precision == offline::Precision::single ? "float" : "double")
                << ", "
                << std::string(weights == offline::LaplacianWeights::uniform ? "uniform" : "cotangent")
                << std::string(h.position_only ? ", pull" : ", 90 deg") << ": stopped after "
                << converged.used << " iterations");
        CHECK(converged.used >= 2);
        // Measured at 3e-3: 21 / 29 (uniform, 90 deg / pull), 27 / 23 (cotangent),
        // float and double alike; at 1e-3 the uniform pull still lowers its energy by
        // ~0.3 % per iteration at 150 (a slow drift), and the cap decides.
        if (converged.used < 200) ++stopped_early;
        const Run fixed = run(b.asset.get(), h, converged.used, 0);
        CHECK(fixed.used == converged.used);  // tolerance 0: every iteration runs
        CHECK(std::memcmp(fixed.positions.data(), converged.positions.data(),
                          fixed.positions.size() * sizeof(float)) == 0);
        // A cap below the stop: the cap wins, and the result is the cap's fixed-count one.
        const Run capped = run(b.asset.get(), h, converged.used - 1, kRecommendedTolerance);
        CHECK(capped.used == converged.used - 1);
        const Run fixed_capped = run(b.asset.get(), h, converged.used - 1, 0);
        CHECK(std::memcmp(fixed_capped.positions.data(), capped.positions.data(),
                          capped.positions.size() * sizeof(float)) == 0);
      }
    }
  }
  CHECK(stopped_early == 8);
}

TEST_CASE("refine converge: a smaller tolerance runs longer and ends nearer the oracle's fixed point") {
  const offline::Mesh bar = offline::make_bar(12, 60, 0.1, 1.0);
  const offline::RoiSpec roi = bar_roi(bar, 1.0);
  const Baked b = bake(bar, roi, offline::Precision::double_precision, offline::LaplacianWeights::uniform);
  const HandleTransform h = pull();
  const offline::ArapReference oracle(bar, b.topology, roi);
  offline::ArapHandleInput in;
  in.linear = Eigen::Matrix3d::Identity();
  in.translation = Eigen::Vector3d(h.translation[0], h.translation[1], h.translation[2]);
  in.position_only = true;
  offline::ArapOptions options;
  options.max_iterations = 5000;
  options.tolerance = 1e-13;
  const std::vector<Eigen::Vector3d> start = welded(b.asset.get(), run(b.asset.get(), h, 0, 0).positions);
  // The fixed point: the runtime's own iteration run to kMaxIterations (the oracle's
  // plain alternation creeps, and its tolerance stops it above that), its energy
  // measured by the oracle and checked against the oracle's own run.
  const double e_fixed_point =
      oracle.energy(welded(b.asset.get(), run(b.asset.get(), h, kMaxIterations, 0).positions), {in});
  const double e_oracle = oracle.solve({in}, options, &start).energy.back();
  const double e0 = oracle.energy(start, {in});
  MESSAGE("energy: one-shot " << e0 << ", oracle's run " << e_oracle << ", runtime's 1000 iterations "
                              << e_fixed_point);
  CHECK(e_fixed_point <= e_oracle * (1 + 1e-6));
  // Measured: 1e-2: 17 iterations, 1.1e-3 of the one-shot's excess energy left; 1e-3
  // and below: 28 / 37 / 45 iterations, within 2e-4 of the fixed point (below it by
  // that much: the oracle's energy of a position-only handle is not the runtime's,
  // so it is not monotone to the last 1e-4).
  uint32_t previous_used = 0;
  for (float tolerance : {1e-2f, 1e-3f, 1e-4f, 1e-5f}) {
    const Run r = run(b.asset.get(), h, kMaxIterations, tolerance);
    const double gap =
        (oracle.energy(welded(b.asset.get(), r.positions), {in}) - e_fixed_point) / (e0 - e_fixed_point);
    MESSAGE("tolerance " << tolerance << ": " << r.used << " iterations, energy above the fixed point " << gap
                         << " of the one-shot's excess");
    CHECK(r.used > previous_used);
    CHECK(r.used < kMaxIterations);
    CHECK(std::fabs(gap) < (tolerance > 5e-3f ? 1e-2 : 1e-3));
    previous_used = r.used;
  }
}

TEST_CASE(
    "refine converge: bad tolerances are refused, iterations_used is 0 where nothing refined (C++ and C)") {
  const offline::Mesh bar = offline::make_bar(6, 20, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {bar_roi(bar, 0.3)});
  PoseBuffers buf(b.asset.get());
  buf.handles = {pull()};
  PoseJob job = buf.job();
  job.iterations = 20;
  for (float bad :
       {-1e-3f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    job.tolerance = bad;
    CHECK(job.validate() == Status::invalid_argument);
    CHECK(job.run() == Status::invalid_argument);
  }
  job.tolerance = kRecommendedTolerance;
  REQUIRE(job.run() == Status::ok);
  const uint32_t used = job.iterations_used(0);
  CHECK(used > 0);
  CHECK(job.iterations_used(1) == 0);  // out of range
  lrc_pose_job c{};
  c.asset = reinterpret_cast<const lrc_asset*>(b.asset.get());
  c.handles = reinterpret_cast<const lrc_handle_transform*>(buf.handles.data());
  c.handle_count = buf.handles.size();
  c.workspace = buf.workspace;
  c.workspace_size = buf.workspace_size;
  c.output.positions = buf.positions.data();
  c.output.position_stride = 12;
  c.output.vertex_count = asset_render_vertex_count(b.asset.get());
  c.iterations = 20;
  c.tolerance = LRC_RECOMMENDED_TOLERANCE;
  REQUIRE(lrc_pose(&c) == LRC_STATUS_OK);
  CHECK(lrc_pose_iterations_used(&c, 0) == used);
  CHECK(lrc_pose_iterations_used(nullptr, 0) == 0);
  c.tolerance = -1;
  CHECK(lrc_pose(&c) == LRC_STATUS_INVALID_ARGUMENT);
  // A handle at rest: the ROI is idle, nothing refined.
  job.tolerance = 0;
  buf.handles = {transform_identity()};
  REQUIRE(job.run() == Status::ok);
  CHECK(job.iterations_used(0) == 0);
  // One-shot.
  buf.handles = {pull()};
  job.iterations = 0;
  REQUIRE(job.run() == Status::ok);
  CHECK(job.iterations_used(0) == 0);
}

TEST_CASE(
    "refine converge: warm start over a 60-frame drag needs fewer iterations for the same quality, and "
    "batches like solve_roi") {
  const offline::Mesh bar = offline::make_bar(10, 50, 0.1, 1.0);
  const offline::RoiSpec roi = bar_roi(bar, 1.0);
  for (offline::LaplacianWeights weights :
       {offline::LaplacianWeights::uniform, offline::LaplacianWeights::cotangent}) {
    const Baked b = bake(bar, roi, offline::Precision::single, weights);
    // The energy the bake's refinement lowers: uniform, or cotangent with the constrained rotations fitted
    // (CFAN).
    const offline::ArapReference oracle =
        weights == offline::LaplacianWeights::uniform
            ? offline::ArapReference(bar, b.topology, roi)
            : offline::ArapReference(bar, b.topology, roi, offline::ArapWeights::cotangent,
                                     offline::ConstrainedRotations::fitted);
    PoseBuffers cold(b.asset.get()), warm(b.asset.get()), batched(b.asset.get());
    PoseJob cj = cold.job(), wj = warm.job(), bj = batched.job();
    for (PoseJob* j : {&cj, &wj, &bj})
      j->iterations = kConvergeIterationCap, j->tolerance = kRecommendedTolerance;
    wj.warm_start = bj.warm_start = 1;
    uint64_t cold_iterations = 0, warm_iterations = 0;
    double worst_ratio = 0;
    for (int f = 1; f <= 60; ++f) {
      HandleTransform h = pull();
      for (float& t : h.translation) t *= float(f) / 60;
      cold.handles = warm.handles = batched.handles = {h};
      REQUIRE(cj.run() == Status::ok);
      REQUIRE(wj.run() == Status::ok);
      REQUIRE(bj.begin() == Status::ok);
      REQUIRE(PoseJob::solve_roi_batch(&bj, 1, 0) == Status::ok);
      REQUIRE(bj.finish() == Status::ok);
      CHECK(std::memcmp(warm.positions.data(), batched.positions.data(),
                        warm.positions.size() * sizeof(float)) == 0);
      if (f == 1)  // nothing to start from yet: the cold solve, bit for bit
        CHECK(std::memcmp(warm.positions.data(), cold.positions.data(),
                          warm.positions.size() * sizeof(float)) == 0);
      cold_iterations += cj.iterations_used(0), warm_iterations += wj.iterations_used(0);
      offline::ArapHandleInput in;
      in.linear = Eigen::Matrix3d::Identity();
      in.translation = Eigen::Vector3d(h.translation[0], h.translation[1], h.translation[2]);
      in.position_only = true;
      const double ec = oracle.energy(welded(b.asset.get(), cold.positions), {in});
      const double ew = oracle.energy(welded(b.asset.get(), warm.positions), {in});
      worst_ratio = std::max(worst_ratio, ew / ec);
    }
    MESSAGE(std::string(weights == offline::LaplacianWeights::uniform ? "uniform" : "cotangent")
            << ": mean iterations per frame cold " << double(cold_iterations) / 60 << ", warm "
            << double(warm_iterations) / 60 << "; warm energy / cold at most " << worst_ratio);
    // Measured: uniform 21.9 -> 9.5 iterations a frame, warm energy at most 1.039x the
    // cold one's; cotangent 20.2 -> 13.3, at most 1.053x (both stop at the same
    // relative decrease; the warm one starts nearer).
    CHECK(4 * warm_iterations < 3 * cold_iterations);
    CHECK(worst_ratio < 1.08);
    // An idle frame drops the warm state: the next frame is the cold solve again.
    warm.handles = cold.handles = {transform_identity()};
    REQUIRE(wj.run() == Status::ok);
    warm.handles = cold.handles = {pull()};
    REQUIRE(wj.run() == Status::ok);
    REQUIRE(cj.run() == Status::ok);
    CHECK(std::memcmp(warm.positions.data(), cold.positions.data(), warm.positions.size() * sizeof(float)) ==
          0);
    wj.warm_start = 2;
    CHECK(wj.validate() == Status::invalid_argument);
  }
}
