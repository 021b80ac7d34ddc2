// lrc_make_split_bar: writes tests/data/split-bar-v1.lrc, the three-ROI fixture of
// the runtime-only thread tests (tests/threads/test_split_threads.cpp: one instance's
// ROIs solved on several threads). A 6 x 40 bar, 2 long: ROIs "bottom" (z < 0.5,
// handle: the ring at z = 0), "middle" (0.75 < z < 1.25, handles: the rings at
// 0.95..1.05 and at 1.15..1.2) and "top" (z > 1.5, handle: the ring at z = 2). A fixture, not a golden file:
// no test compares it with the baker's current output, so rerun this only to change the fixture.
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include <cstdio>
#include <string>

namespace {

lrc::offline::RoiSpec slab(const lrc::offline::Mesh& bar, const char* name, double z0, double z1,
                           std::initializer_list<std::pair<double, double>> handles) {
  lrc::offline::RoiSpec roi;
  roi.name = name;
  int k = 0;
  for (const auto& [h0, h1] : handles) {
    lrc::offline::HandleSpec h;
    h.name = "h" + std::to_string(k++);
    for (uint32_t v = 0; v < bar.positions.size(); ++v)
      if (bar.positions[v].z() >= h0 && bar.positions[v].z() <= h1) h.vertices.push_back(v);
    roi.handles.push_back(h);
  }
  for (uint32_t v = 0; v < bar.positions.size(); ++v)
    if (bar.positions[v].z() > z0 && bar.positions[v].z() < z1) roi.region.push_back(v);
  return roi;
}

}  // namespace

int main() {
  using namespace lrc::offline;
  const Mesh bar = make_bar(6, 40, 0.1, 2.0);
  const std::vector<RoiSpec> rois = {slab(bar, "bottom", -1, 0.5, {{-1, 0.01}}),
                                     slab(bar, "middle", 0.75, 1.25, {{0.94, 1.06}, {1.14, 1.21}}),
                                     slab(bar, "top", 1.5, 3, {{1.99, 3}})};
  const std::vector<uint8_t> bytes = bake_asset(bar, {}, build_topology(bar), rois).bytes;
  const std::string path = std::string(LRC_TEST_DATA) + "/split-bar-v1.lrc";
  lrc::tools::write_file_or_throw(path, bytes);
  std::printf("wrote %s (%zu bytes)\n", path.c_str(), bytes.size());
  return 0;
}
