// Shared by the benches: the median of timed runs, and lrc-bench-pose's ROI (the
// part of a mesh above a height fraction, its top as the handle).
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace lrc::bench {

// Median wall time in ms of `runs` calls of body, after one untimed warm-up call.
inline double median_ms(int runs, const std::function<void()>& body) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> t;
  body();  // warm caches
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    body();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The region above 1 - region_fraction of the extent along `axis`; its top
// handle_fraction is the handle.
inline offline::RoiSpec roi_above(const offline::Mesh& mesh, int axis, double region_fraction,
                                  double handle_fraction) {
  double lo = 1e300, hi = -1e300;
  for (const auto& p : mesh.positions) lo = std::min(lo, p[axis]), hi = std::max(hi, p[axis]);
  offline::RoiSpec roi;
  roi.name = "roi";
  offline::HandleSpec h;
  h.name = "handle";
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    const double f = (mesh.positions[v][axis] - lo) / (hi - lo);
    if (f > 1 - region_fraction) roi.region.push_back(v);
    if (f > 1 - handle_fraction) h.vertices.push_back(v);
  }
  roi.handles.push_back(h);
  return roi;
}

}  // namespace lrc::bench
