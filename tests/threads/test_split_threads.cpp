// The split job on threads (lrc.hpp, PoseJob::begin/solve_roi/finish): one
// instance's ROIs solved at the same time on several threads in one workspace,
// and several instances split that way side by side on one shared asset (their
// ROIs one task each, or one PoseJob::solve_roi_batch task per ROI). Every
// frame must write exactly the bytes run() gives on one thread. Runtime only: it
// poses the committed three-ROI fixture tests/data/split-bar-v1.lrc (written by
// tests/tools/make_split_bar.cpp), so scripts/tsan.sh runs it under
// ThreadSanitizer, where any write one ROI's task makes into another's data (or
// the frame record) without ordering is reported as a data race.
#include "lrc/lrc.hpp"
#include "support/pose_buffers.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr int kFrames = 300;

void set_edit(std::vector<HandleTransform>& handles, int instance, int frame) {
  for (size_t k = 0; k < handles.size(); ++k) {
    const float axis[3] = {1.0f, 0.25f * float(k), 0.1f * float(instance)};
    const float t[3] = {0.01f * float(frame % 5), 0.02f * float(k), -0.01f * float(instance)};
    handles[k] = transform_axis_angle(axis, 0.2f + 0.1f * float(k) + 0.05f * float(frame % 7), 1.0f, t);
  }
  if (frame % 4 == 3) handles[0] = transform_identity();  // ROI 0 idle some frames
}

struct Loaded {
  Asset* asset = nullptr;
  Loaded() {
    const std::string path = std::string(LRC_TEST_DATA) + "/split-bar-v1.lrc";
    std::ifstream in(path, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE_MESSAGE(!bytes.empty(), path << " is missing");
    REQUIRE(load_asset(bytes.data(), bytes.size(), &asset) == Status::ok);
  }
  ~Loaded() { destroy_asset(asset); }
};

// A reusable spin barrier: arrive() returns when `count` threads arrived (the
// acquire/release pair orders each phase's writes before the next phase's reads).
struct Barrier {
  const int count;
  std::atomic<int> arrived{0}, generation{0};
  explicit Barrier(int n) : count(n) {}
  void arrive() {
    const int g = generation.load(std::memory_order_acquire);
    if (arrived.fetch_add(1, std::memory_order_acq_rel) == count - 1) {
      arrived.store(0, std::memory_order_relaxed);
      generation.fetch_add(1, std::memory_order_release);
    } else {
      while (generation.load(std::memory_order_acquire) == g) std::this_thread::yield();
    }
  }
};

}  // namespace

TEST_CASE("split job threads: one instance's ROIs solved concurrently in one workspace give run()'s bytes") {
  const Loaded loaded;
  const Asset* asset = loaded.asset;
  const uint32_t rois = asset_roi_count(asset);
  REQUIRE(rois == 3);

  PoseBuffers split(asset, -1.0f), single(asset, -2.0f);
  const PoseJob job = split.job(Blend::rotation);
  Barrier barrier(int(rois) + 1);  // the ROI threads and this one
  std::vector<int> failures(rois, 0);
  std::vector<std::thread> threads;
  for (uint32_t r = 0; r < rois; ++r)
    threads.emplace_back([&, r] {
      for (int frame = 0; frame < kFrames; ++frame) {
        barrier.arrive();  // begin() done
        if (job.solve_roi((r + uint32_t(frame)) % rois) != Status::ok) ++failures[r];
        barrier.arrive();  // every ROI solved
      }
    });
  int mismatches = 0, finish_failures = 0;
  for (int frame = 0; frame < kFrames; ++frame) {
    set_edit(split.handles, 0, frame);
    REQUIRE(job.begin() == Status::ok);
    barrier.arrive();
    barrier.arrive();
    if (job.finish() != Status::ok) ++finish_failures;
    single.handles = split.handles;
    REQUIRE(single.job(Blend::rotation).run() == Status::ok);
    if (split.positions != single.positions || split.normals != single.normals) ++mismatches;
  }
  for (std::thread& t : threads) t.join();
  for (uint32_t r = 0; r < rois; ++r) CHECK(failures[r] == 0);
  CHECK(finish_failures == 0);
  CHECK(mismatches == 0);
}

TEST_CASE(
    "split job threads: several instances, each split over threads (per ROI, or batched per ROI), on one "
    "shared asset") {
  const Loaded loaded;
  const Asset* asset = loaded.asset;
  const uint32_t rois = asset_roi_count(asset);
  constexpr int kInstances = 2;
  constexpr int kWorkers = 4;  // ROI tasks of both instances drawn from one counter
  std::vector<std::unique_ptr<PoseBuffers>> split, single;
  for (int i = 0; i < kInstances; ++i) {
    split.push_back(std::make_unique<PoseBuffers>(asset));
    single.push_back(std::make_unique<PoseBuffers>(asset));
  }
  std::vector<PoseJob> jobs;
  for (int i = 0; i < kInstances; ++i) {
    jobs.push_back(split[size_t(i)]->job());
    jobs.back().iterations = 2;
  }
  Barrier barrier(kWorkers + 1);
  std::atomic<uint32_t> next{0};
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < kWorkers; ++w)
    threads.emplace_back([&] {
      for (int frame = 0; frame < kFrames; ++frame) {
        barrier.arrive();
        if (frame % 2 == 0) {  // one task per (instance, ROI)
          for (uint32_t task; (task = next.fetch_add(1)) < kInstances * rois;)
            if (jobs[task / rois].solve_roi(task % rois) != Status::ok) failures.fetch_add(1);
        } else {  // one batch task per ROI, over both instances
          for (uint32_t r; (r = next.fetch_add(1)) < rois;)
            if (PoseJob::solve_roi_batch(jobs.data(), kInstances, r) != Status::ok) failures.fetch_add(1);
        }
        barrier.arrive();
      }
    });
  int mismatches = 0;
  for (int frame = 0; frame < kFrames; ++frame) {
    for (int i = 0; i < kInstances; ++i) {
      set_edit(split[size_t(i)]->handles, i + 1, frame);
      REQUIRE(jobs[size_t(i)].begin() == Status::ok);
    }
    next.store(0);
    barrier.arrive();
    barrier.arrive();
    for (int i = 0; i < kInstances; ++i) {
      REQUIRE(jobs[size_t(i)].finish() == Status::ok);
      single[size_t(i)]->handles = split[size_t(i)]->handles;
      PoseJob j = single[size_t(i)]->job();
      j.iterations = 2;
      REQUIRE(j.run() == Status::ok);
      if (split[size_t(i)]->positions != single[size_t(i)]->positions ||
          split[size_t(i)]->normals != single[size_t(i)]->normals)
        ++mismatches;
    }
  }
  for (std::thread& t : threads) t.join();
  CHECK(failures.load() == 0);
  CHECK(mismatches == 0);
}
