// The runtime loads the committed golden asset (tests/data/golden-bar-v1.lrc) and
// poses it to the pinned positions (tests/data/golden-bar-v1-pose.txt, written on
// x86-64 by lrc_regenerate_golden). Runtime only, so every build runs it, the
// aarch64 and armhf cross builds under qemu-user included (scripts/cross-arm.sh):
// this is the check that a target's solve kernel (SSE2, NEON or scalar) gives the
// x86 result within float round-off.
#include "support/golden_pose.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace lrc;
namespace golden = lrc::test::golden;

TEST_CASE("golden asset: the runtime poses the committed asset to the pinned x86 positions") {
  const std::vector<uint8_t> golden_bytes = golden::read_file(golden::asset_path());
  REQUIRE_MESSAGE(!golden_bytes.empty(), golden::asset_path() << " is missing");
  Asset* asset = nullptr;
  REQUIRE(load_asset(golden_bytes.data(), golden_bytes.size(), &asset) == Status::ok);
  const std::unique_ptr<Asset, void (*)(Asset*)> owner(asset, destroy_asset);
  CHECK(asset_vertex_count(asset) == 6 * 9 + 2);
  std::vector<float> posed;
  REQUIRE(golden::pose_bar(asset, &posed) == Status::ok);

  const std::vector<uint8_t> text = golden::read_file(golden::pose_path());
  REQUIRE_MESSAGE(!text.empty(), golden::pose_path() << " is missing");
  std::vector<float> pinned;
  std::string error;
  REQUIRE_MESSAGE(golden::parse_pose(std::string(text.begin(), text.end()), &pinned, &error),
                  golden::pose_path() << ": " << error);
  REQUIRE(pinned.size() == posed.size());
  REQUIRE(pinned.size() == 3 * size_t(asset_render_vertex_count(asset)));
  // Float round-off of the same factor may differ in the last bits between builds
  // (optimization level, SIMD path, fused multiply-adds on ARM); anything beyond
  // 1e-6 of the 1-long bar is a change.
  const float* rest = asset_rest_positions(asset);  // welded
  const uint32_t* to_vertex = asset_render_to_vertex(asset);
  double worst = 0, moved = 0;
  size_t differing = 0;
  for (size_t k = 0; k < posed.size(); ++k) {
    worst = std::max(worst, double(std::fabs(posed[k] - pinned[k])));
    differing += posed[k] != pinned[k];
    moved = std::max(moved, double(std::fabs(pinned[k] - rest[3 * size_t(to_vertex[k / 3]) + k % 3])));
  }
  MESSAGE("golden pose: max |runtime - pinned| = "
          << worst << " over " << posed.size() / 3 << " vertices (" << differing << " of " << posed.size()
          << " coordinates not bit-equal; the pinned pose moves up to " << moved << ")");
  CHECK(moved > 0.02);  // the pinned pose is a real edit (the tip moves 0.043), not the rest pose
  CHECK(worst <= 1e-6);
}
