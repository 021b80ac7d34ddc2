// A small golden asset pins format version 1 (style.md: "small golden assets in
// tests/data pin the format"): today's baker must write exactly these bytes, and
// the runtime must load and pose them. When the format changes on purpose, bump
// lrc::format::kVersion and regenerate with LRC_REGENERATE_GOLDEN=1.
#include "lrc/format.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

using namespace lrc;

namespace {

const std::string kGolden = std::string(LRC_TEST_DATA) + "/golden-bar-v1.lrc";

std::vector<uint8_t> bake_golden_bar() {
  const offline::Mesh bar = offline::make_bar(6, 9, 0.1, 1.0);
  std::vector<offline::RoiSpec> rois = {test::roi_where(bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.3; },
                                                        [](const Eigen::Vector3d& x) { return x.z() > 0.9; })};
  return offline::bake_asset(bar, {}, offline::build_topology(bar), rois).bytes;
}

}  // namespace

TEST_CASE("golden asset: the baker writes the pinned version-1 bytes and the runtime poses them") {
  const std::vector<uint8_t> baked = bake_golden_bar();
  if (const char* regenerate = std::getenv("LRC_REGENERATE_GOLDEN"); regenerate && *regenerate == '1') {
    offline::write_file_atomically(kGolden, baked);
    MESSAGE("regenerated " << kGolden);
  }
  std::ifstream in(kGolden, std::ios::binary);
  REQUIRE_MESSAGE(in.good(), kGolden << " is missing");
  const std::vector<uint8_t> golden((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  format::Header header;
  REQUIRE(golden.size() >= sizeof header);
  std::memcpy(&header, golden.data(), sizeof header);
  CHECK(header.version == format::kVersion);
  CHECK_MESSAGE(baked == golden, "the baker's output differs from " << kGolden
                                  << ": if the format changed on purpose, bump kVersion and regenerate (LRC_REGENERATE_GOLDEN=1)");
  Asset* asset = nullptr;
  REQUIRE(load_asset(golden.data(), golden.size(), &asset) == Status::ok);
  test::AssetPtr owner(asset);
  CHECK(asset_vertex_count(asset) == 6 * 9 + 2);
  const float axis[3] = {1, 0, 0};
  const auto x = test::pose(asset, {transform_axis_angle(axis, 0.5f)});
  CHECK(x.size() == 56);
}
