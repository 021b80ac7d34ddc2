// The golden asset's recipe (a 6 x 9 bar with one ROI and one handle), shared by
// tests/runtime/test_golden_asset.cpp (which only reads tests/data) and
// tests/tools/regenerate_golden.cpp (the one writer: a separate step, never part
// of a test run). Needs the baker; the runtime-only half is golden_pose.hpp.
#pragma once

#include "support/golden_pose.hpp"

#include <cstdint>
#include <vector>

namespace lrc::test::golden {

// The current baker's output for the golden bar.
std::vector<uint8_t> bake_bar();

}  // namespace lrc::test::golden
