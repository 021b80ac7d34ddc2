// libFuzzer target: the ROI spec (JSON) and .sel parsers on arbitrary text, resolved
// against a small fixed mesh, then ROI classification. Bad input must come out as
// lrc::offline::Error; anything else escaping (e.g. a JSON type error) is a bug.
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lrc::offline;
  static const Mesh mesh = make_grid(6, 5);
  static const Topology topology = build_topology(mesh);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const RoiSpec& roi : parse_roi_spec(text, mesh, topology, "fuzz.json"))
      (void)classify_roi(roi, mesh, topology);
  } catch (const Error&) {}
  try {
    (void)classify_roi(parse_sel(text, mesh, "fuzz.sel"), mesh, topology);
  } catch (const Error&) {}
  return 0;
}
