// Concurrent PoseJobs on one shared, loaded asset, each thread with its own
// workspace, transforms and output (the contract in lrc.hpp: an Asset is immutable
// after load and may be shared; a workspace belongs to one job at a time). Each
// thread must reproduce, frame after frame, exactly the bytes a single-threaded
// run gives for its own inputs. Runtime only: it poses the committed golden asset,
// so scripts/tsan.sh builds just this file and the runtime under ThreadSanitizer,
// where any unsynchronized shared write the jobs make is reported as a data race.
#include "lrc/lrc.hpp"
#include "support/pose_buffers.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr int kThreads = 4;
constexpr int kFrames = 2000;        // per thread
constexpr int kInputsPerThread = 3;  // distinct edits each thread cycles through

struct Edit {
  HandleTransform transform;
  Blend blend;
};

Edit edit_for(int thread, int which) {
  const float axis[3] = {1.0f, 0.2f * float(thread), 0.1f * float(which)};
  const float t[3] = {0.01f * float(which), -0.02f * float(thread), 0.0f};
  return {transform_axis_angle(axis, 0.2f + 0.3f * float(thread) + 0.1f * float(which), 1.0f, t),
          (thread + which) % 2 ? Blend::rotation : Blend::linear};
}

// One frame of `edit` into b's outputs.
Status run(PoseBuffers& b, const Edit& edit) {
  for (HandleTransform& h : b.handles) h = edit.transform;
  return b.job(edit.blend).run();
}

}  // namespace

TEST_CASE(
    "concurrent jobs: several threads pose one shared asset, each with its own workspace, and get the "
    "single-threaded bytes") {
  const std::string path = std::string(LRC_TEST_DATA) + "/golden-bar-v1.lrc";
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE_MESSAGE(!bytes.empty(), path << " is missing");
  Asset* loaded = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &loaded) == Status::ok);
  const Asset* asset = loaded;

  // The single-threaded truth for every (thread, edit).
  std::vector<std::vector<float>> expected_positions, expected_normals;
  for (int t = 0; t < kThreads; ++t)
    for (int k = 0; k < kInputsPerThread; ++k) {
      PoseBuffers b(asset);
      REQUIRE(run(b, edit_for(t, k)) == Status::ok);
      expected_positions.push_back(b.positions);
      expected_normals.push_back(b.normals);
    }

  std::atomic<int> ready{0};
  std::vector<int> mismatches(kThreads, 0), failures(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      PoseBuffers b(asset);  // per-thread workspace and outputs
      ready.fetch_add(1);
      while (ready.load() < kThreads) std::this_thread::yield();  // start together
      for (int frame = 0; frame < kFrames; ++frame) {
        const int k = frame % kInputsPerThread;
        if (run(b, edit_for(t, k)) != Status::ok) {
          ++failures[size_t(t)];
          continue;
        }
        const size_t e = size_t(t * kInputsPerThread + k);
        const size_t n = b.positions.size() * sizeof(float);
        if (std::memcmp(b.positions.data(), expected_positions[e].data(), n) != 0 ||
            std::memcmp(b.normals.data(), expected_normals[e].data(), n) != 0)
          ++mismatches[size_t(t)];
      }
    });
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    CAPTURE(t);
    CHECK(failures[size_t(t)] == 0);
    CHECK(mismatches[size_t(t)] == 0);
  }
  MESSAGE(kThreads << " threads x " << kFrames << " frames on one asset (" << asset_render_vertex_count(asset)
                   << " render vertices): every frame matched the single-threaded bytes");
  destroy_asset(loaded);
}
