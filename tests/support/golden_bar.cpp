#include "support/golden_bar.hpp"

#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"

namespace lrc::test::golden {

std::vector<uint8_t> bake_bar() {
  const offline::Mesh bar = offline::make_bar(6, 9, 0.1, 1.0);
  offline::RoiSpec roi;
  roi.name = "bend";
  offline::HandleSpec tip;
  tip.name = "tip";
  for (uint32_t v = 0; v < bar.positions.size(); ++v) {
    const double z = bar.positions[v].z();
    if (z > 0.3) roi.region.push_back(v);
    if (z > 0.9) tip.vertices.push_back(v);
  }
  roi.handles.push_back(tip);
  return offline::bake_asset(bar, {}, offline::build_topology(bar), {roi}).bytes;
}

}  // namespace lrc::test::golden
