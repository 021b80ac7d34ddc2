#include "pose_crowd.hpp"

#include <cstdlib>
#include <new>

namespace lrc::tools {

size_t PoseCrowd::instance_bytes(const Asset* asset) {
  return sizeof(Instance) + pose_workspace_size(asset) +
         2 * 3 * sizeof(float) * size_t(asset_render_vertex_count(asset));
}

PoseCrowd::PoseCrowd(const PoseJob& prototype, uint32_t instances, uint32_t threads, bool batch)
    : instances_(instances), thread_count_(threads < 1 ? 1 : threads), batch_(batch) {
  const uint32_t render_count = asset_render_vertex_count(prototype.asset);
  const size_t ws_size = pose_workspace_size(prototype.asset);  // a multiple of 64, as aligned_alloc needs
  for (Instance& in : instances_) {
    in.workspace.reset(std::aligned_alloc(kWorkspaceAlignment, ws_size));
    if (!in.workspace && ws_size) throw std::bad_alloc();  // instances_ frees what was allocated
    in.positions.assign(3 * size_t(render_count), 0.0f);
    in.normals.assign(3 * size_t(render_count), 0.0f);
    in.job = prototype;
    in.job.workspace = in.workspace.get();
    in.job.workspace_size = ws_size;
    in.job.output = {in.positions.data(), 3 * sizeof(float), in.normals.data(), 3 * sizeof(float),
                     render_count};
  }
  try {
    for (uint32_t t = 1; t < thread_count_; ++t) workers_.emplace_back([this, t] { worker(t); });
  } catch (...) {
    stop_workers();  // a joinable std::thread destroyed unjoined would terminate
    throw;
  }
}

void PoseCrowd::stop_workers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  start_.notify_all();
  for (std::thread& w : workers_) w.join();
  workers_.clear();
}

PoseCrowd::~PoseCrowd() { stop_workers(); }

Status PoseCrowd::run_share(uint32_t thread) {
  if (batch_) return run_share_batched(thread);
  Status first = Status::ok;
  for (size_t i = thread; i < instances_.size(); i += thread_count_) {
    const Status s = instances_[i].job.run();
    if (first == Status::ok) first = s;
  }
  return first;
}

Status PoseCrowd::run_share_batched(uint32_t thread) {
  constexpr size_t kGroup = 8;  // PoseJob::solve_roi_batch's width
  Status first = Status::ok;
  auto note = [&](Status s) {
    if (first == Status::ok) first = s;
  };
  const uint32_t rois = asset_roi_count(instances_[0].job.asset);
  for (size_t i0 = thread; i0 < instances_.size(); i0 += kGroup * thread_count_) {
    PoseJob group[kGroup];
    uint32_t n = 0;
    for (size_t i = i0; i < instances_.size() && n < kGroup; i += thread_count_)
      group[n++] = instances_[i].job;
    for (uint32_t k = 0; k < n; ++k) note(group[k].begin());
    for (uint32_t r = 0; r < rois; ++r) note(PoseJob::solve_roi_batch(group, n, r));
    for (uint32_t k = 0; k < n; ++k) note(group[k].finish());
  }
  return first;
}

void PoseCrowd::worker(uint32_t thread) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return quit_ || generation_ != seen; });
      if (quit_) return;
      seen = generation_;
    }
    const Status s = run_share(thread);
    std::lock_guard<std::mutex> lock(mutex_);
    if (status_ == Status::ok) status_ = s;
    if (--pending_ == 0) done_.notify_one();
  }
}

Status PoseCrowd::frame() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_ = Status::ok;
    pending_ = thread_count_ - 1;
    ++generation_;
  }
  start_.notify_all();
  const Status mine = run_share(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  return mine != Status::ok ? mine : status_;
}

}  // namespace lrc::tools
