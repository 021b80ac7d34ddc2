// A crowd for lrc-pose --instances N --threads T: N instances of one asset, each
// with its own workspace and output buffers (as an engine keeps them), posed every
// frame by T threads that share the loaded asset read-only. The threads persist
// across frames (no spawn per frame); instance i runs on thread i % T. With
// `batch`, each thread poses its instances in groups of 8 as split jobs: begin()
// each, PoseJob::solve_roi_batch() per ROI (one pass over the factor per group),
// finish() each: the same bytes as run().
#pragma once

#include "lrc/lrc.hpp"

#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace lrc::tools {

class PoseCrowd {
 public:
  // `prototype` gives the asset, the transforms and the modes; its workspace and
  // outputs are ignored: every instance gets its own. Throws std::bad_alloc when an
  // instance's buffers cannot be allocated (nothing is leaked), std::system_error
  // when a thread cannot be started (those started are joined first).
  PoseCrowd(const PoseJob& prototype, uint32_t instances, uint32_t threads, bool batch = false);
  // The bytes one instance allocates: its workspace, positions and normals (what
  // `instances` times this needs, to size a crowd before making it).
  static size_t instance_bytes(const Asset* asset);
  ~PoseCrowd();
  PoseCrowd(const PoseCrowd&) = delete;
  PoseCrowd& operator=(const PoseCrowd&) = delete;

  // Poses every instance once; the first failing Status, or ok.
  Status frame();
  const std::vector<float>& positions(uint32_t instance) const { return instances_[instance].positions; }
  const std::vector<float>& normals(uint32_t instance) const { return instances_[instance].normals; }

 private:
  struct FreeWorkspace {
    void operator()(void* p) const { std::free(p); }
  };
  struct Instance {
    std::unique_ptr<void, FreeWorkspace> workspace;
    std::vector<float> positions, normals;
    PoseJob job;
  };
  Status run_share(uint32_t thread);
  Status run_share_batched(uint32_t thread);
  void worker(uint32_t thread);
  void stop_workers();

  std::vector<Instance> instances_;
  uint32_t thread_count_;
  bool batch_;
  std::vector<std::thread> workers_;  // threads 1..T-1; the caller of frame() is thread 0
  std::mutex mutex_;
  std::condition_variable start_, done_;
  uint64_t generation_ = 0;
  uint32_t pending_ = 0;
  bool quit_ = false;
  Status status_ = Status::ok;
};

}  // namespace lrc::tools
