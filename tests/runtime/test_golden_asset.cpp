// A small golden asset pins format version 1 (style.md: "small golden assets in
// tests/data pin the format"): today's baker must write exactly these bytes, and
// the runtime must load them and pose them to the pinned positions
// (tests/data/golden-bar-v1-pose.txt). This test only reads tests/data. When the
// format changes on purpose, bump lrc::format::kVersion and run the separate
// `build/tests/lrc_regenerate_golden`, then review the diff.
#include "lrc/format.hpp"
#include "support/golden_bar.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

using namespace lrc;
namespace golden = lrc::test::golden;

TEST_CASE("golden asset: the baker writes the pinned version-1 bytes and the runtime poses them to the pinned positions") {
  const std::vector<uint8_t> golden_bytes = golden::read_file(golden::asset_path());
  REQUIRE_MESSAGE(!golden_bytes.empty(), golden::asset_path() << " is missing");
  format::Header header;
  REQUIRE(golden_bytes.size() >= sizeof header);
  std::memcpy(&header, golden_bytes.data(), sizeof header);
  CHECK(header.version == format::kVersion);
  CHECK_MESSAGE(golden::bake_bar() == golden_bytes, "the baker's output differs from " << golden::asset_path()
                  << ": if the format changed on purpose, bump kVersion and run lrc_regenerate_golden");

  Asset* asset = nullptr;
  REQUIRE(load_asset(golden_bytes.data(), golden_bytes.size(), &asset) == Status::ok);
  test::AssetPtr owner(asset);
  CHECK(asset_vertex_count(asset) == 6 * 9 + 2);
  std::vector<float> posed;
  REQUIRE(golden::pose_bar(asset, &posed) == Status::ok);

  const std::vector<uint8_t> text = golden::read_file(golden::pose_path());
  REQUIRE_MESSAGE(!text.empty(), golden::pose_path() << " is missing");
  std::vector<float> pinned;
  std::string error;
  REQUIRE_MESSAGE(golden::parse_pose(std::string(text.begin(), text.end()), &pinned, &error), golden::pose_path() << ": " << error);
  REQUIRE(pinned.size() == posed.size());
  REQUIRE(pinned.size() == 3 * size_t(asset_render_vertex_count(asset)));
  // Float round-off of the same factor may differ in the last bits between builds
  // (optimization level, SIMD path); anything beyond 1e-6 of the 1-long bar is a change.
  const float* rest = asset_rest_positions(asset);  // welded
  const uint32_t* to_vertex = asset_render_to_vertex(asset);
  double worst = 0, moved = 0;
  for (size_t k = 0; k < posed.size(); ++k) {
    worst = std::max(worst, double(std::fabs(posed[k] - pinned[k])));
    moved = std::max(moved, double(std::fabs(pinned[k] - rest[3 * size_t(to_vertex[k / 3]) + k % 3])));
  }
  MESSAGE("golden pose: max |runtime - pinned| = " << worst << " over " << posed.size() / 3 << " vertices (the pinned pose moves up to "
                                                   << moved << ")");
  CHECK(moved > 0.02);  // the pinned pose is a real edit (the tip moves 0.043), not the rest pose
  CHECK(worst <= 1e-6);
}
